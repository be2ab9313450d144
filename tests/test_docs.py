"""The docs pages' examples run, and the pages say what the code does.

Convention (tests/README.md): in every ``docs/**/*.md`` page and in README.md,
- a ``console`` block is run: each ``$ `` line is a shell command run with bash in a
  scratch directory shared by the page's blocks in order, holding a copy of ``examples/``
  as a clone does (``whitenoise-verify`` is this environment's); the lines after it, up to the next ``$ ``, are its output (stdout, then
  stderr), compared after stripping trailing spaces, with ``...`` matching any text
  (doctest's ELLIPSIS); a last line ``[exit N]`` is the exit status expected (else 0);
- a ``pycon`` block is a doctest and a ``python`` block is executed, both in one
  namespace per page;
- ``<!-- docs-test: skip (reason) -->`` on the line before a block leaves it out (a
  reason is required); ``sh``, ``yaml``, ``latex``, ``toml`` and plain blocks are not run.
"""

import doctest
import os
import re
import shutil
import sys
import textwrap
from pathlib import Path

import pytest

from limits import run

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
PAGES = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts) + [ROOT / "README.md"]
RUN = ("console", "pycon", "python")
_FENCE = re.compile(r"^( *)```(\w*)[^\n]*\n(.*?)^\1```\s*$", re.S | re.M)  # indented inside a list too
_SKIP = re.compile(r"<!-- docs-test: skip \((.+?)\) -->\s*$")
_EXIT = re.compile(r"^\[exit (\d+)\]$")


def blocks(page: Path) -> list[tuple[str, str, int, str | None]]:
    """(language, body, line, skip reason) of every fenced block of a page."""
    text = page.read_text()
    found = []
    for match in _FENCE.finditer(text):
        before = text[: match.start()].rstrip("\n").rsplit("\n", 1)[-1]
        skip = _SKIP.search(before)
        found.append((match.group(2), textwrap.dedent(match.group(3)), text[: match.start()].count("\n") + 1,
                      skip.group(1) if skip else None))
    return found


def commands(body: str) -> list[tuple[str, str, int]]:
    """(command, expected output, expected exit code) of a console block."""
    out, current = [], None
    for line in body.splitlines():
        if line.startswith("$ "):
            current = [line[2:], []]
            out.append(current)
        elif current is None:
            raise AssertionError(f"a console block must start with '$ ': {line!r}")
        else:
            current[1].append(line)
    result = []
    for command, lines in out:
        code = 0
        if lines and _EXIT.match(lines[-1]):
            code = int(_EXIT.match(lines.pop()).group(1))
        result.append((command, "\n".join(lines), code))
    return result


def _matches(expected: str, got: str) -> bool:
    strip = lambda s: "\n".join(line.rstrip() for line in s.strip("\n").splitlines())  # noqa: E731
    return doctest.OutputChecker().check_output(strip(expected) + "\n", strip(got) + "\n", doctest.ELLIPSIS)


def _environment(scratch: Path) -> dict:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["COLUMNS"] = "200"
    return env


def run_console(body: str, scratch: Path, where: str) -> None:
    for command, expected, code in commands(body):
        done = run(["bash", "-c", command], 600, cwd=scratch, env=_environment(scratch), capture_output=True,
                   text=True)
        got = done.stdout + done.stderr
        assert done.returncode == code, f"{where}: $ {command}\nexit {done.returncode}, expected {code}\n{got}"
        assert _matches(expected, got), f"{where}: $ {command}\nexpected:\n{expected}\ngot:\n{got}"


def run_python(language: str, body: str, namespace: dict, where: str, scratch: Path) -> None:
    cwd = os.getcwd()
    os.chdir(scratch)
    try:
        if language == "python":
            exec(compile(body, where, "exec"), namespace)
            return
        test = doctest.DocTestParser().get_doctest(body, namespace, where, where, 0)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
        runner.run(test, out=lambda text: pytest.fail(f"{where}:\n{text}", pytrace=False))
        namespace.update(test.globs)
    finally:
        os.chdir(cwd)


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_the_examples_of_a_page_run(page, tmp_path):
    namespace: dict = {"__name__": "__docs__"}
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    ran = 0
    for language, body, line, skip in blocks(page):
        where = f"{page.relative_to(ROOT)}:{line}"
        if language not in RUN:
            continue
        if skip is not None:
            assert skip.strip(), where
            continue
        if language == "console":
            run_console(body, tmp_path, where)
        else:
            run_python(language, body, namespace, where, tmp_path)
        ran += 1


def test_the_convention_can_fail():
    assert _matches("a\n...\nc", "a\nb b\nc\n") and _matches("x ...", "x yz  \n")
    assert not _matches("a\nc", "a\nb\nc") and not _matches("1.0", "1.00")
    assert commands("$ true\nout\n[exit 3]\n$ false") == [("true", "out", 3), ("false", "", 0)]
    with pytest.raises(AssertionError, match="expected 0"):
        run_console("$ exit 1", Path("."), "here")
    with pytest.raises(AssertionError, match="expected:"):
        run_console("$ echo 1\n2", Path("."), "here")


def test_every_skipped_block_says_why_and_most_blocks_run():
    runnable = [(p, b) for p in PAGES for b in blocks(p) if b[0] in RUN]
    skipped = [(p, b) for p, b in runnable if b[3] is not None]
    assert len(runnable) >= 20 and len(skipped) <= len(runnable) // 4


# --- what the pages say ------------------------------------------------------------------------

WHAT_IT_FINDS = DOCS / "guide" / "what-it-finds.md"


def test_the_verdict_table_is_what_symbolic_markdown_prints():
    from whitenoise_verify.commands import symbolic_report
    from whitenoise_verify.derivations.report import rows

    table = symbolic_report.markdown(rows())
    assert table in WHAT_IT_FINDS.read_text()
    for row in rows():
        assert f"| `{row.id}` |" in table and row.verdict in table


def test_the_toctree_takes_every_page_without_editing_the_index():
    index = (DOCS / "index.md").read_text()
    assert ":glob:" in index and "\n*\n" in index  # docs/<topic>.md of other pages slot in
    for page in (DOCS / "guide").glob("*.md"):
        assert f"guide/{page.stem}\n" in index, page.name


def test_the_api_page_documents_every_public_function():
    import whitenoise_verify

    text = (DOCS / "guide" / "api.md").read_text()
    assert "automodule:: whitenoise_verify.api" in text
    for name in ("check", "exact", "rings", "sphere_rings", "surface_rings", "monte_carlo", "claims"):
        assert name in whitenoise_verify.__all__ and f"`{name}" in text


def test_the_images_the_pages_and_the_readme_use_exist():
    for page in PAGES:
        for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", page.read_text()):
            assert (page.parent / target).resolve().is_file(), (page.name, target)


def test_the_docs_extra_is_pinned():
    pyproject = (ROOT / "pyproject.toml").read_text()
    constraints = {line.split("==")[0].lower() for line in (ROOT / "constraints.txt").read_text().splitlines()
                   if "==" in line}
    docs = re.search(r"^docs = \[(.*?)\]", pyproject, re.M).group(1)
    for requirement in re.findall(r'"([A-Za-z0-9_.-]+)', docs):
        assert requirement.lower() in constraints, requirement

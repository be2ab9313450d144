"""pytest plugin: the claims files of ``whitenoise-verify check`` collected and run as tests.

Installed with the package (the ``pytest11`` entry point ``whitenoise_verify``), so a
project whose CI already runs ``pytest`` gets its proofs checked by the same run, in
the same report and with the same exit code::

    pytest --whitenoise-claims 'proofs/*.toml'          # or, in the pytest configuration:
    [tool.pytest.ini_options]
    whitenoise_claims = ["proofs/*.toml"]

Each ``[[claim]]`` of a matching TOML file is a test item named by its ``id``
(``proofs/variance.toml::variance_complex``), so ``-k``, ``-x``, ``--junit-xml`` and
pytest-xdist apply as to any test.  A claim passes when every recorded expectation is
met (``derivations.expectations.compare``, the comparison ``check FILE.toml`` uses),
fails when one differs, and is skipped when it records none.  A TOML file named on the
command line is collected even when no pattern matches it (``pytest proofs/x.toml``,
as a pre-commit hook passes it).  ``--whitenoise-record`` writes the computed results
into the files as their new expectations, with ``check --record``'s atomic writer.

Patterns are globs (``**`` included): on the command line relative to the directory
pytest was started in, in the configuration relative to the configuration file.  A
pattern that matches no file is a usage error, so a mistyped pattern cannot pass CI by
collecting nothing.  Claims files outside the paths pytest walks (``testpaths``) are
added to them, unless test paths are given on the command line.

This module imports only pytest and the standard library: SymPy and the checker load
when the first claims file is collected, so the plugin costs nothing where it is unused.
"""

from __future__ import annotations

import glob
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

INI = "whitenoise_claims"
_RECORD_DIST = ("no", "loadfile")  # xdist modes that give each file to one worker, which --whitenoise-record needs


@dataclass
class _State:
    files: frozenset[Path]
    record: bool
    entries: dict[Path, list] = field(default_factory=dict)  # a collected file's claims, as read
    recorded: dict[Path, dict[str, dict]] = field(default_factory=dict)  # file -> id -> computed expectations
    written: list[str] = field(default_factory=list)


_STATE = pytest.StashKey[_State]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("whitenoise-verify", "whitenoise-verify claims files")
    group.addoption("--whitenoise-claims", action="append", default=[], metavar="GLOB",
                    help="collect the [[claim]] tables of the TOML files matching GLOB (relative to the invocation "
                         "directory; repeatable) as tests, one per claim id")
    group.addoption("--whitenoise-record", action="store_true",
                    help="write the computed verdicts and sets into the claims files as their new expectations")
    parser.addini(INI, type="args", default=[],
                  help="globs of whitenoise-verify claims files, relative to the configuration file")


def _matches(patterns, base: Path, where: str) -> set[Path]:
    found = set()
    for pattern in patterns:
        hits = {(base / hit).resolve() for hit in glob.glob(pattern, root_dir=base, recursive=True)}
        hits = {h for h in hits if h.suffix == ".toml" and h.is_file()}
        if not hits:
            raise pytest.UsageError(f"{where} {pattern!r} matches no TOML file (relative to {base})")
        found |= hits
    return found


def pytest_configure(config: pytest.Config) -> None:
    invoked = config.invocation_params.dir
    files = _matches(config.getoption("whitenoise_claims"), invoked, "--whitenoise-claims")
    base = config.inipath.parent if config.inipath else config.rootpath
    files |= _matches(config.getini(INI), base, f"the {INI} pattern")
    record = config.getoption("whitenoise_record")
    if record and config.getoption("dist", "no") not in _RECORD_DIST:
        raise pytest.UsageError("--whitenoise-record rewrites each claims file from one process: run it without "
                                "-n, or with --dist loadfile")
    config.stash[_STATE] = _State(frozenset(files), record)
    if files and config.args_source != pytest.Config.ArgsSource.ARGS:
        walked = [(invoked / arg.split("::")[0]).resolve() for arg in config.args]
        config.args.extend(str(f) for f in sorted(files) if not any(f.is_relative_to(w) for w in walked))


def pytest_report_header(config: pytest.Config) -> str | None:
    state = config.stash.get(_STATE, None)
    if not state or not state.files:
        return None
    return f"whitenoise-verify: {len(state.files)} claims file(s)" + (", recording" if state.record else "")


def pytest_collect_file(file_path: Path, parent: pytest.Collector):
    if file_path.suffix != ".toml":
        return None
    state = parent.config.stash[_STATE]
    if file_path.resolve() in state.files or parent.session.isinitpath(file_path):
        return ClaimsFile.from_parent(parent, path=file_path)
    return None


class ClaimsFile(pytest.File):
    """A TOML file of ``[[claim]]`` tables; a file that cannot be read is a collection error of one line."""

    def collect(self):
        from whitenoise_verify.commands.check import read_claims
        from whitenoise_verify.derivations.errors import InvalidArgument

        try:
            entries = read_claims(Path(_shown(self.path, self.config)))  # messages name the path as typed
        except InvalidArgument as error:
            raise self.CollectError(str(error)) from None
        self.config.stash[_STATE].entries[self.path] = entries
        text = self.path.read_text(encoding="utf-8")
        for entry in entries:
            yield ClaimItem.from_parent(self, name=entry.id, entry=entry, lineno=_line_of(text, entry.id))


def _line_of(text: str, id: str) -> int | None:
    """The 0-based line of the claim's ``id = ...`` (TOML readers keep no positions)."""
    match = re.search(rf"""^[ \t]*id[ \t]*=[ \t]*["']{re.escape(id)}["']""", text, re.MULTILINE)
    return text.count("\n", 0, match.start()) if match else None


class ClaimDiffers(Exception):
    """A claim's computed result no longer meets its recorded expectations."""

    def __init__(self, outcome, differences, names: tuple[str, ...]) -> None:
        super().__init__("; ".join(map(str, differences)))
        self.outcome, self.differences, self.names = outcome, differences, names


class ClaimItem(pytest.Item):
    """One claim: checked by the suite's checker, compared with what its file records."""

    def __init__(self, *, entry, lineno: int | None, **kwargs) -> None:
        super().__init__(**kwargs)
        self.entry, self.lineno = entry, lineno

    def runtest(self) -> None:
        from whitenoise_verify.commands.check import claim_of, decide, spelling

        e = self.entry
        claim = claim_of(e.statement, e.basis, e.torus, id=e.id, precision=e.precision)
        outcome = decide(claim, e.statement, spelling(e.statement, e.latex), e.basis, e.torus, e.expected)
        self.user_properties += [("verdict", outcome.verdict), ("holds_on", outcome.holds_on),
                                 ("holds_exactly_on", json.dumps(outcome.holds_exactly_on))]
        state = self.config.stash[_STATE]
        if state.record:
            state.recorded.setdefault(self.path, {})[e.id] = outcome.current()
            return
        if not e.expected:
            pytest.skip(f"claim {e.id!r} records no expectation (pytest --whitenoise-record writes them)")
        differences = outcome.differences()
        if differences:
            raise ClaimDiffers(outcome, differences, claim.names)

    def repr_failure(self, excinfo, style=None):
        from whitenoise_verify.derivations.errors import InvalidArgument

        if isinstance(excinfo.value, ClaimDiffers):
            return _failure_text(self, excinfo.value)
        if isinstance(excinfo.value, InvalidArgument):
            return f"{self.path.name}: claim {self.name!r}: {excinfo.value}"
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, self.lineno, f"claim {self.name}"


def _words(value, names: tuple[str, ...]) -> str:
    from whitenoise_verify.derivations import sets

    return f"{sets.words(sets.from_json(value), names)}  {json.dumps(value)}"


def _failure_text(item: ClaimItem, failed: ClaimDiffers) -> str:
    """The statement, each expectation beside the computed value (sets in words and JSON), and the reason."""
    o, entry = failed.outcome, item.entry
    differs = {d.what for d in failed.differences}
    rows = [("verdict", "expected_verdict", o.verdict, repr),
            ("holds on", "expected_condition", o.holds_on, str),
            ("set", "expected_set", o.holds_exactly_on, lambda v: _words(v, failed.names))]
    file = item.nodeid.split("::")[0]
    where = f"{file}, line {item.lineno + 1}" if item.lineno is not None else file
    lines = ["; ".join(map(str, failed.differences)),  # first: pytest's short summary shows this line
             f"claim {entry.id!r} ({where}) differs from its recorded expectation",
             f"statement  {o.understood}",
             f"           read from {o.spelling} {o.text!r}; {o.where()}"]
    for label, key, computed, show in rows:
        mark = "   <- DIFFERS" if key.removeprefix("expected_") in differs else ""
        if key in entry.expected:
            lines.append(f"{label:<10} expected  {show(entry.expected[key])}")
            lines.append(f"{'':<10} computed  {show(computed)}{mark}")
        elif key == "expected_verdict":
            lines.append(f"{label:<10} computed  {show(computed)}  (no verdict recorded)")
    lines += [f"reason     {o.reason}",
              "to make the computed result the expectation: pytest --whitenoise-record (or whitenoise-verify check "
              f"{file} --record)"]
    return "\n".join(lines)


def pytest_sessionfinish(session: pytest.Session) -> None:
    """With --whitenoise-record: rewrite each file whose claims ran, the others' expectations kept."""
    state = session.config.stash.get(_STATE, None)
    if not state or not state.record:
        return
    from whitenoise_verify.commands.check_files import record

    for path, results in state.recorded.items():
        entries = state.entries[path]
        record(path, entries, [results.get(e.id, e.expected) for e in entries])
        state.written.append(f"{_shown(path, session.config)} ({len(results)} of {len(entries)} claims run; "
                             "comments are not kept)")


def _shown(path: Path, config: pytest.Config) -> str:
    invoked = config.invocation_params.dir
    return str(path.relative_to(invoked)) if path.is_relative_to(invoked) else str(path)


def pytest_terminal_summary(terminalreporter, exitstatus, config: pytest.Config) -> None:
    state = config.stash.get(_STATE, None)
    if state and state.written:
        terminalreporter.write_sep("-", "whitenoise-verify --whitenoise-record")
        for line in state.written:
            terminalreporter.write_line(f"wrote the expectations of {line}")

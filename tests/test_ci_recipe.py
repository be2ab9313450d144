"""docs/ci.md's recipe, run: its files written into a fresh directory, its commands executed there.

The commands run with the package this test suite runs with (``.venv/bin/`` of the page
stands for this interpreter's bin directory), not a new venv from the network: the
install line is checked as text (a pinned install from a clone, with the extra it
names).  The failure the page shows must be the one a run prints.
"""

import os
import re
import shutil
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "ci.md"
BIN = Path(sys.executable).parent
_BLOCK = re.compile(r"<!-- recipe: (?P<kind>\S+)(?: (?P<arg>\S+))? -->\n```[a-z]*\n(?P<body>.*?)```", re.DOTALL)


def _blocks() -> list[tuple[str, str | None, str]]:
    return [(m["kind"], m["arg"], m["body"]) for m in _BLOCK.finditer(PAGE.read_text())]


def _block(kind: str, arg: str | None = None) -> str:
    (body,) = [b for k, a, b in _blocks() if k == kind and a == arg]
    return body


def _lines(kind: str) -> list[str]:
    return [line for line in _block(kind).splitlines() if line.strip()]


def _here(command: str) -> str:
    """A command of the page, run with this test's environment instead of the job's new .venv."""
    return command.replace(".venv/bin/", f"{BIN}/")


def _sh(command: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "COLUMNS": "80"}  # pytest's line width, as in the page's output
    env.pop("PYTEST_ADDOPTS", None)
    for name in ("CI", "BUILD_NUMBER"):  # pytest does not shorten its summary lines on CI, the page shows a terminal's
        env.pop(name, None)
    return subprocess.run(["bash", "-c", _here(command)], cwd=cwd, capture_output=True, text=True, env=env)


@pytest.fixture
def job(tmp_path):
    """A user's repository: the page's claims file and pytest configuration, nothing else."""
    for name in ("proofs/claims.toml", "pyproject.toml"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(_block("file", name))
    return tmp_path


def test_the_page_has_every_block_the_tests_run():
    kinds = {(k, a) for k, a, _ in _blocks()}
    assert kinds == {("file", "proofs/claims.toml"), ("file", "pyproject.toml"), ("file", "proofs/mean.toml"),
                     ("file", ".pre-commit-config.yaml"), ("install", None), ("run", None), ("github", None),
                     ("output", None), ("record", None)}


def test_the_job_s_commands_pass_on_the_page_s_claims_and_report_every_claim(job):
    for command in _lines("run"):
        done = _sh(command, job)
        assert done.returncode == 0, (command, done.stdout, done.stderr)
    cases = ET.parse(job / "proofs-report.xml").getroot().iter("testcase")
    assert {c.get("name") for c in cases} == {"variance_complex", "variance_real", "mean_complex"}


def test_a_changed_verdict_fails_as_the_page_shows_and_record_makes_it_current(job):
    (job / "proofs" / "mean.toml").write_text(_block("file", "proofs/mean.toml"))
    pytest_line = _lines("run")[0]
    done = _sh(pytest_line, job)
    assert done.returncode == 1, done.stdout + done.stderr
    shown = _lines("output")
    assert shown[-1].startswith("=") and " 1 failed, 3 passed in " in shown[-1]
    printed = [line for line in done.stdout.splitlines() if "generated xml file" not in line]  # a temporary path
    start = printed.index(shown[0])
    assert printed[start:start + len(shown) - 1] == shown[:-1]  # all but the line with the time
    assert " 1 failed, 3 passed in " in printed[start + len(shown) - 1]

    git = ["git", "-c", "user.name=ci", "-c", "user.email=ci@example.invalid"]
    subprocess.run(["git", "init", "-q"], cwd=job, check=True)
    subprocess.run(git + ["add", "."], cwd=job, check=True)
    subprocess.run(git + ["commit", "-q", "-m", "claims"], cwd=job, check=True)
    done = _sh("set -e\n" + _block("record"), job)
    assert done.returncode == 0, done.stdout + done.stderr
    assert '-expected_verdict = "exact"\n' in done.stdout  # git diff of proofs/mean.toml
    assert '+expected_verdict = "exact under condition"\n' in done.stdout
    assert _sh(pytest_line, job).returncode == 0


def test_the_install_is_the_pinned_install_from_a_clone_with_an_extra_that_exists():
    install = _lines("install")
    assert install[0] == "python3 -m venv .venv"
    assert install[1] == ".venv/bin/pip install -q -c vendor/whitenoise-verify/constraints.txt " \
                         "'./vendor/whitenoise-verify[pytest]'"
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert any(d.startswith("pytest") for d in extras["pytest"])
    assert re.search(r"^pytest==", (ROOT / "constraints.txt").read_text(), re.MULTILINE)  # so -c pins it
    text = PAGE.read_text()
    assert "pip install whitenoise-verify" not in text and "pip install 'whitenoise-verify" not in text
    for _, _, body in _blocks():
        assert not re.search(r"<[A-Za-z_]+>", body), body  # no <owner>-style placeholders to fill in


def test_the_github_job_runs_the_install_and_the_commands_of_the_page():
    (job,) = yaml.safe_load(_block("github"))["jobs"].values()
    runs = [step["run"] for step in job["steps"] if "run" in step]
    assert runs == _lines("install") + _lines("run")


def test_the_local_pre_commit_hook_passes_on_good_claims_and_fails_on_a_changed_one(job):
    (repo,) = yaml.safe_load(_block("file", ".pre-commit-config.yaml"))["repos"]
    (hook,) = repo["hooks"]
    assert repo["repo"] == "local" and hook["language"] == "system"
    assert re.search(hook["files"], "proofs/claims.toml") and not re.search(hook["files"], "pyproject.toml")
    # pre-commit runs the entry with the staged files that match `files` appended
    assert _sh(f"{hook['entry']} proofs/claims.toml", job).returncode == 0
    (job / "proofs" / "mean.toml").write_text(_block("file", "proofs/mean.toml"))
    done = _sh(f"{hook['entry']} proofs/claims.toml proofs/mean.toml", job)
    assert done.returncode == 1 and "1 failed, 3 passed" in done.stdout


def test_the_repository_s_pre_commit_hook_runs_its_entry_on_the_files_it_selects(job):
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    assert {"id", "name", "entry", "language", "files"} <= set(hook) and hook["language"] == "python"
    assert re.search(hook["files"], "proofs/claims.toml") and not re.search(hook["files"], "pyproject.toml")
    command, *options = hook["entry"].split()
    assert shutil.which(command, path=str(BIN))  # pre-commit's environment has the same console script
    done = _sh(" ".join([f".venv/bin/{command}", *options, "proofs/claims.toml"]), job)
    assert done.returncode == 0 and "3 passed" in done.stdout, done.stdout

"""Ctrl-C, SIGTERM and a closed pipe, in a real subprocess: one line, the documented code, nothing left behind.

The subprocess runs the real command line with the slow parts replaced (the
document by a short one, pdflatex by a script that waits), so each test takes
about a second and the signal lands at a known point: inside the PDF build, or
between writing a hidden temporary file and renaming it.
"""

import os
import signal
import stat
import subprocess
import sys
import time

import pytest

from limits import Deadline, communicate, run, wait

PRELUDE = """
import os, sys, time
from whitenoise_verify.derivations import latex_document
latex_document.document = lambda tags="document", tick=None: ("\\\\documentclass{article}\\\\begin{document}x\\\\end{document}\\n",
                                      {"eq01.tex": "y\\n"})
"""
SLOW_RENAME = """
import whitenoise_verify.io.files as files
publish = files._publish
def slow_publish(temporary, path, *rest):
    open(os.environ["MARKER"], "w").write(temporary)
    time.sleep(30)
    publish(temporary, path, *rest)
files._publish = slow_publish
"""
RUN = """
from whitenoise_verify.commands.cli import main
raise SystemExit(main(sys.argv[1:]))
"""
FAKE_PDFLATEX = """#!/bin/sh
echo $$ > "$MARKER"
exec sleep 30
"""


@pytest.fixture
def sandbox(tmp_path):
    """A private TMPDIR, a fake pdflatex that waits on PATH, and where the subprocess says it has got to."""
    (tmp_path / "tmp").mkdir()
    (tmp_path / "bin").mkdir()
    engine = tmp_path / "bin" / "pdflatex"
    engine.write_text(FAKE_PDFLATEX)
    engine.chmod(engine.stat().st_mode | stat.S_IEXEC)
    marker = tmp_path / "marker"
    env = {**os.environ, "TMPDIR": str(tmp_path / "tmp"), "MARKER": str(marker),
           "PATH": f"{tmp_path / 'bin'}{os.pathsep}{os.environ['PATH']}"}
    return tmp_path, env, marker


def _start(script: str, argv: list[str], env: dict, marker) -> subprocess.Popen:
    process = subprocess.Popen([sys.executable, "-c", script, *argv], env=env, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = Deadline(60)
    while not (marker.exists() and marker.read_text().strip()):
        assert process.poll() is None, process.communicate()
        deadline.check("the subprocess, before reaching the point to interrupt,")
        time.sleep(0.05)
    return process


SIGNALS = [(signal.SIGINT, 130, "interrupted (SIGINT)"), (signal.SIGTERM, 143, "terminated (SIGTERM)")]


@pytest.mark.parametrize("signum,code,message", SIGNALS, ids=["SIGINT", "SIGTERM"])
def test_signal_during_the_pdf_build_removes_the_scratch_directory_and_stops_pdflatex(sandbox, signum, code, message):
    tmp_path, env, marker = sandbox
    out = tmp_path / "out"
    process = _start(PRELUDE + RUN, ["latex", "-o", str(out), "--pdf"], env, marker)
    assert [p.name[:17] for p in (tmp_path / "tmp").iterdir()] == ["whitenoise-latex-"]  # the build is under way
    engine_pid = int(marker.read_text())
    assert _running(engine_pid)
    process.send_signal(signum)
    stdout, stderr = communicate(process, 20, f"latex --pdf after {signal.Signals(signum).name}")
    assert process.returncode == code
    assert stderr.strip().splitlines() == [f"whitenoise-verify: {message}; temporary files removed"]
    assert list((tmp_path / "tmp").iterdir()) == []
    assert sorted(p.name for p in out.iterdir()) == ["derivation.tex", "eq01.tex"]  # no PDF, no hidden file
    assert not _running(engine_pid)  # the engine was killed, not left running


def _running(pid: int) -> bool:
    """Alive and not a zombie (after Ctrl-C subprocess kills its child but leaves the reaping to init)."""
    try:
        with open(f"/proc/{pid}/stat") as stat_file:
            return stat_file.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("signum,code,message", SIGNALS, ids=["SIGINT", "SIGTERM"])
def test_signal_between_temporary_and_rename_leaves_no_hidden_file(sandbox, signum, code, message):
    tmp_path, env, marker = sandbox
    out = tmp_path / "out"
    process = _start(PRELUDE + SLOW_RENAME + RUN, ["latex", "-o", str(out)], env, marker)
    temporary = marker.read_text()
    assert os.path.basename(temporary).startswith(".derivation.tex.") and os.path.exists(temporary)
    process.send_signal(signum)
    communicate(process, 20, f"latex after {signal.Signals(signum).name}")
    assert process.returncode == code
    assert list(out.iterdir()) == []


BIG_TABLE = """
import sys
import whitenoise_verify.derivations.report as report
row = report.Row(id="eq1", equation="1", section="1", statement="F = " + "x" * 200, rebuilt="F = y",
                 conditions="", verdict="exact", reason="holds", holds_under=("every real omega",),
                 expected_verdict="exact", expected_condition="every real omega", statement_latex="F",
                 rebuilt_latex="F", threshold=None, holds_exactly_on=[["any"]], holds_on="omega any real",
                 holds_on_latex="", limits=[], witnesses=[], classes_tried=8)
report.rows = lambda **kwargs: [row] * 3000   # far more than a pipe holds
"""


@pytest.mark.parametrize("argv", [["symbolic", "--json"], ["symbolic", "--verbose"]])
def test_closed_pipe_ends_quietly_with_141(argv, tmp_path):
    process = subprocess.Popen([sys.executable, "-c", BIG_TABLE + RUN, *argv], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    process.stdout.read(10)
    process.stdout.close()  # the reader goes away, as `| head -c 10` does
    stderr = process.stderr.read()
    assert wait(process, 60, "symbolic into a closed pipe") == 141
    assert stderr == b""


def test_head_reads_its_bytes_and_nothing_is_said(tmp_path):
    script = tmp_path / "big.py"
    script.write_text(BIG_TABLE + RUN)
    done = subprocess.run(f'"{sys.executable}" "{script}" symbolic --json | head -c 10', shell=True,
                          capture_output=True)
    assert done.stdout == b'{\n  "versions"'[:10] and done.stderr == b""


# --- SIGTERM with workers, --help/--version into a closed pipe, a closed stdout ------------------------------

def test_sigterm_to_montecarlo_with_workers_is_143_terminated_not_sigint():
    process = subprocess.Popen([sys.executable, "-m", "whitenoise_verify", "montecarlo", "--runs", "1e9",
                                "--workers", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = Deadline(60)
        while len(open(f"/proc/{process.pid}/task/{process.pid}/children").read().split()) < 2:
            deadline.check("montecarlo --workers 2, before its workers started,")
            assert process.poll() is None, "montecarlo ended before its workers started"
            time.sleep(0.1)
        time.sleep(0.5)  # blocks in flight
        process.send_signal(signal.SIGTERM)
        _, stderr = communicate(process, 20, "montecarlo --workers 2 after SIGTERM")
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 143
    assert stderr.strip().splitlines()[-1] == "whitenoise-verify: terminated (SIGTERM); temporary files removed"
    assert "SIGINT" not in stderr and "Traceback" not in stderr


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["check", "--help"], ["surface-rings", "--help"]])
def test_help_and_version_into_a_closed_pipe_are_141(argv):
    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader is gone before anything is written
    try:
        done = run([sys.executable, "-m", "whitenoise_verify", *argv], 60, stdout=write_end, stderr=subprocess.PIPE)
    finally:
        os.close(write_end)
    assert done.returncode == 141 and done.stderr == b""


@pytest.mark.parametrize("argv", [["--version"], ["torus", "0.3", "0.3"], ["symbolic", "--json"]])
def test_a_closed_stdout_is_one_line_and_exit_3_never_a_traceback(argv):
    done = run([sys.executable, "-m", "whitenoise_verify", *argv], 60, stdout=subprocess.DEVNULL,
               stderr=subprocess.PIPE, text=True, close_fds=True, preexec_fn=lambda: os.close(1))
    assert done.returncode == 3
    assert done.stderr.strip().splitlines() == [
        "whitenoise-verify: error: standard output is closed (>&-): nothing can be printed; redirect it, "
        "e.g. >/dev/null, to discard it"]

"""Run many command lines as real processes, cheaply: fork each from one warm interpreter, with limits.

``python hostile_driver.py CASES.json RESULTS.json`` reads a list of cases ({"id", "argv",
"cwd", "tmp", "cpu_seconds", "seconds", "memory"}), and for each forks a child that moves into
the case's own working directory, points TMPDIR (and ``tempfile``) at the case's own temporary
directory, sets its address-space limit (``RLIMIT_AS``, what ``prlimit --as`` sets), its CPU
time limit (``RLIMIT_CPU``: SIGXCPU at ``cpu_seconds``, the bound on a case's work, which the
machine's load does not move) and a wall-clock alarm of ``seconds`` (a generous bound for a
case that waits without working; its default action kills the child), sends stdout and
stderr to files, runs the command line (``whitenoise_verify.commands.cli.main``) and exits
with its code.  Two children run at a time.  The results (code, or the signal that ended the
child, stdout, stderr, seconds, the load when it ended) are written as JSON.  The tests run this driver itself under
``timeout`` and ``prlimit`` (tests/test_hostile_table.py).

Forking from a warm interpreter skips the 1-3 s of start-up and imports that a fresh
``python -m whitenoise_verify`` spends on every case; each case is still its own process,
with its own exit code, limits, files and signals.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import sys
import tempfile
import time

PARALLEL = 2


def _warm() -> None:
    """Import what the commands import, so that no child pays for it."""
    import numpy  # noqa: F401
    import sympy  # noqa: F401

    from whitenoise_verify.commands import cli  # noqa: F401
    from whitenoise_verify.derivations.statements import grammar

    grammar.parser()
    # the claims' module-level forms (1.3 s), the report and LaTeX layers, the campaign and figures:
    # imports only, so every case still derives, caches and reads as a fresh process does
    for module in ("whitenoise_verify.derivations.claims", "whitenoise_verify.derivations.report",
                   "whitenoise_verify.derivations.statements.claim", "whitenoise_verify.derivations.latex_document",
                   "whitenoise_verify.numeric.montecarlo.campaign", "whitenoise_verify.numeric.plots.figures",
                   "scipy.sparse.linalg", "igl", "threadpoolctl", "tqdm", "matplotlib"):
        try:
            __import__(module)
        except ImportError:
            pass


def _child(case: dict) -> None:
    code = 70
    try:
        os.chdir(case["cwd"])
        os.environ["TMPDIR"] = case["tmp"]
        tempfile.tempdir = case["tmp"]
        resource.setrlimit(resource.RLIMIT_AS, (case["memory"], case["memory"]))
        resource.setrlimit(resource.RLIMIT_CPU, (case["cpu_seconds"], case["cpu_seconds"] + 5))
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.alarm(case["seconds"])
        out = os.open(os.path.join(case["tmp"], "..", "stdout"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        err = os.open(os.path.join(case["tmp"], "..", "stderr"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        os.dup2(out, 1)
        os.dup2(err, 2)
        from whitenoise_verify.commands.cli import main

        try:
            code = main(case["argv"])
        except SystemExit as ending:  # --help, --version
            code = ending.code if isinstance(ending.code, int) else 2
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(code)


def _result(case: dict, status: int, seconds: float) -> dict:
    base = os.path.join(case["tmp"], "..")
    texts = {}
    for name in ("stdout", "stderr"):
        try:
            with open(os.path.join(base, name), errors="replace") as handle:
                texts[name] = handle.read(200_000)
        except FileNotFoundError:
            texts[name] = ""
    ended = os.WTERMSIG(status) if os.WIFSIGNALED(status) else None
    return {"id": case["id"], "code": os.WEXITSTATUS(status) if ended is None else None, "signal": ended,
            "seconds": seconds, "load": os.getloadavg()[0], "cpu_bound": case["cpu_seconds"],
            "wall_bound": case["seconds"], **texts}


def run(cases: list[dict]) -> list[dict]:
    _warm()
    sys.stdout.flush()
    sys.stderr.flush()
    pending, running, results = list(reversed(cases)), {}, []
    while pending or running:
        while pending and len(running) < PARALLEL:
            case = pending.pop()
            pid = os.fork()
            if pid == 0:
                _child(case)
            running[pid] = (case, time.monotonic())
        pid, status = os.wait()
        case, start = running.pop(pid)
        results.append(_result(case, status, time.monotonic() - start))
    return results


if __name__ == "__main__":
    with open(sys.argv[1]) as handle:
        cases = json.load(handle)
    with open(sys.argv[2], "w") as handle:
        json.dump(run(cases), handle)

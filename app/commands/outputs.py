"""The PDF build of derivation.tex (the atomic writers live in ``whitenoise_verify.io``)."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from whitenoise_verify.io.exits import EnvironmentFailure
from whitenoise_verify.io.files import OutputError, output_directory, save_figure_atomic, write_atomic

__all__ = ["OutputError", "build_pdf", "latex_engine", "output_directory", "save_figure_atomic", "write_atomic"]


def latex_engine() -> list[str] | None:
    """The command that builds a PDF here: pdflatex, else latexmk, else None."""
    if shutil.which("pdflatex"):
        return ["pdflatex", "-halt-on-error", "-interaction=nonstopmode"]
    if shutil.which("latexmk"):
        return ["latexmk", "-pdf", "-halt-on-error", "-interaction=nonstopmode"]
    return None


def _remove_stale(pdf: Path, tex: Path) -> str:
    """An older PDF beside the new .tex would pass for its build: remove it, and say so."""
    if not pdf.exists():
        return ""
    pdf.unlink()
    return f"; the older {pdf.name} there was removed, as it no longer matches {tex.name}"


def _run_to_the_end(argv: list[str], cwd: str) -> subprocess.CompletedProcess:
    """subprocess.run, but an interrupted run kills the child and waits until it has ended.

    run's own handler waits only 0.25 s after Ctrl-C, and a signal that comes while Popen is still
    starting the child (the child may already run; on a loaded machine that lasts) leaves no Popen
    to kill: both left the engine running after we had ended.  So SIGINT and SIGTERM wait, blocked,
    until the child is known (the child itself starts with the mask we had).
    """
    import signal

    interrupts = {signal.SIGINT, signal.SIGTERM}
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, interrupts)
    try:
        process = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   preexec_fn=lambda: signal.pthread_sigmask(signal.SIG_SETMASK, mask))
    except BaseException:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        raise
    try:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a signal that came meanwhile is handled here
        stdout, stderr = process.communicate()
    except BaseException:
        process.kill()
        process.wait()  # SIGKILL cannot be ignored: this ends as soon as the child is scheduled
        raise
    return subprocess.CompletedProcess(argv, process.returncode, stdout, stderr)


def build_pdf(tex: Path) -> tuple[Path, str]:
    """Compile ``tex`` in a scratch directory and move the PDF beside it: (pdf, pdflatex's page line).

    Raises EnvironmentFailure (exit 3) when no TeX engine is installed or it fails; the
    .tex files are kept, and an older PDF of the same name is removed.
    """
    pdf = tex.with_suffix(".pdf")
    engine = latex_engine()
    if engine is None:
        raise EnvironmentFailure("neither pdflatex nor latexmk is installed, so no PDF was built "
                                 "(Debian: apt-get install texlive-latex-base); the .tex files are written"
                                 + _remove_stale(pdf, tex))
    # The scratch directory goes on Ctrl-C and on SIGTERM (exits.sigterm_raises), and the engine is
    # killed and waited for, so nothing of the build outlives the command.
    with tempfile.TemporaryDirectory(prefix="whitenoise-latex-") as scratch:
        shutil.copy(tex, scratch)
        done = _run_to_the_end([*engine, tex.name], scratch)
        built = Path(scratch) / (tex.stem + ".pdf")
        if done.returncode != 0 or not built.exists():
            errors = [line for line in done.stdout.splitlines() if line.startswith("!")]
            raise EnvironmentFailure(f"{engine[0]} failed on {tex.name}: {errors[0] if errors else 'see its log'}; "
                                     f"the .tex files are written" + _remove_stale(pdf, tex))
        write_atomic(pdf, built.read_bytes())
        log = (Path(scratch) / (tex.stem + ".log")).read_text(errors="replace")
        pages = next((line for line in log.splitlines() if line.startswith("Output written")), "")
    return pdf, pages

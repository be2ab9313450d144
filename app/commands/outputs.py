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
    # The scratch directory goes on Ctrl-C and on SIGTERM (exits.sigterm_raises), and subprocess.run
    # kills the engine when interrupted, so nothing of the build outlives the command.
    with tempfile.TemporaryDirectory(prefix="whitenoise-latex-") as scratch:
        shutil.copy(tex, scratch)
        done = subprocess.run([*engine, tex.name], cwd=scratch, capture_output=True, text=True)
        built = Path(scratch) / (tex.stem + ".pdf")
        if done.returncode != 0 or not built.exists():
            errors = [line for line in done.stdout.splitlines() if line.startswith("!")]
            raise EnvironmentFailure(f"{engine[0]} failed on {tex.name}: {errors[0] if errors else 'see its log'}; "
                                     f"the .tex files are written" + _remove_stale(pdf, tex))
        write_atomic(pdf, built.read_bytes())
        log = (Path(scratch) / (tex.stem + ".log")).read_text(errors="replace")
        pages = next((line for line in log.splitlines() if line.startswith("Output written")), "")
    return pdf, pages

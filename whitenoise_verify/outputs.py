"""The PDF build of derivation.tex (the atomic writers live in ``whitenoise_io``)."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from whitenoise_io.files import OutputError, output_directory, save_figure_atomic, write_atomic

__all__ = ["OutputError", "build_pdf", "latex_engine", "output_directory", "save_figure_atomic", "write_atomic"]


def latex_engine() -> list[str] | None:
    """The command that builds a PDF here: pdflatex, else latexmk, else None."""
    if shutil.which("pdflatex"):
        return ["pdflatex", "-halt-on-error", "-interaction=nonstopmode"]
    if shutil.which("latexmk"):
        return ["latexmk", "-pdf", "-halt-on-error", "-interaction=nonstopmode"]
    return None


def build_pdf(tex: Path) -> tuple[Path | None, str]:
    """Compile ``tex`` in a scratch directory and move the PDF beside it; (pdf or None, message)."""
    engine = latex_engine()
    if engine is None:
        return None, ("neither pdflatex nor latexmk is installed, so no PDF was built "
                      "(Debian: apt-get install texlive-latex-base); the .tex files are written")
    with tempfile.TemporaryDirectory(prefix="whitenoise-latex-") as scratch:
        shutil.copy(tex, scratch)
        done = subprocess.run([*engine, tex.name], cwd=scratch, capture_output=True, text=True)
        built = Path(scratch) / (tex.stem + ".pdf")
        if done.returncode != 0 or not built.exists():
            errors = [line for line in done.stdout.splitlines() if line.startswith("!")]
            return None, f"{engine[0]} failed on {tex.name}: {errors[0] if errors else 'see its log'}"
        pdf = write_atomic(tex.with_suffix(".pdf"), built.read_bytes())
        log = (Path(scratch) / (tex.stem + ".log")).read_text(errors="replace")
        pages = next((line for line in log.splitlines() if line.startswith("Output written")), "")
    return pdf, pages

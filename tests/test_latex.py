"""LaTeX of every formula, the PDF build, the figures, and atomic output."""

import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from whitenoise_verify.derivations import claims
from whitenoise_verify.derivations.latex import document, latex, snippet_name, text
from whitenoise_verify.commands import outputs
from whitenoise_verify.commands.cli import main


@pytest.fixture(scope="module")
def built():
    return document()


def test_every_numbered_equation_is_tagged_once(built):
    tex, _ = built
    tags = re.findall(r"\\tag\{(\d+)\}", tex)
    assert sorted(map(int, tags)) == list(range(1, 20))


def test_every_claim_has_a_section_a_snippet_and_a_table_row(built):
    tex, snippets = built
    for claim in claims():
        assert snippet_name(claim.id) in snippets
        assert f"\\texttt{{{text(claim.id)}}}" in tex
    assert {f"eq{k:02d}.tex" for k in range(1, 20)} <= set(snippets)
    assert "verdicts.tex" in snippets and snippets["verdicts.tex"].count("\\\\") == len(claims()) + 1


def test_formulas_are_sympy_latex_of_the_checked_expressions(built):
    tex, _ = built
    by_id = {c.id: c for c in claims()}
    assert latex(by_id["eq6"].statement.rhs) in tex
    assert latex(by_id["eq6"].rebuilt().rhs) in tex
    assert "\\operatorname{sinc}" not in latex(by_id["eq8"].rebuilt().rhs)  # abbreviated to s_k
    assert "s_{1}" in latex(by_id["eq8"].rebuilt().rhs)


@pytest.mark.parametrize("plain,typeset", [
    ("omega != 0", r"$\omega$ $\neq$ 0"),
    ("N -> oo", r"N $\to$ $\infty$"),
    ("a_b {c} 50% #1 &", r"a\_b \{c\} 50\% \#1 \&"),
    ("|F|^2", r"$|$F$|$\^{}2"),
    ("zoom boomega", "zoom boomega"),
])
def test_text_escaping(plain, typeset):
    assert text(plain) == typeset


def _pdf_or_skip():
    if outputs.latex_engine() is None:
        if os.environ.get("CI"):
            pytest.fail("CI must compile the LaTeX: .ci/run installs texlive-latex-base")
        pytest.skip("pdflatex is not installed here (Debian: texlive-latex-base); CI installs it")


def test_latex_command_compiles_a_pdf_with_every_equation(tmp_path, capsys):
    _pdf_or_skip()
    assert main(["latex", "-o", str(tmp_path), "--pdf"]) == 0
    pdf = tmp_path / "derivation.pdf"
    assert pdf.exists() and pdf.read_bytes().startswith(b"%PDF")
    pages = int(re.search(r"\((\d+) pages", capsys.readouterr().out).group(1))
    assert pages >= 8
    assert not list(tmp_path.glob(".*.part"))
    # The snippets go into a paper as the README says: \input them under amsmath.
    paper = tmp_path / "paper.tex"
    paper.write_text("\\documentclass{article}\\usepackage{amsmath,amssymb,longtable}\\begin{document}\n"
                     "\\input{eq05}\\input{eq17}\\input{verdicts}\n\\end{document}\n")
    done = subprocess.run(["pdflatex", "-halt-on-error", "-interaction=nonstopmode", "paper.tex"],
                          cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:]


@pytest.fixture
def short_document(monkeypatch):
    """The latex command's output without the 10 s of building the real document."""
    from whitenoise_verify.derivations import latex

    monkeypatch.setattr(latex, "document", lambda: ("\\documentclass{article}", {"eq01.tex": "x"}))


def test_pdf_request_without_tex_is_exit_3_and_removes_an_older_pdf(tmp_path, monkeypatch, capsys, short_document):
    (tmp_path / "derivation.pdf").write_bytes(b"%PDF of an older derivation.tex")
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert main(["latex", "-o", str(tmp_path), "--pdf"]) == 3
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "neither pdflatex nor latexmk is installed" in err
    assert "the older derivation.pdf there was removed, as it no longer matches derivation.tex" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["derivation.tex", "eq01.tex"]


def test_failing_pdflatex_is_exit_3_with_its_error_line(tmp_path, monkeypatch, capsys, short_document):
    engine = tmp_path / "bin" / "pdflatex"
    engine.parent.mkdir()
    engine.write_text("#!/bin/sh\necho '! Undefined control sequence.'\nexit 1\n")
    engine.chmod(0o755)
    monkeypatch.setenv("PATH", f"{engine.parent}{os.pathsep}{os.environ['PATH']}")
    out = tmp_path / "out"
    out.mkdir()
    (out / "derivation.pdf").write_bytes(b"%PDF older")
    assert main(["latex", "-o", str(out), "--pdf"]) == 3
    line, = capsys.readouterr().err.strip().splitlines()
    assert "pdflatex failed on derivation.tex: ! Undefined control sequence.;" in line
    assert "the older derivation.pdf there was removed" in line
    assert sorted(p.name for p in out.iterdir()) == ["derivation.tex", "eq01.tex"]


def test_interrupted_write_leaves_nothing_half_written(tmp_path, monkeypatch):
    target = tmp_path / "derivation.tex"

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        outputs.write_atomic(target, "x" * 10_000)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["latex", "plot"])
def test_unwritable_output_is_one_line_exit_2(tmp_path, command):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", command, "-o", str(blocker / "out")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "is not a writable directory" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr


@pytest.fixture(scope="module")
def spectrum():
    from whitenoise_verify.numeric.plots.figures import spectrum_figure

    return spectrum_figure(seed=0)


def test_spectrum_figure_shows_points_on_the_exact_curves_and_the_document_levels(spectrum):
    for ax in spectrum.axes:
        assert ax.get_xlabel() in ("", "frequency omega") and ax.get_ylabel()
        assert ax.get_legend() is not None
    legends = " ".join(t.get_text() for ax in spectrum.axes for t in ax.get_legend().get_texts())
    assert "-10 dB" in legends and "-7 dB" in legends and "1.0 line" in legends
    aniso = spectrum.axes[2]  # complex basis, anisotropy in dB
    lines = {line.get_label(): line for line in aniso.get_lines()}
    points, curve = lines["Monte Carlo, K = 10"], lines["exact, K = 10"]
    expected = np.interp(points.get_xdata(), curve.get_xdata(), curve.get_ydata())
    far = points.get_xdata() > 2  # beyond the low-frequency dips, where the curve is smooth
    assert np.median(np.abs(points.get_ydata()[far] - expected[far])) < 0.6  # dB; 400 repetitions
    assert "seed 0" in " ".join(t.get_text() for t in spectrum.texts)


def test_plot_command_writes_png_and_pdf(tmp_path):
    assert main(["plot", "-o", str(tmp_path)]) == 0
    for name in ("radial-mean-anisotropy", "sufficiently-large-omega"):
        assert (tmp_path / f"{name}.png").read_bytes().startswith(b"\x89PNG")
        assert (tmp_path / f"{name}.pdf").read_bytes().startswith(b"%PDF")
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]

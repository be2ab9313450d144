"""LaTeX of every formula, the snippets a paper inputs, the PDF build, the figures, and atomic output."""

import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from whitenoise_verify.derivations import claims, latex_notation
from whitenoise_verify.derivations.latex import latex, snippet_latex, snippet_name
from whitenoise_verify.derivations.latex_document import document
from whitenoise_verify.derivations.prose import latex_prose
from whitenoise_verify import check
from whitenoise_verify.commands import outputs
from whitenoise_verify.commands.cli import main


@pytest.fixture(scope="module")
def built():
    return document()


@pytest.fixture(scope="module")
def untagged():
    return document("none")


def test_every_numbered_equation_is_tagged_once(built):
    tex, _ = built
    tags = re.findall(r"\\tag\{(\d+)\}", tex)
    assert sorted(map(int, tags)) == list(range(1, 20))


def test_tags_none_leaves_the_numbers_to_the_paper(untagged):
    tex, files = untagged
    assert r"\tag{" not in tex and not any(r"\tag{" in body for body in files.values())
    assert r"\label{wv:eq19:printed}" in files["eq19.tex"]  # still numbered, by the paper's counter


def test_every_claim_has_two_snippets_a_section_and_a_table_row(built):
    tex, files = built
    for claim in claims():
        assert snippet_name(claim.id) in files and snippet_name(claim.id, "formula") in files
        assert claim.id.replace("_", r"\_\allowbreak{}") in tex
    assert {f"eq{k:02d}.formula.tex" for k in range(1, 20)} <= set(files)
    assert files["verdicts.tex"].count("\\\\") == len(claims()) + 1
    assert "whitenoise-verify.sty" in files


def test_a_formula_snippet_is_one_labelled_equation_and_nothing_else(built):
    _, files = built
    for claim in claims():
        body = files[snippet_name(claim.id, "formula")]
        code = "\n".join(line for line in body.splitlines() if not line.startswith("%"))
        assert code.startswith(r"\begin{equation}\label{wv:" + claim.id + "}") and code.endswith(r"\end{equation}")
        assert code.count(r"\begin{equation}") == 1 and r"\tag" not in code, claim.id
        assert not re.search(r"\\(noindent|textit|textbf|paragraph)", code), claim.id


def test_formulas_are_sympy_latex_of_the_checked_expressions(built):
    _, files = built
    by_id = {c.id: c for c in claims()}
    assert snippet_latex(by_id["eq6"].statement.rhs) in files["eq06.tex"]
    assert "\\operatorname{sinc}" not in latex(by_id["eq8"].rebuilt().rhs)  # abbreviated to s_k
    assert "s_{1}" in latex(by_id["eq8"].rebuilt().rhs) and r"\wvs{1}" in snippet_latex(by_id["eq8"].rebuilt().rhs)


def test_eq19_is_printed_as_the_documents_terms_plus_the_residual_by_powers_of_N(built):
    _, files = built
    body = files["eq19.formula.tex"]
    assert r"\Var P(\omega)\wvbasis{r} &= 2 - \frac{3}{2 N} - 8 N \wvs{2}^{2}" in body
    assert r"\frac{1}{6 N}" in body or r"{6 N}" in body


def test_the_style_file_defines_every_macro_the_snippets_use(built):
    _, files = built
    used = {m for name, body in files.items() if name.endswith(".tex") for m in re.findall(r"\\(wv[a-z]+|sinc|Var|E)\b", body)}
    defined = {name[1:] for name, *_ in (*latex_notation.PROVIDED, *latex_notation.OWN)}
    assert used <= defined and {"sinc", "Var", "E", "wvs", "wvbasis"} <= used
    sty = files["whitenoise-verify.sty"]
    assert r"\ProvidesPackage{whitenoise-verify}" in sty and r"\providecommand{\E}" in sty


@pytest.mark.parametrize("plain,typeset", [
    ("omega != 0", r"$\omega \neq 0$"),
    ("as N -> oo", r"as $N \to \infty$"),
    ("S_m ~ 3 and R_m = 1", r"$S_m \sim 3$ and $R_m = 1$"),
    ("omega_1 = 3/10, omega_2 = 1/2", r"$\omega_1 = 3/10, \omega_2 = 1/2$"),
    ("a_b {c} 50% #1 &", r"a\_b \{c\} 50\% \#1 \&"),
    ("|F|^2", r"$|F|^2$"),
    ("zoom boomega", "zoom boomega"),
    ("the induction's base case, Eq. 6", "the induction's base case, Eq. 6"),
    ("off by 0.0103 (N -> oo for 2 omega a nonzero integer), within +-0.5",
     r"off by 0.0103 ($N \to \infty$ for $2\omega$ a nonzero integer), within $\pm0.5$"),
    ("left side (0.891007 - 0.45399j)", r"left side $(0.891007 - 0.45399\,i)$"),
    ('"the same with Eq. 5"', "``the same with Eq. 5''"),
])
def test_prose_becomes_text_with_its_formulas_as_math(plain, typeset):
    assert latex_prose(plain) == typeset


def test_a_set_in_running_text_is_math_per_alternative_with_its_words_as_text(built):
    # One math run for "N = 1 or ... or at each N ... (not solved)" is wider than a table cell and cannot break.
    from whitenoise_verify.derivations.latex import inline_set

    var = check("Var[P] = 1 - 1/N").set.latex
    assert inline_set(var) == (r"$\omega \in \mathbb{R},\ N = 1$ or $\omega \in \left(\mathbb{Z}\setminus\{0\}\right)$ "
                               r"or at each $N$ possibly isolated $\omega$ where a relation between $\omega$ and $N$ "
                               r"holds (not solved)")
    roots = check("E[P] = 1 + (N-1)/2").set.latex
    assert inline_set(roots).endswith(r"$\omega \approx -0.442946, 0.442946$ where "
                                      r"$\operatorname{sinc}^{2}{\left(\pi \omega \right)} = \frac{1}{2}$")
    assert inline_set(r"\omega \neq 0") == r"$\omega \neq 0$"
    tex, _ = built
    assert not re.search(r"\$[^$]*\\text\{at each", tex)  # no relation's words left inside math


def test_no_verdict_word_is_repeated_and_the_documents_prose_is_math(built):
    tex, _ = built
    assert "false as written. false as written" not in tex.lower()
    assert r"\~{}" not in tex and r"S\_m" not in tex
    assert r"$S_m \sim 3$ and $R_m = 1$" in tex
    assert r"omega\_1" not in tex and "omega_1" not in tex.replace(r"\omega_1", "")


def test_the_summary_comes_first_and_counts_the_verdicts(built):
    from whitenoise_verify.derivations import report, summary

    tex, _ = built
    first = tex.index(r"\section*{Summary")
    assert first < tex.index(r"\section*{All verdicts}") < tex.index(r"\section*{The derivation, step by step}")
    counted = summary.counts(summary.document_rows(report.rows()))
    part = tex[first:tex.index(r"\section*{All verdicts}")]
    for verdict, n in counted.items():
        if n:
            assert f"{n} & {verdict} &" in part
    assert "1 false statement that matters: Eq. 13" in part


def _pdf_or_skip():
    if outputs.latex_engine() is None:
        if os.environ.get("CI"):
            pytest.fail("CI must compile the LaTeX: .ci/run installs texlive-latex-base")
        pytest.skip("pdflatex is not installed here (Debian: texlive-latex-base); CI installs it")


def _pdflatex(directory, name: str) -> str:
    done = subprocess.run(["pdflatex", "-halt-on-error", "-interaction=nonstopmode", name], cwd=directory,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:]
    return (directory / name.replace(".tex", ".log")).read_text(errors="replace")


def test_latex_command_compiles_a_pdf_whose_first_page_is_the_summary(tmp_path, capsys):
    _pdf_or_skip()
    assert main(["latex", "-o", str(tmp_path), "--pdf"]) == 0
    pdf = tmp_path / "derivation.pdf"
    assert pdf.exists() and pdf.read_bytes().startswith(b"%PDF")
    pages = int(re.search(r"\((\d+) pages", capsys.readouterr().out).group(1))
    assert pages >= 8
    assert not list(tmp_path.glob(".*.part"))
    # Built again here to read its log and aux: nothing is wider than the page, the summary is page 1.
    tex = (tmp_path / "derivation.tex").read_text()
    probe = tmp_path / "probe"
    probe.mkdir()
    marked = tex.replace(r"\clearpage" + "\n" + r"\section*{All verdicts}",
                         r"\label{wv:summary-end}\clearpage" + "\n" + r"\section*{All verdicts}\label{wv:table}", 1)
    (probe / "derivation.tex").write_text(marked)
    log = _pdflatex(probe, "derivation.tex")
    assert "Overfull \\hbox" not in log, re.findall(r"Overfull \\hbox.*", log)[:5]
    aux = (probe / "derivation.aux").read_text()
    assert re.search(r"\\newlabel\{wv:summary-end\}\{\{[^}]*\}\{1\}", aux)  # the summary ends on page 1
    assert re.search(r"\\newlabel\{wv:table\}\{\{[^}]*\}\{2\}", aux)  # the verdict table starts on page 2


def test_every_snippet_compiles_in_a_minimal_article_with_the_style_file(tmp_path):
    """What docs/latex.md tells an author: \\usepackage{whitenoise-verify}, then \\input any snippet."""
    _pdf_or_skip()
    assert main(["latex", "-o", str(tmp_path)]) == 0
    formulas = sorted(p.name[:-4] for p in tmp_path.glob("*.formula.tex"))
    assert len(formulas) == len(claims())
    paper = tmp_path / "paper.tex"
    paper.write_text("\\documentclass{article}\n\\usepackage{whitenoise-verify}\n\\begin{document}\n"
                     "The real basis' variance is not 2 but, exactly,\n"
                     + "".join(f"\\input{{{name}}}\n" for name in formulas)
                     + "\\wvnotation; (\\ref{wv:eq19}) tends to 2 only as $N \\to \\infty$.\n\\end{document}\n")
    log = _pdflatex(tmp_path, "paper.tex")
    _pdflatex(tmp_path, "paper.tex")  # the second run resolves \ref
    assert "Overfull \\hbox" not in log, re.findall(r"Overfull \\hbox.*", log)[:5]
    assert "undefined" not in _pdflatex(tmp_path, "paper.tex").lower()
    annotated = tmp_path / "annotated.tex"
    annotated.write_text("\\documentclass{article}\n\\usepackage[sinc]{whitenoise-verify}\n\\begin{document}\n"
                         + "".join(f"\\input{{{snippet_name(c.id)[:-4]}}}\n" for c in claims())
                         + "\\input{verdicts}\n\\end{document}\n")
    _pdflatex(tmp_path, "annotated.tex")


@pytest.fixture
def short_document(monkeypatch):
    """The latex command's output without the seconds of building the real document."""
    from whitenoise_verify.derivations import latex_document

    monkeypatch.setattr(latex_document, "document",
                        lambda tags="document", tick=None: ("\\documentclass{article}", {"eq01.tex": "x"}))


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
        assert ax.get_xlabel() in ("", r"frequency $\omega$") and ax.get_ylabel()
        assert ax.get_legend() is not None
    legends = " ".join(t.get_text() for ax in spectrum.axes for t in ax.get_legend().get_texts())
    assert "-10 dB" in legends and "-7 dB" in legends and "1.0 line" in legends
    aniso = spectrum.axes[2]  # complex basis, anisotropy in dB
    lines = {line.get_label(): line for line in aniso.get_lines()}
    points, curve = lines["Monte Carlo, $K = 10$"], lines["exact, $K = 10$"]
    expected = np.interp(points.get_xdata(), curve.get_xdata(), curve.get_ydata())
    far = points.get_xdata() > 2  # beyond the low-frequency dips, where the curve is smooth
    assert np.median(np.abs(points.get_ydata()[far] - expected[far])) < 0.6  # dB; 400 repetitions
    assert "seed 0" in " ".join(t.get_text() for t in spectrum.texts)


def test_plot_command_writes_every_figure_with_a_progress_bar_that_ends_full(tmp_path, progress_bars):
    bars = progress_bars
    assert main(["plot", "-o", str(tmp_path / "new" / "dir")]) == 0  # the directory is made, as latex -o does
    out = tmp_path / "new" / "dir"
    for name in ("radial-mean-anisotropy", "sufficiently-large-omega", "sphere-per-degree", "torus-rings"):
        assert (out / f"{name}.png").read_bytes().startswith(b"\x89PNG")
        assert (out / f"{name}.pdf").read_bytes().startswith(b"%PDF")
    assert not [p for p in out.iterdir() if p.name.startswith(".")]
    (bar,) = bars
    assert bar.n == bar.total > 10

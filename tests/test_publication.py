"""Issue 19's own checks: the scientific verdict, reports within 100 columns, figure options, output paths.

(The snippets, the PDF and the printed forms are in test_latex.py and test_forms.py.)
"""

import json
import re
import subprocess
import sys
from importlib import resources

import pytest

from whitenoise_verify.derivations import claims, report, summary
from whitenoise_verify.commands import columns, symbolic_report
from whitenoise_verify.commands.cli import main


@pytest.fixture(scope="module")
def rows():
    return report.rows()


# --- the scientific verdict, computed from the verdicts ----------------------------------


def test_the_counts_are_the_recorded_verdicts_counted(rows):
    """An independent route: the hand-reviewed record, counted, against the counts of the computed rows."""
    record = json.loads(resources.files("whitenoise_verify.derivations.claims")
                        .joinpath("expected_verdicts.json").read_text())
    mine = [c.id for c in claims() if c.section in summary.DOCUMENT_SECTIONS]
    recorded = {v: sum(record[i]["verdict"] == v for i in mine) for v in summary.ORDER}
    assert summary.counts(summary.document_rows(rows)) == recorded
    assert sum(recorded.values()) == len(mine) == 37
    line = summary.count_line(rows)
    assert line.startswith(f"The document's {len(mine)} statements: {recorded['exact']} exact, ")
    assert f"{recorded['false as written']} false as written" in line


def test_only_the_false_statement_whose_error_reaches_P_matters(rows):
    found = summary.false_statements(rows)
    assert [r.id for r in found.matter] == ["eq13"]
    assert [r.id for r in found.conjugated] == ["eq1", "eq2"]
    assert summary.false_line(rows).startswith("1 false statement that matters: Eq. 13, at m = 0, n = 0: left side 2")


def test_a_statement_off_by_more_than_a_conjugation_is_not_excused(monkeypatch):
    import dataclasses

    import sympy as sp

    eq1 = next(c for c in claims() if c.id == "eq1")
    lhs, rhs = eq1.sides()
    wrong = dataclasses.replace(eq1, id="eq1_wrong", statement=sp.Eq(eq1.statement.lhs, 2 * eq1.statement.rhs))
    monkeypatch.setattr(summary, "_claim", lambda claim_id: wrong if claim_id == "eq1_wrong" else eq1)
    assert summary.conjugation_only("eq1") and not summary.conjugation_only("eq1_wrong")


def test_the_symbolic_report_ends_with_the_science_then_the_regression_line(rows):
    text = symbolic_report.text(rows)
    lines = text.splitlines()
    assert lines[-1] == f"{len(rows)} of {len(rows)} verdicts as recorded"
    science = "\n".join(lines[-6:-1])
    assert "The document's 37 statements: 10 exact, 16 exact under condition, 7 asymptotic only" in \
        science.replace("\n    ", " ")
    assert "1 false statement that matters: Eq. 13" in science


def test_the_docs_show_the_scientific_verdict_as_it_is_printed(rows):
    from pathlib import Path

    docs = (Path(__file__).resolve().parent.parent / "docs" / "latex.md").read_text()
    assert symbolic_report.science_lines(rows) in docs


def test_every_report_line_fits_100_columns_and_wide_gives_one_line_per_claim(rows):
    for verbose in (False, True):
        text = symbolic_report.text(rows, verbose=verbose)
        assert max(len(line) for line in text.splitlines()) <= columns.WIDTH
    wide = symbolic_report.summary_table(rows, width=None).splitlines()
    assert len(wide) == len(rows) + 2 and max(len(line) for line in wide) > columns.WIDTH


def test_monte_carlo_text_fits_100_columns_and_wide_keeps_a_check_per_line():
    from whitenoise_verify.numeric.montecarlo.campaign import run_campaign
    from whitenoise_verify.commands.montecarlo_report import text

    result = run_campaign(seed=1, base_runs=30, beyond=False)
    for verbose in (False, True):
        assert max(len(line) for line in text(result, verbose=verbose).splitlines()) <= columns.WIDTH
    wide = text(result, verbose=True, width=None).splitlines()
    assert max(len(line) for line in wide) > 150  # the title and the table, each on one line
    narrow = text(result, verbose=True).splitlines()
    assert len(narrow) > len(wide)


def test_a_table_wraps_its_long_column_and_keeps_the_others():
    out = columns.table(["id", "text"], [["a", "one two three four five six seven"]], width=20, wrap=(1,))
    assert out[0].split() == ["id", "text"] and all(len(line) <= 20 for line in out)
    assert " ".join(line[4:].strip() for line in out[2:]) == "one two three four five six seven"
    assert columns.wrapped("found at N = 1024", 12).splitlines() == ["found at", "    N = 1024"]


# --- figures ---------------------------------------------------------------------------


@pytest.fixture
def tiny_figures(monkeypatch):
    """figures() replaced by one small figure, recording what it was asked for."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from whitenoise_verify.numeric.plots import figures

    asked = {}

    def one(seed=0, n_samples=None, runs_k=10, tick=lambda n=1: None):
        asked.update(seed=seed, n_samples=n_samples, runs_k=runs_k)
        fig, ax = plt.subplots(figsize=(2, 2))
        ax.set_xlabel(r"$\omega$")
        tick()
        yield "tiny", fig

    monkeypatch.setattr(figures, "figures", one)
    monkeypatch.setattr(figures, "work_units", lambda runs_k=10: 1)
    return asked


def test_plot_options_reach_the_figures_and_the_files(tmp_path, tiny_figures, capsys):
    out = tmp_path / "made" / "here"
    assert main(["plot", "-o", str(out), "--N", "32", "--K", "4", "--dpi", "60", "--format", "svg",
                 "--format", "png"]) == 0
    assert tiny_figures == {"seed": 0, "n_samples": 32, "runs_k": 4}
    assert sorted(p.name for p in out.iterdir()) == ["tiny.png", "tiny.svg"]
    assert (out / "tiny.svg").read_text().lstrip().startswith("<?xml")
    small = (out / "tiny.png").stat().st_size
    assert main(["plot", "-o", str(out), "--dpi", "300", "--format", "png"]) == 0
    assert (out / "tiny.png").stat().st_size > 2 * small  # 300 dpi is a larger picture than 60


@pytest.mark.parametrize("argv,message", [
    (["plot", "--N", "1"], "N=1 must be from 2"),
    (["plot", "--N", "5000"], "N=5000 must be from 2 (an anisotropy needs two samples) to 4096"),
    (["plot", "--N", "x"], "N='x' is not an integer"),
    (["plot", "--K", "0"], "K=0 must be from 1 to 100"),
    (["plot", "--dpi", "10"], "dpi=10 must be from 50 to 1200"),
    (["plot", "--format", "jpg"], "invalid choice: 'jpg'"),
    (["latex", "--tags", "paper"], "invalid choice: 'paper'"),
    (["symbolic", "--wide=1"], "ignored explicit argument '1'"),
])
def test_bad_figure_and_latex_options_are_one_line_exit_2(tmp_path, argv, message):
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", *argv, *(["-o", str(tmp_path / "o")]
                          if argv[0] in ("plot", "latex") else [])], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    (line,) = done.stderr.strip().splitlines()
    assert message in line
    assert not (tmp_path / "o").exists()


def test_the_spectrum_figure_takes_N_and_K_and_labels_in_mathtext():
    from whitenoise_verify.numeric.plots.figures import spectrum_figure

    ticks = []
    fig = spectrum_figure(seed=0, n_samples=16, runs_k=3, tick=lambda n=1: ticks.append(n))
    labels = {line.get_label() for ax in fig.axes for line in ax.get_lines()}
    assert {"Monte Carlo, $K = 3$", "exact, $K = 3$", "Monte Carlo, $K = 1$"} <= labels
    assert "$N = 16$" in " ".join(t.get_text() for t in fig.texts) and len(ticks) == 4
    assert fig.axes[2].get_xlabel() == r"frequency $\omega$"
    texts = [fig.axes[0].get_ylabel(), *(t.get_text() for ax in fig.axes for t in ax.get_legend().get_texts())]
    assert not re.search(r"(?<!\\)omega|\+-|-> oo|sqrt\(", " ".join(texts))


# --- every --plot and --junit-xml path: its directory made, as latex -o does --------------


def test_output_file_makes_the_directory_and_refuses_what_cannot_be_one(tmp_path):
    from whitenoise_verify.io import FIGURE_SUFFIXES, OutputError, output_file

    target = output_file(str(tmp_path / "a" / "b" / "rings.png"), "--plot", FIGURE_SUFFIXES)
    assert target == tmp_path / "a" / "b" / "rings" and target.parent.is_dir()
    (tmp_path / "blocker").write_text("a file")
    with pytest.raises(OutputError, match="--plot .*blocker.*cannot be created or written"):
        output_file(str(tmp_path / "blocker" / "x"), "--plot")
    with pytest.raises(OutputError, match="is a directory"):
        output_file(str(tmp_path / "a"), "--junit-xml")
    with pytest.raises(OutputError, match="is empty"):
        output_file("", "--plot")


def test_torus_rings_plot_into_a_new_directory(tmp_path, capsys):
    import numpy as np

    files = []
    rng = np.random.default_rng(3)
    for i in range(2):
        path = tmp_path / f"p{i}.txt"
        np.savetxt(path, rng.random((16, 2)))
        files.append(str(path))
    assert main(["torus-rings", *files, "--rings", "3", "--band-sets", "10", "--plot",
                 str(tmp_path / "new" / "rings")]) == 0
    assert (tmp_path / "new" / "rings.png").exists() and (tmp_path / "new" / "rings-periodogram.pdf").exists()


def test_check_junit_report_into_a_new_directory(tmp_path, capsys):
    from pathlib import Path

    examples = Path(__file__).resolve().parent.parent / "examples" / "claims.toml"
    report_path = tmp_path / "reports" / "junit.xml"
    assert main(["check", str(examples), "--junit-xml", str(report_path)]) == 0
    assert report_path.read_text().startswith("<?xml")

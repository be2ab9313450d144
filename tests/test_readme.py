"""The README stays in step with the code: its verdict table is the command's own output."""

from pathlib import Path

from whitenoise_verify.derivations.report import rows
from whitenoise_verify.commands import symbolic_report

README = (Path(__file__).resolve().parent.parent / "README.md").read_text()


def test_readme_verdict_table_is_what_symbolic_markdown_prints():
    assert symbolic_report.markdown(rows()) in README


def test_readme_table_has_every_claim_with_its_set():
    table = symbolic_report.markdown(rows())
    for row in rows():
        assert f"| `{row.id}` |" in table and row.verdict in table


def test_readme_has_the_two_quick_start_commands():
    for marker in ("main-command", "test-command"):
        assert f"<!-- {marker} -->" in README and f"<!-- /{marker} -->" in README

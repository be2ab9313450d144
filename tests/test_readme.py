"""The README stays in step with the code: its verdict table is the computed one."""

import re
from pathlib import Path

from derivations import check, claims

README = (Path(__file__).resolve().parent.parent / "README.md").read_text()


def test_readme_table_has_every_claim_with_its_verdict_and_condition():
    table = {m.group(1): (m.group(2).strip(), m.group(3).strip())
             for m in re.finditer(r"^\| `([^`]+)` \| [^|]+ \| ([^|]+) \| ([^|]+) \|", README, re.M)}
    for claim in claims():
        verdict = check(claim)
        condition = verdict.holds_on.replace("|", "\\|") if verdict.holds_exactly_on else "—"
        assert table.get(claim.id) == (verdict.verdict, condition), claim.id


def test_readme_has_the_two_quick_start_commands():
    for marker in ("main-command", "test-command"):
        assert f"<!-- {marker} -->" in README and f"<!-- /{marker} -->" in README

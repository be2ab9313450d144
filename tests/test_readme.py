"""The README is a short front page that stays true: its quick start, its links, its install lines.

(The verdict table it used to hold is on docs/guide/what-it-finds.md, kept equal to
``symbolic --markdown`` by tests/test_docs.py; its examples run there too.)
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_readme_has_the_two_quick_start_commands():
    for marker in ("main-command", "test-command"):
        assert f"<!-- {marker} -->" in README and f"<!-- /{marker} -->" in README
    main = README.split("<!-- main-command -->")[1].split("<!-- /main-command -->")[0]
    assert "-c constraints.txt ." in main and ".venv/bin/whitenoise-verify" in main


def test_readme_is_a_front_page():
    assert len(README.splitlines()) <= 250
    assert "**Contents:**" in README


def _slug(heading: str) -> str:
    """The anchor GitHub and MyST give a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_link_of_the_readme_reaches_a_file_and_a_heading():
    links = re.findall(r"\]\(([^)\s]+)\)", README)
    assert len(links) >= 15
    for link in links:
        path, _, anchor = link.partition("#")
        target = ROOT / path if path else ROOT / "README.md"
        assert target.is_file(), link
        if anchor:
            headings = re.findall(r"^#+ (.+)$", target.read_text(), re.M)
            assert anchor in {_slug(h) for h in headings}, link


def test_the_install_lines_are_honest():
    # not on PyPI yet: no bare 'pip install whitenoise-verify', and no placeholder to fill in
    for text in (README, *(p.read_text() for p in (ROOT / "docs").rglob("*.md"))):
        assert not re.search(r"pip install\s+'?whitenoise-verify(\[|'|\s|$)", text)
        assert "<owner>" not in text and "git+https://github.com/<" not in text

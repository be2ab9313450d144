"""The files of ``check FILE.toml``: the JUnit XML report and the rewritten expectations (--record).

Standard library only: the pytest plugin writes its ``--whitenoise-record`` through ``record`` too.
"""

from __future__ import annotations

import json
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

from whitenoise_verify.io import write_atomic

_HEADER = """\
# Claims for `whitenoise-verify check FILE.toml` and its pytest plugin, one [[claim]] each.
# Written by `whitenoise-verify check --record` or `pytest --whitenoise-record`: the expected_*
# lines are the verdicts of the last recording; the file is rewritten cleanly, so comments
# other than these are not kept.
"""


def junit_xml(path: Path, outcomes) -> bytes:
    """One <testcase> per claim; a changed verdict is a <failure>, an unrecorded one passes with a note."""
    failures = sum(bool(o.changes()) for o in outcomes)
    suite = ET.Element("testsuite", name=f"whitenoise-verify check {path.name}", tests=str(len(outcomes)),
                       failures=str(failures), errors="0", skipped="0",
                       time=f"{sum(o.seconds for o in outcomes):.3f}")
    for o in outcomes:
        case = ET.SubElement(suite, "testcase", classname=path.stem, name=o.id, time=f"{o.seconds:.3f}")
        changes = o.changes()
        if changes:
            failure = ET.SubElement(case, "failure", message="; ".join(changes), type="verdict changed")
            failure.text = f"{o.text}\n{o.reason}"
        out = ET.SubElement(case, "system-out")
        out.text = (f"statement: {o.understood} ({o.where()})\nverdict: {o.verdict}\nholds on: {o.holds_on}\n"
                    f"reason: {o.reason}" + ("" if o.expected else "\nno expectation recorded"))
    root = ET.Element("testsuites")
    root.append(suite)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True)


def _value(value) -> str:
    """A TOML value: strings as JSON strings (a subset of TOML's basic strings), lists, inline tables."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, dict):
        # TOML has no null: a key whose value is None (a set's "period": null) is left out, which reads the same
        return "{" + ", ".join(f"{k} = {_value(v)}" for k, v in value.items() if v is not None) + "}"
    raise TypeError(f"cannot write {value!r} as TOML")


def claims_toml(entries, expectations) -> str:
    """The file's text: each entry as it was read, with its expectations (a dict per entry, in order)."""
    blocks = [_HEADER]
    for entry, expected in zip(entries, expectations, strict=True):
        lines = ["[[claim]]", f"id = {_value(entry.id)}", f"statement = {_value(entry.statement)}",
                 f"basis = {_value(entry.basis)}"]
        if entry.torus:
            lines.append("torus = true")
        if entry.latex:
            lines.append("latex = true")
        if entry.precision is not None:
            lines.append(f"precision = {entry.precision!r}")
        lines += [f"{key} = {_value(value)}" for key, value in expected.items()]
        blocks.append("\n".join(lines) + "\n")
    return "\n".join(blocks)


def record(path: Path, entries, expectations) -> None:
    """Rewrite the file with these expectations (one dict per entry); read back before it replaces the old one.

    ``whitenoise-verify check --record`` passes every claim's current result; the pytest
    plugin's ``--whitenoise-record`` the results of the claims it ran and, for the others,
    the expectations they had.
    """
    text = claims_toml(entries, expectations)
    reread = tomllib.loads(text)["claim"]
    assert [c["statement"] for c in reread] == [e.statement for e in entries], "TOML writer lost a statement"
    write_atomic(path, text)

"""whitenoise-verify: check the white-noise radial mean / anisotropy derivation.

Exit status: 0 when every check agrees with its recorded expectation, 1 when any
differs, 2 on a usage error (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap

EXIT_OK, EXIT_MISMATCH, EXIT_USAGE = 0, 1, 2


class UsageError(Exception):
    """A mistake in the command line; reported as one line, exit 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's default prints the whole usage
        raise UsageError(message)


def _symbolic_table(rows) -> str:
    widths = (max(len(r.id) for r in rows), max(len(r.equation) for r in rows), 22)
    head = f"{'id':<{widths[0]}}  {'eq.':<{widths[1]}}  {'verdict':<{widths[2]}}  expected"
    lines = [head, "-" * len(head)]
    for r in rows:
        mark = "ok" if r.matches else f"DIFFERS (recorded: {r.expected_verdict}, {r.expected_condition})"
        lines.append(f"{r.id:<{widths[0]}}  {r.equation:<{widths[1]}}  {r.verdict:<{widths[2]}}  {mark}")
    lines.append("")
    wrap = lambda label, text: textwrap.fill(  # noqa: E731
        text, width=100, initial_indent=f"  {label:<11}", subsequent_indent=" " * 13, break_long_words=False)
    for r in rows:
        lines.append(f"{r.id}  (Eq. {r.equation}, section {r.section}): {r.verdict}")
        lines.append(wrap("document", r.statement))
        if r.conditions:
            lines.append(wrap("as said", r.conditions))
        lines.append(wrap("rebuilt", r.rebuilt))
        if r.threshold:
            lines.append(wrap("threshold", r.threshold))
        lines.append(wrap("reason", r.reason))
        lines.append("")
    return "\n".join(lines)


def run_symbolic(as_json: bool) -> int:
    from derivations.report import rows

    table = rows()
    if as_json:
        print(json.dumps([r.as_json() for r in table], indent=2))
    else:
        print(_symbolic_table(table))
        bad = [r.id for r in table if not r.matches]
        print(f"{len(table) - len(bad)} of {len(table)} verdicts as recorded" + (f"; differ: {', '.join(bad)}" if bad else ""))
    return EXIT_OK if all(r.matches for r in table) else EXIT_MISMATCH


def run_bench(repeat: int) -> int:
    from .bench import symbolic_cold_run

    times = symbolic_cold_run(repeat)
    best, median = min(times), sorted(times)[len(times) // 2]
    print(f"cold run of 'whitenoise-verify symbolic': best {best:.2f} s, median {median:.2f} s over {repeat} runs")
    return EXIT_OK


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if not value >= 1:
        raise argparse.ArgumentTypeError(f"{value} must be an integer >= 1")
    return value


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="whitenoise-verify", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    sym = sub.add_parser("symbolic", help="check every claim of the document symbolically")
    sym.add_argument("--json", action="store_true", help="print the claims and verdicts as JSON")
    bench = sub.add_parser("bench", help="measure the speed goals")
    bench.add_argument("--repeat", type=_positive_int, default=3, help="runs to time (default 3)")
    return p


def main(argv: list[str] | None = None) -> int:
    try:
        args = parser().parse_args(argv)
    except UsageError as error:
        print(f"whitenoise-verify: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    if args.command == "symbolic":
        return run_symbolic(args.json)
    if args.command == "bench":
        return run_bench(args.repeat)
    return run_symbolic(as_json=False)

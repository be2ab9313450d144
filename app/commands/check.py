"""``whitenoise-verify check``: a user's own statement, or a TOML file of them, through the suite's checker.

    check 'Var[P] = 1 - 1/N' --basis complex [--latex] [--torus] [--json] [--montecarlo]
    check FILE.toml [--junit-xml OUT] [--record]

A statement is read by the grammar of ``derivations.statements`` (never evaluated),
becomes a ``Claim`` and goes through ``derivations.verdicts.check``, the checker of
the document's own claims.  A file's claims are compared with their recorded
expectations: exit 0 when every verdict matches, 1 when one differs, 2 on a usage
error (a bad statement in a file stops the run before any claim is checked).
"""

from __future__ import annotations

import json
import re
import time
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import EXIT_DIFFERS, EXIT_OK, OutputError, write_atomic
from whitenoise_verify.commands import identity

BASES = ("complex", "real", "cos-cos")
MAX_CLAIMS = 200  # claims in one file: each takes up to a second or two
_ID = re.compile(r"[A-Za-z0-9_.\-]{1,80}")
_CLAIM_KEYS = {"id", "statement", "basis", "torus", "latex", "precision", "expected_verdict", "expected_condition",
               "expected_set"}


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "check", help="check your own statement (plain text or LaTeX), or a TOML file of them, like the document's",
        description="Check a statement about E[P], E[P^2], Var[P], R(n), S(n), Delta_R, Delta_S, A_K "
                    "in N, n, K, omega (w1, w2 with --torus); or every claim of a TOML file against its "
                    "recorded verdict.")
    p.add_argument("statement", help="an equation such as 'Var[P] = 1 - 1/N', or a file FILE.toml of claims")
    p.add_argument("--basis", default="complex", help="complex (default) or real; with --torus complex or cos-cos")
    p.add_argument("--latex", action="store_true", help="the statement is LaTeX (also assumed when it starts with \\)")
    p.add_argument("--torus", action="store_true", help="a statement on the 2D torus, frequencies w1, w2")
    p.add_argument("--precision", type=float, help="a printed number's half unit of the last digit (0.5 for -7 dB): "
                   "within it the verdict is 'rounded'")
    p.add_argument("--json", action="store_true", help="print everything as JSON")
    p.add_argument("--montecarlo", action="store_true",
                   help="also z-test the statement by seeded Monte Carlo inside and outside the set where it holds")
    p.add_argument("--seed", type=int, default=0, help="seed of the Monte Carlo runs (default 0)")
    p.add_argument("--runs", type=int, default=20000, help="Monte Carlo runs (default 20000)")
    p.add_argument("--N", dest="n_samples", type=int, default=4, help="samples per Monte Carlo run (default 4)")
    p.add_argument("--junit-xml", metavar="OUT", help="with a FILE.toml: write a JUnit XML report to OUT")
    p.add_argument("--record", action="store_true",
                   help="with a FILE.toml: write the current verdicts into it as the new expectations")


@dataclass
class Outcome:
    """One statement checked: what was read, the verdict, and how it compares with its record."""

    id: str
    text: str
    basis: str
    torus: bool
    spelling: str
    understood: str
    verdict: str
    reason: str
    holds_under: tuple
    holds_exactly_on: list
    holds_on_text: str
    latex: dict
    seconds: float
    expected: dict = field(default_factory=dict)
    within_precision: list | None = None  # with --precision: where |lhs - rhs| is within it, exactly

    def where(self) -> str:
        return f"{'torus, ' if self.torus else ''}{self.basis} basis"

    @property
    def holds_on(self) -> str:
        return self.holds_on_text

    def current(self) -> dict:
        return {"expected_verdict": self.verdict, "expected_condition": self.holds_on,
                "expected_set": self.holds_exactly_on}

    def changes(self) -> list[str]:
        """'what: recorded X, now Y' for each recorded expectation the verdict no longer meets."""
        now = self.current()
        lines = []
        for key, recorded in self.expected.items():
            if key not in now:
                lines.append(f"{key[9:]}: recorded {_show(recorded)}, but this engine reports none")
            elif key == "expected_set" and _same_set(recorded, now[key]):
                continue
            elif now[key] != recorded:
                lines.append(f"{key[9:]}: recorded {_show(recorded)}, now {_show(now[key])}")
        return lines

    def as_json(self) -> dict:
        out = {k: v for k, v in self.__dict__.items() if k not in ("expected", "holds_under")}
        out["holds_under"] = list(self.holds_under)
        if self.expected:
            out["expected"] = self.expected
            out["changes"] = self.changes()
        return out


def _same_set(recorded, now) -> bool:
    """The recorded set and the current one mean the same (order, spelling, a TOML-dropped null aside)."""
    from whitenoise_verify.derivations.sets import ExactSet

    try:
        return ExactSet.from_json(recorded) == ExactSet.from_json(now)
    except (KeyError, TypeError, ValueError):
        return False


def _show(value) -> str:
    return json.dumps(value) if not isinstance(value, str) else repr(value)


def _spelling(text: str, latex: bool) -> str:
    return "LaTeX" if latex or text.lstrip().startswith("\\") else "plain text"


def _check_basis(basis: object) -> str:
    if basis not in BASES:
        raise InvalidArgument(f"basis={basis!r} is not a basis; allowed: {', '.join(map(repr, BASES))} "
                              "(cos-cos with --torus)")
    return basis  # type: ignore[return-value]


def _check_precision(precision: object) -> float | None:
    if precision is None:
        return None
    if isinstance(precision, bool) or not isinstance(precision, (int, float)) or not 0 < precision < float("inf"):
        raise InvalidArgument(f"precision={precision!r} must be a positive number (half a unit of the last digit)")
    return float(precision)


def claim_of(text: str, basis: str, torus: bool, id: str = "user", precision: float | None = None):
    """Read the statement (an InvalidArgument if it cannot be), as the Claim the checker takes."""
    from whitenoise_verify.derivations.statements import grammar

    # The grammar alone first (lark, no SymPy): a statement that does not parse answers at once.
    grammar.parse_tree(grammar.suite_marks(grammar.check_bounds(text))[0])
    from whitenoise_verify.derivations.statements.claim import user_claim

    claim = user_claim(text, _check_basis(basis), torus, id=id)
    precision = _check_precision(precision)
    return claim if precision is None else replace(claim, precision=precision)


def decide(claim, text: str, spelling: str, basis: str, torus: bool, expected: dict | None = None) -> Outcome:
    from whitenoise_verify.derivations.latex import latex
    from whitenoise_verify.derivations.statements import as_text
    from whitenoise_verify.derivations import sets
    from whitenoise_verify.derivations.verdicts import check

    start = time.perf_counter()
    verdict = check(claim)
    lhs, rhs = claim.sides()
    forms = {"statement": f"{latex(claim.statement.lhs)} = {latex(claim.statement.rhs)}",
             "exact_lhs": latex(lhs), "exact_rhs": latex(rhs)}
    return Outcome(
        id=claim.id, text=text, basis=basis, torus=torus, spelling=spelling,
        understood=as_text(claim.statement), verdict=verdict.verdict, reason=verdict.reason,
        holds_under=tuple(verdict.holds_under), holds_exactly_on=sets.as_json(verdict.holds_exactly_on),
        holds_on_text=verdict.holds_on, latex=forms,
        seconds=time.perf_counter() - start, expected=expected or {},
        within_precision=verdict.within_precision.json if verdict.within_precision is not None else None)


def _statement_text(outcome: Outcome) -> str:
    lines = [
        f"statement   {outcome.understood}",
        f"            (read from {outcome.spelling} {outcome.text!r}; {outcome.where()})",
        f"verdict     {outcome.verdict}",
        f"holds on    {outcome.holds_on}",
        f"exact set   {json.dumps(outcome.holds_exactly_on)}",
        f"reason      {outcome.reason}",
        f"LaTeX       {outcome.latex['statement']}",
        f"exact lhs   {outcome.latex['exact_lhs']}",
        f"exact rhs   {outcome.latex['exact_rhs']}",
    ]
    return "\n".join(lines)


def run_statement(args) -> int:
    claim = claim_of(args.statement, args.basis, args.torus, precision=args.precision)
    outcome = decide(claim, args.statement, _spelling(args.statement, args.latex), args.basis, args.torus)
    code, tests = EXIT_OK, None
    if args.montecarlo:
        from whitenoise_verify.commands.check_montecarlo import montecarlo_tests

        tests = montecarlo_tests(claim, outcome, args.basis, args.n_samples, args.runs, args.seed)
        code = EXIT_OK if tests.ok else EXIT_DIFFERS
    if args.json:
        out = outcome.as_json()
        if tests is not None:
            out["montecarlo"] = tests.as_json()
        print(identity.dumps(out, indent=2))
    else:
        print(_statement_text(outcome))
        if tests is not None:
            print(tests.text())
    return code


# --- files of claims --------------------------------------------------------------------------


@dataclass(frozen=True)
class FileClaim:
    id: str
    statement: str
    basis: str
    torus: bool
    latex: bool
    precision: float | None
    expected: dict


def _claim_entry(entry: object, where: str, seen: set[str]) -> FileClaim:
    if not isinstance(entry, dict):
        raise InvalidArgument(f"{where}: each [[claim]] must be a table")
    unknown = set(entry) - _CLAIM_KEYS
    if unknown:
        raise InvalidArgument(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; allowed: "
                              f"{', '.join(sorted(_CLAIM_KEYS))}")
    id = entry.get("id")
    if not isinstance(id, str) or not _ID.fullmatch(id):
        raise InvalidArgument(f"{where}: id={id!r} must be 1 to 80 letters, digits, '_', '.' or '-'")
    if id in seen:
        raise InvalidArgument(f"{where}: id {id!r} is used twice")
    seen.add(id)
    statement, basis = entry.get("statement"), entry.get("basis", "complex")
    torus, latex = entry.get("torus", False), entry.get("latex", False)
    if not isinstance(statement, str):
        raise InvalidArgument(f"{where} ({id}): statement must be a string")
    if not isinstance(torus, bool) or not isinstance(latex, bool):
        raise InvalidArgument(f"{where} ({id}): torus and latex must be true or false")
    expected = {k: entry[k] for k in ("expected_verdict", "expected_condition", "expected_set") if k in entry}
    return FileClaim(id, statement, basis, torus, latex, entry.get("precision"), expected)


def read_claims(path: Path) -> list[FileClaim]:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidArgument(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise InvalidArgument(f"{path}: cannot be read ({error})") from None
    except tomllib.TOMLDecodeError as error:
        raise InvalidArgument(f"{path}: not valid TOML ({error})") from None
    entries = data.get("claim")
    if set(data) - {"claim"} or not isinstance(entries, list) or not entries:
        raise InvalidArgument(f"{path}: expected one or more [[claim]] tables and nothing else")
    if len(entries) > MAX_CLAIMS:
        raise InvalidArgument(f"{path}: {len(entries)} claims; at most {MAX_CLAIMS} in one file")
    seen: set[str] = set()
    return [_claim_entry(e, f"{path}: claim {i + 1}", seen) for i, e in enumerate(entries)]


def _file_table(outcomes: list[Outcome]) -> str:
    width = max(len(o.id) for o in outcomes)
    holds = max(len(o.holds_on or "-") for o in outcomes)
    head = f"{'id':<{width}}  {'verdict':<22}  {'holds on':<{holds}}  expected"
    lines = [head, "-" * len(head)]
    for o in outcomes:
        changes = o.changes()
        mark = "DIFFERS" if changes else ("ok" if o.expected else "not recorded (run --record)")
        lines.append(f"{o.id:<{width}}  {o.verdict:<22}  {(o.holds_on or '-'):<{holds}}  {mark}")
    return "\n".join(lines)


def run_file(args) -> int:
    path = Path(args.statement)
    entries = read_claims(path)
    if args.junit_xml:
        _check_writable(Path(args.junit_xml))
    # Read every statement first: a usage error stops the run before anything is checked.
    claims = []
    for e in entries:
        try:
            claims.append(claim_of(e.statement, e.basis, e.torus, id=e.id, precision=e.precision))
        except InvalidArgument as error:
            raise InvalidArgument(f"{path}: claim {e.id!r}: {error}") from None
    outcomes = [decide(c, e.statement, _spelling(e.statement, e.latex), e.basis, e.torus, e.expected)
                for c, e in zip(claims, entries)]
    if args.record:
        from whitenoise_verify.commands.check_files import record

        outcomes = [replace(o, expected=o.current()) for o in outcomes]
        record(path, entries, outcomes)
    differ = [o for o in outcomes if o.changes()]
    if args.junit_xml:
        from whitenoise_verify.commands.check_files import junit_xml

        write_atomic(Path(args.junit_xml), junit_xml(path, outcomes))
    if args.json:
        print(identity.dumps([o.as_json() for o in outcomes], indent=2))
    else:
        print(_file_table(outcomes))
        for o in differ:
            print(f"{o.id}: CHANGED ({o.text!r}, {o.where()}): " + "; ".join(o.changes()))
        recorded = sum(bool(o.expected) for o in outcomes)
        print(f"{recorded - len(differ)} of {recorded} recorded verdicts as recorded"
              + (f"; {len(outcomes) - recorded} not recorded" if recorded < len(outcomes) else "")
              + (f"; wrote the expectations to {path} (comments are not kept)" if args.record else "")
              + (f"; JUnit report {args.junit_xml}" if args.junit_xml else ""))
    return EXIT_DIFFERS if differ else EXIT_OK


def _check_writable(path: Path) -> None:
    if not path.parent.is_dir():
        raise OutputError(f"--junit-xml {str(path)!r}: directory {str(path.parent)!r} does not exist")


def _is_file(statement: str) -> bool:
    return statement.endswith(".toml") and "=" not in statement


def run(args) -> int:
    if _is_file(args.statement):
        if args.montecarlo or args.torus or args.latex:
            raise InvalidArgument("--montecarlo, --torus and --latex apply to one statement; "
                                  "in a file each claim says its own basis and torus")
        return run_file(args)
    if args.junit_xml or args.record:
        raise InvalidArgument("--junit-xml and --record need a FILE.toml of claims")
    if args.montecarlo:
        _check_montecarlo_arguments(args)
    return run_statement(args)


def _check_montecarlo_arguments(args) -> None:
    if not 1 <= args.n_samples <= 1024:
        raise InvalidArgument(f"N={args.n_samples} must be an integer from 1 to 1024")
    if not 100 <= args.runs <= 10**7:
        raise InvalidArgument(f"runs={args.runs} must be from 100 to 10000000")
    if args.seed < 0:
        raise InvalidArgument(f"seed={args.seed} must be an integer >= 0")


__all__ = ["add_parser", "run"]

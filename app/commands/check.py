"""``whitenoise-verify check``: a user's own statement, or a TOML file of them, through the suite's checker.

    check 'Var[P] = 1 - 1/N' --basis complex [--latex] [--torus] [--json] [--montecarlo[-optional]]
          [--expect VERDICT [--expect-set SET]]
    check FILE.toml [--junit-xml OUT] [--record]

A statement is read by the grammar of ``derivations.statements`` (never evaluated),
becomes a ``Claim`` and goes through ``derivations.verdicts.check``, the checker of
the document's own claims.  A file's claims, and one statement given ``--expect``, are
compared with their expectations by ``derivations.expectations.compare``: exit 0 when
every expectation is met, 1 when one differs, 2 on a usage error (a bad statement in
a file stops the run before any claim is checked).  One statement without ``--expect``
exits 0 whatever its verdict.  ``--montecarlo`` that has no test for the statement
says why and exits 3, unless ``--montecarlo-optional``.
"""

from __future__ import annotations

import json
import re
import time
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import EXIT_DIFFERS, EXIT_OK, EnvironmentFailure, OutputError, output_file, write_atomic
from whitenoise_verify.commands import identity
from whitenoise_verify.commands.arguments import count, typed

BASES = ("complex", "real", "cos-cos")
MAX_CLAIMS = 200  # claims in one file: each takes up to a second or two
TIME_LIMIT, TIME_LIMIT_MAX = 60.0, 3600.0  # seconds one statement may take to check (each claim of a file)
MEMORY_LIMIT_GIB, MEMORY_LIMIT_GIB_MAX = 4.0, 64.0
_ID = re.compile(r"[A-Za-z0-9_.\-]{1,80}")
_EXPECTED_KEYS = ("expected_verdict", "expected_condition", "expected_set")
_CLAIM_KEYS = {"id", "statement", "basis", "torus", "latex", "precision", *_EXPECTED_KEYS}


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
                   help="also z-test the statement by seeded Monte Carlo inside and outside the set where it holds "
                        "(exit 3 when it has no test for the statement)")
    p.add_argument("--montecarlo-optional", action="store_true",
                   help="--montecarlo where it has a test for the statement; elsewhere the check goes on without it")
    p.add_argument("--expect", metavar="VERDICT",
                   help="exit 1 unless the verdict is VERDICT (without it, one statement exits 0 whatever its verdict)")
    p.add_argument("--expect-set", metavar="SET",
                   help="with --expect: exit 1 unless the exact set is SET, JSON as the output's holds_exactly_on")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the Monte Carlo runs (default 0)")
    p.add_argument("--runs", type=count("runs", 100, 10**7), default=20000,
                   help="Monte Carlo runs (default 20000, 100 to 1e7; runs x N at most 2e8)")
    p.add_argument("--N", dest="n_samples", type=count("N", 1, 1024), default=4,
                   help="samples per Monte Carlo run (default 4, at most 1024)")
    p.add_argument("--junit-xml", metavar="OUT", help="with a FILE.toml: write a JUnit XML report to OUT")
    p.add_argument("--record", action="store_true",
                   help="with a FILE.toml: write the current verdicts into it as the new expectations")
    p.add_argument("--time-limit", metavar="SECONDS", type=_limit("time-limit", 1.0, TIME_LIMIT_MAX),
                   default=TIME_LIMIT, help=f"wall-clock seconds the checker may spend on one statement (default "
                   f"{TIME_LIMIT:g}, at most {TIME_LIMIT_MAX:g}); past it the run stops with exit 3")
    p.add_argument("--memory-limit", metavar="GIB", type=_limit("memory-limit", 1.0, MEMORY_LIMIT_GIB_MAX),
                   default=MEMORY_LIMIT_GIB, help=f"memory (GiB of address space) the checker may use (default "
                   f"{MEMORY_LIMIT_GIB:g}, at most {MEMORY_LIMIT_GIB_MAX:g}); past it, exit 3")


def _seed(text: str) -> int:
    from whitenoise_verify.numeric.validation import check_seed

    return typed("seed", int, "an integer", check_seed)(text)


def _limit(name: str, low: float, high: float):
    from whitenoise_verify.commands.arguments import bounded_number

    return bounded_number(name, low, high)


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
    not_decided: tuple = ()  # what the set leaves undecided, in words (empty: the set is complete)

    def where(self) -> str:
        return f"{'torus, ' if self.torus else ''}{self.basis} basis"

    @property
    def holds_on(self) -> str:
        return self.holds_on_text

    def current(self) -> dict:
        """The result as expectations, keyed as a claims file writes them (``expected_verdict``, ...)."""
        return {"expected_verdict": self.verdict, "expected_condition": self.holds_on,
                "expected_set": self.holds_exactly_on}

    def differences(self) -> tuple:
        """The recorded expectations this result no longer meets (``derivations.expectations.compare``)."""
        from whitenoise_verify.derivations.expectations import compare

        return compare(_unprefixed(self.expected), _unprefixed(self.current()))

    def changes(self) -> list[str]:
        """'what: recorded X, now Y' for each recorded expectation the verdict no longer meets."""
        return [str(d) for d in self.differences()]

    def as_json(self) -> dict:
        out = {k: v for k, v in self.__dict__.items() if k not in ("expected", "holds_under", "not_decided")}
        out["holds_under"] = list(self.holds_under)
        out["not_decided"] = list(self.not_decided)
        if self.expected:
            out["expected"] = self.expected
            out["changes"] = self.changes()
        return out


def _unprefixed(expectations: dict) -> dict:
    """``expected_verdict`` -> ``verdict``: a claims file's keys as ``expectations.compare`` takes them."""
    return {key.removeprefix("expected_"): value for key, value in expectations.items()}


def spelling(text: str, latex: bool) -> str:
    """How the statement was written: 'LaTeX' (flagged, or starting with a backslash) or 'plain text'."""
    return "LaTeX" if latex or text.lstrip().startswith("\\") else "plain text"


def _check_basis(basis: object) -> str:
    if basis not in BASES:
        raise InvalidArgument(f"basis={basis!r} is not a basis; allowed: {', '.join(map(repr, BASES))} "
                              "(cos-cos with --torus)")
    return basis  # type: ignore[return-value]


def _check_precision(precision: object) -> float | None:
    if precision is None:
        return None
    if isinstance(precision, int) and not isinstance(precision, bool) and precision.bit_length() > 64:
        raise InvalidArgument(f"precision, an integer of {len(str(precision))} digits, must be a positive number "
                              f"below 1e18 (half a unit of the last digit)")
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


def decide_bounded(args, claim, text: str, spelling: str, basis: str, torus: bool,
                   expected: dict | None = None) -> Outcome:
    """``decide`` in a child process under ``--time-limit`` and ``--memory-limit`` (an overrun: exit 3)."""
    from whitenoise_verify.io.bounded import call_bounded

    limit_s = getattr(args, "time_limit", TIME_LIMIT)
    limit_gib = getattr(args, "memory_limit", MEMORY_LIMIT_GIB)
    return call_bounded(lambda: decide(claim, text, spelling, basis, torus, expected), limit_s,
                        int(limit_gib * 2**30), f"checking {claim.id if claim.id != 'user' else 'the statement'} "
                        f"{_short(text)}")


def _short(text: str, width: int = 50) -> str:
    return repr(text if len(text) <= width else text[: width - 3] + "...")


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
        within_precision=verdict.within_precision.json if verdict.within_precision is not None else None,
        not_decided=tuple(verdict.set.leaves_out))


def _statement_text(outcome: Outcome) -> str:
    lines = [
        f"statement   {outcome.understood}",
        f"            (read from {outcome.spelling} {outcome.text!r}; {outcome.where()})",
        f"verdict     {outcome.verdict}",
        f"holds on    {outcome.holds_on}",
        *([f"not decided {'; '.join(outcome.not_decided)}"] if outcome.not_decided else []),
        f"exact set   {json.dumps(outcome.holds_exactly_on)}",
        f"reason      {outcome.reason}",
        f"LaTeX       {outcome.latex['statement']}",
        f"exact lhs   {outcome.latex['exact_lhs']}",
        f"exact rhs   {outcome.latex['exact_rhs']}",
    ]
    exact = outcome.latex["exact_lhs"] + outcome.latex["exact_rhs"]
    if "s_{" in exact:  # the shorthand of derivation.tex and the style file, said where it is used
        lines.append("            where " + ("s_{k}^{(i)} = sinc(k pi omega_i)" if outcome.torus
                                                 else "s_{k} = sinc(k pi omega)"))
    if outcome.expected:
        changes = outcome.changes()
        lines.append("expected    " + ("DIFFERS: " + "; ".join(changes) if changes else "met"))
    return "\n".join(lines)


def statement_expectations(args) -> dict:
    """``--expect`` and ``--expect-set`` as a claims file's expectations (an InvalidArgument if not allowed)."""
    from whitenoise_verify.derivations.expectations import check_verdict, read_set

    if args.expect is None:
        if args.expect_set is not None:
            raise InvalidArgument("--expect-set needs --expect VERDICT as well")
        return {}
    expected = {"expected_verdict": check_verdict(args.expect, "--expect")}
    if args.expect_set is not None:
        expected["expected_set"] = read_set(args.expect_set, "--expect-set")
    return expected


def run_statement(args) -> int:
    expected = statement_expectations(args)
    claim = claim_of(args.statement, args.basis, args.torus, precision=args.precision)
    outcome = decide_bounded(args, claim, args.statement, spelling(args.statement, args.latex), args.basis,
                             args.torus, expected)
    code, tests = (EXIT_DIFFERS if outcome.changes() else EXIT_OK), None
    if args.montecarlo or args.montecarlo_optional:
        from whitenoise_verify.commands.check_montecarlo import montecarlo_tests

        tests = montecarlo_tests(claim, outcome, args.basis, args.n_samples, args.runs, args.seed)
        code = code if tests.ok else EXIT_DIFFERS
    if args.json:
        out = outcome.as_json()
        if tests is not None:
            out["montecarlo"] = tests.as_json()
        print(identity.dumps(out, indent=2))
    else:
        print(_statement_text(outcome))
        if tests is not None:
            print(tests.text())
    if tests is not None and tests.not_run and not args.montecarlo_optional:
        # Asked for and not done: the answer is incomplete, which CI must see (3, not 0 or 1).
        raise EnvironmentFailure(f"--montecarlo cannot run for this statement: {tests.not_run}; "
                                 "--montecarlo-optional checks the statement without it")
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
    expected = {k: entry[k] for k in _EXPECTED_KEYS if k in entry}
    for key, value in expected.items():
        _plain(value, f"{where} ({id}): {key}")
    _check_expectations(expected, f"{where} ({id})")
    if not isinstance(basis, str):
        raise InvalidArgument(f"{where} ({id}): basis must be a string, not {type(basis).__name__}")
    return FileClaim(id, statement, basis, torus, latex, entry.get("precision"), expected)


def _check_expectations(expected: dict, where: str) -> None:
    from whitenoise_verify.derivations.expectations import check_condition, check_set, check_verdict

    try:
        if "expected_verdict" in expected:
            check_verdict(expected["expected_verdict"])
        if "expected_condition" in expected:  # read into a set now: an unreadable one stops the run (exit 2)
            check_condition(expected["expected_condition"])
        if "expected_set" in expected:
            check_set(expected["expected_set"])
    except InvalidArgument as error:
        raise InvalidArgument(f"{where}: {error}") from None


MAX_CLAIMS_BYTES = 1 << 20  # 200 claims of 1000-character statements and their expectations fit in a quarter
MAX_VALUE_DEPTH = 8  # lists and tables nested in an expectation (expected_set is 3 deep)


def _plain(value: object, where: str, depth: int = 0) -> None:
    """An expectation is JSON-like data: strings, booleans, small numbers, lists, tables (no dates, no depth)."""
    if depth > MAX_VALUE_DEPTH:
        raise InvalidArgument(f"{where}: nested deeper than {MAX_VALUE_DEPTH}")
    if isinstance(value, bool) or isinstance(value, str):
        return
    if isinstance(value, int):
        if value.bit_length() > 63:
            raise InvalidArgument(f"{where}: an integer of {len(str(abs(value)))} digits (at most 18 here)")
        return
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise InvalidArgument(f"{where}: {value!r} is not a finite number")
        return
    if isinstance(value, list):
        for item in value:
            _plain(item, where, depth + 1)
        return
    if isinstance(value, dict):
        for item in value.values():
            _plain(item, where, depth + 1)
        return
    raise InvalidArgument(f"{where}: a {type(value).__name__} ({str(value)[:40]}) is not allowed here; use strings, "
                          f"numbers, true/false, lists and tables")


def read_claims(path: Path) -> list[FileClaim]:
    """The claims of a TOML file, each checked for its form (an InvalidArgument naming the file and claim)."""
    from whitenoise_verify.io.inputs import read_regular

    raw = read_regular(path, "claims file", MAX_CLAIMS_BYTES, InvalidArgument)
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise InvalidArgument(f"{path}: byte {error.start} is not UTF-8: not a TOML file of claims") from None
    except tomllib.TOMLDecodeError as error:
        raise InvalidArgument(f"{path}: not valid TOML ({error})") from None
    except RecursionError:
        raise InvalidArgument(f"{path}: arrays or tables nested too deeply to be claims") from None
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
    if args.junit_xml is not None:
        _check_writable(args.junit_xml)
    # Read every statement first: a usage error stops the run before anything is checked.
    claims = []
    for e in entries:
        try:
            claims.append(claim_of(e.statement, e.basis, e.torus, id=e.id, precision=e.precision))
        except InvalidArgument as error:
            raise InvalidArgument(f"{path}: claim {e.id!r}: {error}") from None
    outcomes = [decide_bounded(args, c, e.statement, spelling(e.statement, e.latex), e.basis, e.torus, e.expected)
                for c, e in zip(claims, entries)]
    if args.record:
        from whitenoise_verify.commands.check_files import record

        outcomes = [replace(o, expected=o.current()) for o in outcomes]
        record(path, entries, [o.expected for o in outcomes])
    differ = [o for o in outcomes if o.changes()]
    if args.junit_xml is not None:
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


def _check_writable(path: str) -> None:
    """Before any claim is checked: a name that can be written (``io.files.check_target``), its directory made
    as ``latex -o`` makes one (``io.files.output_file``)."""
    from whitenoise_verify.io import check_target
    from whitenoise_verify.io.files import IN_PLACE

    if path in IN_PLACE:
        return
    output_file(path, "--junit-xml")
    try:
        check_target(path)
    except OutputError as error:
        raise OutputError(f"--junit-xml {error}") from None


def _is_file(statement: str) -> bool:
    return statement.endswith(".toml") and "=" not in statement


def run(args) -> int:
    if _is_file(args.statement):
        if args.montecarlo or args.montecarlo_optional or args.torus or args.latex:
            raise InvalidArgument("--montecarlo, --torus and --latex apply to one statement; "
                                  "in a file each claim says its own basis and torus")
        if args.expect is not None or args.expect_set is not None:
            raise InvalidArgument("--expect and --expect-set apply to one statement; "
                                  "in a file each claim has its own expected_verdict and expected_set")
        return run_file(args)
    if args.junit_xml is not None or args.record:
        raise InvalidArgument("--junit-xml and --record need a FILE.toml of claims")
    if args.montecarlo or args.montecarlo_optional:
        _check_montecarlo_arguments(args)
    return run_statement(args)


MONTECARLO_SAMPLES_MAX = 2 * 10**8  # runs x N of check --montecarlo: about ten minutes here (4e7 took 2 minutes)


def _check_montecarlo_arguments(args) -> None:
    if not 1 <= args.n_samples <= 1024:
        raise InvalidArgument(f"N={args.n_samples} must be an integer from 1 to 1024")
    if not 100 <= args.runs <= 10**7:
        raise InvalidArgument(f"runs={args.runs} must be from 100 to 10000000")
    if args.runs * args.n_samples > MONTECARLO_SAMPLES_MAX:
        raise InvalidArgument(f"--runs {args.runs} x --N {args.n_samples} = {args.runs * args.n_samples:.3g} samples; "
                              f"at most {MONTECARLO_SAMPLES_MAX:.0e} (about ten minutes), so at most "
                              f"{MONTECARLO_SAMPLES_MAX // args.n_samples} runs at N = {args.n_samples}")
    if args.seed < 0:
        raise InvalidArgument(f"seed={args.seed} must be an integer >= 0")


__all__ = ["FileClaim", "Outcome", "add_parser", "claim_of", "decide", "read_claims", "run", "spelling"]

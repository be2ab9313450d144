"""Every claim checked and compared with its recorded expectation, as plain rows.

The expected verdicts live in ``claims/expected_verdicts.json``, reviewed by hand
against the document; a verdict, its condition or its exact set that changes makes
its row fail.  Claims are checked in two processes where the machine has two cores
(forked after the shared closed forms exist). The claims' derived forms, and what
checking them computed (each row but its recorded expectation), come from
``forms_cache`` when this very derivation has been run before: the cache's key is the
derivation's source and the versions of what it computes with, so a change to either
checks every claim again; the tests hold a cached run to a fresh one.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
from dataclasses import asdict, dataclass, fields
from importlib import resources
from pathlib import Path

import sympy as sp

from whitenoise_verify.derivations import forms_cache, sets
from whitenoise_verify.derivations.claims import claims
from whitenoise_verify.derivations.expectations import CONDITION, SET, VERDICT, compare
from whitenoise_verify.derivations.quantities import residual_threshold
from whitenoise_verify.derivations.verdicts import Claim, Verdict, check


@dataclass(frozen=True)
class Row:
    id: str
    equation: str
    section: str
    statement: str
    rebuilt: str
    conditions: str
    verdict: str
    reason: str
    holds_under: tuple[str, ...]
    expected_verdict: str | None
    expected_condition: str | None
    statement_latex: str
    rebuilt_latex: str
    threshold: str | None  # how large omega must be for a dropped residual to stay below epsilon
    holds_exactly_on: list
    holds_on: str
    holds_on_latex: str
    limits: list
    witnesses: list
    classes_tried: int
    expected_set: list | None = None
    within_precision: list | None = None  # a claim with a printed precision: where it is within it
    expected_within: list | None = None

    @property
    def matches(self) -> bool:
        recorded = {VERDICT: self.expected_verdict, CONDITION: self.expected_condition, SET: self.expected_set}
        computed = {VERDICT: self.verdict, CONDITION: self.holds_on, SET: self.holds_exactly_on}
        return not compare(recorded, computed) and self.within_precision == self.expected_within

    def record(self) -> dict:
        """The row as the expected-verdicts file records it."""
        out = {"verdict": self.verdict, "condition": self.holds_on, "holds_exactly_on": self.holds_exactly_on}
        if self.within_precision is not None:
            out["within_precision"] = self.within_precision
        return out

    def as_json(self) -> dict:
        return {**asdict(self), "holds_under": list(self.holds_under), "matches": self.matches}


def _record_file():
    return resources.files(f"{__package__}.claims").joinpath("expected_verdicts.json")


def expected_verdicts() -> dict[str, dict]:
    return json.loads(_record_file().read_text())


def record_text(table: list["Row"]) -> str:
    """The expected-verdicts file for these rows: one claim a line, in document order."""
    lines = [f"  {json.dumps(r.id)}: {json.dumps(r.record(), ensure_ascii=False)}" for r in table]
    return "{\n" + ",\n".join(lines) + "\n}\n"


def record(table: list["Row"]) -> Path:
    """Write the current verdicts as the reviewed record (``symbolic --record``, after a review)."""
    path = Path(str(_record_file()))
    temporary = path.with_name(f".{path.name}.part")
    temporary.write_text(record_text(table), encoding="utf-8")
    os.replace(temporary, path)
    return path


def _equation_text(eq: sp.Eq) -> str:
    return f"{sp.sstr(eq.lhs)} = {sp.sstr(eq.rhs)}"


def _equation_latex(eq: sp.Eq) -> str:
    return f"{sp.latex(eq.lhs)} = {sp.latex(eq.rhs)}"


def _threshold_text(bound) -> str | None:
    if bound is None:
        return None
    return f"|accumulated residual| <= epsilon for every |omega| >= {sp.sstr(bound)}"


def derive_forms(claim: Claim) -> dict:
    """What the derivation computes for one claim, and the text of it that a row shows.

    Both exact sides, the expressions a claim with its own cases must see vanish, and
    the rebuilt statement and residual threshold as text and LaTeX.
    """
    rebuilt = claim.rebuilt()
    threshold = residual_threshold(*claim.drops) if claim.drops else None
    cases = None
    if claim.cases is not None:
        cases = claim.case_expressions(sp.expand(claim.difference().doit(), log=False))
    return {"sides": claim.sides(), "cases": cases, "rebuilt": _equation_text(rebuilt),
            "rebuilt_latex": _equation_latex(rebuilt), "statement": _equation_text(claim.statement),
            "statement_latex": _equation_latex(claim.statement), "threshold": _threshold_text(threshold)}


def derived_forms() -> dict[str, dict]:
    """Every claim's derived forms: from the cache of this very derivation, else derived (and cached)."""
    forms = forms_cache.load()
    if forms is None or set(forms) != {c.id for c in claims()}:
        forms = {c.id: derive_forms(c) for c in claims()}
        forms_cache.store(forms)
    for claim in claims():
        claim.adopt(forms[claim.id]["sides"], forms[claim.id]["cases"])
    return forms


def row(claim: Claim, expected: dict[str, dict], forms: dict | None = None) -> Row:
    verdict: Verdict = check(claim)
    forms = forms or derive_forms(claim)
    record = expected.get(claim.id, {})
    return Row(
        id=claim.id,
        equation=claim.equation,
        section=claim.section,
        statement=forms["statement"],
        rebuilt=forms["rebuilt"],
        conditions=claim.conditions,
        verdict=verdict.verdict,
        reason=verdict.reason,
        holds_under=verdict.holds_under,
        expected_verdict=record.get("verdict"),
        expected_condition=record.get("condition"),
        statement_latex=forms["statement_latex"],
        rebuilt_latex=forms["rebuilt_latex"],
        threshold=forms["threshold"],
        holds_exactly_on=sets.as_json(verdict.holds_exactly_on),
        holds_on=verdict.holds_on,
        holds_on_latex=verdict.holds_on_latex,
        limits=list(verdict.limits),
        witnesses=list(verdict.witnesses),
        classes_tried=verdict.classes_tried,
        expected_set=record.get("holds_exactly_on"),
        within_precision=verdict.within_precision.json if verdict.within_precision is not None else None,
        expected_within=record.get("within_precision"),
    )


_SHARED: dict = {}


def _row_at(index: int) -> Row:
    claim = claims()[index]
    return row(claim, _SHARED["expected"], _SHARED["forms"][claim.id])


def _workers() -> int:
    chosen = os.environ.get("WHITENOISE_VERIFY_SYMBOLIC_WORKERS")
    if chosen and chosen.isdigit():
        return max(1, int(chosen))
    return min(2, os.cpu_count() or 1)


_EXPECTED = {"expected_verdict": "verdict", "expected_condition": "condition", "expected_set": "holds_exactly_on",
             "expected_within": "within_precision"}  # a row's field: the record's key
_COMPUTED = tuple(f.name for f in fields(Row) if f.name not in _EXPECTED)


def _with_record(computed: dict, record: dict) -> Row:
    return Row(**computed, **{name: record.get(key) for name, key in _EXPECTED.items()})


def _cached_rows(expected: dict[str, dict]) -> list[Row] | None:
    cached = forms_cache.load("verdicts")
    ids = [c.id for c in claims()]
    if not (isinstance(cached, dict) and list(cached) == ids
            and all(isinstance(v, dict) and set(v) == set(_COMPUTED) for v in cached.values())):
        return None
    return [_with_record(cached[i], expected.get(i, {})) for i in ids]


def rows(workers: int | None = None, tick=None) -> list[Row]:
    """Every claim's row, in document order; ``workers`` processes (default: 2 where there are 2 cores).

    ``tick()`` is called as each row is done (a progress bar's update).
    """
    expected = expected_verdicts()
    forms = derived_forms()
    table = _cached_rows(expected)  # the forms above are adopted either way: later steps (latex) use them
    if table is not None:
        for _ in table if tick else ():
            tick()
        return table
    _SHARED.update(expected=expected, forms=forms)
    order = sorted(range(len(claims())), key=lambda i: claims()[i].equation != "2D")  # slowest first
    done = dict(zip(order, in_workers(_row_at, order, workers, tick)))
    table = [done[i] for i in range(len(claims()))]
    forms_cache.store({r.id: {name: getattr(r, name) for name in _COMPUTED} for r in table}, "verdicts")
    return table


def in_workers(function, items, workers: int | None = None, tick=None) -> list:
    """[function(item) for item in items], in forked worker processes where there are two cores.

    ``function`` must be a module-level function (it reaches the workers by fork, with
    whatever the parent computed before: the claims, their forms); ``tick()`` is called
    as each result comes in.
    """
    tick = tick or (lambda: None)
    workers = _workers() if workers is None else workers
    if workers <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        done = []
        for item in items:
            done.append(function(item))
            tick()
        return done
    pool = multiprocessing.get_context("fork").Pool(workers, initializer=_quiet_worker)
    try:
        done = []
        for result in pool.imap(function, items, chunksize=1):  # in order, as they come
            done.append(result)
            tick()
        pool.close()  # workers finish and exit on their own: no signal, nothing printed
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
    return done


def _quiet_worker() -> None:
    """A worker leaves interrupts to its parent and dies quietly when terminated.

    (The parent's handlers, e.g. the command line's SIGTERM -> exception, are inherited
    by fork and would print a traceback in a worker the pool terminates.)
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)

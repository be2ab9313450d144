"""The one comparison of a recorded expectation with a computed result: verdict, condition, exact set.

Every place that asks "is this still what was recorded?" comes here: the document's
own record (``report.Row.matches``, ``claims/expected_verdicts.json``), the claims files
of ``whitenoise-verify check FILE.toml`` and of the pytest plugin, and
``check STATEMENT --expect VERDICT --expect-set SET``.  An expectation and a result
are mappings with any of the keys ``verdict`` (one of ``verdicts.VERDICTS``),
``condition`` (the set in words, as ``holds_on`` prints it) and ``set`` (the set as
JSON, as ``holds_exactly_on`` carries it); only the keys the expectation has are
compared.

A verdict compares as text; two sets compare by meaning (``sets.same_set``: the same
union of classes, roots and N-sets whatever their order or spelling, certified root
intervals by overlap); a condition is read into a set and compared the same way.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass

from whitenoise_verify.derivations.errors import InvalidArgument

VERDICT, CONDITION, SET = "verdict", "condition", "set"
KEYS = (VERDICT, CONDITION, SET)


@dataclass(frozen=True)
class Difference:
    """One expectation the computed result no longer meets; ``computed`` is None when there is none."""

    what: str
    recorded: object
    computed: object

    def __str__(self) -> str:
        if self.computed is None:
            return f"{self.what}: recorded {_show(self.recorded)}, but this engine reports none"
        return f"{self.what}: recorded {_show(self.recorded)}, now {_show(self.computed)}"


def _show(value) -> str:
    return repr(value) if isinstance(value, str) else json.dumps(value, sort_keys=True, default=str)


def compare(expected: Mapping[str, object], computed: Mapping[str, object]) -> tuple[Difference, ...]:
    """The expectations of ``expected`` that ``computed`` does not meet, in the order of ``KEYS``.

    Examples
    --------
    >>> compare({"verdict": "exact"}, {"verdict": "exact", "condition": "omega any real"})
    ()
    >>> [str(d) for d in compare({"verdict": "exact"}, {"verdict": "asymptotic only"})]
    ["verdict: recorded 'exact', now 'asymptotic only'"]
    >>> compare({"set": [["nonzero"], ["any"]]}, {"set": [["any"], ["nonzero"]]})
    ()
    """
    unknown = set(expected) - set(KEYS)
    assert not unknown, f"not an expectation: {sorted(unknown)}"
    same = {VERDICT: _same_verdict, CONDITION: _same_condition, SET: _same_set}
    found = []
    for key in KEYS:
        if key not in expected:
            continue
        recorded, now = expected[key], computed.get(key)
        if now is None or not same[key](recorded, now):
            found.append(Difference(key, recorded, now))
    return tuple(found)


def _same_verdict(recorded, computed) -> bool:
    return recorded == computed


def _same_condition(recorded, computed) -> bool:
    return recorded == computed


def _same_set(recorded, computed) -> bool:
    """By meaning (``sets.same_set``): the same union of classes, roots and N-sets, in any order or spelling."""
    from whitenoise_verify.derivations.sets import ExactSet, same_set

    try:
        return same_set(ExactSet.from_json(recorded), ExactSet.from_json(computed))
    except (KeyError, TypeError, ValueError, AssertionError):  # not a set at all: only the same JSON is the same
        return canonical_set(recorded) == canonical_set(computed)


def canonical_set(value):
    """A set's JSON with the union's alternatives in one order (anything else is returned as it is)."""
    if not isinstance(value, list):
        return value
    return sorted(value, key=lambda alternative: json.dumps(alternative, sort_keys=True, default=str))


# --- expectations as a user writes them --------------------------------------------------------


def check_verdict(value: object, name: str = "expected_verdict") -> str:
    """``value`` if it is a verdict of the suite's vocabulary, else an ``InvalidArgument`` naming it."""
    from whitenoise_verify.derivations.verdicts import VERDICTS

    if value not in VERDICTS:
        raise InvalidArgument(f"{name}={value!r} is not a verdict; allowed: {', '.join(map(repr, VERDICTS))}")
    return value  # type: ignore[return-value]


def check_set(value: object, name: str = "expected_set") -> list:
    """``value`` if it is a set in the JSON the output carries (``holds_exactly_on``), else an ``InvalidArgument``."""
    from whitenoise_verify.derivations import sets

    example = '[[{"q": 1, "r": [0], "zero": false}]] (omega a nonzero integer) or [["any"]]'
    if not isinstance(value, list) or not all(isinstance(a, (list, dict)) for a in value):
        raise InvalidArgument(f"{name}={_show(value)} is not a set: a list of alternatives such as {example}")
    try:
        sets.ExactSet.from_json(value)
    # from_json reads by indexing and Classes checks its residues with assert: these are its refusals.
    except (KeyError, TypeError, ValueError, AssertionError):
        raise InvalidArgument(f"{name}={_show(value)} is not a set in the output's JSON format, "
                              f"such as {example}") from None
    return value


def read_set(text: str, name: str = "--expect-set") -> list:
    """A set given as JSON text on the command line, checked like ``check_set``."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError as error:
        raise InvalidArgument(f"{name}={text!r} is not JSON ({error.msg} at character {error.pos})") from None
    return check_set(value, name)


__all__ = ["CONDITION", "Difference", "KEYS", "SET", "VERDICT", "canonical_set", "check_set", "check_verdict",
           "compare", "read_set"]

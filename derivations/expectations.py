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
intervals by overlap); a condition is read into a set by ``sets.reader`` (what
``holds_on`` prints, or a person's spelling of it: "omega is an integer other than 0",
"omega in Z \\ {0}") and compared the same way, so a recorded "omega is a nonzero
integer" is met by a computed "omega a nonzero integer".  A recorded condition that
cannot be read is an ``InvalidArgument`` (a usage error), never a difference.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field

from whitenoise_verify.derivations.errors import InvalidArgument

VERDICT, CONDITION, SET = "verdict", "condition", "set"
KEYS = (VERDICT, CONDITION, SET)


@dataclass(frozen=True)
class Difference:
    """One expectation the computed result no longer meets; ``computed`` is None when there is none.

    ``read_as`` is a recorded condition as the reader understood it, in the suite's words
    (None when that is how it was written).
    """

    what: str
    recorded: object
    computed: object
    read_as: str | None = field(default=None, compare=False)

    def __str__(self) -> str:
        recorded = _show(self.recorded) + (f" (read as {self.read_as!r})" if self.read_as else "")
        if self.computed is None:
            return f"{self.what}: recorded {recorded}, but this engine reports none"
        return f"{self.what}: recorded {recorded}, now {_show(self.computed)}"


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
    >>> compare({"condition": "omega is an integer other than 0"}, {"condition": "omega a nonzero integer"})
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
            found.append(Difference(key, recorded, now, _read_as(recorded) if key == CONDITION else None))
    return tuple(found)


def _same_verdict(recorded, computed) -> bool:
    return recorded == computed


def _same_condition(recorded, computed) -> bool:
    """Both read into sets (``sets.reader``) and compared by meaning, over the components the suite names.

    An unreadable record is the user's InvalidArgument; the suite's own words always read
    back (``tests/test_conditions.py``), so a computed condition that does not is a bug.
    """
    from whitenoise_verify.derivations.sets import same_set
    from whitenoise_verify.derivations.sets.reader import condition_names, read_condition

    if recorded is None or not isinstance(computed, str):
        return recorded == computed
    mine = condition_names(recorded, "expected_condition")
    try:
        names = condition_names(computed) or mine or ("omega",)
        now = read_condition(computed, "the computed condition", names)
    except InvalidArgument as error:
        raise AssertionError(f"the suite's own words do not read back: {error}") from None
    if mine not in (None, names):
        return False  # over other components (omega against omega_1, omega_2): not the same set
    return same_set(read_condition(recorded, "expected_condition", names), now)


def _read_as(recorded) -> str | None:
    from whitenoise_verify.derivations.sets.reader import read_condition

    if not isinstance(recorded, str):
        return None
    words = read_condition(recorded, "expected_condition").words
    return None if words == recorded else words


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


def check_condition(value: object, name: str = "expected_condition") -> str:
    """``value`` if it is a set in words the reader understands (``docs/ci.md``), else a one-line ``InvalidArgument``.

    >>> check_condition("omega is a nonzero integer")
    'omega is a nonzero integer'
    """
    from whitenoise_verify.derivations.sets.reader import read_condition

    read_condition(value, name)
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


__all__ = ["CONDITION", "Difference", "KEYS", "SET", "VERDICT", "canonical_set", "check_condition", "check_set",
           "check_verdict", "compare", "read_set"]

"""The suite's quantities at a point (N, omega), exactly: SymPy numbers such as 253/128 or 1 + 504/pi^2.

Each quantity is one of the closed forms of ``quantities`` and ``induction`` (valid for
every real omega, omega = 0 included, and every N >= 1); a value is that form with N
and omega substituted, sinc(a) written sin(a)/a where a != 0 (so that SymPy can
evaluate sin at rational multiples of pi), and simplified.  Nothing is rounded:
``.evalf(digits)`` gives as many digits as wanted.  omega may be an int, a
``Fraction``, a SymPy number or text (``"1/4"``, ``"0.25"`` read as 1/4 exactly,
``"sqrt(2)"``, ``"pi/7"``: ``statements.numbers``); a float is refused, since its exact
value (0.1 is 3602879701896397/2^55) is rarely the number meant.
"""

from __future__ import annotations

import numbers
from fractions import Fraction

import sympy as sp

from whitenoise_verify.derivations.errors import InvalidArgument, check_basis
from whitenoise_verify.derivations.induction import partial_moment, step_residual
from whitenoise_verify.derivations.model import K as K_symbol, N as N_symbol, n as n_symbol, omega as omega_symbol
from whitenoise_verify.derivations.quantities import anisotropy, anisotropy_db, mean_power, power_variance, second_moment

QUANTITIES = {
    "mean": "E[P(omega)], the radial mean at one frequency (Eq. 4, 8)",
    "second_moment": "E[P(omega)^2] (Eq. 11, 18)",
    "variance": "Var P(omega) (Eq. 12, 19)",
    "R": "R(n; N) = E|G_n|^2 / N, the document's R^n (n = N: the mean)",
    "S": "S(n; N) = E|G_n|^4 / N^2, the document's S^n (n = N: the second moment)",
    "residual_R": "Delta_R, the residual of the last step of R (Eq. 6, 16)",
    "residual_S": "Delta_S, the residual of the last step of S (Eq. 10, 17)",
    "anisotropy": "Var / (K E[P]^2) of K averaged periodograms (section 2.1)",
    "anisotropy_db": "10 log10 of the anisotropy (section 2.1)",
}
"""Every quantity by its name (``-`` and ``_`` are the same: ``second-moment`` = ``second_moment``)."""

TORUS_BASES = ("complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin")


def check_quantity(quantity: object) -> str:
    name = quantity.replace("-", "_") if isinstance(quantity, str) else None
    if name not in QUANTITIES:
        raise InvalidArgument(f"quantity={quantity!r} is not known; allowed: "
                              f"{', '.join(q.replace('_', '-') for q in QUANTITIES)}")
    return name


def _integer(value: object, name: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, sp.Integer)) or not value >= low:
        raise InvalidArgument(f"{name}={value!r} must be an integer >= {low}")
    return int(value)


def exact_number(value: object, name: str = "omega") -> sp.Expr:
    """``value`` as an exact real SymPy number: an int, a Fraction, a SymPy number, or text read exactly.

    Examples
    --------
    >>> exact_number(Fraction(1, 4)), exact_number("0.25"), exact_number(sp.pi / 7), exact_number(3)
    (1/4, 1/4, pi/7, 3)
    """
    who = f"{name} {value!r}" if " " in name else f"{name}={value!r}"
    if isinstance(value, str):
        from whitenoise_verify.derivations.statements.numbers import real_number

        return real_number(value, name)
    if isinstance(value, bool):
        raise InvalidArgument(f"{who} is a bool, not a number")
    if isinstance(value, numbers.Integral):
        return sp.Integer(int(value))
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    if isinstance(value, float) or (isinstance(value, sp.Basic) and value.has(sp.Float)):
        exact = Fraction(float(value)) if isinstance(value, float) and value == value and abs(value) != float("inf") \
            else None
        shown = f", whose exact value is {exact}" if exact is not None and exact.denominator != 1 else ""
        raise InvalidArgument(f"{who} is a float{shown}: give it exactly, as text ('0.3') or a Fraction "
                              f"(Fraction(3, 10); Fraction(0.3) for the float's own value)")
    if isinstance(value, sp.Basic):
        if not value.is_number:
            raise InvalidArgument(f"{who} is not a number: it has {', '.join(sorted(map(str, value.free_symbols)))}")
        from whitenoise_verify.derivations.statements.numbers import check_real

        return check_real(value, who)
    raise InvalidArgument(f"{who} is not a number; allowed: an int, a Fraction, a SymPy number, or text such as "
                          f"'1/4', '0.25', 'sqrt(2)', 'pi/7'")


def expression(quantity: str, basis: str, runs: int | None = None) -> sp.Expr:
    """The closed form of ``quantity`` in N and omega (and n for R and S); ``runs`` is K for the anisotropy."""
    quantity, basis = check_quantity(quantity), check_basis(basis)
    if quantity in ("anisotropy", "anisotropy_db"):
        if runs is None:
            raise InvalidArgument(f"quantity={quantity!r} needs K, the number of averaged periodograms (no default; the document uses K=10)")
        form = anisotropy if quantity == "anisotropy" else anisotropy_db
        return form(basis, _integer(runs, "K", 1))
    if runs is not None:
        raise InvalidArgument(f"K={runs!r} is the anisotropy's number of runs; {quantity!r} takes no K")
    forms = {"mean": mean_power, "second_moment": second_moment, "variance": power_variance,
             "R": lambda b: partial_moment(b, "R"), "S": lambda b: partial_moment(b, "S"),
             "residual_R": lambda b: step_residual(b, "R"), "residual_S": lambda b: step_residual(b, "S")}
    return forms[quantity](basis)


def _plain(argument: sp.Expr) -> bool:
    """Whether sin(a)/a may say more than sinc(a): not for a = 3 pi / 10^100 or pi / 10^12, whose sin has no
    closed form and whose rewritten form costs simplify minutes (it factors polynomials with 10^200 in them)."""
    return all(abs(r.p) <= 10**12 and r.q <= 10**4 for r in argument.atoms(sp.Rational))


def simplified(value: sp.Expr) -> sp.Expr:
    """The shorter of two simplified forms: with sinc kept, and with sinc(a) = sin(a)/a (a != 0).

    1 - 1/64 becomes 63/64 and sinc(pi/4)^2 becomes 8/pi^2, while sinc(3 pi/10) stays
    rather than turning into nested radicals of sqrt(5).
    """
    rewritten = value.replace(lambda f: isinstance(f, sp.sinc) and f.args[0] != 0 and _plain(f.args[0]),
                              lambda f: sp.sin(f.args[0]) / f.args[0])
    forms = {sp.simplify(value), sp.simplify(rewritten)}
    return min(forms, key=lambda f: (sp.count_ops(f), sp.default_sort_key(f)))


def _decibels(ratio: sp.Expr) -> sp.Expr:
    """10 log10 of a simplified ratio (simplifying the log itself would fold it into a power)."""
    return 10 * sp.log(simplified(ratio), 10)


def at_frequency(quantity: str, basis: str, omega, K: int | None = None, n=None) -> sp.Expr:
    """The quantity at one omega as a closed form in N (e.g. variance, real, omega = 1/2: 2 - 3/(2N)).

    ``n`` (R and S only) is the number of sample terms, an integer or None for n = N.
    """
    quantity = check_quantity(quantity)
    at = {omega_symbol: exact_number(omega)}
    if quantity == "anisotropy_db":
        return _decibels(expression("anisotropy", basis, K).subs(at))
    form = expression(quantity, basis, K).subs(at)
    if n is not None:
        form = form.subs(n_symbol, _terms(quantity, n))
    return simplified(form.subs(n_symbol, N_symbol))


def _terms(quantity: str, n: object) -> int:
    if quantity not in ("R", "S"):
        raise InvalidArgument(f"n={n!r} is the number of sample terms of R(n) and S(n); {quantity!r} takes no n")
    return _integer(n, "n", 0)


def exact(quantity: str, basis: str, N: int, omega, K: int | None = None, n: int | None = None) -> sp.Expr:
    """The exact value of ``quantity`` at (N, omega): a SymPy number.

    ``n`` (R and S only, 0 <= n <= N; default N) counts the sample terms; ``K`` (the
    anisotropy only) the averaged periodograms.

    Examples
    --------
    >>> exact("variance", "real", 64, "1/2")
    253/128
    >>> exact("mean", "complex", 64, Fraction(1, 4))
    1 + 504/pi**2
    >>> exact("anisotropy", "complex", 64, 3, K=10)
    63/640
    """
    quantity = check_quantity(quantity)
    samples = _integer(N, "N", 1)
    form = expression(quantity, basis, K)
    if quantity in ("R", "S"):
        terms = samples if n is None else _terms(quantity, n)
        if terms > samples:
            raise InvalidArgument(f"n={n!r} must be at most N={samples}: R(n) and S(n) sum n of the N samples")
        form = form.subs(n_symbol, terms)
    elif n is not None:
        _terms(quantity, n)
    point = {omega_symbol: exact_number(omega), N_symbol: samples, K_symbol: K or 1}
    if quantity == "anisotropy_db":
        return _decibels(expression("anisotropy", basis, K).subs(point))
    return simplified(form.subs(point))


def torus(basis: str, w1, w2, N: int) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(E[P], E[P^2], Var P) on the 2D torus at the frequency vector (w1, w2), exactly.

    Examples
    --------
    >>> torus("complex", 1, "0.37", 64)
    (1, 127/64, 63/64)
    >>> torus("complex", "1/4", "1/2", 4)[0]
    96/pi**4 + 1
    """
    from whitenoise_verify.derivations.torus import check_torus_basis, omega1, omega2, torus_moments

    mean, second = torus_moments(check_torus_basis(basis))
    point = {omega1: exact_number(w1, "omega component"), omega2: exact_number(w2, "omega component"),
             N_symbol: _integer(N, "N", 1)}
    m, s = simplified(mean.subs(point)), simplified(second.subs(point))
    return m, s, simplified(s - m**2)


__all__ = ["QUANTITIES", "TORUS_BASES", "at_frequency", "check_quantity", "exact", "exact_number", "expression",
           "simplified", "torus"]

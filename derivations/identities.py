"""Deciding whether an expression vanishes: everywhere, under a condition, or in a limit.

Expressions here are built from sinc, sin, cos and exp of multiples of omega, powers
of omega, N and pi.  Off omega = 0 they become, after sinc(a) -> sin(a)/a and the
exponential rewrite, rational functions of z = exp(i pi omega / q), omega, N and pi,
for which ``cancel`` is a decision procedure.  omega = 0 is checked on its own, since
a printed form like sin(pi omega)^2 / (pi omega)^2 is 0/0 there.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.model import N, omega

_z = sp.Dummy("z")
_bounded = sp.Dummy("b")


def _tidy(expr: sp.Expr) -> sp.Expr:
    """A cheap normal form: rational functions are cancelled, anything else simplified."""
    expr = sp.sympify(expr)
    if expr.has(sp.nan, sp.zoo):
        return sp.nan
    if expr.has(sp.sin, sp.cos, sp.exp, sp.log, sp.sinc):
        return sp.simplify(expr)
    return sp.cancel(expr)


def _with_sinc_opened(expr: sp.Expr) -> sp.Expr:
    return expr.replace(sp.sinc, lambda a: sp.sin(a) / a)


def _phase_denominator(expr: sp.Expr) -> int:
    """The q with every phase exp(i c pi omega) an integer power of exp(i pi omega / q)."""
    q = 1
    for e in expr.atoms(sp.exp):
        ratio = sp.cancel(e.args[0] / (sp.I * sp.pi * omega))
        if ratio.is_Rational:
            q = sp.ilcm(q, ratio.q)
    return int(q)


# Values for a quick numeric look before any symbolic work: a nonzero value at one
# admissible point disproves an identity at once, and most candidate identities are false.
_SAMPLES = {
    "real": (sp.Rational(3137, 10000), sp.Rational(17213, 10000), sp.Rational(-571, 10000)),
    "positive": (3, 7, 12),
    "nonzero": (2, -3, 5),
    "nonnegative": (0, 2, 5),
    "integer": (0, 3, -2),
}


def _sample(symbol: sp.Symbol, trial: int) -> sp.Expr:
    if symbol.is_integer:
        kind = "positive" if symbol.is_positive else "nonzero" if symbol.is_nonzero else (
            "nonnegative" if symbol.is_nonnegative else "integer")
    else:
        kind = "real"
    return sp.Integer(_SAMPLES[kind][trial]) if symbol.is_integer else _SAMPLES[kind][trial]


def sample_value(expr: sp.Expr, fixed: dict) -> float | None:
    """expr as a float at ``fixed``, its other symbols at the first sample point; None if not real."""
    point = {s: _sample(s, 0) for s in expr.free_symbols} | fixed
    value = sp.sympify(expr).evalf(30, subs=point)
    if not (value.is_number and value.is_finite) or abs(sp.im(value)) > 1e-20:
        return None
    return float(sp.re(value))


def numerically_nonzero(expr: sp.Expr, trials: int = 3) -> bool:
    """True when expr is clearly nonzero (30 digits) at one of a few admissible points."""
    for trial in range(trials):
        point = {s: _sample(s, trial) for s in expr.free_symbols}
        value = sp.sympify(expr).evalf(30, subs=point)
        if value.is_number and value.is_finite and abs(complex(value)) > 1e-20:
            return True
    return False


@cache
def vanishes_off_zero(expr: sp.Expr) -> bool:
    """True iff expr is identically 0 as a function of omega != 0 (and N, k, ...)."""
    expr = sp.sympify(expr).doit()
    # Sums over the samples are opaque real quantities: each distinct one becomes a symbol.
    sums = {s: sp.Dummy("sum", real=True) for s in expr.atoms(sp.Sum)}
    expr = expr.xreplace(sums)
    if numerically_nonzero(expr):
        return False
    e = sp.expand(_with_sinc_opened(expr).rewrite(sp.exp))
    q = _phase_denominator(e)

    def to_z(arg: sp.Expr) -> sp.Expr:
        ratio = sp.expand(arg / (sp.I * sp.pi * omega))
        if ratio.is_Rational:
            return _z ** (ratio * q)
        return sp.exp(arg)

    e = e.replace(sp.exp, to_z)
    return sp.cancel(sp.together(sp.expand(e))) == 0


def value_at_zero(expr: sp.Expr) -> sp.Expr:
    """expr at omega = 0 as printed: nan when the printed form is 0/0 there."""
    return _tidy(sp.sympify(expr).doit().subs(omega, 0))


def _bounded_form(expr: sp.Expr) -> sp.Expr:
    """Replace sinc(c omega) by b/(c omega), and sin, cos, exp(i .) of omega by b, with b bounded.

    The limit omega -> oo of what is left, a rational function of omega whose
    coefficients hold b, is then decided by degrees alone.
    """
    e = sp.sympify(expr).doit()
    e = e.replace(sp.sinc, lambda a: _bounded / a if a.has(omega) else sp.sinc(a))
    e = e.replace(sp.sin, lambda a: _bounded if a.has(omega) else sp.sin(a))
    e = e.replace(sp.cos, lambda a: _bounded if a.has(omega) else sp.cos(a))
    e = e.replace(sp.exp, lambda a: _bounded if a.has(omega) and (a / sp.I).is_real else sp.exp(a))
    return sp.together(sp.expand(e))


def large_omega_value(expr: sp.Expr) -> sp.Expr | None:
    """lim_{omega -> oo} expr when it exists whatever the oscillating parts do, else None."""
    expr = sp.sympify(expr).doit()
    if not expr.has(omega):
        return _tidy(expr)
    if not expr.replace(sp.sinc, lambda a: sp.Integer(0) if a.has(omega) else sp.sinc(a)).has(omega):
        # omega only inside sinc(c omega), each -> 0: the limit is the value at sinc = 0
        # when that value is finite (the expression is continuous there).
        value = _tidy(expr.replace(sp.sinc, lambda a: sp.Integer(0) if a.has(omega) else sp.sinc(a)))
        if value.is_finite is not False and not value.has(sp.nan, sp.zoo, sp.oo):
            return value
    bounded = _bounded_form(expr)
    try:
        numerator, denominator = sp.fraction(bounded)
        num, den = sp.Poly(sp.expand(numerator), omega), sp.Poly(sp.expand(denominator), omega)
    except sp.PolynomialError:
        value = sp.limit(bounded, omega, sp.oo)
        return None if value.has(_bounded) or not value.is_finite else value
    if num.is_zero or num.degree() < den.degree():
        return sp.Integer(0)
    if num.degree() > den.degree():
        return None
    value = sp.cancel(num.LC() / den.LC())
    return None if value.has(_bounded) else value


def _large_N_logs(expr: sp.Expr) -> tuple[sp.Expr, sp.Expr | None]:
    """Split off sum_i c_i log(g_i(N)) and return (the rest, its limit), None if it diverges.

    log g = log LC(g) + deg(g) log N + o(1) for a rational function g with LC > 0 (LC and
    deg of numerator over denominator), so the sum has a finite limit exactly when
    sum_i c_i deg(g_i) = 0.
    """
    rest, log_n, constant = sp.Integer(0), sp.Integer(0), sp.Integer(0)
    for term in sp.Add.make_args(sp.expand(sp.expand_log(expr, force=True))):
        logs = [f for f in term.atoms(sp.log) if f.args[0].has(N)]
        if not logs:
            rest += term
            continue
        (log_term,) = logs
        coeff = sp.cancel(term / log_term)
        top, bottom = (sp.Poly(sp.expand(part), N) for part in sp.fraction(sp.together(log_term.args[0])))
        leading = sp.cancel(top.LC() / bottom.LC())
        if coeff.has(N) or not leading.is_positive:
            return rest, None
        log_n += coeff * (top.degree() - bottom.degree())
        constant += coeff * sp.log(leading)
    return rest, (constant if sp.cancel(log_n) == 0 else None)


def large_N_value(expr: sp.Expr) -> sp.Expr | None:
    """lim_{N -> oo} expr when finite, else None.

    Logarithms of polynomials in N are handled by their leading terms, and what is
    left, a rational function of N, by degrees.
    """
    expr = sp.sympify(expr).doit()
    if not expr.has(N):
        return expr
    if expr.has(sp.Sum):
        return None  # sums over N unspecified samples have no limit to speak of
    log_limit = sp.Integer(0)
    if any(f.args[0].has(N) for f in expr.atoms(sp.log)):
        expr, log_limit = _large_N_logs(expr)
        if log_limit is None:
            return None
    numerator, denominator = sp.fraction(sp.together(expr))
    try:
        num, den = sp.Poly(sp.expand(numerator), N), sp.Poly(sp.expand(denominator), N)
    except sp.PolynomialError:
        try:
            value = sp.limit(expr, N, sp.oo)
        except NotImplementedError:
            return None  # undecided: never rounded up to a limit
        return value + log_limit if value.is_finite else None
    if num.is_zero or num.degree() < den.degree():
        return _tidy(log_limit)
    if num.degree() > den.degree():
        return None
    return _tidy(num.LC() / den.LC() + log_limit)

"""``whitenoise-verify value`` and ``torus``: a quantity at a point, exactly, then as many digits as asked.

    value variance --basis real --N 64 --omega 1/2      253/128, its digits, and 2 - 3/(2 N) at that omega
    torus 1/4 1/2 --N 4 --basis complex                 E[P], E[P^2], Var P at the frequency vector

omega is read exactly (``derivations.statements.numbers``): integers, fractions,
decimals as the rationals they spell (0.25 is 1/4), ``1e-3``, ``sqrt(2)``, ``pi/7``.
The exact forms are simplified by SymPy, which can take minutes on some inputs
(sqrt(2)*1e-20); they are computed in a child process under ``--time-limit`` and a
memory limit, as ``check`` does, so an overrun is one line and exit 3, never a hang.
"""

from __future__ import annotations

import sympy as sp

from whitenoise_verify.io.exits import EXIT_OK
from whitenoise_verify.commands import identity
from whitenoise_verify.commands.arguments import at_least, at_least_one, typed

DIGITS_MAX = 1000
TORUS_BASES = ("complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin")


def _quantity(text: str) -> str:
    from whitenoise_verify.derivations.values import check_quantity

    return check_quantity(text)


def add_parser(subparsers) -> None:
    """The ``value`` and ``torus`` commands; ``run`` runs either."""
    from whitenoise_verify.derivations.values import QUANTITIES

    names = ", ".join(q.replace("_", "-") for q in QUANTITIES)
    p = subparsers.add_parser(
        "value", help="a quantity at (N, omega), exactly (e.g. 253/128, or a form in pi) and to --digits digits",
        description=f"The exact value of a quantity at one point. Quantities: {names}.",
        epilog="omega is read exactly: 3, 1/4, 0.25 (= 1/4), 1e-3, sqrt(2), pi/7; negative ones too (--omega -7/4).")
    p.add_argument("quantity", metavar="QUANTITY", type=typed("QUANTITY", str, "text", _quantity),
                   help=f"one of: {names}")
    p.add_argument("--basis", choices=("complex", "real"), default="complex", help="default complex")
    p.add_argument("--N", dest="n_samples", required=True, type=typed("N", int, "an integer", at_least_one("N")),
                   help="samples, N >= 1")
    p.add_argument("--omega", required=True, help="the frequency, read exactly (3, 1/4, 0.25, sqrt(2), pi/7)")
    p.add_argument("--K", dest="runs", type=typed("K", int, "an integer", at_least_one("K")),
                   help="averaged periodograms (anisotropy and anisotropy-db only)")
    p.add_argument("--n", dest="terms", type=typed("n", int, "an integer", at_least("n", 0)),
                   help="sample terms of R(n) and S(n), 0 <= n <= N (default N)")
    _digits_option(p, 30)
    p.add_argument("--json", action="store_true", help="print the value, its LaTeX and its digits as JSON")
    _time_limit_option(p)
    _add_torus_parser(subparsers)


def _add_torus_parser(subparsers) -> None:
    torus = subparsers.add_parser("torus", help="E[P], E[P^2] and Var P on the torus at a frequency vector, exactly",
                                  epilog="Each component is read exactly: 3, 1/4, 0.25 (= 1/4), sqrt(2), pi/7; "
                                         "negative ones too: torus -1/4 1/2 --N 4.")
    torus.add_argument("omega", nargs="*", help="the frequency vector: two real numbers")
    torus.add_argument("--basis", choices=TORUS_BASES, default="complex")
    torus.add_argument("--N", dest="n_samples", type=typed("N", int, "an integer", at_least_one("N")),
                       default=16, help="samples (default 16)")
    _digits_option(torus, 12)
    _time_limit_option(torus)


def _time_limit_option(p) -> None:
    from whitenoise_verify.commands.arguments import bounded_number
    from whitenoise_verify.commands.check import TIME_LIMIT, TIME_LIMIT_MAX

    p.add_argument("--time-limit", metavar="SECONDS", type=bounded_number("time-limit", 1.0, TIME_LIMIT_MAX),
                   default=TIME_LIMIT, help=f"wall-clock seconds the exact forms may take (default {TIME_LIMIT:g}, "
                   f"at most {TIME_LIMIT_MAX:g}); past it the run stops with exit 3")


def _bounded(args, fn, what: str):
    """``fn()`` under --time-limit and check's memory limit (an overrun: one line, exit 3)."""
    from whitenoise_verify.commands.check import MEMORY_LIMIT_GIB
    from whitenoise_verify.io.bounded import call_bounded

    return call_bounded(fn, args.time_limit, int(MEMORY_LIMIT_GIB * 2**30), what)


def _digits_option(p, default: int) -> None:
    p.add_argument("--digits", type=typed("digits", int, "an integer", at_least("digits", 1, DIGITS_MAX)),
                   default=default, help=f"significant digits of the decimal value (default {default}, "
                                         f"at most {DIGITS_MAX})")


def plain(value: sp.Expr) -> str:
    """The exact value as the statement grammar writes it: 1 + 504/pi^2."""
    return sp.sstr(value).replace("**", "^")


WORKING_DIGITS = (200, 2000, 20000)  # evalf's working precision, raised until every asked digit is right


def decimal(value: sp.Expr, digits: int) -> str:
    """``digits`` significant digits of the exact value (an exact 0 is 0).

    evalf's default working precision silently gives fewer digits where the closed form
    cancels (Var P at omega = 3e-40 is 2.89e-157: 14 digits, not 30); ``strict`` says so and
    the precision is raised.
    """
    from sympy.core.evalf import PrecisionExhausted

    from whitenoise_verify.io import EnvironmentFailure

    if value == 0:
        return "0"
    for working in WORKING_DIGITS:
        try:
            shown = sp.N(value, digits, maxn=working + digits, strict=True)
            break
        except PrecisionExhausted:
            continue
    else:
        raise EnvironmentFailure(f"{digits} digits of {sp.sstr(value)[:60]} need more than {WORKING_DIGITS[-1]} "
                                 "digits of working precision")
    if not shown.is_real:
        raise AssertionError(f"a quantity came out complex: {value}")  # the closed forms are real
    return sp.sstr(shown, full_prec=True)


def run(args) -> int:
    return run_torus(args) if args.command == "torus" else run_value(args)


def run_value(args) -> int:
    from whitenoise_verify.derivations.values import at_frequency, exact, exact_number

    omega = exact_number(args.omega)

    def compute():
        value = exact(args.quantity, args.basis, args.n_samples, omega, K=args.runs, n=args.terms)
        every_n = None if args.terms is not None else at_frequency(args.quantity, args.basis, omega, K=args.runs)
        return value, every_n, decimal(value, args.digits)

    value, every_n, digits = _bounded(args, compute, f"the value at omega = {plain(omega)[:40]}")
    where = f"N = {args.n_samples}, omega = {plain(omega)}" + (f", K = {args.runs}" if args.runs else "") \
        + (f", n = {args.terms}" if args.terms is not None else "")
    name = args.quantity.replace("_", "-")
    if args.json:
        print(identity.dumps({"quantity": name, "basis": args.basis, "N": args.n_samples, "omega": plain(omega),
                              "K": args.runs, "n": args.terms, "exact": plain(value), "latex": sp.latex(value),
                              "digits": args.digits, "value": digits,
                              "every_N": None if every_n is None else plain(every_n)}, indent=1))
        return EXIT_OK
    print(f"{name}, {args.basis} basis, {where}")
    print(f"  exact     {plain(value)}")
    print(f"  value     {digits}  ({args.digits} digits)")
    if every_n is not None:
        print(f"  every N   {plain(every_n)}  (at omega = {plain(omega)})")
    return EXIT_OK


def run_torus(args) -> int:
    from whitenoise_verify.derivations.torus import check_frequency_vector
    from whitenoise_verify.derivations.values import exact_number, torus

    w1, w2 = (exact_number(w, "omega component") for w in check_frequency_vector(args.omega))

    def compute():
        return [(v, decimal(v, args.digits)) for v in torus(args.basis, w1, w2, args.n_samples)]

    values = _bounded(args, compute, f"the torus values at omega = ({plain(w1)[:30]}, {plain(w2)[:30]})")
    print(f"torus, {args.basis} basis, omega = ({plain(w1)}, {plain(w2)}), N = {args.n_samples}")
    for label, (v, digits) in zip(("E[P]  ", "E[P^2]", "Var P "), values):
        print(f"  {label} = {plain(v)}" + ("" if v.is_Integer else f" = {digits}"))
    return EXIT_OK


__all__ = ["add_parser", "decimal", "plain", "run", "run_torus", "run_value"]

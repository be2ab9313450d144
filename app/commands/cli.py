"""whitenoise-verify: check the white-noise radial mean / anisotropy derivation.

Exit status (whitenoise_verify.io.exits): 0 every check as recorded, 1 a verdict or a Monte
Carlo outcome differs, 2 a usage error, 3 the environment failed (disk full, out of
memory, a tool missing), 4 a bug, 130 interrupted, 141 broken pipe, 143 terminated.
"""

from __future__ import annotations

import argparse
import importlib

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import exits
from whitenoise_verify.io.exits import EXIT_DIFFERS as EXIT_MISMATCH, EXIT_OK

from whitenoise_verify.commands import identity, montecarlo as montecarlo_command
from whitenoise_verify.commands.arguments import at_least_one as _at_least_one, typed as _argument
from whitenoise_verify.commands.outputs import OutputError

COMMAND_MODULES: tuple[str, ...] = ("rings", "surface", "check")
"""Commands that live in their own module (``whitenoise_verify.commands.<name>``), each with
``add_parser(subparsers)`` and ``run(args) -> int``; listed here to be registered."""

SPHERE_L_MAX = 50  # `sphere l 0` takes about 2.6 s here at l = 50, 10.5 s at l = 80 (measured, /usr/bin/time)
BENCH_REPEAT_MAX = 20  # each repeat is a cold symbolic run of about 8 s


class UsageError(Exception):
    """A mistake in the command line; reported as one line, exit 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's default prints the whole usage
        raise UsageError(message)


def run_symbolic(as_json: bool, verbose: bool = False, markdown: bool = False, record: bool = False) -> int:
    from whitenoise_verify.derivations.report import rows

    from whitenoise_verify.commands import symbolic_report

    table = rows()
    if record:
        from whitenoise_verify.derivations.report import record as write_record

        print(f"wrote the {len(table)} verdicts to {write_record(table)}")
        return EXIT_OK
    if as_json:
        print(identity.dumps([r.as_json() for r in table], indent=2))
    elif markdown:
        print(symbolic_report.markdown(table), end="")
    else:
        print(symbolic_report.text(table, verbose=verbose))
    return EXIT_OK if all(r.matches for r in table) else EXIT_MISMATCH


def run_latex(directory: str, pdf: bool) -> int:
    from whitenoise_verify.derivations.latex import document

    from whitenoise_verify.commands.outputs import build_pdf, output_directory, write_atomic

    out = output_directory(directory)
    text, snippets = document()
    tex = write_atomic(out / "derivation.tex", text)
    for name, body in snippets.items():
        write_atomic(out / name, body)
    print(f"wrote {tex} and {len(snippets)} snippets ({', '.join(list(snippets)[:3])}, ...) in {out}")
    if not pdf:
        return EXIT_OK
    built, pages = build_pdf(tex)  # no TeX, or TeX failing: EnvironmentFailure, exit 3
    print(f"wrote {built}: {pages}")
    return EXIT_OK


def run_plot(directory: str, seed: int) -> int:
    from whitenoise_verify.numeric.plots.figures import figures

    from whitenoise_verify.commands.outputs import output_directory, save_figure_atomic

    out = output_directory(directory)
    for name, figure in figures(seed=seed):
        for suffix in (".png", ".pdf"):
            print(f"wrote {save_figure_atomic(figure, out / (name + suffix))}")
    return EXIT_OK


def run_sphere(l: int, m: int, n_samples: int) -> int:
    import sympy as sp

    from whitenoise_verify.derivations import N
    from whitenoise_verify.derivations.general import general_variance, kappa
    from whitenoise_verify.derivations.sphere import check_degree_order, kappa_lm

    check_degree_order(l, m)
    _check_degree_bound(l)
    k = kappa_lm(l, m)
    var = general_variance("real").subs(kappa, k)
    print(f"Y_{l},{m} on the sphere (uniform sampling): kappa = E Y^4 = {k} = {float(k):.12g}")
    print(f"  E[P] = 1,  Var P = {sp.sstr(sp.factor(var))} = {float(var.subs(N, n_samples)):.12g} at N = {n_samples}")
    return EXIT_OK


def run_torus(vector: list[str], basis: str, n_samples: int) -> int:
    import mpmath
    import sympy as sp

    from whitenoise_verify.derivations import N
    from whitenoise_verify.derivations.torus import check_frequency_vector, omega1, omega2, torus_moments

    w1, w2 = (_finite(v) for v in check_frequency_vector(vector))
    mean, second = torus_moments(basis)
    point = {omega1: sp.Float(w1, 30), omega2: sp.Float(w2, 30), N: n_samples}
    values = [complex(sp.N(e.subs(point), 20)).real for e in (mean, second, second - mean**2)]
    print(f"torus, {basis} basis, omega = ({w1:g}, {w2:g}), N = {n_samples}: "
          f"E[P] = {mpmath.nstr(values[0], 12)}, E[P^2] = {mpmath.nstr(values[1], 12)}, "
          f"Var P = {mpmath.nstr(values[2], 12)}")
    return EXIT_OK


def _check_degree_bound(l: int) -> int:
    if l > SPHERE_L_MAX:
        raise InvalidArgument(f"l={l} is above the bound l <= {SPHERE_L_MAX} of this command "
                              f"(the exact kappa_lm takes about 3 s at l = {SPHERE_L_MAX} and grows fast: 10 s at l = 80)")
    return l


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InvalidArgument(f"omega component {text!r} is not a number") from None
    if not (abs(value) < float("inf")):
        raise InvalidArgument(f"omega component {text!r} must be a finite real number")
    return value


def run_bench(repeat: int) -> int:
    from whitenoise_verify.commands.bench import (campaign_figures, huge_run_memory, kernel_throughput,
        surface_bench, symbolic_figures)

    for figures in (kernel_throughput, campaign_figures, huge_run_memory, surface_bench, lambda: symbolic_figures(repeat)):
        for line in figures():
            print(line, flush=True)
    return EXIT_OK


def _repeat_in_range(value: int) -> int:
    if not 1 <= value <= BENCH_REPEAT_MAX:
        raise InvalidArgument(f"repeat={value} must be from 1 to {BENCH_REPEAT_MAX} (each is a cold run of about 8 s)")
    return value


def _check_seed(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_seed
    return check_seed(value)


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="whitenoise-verify", description=__doc__.splitlines()[0],
                epilog="Without a command: the symbolic check and the Monte Carlo campaign, as a short report. "
                       "Exit status: 0 all as recorded, 1 a verdict or check differs, 2 usage error, "
                       "3 environment failed (disk full, out of memory, tool missing), 4 bug, "
                       "130 interrupted, 141 broken pipe, 143 terminated.")
    p.add_argument("--version", action="version", version=f"%(prog)s {identity.version()}",
                   help="print the version and exit")
    p.add_argument("--verbose", action="store_true",
                   help="without a command: every claim's details and the full Monte Carlo tables")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    sym = sub.add_parser("symbolic", help="check every claim of the document symbolically")
    sym.add_argument("--json", action="store_true", help="print the claims and verdicts as JSON")
    sym.add_argument("--markdown", action="store_true", help="print the verdict table as the README shows it")
    sym.add_argument("--record", action="store_true",
                     help="after reviewing every change: write the verdicts as the new record (expected_verdicts.json)")
    sym.add_argument("--verbose", action="store_true", default=argparse.SUPPRESS,
                     help="after the summary table, each claim's statement, rebuilt form and reason")
    montecarlo_command.add_parser(sub)
    tex = sub.add_parser("latex", help="write derivation.tex, one snippet per equation and the verdict table")
    tex.add_argument("-o", dest="directory", default="out", help="output directory (default ./out)")
    tex.add_argument("--pdf", action="store_true",
                     help="also compile derivation.pdf with pdflatex or latexmk (exit 3 if neither works)")
    plot = sub.add_parser("plot", help="draw the radial mean, anisotropy and threshold figures (PNG and PDF)")
    plot.add_argument("-o", dest="directory", default="out", help="output directory (default ./out)")
    plot.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0,
                      help="seed of the Monte Carlo points (default 0)")
    sphere = sub.add_parser("sphere", help="kappa_lm and Var P of a real spherical harmonic, exactly")
    sphere.add_argument("l", type=_argument("l", int, "an integer", lambda v: v),
                        help=f"degree, 1 <= l <= {SPHERE_L_MAX}")
    sphere.add_argument("m", type=_argument("m", int, "an integer", lambda v: v), help="order, |m| <= l")
    sphere.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
                        default=16, help="samples (default 16)")
    torus = sub.add_parser("torus", help="E[P], E[P^2] and Var P on the torus at a real frequency vector")
    torus.add_argument("omega", nargs="*", help="the frequency vector: two real numbers")
    torus.add_argument("--basis", choices=("complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin"), default="complex")
    torus.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
                       default=16, help="samples (default 16)")
    bench = sub.add_parser("bench", help="measure the speed goals")
    bench.add_argument("--repeat", type=_argument("repeat", int, "an integer", _repeat_in_range), default=3,
                       help=f"runs to time, 1 to {BENCH_REPEAT_MAX} (default 3)")
    for name in COMMAND_MODULES:
        _register(sub, importlib.import_module(f"{__package__}.{name}"))
    return p


_MODULE_RUNNERS: dict[str, object] = {}


def _register(sub, module) -> None:
    """Let ``module`` add its subcommand(s), and remember its ``run`` for each name it added."""
    before = set(sub.choices)
    module.add_parser(sub)
    for name in set(sub.choices) - before:
        _MODULE_RUNNERS[name] = module.run


def _montecarlo_text(result, verbose: bool) -> str:
    """The Monte Carlo report: a summary by group by default, every check with ``verbose``."""
    from whitenoise_verify.commands import montecarlo_report

    return montecarlo_report.text(result, verbose=verbose)


def _montecarlo_verdict(result) -> str:
    bad = [c for c in result.checks if not c.ok]
    line = (f"{len(result.checks) - len(bad)} of {len(result.checks)} checks as expected "
            f"(seed {result.seed}, --runs {result.base_runs})")
    if bad:
        shown = ", ".join(f"{c.label} ({c.basis}, N = {c.N})" for c in bad[:3])
        line += f"; NOT as expected: {shown}" + (f" and {len(bad) - 3} more" if len(bad) > 3 else "")
    return line


def run_everything(verbose: bool = False) -> int:
    """The main command: the verdicts' summary table, the Monte Carlo summary, a two-line verdict."""
    from whitenoise_verify.derivations.report import rows

    from whitenoise_verify.commands import symbolic_report

    table = rows()
    print(symbolic_report.summary_table(table))
    if verbose:
        print("\n" + symbolic_report.details(table))
    print()
    result = montecarlo_command.campaign(0, montecarlo_command.DEFAULT_RUNS, montecarlo_command.default_workers())
    print(_montecarlo_text(result, verbose))
    print()
    print(f"symbolic:    {symbolic_report.verdict_line(table)}")
    print(f"Monte Carlo: {_montecarlo_verdict(result)}")
    return EXIT_OK if all(r.matches for r in table) and result.ok else EXIT_MISMATCH


_COMMANDS = {
    "symbolic": lambda a: run_symbolic(a.json, getattr(a, "verbose", False), a.markdown, a.record),
    "montecarlo": montecarlo_command.run,
    "latex": lambda a: run_latex(a.directory, a.pdf),
    "plot": lambda a: run_plot(a.directory, a.seed),
    "sphere": lambda a: run_sphere(a.l, a.m, a.n_samples),
    "torus": lambda a: run_torus(a.omega, a.basis, a.n_samples),
    "bench": lambda a: run_bench(a.repeat),
    None: lambda a: run_everything(a.verbose),
}

OWN_PACKAGES = ("whitenoise_verify",)


def _dispatch(argv: list[str] | None) -> int:
    args = parser().parse_args(argv)
    run = _MODULE_RUNNERS.get(args.command) or _COMMANDS[args.command]
    return run(args)


def main(argv: list[str] | None = None) -> int:
    """The command line; every ending becomes one of the exit codes of ``whitenoise_verify.io.exits``."""
    return exits.run_command(lambda: _dispatch(argv), prog="whitenoise-verify",
                             usage_errors=(UsageError, OutputError, InvalidArgument), own_packages=OWN_PACKAGES)

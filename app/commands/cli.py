"""whitenoise-verify: check the white-noise radial mean / anisotropy derivation.

Exit status (whitenoise_verify.io.exits): 0 every check as recorded, 1 a verdict or a Monte
Carlo outcome differs, 2 a usage error, 3 the environment failed (disk full, out of
memory, a tool missing), 4 a bug, 130 interrupted, 141 broken pipe, 143 terminated.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import exits
from whitenoise_verify.io.exits import EXIT_DIFFERS as EXIT_MISMATCH, EXIT_OK

from whitenoise_verify.commands import identity, montecarlo as montecarlo_command
from whitenoise_verify.commands.arguments import at_least_one as _at_least_one, typed as _argument
from whitenoise_verify.commands.outputs import OutputError

COMMAND_MODULES: tuple[str, ...] = ("rings", "surface", "check", "value")
"""Commands that live in their own module (``whitenoise_verify.commands.<name>``), each with
``add_parser(subparsers)`` and ``run(args) -> int``; listed here to be registered."""

SPHERE_L_MAX = 50  # `sphere l 0` takes about 2.6 s here at l = 50, 10.5 s at l = 80 (measured, /usr/bin/time)
BENCH_REPEAT_MAX = 20  # each repeat is a cold symbolic run of about 8 s


class UsageError(Exception):
    """A mistake in the command line; reported as one line, exit 2."""


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # A negative number is a value, not an option: `torus -1e5 0.3`, `--omega -7/4`, `-pi/7`,
        # `-sqrt(2)` (argparse before 3.13 knows only -5 and -.5 as numbers, so the others would be
        # unknown options). No option of ours starts with a digit, a dot, 'pi(' 'pi/' or 'sqrt'.
        self._negative_number_matcher = re.compile(
            r"^-(?:[0-9.].*|(?:pi|sqrt)(?:[(/*].*)?|inf|infinity|nan)$", re.IGNORECASE)

    def error(self, message: str) -> None:  # argparse's default prints the whole usage
        raise UsageError(message)

    def _print_message(self, message: str, file=None) -> None:
        # argparse swallows OSError here, so --help into a closed pipe would exit 0: let it through (141)
        if message:
            (file or sys.stderr).write(message)


def _width(wide: bool) -> int | None:
    from whitenoise_verify.commands.columns import WIDTH

    return None if wide else WIDTH


def checked_rows(desc: str = "symbolic") -> list:
    """report.rows() with a progress bar on stderr (shown on a terminal, after the first second)."""
    from tqdm import tqdm

    from whitenoise_verify.derivations import claims
    from whitenoise_verify.derivations.report import rows

    with tqdm(total=len(claims()), desc=desc, unit="claim", file=sys.stderr, delay=1.0, disable=None) as bar:
        return rows(tick=bar.update)


def run_symbolic(as_json: bool, verbose: bool = False, markdown: bool = False, wide: bool = False,
                 record: bool = False) -> int:
    from whitenoise_verify.commands import symbolic_report

    table = checked_rows()
    if record:
        from whitenoise_verify.derivations.report import record as write_record

        print(f"wrote the {len(table)} verdicts to {write_record(table)}")
        return EXIT_OK
    if as_json:
        print(identity.dumps([r.as_json() for r in table], indent=2))
    elif markdown:
        print(symbolic_report.markdown(table), end="")
    else:
        print(symbolic_report.text(table, verbose=verbose, width=_width(wide)))
    return EXIT_OK if all(r.matches for r in table) else EXIT_MISMATCH


def run_latex(directory: str, pdf: bool, tags: str = "document") -> int:
    from tqdm import tqdm

    from whitenoise_verify.derivations import claims
    from whitenoise_verify.derivations.latex_document import document

    from whitenoise_verify.commands.outputs import build_pdf, output_directory, write_atomic

    out = output_directory(directory)
    with tqdm(total=2 * len(claims()), desc="latex", unit="step", file=sys.stderr, delay=1.0, disable=None) as bar:
        text, files = document(tags, tick=bar.update)
    tex = write_atomic(out / "derivation.tex", text)
    for name, body in files.items():
        write_atomic(out / name, body)
    formulas = sum(name.endswith(".formula.tex") for name in files)
    print(f"wrote {tex}, {formulas} formula snippets (eq01.formula.tex, ...), {formulas} annotated ones "
          f"(eq01.tex, ...), verdicts.tex and whitenoise-verify.sty in {out}")
    if not pdf:
        return EXIT_OK
    built, pages = build_pdf(tex)  # no TeX, or TeX failing: EnvironmentFailure, exit 3
    print(f"wrote {built}: {pages}")
    return EXIT_OK


PLOT_FORMATS = ("png", "pdf", "svg")
PLOT_N_MAX, PLOT_K_MAX = 4096, 100  # the spectrum figure draws 400 K sets of N points at 96 frequencies
PLOT_DPI_RANGE = (50, 1200)


def run_plot(directory: str, seed: int, n_samples: int | None = None, runs_k: int = 10, dpi: int = 150,
             formats: tuple[str, ...] = ("png", "pdf")) -> int:
    import matplotlib.pyplot as plt
    from tqdm import tqdm

    from whitenoise_verify.numeric.plots.figures import figures, work_units

    from whitenoise_verify.commands.outputs import output_directory, save_figure_atomic

    out = output_directory(directory)
    with tqdm(total=work_units(runs_k), desc="plot", unit="part", file=sys.stderr, delay=1.0, disable=None) as bar:
        for name, figure in figures(seed=seed, n_samples=n_samples, runs_k=runs_k, tick=bar.update):
            for suffix in dict.fromkeys(formats):
                bar.write(f"wrote {save_figure_atomic(figure, out / f'{name}.{suffix}', dpi=dpi)}", file=sys.stdout)
            plt.close(figure)
    return EXIT_OK


def _plot_samples(value: int) -> int:
    if not 2 <= value <= PLOT_N_MAX:
        raise InvalidArgument(f"N={value} must be from 2 (an anisotropy needs two samples) to {PLOT_N_MAX}")
    return value


def _plot_runs(value: int) -> int:
    if not 1 <= value <= PLOT_K_MAX:
        raise InvalidArgument(f"K={value} must be from 1 to {PLOT_K_MAX}")
    return value


def _plot_dpi(value: int) -> int:
    low, high = PLOT_DPI_RANGE
    if not low <= value <= high:
        raise InvalidArgument(f"dpi={value} must be from {low} to {high}")
    return value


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


def _check_degree_bound(l: int) -> int:
    if l > SPHERE_L_MAX:
        raise InvalidArgument(f"l={l} is above the bound l <= {SPHERE_L_MAX} of this command "
                              f"(the exact kappa_lm takes about 3 s at l = {SPHERE_L_MAX} and grows fast: 10 s at l = 80)")
    return l


def run_bench(repeat: int) -> int:
    from whitenoise_verify.commands.bench import (campaign_figures, huge_run_memory, kernel_throughput,
        surface_bench, symbolic_figures, target_figures)

    for figures in (kernel_throughput, campaign_figures, target_figures, huge_run_memory, surface_bench,
                    lambda: symbolic_figures(repeat)):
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
    p.add_argument("--wide", action="store_true",
                   help="without a command: one line per row and sentence, however long (default: 100 columns)")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    sym = sub.add_parser("symbolic", help="check every claim of the document symbolically")
    sym.add_argument("--json", action="store_true", help="print the claims and verdicts as JSON")
    sym.add_argument("--markdown", action="store_true", help="print the verdict table as the README shows it")
    sym.add_argument("--record", action="store_true",
                     help="after reviewing every change: write the verdicts as the new record (expected_verdicts.json)")
    sym.add_argument("--verbose", action="store_true", default=argparse.SUPPRESS,
                     help="after the summary table, each claim's statement, rebuilt form and reason")
    sym.add_argument("--wide", action="store_true", default=argparse.SUPPRESS,
                     help="one line per row and sentence, however long (default: within 100 columns)")
    montecarlo_command.add_parser(sub)
    tex = sub.add_parser("latex", help="write derivation.tex, two snippets per claim (eq19.formula.tex, eq19.tex), "
                                       "the verdict table and whitenoise-verify.sty")
    tex.add_argument("-o", dest="directory", default="out", help="output directory, created if needed (default ./out)")
    tex.add_argument("--pdf", action="store_true",
                     help="also compile derivation.pdf with pdflatex or latexmk (exit 3 if neither works)")
    tex.add_argument("--tags", choices=("document", "none"), default="document",
                     help="document: the printed equations carry the document's numbers (\\tag{19}); none: they "
                          "are numbered by the paper that inputs them (default document)")
    plot = sub.add_parser("plot", help="draw the radial mean, anisotropy, threshold, sphere and torus figures")
    plot.add_argument("-o", dest="directory", default="out", help="output directory, created if needed (default ./out)")
    plot.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0,
                      help="seed of the Monte Carlo points (default 0)")
    plot.add_argument("--N", dest="n_samples", metavar="N", type=_argument("N", int, "an integer", _plot_samples), default=None,
                      help=f"samples per point set of the spectrum, sphere and torus figures, 2 to {PLOT_N_MAX} "
                           "(default: 64, and 16 on the sphere)")
    plot.add_argument("--K", dest="runs_k", metavar="K", type=_argument("K", int, "an integer", _plot_runs), default=10,
                      help=f"averaged periodograms, 1 to {PLOT_K_MAX} (default 10, the document's)")
    plot.add_argument("--dpi", type=_argument("dpi", int, "an integer", _plot_dpi), default=150,
                      help=f"resolution of PNG files, {PLOT_DPI_RANGE[0]} to {PLOT_DPI_RANGE[1]} (default 150)")
    plot.add_argument("--format", dest="formats", action="append", choices=PLOT_FORMATS,
                      help="file format, repeatable: pdf, png, svg (default png and pdf)")
    sphere = sub.add_parser("sphere", help="kappa_lm and Var P of a real spherical harmonic, exactly")
    sphere.add_argument("l", type=_argument("l", int, "an integer", lambda v: v),
                        help=f"degree, 1 <= l <= {SPHERE_L_MAX}")
    sphere.add_argument("m", type=_argument("m", int, "an integer", lambda v: v), help="order, |m| <= l")
    sphere.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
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


def _montecarlo_text(result, verbose: bool, width: int | None = None) -> str:
    """The Monte Carlo report: a summary by group by default, every check with ``verbose``."""
    from whitenoise_verify.commands import montecarlo_report

    return montecarlo_report.text(result, verbose=verbose, width=width)


def _montecarlo_verdict(result) -> str:
    bad = [c for c in result.checks if not c.ok]
    line = (f"{len(result.checks) - len(bad)} of {len(result.checks)} checks as expected "
            f"(seed {result.seed}, --runs {result.base_runs})")
    if bad:
        shown = ", ".join(f"{c.label} ({c.basis}, N = {c.N})" for c in bad[:3])
        line += f"; NOT as expected: {shown}" + (f" and {len(bad) - 3} more" if len(bad) > 3 else "")
    return line


def run_everything(verbose: bool = False, wide: bool = False) -> int:
    """The main command: the verdicts' summary table, the Monte Carlo summary, then the scientific verdict
    (the document's statements counted, the false ones that matter) and the two regression lines."""
    from whitenoise_verify.derivations.report import rows

    from whitenoise_verify.commands import columns, symbolic_report

    width = _width(wide)
    table = rows()
    print(symbolic_report.summary_table(table, width))
    if verbose:
        print("\n" + symbolic_report.details(table, width))
    print()
    result = montecarlo_command.campaign(0, montecarlo_command.DEFAULT_RUNS, montecarlo_command.default_workers())
    print(_montecarlo_text(result, verbose, width))
    print()
    print(symbolic_report.science_lines(table, width))
    print(columns.wrapped(f"symbolic:    {symbolic_report.verdict_line(table)}", width))
    print(columns.wrapped(f"Monte Carlo: {_montecarlo_verdict(result)}", width))
    return EXIT_OK if all(r.matches for r in table) and result.ok else EXIT_MISMATCH


_COMMANDS = {
    "symbolic": lambda a: run_symbolic(a.json, getattr(a, "verbose", False), a.markdown, getattr(a, "wide", False),
                                       getattr(a, "record", False)),
    "montecarlo": montecarlo_command.run,
    "latex": lambda a: run_latex(a.directory, a.pdf, a.tags),
    "plot": lambda a: run_plot(a.directory, a.seed, a.n_samples, a.runs_k, a.dpi, tuple(a.formats or ("png", "pdf"))),
    "sphere": lambda a: run_sphere(a.l, a.m, a.n_samples),
    "bench": lambda a: run_bench(a.repeat),
    None: lambda a: run_everything(a.verbose, a.wide),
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

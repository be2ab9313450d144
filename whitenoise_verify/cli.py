"""whitenoise-verify: check the white-noise radial mean / anisotropy derivation.

Exit status: 0 when every check agrees with its recorded expectation, 1 when any
differs, 2 on a usage error (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import textwrap

from derivations.errors import InvalidArgument

from . import check_command
from .outputs import OutputError

EXIT_OK, EXIT_MISMATCH, EXIT_USAGE = 0, 1, 2
DEFAULT_RUNS = 20000  # about 20 s on 2 cores, and enough to reject every control
MIN_RUNS, MAX_RUNS = 100, 10**9
DEFAULT_WORKERS = min(2, os.cpu_count() or 1)


class UsageError(Exception):
    """A mistake in the command line; reported as one line, exit 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's default prints the whole usage
        raise UsageError(message)


def _symbolic_table(rows) -> str:
    widths = (max(len(r.id) for r in rows), max(len(r.equation) for r in rows), 22)
    head = f"{'id':<{widths[0]}}  {'eq.':<{widths[1]}}  {'verdict':<{widths[2]}}  expected"
    lines = [head, "-" * len(head)]
    for r in rows:
        mark = "ok" if r.matches else f"DIFFERS (recorded: {r.expected_verdict}, {r.expected_condition})"
        lines.append(f"{r.id:<{widths[0]}}  {r.equation:<{widths[1]}}  {r.verdict:<{widths[2]}}  {mark}")
    lines.append("")
    wrap = lambda label, text: textwrap.fill(  # noqa: E731
        text, width=100, initial_indent=f"  {label:<11}", subsequent_indent=" " * 13, break_long_words=False)
    for r in rows:
        lines.append(f"{r.id}  (Eq. {r.equation}, section {r.section}): {r.verdict}")
        lines.append(wrap("document", r.statement))
        if r.conditions:
            lines.append(wrap("as said", r.conditions))
        lines.append(wrap("rebuilt", r.rebuilt))
        if r.threshold:
            lines.append(wrap("threshold", r.threshold))
        lines.append(wrap("reason", r.reason))
        lines.append("")
    return "\n".join(lines)


def run_symbolic(as_json: bool) -> int:
    from derivations.report import rows

    table = rows()
    if as_json:
        print(json.dumps([r.as_json() for r in table], indent=2))
    else:
        print(_symbolic_table(table))
        bad = [r.id for r in table if not r.matches]
        print(f"{len(table) - len(bad)} of {len(table)} verdicts as recorded" + (f"; differ: {', '.join(bad)}" if bad else ""))
    return EXIT_OK if all(r.matches for r in table) else EXIT_MISMATCH


def run_montecarlo(seed: int, runs: int | None, budget: float | None, workers: int, as_json: bool) -> int:
    from tqdm import tqdm

    from numeric.campaign import run_campaign, work_units

    from . import montecarlo_report
    from .bench import plan_runs

    if runs is None:
        runs = plan_runs(budget, workers) if budget is not None else DEFAULT_RUNS
        if budget is not None:
            print(f"budget {budget:g} s: --runs {runs}", file=sys.stderr)
    with tqdm(total=work_units(runs), unit="draw", unit_scale=True, file=sys.stderr, desc="montecarlo",
              disable=None) as bar:
        result = run_campaign(seed=seed, base_runs=runs, workers=workers,
                              progress=lambda n_samples, done: bar.update(done * n_samples))
    if as_json:
        print(json.dumps(montecarlo_report.as_json(result), indent=1))
    else:
        print(montecarlo_report.text(result))
    return EXIT_OK if result.ok else EXIT_MISMATCH


def run_latex(directory: str, pdf: bool) -> int:
    from derivations.latex import document

    from .outputs import build_pdf, output_directory, write_atomic

    out = output_directory(directory)
    text, snippets = document()
    tex = write_atomic(out / "derivation.tex", text)
    for name, body in snippets.items():
        write_atomic(out / name, body)
    print(f"wrote {tex} and {len(snippets)} snippets ({', '.join(list(snippets)[:3])}, ...) in {out}")
    if not pdf:
        return EXIT_OK
    built, message = build_pdf(tex)
    if built is None:
        print(f"whitenoise-verify: {message}", file=sys.stderr)
        return EXIT_MISMATCH
    print(f"wrote {built}: {message}")
    return EXIT_OK


def run_plot(directory: str, seed: int) -> int:
    from numeric.plots import figures

    from .outputs import output_directory, save_figure_atomic

    out = output_directory(directory)
    for name, figure in figures(seed=seed):
        for suffix in (".png", ".pdf"):
            print(f"wrote {save_figure_atomic(figure, out / (name + suffix))}")
    return EXIT_OK


def run_torus_rings(files: list[str], basis: str, rings: int, generate: str | None, n_samples: int,
                    sets: int, seed: int) -> int:
    import numpy as np

    from numeric.torus import measure_rings, read_points, white_noise_points, write_points

    from .outputs import output_directory

    if generate is not None:
        out = output_directory(generate)
        for i, points in enumerate(white_noise_points(seed, n_samples, sets, tag=1)):
            write_points(out / f"points-{i:03d}.txt", points)
        print(f"wrote {sets} white-noise point sets of N = {n_samples} (seed {seed}) to {out}")
        return EXIT_OK
    point_sets = [read_points(path) for path in files]
    sizes = {len(p) for p in point_sets}
    if len(sizes) != 1:
        raise InvalidArgument(f"point sets of different sizes {sorted(sizes)}: the K averaged sets must have one N")
    n = sizes.pop()
    stacked = np.stack(point_sets)
    ring_list = tuple((float(r), 1.0) for r in range(1, rings + 1))
    print(f"{len(files)} point sets of N = {n} on the torus, {basis} basis: radial mean and anisotropy per ring "
          f"(white noise of the same N and K would give the 'white' column)")
    for m in measure_rings(basis, n, len(files), 1, ring_list, points=stacked):
        white = 10 * np.log10(m.expected_variance)
        print(f"  {m.label}  ({m.size:3d} vectors)  radial mean {m.mean:8.4f}"
              f"  anisotropy {m.anisotropy_db:8.3f} dB  white {white:8.3f} dB")
    return EXIT_OK


def run_sphere(l: int, m: int, n_samples: int) -> int:
    import sympy as sp

    from derivations import N
    from derivations.general import general_variance, kappa
    from derivations.sphere import check_degree_order, kappa_lm

    check_degree_order(l, m)
    k = kappa_lm(l, m)
    var = general_variance("real").subs(kappa, k)
    print(f"Y_{l},{m} on the sphere (uniform sampling): kappa = E Y^4 = {k} = {float(k):.12g}")
    print(f"  E[P] = 1,  Var P = {sp.sstr(sp.factor(var))} = {float(var.subs(N, n_samples)):.12g} at N = {n_samples}")
    return EXIT_OK


def run_torus(vector: list[str], basis: str, n_samples: int) -> int:
    import mpmath
    import sympy as sp

    from derivations import N
    from derivations.torus import check_frequency_vector, omega1, omega2, torus_moments

    w1, w2 = (_finite(v) for v in check_frequency_vector(vector))
    mean, second = torus_moments(basis)
    point = {omega1: sp.Float(w1, 30), omega2: sp.Float(w2, 30), N: n_samples}
    values = [complex(sp.N(e.subs(point), 20)).real for e in (mean, second, second - mean**2)]
    print(f"torus, {basis} basis, omega = ({w1:g}, {w2:g}), N = {n_samples}: "
          f"E[P] = {mpmath.nstr(values[0], 12)}, E[P^2] = {mpmath.nstr(values[1], 12)}, "
          f"Var P = {mpmath.nstr(values[2], 12)}")
    return EXIT_OK


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InvalidArgument(f"omega component {text!r} is not a number") from None
    if not (abs(value) < float("inf")):
        raise InvalidArgument(f"omega component {text!r} must be a finite real number")
    return value


def run_bench(repeat: int) -> int:
    from .bench import kernel_throughput, peak_memory, symbolic_cold_run

    for line in kernel_throughput() + peak_memory():
        print(line, flush=True)
    times = symbolic_cold_run(repeat)
    best, median = min(times), sorted(times)[len(times) // 2]
    print(f"cold run of 'whitenoise-verify symbolic': best {best:.2f} s, median {median:.2f} s over {repeat} runs")
    return EXIT_OK


def _argument(name: str, convert, kind: str, check):
    """An argparse type: convert the text, then apply the project's own check of the value."""

    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}={text!r} is not {kind}") from None
        try:
            return check(value)
        except InvalidArgument as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return parse


def _at_least_one(name: str):
    def check(value: int) -> int:
        if not value >= 1:
            raise InvalidArgument(f"{name}={value} must be an integer >= 1")
        return value

    return check


def _runs_in_range(value: int) -> int:
    if not MIN_RUNS <= value <= MAX_RUNS:
        raise InvalidArgument(f"runs={value} must be from {MIN_RUNS} to {MAX_RUNS}")
    return value


def _check_seed(value: int) -> int:
    from numeric.validation import check_seed
    return check_seed(value)


def _check_budget(value: float) -> float:
    from numeric.validation import check_budget
    return check_budget(value)


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="whitenoise-verify", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    sym = sub.add_parser("symbolic", help="check every claim of the document symbolically")
    sym.add_argument("--json", action="store_true", help="print the claims and verdicts as JSON")
    mc = sub.add_parser("montecarlo", help="check the closed forms and the document by Monte Carlo")
    mc.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0,
                    help="seed of every random stream (default 0)")
    size = mc.add_mutually_exclusive_group()
    size.add_argument("--runs", type=_argument("runs", int, "an integer", _runs_in_range), help=f"runs at N >= 1024, more at small N (default {DEFAULT_RUNS})")
    size.add_argument("--budget", type=_argument("budget", float, "a number of seconds", _check_budget),
                      help="seconds to spend; the runs are planned to fit")
    mc.add_argument("--workers", type=_argument("workers", int, "an integer", _at_least_one("workers")), default=DEFAULT_WORKERS,
                    help=f"worker processes (default {DEFAULT_WORKERS}); results do not depend on it")
    mc.add_argument("--json", action="store_true", help="print every check as JSON")
    tex = sub.add_parser("latex", help="write derivation.tex, one snippet per equation and the verdict table")
    tex.add_argument("-o", dest="directory", default="out", help="output directory (default ./out)")
    tex.add_argument("--pdf", action="store_true", help="also compile derivation.pdf with pdflatex or latexmk")
    plot = sub.add_parser("plot", help="draw the radial mean, anisotropy and threshold figures (PNG and PDF)")
    plot.add_argument("-o", dest="directory", default="out", help="output directory (default ./out)")
    plot.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0,
                      help="seed of the Monte Carlo points (default 0)")
    sphere = sub.add_parser("sphere", help="kappa_lm and Var P of a real spherical harmonic, exactly")
    sphere.add_argument("l", type=_argument("l", int, "an integer", lambda v: v))
    sphere.add_argument("m", type=_argument("m", int, "an integer", lambda v: v))
    sphere.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
                        default=16, help="samples (default 16)")
    torus = sub.add_parser("torus", help="E[P], E[P^2] and Var P on the torus at a real frequency vector")
    torus.add_argument("omega", nargs="*", help="the frequency vector: two real numbers")
    torus.add_argument("--basis", choices=("complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin"), default="complex")
    torus.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
                       default=16, help="samples (default 16)")
    rings = sub.add_parser("torus-rings", help="radial mean and anisotropy per ring of 2D point sets read from files")
    rings.add_argument("files", nargs="*", help="point files, one 'x y' point per line; the sets are averaged (K)")
    rings.add_argument("--basis", choices=("complex", "cos-cos"), default="complex", help="default complex")
    rings.add_argument("--rings", type=_argument("rings", int, "an integer", _at_least_one("rings")), default=8,
                       help="rings 1 <= |k| < 2, ..., up to this radius (default 8)")
    rings.add_argument("--generate", metavar="DIR", help="instead, write white-noise point sets to DIR")
    rings.add_argument("--N", dest="n_samples", type=_argument("N", int, "an integer", _at_least_one("N")),
                       default=256, help="points per generated set (default 256)")
    rings.add_argument("--K", dest="sets", type=_argument("K", int, "an integer", _at_least_one("K")), default=10,
                       help="generated sets (default 10)")
    rings.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0)
    check_command.add_parser(sub)
    bench = sub.add_parser("bench", help="measure the speed goals")
    bench.add_argument("--repeat", type=_argument("repeat", int, "an integer", _at_least_one("repeat")), default=3,
                       help="runs to time (default 3)")
    return p


def _run_torus_rings(args) -> int:
    if not args.files and args.generate is None:
        raise InvalidArgument("torus-rings needs point files, or --generate DIR")
    return run_torus_rings(args.files, args.basis, args.rings, args.generate, args.n_samples, args.sets, args.seed)


def run_everything() -> int:
    symbolic = run_symbolic(as_json=False)
    print()
    montecarlo = run_montecarlo(0, None, None, DEFAULT_WORKERS, as_json=False)
    return EXIT_OK if symbolic == montecarlo == EXIT_OK else EXIT_MISMATCH


_COMMANDS = {
    "symbolic": lambda a: run_symbolic(a.json),
    "montecarlo": lambda a: run_montecarlo(a.seed, a.runs, a.budget, a.workers, a.json),
    "latex": lambda a: run_latex(a.directory, a.pdf),
    "plot": lambda a: run_plot(a.directory, a.seed),
    "sphere": lambda a: run_sphere(a.l, a.m, a.n_samples),
    "torus": lambda a: run_torus(a.omega, a.basis, a.n_samples),
    "torus-rings": _run_torus_rings,
    "bench": lambda a: run_bench(a.repeat),
    "check": check_command.run,
    None: lambda a: run_everything(),
}


def main(argv: list[str] | None = None) -> int:
    try:
        args = parser().parse_args(argv)
        return _COMMANDS[args.command](args)
    except (UsageError, OutputError, InvalidArgument) as error:
        print(f"whitenoise-verify: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as error:  # a point file named on the command line that cannot be read
        if error.filename is None:
            raise
        print(f"whitenoise-verify: error: {error.filename}: {error.strerror}", file=sys.stderr)
        return EXIT_USAGE

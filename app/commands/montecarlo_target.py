"""`whitenoise-verify montecarlo --target ID --N N`: only the checks that decide a statement at N.

The plan (from pilots) goes to stderr before the runs start, with one progress bar per
simulation (tqdm: runs done, rate, ETA); the report goes to stdout, as text or JSON.
"""

from __future__ import annotations

import resource
import sys
import time

from whitenoise_verify.io import EXIT_DIFFERS, EXIT_OK
from whitenoise_verify.commands import identity


def add_arguments(mc) -> None:
    from whitenoise_verify.commands.arguments import typed, whole_number

    group = mc.add_argument_group("targeted runs (--target): only the checks that decide a statement at N")
    group.add_argument("--target", action="append", metavar="ID", type=typed("target", str, "a name", _target_name),
                       help="a document statement (eq6, eq8, eq10, eq11, eq12, eq16, eq16_mean, eq17, eq18, eq19, "
                            "abstract_same_mean) or a closed form QUANTITY:BASIS (variance:real, mean:complex, "
                            "second_moment, residual_R, residual_S); repeat for several")
    group.add_argument("--N", dest="target_N", action="append", metavar="N",
                       type=typed("N", whole_number, "an integer", _samples), help="samples; repeat for several")
    group.add_argument("--omega", action="append", metavar="W", type=typed("omega", float, "a number", _omega),
                       help="decide the targets by point checks at these frequencies instead (repeat for several)")
    group.add_argument("--resolution", type=typed("resolution", float, "a number", _resolution),
                       help="for a target that holds: size the run so it resolves this relative deviation "
                            "(default: the minimum runs, with the resolution they give reported)")
    group.add_argument("--max-cost", type=typed("max-cost", float, "a number of CPU-seconds", _max_cost),
                       default=None, metavar="CPU_SECONDS",
                       help="stop before running a plan that needs more (default 600; the message gives the "
                            "value that lets it run)")


def _target_name(value: str) -> str:
    from whitenoise_verify.numeric.montecarlo.targets import parse_target

    return parse_target(value, 1).text


def _samples(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_samples_count

    return check_samples_count(value)


def _omega(value: float) -> float:
    from whitenoise_verify.numeric.validation import check_omega

    return check_omega(value)


def _resolution(value: float) -> float:
    from whitenoise_verify.derivations.errors import InvalidArgument

    if not 0 < value < 1:
        raise InvalidArgument(f"resolution={value!r} must be a number between 0 and 1 (relative)")
    return value


def _max_cost(value: float) -> float:
    from whitenoise_verify.numeric.validation import check_budget

    check_budget(value)
    return value


def usage_problem(args) -> str | None:
    """What is wrong with the combination of options, or None."""
    targeted = any(getattr(args, name, None) is not None
                   for name in ("target", "target_N", "omega", "resolution", "max_cost"))
    if not targeted:
        return None
    if args.target is None:
        return "--N, --omega, --resolution and --max-cost go with --target"
    if args.target_N is None:
        return "--target needs --N (the number of samples)"
    if args.runs is not None or args.budget is not None:
        return "--runs and --budget size the full campaign; a --target run is sized from its pilot"
    return None


def _cpu_seconds() -> float:
    """CPU-seconds of this process and of its children that have ended (the local workers, once closed)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run(args, workers: int) -> int:
    from tqdm import tqdm

    from whitenoise_verify.commands import montecarlo_report
    from whitenoise_verify.numeric.montecarlo.targets import DEFAULT_MAX_COST, cost_message, parse_target, run_targets

    targets = [parse_target(name, n) for n in args.target_N for name in args.target]
    start_wall, start_cpu = time.perf_counter(), _cpu_seconds()
    bars = []

    def on_plan(plan):
        for line in cost_message(plan, workers):
            print(f"whitenoise-verify: {line}", file=sys.stderr)

    def progress_for(sim):
        bar = tqdm(total=sim.runs, unit="run", file=sys.stderr, disable=None, leave=False,
                   desc=f"N={sim.N} {'pooled ' + sim.bases[0] if sim.pooled else 'points'}")
        bars.append(bar)
        return bar.update

    try:
        result = run_targets(targets, seed=args.seed, omegas=args.omega, resolution=args.resolution,
                             workers=workers, scheduler=args.scheduler,
                             max_cost=DEFAULT_MAX_COST if args.max_cost is None else args.max_cost,
                             on_plan=on_plan, progress_for=progress_for)
    finally:
        for bar in bars:
            bar.close()
    cost = dict(wall_s=time.perf_counter() - start_wall, cpu_s=_cpu_seconds() - start_cpu,
                cpu_counted="this process and its local workers" if args.scheduler is None else
                "this process only (the Dask workers' CPU is not seen here)")
    if args.json:
        print(identity.dumps(montecarlo_report.target_json(result, cost), indent=1))
    else:
        print(montecarlo_report.target_text(result, cost, verbose=args.verbose))
    return EXIT_OK if result.ok else EXIT_DIFFERS

"""`whitenoise-verify montecarlo`: the seeded Monte Carlo campaign, locally or on a Dask cluster."""

from __future__ import annotations

import argparse
import sys
import warnings

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import EXIT_DIFFERS, EXIT_OK
from whitenoise_verify.commands import identity, montecarlo_target
from whitenoise_verify.commands.arguments import typed as _typed, whole_number as _whole_number

DEFAULT_RUNS = 8000  # meets the README's goals (Var P to 1 % at N = 64) in well under a minute on 2 cores
MAX_RUNS = 10**9


def default_workers() -> int:
    from whitenoise_verify.numeric.montecarlo.cluster import cpu_count

    return min(2, cpu_count())


def _runs_in_range(value: int) -> int:
    from whitenoise_verify.numeric.montecarlo.campaign import minimum_runs

    low = minimum_runs()
    if not low <= value <= MAX_RUNS:
        from whitenoise_verify.commands.arguments import shown_integer

        raise InvalidArgument(f"runs={shown_integer(value)} must be from {low} (the fewest at which every control is "
                              f"rejected "
                              f"with the campaign's margin) to {MAX_RUNS}")
    return value


def _seed(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_seed

    return check_seed(value)


def _budget(value: float) -> float:
    from whitenoise_verify.numeric.validation import check_budget

    return check_budget(value)


def _workers(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_workers

    return check_workers(value)


def add_parser(subparsers) -> argparse.ArgumentParser:
    mc = subparsers.add_parser("montecarlo", help="check the closed forms and the document by Monte Carlo")
    mc.add_argument("--seed", type=_typed("seed", int, "an integer", _seed), default=0,
                    help="seed of every random stream (default 0)")
    size = mc.add_mutually_exclusive_group()
    size.add_argument("--runs", type=_typed("runs", _whole_number, "an integer", _runs_in_range),
                      help=f"pooled runs at N = 8, 64, 1024; the point checks get 16x that up to N = 8, 4x at "
                           f"N = 64, 1/4 at N = 1024 (default {DEFAULT_RUNS}; 1e9 is accepted; the minimum is derived "
                           f"so that every control is rejected with the campaign's margin)")
    size.add_argument("--budget", type=_typed("budget", float, "a number of seconds", _budget),
                      help="seconds to spend; --runs is planned from a short pilot (never below the minimum)")
    mc.add_argument("--workers", type=_typed("workers", int, "an integer", _workers), default=None,
                    help="local worker processes (default: 2, or 1 on one CPU); more than the CPUs here are "
                         "capped to the CPU count with a warning; results do not depend on it")
    mc.add_argument("--scheduler", metavar="ADDRESS",
                    help="send the blocks to the Dask scheduler at ADDRESS (e.g. tcp://host:8786; needs the "
                         "[dask] extra); results are bitwise those of a local run")
    mc.add_argument("--json", action="store_true", help="print every check as JSON")
    mc.add_argument("--verbose", action="store_true", help="print every check, not only the summary by group")
    mc.add_argument("--wide", action="store_true",
                    help="one line per check and sentence, however long (default: within 100 columns)")
    montecarlo_target.add_arguments(mc)
    return mc


def _local_workers(requested: int | None) -> int:
    from whitenoise_verify.numeric.montecarlo.cluster import cap_workers

    if requested is None:
        return default_workers()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        workers = cap_workers(requested)
    for warning in caught:
        print(f"whitenoise-verify: warning: {warning.message}", file=sys.stderr)
    return workers


def campaign(seed: int, runs: int, workers: int, scheduler: str | None = None):
    """Run the campaign with the progress bar on stderr."""
    from tqdm import tqdm

    from whitenoise_verify.numeric.montecarlo.campaign import run_campaign, work_units

    with tqdm(total=work_units(runs), unit="draw", unit_scale=True, file=sys.stderr, desc="montecarlo",
              disable=None) as bar:
        return run_campaign(seed=seed, base_runs=runs, workers=workers, scheduler=scheduler,
                            progress=lambda n_samples, done: bar.update(done * n_samples))


def run(args) -> int:
    from whitenoise_verify.commands import montecarlo_report
    from whitenoise_verify.numeric.montecarlo.planning import plan_runs

    problem = montecarlo_target.usage_problem(args)
    if problem:
        raise InvalidArgument(problem)
    workers = _local_workers(args.workers) if args.scheduler is None else 1
    if getattr(args, "target", None):
        return montecarlo_target.run(args, workers)
    runs = args.runs
    if runs is None and args.budget is not None:
        runs, note = plan_runs(args.budget, workers)
        print(f"whitenoise-verify: {note}", file=sys.stderr)
    if runs is None:
        runs = DEFAULT_RUNS
    result = campaign(args.seed, runs, workers, args.scheduler)
    if args.json:
        print(identity.dumps(montecarlo_report.as_json(result), indent=1))
    else:
        from whitenoise_verify.commands.columns import WIDTH

        print(montecarlo_report.text(result, verbose=args.verbose, width=None if args.wide else WIDTH))
    return EXIT_OK if result.ok else EXIT_DIFFERS


def run_default(verbose: bool = False) -> int:
    """The campaign as the main command runs it: seed 0, the default runs and workers."""
    return run(argparse.Namespace(seed=0, runs=None, budget=None, workers=None, scheduler=None, json=False,
                                  verbose=verbose, wide=False))

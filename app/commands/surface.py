"""``surface-rings``: radial mean and anisotropy per frequency band of point sets on a triangle mesh.

The spectrum is taken in the mesh's Laplace-Beltrami eigenbasis (``numeric.surfaces.mesh``) and
each band's values sit beside the exact expectation of white noise with the same N
and K (``numeric.surfaces.bands``).  ``--generate`` writes area-uniform white noise instead.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io.exits import EXIT_DIFFERS, EXIT_OK

from whitenoise_verify.commands import identity
from whitenoise_verify.commands.arguments import (MAX_BAND_WIDTH, MAX_CHECK_RUNS, MAX_ENVELOPE, MAX_MODES,
    MAX_POINTS_PER_SET, MAX_SETS, MIN_BAND_WIDTH, bounded_number, count, typed as _argument)

DEFAULT_MODES = 48  # degrees 1..6 on a sphere
DEFAULT_TOLERANCE = 1e-3


def _check_seed(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_seed

    return check_seed(value)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("surface-rings", help="radial mean and anisotropy per band of point sets on a mesh")
    p.add_argument("mesh", metavar="MESH", help="triangle mesh: .obj, .ply, .off or .stl")
    p.add_argument("files", metavar="FILE", nargs="*", help="point files ('x y z' lines, CSV or .npy); averaged (K)")
    p.add_argument("--modes", type=count("modes", 1, MAX_MODES, "the eigen-solve grows fast with the modes"),
                   default=DEFAULT_MODES,
                   help=f"non-constant eigenfunctions (default {DEFAULT_MODES}, at most {MAX_MODES})")
    p.add_argument("--band-width", type=bounded_number("band width", MIN_BAND_WIDTH, MAX_BAND_WIDTH),
                   help="band width in sqrt(lambda) (default sqrt(4 pi / area): one degree of a sphere of that area; "
                        "at most a million bands over the modes)")
    p.add_argument("--tolerance", type=_argument("tolerance", float, "a number", _positive("tolerance")),
                   default=DEFAULT_TOLERANCE,
                   help=f"largest distance of a point from the mesh, as a fraction of its bounding-box diagonal "
                        f"(default {DEFAULT_TOLERANCE:g})")
    p.add_argument("--json", action="store_true", help="print the bands as JSON")
    p.add_argument("--plot", metavar="OUT", help="also draw the bands to OUT.png and OUT.pdf")
    p.add_argument("--log", action="store_true", help="with --plot: the radial mean on a logarithmic axis")
    p.add_argument("--per-mode-anisotropy", action="store_true",
                   help="also the old anisotropy over the modes of the basis the solver (and a fixed vertex weight) "
                        "chose inside each degenerate eigenspace; it depends on that choice (vertex order, rotation)")
    p.add_argument("--eigenspace-gap", type=_argument("eigenspace gap", float, "a number", _positive("eigenspace gap")),
                   default=None,
                   help="eigenvalues closer than this (relative) form one eigenspace (default 1e-6: equal by "
                        "symmetry); e.g. 1e-2 also joins the clusters a discretized sphere splits a degree into")
    p.add_argument("--generate", metavar="DIR", help="instead, write area-uniform white-noise point sets to DIR")
    p.add_argument("--N", dest="n_samples", type=count("N", 1, MAX_POINTS_PER_SET), default=256,
                   help=f"points per generated set (default 256, at most {MAX_POINTS_PER_SET:.0e})")
    p.add_argument("--K", dest="sets", type=count("K", 1, MAX_SETS), default=10,
                   help=f"generated sets (default 10, at most {MAX_SETS})")
    p.add_argument("--seed", type=_argument("seed", int, "an integer", _check_seed), default=0,
                   help="seed of --generate, --envelope and --check (default 0)")
    p.add_argument("--envelope", metavar="R", type=count("envelope", 1, MAX_ENVELOPE),
                   help="also simulate R white-noise measurements of the same N and K on the mesh and show the 5-95%% "
                        "range of each band's radial mean and anisotropy (dB)")
    p.add_argument("--check", metavar="RUNS", type=count("check", 2, MAX_CHECK_RUNS, "about 2.5 minutes here"),
                   help="instead, check E[P] = 1 and Var P = 2 - (3 - kappa_i)/N of every mode (N = 2 and 16) and "
                        "each band's variance (N = 2) by Monte Carlo with RUNS point sets, Holm at 1e-6, with "
                        "controls that must fail")


MAX_GENERATED_POINTS = 3 * 10**7  # --generate K x N: their triangles and barycentric coordinates, about 1 GiB
MAX_SIMULATED_POINTS = 2 * 10**8  # --envelope R x K x N: about 6 minutes at 48 modes here
MAX_BANDS = 10**6
ANNOUNCE_SECONDS = 10.0


def _check_sizes(args) -> None:
    """The sizes that multiply, before the mesh is read or anything solved."""
    if args.generate is not None and args.sets * args.n_samples > MAX_GENERATED_POINTS:
        raise InvalidArgument(f"--generate of --K {args.sets} sets of --N {args.n_samples} points is "
                              f"{args.sets * args.n_samples:.3g} points; at most {MAX_GENERATED_POINTS:.0e} "
                              f"(about 1 GiB of triangles and barycentric coordinates)")


def _check_band_count(basis, width: float, given: bool) -> None:
    """A band width that would cut the modes' range into more than a million bands (int64 overflow beyond)."""
    count = float(basis.frequencies[-1]) / width
    if not count <= MAX_BANDS:
        smallest = float(basis.frequencies[-1]) / MAX_BANDS
        raise InvalidArgument(f"{'--band-width' if given else 'the default band width'} {width:g} cuts sqrt(lambda) "
                              f"up to {float(basis.frequencies[-1]):.4g} into {count:.3g} bands; at most "
                              f"{MAX_BANDS:.0e}, so a width of at least {smallest:.3g}")


def _announce(basis, option: str, points: int, shown: str, n_samples: int) -> None:
    """Bound the points a simulation draws, and say how long it will take when that is long (a timed pilot)."""
    import time

    import numpy as np

    from whitenoise_verify.numeric.surfaces.bands import periodograms

    if option == "--envelope" and points > MAX_SIMULATED_POINTS:
        raise InvalidArgument(f"{shown} draws {points:.3g} points (R x K x N); at most {MAX_SIMULATED_POINTS:.0e} "
                              f"(about 6 minutes at 48 modes here)")
    n = max(1, min(n_samples, 1000))
    pilot = max(n, min(points, 40_000) // n * n)  # sets of the run's own N: the per-set work counts too
    rng = np.random.default_rng(0)  # timing only: no result depends on these points
    faces = rng.integers(0, len(basis.mesh.faces), pilot)
    weights = rng.dirichlet(np.ones(3), pilot)
    start = time.perf_counter()
    periodograms(basis, faces.reshape(-1, n), weights.reshape(-1, n, 3))
    estimate = (time.perf_counter() - start) * points / pilot
    if estimate > ANNOUNCE_SECONDS:
        print(f"whitenoise-verify: {shown}: about {estimate:.0f} s for {points:.3g} points (timed on {pilot})",
              file=sys.stderr, flush=True)


def _positive(name: str):
    def check(value: float) -> float:
        if not (0 < value < math.inf):
            raise InvalidArgument(f"{name}={value} must be a finite number > 0")
        return value

    return check


def _eigenbasis(mesh, modes: int):
    """The first ``modes`` modes and the frequency of the next one (to tell whether the last band is cut)."""
    import math

    from tqdm import tqdm

    from whitenoise_verify.numeric.surfaces.mesh import check_modes, eigenbasis

    check_modes(modes, mesh)
    extra = 1 if modes + 1 <= len(mesh.vertices) - 2 else 0
    with tqdm(desc="eigen-solve", unit="solve", file=sys.stderr, delay=1.0, disable=None) as bar:
        basis = eigenbasis(mesh, modes + extra, progress=lambda done: bar.update(1))
    return basis.first(modes), (float(basis.frequencies[modes]) if extra else math.inf)


def _generate(basis, directory: str, n_samples: int, sets: int, seed: int) -> int:
    from whitenoise_verify.numeric.surfaces.mesh import positions
    from whitenoise_verify.numeric.surfaces.bands import white_noise_sets
    from whitenoise_verify.io import output_directory

    from whitenoise_verify.numeric.pointsets.pointfiles import format_points
    from whitenoise_verify.io import write_atomic

    out = output_directory(directory, "--generate")
    triangles, barycentric = white_noise_sets(basis, seed, n_samples, sets)
    for i in range(sets):
        write_atomic(out / f"points-{i:03d}.txt", format_points(positions(basis.mesh, triangles[i], barycentric[i])))
    print(f"wrote {sets} area-uniform white-noise point sets of N = {n_samples} (seed {seed}) to {out}")
    return EXIT_OK


CHECK_N = (2, 16)


def _check(basis, band_list, runs: int, seed: int, as_json: bool) -> int:
    """The Monte Carlo check of the discrete modes and bands on the user's mesh: exit 0 when it comes out as it must."""
    from tqdm import tqdm

    from whitenoise_verify.numeric.surfaces.checks import band_checks, decide, mode_checks

    banded = any(len(b.modes) > 1 for b in band_list)
    with tqdm(total=runs * (len(CHECK_N) + banded), desc="--check", unit="set", file=sys.stderr, delay=1.0,
              disable=None) as bar:
        checks = [c for n in CHECK_N for c in mode_checks(basis, n, runs, seed, control_kappa=3.0 if n == 2 else None,
                                                          progress=bar.update)]
        checks += band_checks(basis, band_list, CHECK_N[0], runs, seed, progress=bar.update)
    decided, z_crit = decide(checks)
    ok = all(c.ok for c in decided)
    if as_json:
        print(identity.dumps(dict(ok=ok, z_crit=z_crit, runs=runs, seed=seed, checks=[
            dict(label=c.label, N=c.N, expect=c.expect, tested=c.tested, estimate=c.estimate, se=c.se, z=c.z,
                 rejected=c.rejected, ok=c.ok) for c in decided]), indent=1))
        return EXIT_OK if ok else EXIT_DIFFERS
    true = [c for c in decided if c.expect == "holds"]
    worst = max(true, key=lambda c: abs(c.z))
    print(f"{len(decided)} z-tests ({len(basis.eigenvalues)} modes, N = {', '.join(map(str, CHECK_N))}, {runs} point "
          f"sets each, seed {seed}), Holm at family-wise error 1e-6, first critical |z| {z_crit:.2f}")
    print(f"  true statements: {sum(not c.rejected for c in true)} of {len(true)} hold; largest |z| {abs(worst.z):.2f} "
          f"({worst.label}, N = {worst.N})")
    for c in decided:
        if c.group == "control":
            verdict = {"fails": "rejected as it must be" if c.rejected else "NOT rejected",
                       "unresolved": "too close to tell apart with these runs"}[c.expect]
            print(f"  control {c.label}, N = {c.N}: z = {c.z:.1f}, {verdict}")
    for c in decided:
        if not c.ok and c.expect == "holds":
            print(f"  REJECTED {c.label}, N = {c.N}: estimate {c.estimate:.6g} +- {c.se:.2g}, exact {c.tested:.6g}")
    return EXIT_OK if ok else EXIT_DIFFERS


def _located(mesh, files: list[str], tolerance: float):
    """(triangles (K, N), barycentric (K, N, 3)) of the files' points, each checked to lie on the mesh."""
    import numpy as np

    from tqdm import tqdm

    from whitenoise_verify.numeric.surfaces.mesh import locate

    from whitenoise_verify.numeric.pointsets.pointfiles import read_space_points

    triangles, barycentric, sizes = [], [], []
    for path in tqdm(files, desc="point files", unit="file", file=sys.stderr, delay=1.0, disable=None):
        file = read_space_points(path)
        points = file.points
        tri, bary, distance = locate(mesh, points)
        far = ~(distance <= tolerance * mesh.size)
        if far.any():
            k = int(np.flatnonzero(far)[0])
            where = f"row {k}" if file.format == "npy" else f"line {file.lines[k]}"
            raise InvalidArgument(f"{path}:{where}: point {points[k].tolist()} is "
                                  f"{distance[k]:.3g} from the mesh, more than --tolerance {tolerance:g} x the "
                                  f"mesh size {mesh.size:.4g}")
        triangles.append(tri)
        barycentric.append(bary)
        sizes.append(len(points))
    if len(set(sizes)) != 1:
        raise InvalidArgument(f"point sets of different sizes {sorted(set(sizes))}: the K averaged sets must have one N")
    return np.stack(triangles), np.stack(barycentric)


def _range(envelope, j: int, stat: int, digits: int) -> str:
    if envelope is None:
        return ""
    low, high = envelope[j, stat]
    return f" [{low:.{digits}f}, {high:.{digits}f}]"


PER_MODE_NOTE = ("per-mode: the variance over the modes of the basis chosen inside each degenerate eigenspace (by "
                 "the solver and a fixed vertex weight); it depends on that choice, e.g. on the vertex order")
ANISOTROPY_NOTE = ("anisotropy: the band variance expected over a Haar-random orthonormal basis of each eigenspace "
                   "/ radial mean^2, in dB: the same for every basis the solver may return, every vertex order and "
                   "every rotation of mesh and points")


def _db_text(value: float, se: float, width: int = 8) -> str:
    if not math.isfinite(value):
        return f"{'none':>{width}} {'':8}"
    return f"{value:{width}.3f} ({se:6.3f})" if math.isfinite(se) else f"{value:{width}.3f} {'':8}"


def _table(mesh_name, basis, measured, n_samples: int, runs_k: int, envelope=None, per_mode: bool = False) -> str:
    from whitenoise_verify.commands.psa_output import significant

    lines = [f"mesh {mesh_name}: {len(basis.mesh.vertices)} vertices, {len(basis.mesh.faces)} triangles, "
             f"area {basis.mesh.area:.6g}; {len(basis.eigenvalues)} modes, sqrt(lambda) "
             f"{basis.frequencies[0]:.4g} .. {basis.frequencies[-1]:.4g}",
             f"{runs_k} point sets of N = {n_samples}; per band: measured (jackknife SE over the K sets) and "
             f"exact white noise of the same N and K (its SD for the radial mean)"
             + ("; [5%, 95%] of simulated white-noise measurements" if envelope is not None else ""),
             f"  {'band':<34} {'modes':>5} {'spaces':>7}  {'radial mean':>19} {'white':>16}  {'anisotropy dB':>17} "
             f"{'white':>9}" + (f"  {'per-mode dB':>17} {'white':>8}" if per_mode else "")]
    if not measured[-1].reference.band.complete:
        lines.insert(2, "(cut): the last band has more modes than --modes computed; raise --modes to fill it")
    silent = False
    for j, m in enumerate(measured):
        r, ref = m.ring, m.reference
        spaces = "+".join(str(len(space)) for space in ref.spaces) or "-"
        empty = not math.isfinite(r.ring_variance) and r.size > 1
        silent |= empty
        mean = significant(r.mean) + ("~0" if empty else "")
        line = (f"  {r.label:<34} {r.size:>5} {spaces:>7}  {mean:>10} ({significant(r.mean_se, 3):>6}) "
                f"{ref.mean:7.4f} ({ref.mean_sd:6.4f}){_range(envelope, j, 0, 3)}  "
                f"{_db_text(r.anisotropy_db, m.anisotropy_db_se)} {ref.anisotropy_db:9.3f}{_range(envelope, j, 1, 2)}")
        if per_mode:
            line += f"  {_db_text(m.per_mode_anisotropy_db, m.per_mode_anisotropy_db_se)} {ref.per_mode_anisotropy_db:8.3f}"
        lines.append(line)
    lines.append("spaces: the dimensions of the band's eigenspaces; " + ANISOTROPY_NOTE)
    if silent:
        lines.append("~0: the band's mean power is at round-off level (below 100 N (1e-10)^2), so it has no anisotropy")
    if per_mode:
        lines.append(PER_MODE_NOTE)
    return "\n".join(lines)


def _as_json(mesh_name, files, basis, measured, width: float, n_samples: int, runs_k: int, envelope=None,
             per_mode: bool = False) -> dict:
    finite = lambda x: x if math.isfinite(x) else None  # noqa: E731 (JSON has no NaN)
    bands = []
    for j, m in enumerate(measured):
        band = dict(low=m.reference.band.low, high=m.reference.band.low + width, modes=m.ring.size,
                    complete=m.reference.band.complete,
                    eigenvalues=basis.eigenvalues[m.reference.band.modes].tolist(),
                    eigenspaces=[len(space) for space in m.reference.spaces],
                    kappa=m.reference.kappa.tolist(),
                    radial_mean=m.ring.mean, radial_mean_se=finite(m.ring.mean_se),
                    white_radial_mean=m.reference.mean, white_radial_mean_sd=m.reference.mean_sd,
                    band_variance=finite(m.ring.ring_variance), white_band_variance=finite(m.reference.haar_variance),
                    anisotropy_db=finite(m.ring.anisotropy_db), anisotropy_db_se=finite(m.anisotropy_db_se),
                    white_anisotropy_db=finite(m.reference.anisotropy_db),
                    **({} if envelope is None else dict(white_radial_mean_5_95=envelope[j, 0].tolist(),
                                                        white_anisotropy_db_5_95=envelope[j, 1].tolist())))
        if per_mode:
            band.update(per_mode_band_variance=finite(m.per_mode_variance),
                        per_mode_anisotropy_db=finite(m.per_mode_anisotropy_db),
                        per_mode_anisotropy_db_se=finite(m.per_mode_anisotropy_db_se),
                        white_per_mode_band_variance=finite(m.reference.variance),
                        white_per_mode_anisotropy_db=finite(m.reference.per_mode_anisotropy_db))
        bands.append(band)
    out = dict(mesh=mesh_name, vertices=len(basis.mesh.vertices), triangles=len(basis.mesh.faces),
               area=basis.mesh.area, modes=len(basis.eigenvalues), band_width=width, N=n_samples, K=runs_k,
               files=list(files), anisotropy_note=ANISOTROPY_NOTE, bands=bands)
    if per_mode:
        out["per_mode_note"] = PER_MODE_NOTE
    return out


def figure(measured, title: str, envelope=None, log: bool = False):
    import numpy as np

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    centre = np.array([m.reference.band.low + m.reference.band.width / 2 for m in measured])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    sd = np.array([m.reference.mean_sd for m in measured])
    width = measured[0].reference.band.width
    shade = dict(width=width, color="0.85", label="white noise: 5-95% of measurements")
    if envelope is None:
        top.bar(centre, 2 * sd, bottom=1 - sd, **dict(shade, label=r"white noise: $1 \pm$ SD"))
    else:
        top.bar(centre, envelope[:, 0, 1] - envelope[:, 0, 0], bottom=envelope[:, 0, 0], **shade)
        bottom.bar(centre, envelope[:, 1, 1] - envelope[:, 1, 0], bottom=envelope[:, 1, 0], **shade)
    if log:
        top.set_yscale("log")
    top.axhline(1.0, color="k", lw=1)
    means = np.array([m.ring.mean for m in measured], dtype=float)
    top.errorbar(centre, np.where(means > 0, means, np.nan) if log else means,
                 yerr=[m.ring.mean_se for m in measured], fmt="o",
                 ms=4, color="tab:blue", label=r"measured $\pm$ jackknife SE")
    top.set_ylabel("radial mean")
    top.legend(loc="upper right", fontsize=8)
    bottom.plot(centre, [m.reference.anisotropy_db for m in measured], "s-", color="k", ms=4, lw=1,
                label="white noise, exact")
    bottom.errorbar(centre, [m.ring.anisotropy_db for m in measured], yerr=[m.anisotropy_db_se for m in measured],
                    fmt="o", ms=4, color="tab:red", label=r"measured $\pm$ jackknife SE")
    bottom.set_ylabel("anisotropy (dB)")
    bottom.set_xlabel(r"band centre, $\sqrt{\lambda}$")
    bottom.legend(loc="upper right", fontsize=8)
    top.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def _plot(measured, out: str, title: str, envelope=None, log: bool = False) -> None:
    from whitenoise_verify.io import FIGURE_SUFFIXES, output_file, save_figure_atomic

    target = output_file(out, "--plot", FIGURE_SUFFIXES)  # "--plot bands.png" means the stem bands
    fig = figure(measured, title, envelope, log)
    for suffix in (".png", ".pdf"):
        print(f"wrote {save_figure_atomic(fig, target.with_name(target.name + suffix))}", file=sys.stderr)


def run(args) -> int:
    from whitenoise_verify.numeric.pointsets.eigenspaces import DEGENERATE_GAP
    from whitenoise_verify.numeric.surfaces.bands import (bands, check_band_width, coefficients, default_band_width,
        measure_bands, reference)

    from whitenoise_verify.numeric.surfaces.meshfile import read_mesh, require_surface_libraries

    require_surface_libraries()
    if args.plot == "":
        raise InvalidArgument("--plot '' is empty: give a file stem, e.g. --plot bands")
    if args.log and not args.plot:
        raise InvalidArgument("--log sets the axis of --plot; add --plot OUT")
    gap = DEGENERATE_GAP if args.eigenspace_gap is None else args.eigenspace_gap
    instead = [name for name, given in (("--generate", args.generate), ("--check", args.check)) if given is not None]
    if not args.files and not instead:
        raise InvalidArgument("surface-rings needs point files after MESH, or --generate DIR, or --check RUNS")
    if (args.files and instead) or len(instead) > 1:
        raise InvalidArgument(f"surface-rings {' and '.join(instead)}: give point files, --generate or --check alone")
    _check_sizes(args)
    mesh = read_mesh(args.mesh)
    width = check_band_width(args.band_width if args.band_width is not None else default_band_width(mesh.area))
    basis, next_frequency = _eigenbasis(mesh, args.modes)
    _check_band_count(basis, width, args.band_width is not None)
    if args.check is not None:
        _announce(basis, "--check", args.check * (sum(CHECK_N) + CHECK_N[0]), f"--check {args.check}", 8)
        return _check(basis, bands(basis, width, next_frequency, gap), args.check, args.seed, args.json)
    if args.generate is not None:
        return _generate(basis, args.generate, args.n_samples, args.sets, args.seed)
    triangles, barycentric = _located(mesh, args.files, args.tolerance)
    runs_k, n_samples = triangles.shape
    band_list = bands(basis, width, next_frequency, gap)
    references = reference(basis, band_list, n_samples, runs_k, gap)
    measured = measure_bands(None, n_samples, band_list, references,
                             coefficients=coefficients(basis, triangles, barycentric))
    envelope = None
    if args.envelope is not None:
        from whitenoise_verify.numeric.surfaces.bands import white_envelope

        _announce(basis, "--envelope", args.envelope * runs_k * n_samples, f"--envelope {args.envelope}", n_samples)
        from tqdm import tqdm

        with tqdm(total=args.envelope, desc="--envelope", unit="measurement", file=sys.stderr, delay=1.0,
                  disable=None) as bar:
            envelope = white_envelope(basis, band_list, n_samples, runs_k, args.envelope, args.seed,
                                      spaces=[ref.spaces for ref in references], progress=bar.update)
    per_mode = args.per_mode_anisotropy
    if args.json:
        print(identity.dumps(_as_json(args.mesh, args.files, basis, measured, width, n_samples, runs_k, envelope,
                                      per_mode), indent=1))
    else:
        print(_table(args.mesh, basis, measured, n_samples, runs_k, envelope, per_mode))
    if args.plot:
        _plot(measured, args.plot, f"{Path(args.mesh).name}: {runs_k} sets of N = {n_samples}", envelope, args.log)
    return EXIT_OK


_BENCH_PROBE = """
import resource, time
import trimesh
from whitenoise_verify.numeric.surfaces.mesh import check_mesh, eigenbasis
from whitenoise_verify.numeric.surfaces.bands import fourth_moments
m = trimesh.creation.torus(major_radius=1.0, minor_radius=0.4, major_sections={major}, minor_sections={minor})
start = time.perf_counter()
basis = eigenbasis(check_mesh(m.vertices, m.faces), {modes})
solved = time.perf_counter()
fourth_moments(basis)
done = time.perf_counter()
print(len(m.vertices), solved - start, done - solved, basis.solves,
      resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def bench_lines(modes: int = 200, major: int = 200, minor: int = 100) -> list[str]:
    """Wall-clock and peak RSS of a fresh process: M modes of a (major x minor)-vertex torus, and all c_ij."""
    import os
    import subprocess

    from whitenoise_verify.numeric.surfaces.meshfile import require as _require, require_surface_libraries

    require_surface_libraries()  # without the extra: one line and exit 3, not the probe's traceback and exit 4
    _require("trimesh")
    load = os.getloadavg()[0]  # the machine is shared: the figure means little without it
    probe = _BENCH_PROBE.format(modes=modes, major=major, minor=minor)
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    vertices, solve, moments, solves, rss = int(out[0]), float(out[1]), float(out[2]), int(out[3]), int(out[4])
    return [f"surface eigenbasis, M = {modes} modes of a {vertices}-vertex torus mesh (trimesh), fresh process, "
            f"load average {load:.1f} at the start:",
            f"  eigen-solve (checks, operators, shift-invert eigsh, Rayleigh-Ritz) {solve:6.2f} s, {solves} solves",
            f"  all E f_i^2 f_j^2 by exact quadrature {moments:6.2f} s;  peak RSS {rss / 1024:6.0f} MiB"]

"""`torus-rings` (alias `rings`) and `sphere-rings`: a user's point sets against exact white noise.

Both read K point sets of one N (psa's format, plain, CSV or .npy: ``numeric.pointsets.pointfiles``),
average their periodograms, and print per ring (torus) or per degree (sphere) the radial
mean and the anisotropy next to the exact white-noise expectations for the same N, K,
basis and rings; ``--json``/``--csv`` print the same as data, ``--plot OUT`` draws it,
``--generate DIR`` writes white-noise sets instead.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io.exits import EXIT_OK
from whitenoise_verify.commands import identity
from whitenoise_verify.commands.arguments import (MAX_RINGS, at_least as _at_least, count, ratio, shown, typed,
    whole_number)


def _parsed(name: str, convert, check=None):
    """An argument type whose kind, for the message, is the converter's docstring."""
    return typed(name, convert, convert.__doc__, check)


def _count(text: str) -> int:
    """an integer"""
    return whole_number(text)


GENERATE_BYTES_PER_COORDINATE = 8 * 2  # the float64 array and its formatted text, one file at a time
DEFAULT_LMAX, MAX_LMAX = 16, 64
GENERATED_N, GENERATED_SETS = 256, 10


def _seed(value: int) -> int:
    from whitenoise_verify.numeric.validation import check_seed

    return check_seed(value)


def _common(p: argparse.ArgumentParser, what: str, default_n: int) -> None:
    output = p.add_mutually_exclusive_group()
    output.add_argument("--json", action="store_true", help="print the result as JSON")
    output.add_argument("--csv", action="store_true", help="print the table as CSV")
    p.add_argument("--plot", metavar="OUT",
                   help="also draw OUT.png and OUT.pdf (and the periodogram image on the torus)")
    p.add_argument("--log", action="store_true", help="with --plot: the radial mean on a logarithmic axis")
    p.add_argument("--band-sets", type=_parsed("band-sets", _count, _at_least("band-sets", 10, 10000)), default=64,
                   help="white-noise simulations behind the anisotropy band of --plot (default 64)")
    p.add_argument("--generate", metavar="DIR",
                   help=f"instead, write white-noise {what} to DIR (no files may be given)")
    # N and K of generated sets: bounded together by the memory they need (checked before anything is made)
    p.add_argument("--N", dest="n_samples", type=_parsed("N", _count, _at_least("N", 1)),
                   help=f"points per generated set (default {default_n})")
    p.add_argument("--K", dest="sets", type=_parsed("K", _count, _at_least("K", 1)),
                   help=f"generated sets (default {GENERATED_SETS})")
    p.add_argument("--seed", type=_parsed("seed", _count, _seed), help="seed of the generated sets (default 0)")


def add_parser(subparsers) -> None:
    torus = subparsers.add_parser(
        "torus-rings", aliases=["rings"],
        help="radial mean and anisotropy per ring of 2D point sets (psa, x y, CSV, .npy) against exact white noise")
    torus.add_argument("files", nargs="*", help="K point files of one N on [0, 1)^2; their periodograms are averaged")
    torus.add_argument("--basis", choices=("complex", "cos-cos"), default="complex", help="default complex (psa's)")
    torus.add_argument("--psa", action="store_true",
                       help="psa's rings in its single-precision arithmetic: ftsize = (int)(frange / (2.f / sqrtf(N))) "
                            "(int(5 sqrt N) but at N = 225, 900, ...), nbins = (int)(ftsize * fbinsize), width ftsize / "
                            "nbins from |k| = 0, k = 0 in ring 0; files of different N as psa --avg; coordinates read "
                            "into floats (with --generate: write psa's format)")
    torus.add_argument("--ring-width", metavar="W",
                       help="ring width in integer wavenumbers (default 1; e.g. 2, 2.5, 3/2)")
    torus.add_argument("--rings", type=count("rings", 1, MAX_RINGS),
                       help=f"number of rings from |k| = 1 (default 8, at most {MAX_RINGS}); the grid they need must "
                            f"fit in 1 GiB")
    torus.add_argument("--wrap", action="store_true", help="take coordinates modulo 1 instead of refusing them")
    torus.add_argument("--psa-config", metavar="FILE",
                       help="with --psa: psa's config file (frange, fbinsize, rrange, rbinsize), read as psa reads "
                            "its common/psa.cfg")
    torus.add_argument("--stats", action="store_true",
                       help="also psa's statistics (global and average minimum distance, orientational order, "
                            "effective Nyquist frequency, oscillations) and its RDF, with white noise beside")
    torus.add_argument("--white-sets", type=_parsed("white-sets", _count, _at_least("white-sets", 2, 100000)),
                       default=None, help="white-noise runs behind the simulated references of --stats (default 20)")
    torus.add_argument("--psa-raw", metavar="DIR",
                       help="also write psa's raw curve files avg_rp.txt, avg_ani.txt (and avg_rdf.txt with --stats) "
                            "to DIR, as psa --avg --raw writes them")
    _common(torus, "point sets on the torus", GENERATED_N)
    sphere = subparsers.add_parser(
        "sphere-rings",
        help="radial mean and anisotropy per degree l of point sets on the sphere against exact white noise")
    sphere.add_argument("files", nargs="*", help="K files of one N of unit vectors ('x y z' lines, CSV, .npy)")
    sphere.add_argument("--lmax", type=_parsed("lmax", _count, _at_least("lmax", 1, MAX_LMAX)), default=DEFAULT_LMAX,
                        help=f"largest degree (default {DEFAULT_LMAX}, at most {MAX_LMAX})")
    sphere.add_argument("--per-mode-anisotropy", action="store_true",
                        help="also the old per-degree anisotropy over the 2l+1 real harmonics of the z axis; it "
                             "depends on that basis (rotating the points changes it)")
    sphere.add_argument("--normalize", action="store_true",
                        help="scale the vectors onto the sphere instead of refusing those off it by more than 1e-6")
    _common(sphere, "point sets on the sphere", GENERATED_N)


def run(args) -> int:
    if args.plot == "":
        raise InvalidArgument("--plot '' is empty: give a file stem, e.g. --plot rings")
    if args.generate is not None:
        if args.files:
            raise InvalidArgument(f"--generate {args.generate!r} writes point sets and reads none; "
                                  f"drop the files ({args.files[0]}, ...) or --generate")
        args.n_samples = GENERATED_N if args.n_samples is None else args.n_samples
        args.sets = GENERATED_SETS if args.sets is None else args.sets
        args.seed = 0 if args.seed is None else args.seed
        return _generate(args)
    given = [f"--{name}" for name, value in (("N", args.n_samples), ("K", args.sets), ("seed", args.seed))
             if value is not None]
    if given:
        raise InvalidArgument(f"{', '.join(given)} describe{'s' if len(given) == 1 else ''} generated sets and need "
                              f"--generate DIR; with point files, N and K come from the files")
    if not args.files:
        raise InvalidArgument(f"{args.command} needs point files, or --generate DIR")
    if args.log and not args.plot:
        raise InvalidArgument("--log sets the axis of --plot; add --plot OUT")
    if args.command != "sphere-rings" and not args.psa:
        _layout(args, 1)  # the rings' bounds, before any file is read
    return _sphere(args) if args.command == "sphere-rings" else _torus(args)


# ---- generating white noise ----

def _generate_directory(path: str):
    from whitenoise_verify.io import OutputError, output_directory

    try:
        return output_directory(path)
    except OutputError as error:  # its message names the latex/plot option; this one is --generate
        raise InvalidArgument(str(error).replace(f"-o {path!r}", f"--generate {path!r}", 1)) from None


def _generate(args) -> int:
    from whitenoise_verify.numeric.pointsets.pointfiles import format_points
    from whitenoise_verify.numeric.validation import MEMORY_LIMIT_BYTES
    from whitenoise_verify.io import write_atomic

    dims = 3 if args.command == "sphere-rings" else 2
    needed = args.sets * args.n_samples * dims * GENERATE_BYTES_PER_COORDINATE
    if needed > MEMORY_LIMIT_BYTES:  # before any allocation or directory
        raise InvalidArgument(f"--generate of K={args.sets} sets of N={args.n_samples} points needs about "
                              f"{needed / 2**30:.3g} GiB (limit {MEMORY_LIMIT_BYTES / 2**30:.0f} GiB); use a smaller "
                              f"--K or --N")
    if dims == 3:
        from whitenoise_verify.numeric.pointsets.sphere import uniform_sphere_points

        sets, header = uniform_sphere_points(args.seed, args.n_samples, args.sets), ""
    else:
        from whitenoise_verify.numeric.pointsets.torus import white_noise_points

        sets = white_noise_points(args.seed, args.n_samples, args.sets, tag=1)
        header = f"{args.n_samples}\n" if args.psa else ""
    out = _generate_directory(args.generate)
    for i, points in enumerate(sets):
        write_atomic(out / f"points-{i:03d}.txt", header + format_points(points))
    where = "on the sphere" if dims == 3 else "on the torus" + (" in psa's format" if header else "")
    print(f"wrote {args.sets} white-noise point sets of N = {args.n_samples} {where} (seed {args.seed}) to {out}")
    return EXIT_OK


# ---- the torus ----

def _layout(args, n_samples: int, psa_config=None):
    from whitenoise_verify.numeric.pointsets.rings import psa_layout, width_layout

    if args.psa:
        if args.ring_width is not None or args.rings is not None:
            raise InvalidArgument("--psa sets psa's rings; it cannot be combined with --ring-width or --rings")
        return psa_layout(n_samples, psa_config)
    text, rings = args.ring_width or "1", 8 if args.rings is None else args.rings
    try:
        width = ratio(text.removeprefix("-"))  # ASCII digits only: no '1e309', no superscripts
    except ValueError:
        raise InvalidArgument(f"ring width {shown(text)} is not a number (e.g. 1, 2.5, 3/2)") from None
    if width * rings > MAX_RINGS:  # the outer ring, before any grid is planned (the grid's own check follows)
        raise InvalidArgument(f"--rings {rings} of --ring-width {text} reach |k| = {float(1 + width * rings):g}; "
                              f"at most {MAX_RINGS:.0e}")
    return width_layout(text, rings)


def _check_torus_options(args) -> None:
    if args.white_sets is not None and not args.stats:
        raise InvalidArgument(f"--white-sets {args.white_sets} sets the simulations of --stats; add --stats")
    if args.psa_raw is not None and not args.psa:
        raise InvalidArgument(f"--psa-raw {args.psa_raw!r} writes psa's files of psa's rings and needs --psa")


def _torus(args) -> int:
    from whitenoise_verify.commands import psa_output
    from whitenoise_verify.numeric.pointsets.torus import (DOUBLE_ROUNDING, SINGLE_ROUNDING, check_grid_memory,
        grid_radius, measure_layout)

    _check_torus_options(args)
    if args.stats:
        psa_output.require_scipy()  # before any file is read
    psa_config = psa_output.config(args)
    files, sets, n_samples, notes = psa_output.read_sets(args)
    stacked = psa_output.spectrum_sets(sets, n_samples)
    layout = _layout(args, n_samples, psa_config)
    check_grid_memory(grid_radius(layout), n_samples, f"psa's rings reach |k| = ftsize = {grid_radius(layout)} at "
                      f"N = {n_samples}: use --ring-width and --rings instead" if args.psa
                      else "use fewer or narrower rings")
    rows, grid = measure_layout(args.basis, stacked, layout, SINGLE_ROUNDING if args.psa else DOUBLE_ROUNDING)
    result = _torus_json(files, n_samples, args.basis, layout, rows, psa=args.psa)
    if notes:
        result["notes"] = notes
    if args.psa:
        result["psa_config"] = psa_config.as_json()
    if args.stats:
        from tqdm import tqdm

        replicas = args.white_sets or psa_output.DEFAULT_WHITE_SETS
        with tqdm(total=replicas, desc="white-noise runs", unit="run", file=sys.stderr, delay=1.0,
                  disable=None) as bar:
            result.update(psa_output.statistics_section(sets, n_samples, psa_config, replicas, bar.update))
    if args.psa_raw:
        psa_output.write_raw(args.psa_raw, result, rows)
    if args.plot:
        _plot_torus(args, stacked, layout, rows, grid)
    _emit(args, result, _torus_text(result))
    return EXIT_OK


def _number(value):
    return None if value is None or (isinstance(value, float) and not math.isfinite(value)) else value


ROUND_OFF_NOTE = ("~0: the ring's mean power is at round-off level (below N (eps + 2 pi |k| delta)^2 x 100, eps the "
                  "transform's precision, delta the coordinates' rounding), so it has no anisotropy")


def _torus_json(files, n_samples, basis, layout, rows, psa: bool = False) -> dict:
    scale = 2 / math.sqrt(n_samples)
    rings = []
    for r in rows:
        ring = {"r_low": r.r_low, "r_high": r.r_high, "psa_low": r.r_low * scale, "psa_high": r.r_high * scale,
                "vectors": r.vectors, "radial_mean": _number(r.radial_mean), "anisotropy_db": _number(r.anisotropy_db),
                "no_power": r.no_power, "round_off": r.round_off,
                "ring_variance": _number(r.ring_variance), "white_radial_mean": _number(r.white_radial_mean),
                "white_radial_mean_sd": _number(r.white_radial_mean_sd),
                "white_anisotropy_db": _number(r.white_anisotropy_db),
                "white_ring_variance": _number(r.white_ring_variance)}
        if psa:
            power, db = r.psa_values()
            ring.update(psa_radial_mean=power, psa_anisotropy_db=_number(db))
        rings.append(ring)
    out = {
        "domain": "torus", "N": n_samples, "K": len(files), "basis": basis, "layout": layout.as_json(),
        "psa_frequency_scale": scale, "files": [{"path": f.path, "format": f.format} for f in files],
        "white_anisotropy_note": "white_anisotropy_db = 10 log10(E ring variance / (E radial mean)^2), exact",
        "no_power_note": ROUND_OFF_NOTE.split(": ", 1)[1],
        "rings": rings,
    }
    if psa:
        out["psa_values_note"] = ("psa_radial_mean and psa_anisotropy_db are what psa writes: 0 and 0 dB for an empty "
                                  "ring, -inf dB (null here) for a ring of one vector, otherwise the measured values")
    return out


def _shown(value, spec: str, width: int) -> str:
    return f"{'none':>{width}}" if value is None else f"{value:{width}{spec}}"


def _formats(files) -> str:
    kinds = sorted({f["format"] for f in files})
    return ", ".join(kinds)


def _layout_words(layout: dict) -> str:
    where = "k = 0 in ring 0" if layout["k0_included"] else "k = 0 left out"
    name = "psa's rings: " if layout["name"] == "psa" else ""
    single = ", binned in single precision as psa bins" if layout.get("arithmetic", "exact") != "exact" else ""
    return (f"{name}{layout['count']} rings of width {layout['width_exact']} from |k| = {layout['start']:g}, "
            f"{where}{single}")


def _torus_text(result: dict) -> str:
    from whitenoise_verify.commands.psa_output import significant, stats_text

    sets = f"point set{'s' if result['K'] != 1 else ''}"
    labels = [f"{r['r_low']:g} <= |k| < {r['r_high']:g}" for r in result["rings"]]
    width = max([22] + [len(label) + 2 for label in labels])
    lines = [f"K = {result['K']} {sets} of N = {result['N']} ({_formats(result['files'])}) on the torus, "
             f"{result['basis']} basis; {_layout_words(result['layout'])}",
             f"{'ring (integer |k|)':<{width}}{'vectors':>8}{'radial mean':>13}{'white':>9}{'(sd)':>9}"
             f"{'anisotropy dB':>15}{'white dB':>10}"]
    for ring, r in zip(labels, result["rings"]):
        sd = "" if r["white_radial_mean_sd"] is None else f"({significant(r['white_radial_mean_sd'], 3)})"
        mean = significant(r["radial_mean"]) + ("~0" if r["no_power"] else "")
        lines.append(f"{ring:<{width}}{r['vectors']:>8}{mean:>13}{significant(r['white_radial_mean']):>9}{sd:>9}"
                     f"{_shown(r['anisotropy_db'], '.3f', 15)}{_shown(r['white_anisotropy_db'], '.3f', 10)}")
    if any(r["no_power"] for r in result["rings"]):
        lines.append(ROUND_OFF_NOTE)
    if any((r["anisotropy_db"] is None and not r["no_power"]) or r["white_anisotropy_db"] is None
           for r in result["rings"]):
        lines.append("none: the ring has fewer than 2 vectors, or its values are all equal (complex basis, N = 1: "
                     "P = 1 at every k), so its anisotropy has no dB value" +
                     ("; psa writes 0 and 0 dB for an empty ring, -inf dB for one vector" if "psa_config" in result
                      else ""))
    lines.append("white: exact expectations for white noise of the same N, K, basis and rings; dB = 10 log10(E ring "
                 "variance / (E radial mean)^2); psa's frequency = |k| * 2/sqrt(N)")
    lines.extend(result.get("notes", []))
    if "statistics" in result:
        lines.append("")
        lines.extend(stats_text(result))
    return "\n".join(lines)


def _emit(args, result: dict, text: str) -> None:
    if args.json:
        print(identity.dumps(result, indent=1))
    elif getattr(args, "csv", False):
        sys.stdout.write(_csv(result["rings"] if "rings" in result else result["degrees"]))
        if "statistics" in result:  # --stats: two more tables, each after a '# name' line
            statistics = [{"statistic": name, "value": entry["value"], "white_kind": entry["white"]["kind"],
                           "white_mean": entry["white"]["mean"],
                           "white_sd": entry["white"].get("simulated", entry["white"])["sd"]}
                          for name, entry in result["statistics"].items()]
            sys.stdout.write("\n# statistics\n" + _csv(statistics) + "\n# rdf\n" + _csv(result["rdf"]))
    else:
        print(text)


def _csv(table: list[dict]) -> str:
    if not table:
        return ""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(table[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: ("" if v is None else v) for k, v in row.items()} for row in table)
    return buffer.getvalue()


def _figure_paths(out: str):
    from whitenoise_verify.io import FIGURE_SUFFIXES, output_file

    return output_file(out, "--plot", FIGURE_SUFFIXES)  # its directory made, as latex -o does


def _save(figures, base) -> None:
    import matplotlib.pyplot as plt

    from whitenoise_verify.io import save_figure_atomic

    for suffix_name, figure in figures:
        for ext in (".png", ".pdf"):
            # an OSError here (disk full, permissions) is the environment's, left to the command's handler
            print(f"wrote {save_figure_atomic(figure, base.with_name(base.name + suffix_name + ext))}", file=sys.stderr)
        plt.close(figure)


def _plot_torus(args, stacked, layout, rows, grid) -> None:
    from whitenoise_verify.numeric.plots.rings import periodogram_image, torus_rings_figure, white_torus_band

    base = _figure_paths(args.plot)
    runs_k, n_samples, _ = stacked.shape
    band = white_torus_band(args.basis, n_samples, runs_k, layout, args.band_sets, seed=0)
    _save([("", torus_rings_figure(rows, band, n_samples, runs_k, args.basis, layout, args.log)),
           ("-periodogram", periodogram_image(grid, n_samples, runs_k, args.basis, layout))], base)


# ---- the sphere ----

PER_MODE_NOTE = ("per-mode: the variance over the 2l+1 real harmonics of the z axis, which depends on that basis "
                 "(rotate the points and it changes); the default anisotropy is its expectation over a Haar-random "
                 "orthonormal basis of the degree, which does not")


def _sphere(args) -> int:
    from whitenoise_verify.commands.psa_output import significant
    from whitenoise_verify.numeric.pointsets.pointfiles import read_point_sets, read_sphere_points
    from whitenoise_verify.numeric.pointsets.sphere import measure_degrees

    files, stacked = read_point_sets(args.files, read_sphere_points, normalize=args.normalize)
    n_samples = stacked.shape[1]
    rows = measure_degrees(stacked, args.lmax)
    per_mode = args.per_mode_anisotropy
    degrees = []
    for r in rows:
        degree = {"l": r.l, "modes": r.modes, "radial_mean": r.radial_mean, "anisotropy_db": _number(r.anisotropy_db),
                  "no_power": r.no_power, "haar_variance": _number(r.haar_variance),
                  "white_radial_mean": r.white_radial_mean, "white_radial_mean_sd": r.white_radial_mean_sd,
                  "white_anisotropy_db": _number(r.white_anisotropy_db),
                  "white_haar_variance": _number(r.white_haar_variance)}
        if per_mode:
            degree.update(per_mode_anisotropy_db=_number(r.per_mode_anisotropy_db), ring_variance=r.ring_variance,
                          white_per_mode_anisotropy_db=_number(r.white_per_mode_anisotropy_db),
                          white_ring_variance=r.white_ring_variance)
        degrees.append(degree)
    result = {
        "domain": "sphere", "N": n_samples, "K": len(files), "basis": "real spherical harmonics, E Y^2 = 1",
        "lmax": args.lmax, "files": [{"path": f.path, "format": f.format} for f in files],
        "anisotropy_note": "anisotropy_db: the expected variance over m for a Haar-random orthonormal basis of each "
                           "degree / radial mean^2, in dB; the same for every rotation of the points",
        "degrees": degrees,
    }
    if per_mode:
        result["per_mode_note"] = PER_MODE_NOTE
    if args.plot:
        from whitenoise_verify.numeric.plots.rings import sphere_rings_figure

        _save([("", sphere_rings_figure(rows, n_samples, len(files), args.band_sets, log=args.log,
                                        per_mode=per_mode))], _figure_paths(args.plot))
    sets = f"point set{'s' if len(files) != 1 else ''}"
    lines = [f"K = {len(files)} {sets} of N = {n_samples} ({_formats(result['files'])}) on the sphere; "
             f"per degree l, the 2l+1 real harmonics",
             f"{'l':>3}{'modes':>7}{'radial mean':>13}{'white':>9}{'(sd)':>9}{'anisotropy dB':>15}{'white dB':>10}"
             + (f"{'per-mode dB':>13}{'white':>9}" if per_mode else "")]
    for d in result["degrees"]:
        mean = significant(d["radial_mean"]) + ("~0" if d["no_power"] else "")
        lines.append(f"{d['l']:>3}{d['modes']:>7}{mean:>13}{significant(d['white_radial_mean']):>9}"
                     f"{'(' + significant(d['white_radial_mean_sd'], 3) + ')':>9}"
                     f"{_shown(d['anisotropy_db'], '.3f', 15)}{_shown(d['white_anisotropy_db'], '.3f', 10)}"
                     + (f"{_shown(d['per_mode_anisotropy_db'], '.3f', 13)}"
                        f"{_shown(d['white_per_mode_anisotropy_db'], '.3f', 9)}" if per_mode else ""))
    if any(d["no_power"] for d in result["degrees"]):
        lines.append("~0: the degree's mean power is at round-off level (below 100 N (1e-14)^2), so it has no "
                     "anisotropy")
    lines.append("anisotropy: the variance over m expected for a Haar-random orthonormal basis of the degree / radial "
                 "mean^2 (the same for every rotation of the points); white: exact expectations for uniform points "
                 "of the same N and K (kappa_lm and the modes' covariances)")
    if per_mode:
        lines.append(PER_MODE_NOTE)
    _emit(args, result, "\n".join(lines))
    return EXIT_OK

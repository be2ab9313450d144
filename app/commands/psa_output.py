"""The psa side of ``torus-rings``: psa's config, its reading of files of different N, its statistics and its files.

* ``--psa-config FILE`` is read as psa reads ``common/psa.cfg`` (``numeric.pointsets.psa_config``).
* With ``--psa`` files of different N are averaged as ``psa --avg`` averages them: the
  spectrum (rings) and the spatial statistics use the first N_min points of every file;
  the RDF and the spectral statistics use each file's full set (binned for N_min), as psa
  does; psa's own notice is repeated on stderr.  Coordinates are read into floats, as psa reads them.
* ``--stats`` adds psa's five statistics in psa's printed units and its RDF, each with white
  noise beside (``numeric.pointsets.psa_reference``); ``--psa-raw DIR`` writes psa's raw
  curve files (``avg_rp.txt``, ``avg_ani.txt``, ``avg_rdf.txt``) as ``psa --avg --raw`` does.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument

STAT_COLUMNS = (("global_min_distance", "G-MD"), ("average_min_distance", "A-MD"), ("orientational_order", "BOO"),
                ("effective_nyquist", "E-Nyq."), ("oscillations", "Osci."))
UNITS = {"global_min_distance": "times rnorm = 1 / sqrt(2 / (sqrt 3 N)), the hexagonal lattice's spacing",
         "average_min_distance": "times rnorm", "orientational_order": "none (0 .. 1)",
         "effective_nyquist": "times fnorm = 2 / sqrt(N), the hexagonal lattice's Nyquist frequency",
         "oscillations": "psa's metric (none)"}
DEFAULT_WHITE_SETS = 20


def config(args):
    """psa's settings: the defaults, or ``--psa-config`` read as psa reads its file (which needs ``--psa``)."""
    from whitenoise_verify.numeric.pointsets.psa_config import PsaConfig, read_psa_config

    if args.psa_config is None:
        return PsaConfig()
    if not args.psa:
        raise InvalidArgument(f"--psa-config {args.psa_config!r} sets psa's rings and needs --psa")
    return read_psa_config(args.psa_config)


def read_sets(args):
    """(files, the K sets as read, N used for the spectrum, notes).

    Without ``--psa`` all files must hold one N (``read_point_sets``); with it, different N
    are allowed and psa's rule applies.  With ``--psa`` coordinates become floats.
    """
    from whitenoise_verify.numeric.pointsets.pointfiles import read_plane_points, read_point_sets
    from whitenoise_verify.numeric.pointsets.psa_statistics import as_psa_points

    notes = []
    if not args.psa:
        files, stacked = read_point_sets(args.files, read_plane_points, wrap=args.wrap)
        return files, list(stacked), stacked.shape[1], notes
    files = [read_plane_points(path, wrap=args.wrap) for path in args.files]
    sets = [as_psa_points(f.points).astype(np.float64) for f in files]
    sizes = [len(s) for s in sets]
    n_used = min(sizes)
    if len(set(sizes)) > 1:
        print(f"Analyzing only the first {n_used} points from each file", file=sys.stderr)  # psa's words
        notes.append(f"files of different N ({', '.join(map(str, sizes))}): as psa --avg, the rings and the spatial "
                     f"statistics use the first {n_used} points of each file; the RDF and the spectral statistics "
                     f"use every point of each file, on the bins of N = {n_used}")
    notes.append("coordinates read into single precision, as psa reads them")
    return files, sets, n_used, notes


def spectrum_sets(sets, n_used: int) -> np.ndarray:
    """The first N_used points of every set, stacked (K, N_used, 2): what psa's Fourier transform sums over."""
    return np.stack([s[:n_used] for s in sets])


def _finite(value):
    return value if isinstance(value, (int, float)) and math.isfinite(value) else None


def _clean(value):
    """JSON has no NaN or infinity: every non-finite number (N = 1 has no pair, N = 2 no triangle) becomes null."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float):
        return _finite(value)
    return value


def require_scipy() -> None:
    """--stats needs scipy (Delaunay, k-d trees, J0, the incomplete beta): without it, one line and exit 3."""
    import importlib

    from whitenoise_verify.io.exits import EnvironmentFailure

    try:
        importlib.import_module("scipy")
    except ImportError:
        raise EnvironmentFailure("torus-rings --stats needs scipy: pip install 'whitenoise-verify[psa]'") from None


def statistics_section(sets, n_used: int, psa_config, replicas: int, progress=None) -> dict:
    """``statistics`` and ``rdf`` of the JSON: psa's values, each with its white-noise reference."""
    from whitenoise_verify.numeric.pointsets import psa_reference as ref
    from whitenoise_verify.numeric.pointsets import psa_statistics as stats
    from whitenoise_verify.numeric.pointsets.psa_config import rdf_bins, rnorm

    singles = [stats.as_psa_points(s) for s in sets]
    sizes = [len(s) for s in sets]
    values, unique = ref.measure_statistics(singles, n_used)
    simulated = ref.simulate_statistics(sizes, replicas, seed=0, progress=progress)
    section = {}
    for name, _ in STAT_COLUMNS:
        white = simulated[name].as_json()
        if name == "average_min_distance":
            white = {"kind": "exact", "mean": ref.nearest_neighbour_mean(n_used) * float(rnorm(n_used)),
                     "note": "E d_NN = B(pi/4; 1/2, N) / (2 sqrt pi) + corner integral, times rnorm; the spread is "
                             "simulated", "simulated": white}
        entry = {"value": _finite(values[name]), "unit": UNITS[name], "white": white}
        if name == "orientational_order" and not unique:
            entry["note"] = ("the Delaunay triangulation is not unique (cocircular points, e.g. a lattice): psa (CGAL) "
                             "and scipy pick different ones, so this value is not a property of the point set")
        section[name] = entry
    nbins, maxdist, dx = rdf_bins(n_used, psa_config)
    measured = np.mean([stats.rdf(s, nbins, dx) for s in singles], axis=0) if nbins else np.zeros(0)
    white_mean, white_sd = ref.white_rdf(nbins, float(dx), sizes)
    x = stats.to_x(np.arange(nbins), dx).astype(np.float64) if nbins else np.zeros(0)
    scale = float(rnorm(n_used))
    return _clean({
        "statistics": section,
        "statistics_note": (f"psa's statistics of the K files averaged as psa --avg; white: exact where a closed form "
                            f"exists, else {replicas} simulated runs of white noise with the same file sizes (seed 0), "
                            f"mean, sd and the central 95.45 %"),
        "rdf_layout": {"bins": nbins, "dx": float(dx), "max_distance": float(maxdist), "rrange": psa_config.rrange,
                       "rbinsize": psa_config.rbinsize, "r_normalized_scale": scale},
        "rdf": [{"r": float(x[i]), "r_high": float(x[i] + dx), "r_normalized": float(x[i]) * scale,
                 "value": float(measured[i]), "white_mean": float(white_mean[i]),
                 "white_sd": float(white_sd[i])} for i in range(nbins)],
    })


def significant(value, digits: int = 4) -> str:
    """``digits`` significant figures: fixed point from 1e-3 to 1e4, else scientific (never 0.0000 for 1e-7)."""
    if value is None:
        return "none"
    if value == 0 or not math.isfinite(value):
        return f"{value:g}"
    magnitude = math.floor(math.log10(abs(value)))
    if -3 <= magnitude < 4:
        return f"{value:.{max(0, digits - 1 - magnitude)}f}"
    return f"{value:.{digits - 1}e}"


def stats_text(result: dict) -> list[str]:
    """psa's --stats table (its header and an 'avg' row, 3 decimals) and white noise's row beneath, then the RDF."""
    section = result["statistics"]
    header = "File            " + "".join(f"\t{label}" for _, label in STAT_COLUMNS)
    row = lambda label, pick: f"{label:<16}  " + "".join(  # noqa: E731
        "\t" + ("-" if pick(section[name]) is None else f"{pick(section[name]):.3f}") for name, _ in STAT_COLUMNS)
    lines = [header, row("avg", lambda s: s["value"]), row("white (mean)", lambda s: s["white"]["mean"])]
    for name, label in STAT_COLUMNS:
        entry, white = section[name], section[name]["white"]
        spread = white["simulated"] if white["kind"] == "exact" else white
        kind = "exact" if white["kind"] == "exact" else f"simulated, {spread['replicas']} runs"
        lines.append(f"  {label:<7} {significant(entry['value']):>10}   white {significant(white['mean']):>10} ({kind}), "
                     f"sd {significant(spread['sd'])}, 95.45 % of runs in [{significant(spread['band'][0])}, "
                     f"{significant(spread['band'][1])}]" + (f"  [{entry['note'].split(':')[0]}]" if "note" in entry
                                                           else ""))
    rdf = [b for b in result["rdf"] if b["white_sd"]]
    if rdf:
        worst = max(rdf, key=lambda b: abs(b["value"] - b["white_mean"]) / b["white_sd"])
        z = (worst["value"] - worst["white_mean"]) / worst["white_sd"]
        layout = result["rdf_layout"]
        lines.append(f"  RDF: {layout['bins']} bins of width {layout['dx']:.6g} to {layout['max_distance']:.6g} "
                     f"(rrange {layout['rrange']:g}, rbinsize {layout['rbinsize']:g}); white: exact E and sd per bin; "
                     f"largest |value - E| / sd = {abs(z):.2f} at r = {worst['r']:.4g} (--json or --psa-raw for all)")
    lines.append("  " + result["statistics_note"])
    return lines


def raw_files(result: dict, rows) -> dict[str, str]:
    """psa --avg --raw's files: 'x y' per line, C++'s default 6 significant digits, psa's empty-ring values."""
    from whitenoise_verify.numeric.pointsets.psa_statistics import to_x

    width = result["layout"].get("width_single", result["layout"]["width"])
    x = [float(v) for v in to_x(np.arange(len(rows)), np.float32(width))]
    values = [r.psa_values() for r in rows]
    files = {"avg_rp.txt": "".join(f"{xi:g} {v[0]:g}\n" for xi, v in zip(x, values)),
             "avg_ani.txt": "".join(f"{xi:g} {v[1]:g}\n" for xi, v in zip(x, values))}
    if "rdf" in result:
        files["avg_rdf.txt"] = "".join(f"{b['r']:g} {b['value']:g}\n" for b in result["rdf"])
    return files


def write_raw(directory: str, result: dict, rows) -> None:
    from whitenoise_verify.io import output_directory, write_atomic

    out = output_directory(directory, "--psa-raw")
    for name, text in raw_files(result, rows).items():
        print(f"wrote {write_atomic(out / name, text)}", file=sys.stderr)

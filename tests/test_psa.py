"""torus-rings against psa itself: its single-precision layout for every N, its own recorded output, its config.

The emulation below is written from psa's source (analysis.cpp, curve.h, periodogram.cpp)
independently of ``numeric.pointsets.psa_config``: vectorised over N, float32 throughout.
The recorded output (``tests/data/psa``, see ``psa_cases``) is psa's, so these tests need
no psa to run.  Tolerances, and why:

* ring x values and RDF bins: psa's printed text exactly (both are single-precision
  values we compute the same way; the RDF's pairs are binned in psa's float arithmetic);
* radial power: 2e-5 relative, anisotropy: 5e-4 dB.  psa sums cosf/sinf of a float phase
  -2 pi (wx x + wy y), whose rounding (about 6e-8 of up to 2 pi 2 ftsize, i.e. 1e-4 rad
  at N = 9025) moves each term; we sum in double (finufft, eps 1e-12) over the same float
  coordinates.  The worst over the recorded cases is 1.0e-5 relative (white-3600) and 1e-4 dB
  (grid-225): one unit of psa's sixth printed digit, so the tolerances leave room for 2-5 units;
* statistics: psa prints 3 decimals, so |ours - psa| <= 0.0005 plus 1e-6 for psa's float sums;
* RDF values: 6 printed digits, so one unit of the sixth digit, 1e-5 relative (psa's float and our double
  round to different sides of a half unit now and then).
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest

import psa_cases
from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.pointsets.psa_config import PsaConfig, atof, read_psa_config
from whitenoise_verify.numeric.pointsets.rings import RingLayout, psa_layout

f32 = np.float32
RP_RELATIVE, ANI_DB, STAT_ABS, RDF_RELATIVE = 2e-5, 5e-4, 0.0005 + 1e-6, 1e-5


def emulated_layout(n: np.ndarray, frange=10.0, fbinsize=0.5):
    """psa's ftsize, nbins, dx for an array of N, in float32 as analysis.cpp and Curve compute them."""
    fnorm = f32(2.0) / np.sqrt(n.astype(f32))
    ftsize = (f32(frange) / fnorm).astype(np.int64)
    nbins = (ftsize.astype(f32) * f32(fbinsize)).astype(np.int64)
    return ftsize, nbins, ftsize.astype(f32) / nbins.astype(f32)


def test_layout_is_psas_single_precision_layout_for_every_n_to_1e5():
    n = np.arange(1, 100_001)
    ftsize, nbins, dx = emulated_layout(n)
    for i, count in enumerate(n.tolist()):
        layout = psa_layout(count)
        assert (layout.grid_high + 1, layout.count, layout.single_width) == (ftsize[i], nbins[i], float(dx[i])), count
        assert layout.width == Fraction(int(ftsize[i]), int(nbins[i])), count
    exact = np.array([int(5 * math.sqrt(v)) for v in n.tolist()])
    parting = n[ftsize != exact]
    assert parting[parting < 10_000].tolist() == [225, 900, 2601, 3600, 3969, 9025]
    assert len(parting) == 17  # the count below 10^5, every one a perfect square


def psa_loop_counts(ftsize: int, nbins: int, dx: np.float32) -> np.ndarray:
    """Periodogram::RadialPower's Nr: x, y over [0, 2 ftsize), cx = |x - ftsize|, r = sqrtf(cx^2 + cy^2)."""
    x = np.arange(2 * ftsize)
    cx = np.abs(x - ftsize)
    k2 = (cx[:, None] ** 2 + cx[None, :] ** 2).astype(f32)
    i = (np.sqrt(k2) / dx).astype(np.int64)
    return np.bincount(i[i < nbins], minlength=nbins)


def test_ring_membership_is_psas_loop_for_every_layout_to_n_4000():
    seen = set()
    ftsize, nbins, dx = emulated_layout(np.arange(1, 4001))
    for n in range(1, 4001):
        key = (int(ftsize[n - 1]), int(nbins[n - 1]))
        if key in seen:
            continue
        seen.add(key)
        layout = psa_layout(n)
        k = np.arange(-key[0], key[0] + 1)
        kx, ky = np.meshgrid(k, k, indexing="ij")
        ring = layout.ring_of(kx, ky)
        counts = np.bincount(ring[ring >= 0], minlength=layout.count)
        assert counts.tolist() == psa_loop_counts(*key, dx[n - 1]).tolist(), n
    assert len(seen) > 300


def test_single_precision_membership_differs_from_exact_edges_where_psa_does():
    """At N = 121 psa puts |k| = 55 = ftsize (10 vectors on its grid) in the last ring; exact edges would not."""
    layout = psa_layout(121)
    exact = RingLayout("exact", layout.start, layout.width, layout.count, True)
    k = np.arange(-55, 56)
    kx, ky = np.meshgrid(k, k, indexing="ij")
    on_grid = (kx < 55) & (ky < 55)
    moved = (layout.ring_of(kx, ky) != np.where(on_grid, exact.ring_index(kx**2 + ky**2), -1))
    assert moved.sum() == 10 and set((kx[moved] ** 2 + ky[moved] ** 2).tolist()) == {3025}
    assert (layout.ring_of(kx, ky)[moved] == layout.count - 1).all()


# ---- psa's recorded output ----

def _run(capsys, *argv):
    """main(argv): exit code, stdout, stderr; a warning on the way is an error of the command."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _floats(rows):
    return np.array([[float(v) for v in row] for row in rows])


def _ours(tmp_path, capsys, name, *extra):
    paths = psa_cases.write_case(name, tmp_path / "points")
    config = ["--psa-config", str(tmp_path / "points" / "psa.cfg")] if psa_cases.CASES[name][2] else []
    code, out, _ = _run(capsys, "torus-rings", "--psa", "--json", "--psa-raw", str(tmp_path / "raw"), *config,
                        *extra, *paths)
    assert code == 0
    raw = {m: [line.split(" ") for line in (tmp_path / "raw" / f"avg_{m}.txt").read_text().splitlines()]
           for m in ("rp", "ani", "rdf") if (tmp_path / "raw" / f"avg_{m}.txt").exists()}
    return json.loads(out), raw


RING_CASES = [name for name in psa_cases.CASES if name != "white-9025"]
SLOW_9025 = pytest.param("white-9025", marks=pytest.mark.slow)


@pytest.mark.parametrize("name", RING_CASES + [SLOW_9025])
def test_rings_are_psas(tmp_path, capsys, name):
    result, raw = _ours(tmp_path, capsys, name)
    psa = psa_cases.recorded(name)
    assert [row[0] for row in raw["rp"]] == [row[0] for row in psa["rp"]]  # same rings, same printed x
    assert [row[0] for row in raw["ani"]] == [row[0] for row in psa["ani"]]
    theirs_rp, theirs_ani = _floats(psa["rp"])[:, 1], _floats(psa["ani"])[:, 1]
    ours_rp, ours_ani = _floats(raw["rp"])[:, 1], _floats(raw["ani"])[:, 1]
    powered = np.array([not ring["no_power"] for ring in result["rings"]])
    # psa's own float32 arithmetic leaves round-off power of up to 1e-6 in a lattice's empty rings
    assert (theirs_rp[~powered] < 1e-6).all()
    assert np.allclose(ours_rp[powered], theirs_rp[powered], rtol=RP_RELATIVE, atol=0)
    finite = powered & np.isfinite(theirs_ani)
    assert np.abs(ours_ani[finite] - theirs_ani[finite]).max(initial=0) <= ANI_DB
    assert (np.isinf(ours_ani) == np.isinf(theirs_ani))[powered].all()  # a one-vector ring: -inf in both


def test_a_lattice_has_rings_without_power_marked(tmp_path, capsys):
    result, _ = _ours(tmp_path, capsys, "grid-225")
    empty = [r for r in result["rings"] if r["no_power"]]
    assert len(empty) > 20 and all(r["anisotropy_db"] is None for r in empty)
    assert all(r["radial_mean"] <= r["round_off"] for r in empty)
    lattice = [r for r in result["rings"] if not r["no_power"]]
    assert all(r["radial_mean"] > 1 for r in lattice)  # rings holding lattice vectors (P = N there)
    code, out, _ = _run(capsys, "torus-rings", "--psa", *psa_cases.write_case("grid-225", tmp_path / "again"))
    assert "~0" in out and "round-off level" in out
    white, _ = _ours(tmp_path / "white", capsys, "white-225")
    assert not any(r["no_power"] for r in white["rings"])


def test_empty_and_single_vector_rings_are_written_as_psa_writes_them(tmp_path, capsys):
    result, raw = _ours(tmp_path, capsys, "config-empty-64")
    psa = psa_cases.recorded("config-empty-64")
    empty = [i for i, r in enumerate(result["rings"]) if r["vectors"] == 0]
    assert empty and all(result["rings"][i]["radial_mean"] is None for i in empty)
    assert all(raw["rp"][i] == psa["rp"][i] == [raw["rp"][i][0], "0"] for i in empty)
    assert all(raw["ani"][i] == psa["ani"][i] == [raw["ani"][i][0], "0"] for i in empty)
    single, _ = _ours(tmp_path / "single", capsys, "config-400")
    assert single["rings"][0]["vectors"] == 1 and single["rings"][0]["anisotropy_db"] is None
    assert psa_cases.recorded("config-400")["ani"][0] == ["0", "-inf"]


def _psa_row(lines: list[str]) -> dict[str, float]:
    header, row = lines[-2].split("\t"), lines[-1].split("\t")
    return {label.strip(): float(value) for label, value in zip(header[1:], row[1:])}


STAT_LABELS = {"G-MD": "global_min_distance", "A-MD": "average_min_distance", "BOO": "orientational_order",
               "E-Nyq.": "effective_nyquist", "Osci.": "oscillations"}


@pytest.mark.parametrize("name", RING_CASES + [SLOW_9025])
def test_statistics_and_rdf_are_psas(name):
    from whitenoise_verify.numeric.pointsets import psa_statistics as stats
    from whitenoise_verify.numeric.pointsets.psa_config import rdf_bins
    from whitenoise_verify.numeric.pointsets.psa_reference import measure_statistics

    sets = [stats.as_psa_points(p) for p in psa_cases.point_sets(name)]
    n_used = min(len(s) for s in sets)
    ours, unique = measure_statistics(sets, n_used)
    psa = psa_cases.recorded(name)
    plain, cgal = _psa_row(psa["stdout"]), _psa_row(psa["stdout_cgal"])
    for label, value in cgal.items():
        if label == "BOO" and not unique:
            continue  # a lattice: CGAL's triangulation is one of many
        assert abs(ours[STAT_LABELS[label]] - value) <= STAT_ABS, (label, ours[STAT_LABELS[label]], value)
    sizes = [len(s) for s in sets]
    # psa built without CGAL divides the sum of the first N_min points' distances by each file's full N
    spatial = [stats.spatial_statistics(s, n_used) for s in sets]
    from whitenoise_verify.numeric.pointsets.psa_config import rnorm

    plain_amd = np.mean([s.avgmindist * n_used / n for s, n in zip(spatial, sizes)]) * float(rnorm(n_used))
    assert abs(plain_amd - plain["A-MD"]) <= STAT_ABS
    assert (plain_amd == pytest.approx(ours["average_min_distance"])) == (len(set(sizes)) == 1)
    config = read_psa_config_text(psa_cases.CASES[name][2])
    nbins, _, dx = rdf_bins(n_used, config)
    rdf = np.mean([stats.rdf(s, nbins, dx) for s in sets], axis=0)
    theirs = _floats(psa["rdf"])
    assert len(theirs) == nbins
    assert [f"{float(x):g}" for x in stats.to_x(np.arange(nbins), dx)] == [row[0] for row in psa["rdf"]]
    assert np.allclose(rdf, theirs[:, 1], rtol=RDF_RELATIVE, atol=1e-30)


def read_psa_config_text(text: str | None) -> PsaConfig:
    if text is None:
        return PsaConfig()
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "psa.cfg"
        path.write_text(text)
        return read_psa_config(path)


def test_lattice_orientational_order_is_flagged_not_unique(tmp_path, capsys):
    from whitenoise_verify.numeric.pointsets.psa_statistics import as_psa_points, orientational_order

    assert not orientational_order(as_psa_points(psa_cases.point_sets("grid-225")[0])).unique
    assert orientational_order(as_psa_points(psa_cases.point_sets("white-225")[0])).unique
    code, out, _ = _run(capsys, "torus-rings", "--psa", "--stats", "--white-sets", "2", "--json",
                        *psa_cases.write_case("grid-225", tmp_path))
    assert "not unique" in json.loads(out)["statistics"]["orientational_order"]["note"]


def test_mixed_n_is_averaged_as_psa_does(tmp_path, capsys):
    paths = psa_cases.write_case("mixed-256-300-280", tmp_path)
    code, out, err = _run(capsys, "torus-rings", "--psa", "--json", *paths)
    assert code == 0 and "Analyzing only the first 256 points from each file" in err
    result = json.loads(out)
    assert result["N"] == 256 and result["K"] == 3 and "different N" in result["notes"][0]
    code, _, err = _run(capsys, "torus-rings", "--json", *paths)
    assert code == 2 and "one N" in err  # without --psa the exact rings need one N


# ---- psa's config file ----

@pytest.mark.parametrize("text,expected", [
    ("frange 5\nfbinsize 1\n", dict(frange=5.0, fbinsize=1.0)),
    ("frange   20   # comment\n# fbinsize 9\n", dict(frange=20.0)),
    ("frange 0.5\nrrange -3\nfbinsize 0\nrbinsize 0.01\n", dict(frange=1.0, rrange=1.0, fbinsize=f32(0.1),
                                                                  rbinsize=f32(0.1))),
    ("frange\n", dict(frange=1.0)),  # no value: atof("") = 0, then the bound
    ("frange 7abc\nfbinsize .25e1x\n", dict(frange=7.0, fbinsize=2.5)),
    ("frange 5\r\nfrange 6\r\n", dict(frange=6.0)),  # CRLF; the last line wins
    ("Frange 5\nunknown 3\n\n", {}),  # keys are case-sensitive; unknown ones ignored
    ("fbinsize 0.3\n", dict(fbinsize=f32(0.3))),  # stored as a float
    ("fymin -1\nfymax 2\n", dict(fymin=-1.0, fymax=2.0)),
])
def test_config_is_read_as_psa_reads_it(tmp_path, text, expected):
    path = tmp_path / "psa.cfg"
    path.write_bytes(text.encode())
    got = read_psa_config(path)
    want = {**PsaConfig().as_json(), **{k: float(v) for k, v in expected.items()}}
    assert got.as_json() == want


@pytest.mark.parametrize("text,match", [("frange nan\n", "not a finite"), ("rrange 1e40\n", "not a finite"),
                                        ("fymin 5\nfymax 1\n", "fymin < fymax")])
def test_config_errors(tmp_path, text, match):
    path = tmp_path / "psa.cfg"
    path.write_text(text)
    with pytest.raises(InvalidArgument, match=match):
        read_psa_config(path)
    with pytest.raises(InvalidArgument, match="cannot be read"):
        read_psa_config(tmp_path / "missing.cfg")
    with pytest.raises(InvalidArgument, match="directory"):
        read_psa_config(tmp_path)


def test_atof_is_c_atof():
    assert [atof(t) for t in ("3", "-2.5", "1e3", "1e", "+.5", "abc", "", "12abc", "0x10", "INF")] == \
        [3.0, -2.5, 1000.0, 1.0, 0.5, 0.0, 0.0, 12.0, 16.0, math.inf]


def test_config_changes_the_layout():
    config = PsaConfig(frange=5.0, fbinsize=1.0)
    layout = psa_layout(400, config)
    ftsize, nbins, dx = emulated_layout(np.array([400]), 5.0, 1.0)
    assert (layout.grid_high + 1, layout.count, layout.single_width) == (ftsize[0], nbins[0], float(dx[0]))
    with pytest.raises(InvalidArgument, match="0 rings"):
        psa_layout(1, PsaConfig(fbinsize=f32(0.1)))


# ---- the command's outputs with --stats ----

def test_stats_json_has_each_statistic_with_its_white_reference(tmp_path, capsys):
    from whitenoise_verify.numeric.pointsets.psa_config import rnorm
    from whitenoise_verify.numeric.pointsets.psa_reference import nearest_neighbour_mean

    code, out, _ = _run(capsys, "torus-rings", "--psa", "--stats", "--white-sets", "3", "--json",
                        *psa_cases.write_case("white-225", tmp_path))
    result = json.loads(out)
    assert set(result["statistics"]) == set(STAT_LABELS.values())
    for entry in result["statistics"].values():
        assert entry["value"] is not None and entry["white"]["kind"] in ("exact", "simulated")
    amd = result["statistics"]["average_min_distance"]["white"]
    assert amd["kind"] == "exact" and amd["mean"] == pytest.approx(nearest_neighbour_mean(225) * float(rnorm(225)))
    assert result["statistics"]["global_min_distance"]["white"]["replicas"] == 3
    rdf = result["rdf"]
    assert len(rdf) == result["rdf_layout"]["bins"] == 28
    assert all(set(b) >= {"r", "value", "white_mean", "white_sd"} for b in rdf)
    inside = [b for b in rdf if b["r_high"] <= 0.5]
    assert inside and all(b["white_mean"] == pytest.approx(1.0, abs=1e-12) for b in inside)
    assert rdf[-1]["r_high"] > 0.5 and rdf[-1]["white_mean"] < 1  # the torus clips the last annuli


def test_stats_text_is_psas_table(tmp_path, capsys):
    code, out, _ = _run(capsys, "torus-rings", "--psa", "--stats", "--white-sets", "2",
                        *psa_cases.write_case("white-225", tmp_path))
    recorded = psa_cases.recorded("white-225")["stdout_cgal"]
    lines = out.splitlines()
    at = lines.index(recorded[0])  # psa's header, verbatim
    assert lines[at + 1] == recorded[1]  # and its row, digit for digit
    assert lines[at + 2].startswith("white (mean)")


def test_stats_csv_has_three_tables(tmp_path, capsys):
    import csv
    import io

    code, out, _ = _run(capsys, "torus-rings", "--psa", "--stats", "--white-sets", "2", "--csv",
                        *psa_cases.write_case("white-121", tmp_path))
    rings, rest = out.split("\n# statistics\n")
    statistics, rdf = rest.split("\n# rdf\n")
    assert len(list(csv.DictReader(io.StringIO(rings)))) == 27
    assert [row["statistic"] for row in csv.DictReader(io.StringIO(statistics))] == list(STAT_LABELS.values())
    assert len(list(csv.DictReader(io.StringIO(rdf)))) == int(0.125 * 121)


def test_log_plot_has_a_log_axis_and_gaps(tmp_path, capsys):
    from whitenoise_verify.numeric.plots.rings import torus_rings_figure
    from whitenoise_verify.numeric.pointsets.torus import SINGLE_ROUNDING, measure_layout

    grid = np.stack(psa_cases.point_sets("grid-225")).astype(np.float32).astype(float)
    layout = psa_layout(225)
    rows, _ = measure_layout("complex", grid, layout, SINGLE_ROUNDING)  # read into floats, as psa reads them
    figure = torus_rings_figure(rows, np.full((2, layout.count), np.nan), 225, 1, "complex", layout, log=True)
    top, bottom = figure.axes[:2]
    assert top.get_yscale() == "log" and any("round-off" in t.get_text() for t in bottom.texts)
    code, _, _ = _run(capsys, "torus-rings", "--psa", "--plot", str(tmp_path / "rings"), "--log", "--band-sets", "10",
                      *psa_cases.write_case("grid-225", tmp_path / "points"))
    assert code == 0 and (tmp_path / "rings.png").exists() and (tmp_path / "rings.pdf").exists()


BAD = [
    ("torus-rings {f} --psa-config {d}/psa.cfg", "needs --psa"),
    ("torus-rings {f} --white-sets 5", "add --stats"),
    ("torus-rings {f} --log", "add --plot"),
    ("torus-rings {f} --psa --psa-config {d}/missing.cfg", "cannot be read"),
    ("torus-rings {f} --psa --psa-config {d}/bad.cfg", "not a finite number"),
    ("torus-rings {f} --psa --psa-config {d}/tiny.cfg", "0 rings"),
    ("torus-rings {f} --psa --stats --white-sets 1", "white-sets=1 must be an integer >= 2"),
    ("torus-rings {f} --psa --psa-raw {d}/file.txt", "--psa-raw"),
    ("torus-rings {f} --psa-raw {d}/raw", "needs --psa"),
    ("sphere-rings {d}/sphere.txt --log", "add --plot"),
]


@pytest.mark.parametrize("argv,fragment", BAD, ids=[b[0] for b in BAD])
def test_bad_psa_options_are_one_line(tmp_path, capsys, argv, fragment):
    paths = psa_cases.write_case("white-121", tmp_path / "points")
    (tmp_path / "psa.cfg").write_text("frange 5\n")
    (tmp_path / "bad.cfg").write_text("frange 10\nfbinsize nan\n")
    (tmp_path / "tiny.cfg").write_text("frange 1\nfbinsize 0.1\n")
    (tmp_path / "file.txt").write_text("a file, not a directory\n")
    (tmp_path / "sphere.txt").write_text("0 0 1\n1 0 0\n0 1 0\n")
    before = sorted(tmp_path.rglob("*"))
    words = [w for word in argv.split() for w in (paths if word == "{f}" else [word.replace("{d}", str(tmp_path))])]
    code, out, err = _run(capsys, *words)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert sorted(tmp_path.rglob("*")) == before


@pytest.mark.parametrize("rings", ["3", "40"])
def test_a_regular_grid_read_in_double_has_no_anisotropy_where_it_has_no_power(tmp_path, capsys, rings):
    """32 x 32 grid: off the lattice P is round-off (about 1e-31); the issue saw 8.0 dB and -3.2 dB there."""
    side = 32
    cells = np.stack(np.meshgrid(np.arange(side), np.arange(side), indexing="ij"), axis=-1).reshape(-1, 2)
    path = tmp_path / "grid.txt"
    path.write_text("".join(f"{x:.17g} {y:.17g}\n" for x, y in (cells + 0.5) / side))
    code, out, _ = _run(capsys, "torus-rings", "--rings", rings, "--json", str(path))
    result = json.loads(out)
    lattice = [math.hypot(a, b) for a in range(-64, 65, 32) for b in range(-64, 65, 32) if (a, b) != (0, 0)]
    for ring in result["rings"]:
        holds_lattice = any(ring["r_low"] <= k < ring["r_high"] for k in lattice)  # P = N there, 0 elsewhere
        assert ring["no_power"] == (not holds_lattice)
        if ring["no_power"]:
            assert ring["anisotropy_db"] is None and ring["radial_mean"] < ring["round_off"] < 1e-15
        else:
            assert ring["radial_mean"] > 1 and ring["anisotropy_db"] is not None


@pytest.mark.parametrize("n", [1, 2, 3])
def test_stats_of_tiny_sets_are_null_not_nan(tmp_path, capsys, n):
    """N = 1 has no pair, N = 2 no triangle: those statistics are null (strict JSON), never NaN."""
    paths = []
    for i in range(2):
        path = tmp_path / f"set-{i}.txt"
        path.write_text(f"{n}\n" + "".join(f"{0.1 + 0.3 * j + 0.01 * i} {0.2 + 0.25 * j}\n" for j in range(n)))
        paths.append(str(path))
    code, out, err = _run(capsys, "torus-rings", "--psa", "--stats", "--white-sets", "2", "--json", *paths)
    assert code == 0

    def refuse(constant):
        raise ValueError(constant)

    result = json.loads(out, parse_constant=refuse)
    assert (result["statistics"]["global_min_distance"]["value"] is None) == (n < 2)
    assert (result["statistics"]["orientational_order"]["value"] is None) == (n < 3)


def test_stats_without_scipy_is_exit_3(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "scipy", None)  # as if scipy were not installed
    paths = psa_cases.write_case("white-121", tmp_path)
    code, out, err = _run(capsys, "torus-rings", "--psa", "--stats", *paths)
    assert code == 3 and "whitenoise-verify[psa]" in err and len(err.strip().splitlines()) == 1
    code, out, _ = _run(capsys, "torus-rings", "--psa", "--json", *paths)  # the rings need no scipy
    assert code == 0 and json.loads(out)["N"] == 121

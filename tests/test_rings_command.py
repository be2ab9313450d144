"""torus-rings / sphere-rings: psa's rings against an independent direct sum, the outputs, and bad input.

The direct sum below shares no code with the command: F(k) = sum_j exp(-2 pi i k . x_j)
as a matrix product over psa's grid kx, ky in [-ftsize, ftsize - 1], rings binned the
way psa bins them (floating point |k| / dx), mean and unbiased variance by numpy.
"""

import json
import math
import subprocess
import sys
import warnings

import numpy as np
import pytest

from whitenoise_verify.numeric.pointsets.pointfiles import format_points
from whitenoise_verify.numeric.pointsets.rings import psa_layout, width_layout
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.commands.cli import main


def psa_direct(point_sets: np.ndarray) -> dict:
    """psa's default ring analysis by a direct sum: per ring (vectors, radial mean, anisotropy dB).

    The coordinates are first read into floats, as psa reads them (and ``--psa`` does).
    """
    point_sets = point_sets.astype(np.float32).astype(np.float64)
    sets, n, _ = point_sets.shape
    ftsize = int(5 * math.sqrt(n))
    nbins = int(0.5 * ftsize)
    dx = ftsize / nbins
    k = np.arange(-ftsize, ftsize)
    power = np.zeros((2 * ftsize, 2 * ftsize))
    for x in point_sets:
        ex, ey = np.exp(-2j * np.pi * np.outer(k, x[:, 0])), np.exp(-2j * np.pi * np.outer(k, x[:, 1]))
        power += np.abs(ex @ ey.T) ** 2 / n
    power /= sets
    radius = np.hypot(*np.meshgrid(k, k, indexing="ij"))
    rings = {}
    for i in range(nbins):
        values = power[(i * dx <= radius) & (radius < (i + 1) * dx)]
        mean = values.mean()
        rings[i] = (values.size, mean, 10 * math.log10(values.var(ddof=1) / mean**2))
    return {"ftsize": ftsize, "dx": dx, "rings": rings}


def white_reference(ring_size: int, has_dc: bool, n: int, runs_k: int) -> tuple[float, float]:
    """Complex basis, typed independently: P(k) = P(-k), Var P = 1 - 1/N at k != 0, P(0) = N exactly.

    Nonzero ring of n values in n/2 identical pairs: E s^2 = (Var/K)(n - 2)/(n - 1); with k = 0
    in it as well: E s^2 = (Var/K)(1 - 2/n) + (N - 1)^2 / n and E mean = (N + n - 1)/n.
    """
    var = (1 - 1 / n) / runs_k
    if not has_dc:
        return 1.0, 10 * math.log10(var * (ring_size - 2) / (ring_size - 1))
    mean = (n + ring_size - 1) / ring_size
    return mean, 10 * math.log10((var * (1 - 2 / ring_size) + (n - 1) ** 2 / ring_size) / mean**2)


def _write_sets(directory, sets, header=True) -> list[str]:
    paths = []
    for i, points in enumerate(sets):
        path = directory / f"set-{i}.txt"
        path.write_text((f"{len(points)}\n" if header else "") + format_points(points))
        paths.append(str(path))
    return paths


def _run(capsys, *argv) -> tuple[int, str, str]:
    """main(argv): exit code, stdout, stderr; any warning raised on the way is an error of the command."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("n,width", [(256, 2.0), (500, 111 / 55)])
def test_psa_rings_match_a_direct_sum(tmp_path, capsys, n, width):
    sets = stream(0, 10, 3, n, 0).random((3, n, 2))
    code, out, _ = _run(capsys, "torus-rings", "--psa", "--json", *_write_sets(tmp_path, sets))
    assert code == 0
    result = json.loads(out)
    direct = psa_direct(sets)
    assert result["layout"]["width"] == pytest.approx(width, rel=1e-15) == direct["dx"]
    assert len(result["rings"]) == len(direct["rings"]) == direct["ftsize"] // 2
    assert {f["format"] for f in result["files"]} == {"psa"} and result["N"] == n and result["K"] == 3
    for i, ring in enumerate(result["rings"]):
        size, mean, aniso = direct["rings"][i]
        assert ring["vectors"] == size
        assert ring["r_low"] == pytest.approx(i * direct["dx"])
        assert ring["r_high"] == pytest.approx((i + 1) * direct["dx"])
        assert ring["radial_mean"] == pytest.approx(mean, rel=1e-9)
        assert ring["anisotropy_db"] == pytest.approx(aniso, abs=1e-8)
        white_mean, white_db = white_reference(size, i == 0, n, 3)
        assert ring["white_radial_mean"] == pytest.approx(white_mean, rel=1e-12)
        assert ring["white_anisotropy_db"] == pytest.approx(white_db, abs=1e-10)
        nonzero = size - (i == 0)  # Var of the ring mean: each value is perfectly correlated with its -k twin
        assert ring["white_radial_mean_sd"] == pytest.approx(math.sqrt(2 * nonzero * (1 - 1 / n) / 3) / size, rel=1e-12)
        assert ring["psa_low"] == pytest.approx(ring["r_low"] * 2 / math.sqrt(n))
    assert result["rings"][0]["radial_mean"] > 0.5 * n / result["rings"][0]["vectors"]  # ring 0 holds P(0) = N


@pytest.mark.parametrize("n", [1, 2, 3, 16, 256, 500, 1000, 1024, 4096, 10000])
def test_psa_ring_sizes_are_psas(n):
    """Vector counts per ring against psa's single-precision binning (every N to 10^5: ``test_psa``)."""
    layout = psa_layout(n)
    ftsize = int(np.float32(10) / (np.float32(2) / np.sqrt(np.float32(n))))
    k = np.arange(-ftsize, ftsize)
    kx, ky = np.meshgrid(k, k, indexing="ij")
    radius = np.sqrt((kx**2 + ky**2).astype(np.float32))
    dx = np.float32(ftsize) / np.float32(int(np.float32(ftsize) * np.float32(0.5)))
    index = (radius / dx).astype(np.int64)
    expected = np.bincount(index[index < layout.count], minlength=layout.count).tolist()
    kx, ky = np.meshgrid(np.arange(-ftsize, ftsize + 1), np.arange(-ftsize, ftsize + 1), indexing="ij")
    index = layout.ring_of(kx, ky)
    assert np.bincount(index[index >= 0], minlength=layout.count).tolist() == expected


def test_ring_index_is_exact_at_the_edges():
    from fractions import Fraction

    layout = width_layout("3/7", 40)
    k2 = np.arange(0, 400)
    expected = []
    for v in k2:  # largest i with 1 + i w <= sqrt(v), by exact rational arithmetic
        i = -1
        while (1 + (i + 1) * Fraction(3, 7)) ** 2 <= v:
            i += 1
        expected.append(i if v > 0 and i < layout.count else -1)
    assert layout.ring_index(k2).tolist() == expected


def test_dc_ring_expectation_by_monte_carlo():
    """Seeded check of ring 0's E s^2 (it holds P(0) = N) at N = 16, K = 2, with a negative control.

    20000 repetitions, the 9 values of psa's ring 0 (|k| < 2) by a direct sum; z = (mean -
    exact) / SE must lie within 4 (one check, no family); the control drops the spread of
    the means (what counting only covariances would give) and must be rejected.
    """
    from whitenoise_verify.numeric.pointsets.torus import white_ring

    n, runs_k, reps = 16, 2, 20000
    kx, ky = np.meshgrid(np.arange(-1, 2), np.arange(-1, 2), indexing="ij")
    members = np.stack([kx.ravel(), ky.ravel()], 1)
    x = stream(1, 10, 3, n, 1).random((reps, runs_k, n, 2))
    phase = np.einsum("vd,rknd->rknv", members, x)
    power = (np.abs(np.exp(-2j * np.pi * phase).sum(axis=2)) ** 2 / n).mean(axis=1)  # (reps, 9)
    s2 = power.var(axis=1, ddof=1)
    se = s2.std(ddof=1) / math.sqrt(reps)
    _, _, exact = white_ring("complex", members, n, runs_k)
    assert abs(s2.mean() - exact) / se < 4
    control = exact - (n - 1) ** 2 / len(members)
    assert abs(s2.mean() - control) / se > 10


def test_json_csv_and_text_outputs(tmp_path, capsys):
    files = _write_sets(tmp_path, stream(0, 10, 3, 64, 2).random((2, 64, 2)), header=False)
    code, out, _ = _run(capsys, "rings", *files, "--ring-width", "2.5", "--rings", "4", "--basis", "cos-cos", "--json")
    result = json.loads(out)
    assert code == 0 and result["basis"] == "cos-cos" and result["layout"]["width_exact"] == "5/2"
    assert [r["r_low"] for r in result["rings"]] == [1.0, 3.5, 6.0, 8.5]
    fields = {"r_low", "r_high", "vectors", "radial_mean", "anisotropy_db", "white_radial_mean", "white_anisotropy_db"}
    assert fields <= set(result["rings"][0])
    code, out, _ = _run(capsys, "torus-rings", *files, "--rings", "3", "--csv")
    lines = out.strip().splitlines()
    assert code == 0 and len(lines) == 4 and lines[0].startswith("r_low,r_high,psa_low,psa_high,vectors,radial_mean")
    code, out, _ = _run(capsys, "torus-rings", *files, "--rings", "3")
    assert code == 0 and "1 <= |k| < 2" in out and "3 <= |k| < 4" in out and "4 <= |k|" not in out


def test_plot_writes_both_pictures(tmp_path, capsys):
    files = _write_sets(tmp_path, stream(0, 10, 3, 64, 3).random((2, 64, 2)))
    code, _, err = _run(capsys, "torus-rings", *files, "--psa", "--plot", str(tmp_path / "rings"), "--band-sets", "10")
    assert code == 0
    names = sorted(p.name for p in tmp_path.glob("rings*"))
    assert names == ["rings-periodogram.pdf", "rings-periodogram.png", "rings.pdf", "rings.png"]
    assert all((tmp_path / name).stat().st_size > 1000 for name in names)
    assert not list(tmp_path.glob(".*"))  # no temporary left


def test_plot_with_empty_rings_warns_nothing(tmp_path, capsys):
    files = _write_sets(tmp_path, stream(0, 10, 3, 64, 7).random((1, 64, 2)))
    code, _, err = _run(capsys, "torus-rings", *files, "--ring-width", "0.1", "--rings", "3", "--plot",
                        str(tmp_path / "w"), "--band-sets", "10")
    assert code == 0 and "Warning" not in err and (tmp_path / "w.png").exists()


def test_n_equal_one_prints_no_infinite_decibels(tmp_path, capsys):
    files = _write_sets(tmp_path, stream(0, 10, 3, 1, 4).random((3, 1, 2)))
    code, out, err = _run(capsys, "torus-rings", *files, "--rings", "2")
    assert code == 0 and "inf" not in out and "none" in out and "P = 1 at every k" in out
    assert err == ""
    code, out, _ = _run(capsys, "torus-rings", *files, "--rings", "2", "--json")
    assert all(r["anisotropy_db"] is None and r["white_anisotropy_db"] is None for r in json.loads(out)["rings"])


def test_no_traceback_from_a_binary_file_in_a_real_process(tmp_path):
    (tmp_path / "b.txt").write_bytes(b"\x00\x01\x02binary")
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", "torus-rings", str(tmp_path / "b.txt")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "b.txt: a binary file" in done.stderr


def _bad_setup(tmp_path):
    files = _write_sets(tmp_path, stream(0, 10, 3, 8, 5).random((2, 8, 2)), header=False)
    (tmp_path / "short.txt").write_text("0.1 0.1\n")
    (tmp_path / "off.xyz").write_text("0 0 2\n0 1 0\n")
    (tmp_path / "a-file").write_text("")
    (tmp_path / "cut16.txt").write_bytes("0.5 0.5\n".encode("utf-16")[:-1])  # UTF-16 cut mid-character
    return files


BAD = [  # (argv with {f} = two good files, {d} = tmp dir), exit code, message fragment, path that must not exist
    ("torus-rings --generate {d}/g --K 1e9", 2, "--generate of K=1000000000 sets of N=256 points needs about", "g"),
    ("torus-rings --generate {d}/g --N 100000000 --K 2", 2, "needs about", "g"),
    ("sphere-rings --generate {d}/g --K 1e9", 2, "--generate of K=1000000000", "g"),
    ("torus-rings --generate {d}/g {f}", 2, "writes point sets and reads none; drop the files", "g"),
    ("sphere-rings --generate {d}/g {f}", 2, "drop the files", "g"),
    ("torus-rings --generate {d}/a-file/g", 2, "--generate '", "a-file/g"),
    ("torus-rings --generate {d}/g --K 1.5", 2, "K='1.5' is not an integer", "g"),
    ("torus-rings --generate {d}/g --N 0", 2, "N=0 must be an integer >= 1", "g"),
    ("torus-rings", 2, "torus-rings needs point files, or --generate DIR", None),
    ("sphere-rings", 2, "sphere-rings needs point files", None),
    ("torus-rings {f} --rings 100000", 2, "need a 200003 x 200003 grid of wavevectors", None),
    ("torus-rings {f} --rings 0", 2, "rings=0 must be an integer >= 1", None),
    ("torus-rings {f} --ring-width 0", 2, "ring width '0' must be a number > 0", None),
    ("torus-rings {f} --ring-width -2", 2, "must be a number > 0", None),
    ("torus-rings {f} --ring-width wide", 2, "ring width 'wide' is not a number", None),
    ("torus-rings {f} --ring-width 1/3000", 2, "denominator <= 1000", None),
    ("torus-rings {f} --ring-width 5000 --rings 2", 2, "grid of wavevectors", None),
    ("torus-rings {f} --psa --rings 3", 2, "--psa sets psa's rings; it cannot be combined", None),
    ("torus-rings {f} --psa --ring-width 2", 2, "cannot be combined with --ring-width", None),
    ("torus-rings {f} {d}/short.txt", 2, "short.txt holds 1 point but", None),
    ("torus-rings {d}/missing.txt", 2, "missing.txt: cannot be read", None),
    ("torus-rings {d}/a-file", 2, "a-file: no points in the file", None),
    ("torus-rings {d}/cut16.txt", 2, "cut16.txt: starts with a UTF-16 byte-order mark but is not UTF-16", None),
    ("torus-rings {f} --json --csv", 2, "not allowed with argument", None),
    ("torus-rings {f} --plot {d}/a-file/out", 2, "--plot '", None),  # a missing directory is made; a file is not one
    ("torus-rings {f} --basis cos-sin", 2, "invalid choice", None),
    ("torus-rings {f} --band-sets 5 --plot {d}/p", 2, "band-sets=5 must be an integer >= 10", "p.png"),
    ("sphere-rings {d}/off.xyz", 2, "off.xyz:1: point (0.0, 0.0, 2.0) has |x| = 2.0, off the unit sphere", None),
    ("sphere-rings {d}/off.xyz --lmax 0", 2, "lmax=0 must be an integer >= 1", None),
    ("sphere-rings {d}/off.xyz --lmax 65", 2, "lmax=65 must be an integer >= 1 and <= 64", None),
    ("sphere-rings {f}", 2, "is not a point 'x y z'", None),
    ("torus-rings {d}/big.npy --psa", 2, "psa's rings reach |k| = ftsize = 2738 at N = 300000", None),
    ("torus-rings {f} --N 64", 2, "--N describes generated sets and need --generate DIR", None),
    ("sphere-rings {f} --K 2 --seed 1", 2, "--K, --seed describe generated sets", None),
]


@pytest.mark.parametrize("argv,code,fragment,absent", BAD, ids=[b[0] for b in BAD])
def test_bad_input_is_one_line_and_leaves_nothing(tmp_path, capsys, argv, code, fragment, absent):
    files = _bad_setup(tmp_path)
    if "big.npy" in argv:
        np.save(tmp_path / "big.npy", np.full((300000, 2), 0.5))
    before = set(tmp_path.rglob("*"))
    words = [w for word in argv.split() for w in (files if word == "{f}" else [word.replace("{d}", str(tmp_path))])]
    returned, _, err = _run(capsys, *words)
    assert returned == code
    assert fragment in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert set(tmp_path.rglob("*")) == before
    if absent:
        assert not (tmp_path / absent).exists()


def test_good_inputs_mirror(tmp_path, capsys):
    """The mirror table: what the bad cases border on is accepted."""
    files = _bad_setup(tmp_path)
    assert _run(capsys, "torus-rings", *files, "--ring-width", "3/2", "--rings", "2")[0] == 0
    assert _run(capsys, "torus-rings", "--generate", str(tmp_path / "g"), "--K", "2e0", "--N", "8")[0] == 0
    assert len(list((tmp_path / "g").glob("points-*.txt"))) == 2
    assert _run(capsys, "sphere-rings", str(tmp_path / "off.xyz"), "--normalize", "--lmax", "2")[0] == 0


def test_every_format_gives_the_same_rings(tmp_path, capsys):
    """The same two sets as psa files, plain, CSV with and without header, CRLF and .npy: identical rings."""
    sets = stream(0, 10, 3, 100, 6).random((2, 100, 2))
    writers = {
        "psa": lambda p, x: p.write_text(f"{len(x)}\n" + format_points(x)),
        "plain": lambda p, x: p.write_text(format_points(x)),
        "csv": lambda p, x: p.write_text(format_points(x).replace(" ", ",")),
        "header": lambda p, x: p.write_text("x,y\n" + format_points(x).replace(" ", ", ")),
        "crlf": lambda p, x: p.write_bytes(format_points(x).replace("\n", "\r\n").encode()),
        "npy": lambda p, x: np.save(p, x),
    }
    results = {}
    for name, write in writers.items():
        paths = [tmp_path / f"{name}-{i}{'.npy' if name == 'npy' else '.txt'}" for i in range(2)]
        for path, points in zip(paths, sets):
            write(path, points)
        code, out, _ = _run(capsys, "torus-rings", "--psa", "--json", *map(str, paths))
        assert code == 0
        results[name] = json.loads(out)["rings"]
    assert all(rings == results["psa"] for rings in results.values())

"""The surface-rings command: bad meshes and points are one-line errors; generated white noise sits on the reference."""

import json

import numpy as np
import pytest
import trimesh

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.surfaces.mesh import check_mesh
from whitenoise_verify.commands.cli import main

TRIANGLE = "0 0 0\n1 0 0\n0 1 0\n"
BAD_MESHES = [  # (file name, contents, words the one-line error must contain)
    ("nofaces.off", "OFF\n3 0 0\n" + TRIANGLE, "no faces"),
    ("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
    ("range.off", "OFF\n3 1 0\n" + TRIANGLE + "3 0 1 5\n", "out of range"),
    ("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "out of range"),
    ("degenerate.off", "OFF\n4 2 0\n" + TRIANGLE + "2 0 0\n3 0 1 2\n3 0 1 3\n", "degenerate triangle"),
    ("repeated.off", "OFF\n3 2 0\n" + TRIANGLE + "3 0 1 2\n3 0 1 1\n", "degenerate triangle"),
    ("nonmanifold.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n",
     "non-manifold"),
    ("two.off", "OFF\n6 2 0\n" + TRIANGLE + "5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n", "2 connected components"),
    ("loose.off", "OFF\n4 1 0\n" + TRIANGLE + "3 3 3\n3 0 1 2\n", "in no triangle"),
    # quads and polygons are read (split into fans): tests/test_mesh_dialects.py
    ("mesh.xyz", TRIANGLE, "unknown extension"),
]


def one_line_error(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("whitenoise-verify: error: "), err
    for word in words:
        assert word in err, err
    return err


@pytest.mark.parametrize("name,text,words", BAD_MESHES, ids=[m[0] for m in BAD_MESHES])
def test_a_bad_mesh_is_a_one_line_error(tmp_path, capsys, name, text, words):
    path = tmp_path / name
    path.write_text(text)
    points = tmp_path / "p.txt"
    points.write_text("0.1 0.1 0\n")
    one_line_error(capsys, ["surface-rings", str(path), str(points)], words, name)


def test_check_mesh_accepts_a_good_mesh_and_names_the_face():
    m = trimesh.creation.icosphere(1)
    assert len(check_mesh(m.vertices, m.faces).faces) == 80
    faces = np.array(m.faces)
    faces[17] = [0, 0, 1]
    with pytest.raises(InvalidArgument, match="face 17"):
        check_mesh(m.vertices, faces)


@pytest.fixture(scope="module")
def sphere_dir(tmp_path_factory):
    directory = tmp_path_factory.mktemp("surface")
    trimesh.creation.icosphere(subdivisions=3).export(directory / "sphere.ply")
    return directory


def test_bad_point_files_are_one_line_errors(sphere_dir, tmp_path, capsys):
    mesh = str(sphere_dir / "sphere.ply")
    off = tmp_path / "off.txt"
    off.write_text("# a comment\n1 0 0\n\n0 0 3\n")
    one_line_error(capsys, ["surface-rings", mesh, str(off)], f"{off}:line 4", "from the mesh")
    garbled = tmp_path / "garbled.csv"
    garbled.write_text("1,0,0\n1,0\n")
    one_line_error(capsys, ["surface-rings", mesh, str(garbled)], f"{garbled}:2", "'x y z'")
    far = tmp_path / "far.npy"
    np.save(far, np.array([[1.0, 0, 0], [0, 0, 1], [0, 2, 0]]))
    one_line_error(capsys, ["surface-rings", mesh, str(far)], f"{far}:row 2")
    short = tmp_path / "short.txt"
    short.write_text("1 0 0\n")
    good = tmp_path / "good.txt"
    good.write_text("1 0 0\n0 1 0\n")
    one_line_error(capsys, ["surface-rings", mesh, str(short), str(good)], "different sizes")
    one_line_error(capsys, ["surface-rings", mesh], "--generate")
    one_line_error(capsys, ["surface-rings", mesh, str(good), "--modes", "0"], "modes=0")
    one_line_error(capsys, ["surface-rings", mesh, str(good), "--modes", "1000"], "modes=1000")
    one_line_error(capsys, ["surface-rings", mesh, str(good), "--band-width", "-1"], "band width")


def test_generated_white_noise_sits_on_the_reference(sphere_dir, tmp_path, capsys):
    mesh = str(sphere_dir / "sphere.ply")
    assert main(["surface-rings", mesh, "--modes", "24", "--generate", str(tmp_path / "sets"), "--N", "64",
                 "--K", "40", "--seed", "5"]) == 0
    files = sorted(str(p) for p in (tmp_path / "sets").iterdir())
    assert len(files) == 40
    capsys.readouterr()
    assert main(["surface-rings", mesh, *files, "--modes", "24", "--json", "--plot", str(tmp_path / "fig"),
                 "--envelope", "100"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["N"], report["K"], report["modes"]) == (64, 40, 24)
    assert [b["modes"] for b in report["bands"]] == [3, 5, 7, 9]
    for band in report["bands"]:
        assert band["white_radial_mean"] == 1.0
        assert abs(band["radial_mean"] - 1.0) < 4.5 * band["white_radial_mean_sd"]
        assert abs(band["radial_mean"] - 1.0) < 4.5 * band["radial_mean_se"]
        assert abs(band["anisotropy_db"] - band["white_anisotropy_db"]) < 4.5 * band["anisotropy_db_se"]
        low, high = band["white_anisotropy_db_5_95"]
        assert low < band["white_anisotropy_db"] < high and band["white_radial_mean_5_95"][0] < 1.0
    assert report["bands"][0]["kappa"] == pytest.approx([1.8] * 3, rel=1e-5)
    assert (tmp_path / "fig.png").stat().st_size > 0 and (tmp_path / "fig.pdf").stat().st_size > 0


def test_text_table_names_the_bands(sphere_dir, tmp_path, capsys):
    mesh = sphere_dir / "sphere.ply"
    points = tmp_path / "p.txt"
    points.write_text("1 0 0\n0 1 0\n0 0 1\n")
    assert main(["surface-rings", str(mesh), str(points), str(points), "--modes", "8",
                 "--plot", str(tmp_path / "bands.png")]) == 0
    assert sorted(p.name for p in tmp_path.glob("bands*")) == ["bands.pdf", "bands.png"]
    out = capsys.readouterr().out
    assert "642 vertices" in out and "radial mean" in out and "anisotropy dB" in out
    assert out.count("sqrt(lambda) <") == 2


def test_check_passes_on_a_mesh_and_fails_with_wrong_kappas(sphere_dir, capsys, monkeypatch):
    mesh = str(sphere_dir / "sphere.ply")
    assert main(["surface-rings", mesh, "--modes", "6", "--check", "8000", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["ok"] and len(report["checks"]) == 6 * 4 + 1 + 2 + 1  # two complete bands, 3 and 3 of 5 modes
    assert [c["rejected"] for c in report["checks"] if c["expect"] == "fails"] == [True] * len(
        [c for c in report["checks"] if c["expect"] == "fails"])
    from whitenoise_verify.numeric.surfaces import checks

    # a wrong operator's moments (the Gaussian kappa = 3 for every mode): the true Var P checks must now fail
    monkeypatch.setattr(checks, "kappas", lambda basis: np.full(len(basis.eigenvalues), 3.0))
    assert main(["surface-rings", mesh, "--modes", "6", "--check", "8000"]) == 1
    assert "REJECTED Var P" in capsys.readouterr().out


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".off", ".stl"])
def test_the_four_formats_read_the_same_mesh(tmp_path, suffix):
    from whitenoise_verify.numeric.surfaces.mesh import eigenbasis
    from whitenoise_verify.numeric.surfaces.meshfile import read_mesh

    made = trimesh.creation.icosphere(subdivisions=2)
    made.export(tmp_path / f"sphere{suffix}")
    mesh = read_mesh(str(tmp_path / f"sphere{suffix}"))  # STL stores corners: they must be merged back
    assert (len(mesh.vertices), len(mesh.faces)) == (162, 320)
    assert mesh.area == pytest.approx(made.area, rel=1e-6)
    np.testing.assert_allclose(eigenbasis(mesh, 8).eigenvalues, eigenbasis(check_mesh(made.vertices, made.faces), 8)
                               .eigenvalues, rtol=1e-6)


def test_binary_and_bom_point_files_read_as_the_rings_commands_read_them(sphere_dir, tmp_path, capsys):
    # One reader (numeric.pointfiles) for every command: a binary file is a one-line error, not a traceback.
    mesh = str(sphere_dir / "sphere.ply")
    binary = tmp_path / "binary.txt"
    binary.write_bytes(b"\x00\x01\x02 not points")
    one_line_error(capsys, ["surface-rings", mesh, str(binary)], f"{binary}: a binary file")


def test_check_and_envelope_show_a_progress_bar_that_ends_full(sphere_dir, tmp_path, capsys, progress_bars):
    bars = progress_bars
    mesh = str(sphere_dir / "sphere.ply")
    assert main(["surface-rings", mesh, "--modes", "6", "--check", "300", "--json"]) == 0
    check_bars = [b for b in bars if b.desc == "--check"]
    assert len(check_bars) == 1 and check_bars[0].n == check_bars[0].total > 300  # every N and the bands
    assert main(["surface-rings", mesh, "--generate", str(tmp_path / "sets"), "--N", "64", "--K", "3"]) == 0
    sets = sorted(str(p) for p in (tmp_path / "sets").iterdir())
    assert main(["surface-rings", mesh, *sets, "--modes", "6", "--envelope", "40"]) == 0
    (envelope,) = [b for b in bars if b.desc == "--envelope"]
    assert envelope.n == envelope.total == 40
    capsys.readouterr()

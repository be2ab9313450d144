"""Point files: every format read to the same array, every malformed file a one-line error naming file and line."""

import numpy as np
import pytest

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.pointsets.pointfiles import (format_points, read_plane_points, read_point_sets,
    read_sphere_points)

POINTS = np.array([[0.125, 0.5], [0.75, 0.0], [0.3333333333333333, 0.9999999999999999]])


def _text(points, sep=" "):
    return "".join(sep.join(repr(float(v)) for v in row) + "\n" for row in points)


FORMATS = {
    "plain": lambda p: _text(p).encode(),
    "psa": lambda p: (f"{len(p)}\n" + _text(p)).encode(),
    "csv": lambda p: _text(p, ",").encode(),
    "csv with header": lambda p: ("x,y\n" + _text(p, ", ")).encode(),
    "crlf": lambda p: _text(p).replace("\n", "\r\n").encode(),
    "utf-8 bom": lambda p: b"\xef\xbb\xbf" + (f"{len(p)}\n" + _text(p)).encode(),
    "utf-16": lambda p: _text(p).encode("utf-16"),
    "comments and blank lines": lambda p: ("# made by hand\n\n" + _text(p).replace("\n", "  # a point\n", 1)).encode(),
}
KIND = {"psa": "psa", "utf-8 bom": "psa", "csv": "csv", "csv with header": "csv with header"}


@pytest.mark.parametrize("name", sorted(FORMATS))
def test_every_text_format_reads_the_same_points(tmp_path, name):
    path = tmp_path / "p.txt"
    path.write_bytes(FORMATS[name](POINTS))
    read = read_plane_points(path)
    assert np.array_equal(read.points, POINTS)
    assert read.format == KIND.get(name, "plain")


def test_npy_arrays(tmp_path):
    np.save(tmp_path / "p.npy", POINTS)
    read = read_plane_points(tmp_path / "p.npy")
    assert read.format == "npy" and np.array_equal(read.points, POINTS)


def test_format_points_round_trips(tmp_path):
    points = np.random.default_rng(5).random((40, 2))
    (tmp_path / "p.txt").write_text(format_points(points))
    assert np.array_equal(read_plane_points(tmp_path / "p.txt").points, points)


BAD_PLANE = [
    ("empty", b"", "p.txt: no points in the file"),
    ("only comments", b"# nothing\n\n", "p.txt: no points in the file"),
    ("binary", bytes(range(256)) * 4, "p.txt: a binary file"),
    ("not utf-8", b"0.1 0.2\n\xff\xfe\xfa 0.3\n", "is not UTF-8"),
    ("nan", b"0.1 0.2\n0.3 nan\n", "p.txt:2: '0.3 nan' has a coordinate that is not a finite number"),
    ("inf", b"0.1 inf\n", "p.txt:1: '0.1 inf' has a coordinate"),
    ("three columns", b"0.1 0.2\n0.1 0.2 0.3\n",
     "p.txt:2: '0.1 0.2 0.3' is not a point 'x y' (2 numbers expected, found 3"),
    ("one column", b"0.1 0.2\n0.3\n", "p.txt:2: '0.3' is not a point 'x y'"),
    ("words", b"0.5 0.5\nzero one\n", "p.txt:2: 'zero one' is not a point"),
    ("psa count too large", b"3\n0.1 0.2\n0.3 0.4\n", "p.txt:1: the psa count line says 3 points, the file holds 2"),
    ("psa count too small", b"1\n0.1 0.2\n0.3 0.4\n", "says 1 point, the file holds 2"),
    ("utf-16 without bom", "0.1 0.2\n".encode("utf-16-le"), "UTF-16 text needs a byte-order mark"),
    ("psa count only", b"5\n", "says 5 points, the file holds 0"),
    ("header only", b"x,y\n", "only a header line"),
    ("outside", b"0.1 0.2\n1.5 0.2\n", "p.txt:2: point (1.5, 0.2) is outside [0, 1)^2; --wrap"),
    ("one is outside", b"1 0.5\n", "p.txt:1: point (1.0, 0.5) is outside"),
    ("negative", b"-0.25 0.5\n", "p.txt:1: point (-0.25, 0.5) is outside"),
]


@pytest.mark.parametrize("name,content,message", BAD_PLANE, ids=[c[0] for c in BAD_PLANE])
def test_malformed_plane_files(tmp_path, name, content, message):
    path = tmp_path / "p.txt"
    path.write_bytes(content)
    with pytest.raises(InvalidArgument) as error:
        read_plane_points(path)
    assert message in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("array,message", [
    (np.zeros((4, 3)), "shape (4, 3)"),
    (np.zeros(4), "shape (4,)"),
    (np.zeros((0, 2)), "shape (0, 2)"),
    (np.array([["a", "b"]]), "dtype <U1"),
    (np.array([[0.5, np.nan]]), "row 0 of the array has a coordinate that is not finite"),
    (np.array([[0.5, 0.5], [0.5, 2.0]]), "p.npy: row 1: point (0.5, 2.0) is outside"),
])
def test_malformed_npy(tmp_path, array, message):
    np.save(tmp_path / "p.npy", array)
    with pytest.raises(InvalidArgument, match=None) as error:
        read_plane_points(tmp_path / "p.npy")
    assert message in str(error.value)


def test_npy_that_is_not_an_array(tmp_path):
    (tmp_path / "p.npy").write_bytes(b"not numpy at all")
    with pytest.raises(InvalidArgument, match="p.npy: not a readable .npy array"):
        read_plane_points(tmp_path / "p.npy")


def test_wrap_takes_coordinates_modulo_one(tmp_path):
    (tmp_path / "p.txt").write_text("1.25 -0.25\n1 0.5\n-1e-300 0.5\n")
    assert read_plane_points(tmp_path / "p.txt", wrap=True).points.tolist() == [[0.25, 0.75], [0.0, 0.5], [0.0, 0.5]]


def test_sets_of_different_sizes_are_refused(tmp_path):
    (tmp_path / "a.txt").write_text(_text(POINTS))
    (tmp_path / "b.txt").write_text(_text(POINTS[:2]))
    with pytest.raises(InvalidArgument, match=r"b.txt holds 2 points but .*a.txt holds 3 points: the K averaged sets"):
        read_point_sets([tmp_path / "a.txt", tmp_path / "b.txt"], read_plane_points)
    files, stacked = read_point_sets([tmp_path / "a.txt"] * 2, read_plane_points)
    assert stacked.shape == (2, 3, 2) and len(files) == 2


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(InvalidArgument, match="nope.txt: cannot be read"):
        read_plane_points(tmp_path / "nope.txt")
    with pytest.raises(InvalidArgument, match="a directory, not a point file"):
        read_plane_points(tmp_path)


UNIT = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.0, 0.0, -1.0]])


@pytest.mark.parametrize("name,writer", [
    ("s.txt", lambda p, a: p.write_text(_text(a))),
    ("s.csv", lambda p, a: p.write_text("x,y,z\n" + _text(a, ","))),
    ("s.xyz", lambda p, a: p.write_text(f"{len(a)}\n" + _text(a))),
    ("s.npy", lambda p, a: np.save(p, a)),
], ids=["plain", "csv with header", "count line", "npy"])
def test_sphere_formats(tmp_path, name, writer):
    path = tmp_path / name
    writer(path, UNIT)
    assert np.array_equal(read_sphere_points(path).points, UNIT)


def test_sphere_points_off_the_sphere(tmp_path):
    (tmp_path / "s.txt").write_text("1 0 0\n0 0 1.00001\n")
    with pytest.raises(InvalidArgument, match=r"s.txt:2: point \(0.0, 0.0, 1.00001\) has \|x\| = 1.00001.*--normalize"):
        read_sphere_points(tmp_path / "s.txt")
    (tmp_path / "s.txt").write_text("1 0 0\n0 0 1.0000001\n")  # within 1e-6: accepted as it is
    assert read_sphere_points(tmp_path / "s.txt").points[1, 2] == 1.0000001
    (tmp_path / "s.txt").write_text("2 0 0\n0 3 4\n")
    assert np.allclose(read_sphere_points(tmp_path / "s.txt", normalize=True).points, [[1, 0, 0], [0, 0.6, 0.8]])
    (tmp_path / "s.txt").write_text("0 0 0\n")
    with pytest.raises(InvalidArgument, match="the zero vector has no direction"):
        read_sphere_points(tmp_path / "s.txt", normalize=True)
    (tmp_path / "s.txt").write_text("0.1 0.2\n")
    with pytest.raises(InvalidArgument, match=r"s.txt:1: '0.1 0.2' is not a point 'x y z'"):
        read_sphere_points(tmp_path / "s.txt")

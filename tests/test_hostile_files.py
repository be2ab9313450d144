"""Files that never end or are not files, numbers the readers do not expect, forged headers: each one line naming
the file (and line and column), refused before anything large is read or allocated; streamed text that crosses
chunk boundaries reads exactly as a file read whole."""

import io
import os
import socket
import zipfile

import numpy as np
import pytest

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.pointsets import pointfiles
from whitenoise_verify.numeric.pointsets.pointfiles import (read_plane_points, read_space_points,
    read_sphere_points)


def _refused(path, *words, reader=read_plane_points):
    with pytest.raises(InvalidArgument) as raised:
        reader(path)
    message = str(raised.value)
    assert "\n" not in message
    for word in words:
        assert word in message, message
    return message


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "points.txt"
    os.mkfifo(fifo)
    _refused(fifo, "a FIFO (named pipe), not a point file: only regular files are read")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_devices_are_refused_without_reading(tmp_path, device):
    link = tmp_path / "points.npy"
    link.symlink_to(device)
    _refused(link, "a character device, not a point file")
    _refused(device, "a character device", reader=read_sphere_points)


def test_a_socket_and_a_directory_are_refused(tmp_path):
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(tmp_path / "s.txt"))
    server.close()
    _refused(tmp_path / "s.txt", "a socket, not a point file")
    _refused(tmp_path, "a directory, not a point file")


def test_a_file_beyond_the_cap_is_refused_before_it_is_read(tmp_path):
    huge = tmp_path / "huge.txt"
    with open(huge, "wb") as handle:
        handle.truncate(pointfiles.MAX_FILE_BYTES + 1)  # sparse: nothing is written to the disk
    _refused(huge, "huge.txt: 1 GiB, more than a point file may hold (1 GiB)")


def _npy_header(shape, dtype="<f8") -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": dtype, "fortran_order": False, "shape": shape})
    return b"\x93NUMPY\x01\x00" + buffer.getvalue()[8:] if not buffer.getvalue().startswith(b"\x93NUMPY") \
        else buffer.getvalue()


def test_a_forged_npy_shape_is_refused_before_allocating(tmp_path):
    path = tmp_path / "p.npy"
    path.write_bytes(_npy_header((10**12, 2)) + bytes(128))
    _refused(path, "the .npy header declares shape (1000000000000, 2) of float64 (16000000000000 bytes)",
             "holds 128 bytes of data: truncated or forged")


def test_a_truncated_npy_is_refused(tmp_path):
    np.save(tmp_path / "p.npy", np.full((100, 2), 0.5))
    data = (tmp_path / "p.npy").read_bytes()
    (tmp_path / "p.npy").write_bytes(data[:-8])
    _refused(tmp_path / "p.npy", "holds 1592 bytes of data")


def test_an_object_npy_is_refused_without_unpickling(tmp_path):
    np.save(tmp_path / "p.npy", np.array([[object(), object()]], dtype=object), allow_pickle=True)
    _refused(tmp_path / "p.npy", "dtype object")


def test_an_npz_is_read_by_its_content_whatever_its_name(tmp_path):
    points = np.random.default_rng(0).random((50, 2))
    np.savez(tmp_path / "p.npz", points=points)
    (tmp_path / "p.npz").rename(tmp_path / "given-as.npy")
    read = read_plane_points(tmp_path / "given-as.npy")
    assert read.format == "npz" and np.array_equal(read.points, points)
    np.savez_compressed(tmp_path / "c.npz", points)
    assert np.array_equal(read_plane_points(tmp_path / "c.npz").points, points)


def test_an_npz_of_several_arrays_or_forged_sizes_is_refused(tmp_path):
    np.savez(tmp_path / "two.npz", a=np.zeros((2, 2)), b=np.zeros((2, 2)))
    _refused(tmp_path / "two.npz", "holding 2 member(s) (a.npy, b.npy)", "exactly one array")
    with zipfile.ZipFile(tmp_path / "forged.npz", "w") as archive:
        archive.writestr("points.npy", _npy_header((10**12, 2)) + bytes(64))
    _refused(tmp_path / "forged.npz", "(points.npy): the .npy header declares shape (1000000000000, 2)")
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04" + os.urandom(100))
    _refused(tmp_path / "junk.npz", "not a readable .npz archive")


NUMBERS = [  # (line 2 of the file, words of the refusal)
    ("0.5 0.²", "column 5, '0.²' is not a number (ASCII digits"),
    ("0.5 ０.５", "column 5, '０.５' is not a number"),
    ("0.5 1_000", "column 5, '1_000' is not a number"),
    ("0.5 0x10", "'0x10' is not a number"),
    ("0.5 " + "1" * 5000, "column 5, a number of 5000 characters; at most 40 are read"),
    ("0.5 nan", "has a coordinate that is not a finite number (column 5: 'nan')"),
    ("0.5 -Infinity", "not a finite number (column 5: '-Infinity')"),
    ("0.5 1e400", "column 5: 1e400 is beyond float64's range"),
    ("0.5 1.2.3", "'1.2.3' is not a number"),
    ("0.5 1e", "'1e' is not a number"),
    ("0.5 --1", "'--1' is not a number"),
    ("0.5\t0.5\t0.5", "(2 numbers expected, found 3 fields)"),
]


@pytest.mark.parametrize("line,words", NUMBERS, ids=[n[0][:20] for n in NUMBERS])
def test_one_strict_number_parser_names_file_line_and_column(tmp_path, line, words):
    path = tmp_path / "p.txt"
    path.write_text(f"0.1 0.2\n{line}\n0.3 0.4\n", encoding="utf-8")
    message = _refused(path, words)
    assert message.startswith(f"{path}:2: ")


def test_a_psa_count_in_superscripts_or_5000_digits_is_one_line(tmp_path):
    (tmp_path / "a.txt").write_text("²\n0.1 0.2\n", encoding="utf-8")
    _refused(tmp_path / "a.txt", "a.txt:1:", "is not a point 'x y'")
    (tmp_path / "b.txt").write_text("1" * 5000 + "\n0.1 0.2\n")
    _refused(tmp_path / "b.txt", "b.txt:1:", "(2 numbers expected, found 1 field)")


def test_a_line_without_end_is_bounded(tmp_path):
    (tmp_path / "p.txt").write_bytes(b"0.5 " * (pointfiles.MAX_LINE_BYTES // 2))
    _refused(tmp_path / "p.txt", "is longer than 1048576 bytes")


@pytest.fixture
def small_chunks(monkeypatch):
    monkeypatch.setattr(pointfiles, "CHUNK_BYTES", 64)  # every chunk boundary case within a few lines


def _lines(points, sep=" "):
    return [sep.join(f"{v:.17g}" for v in row) for row in points]


@pytest.mark.parametrize("layout", ["plain", "psa", "csv", "csv header", "crlf", "cr", "comments", "blank lines",
                                    "no final newline", "bom", "tabs"])
def test_streamed_text_reads_exactly_as_the_whole_file(tmp_path, small_chunks, layout):
    points = np.random.default_rng(3).random((200, 3)) * 2 - 1
    lines = _lines(points, "," if layout.startswith("csv") else "\t" if layout == "tabs" else " ")
    expected_lines = list(range(1, 201))
    if layout == "psa":
        lines, expected_lines = ["200"] + lines, list(range(2, 202))
    if layout == "csv header":
        lines, expected_lines = ["x,y,z"] + lines, list(range(2, 202))
    if layout == "comments":
        lines = [line + "  # point" if k % 7 == 0 else line for k, line in enumerate(lines)]
    if layout == "blank lines":
        lines = [x for k, line in enumerate(lines) for x in ([line, ""] if k % 5 == 0 else [line])]
        expected_lines = [k + 1 for k, line in enumerate(lines) if line]
    end = {"crlf": "\r\n", "cr": "\r"}.get(layout, "\n")
    text = end.join(lines) + ("" if layout == "no final newline" else end)
    data = ("\ufeff" + text if layout == "bom" else text).encode()
    (tmp_path / "p.txt").write_bytes(data)
    read = read_space_points(tmp_path / "p.txt")
    assert np.array_equal(read.points, points)
    assert [read.lines[k] for k in range(200)] == expected_lines


def test_an_error_deep_in_a_long_file_names_its_line(tmp_path, small_chunks):
    lines = _lines(np.random.default_rng(4).random((500, 2)))
    lines[437] = "0.25 0.2.5"
    (tmp_path / "p.txt").write_text("\n".join(lines) + "\n")
    _refused(tmp_path / "p.txt", "p.txt:438: '0.25 0.2.5' is not a point 'x y': column 6, '0.2.5' is not a number")


def test_a_point_outside_deep_in_a_long_file_names_its_line(tmp_path, small_chunks):
    lines = _lines(np.random.default_rng(5).random((500, 2)))
    lines[300] = "0.5 1.5"
    (tmp_path / "p.txt").write_text("# header\n\n" + "\n".join(lines) + "\n")
    _refused(tmp_path / "p.txt", "p.txt:303: point (0.5, 1.5) is outside [0, 1)^2")


def test_binary_bytes_after_the_first_chunk_are_a_binary_file(tmp_path, small_chunks):
    (tmp_path / "p.txt").write_bytes(b"0.1 0.2\n" * 40 + b"\x00\x01\x02\n")
    _refused(tmp_path / "p.txt", "a binary file")
    (tmp_path / "q.txt").write_bytes(b"0.1 0.2\n" * 40 + b"\xff\xfe 0.2\n")
    _refused(tmp_path / "q.txt", "byte 320 is not UTF-8")

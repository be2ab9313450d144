"""Point sets from the files people already have, read into arrays with one error style.

Detected per file, in this order:
- ``.npy``: a float array of shape (N, d), loaded without pickles;
- text (UTF-8, UTF-8 with BOM, or UTF-16 with BOM; LF, CRLF or CR line ends;
  blank lines and ``#`` comments ignored):
  - psa's format: a first line holding only the point count, then one point per line
    (the count must equal the number of points that follow);
  - CSV: fields separated by commas, optionally a header line of names first;
  - plain: fields separated by white space (``x y`` in the plane, ``x y z`` on the sphere).

Every problem is an ``InvalidArgument`` whose message is one line naming the file and,
where there is one, the line: empty files, binary files, a wrong number of
columns, NaN or infinite coordinates, a count that does not match, and points
outside the domain (the unit square [0, 1)^2, or the unit sphere within 1e-6)
unless the caller asked to wrap (plane) or normalize (sphere).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument

SPHERE_TOLERANCE = 1e-6
"""How far |x| may be from 1 before a point is 'off the sphere' (the issue's tolerance)."""

_NAMES = {2: "'x y'", 3: "'x y z'"}


@dataclass(frozen=True)
class PointFile:
    path: str
    format: str  # "psa", "csv", "csv with header", "plain" or "npy"
    points: np.ndarray  # shape (N, d)
    lines: tuple[int, ...] = ()  # each point's line in a text file (empty for .npy)


def _decode(path: str, raw: bytes) -> str:
    """The file's text; UTF-16 and UTF-8 byte-order marks are honoured, anything else must be UTF-8."""
    if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):
        try:
            return raw.decode("utf-16")
        except UnicodeDecodeError:
            raise InvalidArgument(f"{path}: starts with a UTF-16 byte-order mark but is not UTF-16 text") from None
    if b"\x00" in raw:
        raise InvalidArgument(f"{path}: a binary file (it contains NUL bytes; UTF-16 text needs a byte-order mark), "
                              f"not a text file of points")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise InvalidArgument(f"{path}: byte {error.start} is not UTF-8: a binary file, not a text file of points") \
            from None


def _content_lines(text: str) -> list[tuple[int, str]]:
    """(line number, text without comment) of the lines that carry something."""
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        body = line.split("#", 1)[0].strip()
        if body:
            out.append((number, body))
    return out


def _fields(body: str, csv: bool) -> list[str]:
    return [f.strip() for f in body.split(",")] if csv else body.split()


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _is_count_line(fields: list[str]) -> bool:
    return len(fields) == 1 and fields[0].isdigit()


def _parse_rows(path: str, lines: list[tuple[int, str]], columns: int, csv: bool) -> np.ndarray:
    rows = np.empty((len(lines), columns))
    for i, (number, body) in enumerate(lines):
        fields = _fields(body, csv)
        values = [_number(f) for f in fields]
        if len(fields) != columns or None in values:
            found = f"{len(fields)} field{'s' if len(fields) != 1 else ''}"
            raise InvalidArgument(f"{path}:{number}: {body!r} is not a point {_NAMES[columns]} "
                                  f"({columns} numbers expected, found {found})")
        if not all(math.isfinite(v) for v in values):
            raise InvalidArgument(f"{path}:{number}: {body!r} has a coordinate that is not a finite number")
        rows[i] = values
    return rows


def _read_text(path: str, raw: bytes, columns: int) -> tuple[str, np.ndarray, list[int]]:
    lines = _content_lines(_decode(path, raw))
    if not lines:
        raise InvalidArgument(f"{path}: no points in the file (it is empty or holds only comments)")
    csv = "," in lines[0][1] or (len(lines) > 1 and "," in lines[1][1])
    first = _fields(lines[0][1], csv)
    kind = "csv" if csv else "plain"
    if _is_count_line(first) and not csv:
        count, count_line, lines, kind = int(first[0]), lines[0][0], lines[1:], "psa"
        if count != len(lines):
            raise InvalidArgument(f"{path}:{count_line}: the psa count line says {count} point"
                                  f"{'s' if count != 1 else ''}, the file holds {len(lines)} point lines")
    elif csv and all(_number(f) is None for f in first):
        lines, kind = lines[1:], "csv with header"
    if not lines:
        raise InvalidArgument(f"{path}: no points in the file (only a {'count' if kind == 'psa' else 'header'} line)")
    return kind, _parse_rows(path, lines, columns, csv), [number for number, _ in lines]


def _read_npy(path: str, columns: int) -> tuple[str, np.ndarray, list[int]]:
    try:
        array = np.load(path, allow_pickle=False)
    except (ValueError, OSError, EOFError) as error:
        raise InvalidArgument(f"{path}: not a readable .npy array ({str(error).splitlines()[0]})") from None
    if array.ndim != 2 or array.shape[1] != columns or array.shape[0] == 0 or array.dtype.kind not in "iuf":
        raise InvalidArgument(f"{path}: a .npy array of shape {array.shape} and dtype {array.dtype}; "
                              f"points need a real array of shape (N, {columns}) with N >= 1")
    array = array.astype(np.float64)
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise InvalidArgument(f"{path}: row {int(np.argmax(bad))} of the array has a coordinate that is not finite")
    return "npy", array, list(range(array.shape[0]))


def _read(path: str | Path, columns: int) -> tuple[str, np.ndarray, list[int]]:
    path = str(path)
    if path.lower().endswith(".npy"):
        return _read_npy(path, columns)
    try:
        raw = Path(path).read_bytes()
    except IsADirectoryError:
        raise InvalidArgument(f"{path}: a directory, not a point file") from None
    except OSError as error:
        raise InvalidArgument(f"{path}: cannot be read ({error.strerror or error})") from None
    return _read_text(path, raw, columns)


def _where(path: str, kind: str, lines: list[int], row: int) -> str:
    return f"{path}: row {row}" if kind == "npy" else f"{path}:{lines[row]}"


def read_plane_points(path: str | Path, wrap: bool = False) -> PointFile:
    """A point set of the unit torus [0, 1)^2; ``wrap`` takes coordinates modulo 1 instead of refusing them."""
    kind, points, lines = _read(path, 2)
    if wrap:
        points = np.mod(points, 1.0)
        points[points >= 1.0] = 0.0  # mod of a tiny negative number rounds to 1.0
    outside = ~((points >= 0.0) & (points < 1.0)).all(axis=1)
    if outside.any():
        row = int(np.argmax(outside))
        x, y = points[row]
        raise InvalidArgument(f"{_where(str(path), kind, lines, row)}: point ({float(x)!r}, {float(y)!r}) is outside "
                              f"[0, 1)^2; --wrap takes the coordinates modulo 1")
    return PointFile(str(path), kind, points)


def read_sphere_points(path: str | Path, normalize: bool = False) -> PointFile:
    """Unit vectors (x, y, z); ``normalize`` scales any nonzero vector onto the sphere instead of refusing it."""
    kind, points, lines = _read(path, 3)
    norms = np.sqrt((points**2).sum(axis=1))
    off = (norms == 0) if normalize else ~(np.abs(norms - 1.0) <= SPHERE_TOLERANCE)
    if off.any():
        row = int(np.argmax(off))
        hint = "the zero vector has no direction" if normalize else "--normalize scales the vectors onto it"
        shown = ", ".join(repr(float(v)) for v in points[row])
        raise InvalidArgument(f"{_where(str(path), kind, lines, row)}: point ({shown})"
                              f" has |x| = {float(norms[row])!r}, off the unit sphere by more than "
                              f"{SPHERE_TOLERANCE:g}; {hint}")
    return PointFile(str(path), kind, points / norms[:, None] if normalize else points)


def read_space_points(path: str | Path) -> PointFile:
    """Points (x, y, z) anywhere in space (near a mesh, say), in the formats and with the errors above."""
    kind, points, lines = _read(path, 3)
    return PointFile(str(path), kind, points, tuple(lines) if kind != "npy" else ())


def read_point_sets(paths, reader, **options) -> tuple[list[PointFile], np.ndarray]:
    """Several files of one N: the files and their points stacked, shape (K, N, d)."""
    files = [reader(path, **options) for path in paths]
    sizes = sorted({len(f.points) for f in files})
    if len(sizes) > 1:
        first = files[0]
        other = next(f for f in files if len(f.points) != len(first.points))
        plural = lambda n: f"{n} point{'s' if n != 1 else ''}"  # noqa: E731
        raise InvalidArgument(f"{other.path} holds {plural(len(other.points))} but {first.path} holds "
                              f"{plural(len(first.points))}: the K averaged sets must have one N")
    return files, np.stack([f.points for f in files])


def format_points(points: np.ndarray) -> str:
    """One point per line, coordinates with 17 significant digits (round-trips float64)."""
    return "".join(" ".join(f"{v:.17g}" for v in row) + "\n" for row in points)

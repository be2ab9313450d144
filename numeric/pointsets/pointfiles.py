"""Point sets from the files people already have, read into arrays with one error style.

Detected per file, in this order:
- ``.npy`` (or a file starting with NumPy's magic): a real array of shape (N, d), its
  header checked against the file's size before anything is allocated, never a pickle;
- ``.npz`` (or a zip archive): read when it holds exactly one such array;
- text (UTF-8, UTF-8 with BOM, or UTF-16 with BOM; LF, CRLF or CR line ends;
  blank lines and ``#`` comments ignored):
  - psa's format: a first line holding only the point count, then one point per line
    (the count must equal the number of points that follow);
  - CSV: fields separated by commas, optionally a header line of names first;
  - plain: fields separated by white space (``x y`` in the plane, ``x y z`` on the sphere).

Only a regular file is read (``whitenoise_verify.io.inputs``: a FIFO, a device or a
directory is refused before it is opened), of at most ``MAX_FILE_BYTES``.  Every number
goes through one strict grammar (``NUMBER``: ASCII digits, an optional point and
exponent, at most ``MAX_NUMBER_CHARS`` characters; no ``nan``, ``inf``, ``1_000`` or
non-ASCII digits).  Text is read in chunks of ``CHUNK_BYTES``: a chunk of plain ASCII
numbers is parsed at C speed and its line structure checked with array operations;
any other chunk (comments, odd bytes, an error) line by line, so an error names the
file, the line and the column.

Every problem is an ``InvalidArgument`` whose message is one line naming the file and,
where there is one, the line: empty files, binary files, a wrong number of
columns, NaN or infinite coordinates, a count that does not match, and points
outside the domain (the unit square [0, 1)^2, or the unit sphere within 1e-6)
unless the caller asked to wrap (plane) or normalize (sphere).
"""

from __future__ import annotations

import math
import re
import warnings
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io.inputs import open_regular

SPHERE_TOLERANCE = 1e-6
"""How far |x| may be from 1 before a point is 'off the sphere' (the issue's tolerance)."""
MAX_FILE_BYTES = 1 << 30
"""A point file's size: 1 GiB (2.5e7 points of 'x y' text; the arrays of this suite plan for 1 GiB)."""
MAX_NUMBER_CHARS = 40
"""Characters of one number: 17 significant digits, a sign, a point and an exponent fit many times over."""
MAX_LINE_BYTES = 1 << 20
CHUNK_BYTES = 8 << 20
NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_COUNT = re.compile(r"[0-9]{1,12}")
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_NAMES = {2: "'x y'", 3: "'x y z'"}
_NUMERIC_BYTES = b"0123456789.eE+- \t\r\n"


@dataclass(frozen=True)
class PointFile:
    path: str
    format: str  # "psa", "csv", "csv with header", "plain", "npy" or "npz"
    points: np.ndarray  # shape (N, d)
    lines: tuple[int, ...] | LineNumbers = ()  # each point's line in a text file, by index (empty for .npy)


def _shown(text: str, width: int = 60) -> str:
    return repr(text if len(text) <= width else text[: width - 3] + "...")


# --- one number, strictly ------------------------------------------------------------------------


def _number_error(token: str) -> str | None:
    """Why ``token`` is not a number of the strict grammar (None when it is one)."""
    if len(token) > MAX_NUMBER_CHARS:
        return f"a number of {len(token)} characters; at most {MAX_NUMBER_CHARS} are read"
    if NUMBER.fullmatch(token):
        return None
    return f"{_shown(token, 30)} is not a number (ASCII digits, an optional '.' and exponent)"


def _parse_line(path: str, number: int, body: str, columns: int, csv: bool) -> list[float]:
    fields = [f.strip() for f in body.split(",")] if csv else body.split()
    if len(fields) != columns:
        found = f"{len(fields)} field{'s' if len(fields) != 1 else ''}"
        raise InvalidArgument(f"{path}:{number}: {_shown(body)} is not a point {_NAMES[columns]} "
                              f"({columns} numbers expected, found {found})")
    values, column = [], 1
    for field in fields:
        column = body.find(field, column - 1) + 1 if field else column
        if _NOT_FINITE.fullmatch(field):
            raise InvalidArgument(f"{path}:{number}: {_shown(body)} has a coordinate that is not a finite number "
                                  f"(column {column}: {field!r})")
        why = _number_error(field)
        if why is not None:
            raise InvalidArgument(f"{path}:{number}: {_shown(body)} is not a point {_NAMES[columns]}: "
                                  f"column {column}, {why}")
        value = float(field)
        if not math.isfinite(value):
            raise InvalidArgument(f"{path}:{number}: {_shown(body)} has a coordinate that is not a finite number "
                                  f"(column {column}: {field} is beyond float64's range)")
        values.append(value)
        column += len(field)
    return values


# --- text, in chunks -------------------------------------------------------------------------------


def _decoded(path: str, raw: bytes, start: int) -> str:
    if b"\x00" in raw:
        raise InvalidArgument(f"{path}: a binary file (it contains NUL bytes; UTF-16 text needs a byte-order mark), "
                              f"not a text file of points")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InvalidArgument(f"{path}: byte {start + error.start} is not UTF-8: a binary file, not a text file "
                              f"of points") from None


def _content(text: str, first_line: int):
    """(line number, text without comment) of the lines that carry something."""
    for number, line in enumerate(text.splitlines(), start=first_line):
        body = line.split("#", 1)[0].strip()
        if body:
            yield number, body


class LineNumbers:
    """Each point's line in its text file, kept as runs: a run of consecutive lines costs two integers."""

    def __init__(self):
        self._starts: list[int] = []  # first row of each run
        self._runs: list = []  # (first line, None) for consecutive lines, else (0, array of lines)
        self._rows = 0

    def add(self, lines: np.ndarray) -> None:
        if not len(lines):
            return
        consecutive = int(lines[-1]) - int(lines[0]) == len(lines) - 1
        self._starts.append(self._rows)
        self._runs.append((int(lines[0]), None) if consecutive else (0, lines.astype(np.int64)))
        self._rows += len(lines)

    def __len__(self) -> int:
        return self._rows

    def __getitem__(self, row: int) -> int:
        if not 0 <= row < self._rows:
            raise IndexError(row)
        k = int(np.searchsorted(self._starts, row, side="right")) - 1
        first, explicit = self._runs[k]
        offset = row - self._starts[k]
        return int(explicit[offset]) if explicit is not None else first + offset


class _Rows:
    """An (n, d) float64 array filled in place, grown rarely (its capacity comes from the count or the size)."""

    def __init__(self, columns: int, capacity: int):
        self.data, self.n = np.empty((max(capacity, 16), columns)), 0

    def add(self, block: np.ndarray) -> None:
        need = self.n + len(block)
        if need > len(self.data):
            grown = np.empty((max(need, len(self.data) + len(self.data) // 4), self.data.shape[1]))
            grown[: self.n] = self.data[: self.n]
            self.data = grown
        self.data[self.n: need] = block
        self.n = need

    def array(self) -> np.ndarray:
        self.data.resize((self.n, self.data.shape[1]), refcheck=False)  # shrinks in place: no second copy
        return self.data


@dataclass
class _Text:
    """What is known of a text file as its chunks are read: its kind, and the rows and line numbers so far."""

    path: str
    columns: int
    size: int  # bytes of the file: bounds the rows it can hold
    kind: str | None = None
    csv: bool = False
    count: tuple[int, int] | None = None  # (the psa count, its line)
    rows: _Rows | None = None
    lines: LineNumbers | None = None

    def __post_init__(self):
        self.lines = LineNumbers()

    def _store(self, block: np.ndarray, lines: np.ndarray, chunk_bytes: int) -> None:
        if self.rows is None:  # capacity: the psa count when it is possible, else the size at this chunk's density
            estimate = int(self.size / max(chunk_bytes, 1) * len(block) * 1.02) + 16
            possible = self.count is not None and self.count[0] <= self.size // (2 * self.columns)
            self.rows = _Rows(self.columns, self.count[0] if possible else estimate)
        self.rows.add(block)
        self.lines.add(lines)

    def detect(self, content: list[tuple[int, str]]) -> list[tuple[int, str]]:
        """Fix the kind from the first content lines; returns them without a count or header line."""
        self.csv = "," in content[0][1] or (len(content) > 1 and "," in content[1][1])
        first = [f.strip() for f in content[0][1].split(",")] if self.csv else content[0][1].split()
        self.kind = "csv" if self.csv else "plain"
        if not self.csv and len(first) == 1 and _COUNT.fullmatch(first[0]):
            self.count, self.kind = (int(first[0]), content[0][0]), "psa"
            return content[1:]
        if self.csv and all(NUMBER.fullmatch(f) is None for f in first):
            self.kind = "csv with header"
            return content[1:]
        return content

    def slow(self, text: str, first_line: int) -> None:
        content = list(_content(text, first_line))
        if self.kind is None:
            if not content:
                return
            content = self.detect(content)
        if content:
            block = np.array([_parse_line(self.path, n, b, self.columns, self.csv) for n, b in content],
                             dtype=np.float64).reshape(-1, self.columns)
            self._store(block, np.array([n for n, _ in content], dtype=np.int64), len(text))

    def fast(self, chunk: bytes, first_line: int) -> bool:
        """Parse a chunk of plain ASCII numbers at C speed; False (nothing taken) when it needs the slow path."""
        if self.kind is None or (self.csv and any(p in chunk for p in (b",,", b"\n,", b",\n", b",\r"))):
            return False
        body = chunk.replace(b",", b" ") if self.csv else chunk
        if body.translate(None, _NUMERIC_BYTES) or not body.endswith(b"\n"):
            return False
        if b"\r" in body and body.count(b"\r") != body.count(b"\r\n"):  # a lone CR ends a line (splitlines)
            return False
        b = np.frombuffer(body, dtype=np.uint8)
        space = b <= 32  # of the bytes left, only space, tab, CR and LF are <= 32
        starts = np.flatnonzero(space[:-1] & ~space[1:]) + 1
        if not space[0]:
            starts = np.concatenate(([0], starts))
        # a number is at most as long as the gap to the next one: small gaps bound every length at once
        if len(starts) == 0 or int(np.diff(starts, append=len(b)).max()) > MAX_NUMBER_CHARS:
            return False
        newlines = np.flatnonzero(b == 10)
        line_of = np.searchsorted(newlines, starts)
        per_line = np.bincount(line_of, minlength=len(newlines))
        if not np.all((per_line == 0) | (per_line == self.columns)):
            return False
        if self.csv and not _commas_between(np.frombuffer(chunk, dtype=np.uint8), starts, line_of, per_line,
                                            newlines, self.columns):
            return False
        with warnings.catch_warnings():
            warnings.simplefilter("error", DeprecationWarning)  # numpy warns, not raises, on a partial parse
            try:
                values = np.fromstring(body, dtype=np.float64, sep=" ")
            except (ValueError, DeprecationWarning):
                return False
        if values.size != len(starts) or not np.isfinite(values).all():
            return False  # a token strtod read as two numbers, or not at all, or an overflow: let the slow path say
        self._store(values.reshape(-1, self.columns), np.flatnonzero(per_line) + first_line, len(chunk))
        return True


LF = b"\n"


class _LongLine(Exception):
    """A line longer than MAX_LINE_BYTES: no point file has one."""


def _commas_between(raw: np.ndarray, starts, line_of, per_line, newlines, columns: int) -> bool:
    """CSV: exactly one comma between neighbouring numbers of a line and none elsewhere, as the slow path splits."""
    commas = np.flatnonzero(raw == 44)
    if len(commas) != (columns - 1) * int(np.count_nonzero(per_line)):
        return False
    before = np.searchsorted(commas, starts)  # commas before each number
    same_line = line_of[1:] == line_of[:-1]
    if not np.all(np.diff(before)[same_line] == 1):
        return False
    comma_lines = np.searchsorted(newlines, commas)  # and every comma on a line that holds numbers
    return bool(np.all(per_line[comma_lines] == columns))


def _chunks(handle, size: int):
    """(whole lines, the number of the first) about ``size`` bytes at a time; CR-only line ends are read as LF."""
    line, carry, cr_only = 1, b"", None
    while True:
        raw = handle.read(size)
        eof = len(raw) < size
        if cr_only is None:  # decided on the first read: an old Mac file has no LF at all
            cr_only = b"\n" not in raw and b"\r" in raw
        data = carry + (raw.replace(b"\r", b"\n") if cr_only else raw)
        if not data:
            return
        end = data.rfind(b"\n") + 1
        if len(data) - end > MAX_LINE_BYTES:  # an unfinished line already longer than any point's
            raise _LongLine(f"line {line + data.count(LF, 0, end)} is longer than {MAX_LINE_BYTES} bytes")
        if eof:
            end = len(data)
        elif end == 0:  # no line end yet: one line longer than a chunk
            carry = data
            continue
        chunk, carry = data[:end], data[end:]
        yield (chunk if chunk.endswith(b"\n") else chunk + b"\n"), line
        line += chunk.count(b"\n")
        if eof and not carry:
            return


def _head(chunk: bytes, lines: int = 16) -> int:
    """Where the first ``lines`` lines of a chunk end: enough to tell its kind."""
    end = 0
    for _ in range(lines):
        found = chunk.find(b"\n", end)
        if found < 0:
            return len(chunk)
        end = found + 1
    return end


def _read_text(path: str, handle, size: int, columns: int) -> tuple[str, np.ndarray, LineNumbers]:
    head = handle.read(4)
    state = _Text(path, columns, size)
    if head[:2] in (b"\xff\xfe", b"\xfe\xff"):  # UTF-16: rare, decoded whole (the file is size-capped)
        try:
            text = (head + handle.read()).decode("utf-16")
        except UnicodeDecodeError:
            raise InvalidArgument(f"{path}: starts with a UTF-16 byte-order mark but is not UTF-16 text") from None
        state.slow(text, 1)
    else:
        rest = head[3:] if head[:3] == b"\xef\xbb\xbf" else head
        handle = _Prefixed(rest, handle)
        offset = len(head) - len(rest)
        try:
            for chunk, first_line in _chunks(handle, CHUNK_BYTES):
                if state.kind is None:  # its first lines tell the kind (line by line), the rest goes fast
                    cut = _head(chunk)
                    state.slow(_decoded(path, chunk[:cut], offset), first_line)
                    first_line += chunk[:cut].count(b"\n")
                    chunk, offset = chunk[cut:], offset + cut
                    if not chunk:
                        continue
                if not state.fast(chunk, first_line):
                    state.slow(_decoded(path, chunk, offset), first_line)
                offset += len(chunk)
        except _LongLine as error:
            raise InvalidArgument(f"{path}: {error}: not a text file of points") from None
    return _assembled(state)


class _Prefixed:
    """A file object read after some bytes already taken from it."""

    def __init__(self, prefix: bytes, handle):
        self.prefix, self.handle = prefix, handle

    def read(self, size: int = -1) -> bytes:
        head, self.prefix = self.prefix, b""
        if size < 0:
            return head + self.handle.read()
        return head + self.handle.read(max(0, size - len(head)))


def _assembled(state: _Text) -> tuple[str, np.ndarray, LineNumbers]:
    path = state.path
    if state.kind is None:
        raise InvalidArgument(f"{path}: no points in the file (it is empty or holds only comments)")
    points = state.rows.array() if state.rows is not None else np.empty((0, state.columns))
    if state.count is not None and state.count[0] != len(points):
        count, at = state.count
        raise InvalidArgument(f"{path}:{at}: the psa count line says {count} point{'s' if count != 1 else ''}, "
                              f"the file holds {len(points)} point lines")
    if len(points) == 0:
        raise InvalidArgument(f"{path}: no points in the file (only a {'count' if state.kind == 'psa' else 'header'}"
                              f" line)")
    return state.kind, points, state.lines


# --- .npy and .npz: the header before the data --------------------------------------------------


def _npy_array(path: str, handle, size: int, columns: int, where: str = "") -> np.ndarray:
    """The (N, columns) real array of an .npy stream of ``size`` bytes, its header checked before any allocation."""
    fmt = np.lib.format
    try:
        version = fmt.read_magic(handle)
        shape, fortran, dtype = (fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0)(
            handle, max_header_size=10_000)
    except (ValueError, OSError, EOFError, SyntaxError) as error:
        raise InvalidArgument(f"{path}{where}: not a readable .npy array ({str(error).splitlines()[0]})") from None
    if dtype.hasobject or dtype.kind not in "iuf" or len(shape) != 2 or shape[1] != columns or shape[0] == 0:
        raise InvalidArgument(f"{path}{where}: a .npy array of shape {shape} and dtype {dtype}; points need a real "
                              f"array of shape (N, {columns}) with N >= 1")
    declared = math.prod(shape) * dtype.itemsize
    data = size - handle.tell()
    if declared != data:
        raise InvalidArgument(f"{path}{where}: the .npy header declares shape {shape} of {dtype} ({declared} bytes), "
                              f"but the file holds {data} bytes of data: truncated or forged")
    if declared > MAX_FILE_BYTES:
        raise InvalidArgument(f"{path}{where}: {declared} bytes of points, more than {MAX_FILE_BYTES} bytes")
    raw = handle.read(declared)
    if len(raw) != declared:
        raise InvalidArgument(f"{path}{where}: the .npy data ends after {len(raw)} of {declared} bytes")
    array = np.frombuffer(raw, dtype=dtype).reshape(shape, order="F" if fortran else "C").astype(np.float64)
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise InvalidArgument(f"{path}{where}: row {int(np.argmax(bad))} of the array has a coordinate that is not "
                              f"finite")
    return array


def _read_npz(path: str, handle, columns: int) -> np.ndarray:
    try:
        archive = zipfile.ZipFile(handle)
        members = [m for m in archive.infolist() if not m.is_dir()]
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as error:
        raise InvalidArgument(f"{path}: not a readable .npz archive ({error})") from None
    arrays = [m for m in members if m.filename.endswith(".npy")]
    if len(arrays) != 1 or len(members) != 1:
        names = ", ".join(m.filename for m in members[:5]) or "nothing"
        raise InvalidArgument(f"{path}: a .npz archive holding {len(members)} member(s) ({names}); a point file "
                              f"must hold exactly one array (numpy.save writes a .npy of one)")
    member = arrays[0]
    if member.file_size > MAX_FILE_BYTES:
        raise InvalidArgument(f"{path}: its array {member.filename} declares {member.file_size} bytes, more than "
                              f"{MAX_FILE_BYTES}")
    try:
        with archive.open(member) as stream:
            return _npy_array(path, stream, member.file_size, columns, where=f" ({member.filename})")
    except (zipfile.BadZipFile, OSError, EOFError) as error:  # a corrupt or forged member: CRC, sizes
        raise InvalidArgument(f"{path}: the array {member.filename} cannot be read ({error})") from None


def _read(path: str | Path, columns: int) -> tuple[str, np.ndarray, np.ndarray | list[int]]:
    path = str(path)
    with open_regular(path, "point file", MAX_FILE_BYTES, InvalidArgument) as handle:
        magic = handle.read(6)
        handle.seek(0)
        size = handle.seek(0, 2)
        handle.seek(0)
        if magic == b"\x93NUMPY":
            array = _npy_array(path, handle, size, columns)
            return "npy", array, list(range(array.shape[0]))
        if magic[:4] == b"PK\x03\x04":
            array = _read_npz(path, handle, columns)
            return "npz", array, list(range(array.shape[0]))
        if path.lower().endswith((".npy", ".npz")):
            raise InvalidArgument(f"{path}: not a readable .npy array (it does not start with NumPy's magic bytes)")
        return _read_text(path, handle, size, columns)


def _where(path: str, kind: str, lines, row: int) -> str:
    return f"{path}: row {row}" if kind in ("npy", "npz") else f"{path}:{lines[row]}"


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
    return PointFile(str(path), kind, points, lines if kind not in ("npy", "npz") else ())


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

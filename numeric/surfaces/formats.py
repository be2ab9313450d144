"""Mesh files as tools write them, read into vertices and triangles, with one error style.

- **OBJ**: ``v x y z`` (a fourth coordinate or vertex colours ignored), ``vt``, ``vn``, ``vp``;
  faces ``f`` whose corners are ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn``, 1-based or negative
  (relative to the vertices read so far), polygons split into a fan from their first corner;
  ``o``, ``g``, ``s``, ``usemtl``, ``mtllib``, lines and points, comments and line
  continuations are read and left aside; freeform geometry (``curv``, ``surf``, ...) is refused.
- **OFF** (and COFF, NOFF, STOFF ...): the counts, vertices with extra columns ignored,
  faces ``k i_1 .. i_k`` (colours after them ignored), polygons split into a fan.
- **PLY**, ASCII and binary (either byte order): the ``vertex`` element's x, y, z (any other
  property, and any other element, skipped), the face list ``vertex_indices``
  (``vertex_index``), polygons split into a fan.
- **STL**, ASCII and binary: one triangle per facet; corners with equal coordinates merged
  into one vertex (STL has no shared vertices), in the order they first appear.

The texture coordinates, normals, groups and materials are not needed: the spectrum
depends on the surface alone.  A fan of a non-convex polygon can fold; the mesh checks
after reading (``numeric.surfaces.mesh.check_mesh``) name what comes of it.  Every number
goes through the point files' strict grammar; counts are checked against the file's size
before anything is allocated; a file is read only when it is a regular file of at most
``MAX_BYTES``.  Every problem is an ``InvalidArgument`` naming the file and, in text
formats, the line.
"""

from __future__ import annotations

import re
import struct

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io.inputs import read_regular
from whitenoise_verify.numeric.pointsets.pointfiles import MAX_NUMBER_CHARS, NUMBER

MAX_BYTES = 512 << 20  # a 4-million-triangle OBJ; the eigen-solve is the bound long before
MAX_ELEMENTS = 10**7  # vertices or faces declared by a header
FORMATS = (".obj", ".off", ".ply", ".stl")
_OBJ_IGNORED = {"vt", "vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "maplib", "usemap", "lod",
                "shadow_obj", "trace_obj", "bevel", "c_interp", "d_interp"}
_OBJ_FREEFORM = {"cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp",
                 "end", "con"}
_INTEGER = re.compile(r"[+-]?[0-9]{1,12}")


class _Text:
    """Numbered lines of a text mesh, with the strict numbers and one-line errors."""

    def __init__(self, path: str, data: bytes):
        self.path = path
        if b"\x00" in data:
            raise InvalidArgument(f"{path}: a binary file (NUL bytes), not a text mesh")
        try:
            self.text = data.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            raise InvalidArgument(f"{path}: byte {error.start} is not UTF-8: not a text mesh") from None

    def fail(self, line: int, message: str) -> InvalidArgument:
        return InvalidArgument(f"{self.path}:{line}: {message}")

    def number(self, line: int, token: str) -> float:
        if len(token) > MAX_NUMBER_CHARS or not NUMBER.fullmatch(token):
            raise self.fail(line, f"{token[:30]!r} is not a number (ASCII digits, an optional '.' and exponent)")
        value = float(token)
        if not abs(value) < float("inf"):
            raise self.fail(line, f"{token[:30]} is beyond float64's range")
        return value

    def integer(self, line: int, token: str) -> int:
        if not _INTEGER.fullmatch(token):
            raise self.fail(line, f"{token[:30]!r} is not an index (an integer of at most 12 digits)")
        return int(token)


def _fan(corners: list[int]) -> list[tuple[int, int, int]]:
    """A polygon (c0, c1, ..., ck) as the triangles (c0, c_i, c_i+1): what most tools do."""
    return [(corners[0], corners[i], corners[i + 1]) for i in range(1, len(corners) - 1)]


# --- OBJ ---------------------------------------------------------------------------------------------


def _obj_lines(text: str):
    """(line number, keyword, fields), comments dropped and backslash continuations joined."""
    pending, start = "", 0
    for number, line in enumerate(text.splitlines(), start=1):
        body = line.split("#", 1)[0]
        if body.rstrip().endswith("\\"):
            pending, start = pending + body.rstrip()[:-1] + " ", start or number
            continue
        body, at = pending + body, start or number
        pending, start = "", 0
        fields = body.split()
        if fields:
            yield at, fields[0], fields[1:]


def read_obj(path: str, data: bytes) -> tuple[np.ndarray, np.ndarray]:
    text = _Text(path, data)
    vertices, faces = [], []
    for line, keyword, fields in _obj_lines(text.text):
        if keyword == "v":
            if len(fields) not in (3, 4, 6, 7):
                raise text.fail(line, f"a vertex needs x y z (and an optional w or colour), found {len(fields)} "
                                      f"fields")
            vertices.append([text.number(line, f) for f in fields[:3]])
        elif keyword == "f":
            if len(fields) < 3:
                raise text.fail(line, f"a face needs at least 3 corners, found {len(fields)}")
            corners = []
            for corner in fields:
                index = text.integer(line, corner.split("/", 1)[0])
                if index == 0 or not -len(vertices) <= index <= len(vertices):
                    raise text.fail(line, f"face corner {corner!r} is out of range: {len(vertices)} vertices are "
                                          f"defined before it (OBJ counts from 1, negative indices back from the "
                                          f"last)")
                corners.append(index - 1 if index > 0 else len(vertices) + index)
            faces.extend(_fan(corners))
        elif keyword in _OBJ_FREEFORM:
            raise text.fail(line, f"'{keyword}': freeform curves and surfaces are not a triangle mesh")
        elif keyword not in _OBJ_IGNORED:
            raise text.fail(line, f"'{keyword[:20]}' is not an OBJ statement this reader knows (v, f, vt, vn, o, g, "
                                  f"s, usemtl, mtllib, l, p, comments)")
    return np.array(vertices, dtype=np.float64).reshape(-1, 3), np.array(faces, dtype=np.int64).reshape(-1, 3)


# --- OFF ---------------------------------------------------------------------------------------------


_OFF_HEADER = re.compile(r"(ST)?(C)?(N)?(4)?(n)?OFF")


def read_off(path: str, data: bytes) -> tuple[np.ndarray, np.ndarray]:
    text = _Text(path, data)
    lines = [(n, line.split("#", 1)[0].split()) for n, line in enumerate(text.text.splitlines(), start=1)]
    lines = [(n, fields) for n, fields in lines if fields]
    if not lines or not _OFF_HEADER.fullmatch(lines[0][1][0]):
        raise InvalidArgument(f"{path}: not an OFF file (it does not start with OFF, COFF, NOFF, ...)")
    header = _OFF_HEADER.fullmatch(lines[0][1][0])
    if header.group(4) or header.group(5):
        raise text.fail(lines[0][0], f"{lines[0][1][0]}: only 3-dimensional OFF is a surface mesh here")
    if "BINARY" in lines[0][1][1:]:
        raise text.fail(lines[0][0], "binary OFF is not read; write it as text OFF")
    rest = lines[0][1][1:]
    body = lines[1:]
    if not rest:
        if not body:
            raise InvalidArgument(f"{path}: the OFF header has no counts")
        (count_line, rest), body = body[0], body[1:]
    else:
        count_line = lines[0][0]
    if len(rest) < 2:
        raise text.fail(count_line, "the OFF counts line needs vertices, faces (and edges)")
    n_vertices, n_faces = (text.integer(count_line, t) for t in rest[:2])
    if not (0 <= n_vertices <= MAX_ELEMENTS and 0 <= n_faces <= MAX_ELEMENTS) or n_vertices + n_faces > len(body):
        raise text.fail(count_line, f"the counts say {n_vertices} vertices and {n_faces} faces, but the file holds "
                                    f"{len(body)} lines after them")
    vertices = np.empty((n_vertices, 3))
    for k, (n, fields) in enumerate(body[:n_vertices]):
        if len(fields) < 3:
            raise text.fail(n, f"a vertex needs 3 coordinates, found {len(fields)} fields")
        vertices[k] = [text.number(n, t) for t in fields[:3]]
    faces = []
    for n, fields in body[n_vertices:n_vertices + n_faces]:
        k = text.integer(n, fields[0])
        if k < 3 or len(fields) < k + 1:
            raise text.fail(n, f"a face line needs a count k >= 3 and k indices, found {' '.join(fields)[:60]!r}")
        faces.extend(_fan([text.integer(n, t) for t in fields[1:k + 1]]))
    return vertices, np.array(faces, dtype=np.int64).reshape(-1, 3)


# --- PLY ---------------------------------------------------------------------------------------------


_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
              "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
              "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def _ply_header(path: str, data: bytes):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0 or end > 1 << 16:
        raise InvalidArgument(f"{path}: not a PLY file (no 'ply' ... 'end_header' header in its first 64 KiB)")
    newline = data.find(b"\n", end)
    header = data[:end].decode("ascii", errors="replace").splitlines()
    body_start = newline + 1 if newline >= 0 else len(data)
    fmt, elements = None, []
    for number, line in enumerate(header, start=1):
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        if words[0] == "format" and len(words) >= 2:
            fmt = words[1]
        elif words[0] == "element" and len(words) == 3 and _INTEGER.fullmatch(words[2]):
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements and len(words) == 5 and words[1] == "list":
            if words[2] not in _PLY_TYPES or words[3] not in _PLY_TYPES:
                raise InvalidArgument(f"{path}:{number}: unknown PLY list types {words[2]!r}, {words[3]!r}")
            elements[-1][2].append((words[4], (_PLY_TYPES[words[2]], _PLY_TYPES[words[3]])))
        elif words[0] == "property" and elements and len(words) == 3 and words[1] in _PLY_TYPES:
            elements[-1][2].append((words[2], _PLY_TYPES[words[1]]))
        else:
            raise InvalidArgument(f"{path}:{number}: {line.strip()[:60]!r} is not a PLY header line this reader knows")
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise InvalidArgument(f"{path}: PLY format {fmt!r} is not ascii, binary_little_endian or binary_big_endian")
    for name, count, _ in elements:
        if not 0 <= count <= MAX_ELEMENTS:
            raise InvalidArgument(f"{path}: the PLY header declares {count} {name} elements; at most {MAX_ELEMENTS}")
    return fmt, elements, body_start


def _ply_take(elements, path: str):
    if "vertex" not in [name for name, _, _ in elements]:
        raise InvalidArgument(f"{path}: the PLY file has no vertex element")
    for name, _, properties in elements:
        if name == "vertex" and not {"x", "y", "z"} <= {p for p, _ in properties}:
            raise InvalidArgument(f"{path}: the PLY vertex element has no x, y, z properties")
        if name == "face" and not any(isinstance(t, tuple) and p in ("vertex_indices", "vertex_index")
                                      for p, t in properties):
            raise InvalidArgument(f"{path}: the PLY face element has no vertex_indices list")


def _ply_ascii(path: str, data: bytes, start: int, elements):
    text = _Text(path, data[start:])
    lines = iter([(n, line.split()) for n, line in enumerate(text.text.splitlines(), start=1) if line.strip()])
    out = {}
    for name, count, properties in elements:
        rows = []
        for _ in range(count):
            try:
                n, fields = next(lines)
            except StopIteration:
                raise InvalidArgument(f"{path}: the PLY data ends before its {count} {name} elements") from None
            row, k = {}, 0
            for prop, kind in properties:
                if isinstance(kind, tuple):
                    size = text.integer(n, fields[k]) if k < len(fields) else -1
                    if size < 0 or k + 1 + size > len(fields):
                        raise InvalidArgument(f"{path}: data line {n}: the list {prop} is cut short")
                    row[prop] = [text.integer(n, t) for t in fields[k + 1:k + 1 + size]]
                    k += 1 + size
                else:
                    if k >= len(fields):
                        raise InvalidArgument(f"{path}: data line {n}: {name} has too few values")
                    row[prop] = text.number(n, fields[k]) if kind[0] == "f" else text.integer(n, fields[k])
                    k += 1
            rows.append(row)
        out[name] = rows
    return out


def _fixed_lists(data: bytes, offset: int, count: int, properties, order: str):
    """Records whose one list has the same length in every record (triangles): one numpy view, or None."""
    lists = [k for k, (_, kind) in enumerate(properties) if isinstance(kind, tuple)]
    if len(lists) != 1 or count == 0:
        return None
    fields, at = [], offset
    for k, (prop, kind) in enumerate(properties):
        if k == lists[0]:
            size_type = np.dtype(order + kind[0])
            if at + size_type.itemsize > len(data):
                return None
            length = int(np.frombuffer(data, size_type, 1, at)[0])
            fields += [("__size", size_type), (prop, np.dtype(order + kind[1]), (length,))]
            at += size_type.itemsize + length * np.dtype(kind[1]).itemsize
        else:
            fields.append((prop, np.dtype(order + kind)))
            at += np.dtype(kind).itemsize
    dtype = np.dtype(fields)
    if length == 0 or offset + dtype.itemsize * count > len(data):
        return None
    records = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
    if not np.all(records["__size"] == length):
        return None
    return records, offset + dtype.itemsize * count


def _ply_binary(path: str, data: bytes, start: int, elements, order: str):
    """Each element as a structured array (its list as a 2-D field), or as a list of rows when lists vary."""
    out, offset = {}, start
    for name, count, properties in elements:
        if not any(isinstance(kind, tuple) for _, kind in properties):  # fixed records: one numpy view
            dtype = np.dtype([(p, order + kind) for p, kind in properties])
            need = dtype.itemsize * count
            if offset + need > len(data):
                raise InvalidArgument(f"{path}: the PLY data ends before its {count} {name} elements "
                                      f"({need} bytes declared, {len(data) - offset} left)")
            out[name] = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
            offset += need
            continue
        fixed = _fixed_lists(data, offset, count, properties, order)
        if fixed is not None:
            out[name], offset = fixed
            continue
        rows = []
        for _ in range(count):  # lists of varying length (polygons): record by record
            row = {}
            for prop, kind in properties:
                if isinstance(kind, tuple):
                    size_type, item_type = (np.dtype(order + t) for t in kind)
                    if offset + size_type.itemsize > len(data):
                        raise InvalidArgument(f"{path}: the PLY data ends inside its {name} elements")
                    size = int(np.frombuffer(data, size_type, 1, offset)[0])
                    offset += size_type.itemsize
                    if offset + size * item_type.itemsize > len(data):
                        raise InvalidArgument(f"{path}: the PLY data ends inside its {name} elements")
                    row[prop] = np.frombuffer(data, item_type, size, offset).astype(np.int64).tolist()
                    offset += size * item_type.itemsize
                else:
                    item = np.dtype(order + kind)
                    if offset + item.itemsize > len(data):
                        raise InvalidArgument(f"{path}: the PLY data ends inside its {name} elements")
                    row[prop] = np.frombuffer(data, item, 1, offset)[0]
                    offset += item.itemsize
            rows.append(row)
        out[name] = rows
    return out


def read_ply(path: str, data: bytes) -> tuple[np.ndarray, np.ndarray]:
    fmt, elements, start = _ply_header(path, data)
    _ply_take(elements, path)
    minimum = sum(count for _, count, _ in elements)  # every element takes at least a byte
    if minimum > len(data) - start:
        raise InvalidArgument(f"{path}: the PLY header declares {minimum} elements, more than its "
                              f"{len(data) - start} bytes of data can hold")
    values = (_ply_ascii(path, data, start, elements) if fmt == "ascii"
              else _ply_binary(path, data, start, elements, "<" if fmt == "binary_little_endian" else ">"))
    vertex = values["vertex"]
    if isinstance(vertex, np.ndarray):
        vertices = np.stack([vertex[c].astype(np.float64) for c in "xyz"], axis=1)
    else:
        vertices = np.array([[row[c] for c in "xyz"] for row in vertex], dtype=np.float64).reshape(-1, 3)
    face = values.get("face", [])
    if isinstance(face, np.ndarray):  # every face has the same number of corners
        corners = face[next(n for n in ("vertex_indices", "vertex_index") if n in face.dtype.names)]
        corners = corners.astype(np.int64)
        if corners.shape[1] < 3:
            raise InvalidArgument(f"{path}: a PLY face has {corners.shape[1]} corners; at least 3")
        if corners.shape[1] > 3:  # each polygon's fan together, in file order
            corners = np.stack([corners[:, [0, i, i + 1]] for i in range(1, corners.shape[1] - 1)], axis=1)
        return vertices, corners.reshape(-1, 3)
    faces = []
    for row in face:
        corners = row.get("vertex_indices", row.get("vertex_index"))
        if len(corners) < 3:
            raise InvalidArgument(f"{path}: a PLY face has {len(corners)} corners; at least 3")
        faces.extend(_fan([int(c) for c in corners]))
    return vertices, np.array(faces, dtype=np.int64).reshape(-1, 3)


# --- STL ---------------------------------------------------------------------------------------------


def _merged(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Corners (3 per facet) merged where their coordinates are equal, vertices in order of first appearance."""
    unique, first, inverse = np.unique(corners, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return unique[order], rank[inverse.ravel()].reshape(-1, 3)


def read_stl(path: str, data: bytes) -> tuple[np.ndarray, np.ndarray]:
    if len(data) >= 84:
        (count,) = struct.unpack("<I", data[80:84])
        if len(data) == 84 + 50 * count:  # binary: the size says so (an ASCII file starting with "solid" too)
            records = np.frombuffer(data, dtype=np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)),
                                                          ("attribute", "<u2")]), count=count, offset=84)
            return _merged(records["corners"].reshape(-1, 3).astype(np.float64))
    text = _Text(path, data)
    corners, facets = [], 0
    state = "solid"
    for number, line in enumerate(text.text.splitlines(), start=1):
        words = line.split()
        if not words:
            continue
        key = words[0].lower()
        if key == "vertex":
            if len(words) != 4:
                raise text.fail(number, "a vertex line needs x y z")
            corners.append([text.number(number, w) for w in words[1:]])
        elif key == "endfacet":
            facets += 1
            if len(corners) != 3 * facets:
                raise text.fail(number, f"facet {facets} has {len(corners) - 3 * (facets - 1)} vertices; an STL "
                                        f"facet is a triangle")
        elif key in ("solid", "facet", "outer", "endloop", "endsolid"):
            state = key
        else:
            raise InvalidArgument(f"{path}: neither binary STL (its size is not 84 + 50 x the facet count) nor "
                                  f"ASCII STL (line {number}: {line.strip()[:40]!r})")
    if state != "endsolid" and not corners:
        raise InvalidArgument(f"{path}: an ASCII STL without facets")
    if len(corners) != 3 * facets:
        raise InvalidArgument(f"{path}: the last facet is not closed by endfacet")
    return _merged(np.array(corners, dtype=np.float64).reshape(-1, 3))


READERS = {".obj": read_obj, ".off": read_off, ".ply": read_ply, ".stl": read_stl}


def read_mesh_file(path: str, suffix: str) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n, 3), triangles (m, 3)) of the mesh file ``path`` in the format of ``suffix``."""
    data = read_regular(path, "mesh", MAX_BYTES, InvalidArgument)
    return READERS[suffix](path, data)


__all__ = ["FORMATS", "MAX_BYTES", "MAX_ELEMENTS", "read_mesh_file", "read_obj", "read_off", "read_ply", "read_stl"]

"""Files of ``surface-rings``: a triangle mesh (OBJ, PLY, OFF, STL) and point files (x y z, CSV, .npy).

The mesh is read with meshio, which returns the file's vertices and index triples as
written (STL's repeated corners merged), so a broken file is reported rather than
silently repaired; ``numeric.mesh.check_mesh`` then names the first problem.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np

from derivations.errors import InvalidArgument
from whitenoise_io import EnvironmentFailure, write_atomic

MESH_FORMATS = {".obj": "obj", ".ply": "ply", ".off": "off", ".stl": "stl"}


def _require(module: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise EnvironmentFailure(f"surface-rings needs the optional extra: pip install 'whitenoise-verify[surfaces]' "
                                 f"(module {module!r} is missing)") from None


def require_surface_libraries() -> None:
    for module in ("scipy", "igl", "meshio", "threadpoolctl"):
        _require(module)


def read_mesh(path: str):
    """The checked ``numeric.mesh.Mesh`` of a mesh file, or a one-line InvalidArgument."""
    meshio = _require("meshio")
    from numeric.mesh import check_mesh

    file = Path(path)
    kind = MESH_FORMATS.get(file.suffix.lower())
    if kind is None:
        raise InvalidArgument(f"MESH={path!r} has an unknown extension; allowed: {', '.join(MESH_FORMATS)}")
    if not file.is_file():
        raise InvalidArgument(f"MESH={path!r}: no such file")
    said = io.StringIO()
    try:
        # meshio reports some bad files by printing and calling sys.exit (its OFF reader on a
        # quad), others with ReadError, ValueError or IndexError: all become one line here.
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            data = meshio.read(file, file_format=kind)
    except (Exception, SystemExit) as error:
        reason = " ".join(said.getvalue().split()) or str(error) or type(error).__name__
        raise InvalidArgument(f"MESH={path!r} cannot be read as {kind.upper()}: {reason}") from None
    others = sorted({block.type for block in data.cells if block.type not in ("triangle", "vertex", "line")})
    if others:
        raise InvalidArgument(f"MESH={path!r} has {', '.join(others)} cells: only triangle meshes are supported")
    blocks = [block.data for block in data.cells if block.type == "triangle"]
    faces = np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)
    try:
        return check_mesh(data.points, faces)
    except InvalidArgument as error:
        raise InvalidArgument(f"MESH={path!r}: {error}") from None


def read_points(path: str) -> np.ndarray:
    """Points (n, 3) of a file: 'x y z' or 'x,y,z' per line ('#' comments), or a .npy array of shape (n, 3)."""
    file = Path(path)
    if file.suffix.lower() == ".npy":
        try:
            array = np.load(file, allow_pickle=False)
        except ValueError as error:
            raise InvalidArgument(f"{path}: not a numeric .npy array ({error})") from None
        if array.ndim != 2 or array.shape[1] != 3 or len(array) == 0 or not np.issubdtype(array.dtype, np.number):
            raise InvalidArgument(f"{path}: array of shape {array.shape} and type {array.dtype} must be n >= 1 "
                                  f"points with 3 coordinates")
        bad = ~np.isfinite(array).all(axis=1)
        if bad.any():
            raise InvalidArgument(f"{path}: row {int(np.flatnonzero(bad)[0])} is not a finite point")
        return array.astype(np.float64)
    rows = []
    for number, line in enumerate(file.read_text().splitlines(), start=1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        try:
            values = [float(v) for v in text.replace(",", " ").split()]
        except ValueError:
            values = []
        if len(values) != 3 or not np.isfinite(values).all():
            raise InvalidArgument(f"{path}:{number}: {line.strip()!r} is not a point 'x y z' of finite numbers")
        rows.append(values)
    if not rows:
        raise InvalidArgument(f"{path}: no points in the file")
    return np.array(rows)


def point_lines(path: str, points: np.ndarray) -> list[int]:
    """The line number (1-based) of each point of a text file, or the row (0-based) of a .npy file."""
    if Path(path).suffix.lower() == ".npy":
        return list(range(len(points)))
    return [number for number, line in enumerate(Path(path).read_text().splitlines(), start=1)
            if line.split("#", 1)[0].strip()]


def write_points(path: Path, points: np.ndarray) -> None:
    """One point per line, 'x y z' with 17 significant digits (round-trips float64)."""
    write_atomic(Path(path), "".join(f"{x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in points))

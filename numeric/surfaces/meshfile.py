"""Mesh files (OBJ, PLY, OFF, STL) for ``surface-rings`` and ``whitenoise_verify.surface_rings``.

Point files are read by ``numeric.pointsets.pointfiles``.

The mesh is read with meshio, which returns the file's vertices and index triples as
written (STL's repeated corners merged), so a broken file is reported rather than
silently repaired; ``numeric.surfaces.mesh.check_mesh`` then names the first problem.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import EnvironmentFailure

MESH_FORMATS = {".obj": "obj", ".ply": "ply", ".off": "off", ".stl": "stl"}


def require(module: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise EnvironmentFailure("surface-rings needs the optional extra: from a clone, "
                                 f"pip install -c constraints.txt '.[surfaces]' (module {module!r} is missing)") from None


def require_surface_libraries() -> None:
    for module in ("scipy", "igl", "meshio", "threadpoolctl"):
        require(module)


def read_mesh(path: str):
    """The checked ``numeric.surfaces.mesh.Mesh`` of a mesh file, or a one-line InvalidArgument."""
    meshio = require("meshio")
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh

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

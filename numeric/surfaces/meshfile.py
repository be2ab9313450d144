"""Mesh files (OBJ, PLY, OFF, STL) for ``surface-rings`` and ``whitenoise_verify.surface_rings``.

Point files are read by ``numeric.pointsets.pointfiles``.

The mesh is read by ``numeric.surfaces.formats`` as tools write it (OBJ with texture
coordinates, normals, negative indices, polygons, groups and materials; PLY ASCII and
binary; OFF; STL ASCII and binary, its corners merged), without repairing anything, so a
broken mesh reaches ``numeric.surfaces.mesh.check_mesh``, which names the first problem.
"""

from __future__ import annotations

from pathlib import Path

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.io import EnvironmentFailure

MESH_FORMATS = {".obj": "obj", ".ply": "ply", ".off": "off", ".stl": "stl"}
MAX_COORDINATE = 1e50  # squared lengths, areas and their products in the cotangent Laplacian stay in float64


def require(module: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise EnvironmentFailure("surface-rings needs the optional extra: from a clone, "
                                 f"pip install -c constraints.txt '.[surfaces]' (module {module!r} is missing)") from None


def require_surface_libraries() -> None:
    for module in ("scipy", "igl", "threadpoolctl"):
        require(module)


def read_mesh(path: str):
    """The checked ``numeric.surfaces.mesh.Mesh`` of a mesh file, or a one-line InvalidArgument."""
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh
    from whitenoise_verify.numeric.surfaces.formats import read_mesh_file

    suffix = Path(path).suffix.lower()
    if suffix not in MESH_FORMATS:
        raise InvalidArgument(f"MESH={path!r} has an unknown extension; allowed: {', '.join(MESH_FORMATS)}")
    try:
        vertices, faces = read_mesh_file(path, suffix)
    except InvalidArgument as error:
        raise InvalidArgument(f"MESH={path!r} cannot be read as {MESH_FORMATS[suffix].upper()}: {error}") from None
    import numpy as np

    with np.errstate(invalid="ignore"):
        far = ~(np.abs(vertices) <= MAX_COORDINATE) & np.isfinite(vertices)
    if far.any():
        row = int(np.flatnonzero(far.any(axis=1))[0])
        raise InvalidArgument(f"MESH={path!r}: vertex {row} = {vertices[row].tolist()} has a coordinate beyond "
                              f"{MAX_COORDINATE:g} (lengths and areas would overflow): scale the mesh")
    try:
        return check_mesh(vertices, faces)
    except InvalidArgument as error:
        raise InvalidArgument(f"MESH={path!r}: {error}") from None

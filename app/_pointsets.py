"""Point sets for the public API: arrays or point files, checked with one-line errors naming the value."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from whitenoise_verify.derivations.errors import InvalidArgument


def paths(points) -> list | None:
    """The point files named, or None when ``points`` holds the points themselves."""
    if isinstance(points, (str, Path)):
        return [points]
    if isinstance(points, (list, tuple)) and points and all(isinstance(p, (str, Path)) for p in points):
        return list(points)
    return None


def arrays(points, dims: int):
    """``points`` as a float array (K, N, dims): one set (N, dims) or K of them; finite, or InvalidArgument."""
    import numpy as np

    try:
        array = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidArgument(f"points must be an array of shape (K, N, {dims}) or (N, {dims}) of real numbers, "
                              f"or point files") from None
    if array.ndim == 2:
        array = array[None]
    if array.ndim != 3 or array.shape[2] != dims or array.shape[1] == 0 or array.shape[0] == 0:
        raise InvalidArgument(f"points of shape {np.shape(points)} must have shape (K, N, {dims}) or (N, {dims}), "
                              f"N >= 1")
    bad = ~np.isfinite(array).all(axis=2)
    if bad.any():
        k, i = map(int, np.argwhere(bad)[0])
        raise InvalidArgument(f"points[{k}][{i}] = {array[k, i].tolist()} is not finite")
    return array


def layout(given, n_samples: int, count: int):
    """A ring layout: 'psa' (psa's rings for N) or a width (``count`` rings from |k| = 1)."""
    from whitenoise_verify.numeric.pointsets.rings import psa_layout, width_layout

    if isinstance(given, str) and given == "psa":
        return psa_layout(n_samples)
    if isinstance(given, bool) or not isinstance(given, (int, float, Fraction, str)):
        raise InvalidArgument(f"layout={given!r} must be 'psa' or a ring width (1, 2.5, '3/2')")
    return width_layout(given, count)


def plane(points, wrap: bool):
    """K point sets of [0, 1)^2, shape (K, N, 2), from arrays or files; ``wrap`` takes them modulo 1."""
    import numpy as np

    files = paths(points)
    if files is not None:
        from whitenoise_verify.numeric.pointsets.pointfiles import read_plane_points, read_point_sets

        return read_point_sets(files, read_plane_points, wrap=wrap)[1]
    stacked = arrays(points, 2)
    if wrap:
        stacked = np.mod(stacked, 1.0)
        stacked[stacked >= 1.0] = 0.0  # mod of a tiny negative number rounds to 1.0
    outside = ~((stacked >= 0.0) & (stacked < 1.0)).all(axis=2)
    if outside.any():
        k, i = map(int, np.argwhere(outside)[0])
        raise InvalidArgument(f"points[{k}][{i}] = {stacked[k, i].tolist()} is outside [0, 1)^2; "
                              f"wrap=True takes the coordinates modulo 1")
    return stacked


def sphere(points, normalize: bool):
    """K sets of unit vectors, shape (K, N, 3); ``normalize`` scales them onto the sphere."""
    import numpy as np

    from whitenoise_verify.numeric.pointsets.pointfiles import SPHERE_TOLERANCE

    files = paths(points)
    if files is not None:
        from whitenoise_verify.numeric.pointsets.pointfiles import read_point_sets, read_sphere_points

        return read_point_sets(files, read_sphere_points, normalize=normalize)[1]
    stacked = arrays(points, 3)
    norms = np.sqrt((stacked**2).sum(axis=2))
    off = (norms == 0) if normalize else ~(np.abs(norms - 1.0) <= SPHERE_TOLERANCE)
    if off.any():
        k, i = map(int, np.argwhere(off)[0])
        hint = "the zero vector has no direction" if normalize else "normalize=True scales the vectors onto it"
        raise InvalidArgument(f"points[{k}][{i}] = {stacked[k, i].tolist()} has |x| = {float(norms[k, i])!r}, "
                              f"off the unit sphere by more than {SPHERE_TOLERANCE:g}; {hint}")
    return stacked / norms[..., None] if normalize else stacked


def space(points):
    """K sets of points in space (near a mesh), shape (K, N, 3)."""
    files = paths(points)
    if files is not None:
        from whitenoise_verify.numeric.pointsets.pointfiles import read_point_sets, read_space_points

        return read_point_sets(files, read_space_points)[1]
    return arrays(points, 3)

"""The public API: a few functions over the derivation, the Monte Carlo half and the ring measurements.

Each is a thin layer over one path the command line takes too, so an answer here is
the answer ``whitenoise-verify`` prints.  Bad input raises
``whitenoise_verify.InvalidArgument`` (a ``ValueError``) naming the value and what is
allowed.

======================  ==============================================================
``check``               a statement of your own (or one of ``claims()``) -> a verdict
``exact``               a quantity at (N, omega), exactly (a SymPy number)
``rings``               2D point sets per ring, with exact white noise beside
``sphere_rings``        point sets on the sphere per degree l
``surface_rings``       point sets on a triangle mesh per band (the ``surfaces`` extra)
``monte_carlo``         seeded estimates of E[P], E[P^2], Var P and the residuals
``claims``              the document's statements, as data
======================  ==============================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from whitenoise_verify import _pointsets
from whitenoise_verify.derivations.errors import InvalidArgument

__all__ = ["CheckResult", "InvalidArgument", "Rings", "check", "claims", "exact", "monte_carlo", "rings",
           "sphere_rings", "surface_rings"]


# --- statements -----------------------------------------------------------------------------


@dataclass(frozen=True)
class CheckResult:
    """A statement checked: the verdict, the set where it holds exactly, the reason, both sides made exact.

    ``set`` is the checker's set object (``.words``, ``.latex``, ``.json``,
    ``.contains(omega, N)``); ``lhs`` and ``rhs`` are SymPy expressions in N and omega
    (omega_1, omega_2 on the torus) with every placeholder (E[P], R(n), Delta_R, ...)
    replaced by its closed form.  ``record`` is the checker's own verdict object, with
    the limits and the witness points.
    """

    statement: str
    basis: str
    torus: bool
    verdict: str
    reason: str
    set: Any
    lhs: Any
    rhs: Any
    record: Any = field(repr=False)
    claim: Any = field(repr=False)

    @property
    def holds_on(self) -> str:
        """The set in words, e.g. 'omega a nonzero integer'."""
        return self.set.words

    def contains(self, omega, N: int | None = None) -> bool | None:
        """Whether the statement holds exactly at omega (one value per component: a pair on the torus) and N.

        Each value is read as ``exact`` reads omega: an int, a Fraction, a SymPy number or text.
        ``N=None`` (the default) asks whether it holds there for every N >= 1, as the set's own
        ``contains`` does (E[P] = 1 holds at omega = 1/4 for N = 1 only).  None where the set does
        not decide (a relation between omega and N it could not evaluate there).
        """
        from whitenoise_verify.derivations.values import exact_number

        point = tuple(omega) if isinstance(omega, (tuple, list)) else (omega,)
        exact_point = tuple(exact_number(w) for w in point)
        return self.set.contains(exact_point if len(exact_point) > 1 else exact_point[0], N)

    def as_json(self) -> dict:
        return {"statement": self.statement, "basis": self.basis, "torus": self.torus, "verdict": self.verdict,
                "reason": self.reason, "holds_on": self.set.words, "holds_on_latex": self.set.latex,
                "holds_exactly_on": self.set.json, "lhs": str(self.lhs), "rhs": str(self.rhs)}

    def __str__(self) -> str:
        return f"{self.statement}: {self.verdict} ({self.set.words})"


def check(statement, basis: str = "complex", *, torus: bool = False, precision: float | None = None) -> CheckResult:
    """Check a statement the way the document's claims are checked.

    Parameters
    ----------
    statement : str or Claim
        An equation in the statement vocabulary, plain text or LaTeX
        (``'Var[P] = 1 - 1/N'``, ``r'\\operatorname{Var}[P] = 2 - \\frac{3}{2N}'``), read
        by a grammar and never evaluated; or one of ``claims()``.
    basis : {'complex', 'real'}, or with ``torus`` {'complex', 'cos-cos'}
        The Fourier basis the quantities are taken in.
    torus : bool
        A statement on the 2D torus, frequencies ``w1``, ``w2``.
    precision : float, optional
        Half a unit of a printed number's last digit: within it the verdict is 'rounded'.

    Returns
    -------
    CheckResult
        ``.verdict`` (one of 'exact', 'exact under condition', 'asymptotic only',
        'rounded', 'false as written'), ``.set``, ``.reason``, ``.lhs``, ``.rhs``.

    Examples
    --------
    >>> r = check("Var[P] = 1 - 1/N")
    >>> r.verdict
    'exact under condition'
    >>> r.set.words
    'N = 1 (omega any real); or omega a nonzero integer; or at each N possibly isolated omega where a relation between omega and N holds (not solved)'
    >>> r.set.json[:2]
    [{'omega': ['any'], 'N': {'only': [1]}}, [{'q': 1, 'r': [0], 'zero': False}]]
    >>> r.contains(3, N=64), r.contains("1/2", N=64), r.contains("3/10", N=1)
    (True, False, True)
    >>> check("E[P] = 1 + (N-1)*sinc(pi*omega)^2").verdict
    'exact'
    """
    from dataclasses import replace

    from whitenoise_verify.derivations.verdicts import Claim, check as decide

    if isinstance(statement, Claim):
        claim, shown, torus = statement, statement.id, statement.names == ("omega_1", "omega_2")
    else:
        from whitenoise_verify.derivations.statements import as_text, user_claim

        if not isinstance(torus, bool):
            raise InvalidArgument(f"torus={torus!r} must be True or False")
        claim = user_claim(statement, basis, torus)
        shown = as_text(claim.statement)
    if precision is not None:
        if isinstance(precision, bool) or not isinstance(precision, (int, float)) or not 0 < precision < math.inf:
            raise InvalidArgument(f"precision={precision!r} must be a positive number (half a unit of the last digit)")
        claim = replace(claim, precision=float(precision))
    verdict = decide(claim)
    lhs, rhs = claim.sides()
    return CheckResult(shown, basis, torus, verdict.verdict, verdict.reason, verdict.exact_set, lhs, rhs, verdict,
                       claim)


def claims() -> tuple:
    """The document's statements, as data: each a ``Claim`` with its id, equation number and statement as printed.

    ``check(claim)`` decides one; ``whitenoise-verify symbolic`` decides them all and
    compares with the record.

    Examples
    --------
    >>> [c.id for c in claims()][:4]
    ['eq1', 'eq2', 'eq3', 'eq4']
    >>> eq12 = next(c for c in claims() if c.id == "eq12")  # Var P = 1
    >>> check(eq12).verdict
    'asymptotic only'
    """
    from whitenoise_verify.derivations.claims import claims as document_claims

    return document_claims()


# --- exact values ---------------------------------------------------------------------------


def exact(quantity: str, basis: str, N: int, omega, *, K: int | None = None, n: int | None = None):
    """The exact value of a quantity at (N, omega), as a SymPy number.

    Parameters
    ----------
    quantity : str
        'mean' (E[P]), 'second_moment' (E[P^2]), 'variance' (Var P), 'R', 'S' (the
        document's R^n, S^n), 'residual_R', 'residual_S' (the last step's Delta_R,
        Delta_S), 'anisotropy', 'anisotropy_db' (with ``K``); '-' may stand for '_'.
    basis : {'complex', 'real'}
    N : int
        Samples, N >= 1.
    omega : int, Fraction, SymPy number or str
        Read exactly: ``'1/4'``, ``'0.25'`` (1/4, not the float), ``'sqrt(2)'``,
        ``'pi/7'``.  A float is refused (its exact value is rarely the number meant).
    K : int, optional
        Averaged periodograms, for the anisotropy.
    n : int, optional
        Sample terms of R(n) and S(n), 0 <= n <= N (default N).

    Returns
    -------
    sympy.Expr
        An exact number: ``.evalf(digits)`` gives its digits.

    Examples
    --------
    >>> exact("variance", "real", 64, "1/2")
    253/128
    >>> exact("variance", "complex", 64, 3)
    63/64
    >>> v = exact("mean", "complex", 64, "1/4"); v
    1 + 504/pi**2
    >>> v.evalf(20)
    52.065876555738236808
    >>> exact("anisotropy_db", "real", 64, "1/2", K=10).evalf(6)
    -7.04089
    """
    from whitenoise_verify.derivations.values import exact as exact_value

    return exact_value(quantity, basis, N, omega, K=K, n=n)


# --- point sets -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Rings:
    """Per-ring (or per-degree, per-band) measurements of K point sets of N points, exact white noise beside.

    ``rows[i]`` has ``radial_mean``, ``ring_variance``, ``anisotropy_db`` and the exact
    white-noise ``white_radial_mean``, ``white_radial_mean_sd``, ``white_ring_variance``,
    ``white_anisotropy_db`` (dB = 10 log10(E ring variance / (E radial mean)^2)).
    Iterating a ``Rings`` gives its rows.
    """

    domain: str
    N: int
    K: int
    basis: str
    rows: tuple
    layout: Any = None

    def __iter__(self):
        return iter(self.rows)

    def __len__(self) -> int:
        return len(self.rows)

    def __getitem__(self, i):
        return self.rows[i]


def rings(points, layout="psa", *, basis: str = "complex", count: int = 8, wrap: bool = False) -> Rings:
    """Radial mean and anisotropy per ring of 2D point sets on the torus [0, 1)^2, with exact white noise beside.

    Parameters
    ----------
    points : array (K, N, 2) or (N, 2), or point files
        K point sets of one N (their periodograms are averaged), or paths of files in
        psa's format, plain ``x y``, CSV or ``.npy``.
    layout : 'psa' or a width
        'psa': psa's default rings, in psa's single-precision layout (width ftsize /
        nbins from ``|k| = 0``, k = 0 in ring 0); a width W (1, 2.5, '3/2'): ``count``
        rings of width W from ``|k| = 1``, k = 0 left out (the document's rings).  The
        coordinates are taken as given; ``torus-rings --psa`` reads files into single
        precision as psa does, so to reproduce it pass ``points.astype(np.float32)``.
    basis : {'complex', 'cos-cos'}
    count : int
        Rings of a width layout.
    wrap : bool
        Take coordinates modulo 1 instead of refusing points outside [0, 1)^2.

    Returns
    -------
    Rings
        One row per ring: ``r_low``, ``r_high`` (integer ``|k|``), ``vectors``,
        ``radial_mean``, ``anisotropy_db``, ... and the exact ``white_*`` values.

    Examples
    --------
    >>> import numpy as np
    >>> points = np.random.default_rng(0).random((10, 256, 2))  # 10 white-noise sets of N = 256
    >>> r = rings(points)  # psa's rings
    >>> len(r), r[1].r_low, r[1].r_high, r[1].vectors
    (40, 2.0, 4.0, 36)
    >>> round(r[1].white_radial_mean, 6), round(r[1].white_anisotropy_db, 2)
    (1.0, -10.14)
    >>> r = rings(points, layout=1, count=3)  # the document's rings, width 1 from |k| = 1
    >>> [row.vectors for row in r]
    [8, 16, 20]
    """
    from whitenoise_verify.numeric.pointsets.torus import check_grid_memory, grid_radius, measure_layout

    stacked = _pointsets.plane(points, wrap)
    if isinstance(count, bool) or not isinstance(count, int) or not count >= 1:
        raise InvalidArgument(f"count={count!r} must be an integer >= 1")
    runs_k, n_samples, _ = stacked.shape
    chosen = _pointsets.layout(layout, n_samples, count)
    check_grid_memory(grid_radius(chosen), n_samples)
    rows, _ = measure_layout(basis, stacked, chosen)
    return Rings("torus", n_samples, runs_k, basis, tuple(rows), chosen)


def sphere_rings(points, lmax: int = 16, *, normalize: bool = False) -> Rings:
    """Radial mean and anisotropy per degree l of point sets on the unit sphere, with exact white noise beside.

    Each degree's 2l + 1 real spherical harmonics (E Y^2 = 1 under uniform sampling)
    form its ring; the white-noise expectations count kappa_lm and the modes'
    covariances.

    Parameters
    ----------
    points : array (K, N, 3) or (N, 3), or point files
        Unit vectors (within 1e-6 of the sphere, unless ``normalize``).
    lmax : int
        Largest degree, 1 to 64.
    normalize : bool
        Scale the vectors onto the sphere instead of refusing those off it.

    Returns
    -------
    Rings
        One row per degree: ``l``, ``modes``, ``radial_mean``, ``anisotropy_db``, ...
        and the exact ``white_*`` values.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.random.default_rng(0).normal(size=(10, 500, 3))
    >>> r = sphere_rings(v, lmax=4, normalize=True)
    >>> [row.modes for row in r]
    [3, 5, 7, 9]
    >>> round(r[1].white_anisotropy_db, 3)  # l = 2, K = 10, N = 500: near 10 log10(0.2)
    -6.992
    """
    from whitenoise_verify.numeric.pointsets.sphere import measure_degrees

    if isinstance(lmax, bool) or not isinstance(lmax, int) or not 1 <= lmax <= 64:
        raise InvalidArgument(f"lmax={lmax!r} must be an integer from 1 to 64")
    stacked = _pointsets.sphere(points, normalize)
    runs_k, n_samples, _ = stacked.shape
    return Rings("sphere", n_samples, runs_k, "real spherical harmonics", tuple(measure_degrees(stacked, lmax)))


def surface_rings(mesh, points, *, modes: int = 48, band_width: float | None = None,
                  tolerance: float = 1e-3) -> Rings:
    """Radial mean and anisotropy per band of point sets on a triangle mesh, with the exact white-noise reference.

    Needs the ``surfaces`` extra (``pip install '.[surfaces]'``), imported when called.
    The basis is the mesh's P1 Laplace-Beltrami eigenfunctions, orthonormal under the
    area-uniform measure; a band is b W <= sqrt(lambda) < (b + 1) W.

    Parameters
    ----------
    mesh : path, (vertices, faces), or an object with ``.vertices`` and ``.faces``
        A triangle mesh (OBJ, PLY, OFF or STL file; or arrays (n, 3) and (m, 3)).
    points : array (K, N, 3) or (N, 3), or point files
        Points on the mesh (each goes to its nearest triangle).
    modes : int
        Non-constant eigenfunctions computed.
    band_width : float, optional
        In units of sqrt(lambda); default sqrt(4 pi / area), one degree of a sphere of that area.
    tolerance : float
        Largest distance of a point from the mesh, as a fraction of its bounding-box diagonal.

    Returns
    -------
    Rings
        One row per band (``numeric.surfaces.bands.BandMeasurement``): ``.ring``
        (radial mean, band variance, their SEs), ``.reference`` (the exact white-noise
        mean, its SD, the band variance, ``anisotropy_db``).

    Examples
    --------
    >>> import numpy as np, trimesh
    >>> sphere = trimesh.creation.icosphere(subdivisions=2)
    >>> points, _ = trimesh.sample.sample_surface(sphere, 10 * 64, seed=0)
    >>> r = surface_rings((sphere.vertices, sphere.faces), points.reshape(10, 64, 3), modes=8)
    >>> [len(band.reference.band.modes) for band in r]
    [3, 5]
    >>> round(r[0].reference.mean, 6)
    1.0
    """
    import numpy as np

    from whitenoise_verify.numeric.surfaces.meshfile import read_mesh, require_surface_libraries

    require_surface_libraries()
    from whitenoise_verify.numeric.surfaces.bands import (bands, check_band_width, default_band_width,
        measure_bands, periodograms, reference)
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh, check_modes, eigenbasis, locate

    if isinstance(mesh, (str, Path)):
        checked = read_mesh(str(mesh))
    elif hasattr(mesh, "vertices") and hasattr(mesh, "faces"):
        checked = check_mesh(mesh.vertices, mesh.faces)
    elif isinstance(mesh, (tuple, list)) and len(mesh) == 2:
        checked = check_mesh(*mesh)
    else:
        raise InvalidArgument(f"mesh={type(mesh).__name__} must be a mesh file, (vertices, faces) or an object "
                              f"with .vertices and .faces")
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not 0 < tolerance < math.inf:
        raise InvalidArgument(f"tolerance={tolerance!r} must be a finite number > 0")
    stacked = _pointsets.space(points)
    runs_k, n_samples, _ = stacked.shape
    triangles, barycentric, distance = locate(checked, stacked.reshape(-1, 3))
    far = ~(distance <= tolerance * checked.size)
    if far.any():
        k, i = divmod(int(np.flatnonzero(far)[0]), n_samples)
        raise InvalidArgument(f"points[{k}][{i}] = {stacked[k, i].tolist()} is {distance[k * n_samples + i]:.3g} "
                              f"from the mesh, more than tolerance={tolerance:g} x the mesh size {checked.size:.4g}")
    check_modes(modes, checked)
    extra = 1 if modes + 1 <= len(checked.vertices) - 2 else 0
    basis = eigenbasis(checked, modes + extra)
    next_frequency = float(basis.frequencies[modes]) if extra else math.inf
    basis = basis.first(modes)
    width = check_band_width(band_width if band_width is not None else default_band_width(checked.area))
    band_list = bands(basis, width, next_frequency)
    p = periodograms(basis, triangles.reshape(runs_k, n_samples), barycentric.reshape(runs_k, n_samples, 3))
    measured = measure_bands(p, n_samples, band_list, reference(basis, band_list, n_samples, runs_k))
    return Rings("surface", n_samples, runs_k, "P1 Laplace-Beltrami eigenfunctions", tuple(measured))


# --- Monte Carlo ----------------------------------------------------------------------------


def monte_carlo(basis: str, N: int, omegas, runs: int = 10000, *, seed: int = 0, workers: int = 1,
                scheduler: str | None = None):
    """Seeded Monte Carlo estimates, with standard errors, of E[P], E[P^2], Var P and the last step's residuals.

    Runs are drawn in blocks from ``SeedSequence(seed, spawn_key=...)`` and merged in
    block order, so the result is bitwise the same for any ``workers`` or a Dask
    ``scheduler`` ('tcp://host:8786', the ``dask`` extra).

    Parameters
    ----------
    basis : {'complex', 'real'}
    N : int
        Samples per run.
    omegas : sequence of float
        Frequencies, any finite reals.
    runs : int
        Runs (at least 2).
    seed, workers, scheduler
        What reproduces the result, and where it runs.

    Returns
    -------
    numeric.montecarlo.simulation.MonteCarloResult
        Arrays over ``omegas``: ``mean``, ``mean_se``, ``second_moment``, ``variance``,
        ``residual_R``, ``residual_S`` and their ``*_se``.

    Examples
    --------
    >>> r = monte_carlo("complex", 64, [3.0], runs=4000, seed=0)
    >>> z = (r.variance[0] - float(exact("variance", "complex", 64, 3))) / r.variance_se[0]
    >>> bool(abs(z) < 5)
    True
    """
    from whitenoise_verify.numeric.montecarlo.simulation import monte_carlo as simulate

    return simulate(basis, N, omegas, runs, seed=seed, workers=workers, scheduler=scheduler)

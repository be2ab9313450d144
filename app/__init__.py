"""whitenoise-verify: the white-noise radial mean and anisotropy derivation, checked two ways.

The public API (``whitenoise_verify.api``), loaded on first use so that importing the
package costs nothing:

``check(statement, basis="complex")``    a statement -> verdict, exact set, reason, exact sides
``exact(quantity, basis, N, omega)``     a quantity at a point, as an exact SymPy number
``rings(points, layout="psa")``          2D point sets per ring, exact white noise beside
``sphere_rings(points, lmax=16)``        point sets on the sphere per degree
``surface_rings(mesh, points)``          point sets on a triangle mesh per band
``monte_carlo(basis, N, omegas, runs)``  seeded estimates with standard errors
``claims()``                             the document's statements, as data

One import name, a room per capability:

``whitenoise_verify.derivations``  the document's derivation rebuilt in SymPy, its claims and verdicts (SymPy only)
``whitenoise_verify.numeric``      periodograms, the Monte Carlo campaign, point sets, surfaces
``whitenoise_verify.commands``     the command line, ``whitenoise-verify``
``whitenoise_verify.io``           atomic file writes and the exit codes (standard library only)
"""

from whitenoise_verify._lazy import face

_NAMES = {name: "whitenoise_verify.api" for name in (
    "CheckResult", "Rings", "check", "claims", "exact", "monte_carlo", "rings", "sphere_rings", "surface_rings")}
_NAMES["InvalidArgument"] = "whitenoise_verify.derivations.errors"
__all__ = sorted(_NAMES)
__getattr__, __dir__ = face(__name__, _NAMES)

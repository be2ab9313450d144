"""Numeric half of whitenoise-verify: periodograms, Monte Carlo estimates, point sets, surfaces.

``whitenoise_verify.derivations`` supplies the exact expressions; this package
evaluates them at high precision and checks them against seeded Monte Carlo runs.
One room per capability:

``spectra``      the periodogram kernels: exact phase, the lattice paths, the direct twin, the integer grid
``montecarlo``   seeded runs, pooled estimates, where blocks run (local, Dask), the campaign
``pointsets``    users' point sets: files, rings on the torus (psa's and the document's), degrees on the sphere
``surfaces``     triangle meshes: their P1 eigenbasis, the exact white-noise reference per band, its check
``plots``        the figures (matplotlib, headless)

and, shared by the rooms: ``exact`` (closed forms at high precision), ``estimators``
(mergeable moment accumulators), ``streams`` (every seeded random stream) and
``validation`` (argument checks).  The names below are imported on first use.
"""

from whitenoise_verify._lazy import face

_NAMES = {
    "ALPHA": "whitenoise_verify.numeric.montecarlo.campaign",
    "CampaignResult": "whitenoise_verify.numeric.montecarlo.campaign",
    "Check": "whitenoise_verify.numeric.montecarlo.campaign",
    "holm": "whitenoise_verify.numeric.montecarlo.campaign",
    "run_campaign": "whitenoise_verify.numeric.montecarlo.campaign",
    "Moments": "whitenoise_verify.numeric.estimators",
    "exact_expression": "whitenoise_verify.numeric.exact",
    "exact_value": "whitenoise_verify.numeric.exact",
    "direct_periodogram": "whitenoise_verify.numeric.spectra.direct",
    "grid_periodogram": "whitenoise_verify.numeric.spectra.grid",
    "periodogram": "whitenoise_verify.numeric.spectra.periodogram",
    "MonteCarloResult": "whitenoise_verify.numeric.montecarlo.simulation",
    "monte_carlo": "whitenoise_verify.numeric.montecarlo.simulation",
    "simulate": "whitenoise_verify.numeric.montecarlo.simulation",
    "PooledResult": "whitenoise_verify.numeric.montecarlo.pooled",
    "simulate_pooled": "whitenoise_verify.numeric.montecarlo.pooled",
    "BandMeasurement": "whitenoise_verify.numeric.montecarlo.radial",
    "band_measurements": "whitenoise_verify.numeric.montecarlo.radial",
}
__all__ = sorted(_NAMES)
__getattr__, __dir__ = face(__name__, _NAMES)

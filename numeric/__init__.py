"""Numeric half of whitenoise-verify: periodograms, Monte Carlo estimates, the campaign.

``derivations`` supplies the exact expressions; this package evaluates them at high
precision and checks them against seeded Monte Carlo runs.
"""

from .campaign import ALPHA, Check, CampaignResult, holm, run_campaign
from .estimators import Moments
from .exact import exact_expression, exact_value
from .kernels import direct_periodogram, grid_periodogram, periodogram
from .montecarlo import MonteCarloResult, monte_carlo, simulate
from .pooled import PooledResult, simulate_pooled
from .radial import BandMeasurement, band_measurements

__all__ = [
    "ALPHA", "BandMeasurement", "CampaignResult", "Check", "Moments", "MonteCarloResult", "PooledResult",
    "band_measurements", "direct_periodogram", "exact_expression", "exact_value", "grid_periodogram", "holm",
    "monte_carlo", "periodogram", "run_campaign", "simulate", "simulate_pooled",
]

"""The Monte Carlo half: seeded runs, pooled estimates, schedulers and the campaign.

``simulation`` draws seeded blocks of runs and merges them in order (``monte_carlo``);
``pooled`` pools E[P], E[P^2] and Var P over integer and half-integer frequencies;
``radial`` measures band radial means and anisotropies of K averaged periodograms;
``torus_vectors`` the torus at real frequency vectors; ``cluster`` says where blocks
run (this process, a local pool, Dask); ``planning`` sizes a campaign from timed
pilots; ``campaign`` holds the checks, the controls and Holm-Bonferroni;
``control_variates`` pools E[P^2] and Var P with control variates of exactly known mean,
and ``targets`` plans and runs only the checks that decide one statement at one N
(``montecarlo --target``).
"""

from whitenoise_verify.numeric.montecarlo.campaign import ALPHA, CampaignResult, Check, holm, run_campaign
from whitenoise_verify.numeric.montecarlo.pooled import PooledResult, simulate_pooled
from whitenoise_verify.numeric.montecarlo.radial import BandMeasurement, band_measurements
from whitenoise_verify.numeric.montecarlo.simulation import MonteCarloResult, monte_carlo, simulate

__all__ = ["ALPHA", "BandMeasurement", "CampaignResult", "Check", "MonteCarloResult", "PooledResult",
           "band_measurements", "holm", "monte_carlo", "run_campaign", "simulate", "simulate_pooled"]

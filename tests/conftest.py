import os

from hypothesis import HealthCheck, settings

# Derandomized so that a CI run is reproducible; the examples are still drawn widely.
settings.register_profile(
    "default", derandomize=True, deadline=None, database=None, max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

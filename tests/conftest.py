import os

import pytest

from hypothesis import HealthCheck, settings

# Derandomized so that a CI run is reproducible; the examples are still drawn widely.
settings.register_profile(
    "default", derandomize=True, deadline=None, database=None, max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


@pytest.fixture
def progress_bars(monkeypatch):
    """Every tqdm bar a command opens, shown even off a terminal, to check that a bar reaches its total."""
    import tqdm

    bars = []

    class Recorded(tqdm.tqdm):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **{**kwargs, "disable": False})
            bars.append(self)

    monkeypatch.setattr(tqdm, "tqdm", Recorded)
    return bars

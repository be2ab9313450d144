"""Seeded random streams: one ``Generator`` per purpose, keyed by a ``SeedSequence`` spawn key.

Every Monte Carlo stream of the project comes from here, so a result records the seed
and key that reproduce it and two purposes never share a stream.  Keys in use:
(N, block) Monte Carlo blocks; (1, N, repetition) band point sets; (2, N, K) spectrum
figure; (3, N, block) sphere blocks; (4, N, K) sphere degree rings; (5, N, tag) torus
point sets; (6, N, block) pooled blocks (``numeric.montecarlo.pooled``); (7, N, block) torus
frequency-vector blocks (``numeric.montecarlo.torus_vectors``);
tag 10, point sets from users (issue 10): (10, 0, N, K) the white-noise
anisotropy band of ``torus-rings --plot``, (10, 1, N, tag) ``sphere-rings --generate``,
(10, 2, N, K) the band of ``sphere-rings --plot``, (10, 3, ...) the tests' own sets,
(10, 4, N, K, replica) the simulated white-noise references of ``torus-rings --stats`` (issue 20);
tag 12, surfaces (issue 12): (12, 0, N, K) surface white-noise point sets (``surface-rings --generate``);
(12, 1, N, block) and (12, 4, N, block) surface Monte Carlo blocks (modes, bands);
(12, 2, vertices) the fixed vertex weights that choose the basis inside a mesh's degenerate eigenspaces;
(12, 3, vertices) the start vector of the mesh eigen-solve; (12, 5, N, K, block) the white-noise envelope;
tag 13, targeted runs (issue 22, ``numeric.montecarlo.control_variates`` and ``targets``): (13, 0, N, block)
pooled power-mean blocks, (13, 1, N, block) their pilot (which fits the control coefficients),
(13, 2, N, block) the pilot that sizes a targeted run's point checks (those checks themselves use the
campaign's (N, block)).
"""

from __future__ import annotations

import numpy as np


def stream(seed: int, *key: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))

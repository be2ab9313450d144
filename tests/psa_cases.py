"""The point sets behind ``tests/data/psa/*.json``: psa's own output on them, recorded once.

Each case is seeded, so the test regenerates the very files psa read (17 significant
digits, psa's count line) instead of storing them.  The JSON files hold what psa
(github.com/nodag/psa, commit in ``PSA_COMMIT``) printed: ``psa --avg --stats --rp --ani
--rdf --raw`` built without CGAL, and ``psa --avg --stats`` built with CGAL 5.5 for the
bond-orientational order; how they were made is in ``docs/psa.md``.  psa is not needed
to run the tests.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from whitenoise_verify.numeric.pointsets.pointfiles import format_points
from whitenoise_verify.numeric.streams import stream

DATA = Path(__file__).parent / "data" / "psa"
PSA_COMMIT = "nodag/psa master as fetched for issue 20"

# name: (kind, N of each file, config lines or None).  The N are where psa's single-precision
# layout parts from the exact one: ftsize (225, 900, 2601, 3600, 3969, 9025) or ring membership
# (121, 361: |k| = ftsize lands in the last ring; 1012: vectors cross an inner edge).
CASES = {
    "white-121": ("white", [121] * 3, None),
    "white-225": ("white", [225] * 3, None),
    "jitter-225": ("jitter", [225] * 3, None),
    "grid-225": ("grid", [225], None),
    "white-361": ("white", [361] * 2, None),
    "white-900": ("white", [900] * 2, None),
    "jitter-900": ("jitter", [900] * 2, None),
    "grid-900": ("grid", [900], None),
    "white-1012": ("white", [1012] * 2, None),
    "white-2601": ("white", [2601], None),
    "white-3600": ("white", [3600], None),
    "white-3969": ("white", [3969], None),
    "white-9025": ("white", [9025], None),
    "mixed-256-300-280": ("white", [256, 300, 280], None),
    "config-400": ("white", [400] * 2, "frange 5\nfbinsize 1   # ring 0 holds only k = 0\nrrange 4\nrbinsize 0.25\n"),
    "config-empty-64": ("white", [64] * 2, "# rings of width 1/3: many hold no vector\nfbinsize 3\nfrange 4\n"),
}


def point_sets(name: str) -> list[np.ndarray]:
    kind, sizes, _ = CASES[name]
    sets = []
    for i, n in enumerate(sizes):
        rng = stream(0, 10, 3, n, 100 + i)
        if kind == "white":
            sets.append(rng.random((n, 2)))
            continue
        side = int(round(n ** 0.5))
        cells = np.stack(np.meshgrid(np.arange(side), np.arange(side), indexing="ij"), axis=-1).reshape(-1, 2)
        offset = rng.random((n, 2)) if kind == "jitter" else np.full((n, 2), 0.5)
        sets.append((cells + offset) / side)
    return sets


def write_case(name: str, directory: Path) -> list[str]:
    """The case's files in psa's format (count line, then 'x y'), in ``directory``; their paths."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, points in enumerate(point_sets(name)):
        path = directory / f"{name}-{i}.txt"
        path.write_text(f"{len(points)}\n" + format_points(points))
        paths.append(str(path))
    config = CASES[name][2]
    if config is not None:
        (directory / "psa.cfg").write_text(config)
    return paths


def recorded(name: str) -> dict:
    """psa's recorded output for the case: 'stats' (header, row), 'stats_cgal', 'rp', 'ani', 'rdf' (x, y text)."""
    return json.loads((DATA / f"{name}.json").read_text())

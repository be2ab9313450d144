"""psa's configuration and the sizes it derives from N, in psa's own single-precision arithmetic.

psa (github.com/nodag/psa) keeps its settings in ``float`` and computes its frequency
range, ring width and distance range in ``float``: ``fnorm = 2.f / sqrtf(N)``, ``ftsize
= (int)(frange / fnorm)``, ``nbins = (int)(ftsize * fbinsize)``, ``dx = (float)ftsize /
nbins``.  In exact arithmetic ftsize would be int(5 sqrt N); in single precision 10 /
(2/15) is 74.99999 at N = 225, so psa has 74, not 75 (likewise at N = 900, 2601, 3600,
3969, 9025 below 10^4 and 11 more N below 10^5).  Every such number is computed here with
numpy float32, whose +, -, *, / and sqrt are IEEE single-precision operations rounded to
nearest, exactly what psa's compiled code does on x86-64 (SSE, no extended precision).

``read_psa_config`` reads a config file as psa's ``LoadConfig`` does: per line the first
word is a key, the next word its value through C's ``atof`` (the longest leading number,
0 when there is none), ``frange`` and ``rrange`` at least 1, ``fbinsize`` and ``rbinsize``
at least 0.1, unknown keys and anything after the value ignored; then stored in float.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument

f32 = np.float32
SQRT3 = f32(1.7320508075688772935)  # psa's util.h constants, as float
PI = f32(3.1415926535897932384)
TWOPI = f32(6.2831854820251464843)


@dataclass(frozen=True)
class PsaConfig:
    """psa's settings (``common/psa.cfg``), each the float psa stores: the defaults are psa's."""

    frange: float = 10.0  # frequency range, in units of the hexagonal lattice's Nyquist frequency
    fbinsize: float = 0.5  # rings per unit of ftsize: nbins = int(ftsize * fbinsize)
    rrange: float = 8.0  # RDF distance range, in units of the hexagonal lattice's minimum distance
    rbinsize: float = 0.125  # RDF bins per point: nbins = int(rbinsize * N)
    fymin: float = -0.2  # plot ranges (psa's plots only)
    fymax: float = 4.2
    rymin: float = -0.2
    rymax: float = 4.2

    def as_json(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def is_default(self) -> bool:
        return self == PsaConfig()


_LOWER_BOUND = {"frange": 1.0, "rrange": 1.0, "fbinsize": 0.1, "rbinsize": 0.1}
_ATOF = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)", re.IGNORECASE)
_ATOF_HEX = re.compile(r"[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?\d+)?")


def atof(text: str) -> float:
    """C's atof (strtod) on a word psa's reader gives it: the longest leading number, else 0.

    >>> atof("0.5"), atof("10abc"), atof("abc"), atof("1e"), atof("0x1p3")
    (0.5, 10.0, 0.0, 1.0, 8.0)
    """
    hexadecimal = _ATOF_HEX.match(text)
    if hexadecimal:
        return float.fromhex(hexadecimal.group(0))
    match = _ATOF.match(text)
    return float(match.group(0)) if match else 0.0


def _single(value: float) -> float:
    """The float psa stores for a double: the nearest single-precision number."""
    with np.errstate(over="ignore"):
        return float(f32(value))


def read_psa_config(path: str | Path) -> PsaConfig:
    """The settings psa would use with ``path`` as its ``common/psa.cfg``.

    Unlike psa, which falls back to its defaults when the file is missing, a file the user
    names must exist; a value that is not finite (psa would compute with it and fail later)
    is an error naming the line.
    """
    try:
        text = Path(path).read_bytes().decode("utf-8", errors="replace")
    except IsADirectoryError:
        raise InvalidArgument(f"--psa-config {str(path)!r} is a directory, not psa's config file") from None
    except OSError as error:
        raise InvalidArgument(f"--psa-config {str(path)!r} cannot be read ({error.strerror or error})") from None
    values = {}
    for number, line in enumerate(text.splitlines(), start=1):
        words = line.split()
        if not words or words[0] not in _FIELDS:
            continue
        key = words[0]
        value = atof(words[1]) if len(words) > 1 else 0.0
        if key in _LOWER_BOUND:
            value = max(value, _LOWER_BOUND[key])  # std::max(atof(val), bound), as psa
        stored = _single(value)
        if not math.isfinite(stored):
            raise InvalidArgument(f"{path}:{number}: {key} {words[1] if len(words) > 1 else ''!s} is not a finite "
                                  f"number in single precision; psa's settings are floats")
        values[key] = stored
    config = replace(PsaConfig(), **values)
    if not (config.fymin < config.fymax and config.rymin < config.rymax):
        raise InvalidArgument(f"{path}: fymin < fymax and rymin < rymax are needed (psa asserts them); "
                              f"got fymin {config.fymin:g}, fymax {config.fymax:g}, rymin {config.rymin:g}, "
                              f"rymax {config.rymax:g}")
    return config


_FIELDS = {f.name for f in fields(PsaConfig)}


# ---- the sizes psa derives from N ----

def fnorm(n_samples: int) -> np.float32:
    """2.f / sqrtf(N): psa's frequency unit (the Nyquist frequency of a hexagonal lattice of N points)."""
    return f32(2) / np.sqrt(f32(n_samples))


def rnorm(n_samples: int) -> np.float32:
    """1.f / sqrtf(2.f / (SQRT3 * N)): one over the hexagonal lattice's minimum distance, psa's distance unit."""
    return f32(1) / np.sqrt(f32(2) / (SQRT3 * f32(n_samples)))


def ftsize(n_samples: int, config: PsaConfig = PsaConfig()) -> int:
    """(int)(frange / fnorm): psa's spectrum holds kx, ky in [-ftsize, ftsize - 1]."""
    return int(f32(config.frange) / fnorm(n_samples))


def ring_count(n_samples: int, config: PsaConfig = PsaConfig()) -> int:
    """(int)(ftsize * fbinsize): psa's rings for the radial power and the anisotropy."""
    return int(f32(ftsize(n_samples, config)) * f32(config.fbinsize))


def ring_width(n_samples: int, config: PsaConfig = PsaConfig()) -> np.float32:
    """Curve(nbins, 0, ftsize).dx = (float)ftsize / nbins."""
    return f32(ftsize(n_samples, config)) / f32(ring_count(n_samples, config))


def rdf_bins(n_samples: int, config: PsaConfig = PsaConfig()) -> tuple[int, np.float32, np.float32]:
    """(nbins, maxdist, dx) of psa's radial distribution function: int(rbinsize * N) bins on [0, rrange / rnorm)."""
    nbins = int(f32(config.rbinsize) * f32(n_samples))
    maxdist = f32(config.rrange) / rnorm(n_samples)
    return nbins, maxdist, (maxdist - f32(0)) / f32(nbins) if nbins else f32("nan")


def check_psa_sizes(n_samples: int, config: PsaConfig) -> None:
    """Refuse settings that leave psa no ring (its anisotropy would divide by zero widths).

    No RDF bin (int(rbinsize * N) = 0, e.g. N < 8 with the default 0.125) is allowed: psa's
    RDF is then empty, and so is ours.
    """
    if ring_count(n_samples, config) < 1:
        raise InvalidArgument(f"psa's settings give int(ftsize * fbinsize) = int({ftsize(n_samples, config)} * "
                              f"{config.fbinsize:g}) = 0 rings at N = {n_samples}; raise frange or fbinsize")

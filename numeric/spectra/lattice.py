"""Fast exact sums F(omega) = sum_j exp(-2 pi i omega x_j) on lattices of frequencies.

Frequencies omega_i = a + k_i h + d_i, with k_i integers, a lattice (a, h) and small
residuals d_i, cost one finufft type-1 transform per run, whatever their number:

    F(omega_i) = e^{-pi i d_i} sum_p (-2 pi i d_i)^p / p!  G_p(k_i),
    G_p(k) = sum_j (x_j - 1/2)^p e^{-2 pi i a x_j} e^{-i k theta_j},  theta_j = 2 pi (h x_j mod 1),

the Taylor series of e^{-2 pi i d (x - 1/2)} (|2 pi d (x - 1/2)| <= pi |d|) cut where
its tail is below 1e-17 (one term when every d_i is 0).  The phases a x_j and h x_j
are reduced mod 1 exactly (``kernels.turns_from_parts``), and k is an integer, so
the phase stays exact whatever the size of omega: only finufft's requested
precision remains.  Two lattices are tried: the arithmetic progression the
frequencies form, if they do (a = a middle one, h = its step, d = the rounding
residual, formed exactly with error-free sums and products); otherwise the integers
(omega = m + d, m = rint(omega), d exact in [-1/2, 1/2]), in windows of nearby m.
Each lattice is used only where it costs less than the direct sum.
"""

from __future__ import annotations

import math

import numpy as np

from whitenoise_verify.numeric.spectra.phase import sample_parts, split, turns_from_parts
from whitenoise_verify.numeric.spectra.direct import direct_sums
from whitenoise_verify.numeric.spectra.plans import type1_plan

LATTICE_EPS = 1e-13
"""finufft's requested precision on the lattice paths (errors relative to sum |c_j| = N); a lattice of more
than about 2e2 modes asks for its rounding floor instead (``plans.achievable_eps``)."""
TAYLOR_TAIL = 1e-17
WINDOW_GAP = 64  # integer frequencies further apart than this start a new window
WINDOW_SPAN = 1 << 15  # the largest half-width one window may need: 22 terms x 2^16 modes x 16 B = 23 MiB
SPECTRUM_BYTES = 32 << 20  # the (runs, terms, modes) spectra held at once (and their gathered copy) stay below this
POINTS_PER_CHUNK = 1 << 15  # samples spread at once: the (terms, points) strengths stay below ~12 MiB

# Relative costs (measured on this machine, ns): direct exact sum per (sample, frequency);
# spreading per (sample, Taylor term); FFT per mode and term; fixed per run and term.
_DIRECT, _SPREAD, _MODE, _FIXED = 40.0, 25.0, 6.0, 4000.0


def taylor_terms(d_max: float) -> int:
    """Terms p = 0..P-1 so that the tail (pi d_max)^P / P! stays below TAYLOR_TAIL."""
    if d_max == 0:
        return 1
    x = math.pi * d_max
    terms, tail = 1, x
    while tail > TAYLOR_TAIL:
        terms += 1
        tail *= x / terms
    return terms


def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _two_product(a, b):
    p = a * b
    a_hi, a_lo = split(a)
    b_hi, b_lo = split(b)
    return p, ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo


def progression_residuals(omegas: np.ndarray, centre: int, step: float) -> np.ndarray:
    """d_i = omega_i - omega_centre - (i - centre) step, without losing the low bits."""
    k = np.arange(omegas.size, dtype=np.float64) - centre
    s, e1 = _two_sum(omegas, np.full_like(omegas, -omegas[centre]))
    p, e2 = _two_product(k, np.full_like(k, step))
    return (s - p) + (e1 - e2)


def _lattice_cost(count: int, n_samples: int, terms: int, span: int) -> tuple[float, float]:
    """(direct, lattice) cost of one run: the lattice pays per term, spreading and FFT."""
    modes = 2 * span + 1
    fft = 2 * modes * max(1.0, math.log2(2 * modes))
    return count * n_samples * _DIRECT, terms * (n_samples * _SPREAD + fft * _MODE / 4 + _FIXED)


def plan_lattices(omegas: np.ndarray, n_samples: int) -> tuple[list[tuple], np.ndarray]:
    """[(indices, a, h, k, d)] lattices worth a transform, and the indices left to the direct sum."""
    progression = _progression(omegas, n_samples)
    if progression is not None:
        return [progression], np.array([], dtype=np.intp)
    m = np.rint(omegas)
    d = omegas - m  # exact: omega and its nearest integer share their leading bits
    shift = d - d[0]
    if np.all(shift == np.rint(shift)):  # one fractional part for all (half-integers, say): one residual
        m, d = m + shift, np.full_like(d, d[0])
    order = np.argsort(m, kind="stable")
    sorted_m = m[order]
    cuts = np.flatnonzero(np.diff(sorted_m) > WINDOW_GAP) + 1
    lattices, rest = [], []
    for window in np.split(order, cuts):
        lattices_here = _window_lattices(window, m, d, n_samples)
        for item in lattices_here:
            if isinstance(item, tuple):
                lattices.append(item)
            else:
                rest.append(item)
    return lattices, np.array(sorted(np.concatenate(rest)) if rest else [], dtype=np.intp)


def _window_lattices(window: np.ndarray, m: np.ndarray, d: np.ndarray, n_samples: int) -> list:
    """Cut a window of nearby integers at WINDOW_SPAN; keep each part as a lattice if it pays."""
    out, start = [], 0
    while start < window.size:
        base = m[window[start]]
        stop = start + int(np.searchsorted(m[window[start:]] - base, WINDOW_SPAN, side="right"))
        part = window[start:stop]
        centre = m[part[part.size // 2]]
        k = m[part] - centre  # exact: within 2^20 of each other (Sterbenz for large m)
        span = int(np.max(np.abs(k)))
        terms = taylor_terms(float(np.max(np.abs(d[part]))))
        direct, lattice = _lattice_cost(part.size, n_samples, terms, span)
        out.append((part, float(centre), 1.0, k, d[part]) if lattice < direct else part)
        start = stop
    return out


def _progression(omegas: np.ndarray, n_samples: int):
    """(all, a, h, k, d) if the frequencies form an arithmetic progression up to rounding."""
    count = omegas.size
    if count < 3:
        return None
    step = (omegas[-1] - omegas[0]) / (count - 1)
    if not (0 < abs(step) < 1e290):
        return None
    centre = count // 2
    with np.errstate(over="ignore", invalid="ignore"):  # a progression near the float range's ends: NaN, refused below
        d = progression_residuals(omegas, centre, step)
    d_max = float(np.max(np.abs(d)))
    if not d_max <= 1e-6 * abs(step):
        return None
    k = np.arange(count, dtype=np.float64) - centre
    terms = taylor_terms(d_max)
    if terms * (2 * (count - centre) + 1) * 16 > SPECTRUM_BYTES:  # too long for one run's spectra: windows
        return None
    direct, lattice = _lattice_cost(count, n_samples, terms, count - centre)
    if lattice >= direct:
        return None
    return np.arange(count), float(omegas[centre]), float(step), k, d


def lattice_sums(samples: np.ndarray, a: float, h: float, k: np.ndarray, d: np.ndarray,
                 eps: float = LATTICE_EPS) -> np.ndarray:
    """F(a + k_i h + d_i) for each run: shape (runs, len(k)), complex."""
    runs, n_samples = samples.shape
    span = int(np.max(np.abs(k)))
    terms = taylor_terms(float(np.max(np.abs(d))))
    common = terms > 1 and bool(np.all(d == d[0]))
    if common:  # one residual for all (half-integers, say): fold it into the strengths, one term
        terms = 1
    plan = type1_plan((2 * span + 1,), eps, n_trans=terms)
    p = np.arange(terms)[:, None]  # Taylor orders
    factorial = np.array([math.factorial(i) for i in range(terms)], dtype=np.float64)[:, None]
    residual = np.zeros_like(d) if common else d
    coefficients = (-2j * np.pi * residual[None, :]) ** p / factorial
    coefficients *= np.exp(-1j * np.pi * residual)[None, :]
    index = (k + span).astype(np.intp)
    out = np.empty((runs, k.size), dtype=np.complex128)
    points = min(n_samples, POINTS_PER_CHUNK)
    rows = max(1, min(POINTS_PER_CHUNK // points, SPECTRUM_BYTES // (terms * (2 * span + 1) * 16)))
    for r0 in range(0, runs, rows):
        spectra = np.zeros((min(rows, runs - r0), terms, 2 * span + 1), dtype=np.complex128)
        for s in range(0, n_samples, points):
            x = samples[r0:r0 + rows, s:s + points]
            theta, strengths = _points_and_strengths(x, a, h, float(d[0]) if common else None, terms)
            for i in range(x.shape[0]):
                plan.setpts(theta[i])
                spectra[i] += plan.execute(strengths[i]).reshape(terms, -1)
        out[r0:r0 + rows] = np.einsum("pi,rpi->ri", coefficients, spectra[:, :, index])
    return out


def _points_and_strengths(x: np.ndarray, a: float, h: float, common: float | None, terms: int):
    """finufft's points 2 pi (h x mod 1) and strengths (x - 1/2)^p e^{-2 pi i a x}, for rows of samples."""
    parts = sample_parts(x)
    turns = turns_from_parts(np.full(x.shape, a), parts)
    if common is not None:
        turns = turns + turns_from_parts(np.full(x.shape, common), parts)
    theta = 2.0 * np.pi * turns_from_parts(np.full(x.shape, h), parts)
    strengths = np.empty(x.shape[:1] + (terms,) + x.shape[1:], dtype=np.complex128)
    strengths[:, 0] = np.exp(-2j * np.pi * turns)
    centred = x - 0.5
    for p in range(1, terms):
        strengths[:, p] = strengths[:, p - 1] * centred
    return theta, strengths


def fast_sums(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """F(omega) for each run, by lattices where they pay and the direct sum elsewhere."""
    runs, n_samples = samples.shape
    lattices, rest = plan_lattices(omegas, n_samples)
    out = np.empty((runs, omegas.size), dtype=np.complex128)
    for indices, a, h, k, d in lattices:
        out[:, indices] = lattice_sums(samples, a, h, k, d)
    if rest.size:
        out[:, rest] = direct_sums("complex", samples, omegas[rest])
    if basis == "real":  # sqrt 2 sum cos(2 pi omega x) = sqrt 2 Re F_complex(omega)
        return np.sqrt(2.0) * out.real
    return out

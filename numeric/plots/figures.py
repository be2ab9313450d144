"""Figures like the paper's: radial mean and anisotropy against frequency, and the threshold.

Monte Carlo points from the same kernels and seeded streams as the campaign, exact
curves from the closed forms through ``sympy.lambdify``; matplotlib's headless Agg
backend, labels in its mathtext (the Greek omega, N to infinity, plus-minus as math).
Every figure takes ``tick``, called once per unit of its work (``work_units``), for a
progress bar.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

from whitenoise_verify import derivations  # noqa: E402
from whitenoise_verify.derivations import N, omega  # noqa: E402

from whitenoise_verify.numeric.spectra.periodogram import periodogram  # noqa: E402
from whitenoise_verify.numeric.montecarlo.simulation import monte_carlo  # noqa: E402
from whitenoise_verify.numeric.streams import stream  # noqa: E402

SPECTRUM = dict(N=64, repetitions=400, omega_max=12.0, step=0.125)
RUNS_K = 10  # the document's K = 10 averaged periodograms
DOCUMENT_DB = {"complex": -10.0, "real": 10 * math.log10(0.2)}
_COLOURS = ("tab:blue", "tab:red")
_THRESHOLD_FREQUENCIES = (0.3, 2.7, 40.25)
_THRESHOLD_COUNTS = (1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024)


def _nothing(n: int = 1) -> None:
    """The default ``tick``: no progress bar."""


def run_counts(runs_k: int) -> tuple[int, ...]:
    """The K shown: one periodogram, and K averaged (just one when K = 1)."""
    return (1,) if runs_k == 1 else (1, runs_k)


def _curve(expr: sp.Expr, n_samples: int):
    f = sp.lambdify(omega, expr.subs(N, n_samples), modules="numpy")
    return lambda w: np.broadcast_to(f(w), np.shape(w)).astype(float)


def _spectrum_points(basis: str, runs_k: int, omegas: np.ndarray, seed: int,
                     n: int) -> tuple[np.ndarray, np.ndarray]:
    """Radial mean and anisotropy at each omega over repetitions of K averaged periodograms."""
    reps = SPECTRUM["repetitions"]
    rng = stream(seed, 2, n, runs_k)
    averaged = periodogram(basis, rng.random((reps * runs_k, n)), omegas).reshape(reps, runs_k, -1).mean(axis=1)
    mean = averaged.mean(axis=0)
    return mean, averaged.var(axis=0, ddof=1) / mean**2


def spectrum_figure(seed: int = 0, n_samples: int | None = None, runs_k: int = RUNS_K, tick=_nothing):
    """Radial mean and anisotropy against omega, both bases, K = 1 and K averaged periodograms of N points."""
    n = SPECTRUM["N"] if n_samples is None else n_samples
    omegas = np.arange(SPECTRUM["step"], SPECTRUM["omega_max"] + 1e-9, SPECTRUM["step"])
    fine = np.linspace(SPECTRUM["step"], SPECTRUM["omega_max"], 2000)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, basis in enumerate(derivations.BASES):
        mean_curve = _curve(derivations.mean_power(basis), n)
        ax_mean, ax_aniso = axes[0, col], axes[1, col]
        for k, colour in zip(run_counts(runs_k), _COLOURS):
            mean, aniso = _spectrum_points(basis, k, omegas, seed, n)
            aniso_curve = _curve(derivations.anisotropy(basis, k), n)
            ax_mean.plot(omegas, mean, "o", ms=2.5, alpha=0.7, label=f"Monte Carlo, $K = {k}$", color=colour)
            ax_aniso.plot(omegas, 10 * np.log10(aniso), "o", ms=2.5, alpha=0.7, label=f"Monte Carlo, $K = {k}$",
                          color=colour)
            ax_aniso.plot(fine, 10 * np.log10(aniso_curve(fine)), "-", lw=1, label=f"exact, $K = {k}$", color=colour)
            tick()
        ax_mean.plot(fine, mean_curve(fine), "k-", lw=1, label=r"exact $\mathbb{E}[P(\omega)]$")
        ax_mean.axhline(1.0, color="gray", ls="--", lw=1, label="1.0 line")
        ax_mean.set_yscale("log")
        ax_aniso.axhline(DOCUMENT_DB[basis], color="gray", ls="--", lw=1,
                         label=f"document: {DOCUMENT_DB[basis]:.0f} dB at $K = 10$")
        for ax in (ax_mean, ax_aniso):
            ax.axvspan(0, 2, color="orange", alpha=0.08, label="residual terms matter" if ax is ax_mean else None)
            ax.grid(alpha=0.3)
        ax_mean.set_title(f"{basis} basis")
        ax_mean.set_ylabel(r"radial mean $\mathbb{E}[P(\omega)]$")
        ax_aniso.set_ylabel("anisotropy (dB)")
        ax_aniso.set_xlabel(r"frequency $\omega$")
        ax_mean.legend(fontsize=7, loc="upper right")
        ax_aniso.legend(fontsize=7, loc="lower right")
    fig.suptitle("White noise: radial mean and anisotropy, Monte Carlo on the exact curves", fontsize=12)
    shown = " and ".join(f"$K = {k}$" for k in run_counts(runs_k))
    fig.text(0.5, 0.005, f"$N = {n}$ samples, {shown} averaged periodograms, {SPECTRUM['repetitions']} "
                         f"repetitions per point, seed {seed}; frequencies in steps of {SPECTRUM['step']}",
             ha="center", fontsize=8)
    return fig


def threshold_figure(seed: int = 0, epsilons=(0.1, 0.01), tick=_nothing):
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    counts = np.array(_THRESHOLD_COUNTS)
    for frequency, color in zip(_THRESHOLD_FREQUENCIES, ("tab:blue", "tab:green", "tab:red")):
        exact = [float(derivations.mean_power("complex").subs({N: int(k), omega: frequency})) for k in counts]
        left.plot(counts, exact, "-", color=color, lw=1, label=rf"exact, $\omega = {frequency}$")
        points = []
        for k in counts:
            points.append(monte_carlo("complex", int(k), [frequency], 4000, seed=seed))
            tick()
        left.errorbar(counts, [p.mean[0] for p in points], yerr=[3 * p.mean_se[0] for p in points], fmt="o",
                      ms=3, color=color, label=rf"Monte Carlo ($\pm 3$ SE), $\omega = {frequency}$")
    left.axhline(1.0, color="gray", ls="--", lw=1, label=r"document: $\mathbb{E}[P] = 1$")
    left.set(xscale="log", yscale="log", xlabel="samples $N$", ylabel=r"$\mathbb{E}[P(\omega)]$, complex basis",
             title=r"$\mathbb{E}[P]$ at non-integer $\omega$ grows with $N$")
    left.legend(fontsize=7)
    grid = np.logspace(0, 5, 200)
    for basis, style in (("complex", "-"), ("real", "--")):
        bound = derivations.residual_threshold(basis, "R")
        for eps, color in zip(epsilons, ("tab:purple", "tab:orange")):
            f = sp.lambdify(N, bound.subs(derivations.epsilon, eps), modules="numpy")
            right.plot(grid, np.broadcast_to(f(grid), grid.shape), style, color=color,
                       label=rf"{basis} basis, $\varepsilon = {eps}$")
    right.set(xscale="log", yscale="log", xlabel="samples $N$", ylabel=r"$\omega^*$ (sufficiently large $\omega$)",
              title=r"$|\mathbb{E}[P] - 1| \leq \varepsilon$ for every $|\omega| \geq \omega^*$")
    right.legend(fontsize=7)
    for ax in (left, right):
        ax.grid(alpha=0.3, which="both")
    fig.text(0.5, -0.02, f"left: 4000 runs per point, seed {seed}; right: the closed-form threshold "
                         f"from residual_threshold(basis, 'R')", ha="center", fontsize=8)
    fig.tight_layout()
    return fig


FIGURE_NAMES = ("radial-mean-anisotropy", "sufficiently-large-omega", "sphere-per-degree", "torus-rings")


def work_units(runs_k: int = RUNS_K) -> int:
    """How many times ``figures`` calls ``tick``: one per curve, Monte Carlo point set or ring set."""
    return 2 * len(run_counts(runs_k)) + len(_THRESHOLD_FREQUENCIES) * len(_THRESHOLD_COUNTS) + 1 + 2


def figures(seed: int = 0, n_samples: int | None = None, runs_k: int = RUNS_K, tick=_nothing):
    """(name, matplotlib figure) for each figure, drawn in turn.

    ``n_samples`` and ``runs_k`` are the N and K of the spectrum, sphere and torus figures
    (None: each figure's own N, 64 for the spectrum and the torus, 16 for the sphere).
    """
    yield FIGURE_NAMES[0], spectrum_figure(seed, n_samples, runs_k, tick)
    yield FIGURE_NAMES[1], threshold_figure(seed, tick=tick)
    sphere_n = {} if n_samples is None else {"n_samples": n_samples}
    yield FIGURE_NAMES[2], sphere_figure(seed, runs_k=runs_k, tick=tick, **sphere_n)
    torus_n = {} if n_samples is None else {"n_samples": n_samples}
    yield FIGURE_NAMES[3], torus_figure(seed, runs_k=runs_k, tick=tick, **torus_n)


def sphere_figure(seed: int = 0, degrees=tuple(range(1, 9)), n_samples: int = 16, runs_k: int = RUNS_K,
                  repetitions: int = 400, tick=_nothing):
    """Per degree l: radial mean and anisotropy of K averaged periodograms on the sphere."""
    from whitenoise_verify.numeric.pointsets.sphere import degree_rings

    rings = degree_rings(degrees, n_samples, runs_k, repetitions, seed)
    tick()
    exact_db = [10 * np.log10(r.expected_variance) for r in rings]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    left.errorbar(degrees, [r.mean for r in rings], yerr=[3 * r.mean_se for r in rings], fmt="o",
                  label=r"Monte Carlo ($\pm 3$ SE)")
    left.axhline(1.0, color="gray", ls="--", lw=1, label="exact: 1.0")
    left.set(xlabel="degree $l$", ylabel="radial mean over $m$", title="Sphere: radial mean per degree")
    db_se = [10 / np.log(10) * 3 * r.ring_variance_se / r.ring_variance for r in rings]
    right.errorbar(degrees, [r.anisotropy_db for r in rings], yerr=db_se, fmt="o",
                   label=r"Monte Carlo ($\pm 3$ SE of the ring variance)")
    right.plot(degrees, exact_db, "k_", ms=14, mew=2, label="exact (modes' covariances included)")
    right.axhline(10 * math.log10(0.2), color="gray", ls="--", lw=1, label=r"$-7$ dB (general theorem, $N \to \infty$)")
    right.set(xlabel="degree $l$", ylabel="anisotropy (dB)", title=f"Sphere: anisotropy per degree, $K = {runs_k}$")
    for ax in (left, right):
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.text(0.5, -0.02, f"real spherical harmonics $Y_{{lm}}$, $N = {n_samples}$ uniform points, $K = {runs_k}$, "
                         f"{repetitions} repetitions, seed {seed}", ha="center", fontsize=8)
    fig.tight_layout()
    return fig


def torus_figure(seed: int = 0, n_samples: int = 64, runs_k: int = RUNS_K, repetitions: int = 1000, radius: int = 12,
                 tick=_nothing):
    """Per ring of integer frequency vectors on the torus: radial mean and anisotropy, both bases."""
    from whitenoise_verify.numeric.pointsets.torus import RING_BASES, measure_rings

    rings = tuple((float(r), 1.0) for r in range(1, radius + 1))
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    levels = {"complex": -10.0, "cos-cos": 10 * math.log10(0.2)}
    for basis, color in zip(RING_BASES, ("tab:blue", "tab:red")):
        measured = measure_rings(basis, n_samples, runs_k, repetitions, rings, seed)
        tick()
        radii = [r for r, _ in rings]
        left.errorbar(radii, [m.mean for m in measured], yerr=[3 * m.mean_se for m in measured], fmt="o",
                      color=color, label=rf"{basis}: Monte Carlo ($\pm 3$ SE)")
        db = [m.anisotropy_db for m in measured]
        db_se = [10 / np.log(10) * 3 * m.ring_variance_se / m.ring_variance for m in measured]
        right.errorbar(radii, db, yerr=db_se, fmt="o", color=color, label=rf"{basis}: Monte Carlo ($\pm 3$ SE)")
        right.plot(radii, [10 * np.log10(m.expected_variance) for m in measured], "_", color="k", ms=14, mew=2)
        right.axhline(levels[basis], color=color, ls="--", lw=1, label=f"document's level {levels[basis]:.0f} dB")
    right.plot([], [], "k_", ms=14, mew=2, label="exact (repeats and covariances counted)")
    left.axhline(1.0, color="gray", ls="--", lw=1, label="exact: 1.0")
    left.set(xlabel=r"ring: $r \leq |k| < r + 1$", ylabel="radial mean", title="Torus: radial mean per ring")
    right.set(xlabel=r"ring: $r \leq |k| < r + 1$", ylabel="anisotropy (dB)",
              title=f"Torus: anisotropy per ring, $K = {runs_k}$")
    for ax in (left, right):
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.text(0.5, -0.02, f"$N = {n_samples}$ uniform points on $[0, 1]^2$, $K = {runs_k}$ averaged periodograms, "
                         f"{repetitions} repetitions, seed {seed}; DC excluded, $k$ and $-k$ both in each ring",
             ha="center", fontsize=8)
    fig.tight_layout()
    return fig

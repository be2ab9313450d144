"""Pictures of a user's point sets the way psa users read them, with exact white noise beside.

Per ring (torus) or degree (sphere): the radial mean with the exact white-noise
expectation and its +-2 sigma band (sigma = the exact SD of the ring mean, from the
covariances), and the anisotropy with the exact expectation of white noise and a band
holding the central 95.4 % (+-2 sigma) of seeded white-noise simulations through the
same pipeline (the anisotropy's own variance needs eighth moments, which are not
derived).  On the torus also the K-averaged periodogram as an image, log scale, DC marked.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from whitenoise_verify.numeric.streams import stream  # noqa: E402

BAND_PERCENTILES = (2.275, 97.725)  # the normal +-2 sigma probability content


def _db(variance, mean):
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.asarray(variance, dtype=float) / np.asarray(mean, dtype=float) ** 2
        return np.where(ratio > 1e-24, 10 * np.log10(np.where(ratio > 0, ratio, 1.0)), np.nan)


def white_torus_band(basis: str, n_samples: int, runs_k: int, layout, sets: int, seed: int = 0) -> np.ndarray:
    """Per ring, the (low, high) percentiles of the anisotropy in dB over ``sets`` simulations of K white-noise sets.

    Stream key (10, 0, N, K): see ``streams``.  Shape (2, rings).
    """
    from whitenoise_verify.numeric.pointsets.torus import averaged_periodogram, grid_radius, ring_moments

    rng = stream(seed, 10, 0, n_samples, runs_k)
    k_max = grid_radius(layout)
    values = np.empty((sets, layout.count))
    for s in range(sets):
        # a band from a few dozen simulations needs no 1e-12 transform: 1e-6 is 2.5x faster
        grid = averaged_periodogram(basis, rng.random((runs_k, n_samples, 2)), k_max, eps=1e-6)
        _, _, means, variances = ring_moments(grid, layout)
        values[s] = _db(variances, means)
    band = np.full((2, layout.count), np.nan)
    defined = np.isfinite(values).any(axis=0)  # rings with no vectors, or no variance (N = 1), have no band
    if defined.any():
        band[:, defined] = np.nanpercentile(values[:, defined], BAND_PERCENTILES, axis=0)
    return band


def white_sphere_band(n_samples: int, runs_k: int, lmax: int, sets: int, seed: int = 0,
                      per_mode: bool = False) -> np.ndarray:
    """As ``white_torus_band`` per degree l = 1 .. lmax (stream key (10, 2, N, K)).

    The anisotropy is the Haar (basis-independent) one, or with ``per_mode`` the fixed
    harmonics' variance over m.
    """
    from whitenoise_verify.numeric.pointsets.eigenspaces import haar_band
    from whitenoise_verify.numeric.pointsets.sphere import degree_coefficients

    rng = stream(seed, 10, 2, n_samples, runs_k)
    values = np.empty((sets, lmax))
    for s in range(sets):
        u = rng.random((2, runs_k, n_samples))
        z, azimuth = 2.0 * u[0] - 1.0, 2.0 * np.pi * u[1]
        r = np.sqrt(1.0 - z * z)
        a = degree_coefficients(np.stack([r * np.cos(azimuth), r * np.sin(azimuth), z], axis=-1), lmax)
        start = 0
        for l in range(1, lmax + 1):
            block = a[:, start:start + 2 * l + 1]
            start += 2 * l + 1
            p = (block**2).mean(axis=0)
            variance = p.var(ddof=1) if per_mode else haar_band(block, [np.arange(2 * l + 1)])[1]
            values[s, l - 1] = _db(variance, p.mean())
    return np.percentile(values, BAND_PERCENTILES, axis=0)


def _panels(x, xlabel, mean, white_mean, white_sd, aniso_db, white_db, band, title, log=False):
    """The two panels; ``log`` puts the radial mean on a logarithmic axis (values <= 0 left out: gaps)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    white_mean, white_sd = np.asarray(white_mean, dtype=float), np.asarray(white_sd, dtype=float)
    mean = np.asarray(mean, dtype=float)
    low = white_mean - 2 * white_sd
    if log:
        top.set_yscale("log")
        mean = np.where(mean > 0, mean, np.nan)
        low = np.where(low > 0, low, np.nan)
    top.fill_between(x, low, white_mean + 2 * white_sd, step="mid", color="0.8",
                     label=r"white noise: exact $\mathbb{E} \pm 2\sigma$ (exact)")
    top.step(x, white_mean, where="mid", color="0.3", lw=1, label=r"white noise: exact $\mathbb{E}$")
    top.plot(x, mean, "o-", ms=3, lw=0.8, color="tab:blue", label="these point sets")
    top.set_ylabel("radial mean")
    top.set_title(title, fontsize=10)
    top.legend(fontsize=8)
    bottom.fill_between(x, band[0], band[1], step="mid", color="0.8",
                        label=r"white noise: central 95.4 % ($\pm 2\sigma$) of simulations")
    bottom.step(x, white_db, where="mid", color="0.3", lw=1,
                label=r"white noise: exact $\mathbb{E}[s^2] / \mathbb{E}[\mathrm{mean}]^2$")
    bottom.plot(x, aniso_db, "o-", ms=3, lw=0.8, color="tab:red", label="these point sets")
    bottom.set_ylabel("anisotropy (dB)")
    bottom.set_xlabel(xlabel)
    bottom.legend(fontsize=8)
    return fig, top, bottom


def _none_to_nan(values):
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def torus_rings_figure(rows, band, n_samples: int, runs_k: int, basis: str, layout, log: bool = False):
    """Radial mean and anisotropy per ring at the ring centres, integer wavenumbers below, psa's units on top.

    The ring holding k = 0 (psa's ring 0, where P(0) = N) is written in a box instead of
    drawn: on the same axis it would flatten every other ring.  Rings without power
    (round-off level) have no anisotropy: a gap, and a note in the lower panel.
    """
    title = (f"$K = {runs_k}$ sets of $N = {n_samples}$, {basis} basis, "
             f"{'psa' if layout.name == 'psa' else 'width ' + str(layout.width)} rings")
    dc_ring = rows[0] if layout.include_dc and layout.start == 0 else None
    if dc_ring is not None:
        rows, band = rows[1:], band[:, 1:]
    x = np.array([(r.r_low + r.r_high) / 2 for r in rows])
    fig, top, bottom = _panels(
        x, "ring centre $|k|$ (integer wavenumbers)", _none_to_nan(r.radial_mean for r in rows),
        _none_to_nan(r.white_radial_mean for r in rows), _none_to_nan(r.white_radial_mean_sd for r in rows),
        _none_to_nan(r.anisotropy_db for r in rows), _none_to_nan(r.white_anisotropy_db for r in rows), band, title,
        log)
    silent = sum(r.no_power for r in rows)
    if silent:
        bottom.text(0.01, 0.03, f"{silent} ring{'s' if silent != 1 else ''} with power at round-off level: no "
                    f"anisotropy (gaps)", transform=bottom.transAxes, fontsize=8, bbox=dict(fc="white", ec="0.6"))
    if dc_ring is not None:
        shown = lambda v, f: "none" if v is None else format(v, f)  # noqa: E731
        top.text(0.99, 0.03, f"ring ${dc_ring.r_low:g} \\leq |k| < {dc_ring.r_high:g}$ (holds $k = 0$, $P(0) = N$):\n"
                 f"radial mean {shown(dc_ring.radial_mean, '.4g')} (white {shown(dc_ring.white_radial_mean, '.4g')}), "
                 f"anisotropy {shown(dc_ring.anisotropy_db, '.2f')} dB "
                 f"(white {shown(dc_ring.white_anisotropy_db, '.2f')})",
                 transform=top.transAxes, ha="right", fontsize=8, bbox=dict(fc="white", ec="0.6"))
    scale = 2 / np.sqrt(n_samples)
    secondary = top.secondary_xaxis("top", functions=(lambda k: k * scale, lambda f: f / scale))
    secondary.set_xlabel(r"psa's frequency $|k| \cdot 2/\sqrt{N}$")
    fig.tight_layout()
    return fig


def periodogram_image(grid: np.ndarray, n_samples: int, runs_k: int, basis: str, layout):
    """The K-averaged periodogram over the integer wavevectors, log colour scale, k = 0 marked."""
    k_max = (grid.shape[0] - 1) // 2
    low, high = -k_max, k_max
    if layout.name == "psa":  # psa's grid: kx, ky in [-ftsize, ftsize - 1]
        grid, high = grid[:-1, :-1], k_max - 1
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    others = np.delete(grid.ravel(), (-low) * grid.shape[1] + (-low))  # every value but P(0) = N
    positive = others[others > 0]
    floor = max(positive.min(), 1e-3 * positive.max()) if positive.size else 1e-3
    top = positive.max() if positive.size else 1.0
    image = ax.imshow(np.clip(grid, floor, top).T, origin="lower", cmap="magma", norm=LogNorm(vmin=floor, vmax=top),
                      extent=(low - 0.5, high + 0.5, low - 0.5, high + 0.5), interpolation="nearest")
    ax.plot([0], [0], marker="o", mfc="none", mec="cyan", ms=9, mew=1.5,
            label=f"$k = 0$: $P = N = {n_samples}$ (off the colour scale)")
    ax.set_xlabel("$k_x$")
    ax.set_ylabel("$k_y$")
    ax.set_title(f"$K$-averaged periodogram, $K = {runs_k}$, $N = {n_samples}$, {basis} basis", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(image, ax=ax, label="$P(k)$ (log scale)")
    fig.tight_layout()
    return fig


def sphere_rings_figure(rows, n_samples: int, runs_k: int, band_sets: int = 64, seed: int = 0, log: bool = False,
                        per_mode: bool = False):
    """Per degree: the radial mean, and the anisotropy (Haar, basis-independent; or ``per_mode``, the fixed harmonics')."""
    lmax = len(rows)
    band = white_sphere_band(n_samples, runs_k, lmax, band_sets, seed, per_mode)
    x = np.array([r.l for r in rows], dtype=float)
    aniso = (r.per_mode_anisotropy_db if per_mode else r.anisotropy_db for r in rows)
    white = (r.white_per_mode_anisotropy_db if per_mode else r.white_anisotropy_db for r in rows)
    which = "per mode of the z-axis harmonics (depends on the basis)" if per_mode else "Haar, basis-independent"
    fig, top, bottom = _panels(
        x, "degree $l$", [r.radial_mean for r in rows], [r.white_radial_mean for r in rows],
        [r.white_radial_mean_sd for r in rows], _none_to_nan(aniso), _none_to_nan(white), band,
        f"$K = {runs_k}$ sets of $N = {n_samples}$ on the sphere, per degree; anisotropy {which}", log)
    fig.tight_layout()
    return fig

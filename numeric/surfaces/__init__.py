"""Spectra on triangle meshes: the P1 eigenbasis, the exact white-noise reference per band, its check.

``mesh`` checks a mesh, builds its operators and eigenbasis (libigl, scipy: the
``surfaces`` extra, imported when used) and locates points; ``bands`` integrates the
exact fourth moments and gives each band's measurement and reference; ``checks`` is
the Monte Carlo check of that reference (``surface-rings --check``).
"""

from whitenoise_verify.numeric.surfaces.bands import measure_bands, reference
from whitenoise_verify.numeric.surfaces.mesh import check_mesh, eigenbasis

__all__ = ["check_mesh", "eigenbasis", "measure_bands", "reference"]

"""Users' point sets: files in psa's and other formats, rings on the torus, degrees on the sphere.

``pointfiles`` reads and writes the files with one error style; ``rings`` holds the
ring layouts (psa's, in its single precision, and the document's, with exact edges) and the
unbiased-variance expectation; ``torus`` and ``sphere`` measure K point sets per ring or
degree and give the exact white-noise reference beside each value; ``psa_config``,
``psa_statistics`` and ``psa_reference`` are psa's settings, its statistics and their
white-noise references; ``eigenspaces`` the basis-independent (Haar) band variance.
"""

from whitenoise_verify.numeric.pointsets.rings import psa_layout, width_layout
from whitenoise_verify.numeric.pointsets.sphere import measure_degrees
from whitenoise_verify.numeric.pointsets.torus import measure_layout

__all__ = ["measure_degrees", "measure_layout", "psa_layout", "width_layout"]

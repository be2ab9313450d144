"""whitenoise-verify: the white-noise radial mean and anisotropy derivation, checked two ways.

One import name, a room per capability:

``whitenoise_verify.derivations``  the document's derivation rebuilt in SymPy, its claims and verdicts (SymPy only)
``whitenoise_verify.numeric``      periodograms, the Monte Carlo campaign, point sets, surfaces
``whitenoise_verify.commands``     the command line, ``whitenoise-verify``
``whitenoise_verify.io``           atomic file writes and the exit codes (standard library only)
"""

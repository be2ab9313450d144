"""The command line of whitenoise-verify: it only composes ``derivations`` and ``numeric``."""

"""Sphinx configuration of the whitenoise-verify docs: MyST Markdown pages, the furo theme, autodoc.

Build (warnings are errors, as in CI):  python -m sphinx -W --keep-going -b html docs docs/_build/html
"""

from importlib import metadata

project = "whitenoise-verify"
author = "the whitenoise-verify authors"
copyright = "2026, the whitenoise-verify authors"
try:
    release = metadata.version("whitenoise-verify")
except metadata.PackageNotFoundError:  # building from a checkout that is not installed
    release = "unknown"
version = release

extensions = [
    "myst_parser",           # the pages are Markdown (MyST)
    "sphinx.ext.autodoc",    # the API reference from the docstrings
    "sphinx.ext.napoleon",   # numpydoc-style sections (Parameters, Returns, Examples)
    "sphinx.ext.mathjax",
]
source_suffix = {".md": "markdown"}
# Only the pages: the images beside them are files the pages (and README.md) link to.
exclude_patterns = ["_build", "README.md"]
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3  # so that [text](page.md#a-heading) links resolve

napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False}

html_theme = "furo"
html_title = f"whitenoise-verify {release}"
html_static_path: list[str] = []

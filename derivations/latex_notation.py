"""The notation of every snippet, as one style file: whitenoise-verify.sty.

The printer (``latex``) writes these macros instead of their expansions, so that a
paper that says ``\\usepackage{whitenoise-verify}`` can ``\\input`` any snippet, and
``derivation.tex`` carries the same definitions in its preamble.  Macros a paper is
likely to have already (``\\sinc``, ``\\Var``, ``\\E``) are only provided, never
redefined; the package's own start with ``\\wv``.
"""

from __future__ import annotations

STYLE_NAME = "whitenoise-verify"

PROVIDED = (
    (r"\sinc", 0, r"\operatorname{sinc}"),
    (r"\Var", 0, r"\operatorname{Var}"),
    (r"\E", 0, r"\mathbb{E}"),
)
"""(macro, arguments, definition): defined unless the paper defines them first."""

OWN = (
    # s_k = sinc(k pi omega); the optional argument names the frequency component on the torus.
    (r"\wvs", r"[2][]", r"\ifx\relax#1\relax s_{#2}\else{s_{#2}^{(#1)}}\fi"),
    (r"\wvsfull", r"[2][]", r"\sinc(#2\pi\ifx\relax#1\relax\omega\else\omega_{#1}\fi)"),
    # the basis of a quantity: \wvbasis{c} complex, {r} real, {cc} the torus' cos-cos product
    (r"\wvbasis", r"[1]", r"^{\mathrm{#1}}"),
    (r"\wvrem", "", r"\Delta_{\mathrm{rem}}"),
    (r"\wvnotation", "", r"where $s_k = \sinc(k\pi\omega) = \sin(k\pi\omega)/(k\pi\omega)$, with $s_k = 1$ at "
                         r"$\omega = 0$ (on the torus $s_k^{(i)} = \sinc(k\pi\omega_i)$)"),
)
"""(macro, argument spec, definition): the package's own notation."""


def definitions() -> str:
    """The macro definitions, for a preamble (between \\makeatletter and \\makeatother if need be)."""
    lines = [r"\providecommand{" + name + "}{" + body + "}" for name, _, body in PROVIDED]
    lines += [r"\newcommand{" + name + "}" + spec + "{" + body + "}" for name, spec, body in OWN]
    return "\n".join(lines) + "\n"


def style_file(version: str) -> str:
    """whitenoise-verify.sty: amsmath, amssymb, longtable and array, the notation, an option to write s_k in full.

    ``\\usepackage[sinc]{whitenoise-verify}`` prints sinc(k pi omega) wherever a snippet
    has s_k.
    """
    return "\n".join([
        r"\NeedsTeXFormat{LaTeX2e}",
        rf"\ProvidesPackage{{{STYLE_NAME}}}[2026/01/01 v{version} notation of whitenoise-verify's snippets]",
        r"\RequirePackage{amsmath}",
        r"\RequirePackage{amssymb}",
        r"\RequirePackage{longtable}",  # verdicts.tex
        r"\RequirePackage{array}",
        r"\newif\ifwv@full\wv@fullfalse",
        r"\DeclareOption{sinc}{\wv@fulltrue}",
        r"\ProcessOptions\relax",
        definitions().rstrip("\n"),
        r"\ifwv@full\let\wvs\wvsfull\fi",
        r"\endinput",
        "",
    ])

"""Plain prose with formulas in it ("fails at omega = 3/10, N = 4", "S_m ~ 3") as LaTeX.

The words stay text; every stretch that is mathematics (symbols, numbers with an
operator or a symbol beside them, relations, brackets around them) becomes one
inline formula.  What the verdicts, the sets and the claims' conditions say is
written for the terminal; this is how the PDF and the snippets show it.

>>> latex_prose("fails at omega = 3/10, N = 4: left side 2.6823")
'fails at $\\\\omega = 3/10, N = 4$: left side 2.6823'
>>> latex_prose("S_m ~ 3 and R_m = 1")
'$S_m \\\\sim 3$ and $R_m = 1$'
"""

from __future__ import annotations

import re

_SYMBOLS = {
    "omega": r"\omega", "epsilon": r"\varepsilon", "kappa": r"\kappa", "lambda": r"\lambda", "pi": r"\pi",
    "oo": r"\infty", "Z": r"\mathbb{Z}", "Delta_rem": r"\wvrem", "Var": r"\Var", "E": r"\E", "sinc": r"\sinc",
    "sin": r"\sin", "cos": r"\cos", "exp": r"\exp", "log": r"\log", "log10": r"\log_{10}", "sqrt": r"\sqrt",
}
_LETTERS = set("NKmnqrjkxifFPRSsBCDLMTUVWXYZ")
"""Single letters that are symbols in this suite's prose (the article "a" never is)."""

_OPERATORS = {
    "->": r"\to", "!=": r"\neq", "<=": r"\leq", ">=": r"\geq", "+-": r"\pm", "~": r"\sim", "...": r"\dots",
    "*": r"\,", "=": "=", "<": "<", ">": ">", "+": "+", "-": "-", "/": "/", "^": "^", "|": "|", ",": ",",
    "(": "(", ")": ")", "[": "[", "]": "]", "{": r"\{", "}": r"\}",
}
_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<word>i\.i\.d\.|\d+[A-Za-z]+\b|[A-Za-z]+'[a-z]*)
  | (?P<number>\d+(?:\.\d+)?(?:e[+-]?\d+)?j?(?![A-Za-z]))
  | (?P<name>[A-Za-z]+(?:_[A-Za-z0-9]+|_\{[^}]*\})?(?:\[[A-Za-z]\])?)
  | (?P<operator>->|!=|<=|>=|\+-|\.\.\.|[~*=<>+\-/^|,()\[\]{}])
  | (?P<other>.)
""", re.VERBOSE)
_TEXT_ESCAPES = {c: "\\" + c for c in "#$%&_{}"} | {"~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
                                                   "\\": r"\textbackslash{}", "<": r"\textless{}",
                                                   ">": r"\textgreater{}", "|": r"\textbar{}"}


def _is_symbol(word: str) -> bool:
    head = re.split(r"[_\[]", word)[0]
    return word in _SYMBOLS or head in _SYMBOLS or (len(head) == 1 and head in _LETTERS)


def _tokens(value: str) -> list[tuple[str, str]]:
    return [(m.lastgroup, m.group()) for m in _TOKEN.finditer(value)]


def _math_kind(kind: str, token: str) -> str | None:
    """'core' for a symbol or number, 'joint' for what may sit inside a formula, None for words."""
    if kind == "number":
        return "core"
    if kind == "name":
        return "core" if _is_symbol(token) else None
    if kind in ("word", "other") and token in (_OPEN_QUOTE, _CLOSE_QUOTE):
        return None
    if kind == "operator":
        return "joint"
    if kind == "space":
        return "space"
    return None


def _runs(tokens):
    """Split the tokens into ('text', tokens) and ('math', tokens) stretches."""
    out, current, kind_now = [], [], "text"
    for kind, token in tokens:
        role = _math_kind(kind, token)
        wanted = "text" if role is None else ("math" if role == "core" or kind_now == "math" else "text")
        if role == "joint" and kind_now == "text" and token in "-(|[~+-":
            wanted = "math"  # an operator can open a formula: -27.2, (0.89 - 0.45j), +-0.5
        if wanted != kind_now and current:
            out.append((kind_now, current))
            current = []
        kind_now = wanted
        current.append((kind, token))
    if current:
        out.append((kind_now, current))
    return _trimmed(out)


def _balanced(tokens) -> bool:
    depth = 0
    for _, t in tokens:
        depth += t in "([{" and len(t) == 1
        depth -= t in ")]}" and len(t) == 1
        if depth < 0:
            return False
    return depth == 0


def _unmatched(tokens) -> int | None:
    """The index of the first bracket without its partner in these tokens, or None."""
    opened = []
    for i, (kind, t) in enumerate(tokens):
        if kind != "operator":
            continue
        if t in "([{":
            opened.append(i)
        elif t in ")]}":
            if not opened:
                return i
            opened.pop()
    return opened[0] if opened else None


def _split_unmatched(runs):
    """A bracket whose partner lies outside a formula is text: the formula is cut there."""
    out = []
    for kind, tokens in runs:
        while kind == "math" and (i := _unmatched(tokens)) is not None:
            out += [("math", tokens[:i]), ("text", [tokens[i]])]
            tokens = tokens[i + 1:]
        out.append((kind, tokens))
    return [(k, t) for k, t in out if t]


def _trimmed(runs):
    """A formula ends on a symbol, a number or a closing bracket; its other edges go back to the text."""
    out = []
    for kind, tokens in _split_unmatched(runs):
        if kind == "text":
            out.append([kind, tokens])
            continue
        head, body, tail = [], list(tokens), []
        while body and (body[-1][0] == "space" or (body[-1][1] in ",=+-*/^<>~|(" and body[-1][0] == "operator")
                        or (body[-1][1] in ")]}" and not _balanced(body))):
            tail.insert(0, body.pop())
        while body and (body[0][0] == "space" or (body[0][1] in ")]},=" and body[0][0] == "operator")
                        or (body[0][1] in "([{" and not _balanced(body))):
            head.append(body.pop(0))
        cores = [t for k, t in body if k in ("number", "name")]
        plain_number = len(cores) == 1 and all(k != "name" for k, _ in body) and not body[0][1].startswith("-") \
            and not any(t in _OPERATORS and t not in ",()" for k, t in body if k == "operator")
        if not body or plain_number:
            out.append(["text", head + body + tail])
            continue
        out += [["text", head], ["math", body], ["text", tail]]
    merged = []
    for kind, tokens in out:
        if merged and merged[-1][0] == kind:
            merged[-1][1] += tokens
        elif tokens:
            merged.append([kind, list(tokens)])
    return merged


def _symbol_latex(word: str) -> str:
    name, _, sub = word.partition("_")
    index = ""
    if "[" in word:  # E[P] read as one name by the tokenizer
        name, _, rest = word.partition("[")
        index = "[" + rest
    if word in _SYMBOLS and _SYMBOLS[word]:
        return _SYMBOLS[word]
    head = _SYMBOLS.get(name) or name
    if sub:
        sub = sub.strip("{}")
        head += "_{" + (_SYMBOLS.get(sub) or sub) + "}" if len(sub) > 1 else "_" + sub
    return head + index


def _math(tokens) -> str:
    pieces, previous = [], None
    for kind, token in tokens:
        if kind == "space":
            pieces.append(" ")
            continue
        if kind == "number":
            text = token[:-1] + r"\,i" if token.endswith("j") else token
        elif kind == "name":
            text = _symbol_latex(token)
            if previous == "number" and pieces and pieces[-1] == " ":
                pieces.pop()  # "2 omega" is the product 2omega
        else:
            text = _OPERATORS.get(token, token)
        pieces.append(text)
        previous = kind
    return "$" + "".join(pieces).strip() + "$"


_OPEN_QUOTE, _CLOSE_QUOTE = "\x01", "\x02"


def _text(tokens) -> str:
    text = "".join("".join(_TEXT_ESCAPES.get(c, c) for c in token) for _, token in tokens)
    return text.replace(_OPEN_QUOTE, "``").replace(_CLOSE_QUOTE, "''")


def _quotes(value: str) -> str:
    """Paired double quotes as TeX's opening and closing quotes (marked, so a formula between them is no matter)."""
    return re.sub(r'"([^"]*)"', lambda m: _OPEN_QUOTE + m.group(1) + _CLOSE_QUOTE, value)


def latex_prose(value: str) -> str:
    """value as LaTeX: its words as text, its formulas as inline math."""
    runs = _runs(_tokens(_quotes(value)))
    return "".join(_math(tokens) if kind == "math" else _text(tokens) for kind, tokens in runs)

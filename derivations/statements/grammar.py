"""Reading a user's statement: a small LALR grammar, plain text and LaTeX spellings alike.

Nothing here evaluates text.  The text is bounded (length, nesting) and checked for
balanced delimiters before lark sees it; lark turns it into a parse tree of tokens,
and ``vocabulary`` builds SymPy objects from that tree through a whitelist of names.

The grammar reads both spellings of the same vocabulary: ``sinc(pi*omega)^2`` and
``\\mathrm{sinc}^2(\\pi\\omega)``, ``E[P^2]`` and ``\\mathbb{E}\\left[P^2(\\omega)\\right]``,
``(N-1)/N`` and ``\\frac{N-1}{N}``.  SymPy's own LaTeX parser (lark backend, SymPy 1.14)
was tried first and is not used: it has no ``\\pi``, no ``\\left[``, rejects
``(N-1) f(x)``, and returns unresolved ambiguity trees for ``\\sin(x)^2`` and ``f(x)``.
"""

from __future__ import annotations

import re
from functools import cache

import lark

from whitenoise_verify.derivations.errors import InvalidArgument

MAX_LENGTH = 1000  # characters: the document's longest statement is under 200
MAX_DEPTH = 30  # nested (), [], {}: enough for any formula a person writes
MAX_NUMBER_DIGITS = 30
MAX_TREE_DEPTH = 100  # operations nested in operations: bounds the SymPy object built from the tree

GRAMMAR = r"""
start: sum EQUALS sum

?sum: term
    | sum PLUS term     -> add
    | sum MINUS term    -> sub
?term: signed
    | term MUL signed   -> mul
    | term DIV signed   -> div
    | term power        -> mul
?signed: power
    | MINUS signed      -> neg
    | PLUS signed       -> pos
?power: atom
    | atom POW signed   -> pow
?atom: NUMBER           -> number
    | NAME              -> name
    | LPAR sum RPAR     -> group
    | LBRACE sum RBRACE -> group
    | FRAC LBRACE sum RBRACE LBRACE sum RBRACE -> frac
    | FUNC LPAR sum RPAR              -> call
    | FUNC LBRACE sum RBRACE          -> call
    | FUNC POW atom LPAR sum RPAR     -> call_power
    | FUNC POW atom LBRACE sum RBRACE -> call_power
    | EXPECT LBRACK moment RBRACK     -> expect
    | VAR LBRACK moment RBRACK        -> variance
    | VAR LPAR moment RPAR            -> variance
    | VAR moment                      -> variance
    | PARTIAL LPAR sum RPAR           -> partial
    | PARTIAL POW atom                -> partial

moment: P
    | P frequency
    | P POW atom
    | P frequency POW atom
    | P POW atom frequency
frequency: LPAR NAME RPAR
    | LPAR NAME COMMA NAME RPAR

EQUALS: "="
PLUS: "+"
MINUS: "-"
POW.3: /\^|\*\*/
MUL.2: /\*|\\cdot(?![A-Za-z])|\\times(?![A-Za-z])/
DIV: "/"
COMMA: ","
LPAR.2: /\\left\s*\(|\\bigl\s*\(|\(/
RPAR.2: /\\right\s*\)|\\bigr\s*\)|\)/
LBRACK.2: /\\left\s*\[|\[/
RBRACK.2: /\\right\s*\]|\]/
LBRACE: "{"
RBRACE: "}"
NUMBER: /([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?/
FRAC.3: /\\[dt]?frac(?![A-Za-z])/
FUNC.3: /\\(operatorname|mathrm|text|mathit)\{(sinc|sin|cos|exp|sqrt|log)\}|(\\log_\{?10\}?|\\(sin|cos|exp|sqrt|log|ln)|sinc|sin|cos|exp|sqrt|log10|log|ln)(?![A-Za-z0-9_])/
EXPECT.3: /\\(mathbb|mathrm|operatorname|mathsf)\{E\}|E(?![A-Za-z0-9_])/
VAR.3: /\\(operatorname|mathrm|text)\{Var\}|Var(?![A-Za-z0-9_])/
P.3: /P(?![A-Za-z0-9_])/
PARTIAL.3: /[RS](_m|_\{m\})?(?![A-Za-z0-9_])/
NAME: /\\?[A-Za-z][A-Za-z0-9]*(_(\{\\?[A-Za-z0-9]+\}|\\?[A-Za-z0-9]+))?/

%ignore /\s+/
%ignore /\\[,;:! ]/
"""

_OPEN, _CLOSE = "([{", ")]}"


@cache
def parser() -> lark.Lark:
    return lark.Lark(GRAMMAR, parser="lalr", lexer="basic", maybe_placeholders=False)


def check_bounds(text: object) -> str:
    """Refuse, before any parsing, what is not a short string with balanced, shallow delimiters."""
    if not isinstance(text, str):
        raise InvalidArgument(f"statement={text!r} must be a string")
    if len(text) > MAX_LENGTH:
        raise InvalidArgument(f"statement of {len(text)} characters is too long; at most {MAX_LENGTH} are read")
    stack: list[tuple[str, int]] = []
    for column, char in enumerate(text, start=1):
        if char in _OPEN:
            stack.append((char, column))
            if len(stack) > MAX_DEPTH:
                raise InvalidArgument(f"statement nests brackets deeper than {MAX_DEPTH} (column {column})")
        elif char in _CLOSE:
            if not stack:
                raise InvalidArgument(f"unbalanced brace: {char!r} at column {column} closes nothing")
            opened, at = stack.pop()
            if _OPEN.index(opened) != _CLOSE.index(char):
                raise InvalidArgument(f"unbalanced brace: {opened!r} at column {at} is closed by {char!r} "
                                      f"at column {column}")
    if stack:
        opened, at = stack[-1]
        raise InvalidArgument(f"unbalanced brace: {opened!r} at column {at} is never closed")
    return text


# The suite's own LaTeX (derivations.latex) marks a quantity's basis with ^{\mathrm{c}} (complex),
# ^{\mathrm{r}} (real), ^{\mathrm{t}} (torus) and prints A_r^{\mathrm{c}}(K=10): fixed spellings,
# rewritten before parsing so that what the suite prints reads back.
_BASIS_MARK = re.compile(r"\^\{\\mathrm\{([crt])\}\}")
_SUITE_ANISOTROPY = re.compile(r"A_r(?:\^\{\\mathrm\{([crt])\}\})?\(K=(K|[0-9]{1,9})\)")


def suite_marks(text: str) -> tuple[str, set[str]]:
    """The text without the suite's basis marks, and the marks found ('c', 'r', 't')."""
    marks = set(_BASIS_MARK.findall(text)) | {m for m, _ in _SUITE_ANISOTROPY.findall(text) if m}
    text = _SUITE_ANISOTROPY.sub(lambda m: f"A_{{{m.group(2)}}}", text)
    return _BASIS_MARK.sub("", text), marks


def _short(text: str, width: int = 60) -> str:
    return repr(text if len(text) <= width else text[: width - 3] + "...")


def parse_tree(text: str) -> lark.Tree:
    """The parse tree of a bounded statement; a one-line InvalidArgument on anything unreadable."""
    check_bounds(text)
    equals = text.count("=")
    if equals != 1:
        what = "no '='" if equals == 0 else f"{equals} '=' signs"
        raise InvalidArgument(f"statement {_short(text)} has {what}; write one equation LEFT = RIGHT")
    try:
        tree = parser().parse(text)
    except lark.exceptions.UnexpectedCharacters as error:
        raise InvalidArgument(f"cannot read the statement at column {error.column}: "
                              f"unexpected character {text[error.pos_in_stream]!r}") from None
    except lark.exceptions.UnexpectedEOF:
        raise InvalidArgument("the statement ends too early") from None
    except lark.exceptions.UnexpectedToken as error:
        token = error.token
        if token.type == "$END":
            raise InvalidArgument("the statement ends too early") from None
        raise InvalidArgument(f"cannot read the statement at column {token.column}: "
                              f"unexpected {str(token)!r}") from None
    if _depth(tree) > MAX_TREE_DEPTH:
        raise InvalidArgument(f"statement nests operations deeper than {MAX_TREE_DEPTH}")
    _refuse_numbers_side_by_side(tree)
    return tree


def _refuse_numbers_side_by_side(tree: lark.Tree) -> None:
    """A product written without '*' whose second factor starts with a number ('3 4', '2 pi 3') is refused:
    implicit multiplication read '3 4' as 12 silently.  A number first ('2 N', '2(N-1)') is a product."""
    for node in tree.iter_subtrees():
        if node.data != "mul" or any(isinstance(c, lark.Token) and c.type == "MUL" for c in node.children):
            continue
        first = node.children[-1]
        while isinstance(first, lark.Tree):
            first = first.children[0]
        if isinstance(first, lark.Token) and first.type == "NUMBER":
            raise InvalidArgument(f"cannot read the statement at column {first.column}: the number {str(first)!r} "
                                  f"follows a factor without an operator; write '*' between numbers (3*4), "
                                  f"a number before a name (2 N)")


def _depth(tree: lark.Tree) -> int:
    """The parse tree's depth, found without recursion (the tree may be deep: that is what is checked)."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in node.children if isinstance(child, lark.Tree))
    return deepest

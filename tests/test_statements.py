"""Users' statements: read by the grammar, built through the whitelist, never evaluated."""

import builtins

import pytest
import sympy as sp

from whitenoise_verify.derivations import InvalidArgument, N, omega
from whitenoise_verify.derivations.claims.notation import COMPLEX, REAL, A_r, E_P, E_P2, R_m, Var_P
from whitenoise_verify.derivations.model import K, n
from whitenoise_verify.derivations.statements import (MAX_DEPTH, MAX_LENGTH, Context, as_text, statement_of,
    user_claim)
from whitenoise_verify.derivations.statements.grammar import parser
from whitenoise_verify.derivations.statements.vocabulary import DELTA_R, TORUS_COMPLEX
from whitenoise_verify.derivations.torus import omega1, omega2

COMPLEX_BASIS, REAL_BASIS, TORUS = Context("complex"), Context("real"), Context("complex", torus=True)


@pytest.mark.parametrize("text, context, lhs, rhs", [
    ("Var[P] = 1 - 1/N", COMPLEX_BASIS, Var_P(COMPLEX), 1 - 1 / N),
    (r"\operatorname{Var}[P(\omega)] = 2 - \frac{3}{2N}", REAL_BASIS, Var_P(REAL), 2 - sp.Rational(3, 2) / N),
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2", COMPLEX_BASIS, E_P(COMPLEX), 1 + (N - 1) * sp.sinc(sp.pi * omega) ** 2),
    ("A_K = (1 - 1/N)/K", COMPLEX_BASIS, A_r(COMPLEX, K), (1 - 1 / N) / K),
    ("R(n) = R(n-1) + 1/N", COMPLEX_BASIS, R_m(n), R_m(n - 1) + 1 / N),
    ("Delta_R = 2*(N-1)*sin(pi*omega)^2/(N*pi^2*omega^2)", REAL_BASIS, DELTA_R,
     2 * (N - 1) * sp.sin(sp.pi * omega) ** 2 / (N * sp.pi**2 * omega**2)),
    ("10*log10(A_10) = -7", REAL_BASIS, 10 * sp.log(A_r(REAL, 10)) / sp.log(10), -7),
    ("E[P(w1, w2)] = 1 + sinc(pi*w1)^2", TORUS, E_P(TORUS_COMPLEX), 1 + sp.sinc(sp.pi * omega1) ** 2),
    ("Var[P] = w_2", TORUS, Var_P(TORUS_COMPLEX), omega2),
    ("E[P^2] = 0.25", COMPLEX_BASIS, E_P2(COMPLEX), sp.Rational(1, 4)),
])
def test_the_issue_examples_read_as_typed_references(text, context, lhs, rhs):
    statement = statement_of(text, context)
    assert (statement.lhs, sp.simplify(statement.rhs - rhs)) == (lhs, 0)


@pytest.mark.parametrize("plain, latex", [
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2", r"\mathbb{E}\left[P(\omega)\right] = 1 + (N-1) \cdot \mathrm{sinc}^2(\pi\omega)"),
    ("E[P^2] = 2 - 1/N", r"\mathbb{E}[P^2(\omega)] = 2 - \frac{1}{N}"),
    ("Var[P] = sqrt(N)*cos(pi*w)", r"\operatorname{Var}P(\omega) = \sqrt{N}\,\cos\left(\pi \omega\right)"),
    ("R(N-1) = S(n)", r"R_m^{N-1} = S^{n}"),
    ("Delta_S = exp(-N)", r"\Delta_{S} = \exp(-N)"),
    ("E[P] = 2*N*(N-1)", r"\mathbb{E}[P] = 2N(N-1)"),
])
def test_latex_and_plain_spellings_read_the_same(plain, latex):
    assert statement_of(plain, COMPLEX_BASIS) == statement_of(latex, COMPLEX_BASIS)


@pytest.mark.parametrize("text", [
    "Var[P] = 1 - 1/N", "E[P] = 1 + (N-1)*sinc(pi*omega)^2", "A_K = (1 - 1/N)/K", "R(n) = R(n-1) + 1/N",
    "10*log10(A_10) = -7", "Delta_R = 2*(N-1)*sin(pi*omega)^2/(N*pi^2*omega^2)", "E[P^2] = -N^-2 + 3/2",
])
def test_the_statement_as_understood_reads_back_to_the_same_statement(text):
    statement = statement_of(text, COMPLEX_BASIS)
    assert statement_of(as_text(statement), COMPLEX_BASIS) == statement


def test_scientific_notation_is_one_number_and_e_alone_is_euler_s():
    # 1e-3 once read as 1 * e - 3 by implicit multiplication: 1/1000 and 2 e are typed in as references.
    read = {text: statement_of(f"E[P] = {text}", COMPLEX_BASIS).rhs for text in
            ["1e-3", "2*1e-3", "2.5E2", "2e", "2 e^2", "1e-3 + e", ".5e+1"]}
    assert read == {"1e-3": sp.Rational(1, 1000), "2*1e-3": sp.Rational(1, 500), "2.5E2": 250, "2e": 2 * sp.E,
                    "2 e^2": 2 * sp.E**2, "1e-3 + e": sp.Rational(1, 1000) + sp.E, ".5e+1": 5}
    for text in ["1e301", "1e-99999", "1e" + "9" * 40]:
        with pytest.raises(InvalidArgument, match="exponent must be within [+]-300"):
            statement_of(f"E[P] = {text}", COMPLEX_BASIS)


def test_precedence_is_the_usual_one():
    assert statement_of("-N^2 = 2^-1*3", COMPLEX_BASIS) == sp.Eq(-(N**2), sp.Rational(3, 2), evaluate=False)
    assert statement_of("2**3**2 = N/2N", COMPLEX_BASIS) == sp.Eq(512, N**2 / 2, evaluate=False)


@pytest.mark.parametrize("text, message", [
    ("__import__('os').system('touch X') = 1", "unexpected character '_'"),
    ("__import__('os').system('touch X')", "has no '='"),
    ("lambda: 0 = 1", "unexpected character ':'"),
    ("lambda: 0", "has no '='"),
    ("N.real = 1", "unexpected character '.'"),
    ("E[P] = N.__class__", "unexpected character '.'"),
    ("foo(N) = 1", "unknown name 'foo'"),
    (r"\foo{N} = 1", r"unknown name '\\\\foo'"),
    ("E[P] = 1 + {N", "unbalanced brace: '{' at column 12 is never closed"),
    ("E[P] = (N]", r"unbalanced brace: '\(' at column 8 is closed by '\]'"),
    ("E[P] = N)", "closes nothing"),
    ("E[P] = 1 = 2", "2 '=' signs"),
    ("E[P] = w1", "w1 is a torus frequency: add --torus"),
    ("E[P] = 1/0", "divides by zero"),
    ("E[P] = 10^10^10", "too large"),
    ("E[P] = 1" + "0" * 40, "more than 30 digits"),
    ("R(omega) = 1", "must count sample terms"),
    ("E[P(x)] = 1", "unknown name 'x'"),
    ("E[P^3] = 1", r"only E\[P\] and E\[P\^2\]"),
    ("E[P] = P", "unexpected 'P'"),
    ("E[P] =", "ends too early"),
    ("E[P] = 3 4", "the number '4' follows a factor without an operator"),  # was read as 12
    ("E[P] = 2 pi 3", "the number '3' follows"),
    ("E[P] = N 2", "the number '2' follows"),
])
def test_bad_statements_are_one_line_errors(text, message):
    with pytest.raises(InvalidArgument, match=message) as error:
        statement_of(text, COMPLEX_BASIS)
    assert "\n" not in str(error.value)


def test_the_error_for_an_unknown_name_lists_the_vocabulary():
    with pytest.raises(InvalidArgument) as error:
        statement_of("E[P] = x", COMPLEX_BASIS)
    assert all(word in str(error.value) for word in ("'x'", "Var[P]", "Delta_R", "A_K", "sinc", "omega"))


@pytest.mark.parametrize("text, context, message", [
    ("Delta_R = 0", TORUS, "1D quantity"),
    ("E[P] = omega", TORUS, "on the torus the frequencies are w1, w2"),
    ("R(n) = 0", TORUS, "not defined with --torus"),
    ("A_K = 0", TORUS, "1D quantity"),
    ("E[P] = 1", Context("cos-cos"), "add --torus"),
    ("E[P] = 1", Context("real", torus=True), "not a torus basis"),
    ("E[P(w1)] = 1", TORUS, r"P is taken at the frequency \(omega_1, omega_2\)"),
])
def test_a_quantity_with_the_wrong_basis_is_refused(text, context, message):
    with pytest.raises(InvalidArgument, match=message):
        statement_of(text, context)


def test_length_and_depth_are_bounded_before_parsing():
    with pytest.raises(InvalidArgument, match="too long"):
        statement_of("N" * 10**6 + " = 1", COMPLEX_BASIS)
    deep = "(" * MAX_DEPTH + "N" + ")" * MAX_DEPTH
    assert statement_of(f"E[P] = {deep[1:-1]}", COMPLEX_BASIS).rhs == N  # E[P] adds one level: [ ]
    with pytest.raises(InvalidArgument, match="deeper than"):
        statement_of(f"E[P] = ({deep})", COMPLEX_BASIS)
    assert MAX_LENGTH >= 200  # the document's longest statement fits
    with pytest.raises(InvalidArgument, match="nests operations deeper than"):
        statement_of("N^" * 300 + "N = 1", COMPLEX_BASIS)
    assert statement_of(" + ".join(["N"] * 40) + " = 1", COMPLEX_BASIS).lhs == 40 * N


def test_reading_never_evaluates_text(monkeypatch):
    parser()  # the grammar is compiled once, before the watch starts

    def refuse(*args, **kwargs):
        raise AssertionError(f"eval/exec called with {args!r}")

    monkeypatch.setattr(builtins, "eval", refuse)
    monkeypatch.setattr(builtins, "exec", refuse)
    monkeypatch.setattr(sp, "sympify", refuse)
    monkeypatch.setattr(sp.parsing.sympy_parser, "parse_expr", refuse)
    for text in ("E[P] = 1 + (N-1)*sinc(pi*omega)^2", r"\operatorname{Var}[P(\omega)] = 2 - \frac{3}{2N}",
                 "A_10 = 0.25*sqrt(2)", "R(n) = R(n-1) + 1/N"):
        statement_of(text, REAL_BASIS)
    with pytest.raises(InvalidArgument):
        statement_of("__import__('os').system('touch X') = 1", REAL_BASIS)


def test_a_user_claim_is_a_claim_of_the_suite():
    from whitenoise_verify.derivations.verdicts import EXACT, Claim, check

    claim = user_claim("E[P] = 1 + (N-1)*sinc(pi*omega)^2", "complex")
    assert isinstance(claim, Claim) and (claim.id, claim.equation, claim.section) == ("user", "user", "user")
    assert check(claim).verdict == EXACT
    # a negative control: the same statement with the wrong sign is not exact
    assert check(user_claim("E[P] = 1 - (N-1)*sinc(pi*omega)^2", "complex")).verdict != EXACT


# --- reading back what the suite prints, plain text and LaTeX: two routes to the same statement ---

from hypothesis import given, settings, strategies as st  # noqa: E402

from whitenoise_verify.derivations.latex import DocumentPrinter  # noqa: E402

_LEAVES = st.sampled_from([N, K, omega, sp.pi, n, sp.Integer(2), sp.Integer(-3), sp.Rational(1, 4),
                           E_P(COMPLEX), E_P2(COMPLEX), Var_P(COMPLEX), R_m(n - 1), R_m(N), DELTA_R,
                           A_r(COMPLEX, K), A_r(COMPLEX, 10)])
_UNARY = [sp.sinc, sp.sin, sp.cos, sp.exp, sp.sqrt, lambda a: -a, lambda a: a**2, lambda a: 1 / a]
_BINARY = [lambda a, b: a + b, lambda a, b: a - b, lambda a, b: a * b, lambda a, b: a / b]


def _expressions():
    return st.recursive(
        _LEAVES,
        lambda inner: st.one_of(
            st.tuples(st.sampled_from(_UNARY), inner).map(lambda t: t[0](t[1])),
            st.tuples(st.sampled_from(_BINARY), inner, inner).map(lambda t: t[0](t[1], t[2])),
        ),
        max_leaves=6,
    ).filter(lambda e: not e.has(sp.zoo, sp.nan) and e.is_number is not True)


def _same(a, b) -> bool:
    return a == b or sp.simplify(a - b) == 0


@settings(max_examples=60, deadline=None, derandomize=True)
@given(_expressions(), _expressions())
def test_plain_text_the_suite_prints_reads_back(lhs, rhs):
    statement = sp.Eq(lhs, rhs, evaluate=False)
    read = statement_of(as_text(statement), COMPLEX_BASIS)
    assert _same(read.lhs, lhs) and _same(read.rhs, rhs), as_text(statement)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(_expressions(), _expressions())
def test_latex_the_suite_prints_reads_back(lhs, rhs):
    printer = DocumentPrinter()
    text = f"{printer.doprint(lhs)} = {printer.doprint(rhs)}"
    read = statement_of(text, COMPLEX_BASIS)
    assert _same(read.lhs, lhs) and _same(read.rhs, rhs), text


def test_the_document_claims_in_the_vocabulary_read_back_from_their_latex():
    from whitenoise_verify.derivations.claims import claims

    printer, read = DocumentPrinter(), 0
    for claim in claims():
        if claim.id in ("eq7", "eq8", "eq11", "eq12", "eq18", "eq19", "runs_K10_real", "runs_K10_complex_dB",
                        "runs_inverse_K_complex", "base_R1_real", "eq16_mean"):
            basis = "real" if REAL in claim.statement.atoms(sp.Symbol) else "complex"
            text = f"{printer.doprint(claim.statement.lhs)} = {printer.doprint(claim.statement.rhs)}"
            assert statement_of(text, Context(basis)) == claim.statement, claim.id
            read += 1
    assert read == 11
    with pytest.raises(InvalidArgument, match="marks the real basis"):
        statement_of(r"\mathbb{E}\left[P(\omega)\right]^{\mathrm{r}} = 1", COMPLEX_BASIS)


@pytest.mark.parametrize("latex", [
    r"\frac{3}{2N}", r"2 - \frac{3}{2 N}", r"\left(1 + N\right) \cdot 2", r"\sqrt{N}", r"\frac{N-1}{N}",
    r"2^{-1} \cdot N^{3}", r"\sin^{2}(K \omega)", r"\exp(-N)", r"\frac{\cos(\omega)}{K n}", r"(N-1)(N-2)",
])
def test_latex_reads_as_sympys_own_latex_parser_reads_it(latex):
    """An independent reading: SymPy's LaTeX parser (lark backend) on what both grammars cover."""
    from sympy.parsing.latex import parse_latex

    theirs = parse_latex(f"y = {latex}", backend="lark").rhs
    names = {s: {"N": N, "K": K, "n": n, "omega": omega}[s.name] for s in theirs.free_symbols}
    ours = statement_of(f"E[P] = {latex}", COMPLEX_BASIS).rhs
    assert sp.simplify(theirs.subs(names) - ours) == 0


def test_a_number_before_a_factor_is_a_product_written_without_an_operator():
    for text, right in (("E[P] = 2 N", 2 * N), ("E[P] = 2(N-1)", 2 * N - 2), ("E[P] = (N-1)(1/2)", (N - 1) / 2),
                        ("E[P] = 3*4", 12)):
        assert sp.expand(statement_of(text, COMPLEX_BASIS).rhs - right) == 0, text

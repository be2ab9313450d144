"""Fuzzing the statement reader and the point-file readers (Hypothesis, derandomized): whatever they are given,
they end as the command line may end, exit 0, 1, 2 or 3, within a time bound, and never with a bug (exit 4).

In-process the readers may return or raise InvalidArgument (exit 2) and nothing else; through ``main`` the
code must be 0, 1, 2 or 3.  An alarm turns a hang into a failure.  The chunked point reader is also held to its
own line-by-line path: both read every generated file to the same points or the same one-line error.
"""

import io
import signal
from contextlib import contextmanager, redirect_stderr, redirect_stdout

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from limits import ran_past, stretched

from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.statements import user_claim
from whitenoise_verify.numeric.pointsets import pointfiles

BOUND_SECONDS = 30


@contextmanager
def captured():
    """stdout and stderr of one example (capsys is not reset between Hypothesis examples)."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        yield out, err


@contextmanager
def bounded(seconds: int = BOUND_SECONDS):
    """A wall bound on one example, stretched by the load (tests/limits.py)."""
    bound = max(1, round(stretched(seconds)))

    def expire(signum, frame):
        raise TimeoutError(ran_past("the example", bound))

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(bound)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


# --- statements ----------------------------------------------------------------------------------------

NUMBERS = st.one_of(st.integers(0, 100).map(str), st.integers(0, 10**40).map(str),
                    st.sampled_from(["0.25", "1e5", "10^9", "10^29", "2^14000", "10^9999", "3/2", ".5", "١٢", "²"]))
ATOMS = st.one_of(NUMBERS, st.sampled_from(["N", "n", "K", "omega", "w", "pi", "e", "\\omega", "\\pi", "w1", "x",
                                            "E[P]", "E[P^2]", "Var[P]", "R(n)", "S(N-1)", "Delta_R", "A_10",
                                            "\\mathbb{E}[P]", "P"]))
FUNCTIONS = st.sampled_from(["sinc", "sin", "cos", "exp", "sqrt", "log", "log10", "\\sin", "eval", "__import__"])
OPERATORS = st.sampled_from(["+", "-", "*", "/", "^", "**", " "])


def expressions(depth: int = 3):
    if depth == 0:
        return ATOMS
    inner = expressions(depth - 1)
    return st.one_of(
        ATOMS,
        st.tuples(inner, OPERATORS, inner).map(lambda t: f"{t[0]} {t[1]} {t[2]}"),
        st.tuples(FUNCTIONS, inner).map(lambda t: f"{t[0]}({t[1]})"),
        inner.map(lambda e: f"({e})"),
        st.tuples(inner, NUMBERS).map(lambda t: f"({t[0]})^{t[1]}"),
    )


STATEMENTS = st.one_of(
    st.tuples(expressions(), expressions()).map(lambda t: f"{t[0]} = {t[1]}"),
    st.text(max_size=80),
    st.text(alphabet="()[]{}=+-*/^.0123456789 Nomegapisincexp\\", max_size=120),
)


@settings(max_examples=300)
@given(text=STATEMENTS, basis=st.sampled_from(["complex", "real"]), torus=st.booleans())
def test_reading_any_statement_returns_a_claim_or_one_invalid_argument(text, basis, torus):
    with bounded():
        try:
            user_claim(text, basis="cos-cos" if torus and basis == "real" else basis, torus=torus)
        except InvalidArgument as error:
            assert "\n" not in str(error)


PLAUSIBLE_ATOMS = st.one_of(st.integers(0, 9).map(str), st.sampled_from(
    ["N", "omega", "pi", "E[P]", "E[P^2]", "Var[P]", "1/N", "sinc(pi*omega)", "sinc(2*pi*omega)", "cos(pi*omega)",
     "sin(pi*omega/2)", "exp(omega)", "N^2", "omega^3", "2^N"]))


def plausible(depth: int = 2):
    """Statements in the vocabulary: these reach the checker itself."""
    if depth == 0:
        return PLAUSIBLE_ATOMS
    inner = plausible(depth - 1)
    return st.one_of(PLAUSIBLE_ATOMS, st.tuples(inner, st.sampled_from(["+", "-", "*", "/"]), inner).map(
        lambda t: f"({t[0]}) {t[1]} ({t[2]})"), inner.map(lambda e: f"({e})^2"))


@settings(max_examples=12)
@given(text=st.one_of(st.tuples(plausible(), plausible()).map(lambda t: f"{t[0]} = {t[1]}"),
                      st.tuples(expressions(2), expressions(2)).map(lambda t: f"{t[0]} = {t[1]}")))
@example("0 = e").via("Euler's e, once exit 4 in derivations/zeros.py")
@example("E[P] = e^2").via("e^k, which SymPy keeps as exp(k)")
@example("E[P] = exp(710)").via("beyond float64")
def test_checking_any_statement_ends_0_1_2_or_3_never_4(text):
    with bounded(120), captured() as (_, stderr):
        code = main(["check", text, "--time-limit", "60"])
    err = stderr.getvalue()
    assert code in (0, 1, 2, 3), err
    assert "Traceback" not in err


# --- point files ----------------------------------------------------------------------------------------

VALID = st.floats(0, 1, exclude_max=True).map(repr)
TOKENS = st.one_of(
    VALID, VALID, VALID,
    st.floats(allow_nan=False, allow_infinity=False, min_value=-2, max_value=2).map(lambda v: f"{v:.17g}"),
    st.integers(-5, 5).map(str),
    st.sampled_from(["nan", "inf", "-Infinity", "1e400", "1e", "--1", "1.2.3", "0x10", "1_0", "²", "０.5", "١",
                     "1" * 50, "", "#", "x,y", "3", ".", "+.5", "5.", "1E-3"]),
)
SEPARATORS = st.sampled_from([" ", "  ", "\t", ",", ", ", " ,"])
ENDS = st.sampled_from(["\n", "\r\n", "\r"])


@st.composite
def point_files(draw):
    columns = draw(st.sampled_from([2, 3]))
    width = st.sampled_from([columns, columns, columns, 1, 4]) if draw(st.booleans()) else st.just(columns)
    lines = draw(st.lists(width.flatmap(lambda k: st.lists(TOKENS, min_size=k, max_size=k)), max_size=40))
    separator, end = draw(SEPARATORS), draw(ENDS)
    body = [separator.join(line) + (draw(st.sampled_from(["", "", " # note"]))) for line in lines]
    if draw(st.booleans()):
        body.insert(0, str(draw(st.integers(0, 50))))
    text = end.join(body) + draw(st.sampled_from([end, ""]))
    encoding = draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16", "latin-1"]))
    data = text.encode(encoding, errors="replace")
    if draw(st.integers(0, 9)) == 0:
        position = draw(st.integers(0, len(data)))
        data = data[:position] + draw(st.binary(max_size=8)) + data[position:]
    return columns, data


def _read(path, columns):
    reader = {2: pointfiles.read_plane_points, 3: pointfiles.read_space_points}[columns]
    try:
        return ("points", reader(path).points)
    except InvalidArgument as error:
        assert "\n" not in str(error)
        return ("error", str(error))


@settings(max_examples=300)
@given(case=point_files(), chunk=st.sampled_from([16, 64, 1 << 20]))
def test_reading_any_point_file_returns_points_or_one_invalid_argument_and_the_paths_agree(tmp_path_factory, case,
                                                                                           chunk):
    columns, data = case
    path = tmp_path_factory.mktemp("fuzz") / "p.txt"
    path.write_bytes(data)
    patch = pytest.MonkeyPatch()
    try:
        with bounded():
            patch.setattr(pointfiles, "CHUNK_BYTES", chunk)
            chunked = _read(path, columns)
            patch.setattr(pointfiles._Text, "fast", lambda self, chunk, first_line: False)
            line_by_line = _read(path, columns)
    finally:
        patch.undo()
    assert chunked[0] == line_by_line[0]
    if chunked[0] == "points":
        assert np.array_equal(chunked[1], line_by_line[1])
    else:
        assert chunked[1] == line_by_line[1]


@settings(max_examples=10)
@given(case=point_files())
def test_the_rings_commands_on_any_point_file_end_0_or_2_never_4(tmp_path_factory, case):
    columns, data = case
    path = tmp_path_factory.mktemp("fuzzcli") / "p.txt"
    path.write_bytes(data)
    with bounded(120), captured() as (_, stderr):
        code = main(["torus-rings", str(path), "--json", "--rings", "3"] if columns == 2
                    else ["sphere-rings", str(path), "--json", "--lmax", "4"])
    err = stderr.getvalue()
    assert code in (0, 2) and "Traceback" not in err, err

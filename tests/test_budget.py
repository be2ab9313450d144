"""Statements that are work bombs are refused before the checker starts, naming the term and the limit; within
the limits, the checker runs under a wall-clock and memory guard whose overrun is one line and exit 3."""

import os
import signal
import subprocess
import sys
import time

import pytest

from limits import Deadline, communicate

from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations import InvalidArgument
from whitenoise_verify.derivations.claims import claims
from whitenoise_verify.derivations.statements import budget, user_claim

BOMBS = [  # the statement, words of the one-line refusal (each names the term and the limit)
    ("E[P] = N^(10^9)", "the power N^1000000000 has exponent 1000000000; |exponent| <= 64"),
    ("E[P] = N^N^N^N", "the term N^(N^(N^N)) nests 3 transcendental functions; at most 2"),
    ("E[P] = 2^(10^9 N)", "has 1000000000 in its exponent; numbers in a symbolic exponent are limited to 64"),
    ("E[P] = (N+1)^10000", "the power (N + 1)^10000 has exponent 10000"),
    ("E[P] = sinc(10^9 pi omega)", "has the rate 1000000000 in omega"),
    ("E[P] = sinc(10^29 pi omega)", "has the rate 100000000000000000000000000000 in omega"),
    ("E[P] = exp(exp(exp(exp(omega))))", "the term exp(exp(exp(omega))) nests 3 transcendental functions"),
    ("E[P] = sin(exp(exp(exp(omega))))", "nests 3 transcendental functions"),
    ("E[P] = omega^(10^9)", "the power omega^1000000000 has exponent 1000000000"),
    ("E[P] = sinc(pi omega)^(10^9)", "the power sinc(pi*omega)^1000000000 has exponent 1000000000"),
    ("E[P] = 2^14000", "the power 2^14000 is too large: about 4215 digits; numbers are limited to 300 digits"),
    ("E[P] = 10^9999", "the power 10^9999 is too large: about 10000 digits"),
    ("E[P] = (2 N)^(10^9)", "has exponent 1000000000"),
    ("E[P] = ((((3 N)^64)^64)^64)^64", "would build exponents or numbers beyond the limits"),
    ("E[P] = (N + 1)^65", "has exponent 65; |exponent| <= 64"),
    ("E[P] = sin(pi omega/15)*sin(pi omega/16)", "reach Q = 240"),
    ("E[P] = sinc(65 pi omega)", "has the rate 65 in omega"),
    ("E[P] = sinc(pi omega/65)", "has the rate 1/65 in omega"),
    ("E[P] = (1 + N + omega + sinc(pi omega))^40", "expands to about 1.23e+04 terms; the limit is 1000"),
    ("E[P]^64 = 1", "the term E[P]^64 has degree 128 in omega; degrees are limited to 64"),
    ("E[P] = sinc(64 pi omega)^9", "a polynomial of degree 576 in z = exp(i pi omega / 1); the limit is 512"),
    ("E[P] = 9^(9^9)", "is too large"),
    ("E[P] = exp(exp(10^299))", "has an argument of size 1e+299; constant arguments of exp, sin, cos and sinc"),
    ("E[P] = exp(10^5 omega)", "has 100000 in its argument; numbers in the argument of exp, sin, cos and sinc"),
    ("E[P] = " + "*".join(["123456789012345678901234567890"] * 11),
     "a number of 321 digits; numbers are limited to 300 digits"),
]


@pytest.mark.parametrize("text,words", BOMBS, ids=[b[0][:40] for b in BOMBS])
def test_a_work_bomb_is_refused_before_checking_naming_the_term_and_the_limit(text, words):
    with pytest.raises(InvalidArgument) as raised:
        user_claim(text)
    message = str(raised.value)
    assert words in message and "\n" not in message and message.endswith("(docs/limits.md)")


def test_the_bombs_are_refused_by_the_command_with_exit_2_and_one_line(capsys, monkeypatch):
    from whitenoise_verify.commands import check

    monkeypatch.setattr(check, "decide", lambda *a, **k: pytest.fail("the checker was started"))
    for text, words in BOMBS:
        assert main(["check", text]) == 2, text
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err, err


GOOD = [  # within every limit: these are read, and checked (the document's own statements are, below)
    "E[P] = 1 + (N-1)*sinc(pi*omega)^2", "E[P] = sinc(64 pi omega)", "E[P] = sinc(pi omega/32)^2",
    "E[P] = (N+1)^64", "E[P] = omega^64", "E[P] = 2^N", "E[P] = N^N", "E[P] = sin(exp(omega))",
    "E[P] = 10^299", "E[P] = 2^996", "E[P] = exp(10^4)", "E[P]^16 = (1 + (N-1)*sinc(pi omega)^2)^16", "E[P] = exp(710)",
    "E[P] = (1 + N + omega + sinc(pi omega))^5", "E[P] = (1 - 1/N)^N", "Var[P] = 1 - 1/N",
    "10*log10(A_10) = -7", "R(n) = R(n-1) + Delta_R",
]


@pytest.mark.parametrize("text", GOOD)
def test_statements_within_the_limits_are_accepted(text):
    user_claim(text)


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_the_documents_statements_are_well_within_the_limits(basis):
    from whitenoise_verify.derivations.statements import as_text

    for claim in claims():
        text = as_text(claim.statement)
        try:
            user_claim(text, basis=basis)
        except InvalidArgument as error:  # a statement outside the vocabulary is not a budget refusal
            assert "docs/limits.md" not in str(error), (claim.id, str(error))


def test_the_torus_rates_are_bounded_per_component():
    with pytest.raises(InvalidArgument, match="has the rate 100 in omega_2"):
        user_claim("E[P] = sinc(100 pi w2)", torus=True)
    user_claim("E[P] = sinc(pi w1)*sinc(64 pi w2)", torus=True)


def test_check_power_is_what_building_a_power_costs():
    import sympy as sp

    from whitenoise_verify.derivations.model import N

    budget.check_power(sp.Integer(2), sp.Integer(996))  # 300 digits
    budget.check_power(N + 1, sp.Integer(64))
    budget.check_power(sp.Integer(4) * N**2, sp.Integer(32))  # 4^32 N^64: merged exponents within 64
    with pytest.raises(InvalidArgument):
        budget.check_power(sp.Integer(4) * N**2, sp.Integer(33))
    with pytest.raises(InvalidArgument):
        budget.check_power(sp.Integer(2), sp.Integer(998))


# --- the guard around the checker ------------------------------------------------------------------------

def _slow_decide(*args, **kwargs):
    time.sleep(60)


def _greedy_decide(*args, **kwargs):
    hoard = []
    while True:
        hoard.append(bytearray(64 << 20))


def _buggy_decide(*args, **kwargs):
    return 1 / 0


def _refusing_decide(*args, **kwargs):
    raise InvalidArgument("refused inside the checker")


def test_an_overrun_of_the_time_limit_is_one_line_and_exit_3(capsys, monkeypatch):
    from whitenoise_verify.commands import check

    monkeypatch.setattr(check, "decide", _slow_decide)
    deadline = Deadline(30)
    assert main(["check", "E[P] = 1", "--time-limit", "1"]) == 3
    deadline.check("check --time-limit 1")
    err = capsys.readouterr().err.strip()
    assert err == ("whitenoise-verify: error: checking the statement 'E[P] = 1' ran past the time limit of 1 s "
                   "and was stopped (--time-limit raises it)")


def test_an_overrun_of_the_memory_limit_is_one_line_and_exit_3(capsys, monkeypatch):
    from whitenoise_verify.commands import check

    monkeypatch.setattr(check, "decide", _greedy_decide)
    assert main(["check", "E[P] = 1", "--memory-limit", "1"]) == 3
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "out of memory" in err and "1 GiB memory limit" in err


def test_errors_inside_the_guard_keep_their_exit_codes(capsys, monkeypatch):
    from whitenoise_verify.commands import check

    monkeypatch.setattr(check, "decide", _refusing_decide)
    assert main(["check", "E[P] = 1"]) == 2
    assert capsys.readouterr().err == "whitenoise-verify: error: refused inside the checker\n"
    monkeypatch.setattr(check, "decide", _buggy_decide)
    assert main(["check", "E[P] = 1"]) == 4
    err = capsys.readouterr().err
    assert "ZeroDivisionError" in err and "in the checking process" in err


@pytest.mark.parametrize("argv", [["--time-limit", "0"], ["--time-limit", "nan"], ["--time-limit", "1e309"],
                                  ["--memory-limit", "0.5"], ["--memory-limit", "inf"]])
def test_the_limits_themselves_are_bounded(capsys, argv):
    assert main(["check", "E[P] = 1", *argv]) == 2
    assert "must be a number from" in capsys.readouterr().err


SLOW_CHECK = """
import sys, time
from whitenoise_verify.commands import check
def slow(*args, **kwargs):
    open(sys.argv[1], "w").write("started")
    time.sleep(60)
check.decide = slow
from whitenoise_verify.commands.cli import main
raise SystemExit(main(["check", "E[P] = 1"]))
"""


@pytest.mark.parametrize("signum,code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_during_a_guarded_check_ends_the_checking_process_too(tmp_path, signum, code):
    marker = tmp_path / "marker"
    process = subprocess.Popen([sys.executable, "-c", SLOW_CHECK, str(marker)], stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = Deadline(60)
    while not marker.exists():
        deadline.check("waiting for the guarded check to start")
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    child = int(open(f"/proc/{process.pid}/task/{process.pid}/children").read().split()[0])
    process.send_signal(signum)
    _, err = communicate(process, 20, f"the checking process after {signal.Signals(signum).name}")
    assert process.returncode == code and "Traceback" not in err
    assert not os.path.exists(f"/proc/{child}") or open(f"/proc/{child}/stat").read().split()[2] == "Z"


def test_a_value_beyond_float64_is_evaluated_for_the_reason_not_called_undefined(capsys):
    assert main(["check", "E[P] = exp(710)"]) == 0
    out = capsys.readouterr().out
    assert "right side 2.23399e+308" in out and "undefined" not in out

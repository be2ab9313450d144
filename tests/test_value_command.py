"""``whitenoise-verify value`` and the exact ``torus``: the exact value at a point, its digits, the form in N
at that omega; omega read exactly in every spelling; bad input one line with exit 2."""

import io
import json
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout

import pytest
import sympy as sp

from limits import Deadline

from whitenoise_verify.commands.cli import main
from whitenoise_verify.numeric import exact_value


def run(*argv):
    """The command run in this process: its exit code, stdout and stderr (a process each cost 1-3 s of start-up;
    the first test runs a real one).  The exact forms' wall-clock limit (default 60 s) is raised to its
    maximum: an irrational omega at 40 digits takes 10 s here, past 60 s at load 9 (the limit's own tests
    set it)."""
    argv = list(argv)
    if argv[:1] in (["value"], ["torus"]) and not any(a.startswith("--time-limit") for a in argv):
        argv += ["--time-limit", "3600"]
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return subprocess.CompletedProcess(argv, code, out.getvalue(), err.getvalue())


def test_the_issue_example_prints_the_exact_value_its_digits_and_the_form_in_N():
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", "value", "variance", "--basis", "real", "--N",
                           "64", "--omega", "1/2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "variance, real basis, N = 64, omega = 1/2"
    assert lines[1].split() == ["exact", "253/128"]  # 2 - 3/(2N) at N = 64, typed here
    assert lines[2].split()[:2] == ["value", "1.97656250000000000000000000000"]
    assert lines[3].split()[:4] == ["every", "N", "2", "-"] and "3/(2*N)" in lines[3]


@pytest.mark.parametrize("spelling", ["1/4", "0.25", "2.5e-1", "+0.250", r"\frac{1}{4}", "1/2 - 1/4"])
def test_omega_spellings_are_read_as_the_same_exact_rational(spelling):
    done = run("value", "mean", "--N", "64", "--omega", spelling, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["omega"] == "1/4" and out["exact"] == "1 + 504/pi^2"  # 1 + (N-1) sinc^2(pi/4) = 1 + 63*8/pi^2


@pytest.mark.parametrize("omega,expected,w", [("sqrt(2)", "sqrt(2)", sp.sqrt(2)), ("pi/7", "pi/7", sp.pi / 7),
                                              ("3", "3", sp.Integer(3)), ("-7/4", "-7/4", sp.Rational(-7, 4))])
def test_irrational_and_negative_frequencies_and_their_digits(omega, expected, w):
    done = run("value", "second-moment", "--basis", "real", "--N", "5", f"--omega={omega}", "--digits", "40", "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["omega"] == expected and out["digits"] == 40
    assert len(out["value"].replace(".", "").replace("-", "").lstrip("0")) >= 39
    reference = exact_value("second_moment", "real", 5, w if w.is_Rational else float(w), digits=40)
    assert abs(float(out["value"]) - float(reference)) < 1e-12 * abs(float(reference))


def test_the_digits_are_those_of_the_exact_value():
    done = run("value", "variance", "--N", "64", "--omega", "0.3", "--digits", "50", "--json")
    out = json.loads(done.stdout)
    mpmath_value = exact_value("variance", "complex", 64, sp.Rational(3, 10), digits=60)
    assert abs(sp.Float(out["value"], 50) - sp.Float(str(mpmath_value), 60)) < sp.Float("1e-47")


def test_tiny_and_huge_frequencies_give_every_digit_asked_for():
    # Var P ~ c omega^4 near 0 (the closed form cancels to 157 and 1597 digits): at 3e-40 against mpmath at 400
    # digits, and at 3e-400 the same 30 digits times 10^-1440, the omega^4 scaling (the next term is 1e-79 smaller).
    small, tiny = (json.loads(run("value", "variance", "--N", "4", "--omega", w, "--json").stdout)["value"]
                   for w in ("3e-40", "3e-400"))
    reference = exact_value("variance", "complex", 4, sp.Rational(3, 10**40), digits=400)
    assert abs(sp.Float(small, 30) / sp.Float(str(reference), 400) - 1) < 1e-28
    assert small.endswith("e-157") and tiny.endswith("e-1597") and small[:-5] == tiny[:-6]
    done = run("torus", "1e309", "0")  # an integer frequency: sinc(pi 10^309) = 0, so E[P] = 1 and Var P = 1 - 1/N
    assert done.returncode == 0 and "E[P]   = 1\n" in done.stdout and "Var P  = 15/16 = 0.937500000000" in done.stdout


def test_an_exact_form_past_the_time_limit_is_one_line_and_exit_3(monkeypatch, capsys):
    import time

    from whitenoise_verify.commands.cli import main
    from whitenoise_verify.derivations import values

    monkeypatch.setattr(values, "at_frequency", lambda *args, **kwargs: time.sleep(30))  # SymPy's simplify, stuck
    deadline = Deadline(10)
    assert main(["value", "mean", "--N", "4", "--omega", "1/3", "--time-limit", "1"]) == 3
    out, err = capsys.readouterr()
    deadline.check("value --time-limit 1")
    assert out == ""
    assert err == "whitenoise-verify: error: the value at omega = 1/3 ran past the time limit of 1 s and was " \
                  "stopped (--time-limit raises it)\n"


def test_anisotropy_and_R_with_their_options():
    done = run("value", "anisotropy-db", "--basis", "real", "--N", "64", "--omega", "1/2", "--K", "10")
    assert done.returncode == 0 and "-7.0408944847" in done.stdout  # 10 log10((2 - 3/128)/10)
    done = run("value", "R", "--N", "8", "--omega", "0.3", "--n", "1")
    assert done.returncode == 0 and done.stdout.splitlines()[1].split() == ["exact", "1/8"]


def test_torus_prints_exact_values():
    done = run("torus", "1/4", "1/2", "--N", "4")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "torus, complex basis, omega = (1/4, 1/2), N = 4"
    # E[P] = 1 + (N-1) sinc^2(pi/4) sinc^2(pi/2) = 1 + 3 (8/pi^2)(4/pi^2), typed here
    assert lines[1].split("=")[1].strip() == "96/pi^4 + 1"
    assert abs(float(lines[1].split("=")[2]) - float(1 + 96 / sp.pi**4)) < 1e-10
    done = run("torus", "1", "0.37", "--N", "64")
    assert "E[P]   = 1\n" in done.stdout and "Var P  = 63/64" in done.stdout


BAD = [
    (["value"], "the following arguments are required: QUANTITY, --N, --omega"),
    (["value", "varience", "--N", "4", "--omega", "1"], "quantity='varience' is not known; allowed: mean,"),
    (["value", "mean", "--N", "0", "--omega", "1"], "N=0 must be an integer >= 1"),
    (["value", "mean", "--N", "x", "--omega", "1"], "N='x' is not an integer"),
    (["value", "mean", "--N", "4", "--omega", "x"], "omega='x' is not a number (unknown name 'x')"),
    (["value", "mean", "--N", "4", "--omega", "inf"], "omega='inf' must be a finite real number"),
    (["value", "mean", "--N", "4", "--omega", "1/0"], "omega='1/0' divides by zero"),
    (["value", "mean", "--N", "4", "--omega", "1e99999"], "omega='1e99999' is out of range"),
    (["value", "mean", "--N", "4", "--omega", "sqrt(-2)"], "omega='sqrt(-2)' is not real"),
    (["value", "mean", "--N", "4", "--omega", "E[P]"], "omega='E[P]' is not a number"),
    (["value", "mean", "--N", "4", "--omega", "__import__('os')"], "omega=\"__import__('os')\" is not a number"),
    (["value", "mean", "--N", "4", "--omega", "1" * 200], "is longer than 100 characters"),
    (["value", "mean", "--N", "4", "--omega", "1", "--basis", "cos-cos"], "argument --basis: invalid choice"),
    (["value", "mean", "--N", "4", "--omega", "1", "--digits", "0"], "digits=0 must be an integer >= 1 and <= 1000"),
    (["value", "mean", "--N", "4", "--omega", "1", "--K", "3"], "K=3 is the anisotropy's number of runs"),
    (["value", "anisotropy", "--N", "4", "--omega", "1"], "needs K"),
    (["value", "S", "--N", "4", "--omega", "1", "--n", "5"], "n=5 must be at most N=4"),
    (["torus", "1/4", "y"], "omega component 'y' is not a number"),
    (["value", "mean", "--N", "4", "--omega", "3 4"], "omega='3 4' is not a number (cannot read the statement at column 3: the number '4' follows a factor"),  # not 12
    (["torus", "1/4 1/2", "0"], "omega component '1/4 1/2' is not a number (cannot read the statement at column 5: the number '1' follows"),  # not 1/8
    (["value", "mean", "--N", "4", "--omega", "1", "--time-limit", "0.5"], "time-limit"),
    (["torus", "1/4", "1/2", "--digits", "2000"], "digits=2000 must be an integer >= 1 and <= 1000"),
]


@pytest.mark.parametrize("argv,needle", BAD, ids=range(len(BAD)))
def test_bad_input_is_one_line_and_exit_2(argv, needle):
    done = run(*argv)
    assert done.returncode == 2, done.stderr
    assert done.stdout == "" and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and needle in done.stderr, done.stderr


def test_a_number_times_a_constant_is_a_product_but_two_numbers_side_by_side_are_refused():
    import sympy as sp

    from whitenoise_verify.derivations.errors import InvalidArgument
    from whitenoise_verify.derivations.values import exact_number

    assert exact_number("2 pi") == 2 * sp.pi and exact_number(" 3*4 ") == 12 and exact_number("1.5") == sp.Rational(3, 2)
    for text in ("3 4", "1/4 1/2", "0.5 .5", "2 pi 3", "sqrt(2) 2"):
        with pytest.raises(InvalidArgument, match="follows a factor without an operator"):
            exact_number(text)


def test_a_negative_value_after_its_option_is_a_value_not_an_option():
    for spelling in (["--omega", "-7/4"], ["--omega=-7/4"]):
        done = run("value", "mean", "--N", "4", *spelling, "--json")
        assert done.returncode == 0 and json.loads(done.stdout)["omega"] == "-7/4", done.stderr
    for text, shown in (("-pi/7", "-pi/7"), ("-sqrt(2)", "-sqrt(2)")):
        done = run("value", "mean", "--N", "4", "--omega", text, "--json")
        assert done.returncode == 0 and json.loads(done.stdout)["omega"] == shown, done.stderr
    done = run("torus", "-1/4", "1/2", "--N", "4")
    assert done.returncode == 0 and "omega = (-1/4, 1/2)" in done.stdout, done.stderr
    done = run("value", "mean", "--N", "4", "--omega", "-x")  # not a number: still an unknown option
    assert done.returncode == 2 and "--omega: expected one argument" in done.stderr

"""Bad input, table-driven (in the manner of Hypothesis' tests of bad arguments), and failing environments.

Every bad command line is one line on stderr with its documented exit code and leaves
no file behind (in the working directory or the temporary directory); every bad
argument of a public function raises InvalidArgument naming the value. A mirror table
holds the good arguments next to them, so the checks cannot be simply "refuse all".
"""

import errno
import os
import pathlib
import subprocess
import sys
import tempfile
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp

from whitenoise_verify.derivations import latex_document, report
from whitenoise_verify.derivations import InvalidArgument
from whitenoise_verify.numeric import exact_value, grid_periodogram, periodogram
from whitenoise_verify.numeric import validation
from whitenoise_verify.commands.cli import main

USAGE, ENVIRONMENT, INTERNAL = 2, 3, 4

CLI_CASES = [
    # the command line itself
    (["bogus"], USAGE, "invalid choice: 'bogus'"),
    (["--bogus"], USAGE, "unrecognized arguments: --bogus"),
    (["symbolic", "--jsn"], USAGE, "unrecognized arguments: --jsn"),
    (["symbolic", "extra"], USAGE, "unrecognized arguments: extra"),
    (["symbolic", "--json=yes"], USAGE, "ignored explicit argument 'yes'"),
    # latex
    (["latex", "-o"], USAGE, "argument -o: expected one argument"),
    (["latex", "-o", ""], USAGE, "-o '' is empty: give a directory"),
    (["latex", "-o", "a-file"], USAGE, "-o 'a-file' is not a writable directory"),
    (["latex", "-o", "a-file/out"], USAGE, "-o 'a-file/out' is not a writable directory"),
    (["latex", "--pdf=1"], USAGE, "ignored explicit argument '1'"),
    (["latex", "extra"], USAGE, "unrecognized arguments: extra"),
    # plot
    (["plot", "-o", ""], USAGE, "-o '' is empty"),
    (["plot", "-o", "a-file"], USAGE, "is not a writable directory"),
    (["plot", "--seed", "-1"], USAGE, "seed=-1 must be an integer from 0 to 2**63 - 1"),
    (["plot", "--seed", "x"], USAGE, "seed='x' is not an integer"),
    (["plot", "--seed", "1.5"], USAGE, "seed='1.5' is not an integer"),
    (["plot", "--seed", str(2**63)], USAGE, f"seed={2**63} must be an integer from 0"),
    (["plot", "--seed"], USAGE, "argument --seed: expected one argument"),
    # sphere
    (["sphere"], USAGE, "the following arguments are required: l, m"),
    (["sphere", "3"], USAGE, "the following arguments are required: m"),
    (["sphere", "0", "0"], USAGE, "l=0 must be an integer >= 1"),
    (["sphere", "-2", "0"], USAGE, "l=-2 must be an integer >= 1"),
    (["sphere", "3", "4"], USAGE, "m=4 must be an integer with |m| <= l = 3"),
    (["sphere", "3", "-4"], USAGE, "m=-4 must be an integer with |m| <= l = 3"),
    (["sphere", "100", "0"], USAGE, "l=100 is above the bound l <= 50"),
    (["sphere", "51", "0"], USAGE, "l=51 is above the bound l <= 50"),
    (["sphere", "1.5", "0"], USAGE, "l='1.5' is not an integer"),
    (["sphere", "x", "0"], USAGE, "l='x' is not an integer"),
    (["sphere", "3", "1", "--N", "0"], USAGE, "N=0 must be an integer >= 1"),
    (["sphere", "3", "1", "--N", "-5"], USAGE, "N=-5 must be an integer >= 1"),
    (["sphere", "3", "1", "--N", "nan"], USAGE, "N='nan' is not an integer"),
    (["sphere", "3", "1", "2"], USAGE, "unrecognized arguments: 2"),
    # torus
    (["torus"], USAGE, "frequency vector () has 0 components; the torus needs 2"),
    (["torus", "0.5"], USAGE, "frequency vector (0.5) has 1 component; the torus needs 2"),
    (["torus", "1", "2", "3"], USAGE, "frequency vector (1, 2, 3) has 3 components"),
    (["torus", "a", "0"], USAGE, "omega component 'a' is not a number"),
    (["torus", "inf", "0"], USAGE, "omega component 'inf' must be a finite real number"),
    (["torus", "0", "nan"], USAGE, "omega component 'nan' must be a finite real number"),
    (["torus", "1e999", "0"], USAGE, "omega component '1e999' is out of range"),  # 1e309 is read exactly
    (["torus", "1j", "0"], USAGE, "omega component '1j' is not a number"),
    (["torus", "0.5", "0.5", "--basis", "real"], USAGE, "argument --basis: invalid choice: 'real'"),
    (["torus", "0.5", "0.5", "--N", "0"], USAGE, "N=0 must be an integer >= 1"),
    (["torus", "0.5", "0.5", "--N", "1.5"], USAGE, "N='1.5' is not an integer"),
    # bench
    (["bench", "--repeat", "0"], USAGE, "repeat=0 must be from 1 to 20"),
    (["bench", "--repeat", "-1"], USAGE, "repeat=-1 must be from 1 to 20"),
    (["bench", "--repeat", "1000"], USAGE, "repeat=1000 must be from 1 to 20"),
    (["bench", "--repeat", "two"], USAGE, "repeat='two' is not an integer"),
    # the main command
    (["--verbose=1"], USAGE, "ignored explicit argument '1'"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """An empty working directory (holding one plain file) and a private temporary directory."""
    work = tmp_path / "work"
    work.mkdir()
    (work / "a-file").write_text("not a directory")
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.chdir(work)
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    return work, scratch


def _tree(*roots: pathlib.Path) -> list[str]:
    return sorted(str(p) for root in roots for p in root.rglob("*"))


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("whitenoise-verify: ") and "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("argv,code,fragment", CLI_CASES, ids=[" ".join(a) or "(none)" for a, _, _ in CLI_CASES])
def test_bad_command_line_is_one_line_with_its_exit_code_and_leaves_nothing(argv, code, fragment, workdir, capsys):
    before = _tree(*workdir)
    assert main(argv) == code
    out, err = capsys.readouterr()
    assert out == ""
    assert fragment in _one_error_line(err)
    assert _tree(*workdir) == before


def _exact(**changes):
    arguments = {"quantity": "mean", "basis": "complex", "n_samples": 4, "frequency": 0.3, **changes}
    return lambda: exact_value(**arguments)


def _periodogram(samples=((0.1, 0.7),), omegas=(1.0, 2.5), basis="complex"):
    return lambda: periodogram(basis, samples, omegas)


FUNCTION_CASES = [
    (_exact(n_samples=0), "N=0 must be an integer >= 1"),
    (_exact(n_samples=-1), "N=-1 must be an integer >= 1"),
    (_exact(n_samples=1.5), "N=1.5 must be an integer >= 1"),
    (_exact(n_samples=True), "N=True must be an integer >= 1"),
    (_exact(n_samples="4"), "N='4' must be an integer >= 1"),
    (_exact(frequency=float("nan")), "omega=nan must be a finite real number"),
    (_exact(frequency=float("inf")), "omega=inf must be a finite real number"),
    (_exact(frequency="0.3"), "omega='0.3' must be a finite real number"),
    (_exact(frequency=0.3 + 1j), "omega=(0.3+1j) must be a finite real number"),
    (_exact(frequency=True), "omega=True must be a finite real number"),
    (_exact(frequency=None), "omega=None must be a finite real number"),
    (_exact(frequency=10**400), "within float64's range"),
    (_exact(digits=0), "digits=0 must be an integer from 15 to 1000"),
    (_exact(digits=-5), "digits=-5 must be an integer from 15 to 1000"),
    (_exact(digits=10**6), "digits=1000000 must be an integer from 15 to 1000"),
    (_exact(digits=40.0), "digits=40.0 must be an integer"),
    (_exact(digits=True), "digits=True must be an integer"),
    (_exact(quantity="median"), "quantity='median' is not known"),
    (_exact(quantity=["mean"]), "quantity=['mean'] is not known"),
    (_exact(basis="cosine"), "basis='cosine' is not a known basis"),
    (_exact(basis=["real"]), "basis=['real'] is not a known basis"),
    (_periodogram(samples=((0.1 + 0.2j, 0.7),)), "complex values are refused"),
    (_periodogram(samples=(("0.1", "0.7"),)), "sample='0.1' must be a real number"),
    (_periodogram(samples=((True, False),)), "sample=True must be a real number"),
    (_periodogram(samples=((0.1,), (0.2, 0.3))), "samples must be a rectangular array"),
    (_periodogram(samples=((1.5, 0.5),)), "samples must lie in [0, 1]"),
    (_periodogram(samples=((float("nan"), 0.5),)), "none may be NaN"),
    (_periodogram(samples=(0.1, 0.7)), "samples of shape (2,) must have shape (runs, N)"),
    (_periodogram(samples=((),)), "samples of shape (1, 0) must have shape (runs, N) with N >= 1"),
    (_periodogram(samples=None), "sample=None must be a real number"),
    (_periodogram(omegas=("1", 2.0)), "omega='1' must be a real number"),
    (_periodogram(omegas=(1 + 1j, 2.0)), "omega=(1+1j) must be a real number"),
    (_periodogram(omegas=np.array([1 + 0j])), "complex values are refused"),
    (_periodogram(omegas=(True, 2.0)), "omega=True must be a real number"),
    (_periodogram(omegas=np.array([True])), "omega=True must be a real number"),
    (_periodogram(omegas=(float("nan"),)), "omega=nan must be a finite real number"),
    (_periodogram(omegas=()), "omegas of shape (0,) must be a non-empty 1-D array"),
    (_periodogram(omegas=((1.0,),)), "omegas of shape (1, 1) must be a non-empty 1-D array"),
    (_periodogram(basis="imaginary"), "basis='imaginary' is not a known basis"),
    (lambda: grid_periodogram("complex", [[0.5]], 0), "k_max=0 must be an integer >= 1"),
    (lambda: grid_periodogram("complex", [[0.5]], 2.5), "k_max=2.5 must be an integer >= 1"),
    (lambda: grid_periodogram("complex", [[0.5 + 1j]], 4), "complex values are refused"),
    (lambda: validation.check_omega(np.bool_(True)), "omega=np.True_ must be a finite real number"),
]


@pytest.mark.parametrize("call,fragment", FUNCTION_CASES, ids=[f for _, f in FUNCTION_CASES])
def test_bad_argument_raises_invalid_argument_naming_it(call, fragment):
    with pytest.raises(InvalidArgument) as raised:
        call()
    assert fragment in str(raised.value)


def _mean_at_3_10(n_samples=4, digits=40):
    """E[P] = 1 + (N - 1) sinc^2(pi omega) at omega = 3/10 exactly: the typed reference."""
    with mpmath.workdps(digits + 10):
        x = mpmath.pi * mpmath.mpf(3) / 10
        return 1 + (n_samples - 1) * (mpmath.sin(x) / x) ** 2


@pytest.mark.parametrize("frequency", [Fraction(3, 10), sp.Rational(3, 10)], ids=["Fraction", "sympy.Rational"])
def test_exact_rational_frequencies_are_taken_exactly(frequency):
    # Through float64 0.3 is off by 1e-17: far more than 40 digits allow.
    value = exact_value("mean", "complex", 4, frequency, digits=40)
    assert abs(value - _mean_at_3_10()) < mpmath.mpf(10) ** -38


@pytest.mark.parametrize("arguments", [
    {"n_samples": np.int64(4)}, {"frequency": np.float64(0.3)}, {"frequency": 3}, {"digits": 15},
    {"digits": 1000}, {"n_samples": 10**30}, {"frequency": -1e300}, {"frequency": mpmath.mpf("1e-20")},
])
def test_good_arguments_are_accepted(arguments):
    assert mpmath.isfinite(_exact(**arguments)())


def test_good_sample_and_frequency_types_are_accepted():
    as_floats = periodogram("real", [[0.0, 1.0]], [1.0, 2.0])
    assert np.array_equal(periodogram("real", [[0, 1]], [1, 2]), as_floats)  # integers: exactly representable
    assert np.array_equal(periodogram("real", np.array([[0, 1]], dtype=object), [Fraction(1), 2.0]), as_floats)


# --- failing environments: exit 3, one line, nothing half-written -------------------------------------------

def _small_document(size: int = 1000):
    return lambda tags="document", tick=None: ("x" * size, {"eq01.tex": "y"})


def _disk_full(self, data):
    pathlib.Path(os.fspath(self)).open("wb").write(data[: len(data) // 2])  # half written, then the disk is full
    raise OSError(errno.ENOSPC, "No space left on device", os.fspath(self))


def test_full_disk_under_latex_is_exit_3_naming_the_file_not_the_temporary(workdir, monkeypatch, capsys):
    monkeypatch.setattr(latex_document, "document", _small_document())
    monkeypatch.setattr(pathlib.Path, "write_bytes", _disk_full)
    assert main(["latex", "-o", "out"]) == ENVIRONMENT
    line = _one_error_line(capsys.readouterr().err)
    assert "out/derivation.tex: No space left on device (the disk is full" in line
    assert ".part" not in line and "/." not in line
    assert list((workdir[0] / "out").iterdir()) == []  # not even the hidden temporary


class _FigureOnAFullDisk:
    def savefig(self, path, **options):
        pathlib.Path(path).write_text("%PDF half")  # savefig got this far
        raise OSError(errno.ENOSPC, "No space left on device", path)


def test_full_disk_under_plot_is_exit_3(workdir, monkeypatch, capsys):
    from whitenoise_verify.numeric.plots import figures

    monkeypatch.setattr(figures, "figures", lambda **kwargs: [("radial-mean-anisotropy", _FigureOnAFullDisk())])
    assert main(["plot", "-o", "out"]) == ENVIRONMENT
    assert "out/radial-mean-anisotropy.png: No space left on device" in _one_error_line(capsys.readouterr().err)
    assert list((workdir[0] / "out").iterdir()) == []


@pytest.fixture
def tiny_tmpfs(tmp_path):
    """A real 64 KiB tmpfs (we run as root here); skipped, with its reason, where mounting is not allowed."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    yield mount
    subprocess.run(["umount", str(mount)], check=True)


def test_really_full_disk_is_exit_3_and_leaves_no_hidden_file(tiny_tmpfs, monkeypatch, capsys):
    monkeypatch.setattr(latex_document, "document", _small_document(200_000))
    assert main(["latex", "-o", str(tiny_tmpfs / "out")]) == ENVIRONMENT
    assert "derivation.tex: No space left on device" in _one_error_line(capsys.readouterr().err)
    assert list((tiny_tmpfs / "out").iterdir()) == []


def test_out_of_memory_is_exit_3(monkeypatch, capsys):
    monkeypatch.setattr(report, "rows", lambda **kwargs: np.empty((2**30, 2**20)))  # 8 PiB: malloc refuses
    assert main(["symbolic"]) == ENVIRONMENT
    assert "error: out of memory" in _one_error_line(capsys.readouterr().err)


def test_missing_optional_package_is_exit_3(workdir, monkeypatch, capsys):
    monkeypatch.delitem(sys.modules, "whitenoise_verify.numeric.plots.figures")
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if matplotlib were not installed
    assert main(["plot", "-o", "out"]) == ENVIRONMENT
    assert "the Python package 'matplotlib' is not installed" in _one_error_line(capsys.readouterr().err)
    assert _tree(*workdir) == [str(workdir[0] / "a-file")]


def test_a_bug_is_exit_4_with_its_traceback_never_1(monkeypatch, capsys):
    monkeypatch.setattr(report, "rows", lambda **kwargs: 1 / 0)
    assert main(["symbolic"]) == INTERNAL
    err = capsys.readouterr().err
    assert "Traceback" in err and "ZeroDivisionError" in err
    assert err.strip().splitlines()[-1].startswith("whitenoise-verify: internal error (a bug, exit 4)")

"""The public API (``whitenoise_verify.api``): its docstring examples, exact values held to independent
references and to route 2, the set object's membership, the ring functions against the command line,
and a table of bad arguments, each an InvalidArgument naming the value."""

import doctest
import importlib
import json
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

import whitenoise_verify
from whitenoise_verify import InvalidArgument, check, exact, rings, sphere_rings
from whitenoise_verify.derivations import claims as document_claims, sets
from whitenoise_verify.derivations.expansion import omega_nonzero, pattern_partial
from whitenoise_verify.derivations.model import N as N_symbol
from whitenoise_verify.numeric import exact_value

DOCTEST_MODULES = ["whitenoise_verify.api", "whitenoise_verify.derivations.values",
                   "whitenoise_verify.derivations.statements.numbers", "whitenoise_verify.derivations.sets",
                   "whitenoise_verify.numeric.exact"]


@pytest.mark.parametrize("name", DOCTEST_MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0, result


def test_every_public_function_has_an_example():
    from whitenoise_verify import api

    for name in ("check", "exact", "rings", "sphere_rings", "surface_rings", "monte_carlo", "claims"):
        doc = getattr(api, name).__doc__
        assert "Examples\n    --------\n    >>> " in doc, name


def test_the_face_names_the_api_and_imports_it_on_first_use(tmp_path):
    assert {"check", "exact", "rings", "sphere_rings", "surface_rings", "monte_carlo", "claims",
            "InvalidArgument"} <= set(whitenoise_verify.__all__) <= set(dir(whitenoise_verify))
    code = ("import sys, whitenoise_verify; before = 'whitenoise_verify.api' in sys.modules; "
            "whitenoise_verify.exact; print(before, 'whitenoise_verify.api' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True)
    assert out.stdout.split() == ["False", "True"]


def test_the_api_imports_from_a_folder_holding_numeric_py_and_derivations(tmp_path):
    (tmp_path / "numeric.py").write_text("raise ImportError('the user numeric.py was imported')\n")
    (tmp_path / "derivations").mkdir()
    (tmp_path / "derivations" / "__init__.py").write_text("raise ImportError('the user derivations/ was imported')\n")
    code = ("from whitenoise_verify import check, exact, rings; import numpy as np; "
            "print(exact('variance', 'real', 64, '1/2'), check('Var[P] = 1 - 1/N').verdict, "
            "len(rings(np.random.default_rng(0).random((2, 64, 2)), layout=1, count=2)))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["253/128", "exact", "under", "condition", "2"]


# --- exact values ------------------------------------------------------------------------------

pi = sp.pi
# Typed-in references: the document's forms at its seams, and elementary cases worked by hand.
REFERENCES = [
    ("variance", "real", 64, "1/2", {}, 2 - sp.Rational(3, 128)),  # half-integer: 2 - 3/(2N)
    ("variance", "real", 64, "-7/2", {}, 2 - sp.Rational(3, 128)),
    ("second_moment", "real", 8, "3/2", {}, 3 - sp.Rational(3, 16)),  # 3 - 3/(2N)
    ("variance", "complex", 64, 3, {}, 1 - sp.Rational(1, 64)),  # integer: 1 - 1/N
    ("second_moment", "complex", 10, -2, {}, 2 - sp.Rational(1, 10)),  # 2 - 1/N
    ("mean", "complex", 64, "1/4", {}, 1 + 63 * 8 / pi**2),  # 1 + (N-1) sinc^2(pi/4), sinc(pi/4) = 2 sqrt 2/pi
    ("mean", "real", 64, "0.25", {}, 1 + 63 * 8 / pi**2),  # the same mean at 4 omega odd
    ("mean", "complex", 64, "1/2", {}, 1 + 63 * 4 / pi**2),
    ("mean", "real", 64, Fraction(1, 2), {}, sp.Integer(1)),
    ("mean", "complex", 5, 0, {}, sp.Integer(5)),  # omega = 0: P = N
    ("mean", "real", 5, 0, {}, sp.Integer(10)),  # F = N sqrt 2: P = 2N
    ("second_moment", "complex", 1, "0.3", {}, sp.Integer(1)),  # N = 1, complex: P = 1
    ("variance", "complex", 1, "pi/7", {}, sp.Integer(0)),
    ("variance", "complex", 1, "sqrt(2)", {}, sp.Integer(0)),
    ("anisotropy", "complex", 64, 2, {"K": 10}, sp.Rational(63, 640)),  # (1 - 1/N)/K
    ("anisotropy", "real", 64, "1/2", {"K": 10}, sp.Rational(253, 1280)),  # (2 - 3/(2N))/K
    ("residual_R", "complex", 4, 0, {}, sp.Rational(3, 2)),  # Eq. 6's limit at 0: 2 (N-1)/N
    ("residual_R", "complex", 4, 5, {}, sp.Integer(0)),  # sin^2(pi omega) = 0 at integers
    ("R", "complex", 8, "1/2", {"n": 0}, sp.Integer(0)),  # an empty sum
    ("R", "complex", 8, "0.3", {"n": 1}, sp.Rational(1, 8)),  # E|f|^2 / N
    ("S", "complex", 8, sp.Rational(1, 3), {"n": 1}, sp.Rational(1, 64)),  # E|f|^4 / N^2
]


@pytest.mark.parametrize("quantity,basis,n_samples,omega,options,expected", REFERENCES)
def test_exact_values_equal_typed_references(quantity, basis, n_samples, omega, options, expected):
    value = exact(quantity, basis, n_samples, omega, **options)
    assert sp.simplify(value - expected) == 0
    assert abs(sp.N(value - expected, 40)) < sp.Float("1e-35")
    assert abs(float(value.evalf(30)) - float(expected)) <= 1e-12 * (1 + abs(float(expected)))


def test_anisotropy_db_is_ten_log10_of_the_exact_ratio():
    value = exact("anisotropy_db", "real", 64, "1/2", K=10)
    assert abs(sp.N(value - 10 * sp.log(sp.Rational(253, 1280), 10), 40)) < 1e-35
    assert str(value.evalf(6)) == "-7.04089"


OMEGAS = ["1/2", "3/2", "1/4", "-7/4", "3/10", "1/3", "sqrt(2)", "pi/7", "1e-3", 7]


@pytest.mark.parametrize("basis", ["complex", "real"])
@pytest.mark.parametrize("omega", OMEGAS)
def test_exact_equals_route_two_the_index_patterns(basis, omega):
    from whitenoise_verify.derivations.values import exact_number

    w = exact_number(omega)
    for quantity, moment in (("mean", "R"), ("second_moment", "S")):
        route_two = pattern_partial(basis, moment)
        for n_samples in (1, 2, 5, 64):
            value = exact(quantity, basis, n_samples, omega)
            other = route_two.subs({omega_nonzero: w, N_symbol: n_samples})
            assert abs(sp.N(value - other, 40)) < sp.Float("1e-30") * (1 + abs(sp.N(other, 20))), (quantity, n_samples)


@pytest.mark.parametrize("quantity", ["mean", "second_moment", "variance", "residual_R", "residual_S"])
@pytest.mark.parametrize("omega", [Fraction(1, 2), Fraction(3, 10), Fraction(-9, 4), 0, 3])
def test_exact_agrees_with_exact_value_at_40_digits(quantity, omega):
    for basis in ("complex", "real"):
        value = exact(quantity, basis, 17, omega)
        numeric = exact_value(quantity, basis, 17, omega, digits=40)
        assert abs(sp.N(value, 40) - sp.Float(str(numeric), 40)) < sp.Float("1e-32") * (1 + abs(sp.N(value, 10)))


def test_exact_value_prints_its_digits():
    value = exact_value("variance", "complex", 64, Fraction(3, 10), digits=35)
    reference = sp.N(exact("variance", "complex", 64, "3/10"), 35)
    # mpmath drops final zeros and works at 35 digits, so its last digit may be off by a few units
    assert len(str(value).replace(".", "")) >= 33 and abs(sp.Float(str(value), 40) - reference) < 1e-32
    assert repr(value).startswith("mpf('") and str(value) in repr(value)
    assert abs(float(value) - float(exact("variance", "complex", 64, "0.3"))) < 1e-14


# --- the verdict object and its set ------------------------------------------------------------


def test_check_gives_the_verdict_its_set_and_both_exact_sides():
    result = check("Var[P] = 1 - 1/N")
    # N = 1 for every omega (Var = 0 = 1 - 1/1), omega a nonzero integer (the samples' phases are
    # uniform), and what is not solved said as such: a relation between omega and N.
    assert result.verdict == "exact under condition"
    assert result.set.words == ("N = 1 (omega any real); or omega a nonzero integer; or at each N possibly isolated "
                                "omega where a relation between omega and N holds (not solved)")
    *conditions, (relation,) = result.set.json
    assert conditions == [{"omega": ["any"], "N": {"only": [1]}}, [{"q": 1, "r": [0], "zero": False}]]
    assert relation["complete"] is False and relation["roots"] == [] and relation["period"] is None
    assert relation["pattern"].startswith("a relation between omega and N")
    assert result.set.latex.startswith(r"\omega \in \mathbb{R},\ N = 1")
    assert sp.simplify(result.rhs - (1 - 1 / N_symbol)) == 0
    assert result.lhs.has(sp.sinc) and "Var[P] = 1 - 1/N" in str(result)
    assert result.contains(3, 64) and result.contains(Fraction(-2), 1) and result.contains("2.0", 5)
    assert result.contains("3/10", 1) and not result.contains("3/10", 4)  # 0.194772 != 3/4 there
    assert not result.contains(0, 64) and not result.contains("1/2", 64)
    assert result.contains("sqrt(2)", 64) is not True  # the relation is evaluated at rational points only
    assert json.loads(json.dumps(result.as_json()))["holds_exactly_on"] == result.set.json


def test_the_set_object_decides_membership_exactly():
    quarters = sets.FrequencySet(((sets.classes(4, (0, 1, 3)),),))
    assert quarters.contains(0.25) and quarters.contains(Fraction(-7, 4)) and quarters.contains(sp.Rational(5, 4))
    assert not quarters.contains(0.5) and not quarters.contains(0.3)  # 0.3 is not 3/10 as a float, and neither is in
    assert not quarters.contains(sp.sqrt(2) / 4) and not quarters.contains(0)
    assert sets.FrequencySet(((sets.ANY,),)).contains(sp.pi) and sets.FrequencySet(()).nowhere
    with pytest.raises(InvalidArgument, match="N=0 must be an integer >= 1"):
        quarters.contains(1, 0)
    with pytest.raises(InvalidArgument, match="has 2 components"):
        quarters.contains((1, 2))


def test_check_on_the_torus_and_of_a_document_claim():
    torus = check("E[P] = 1", torus=True)
    assert torus.set.contains((1, sp.Rational(37, 100))) and torus.contains(("0.37", 1), 4)
    assert not torus.contains(("1/2", "1/2"), 4)
    eq16 = next(c for c in document_claims() if c.id == "eq16")
    result = check(eq16)
    assert result.verdict == "exact under condition" and result.contains("3/4") and not result.contains("1/2")
    eq13 = check(next(c for c in document_claims() if c.id == "eq13"))  # its components are m and n
    assert not eq13.torus and eq13.contains((1, 0)) and not eq13.contains((0, 0))


def test_check_reads_latex_and_honours_the_precision():
    real = check(r"\operatorname{Var}[P(\omega)] = 2 - \frac{3}{2N}", "real").set
    assert real.words.startswith("2 omega a nonzero integer or at each N possibly isolated omega where a relation")
    assert real.json[0] == [{"q": 2, "r": [0, 1], "zero": False}] and len(real.json) == 2
    assert check("10*log10(A_10) = -7", "real", precision=0.5).verdict == "rounded"


def test_derivations_check_refuses_a_string_by_name():
    from whitenoise_verify import derivations

    with pytest.raises(InvalidArgument, match=r"claim='Var\[P\] = 1 - 1/N' is not a Claim.*whitenoise_verify.check"):
        derivations.check("Var[P] = 1 - 1/N")


# --- point sets through the API and through the command line -----------------------------------


def test_rings_from_arrays_equal_rings_from_files_and_the_command(tmp_path):
    from whitenoise_verify.commands.cli import main
    from whitenoise_verify.numeric.pointsets.torus import write_points

    points = np.random.default_rng(3).random((3, 100, 2))
    paths = [tmp_path / f"p{i}.txt" for i in range(3)]
    for path, p in zip(paths, points):
        write_points(path, p)
    from_arrays, from_files = rings(points), rings([str(p) for p in paths])
    assert from_arrays.N == 100 and from_arrays.K == 3 and len(from_arrays) == len(from_files)
    for a, b in zip(from_arrays, from_files):
        assert a.vectors == b.vectors and a.white_anisotropy_db == b.white_anisotropy_db
        assert abs(a.radial_mean - b.radial_mean) < 1e-12
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["torus-rings", "--psa", "--json", *map(str, paths)]) == 0
    shown = json.loads(out.getvalue())["rings"]
    assert [r["vectors"] for r in shown] == [r.vectors for r in from_arrays]
    # --psa reads coordinates into single precision, as psa does; the API takes the arrays as given
    as_psa_reads = rings(points.astype(np.float32).astype(np.float64))
    assert all(abs(r["radial_mean"] - a.radial_mean) < 1e-12 for r, a in zip(shown, as_psa_reads))
    assert any(abs(r["radial_mean"] - a.radial_mean) > 1e-12 for r, a in zip(shown, from_arrays))


def test_rings_of_one_set_and_wrapped_points():
    points = np.random.default_rng(1).random((64, 2))
    one = rings(points, layout="3/2", count=2)
    assert one.K == 1 and one.layout.width == Fraction(3, 2)
    assert [r.vectors for r in rings(points + 1.0, layout=1, count=2, wrap=True)] == \
        [r.vectors for r in rings(points, layout=1, count=2)]


def test_sphere_rings_equal_the_command(tmp_path):
    from whitenoise_verify.numeric.pointsets.sphere import uniform_sphere_points

    sets_ = uniform_sphere_points(0, 200, 2)
    r = sphere_rings(sets_, lmax=3)
    assert [row.l for row in r] == [1, 2, 3] and r.N == 200 and r.K == 2
    for i, s in enumerate(sets_):
        np.save(tmp_path / f"s{i}.npy", s)
    files = sphere_rings([str(tmp_path / f"s{i}.npy") for i in range(2)], lmax=3)
    assert all(abs(a.radial_mean - b.radial_mean) < 1e-12 for a, b in zip(r, files))


def test_surface_rings_on_arrays_equal_the_reference_on_the_icosphere():
    trimesh = pytest.importorskip("trimesh")  # the surfaces extra is part of the test extra
    from whitenoise_verify import surface_rings

    sphere = trimesh.creation.icosphere(subdivisions=2)
    points, _ = trimesh.sample.sample_surface(sphere, 4 * 50, seed=1)
    r = surface_rings(sphere, points.reshape(4, 50, 3), modes=8)
    assert r.domain == "surface" and r.K == 4 and r.N == 50
    assert [len(b.reference.band.modes) for b in r] == [3, 5]
    assert all(abs(b.reference.mean - 1.0) < 1e-12 for b in r)


def test_monte_carlo_through_the_api_is_the_numeric_one():
    from whitenoise_verify import monte_carlo
    from whitenoise_verify.numeric import monte_carlo as numeric_monte_carlo

    a = monte_carlo("real", 8, [0.5, 2.0], runs=2000, seed=4)
    b = numeric_monte_carlo("real", 8, [0.5, 2.0], runs=2000, seed=4)
    assert np.array_equal(a.variance, b.variance) and np.array_equal(a.mean_se, b.mean_se)


# --- bad arguments: each names its value --------------------------------------------------------


def _surface(*args, **kwargs):
    from whitenoise_verify import surface_rings

    return surface_rings(*args, **kwargs)


def _monte_carlo(*args, **kwargs):
    from whitenoise_verify import monte_carlo

    return monte_carlo(*args, **kwargs)


_GOOD_POINTS = np.random.default_rng(0).random((2, 16, 2))
BAD = [
    (lambda: exact("variance", "real", 64, 0.3), "omega=0.3 is a float, whose exact value is 5404319552844595/"),
    (lambda: exact("variance", "real", 64, sp.Float(0.25)), "is a float"),
    (lambda: exact("variance", "real", 64, "inf"), "omega='inf' must be a finite real number"),
    (lambda: exact("variance", "real", 64, "x"), "omega='x' is not a number (unknown name 'x')"),
    (lambda: exact("variance", "real", 64, "sqrt(-1)"), "omega='sqrt(-1)' is not real"),
    (lambda: exact("variance", "real", 64, N_symbol), "omega=N is not a number: it has N"),
    (lambda: exact("variance", "real", 64, [1]), "omega=[1] is not a number"),
    (lambda: exact("variance", "real", 64, True), "omega=True is a bool"),
    (lambda: exact("variance", "real", 0, 1), "N=0 must be an integer >= 1"),
    (lambda: exact("variance", "real", True, 1), "N=True must be an integer >= 1"),
    (lambda: exact("variance", "real", 64.0, 1), "N=64.0 must be an integer >= 1"),
    (lambda: exact("varience", "real", 64, 1), "quantity='varience' is not known; allowed: mean,"),
    (lambda: exact(None, "real", 64, 1), "quantity=None is not known"),
    (lambda: exact("variance", "imaginary", 64, 1), "basis='imaginary' is not a known basis"),
    (lambda: exact("anisotropy", "real", 64, 1), "needs K"),
    (lambda: exact("anisotropy", "real", 64, 1, K=0), "K=0 must be an integer >= 1"),
    (lambda: exact("mean", "real", 64, 1, K=10), "K=10 is the anisotropy's number of runs"),
    (lambda: exact("R", "real", 4, 1, n=5), "n=5 must be at most N=4"),
    (lambda: exact("R", "real", 4, 1, n=-1), "n=-1 must be an integer >= 0"),
    (lambda: exact("mean", "real", 4, 1, n=2), "n=2 is the number of sample terms of R(n) and S(n)"),
    (lambda: check(123), "statement=123 must be a string"),
    (lambda: check("Var[P] = 1", basis="imaginary"), "basis='imaginary' is not a basis"),
    (lambda: check("Var[P] = 1", torus="yes"), "torus='yes' must be True or False"),
    (lambda: check("Var[P] = 1", precision=-1), "precision=-1 must be a positive number"),
    (lambda: check("Var[P] = __import__('os')"), "unexpected character '_'"),
    (lambda: check("Var[P] = 1").contains(1, 0), "N=0 must be an integer >= 1"),
    (lambda: check("Var[P] = 1").contains("w"), "omega='w' is not a number"),
    (lambda: rings(np.zeros((2, 16, 3))), "points of shape (2, 16, 3) must have shape (K, N, 2)"),
    (lambda: rings([[0.5, float("nan")]]), "points[0][0] = [0.5, nan] is not finite"),
    (lambda: rings([[0.5, 1.5]]), "points[0][0] = [0.5, 1.5] is outside [0, 1)^2; wrap=True"),
    (lambda: rings("no-such-file.txt"), "no-such-file.txt"),
    (lambda: rings([["a", "b"]]), "points must be an array"),
    (lambda: rings(_GOOD_POINTS, layout="bogus"), "ring width 'bogus' is not a number"),
    (lambda: rings(_GOOD_POINTS, layout=None), "layout=None must be 'psa' or a ring width"),
    (lambda: rings(_GOOD_POINTS, layout=-1), "ring width -1 must be a number > 0"),
    (lambda: rings(_GOOD_POINTS, layout=1, count=0), "count=0 must be an integer >= 1"),
    (lambda: rings(_GOOD_POINTS, basis="real"), "basis='real' is not a torus basis"),
    (lambda: rings(_GOOD_POINTS, layout=1, count=3000), "need a"),
    (lambda: sphere_rings(np.ones((10, 3)), lmax=2), "off the unit sphere by more than 1e-06; normalize=True"),
    (lambda: sphere_rings(np.zeros((10, 3)), lmax=2, normalize=True), "the zero vector has no direction"),
    (lambda: sphere_rings(np.eye(3), lmax=0), "lmax=0 must be an integer from 1 to 64"),
    (lambda: sphere_rings(np.eye(3), lmax=65), "lmax=65 must be an integer from 1 to 64"),
    (lambda: _surface(42, np.eye(3)), "mesh=int must be a mesh file, (vertices, faces)"),
    (lambda: _surface("mesh.xyz", np.eye(3)), "MESH='mesh.xyz' has an unknown extension"),
    (lambda: _monte_carlo("complex", 0, [1.0], runs=10), "N=0 must be an integer >= 1"),
    (lambda: _monte_carlo("complex", 4, [1.0], runs=1), "runs=1 must be at least 2"),
    (lambda: _monte_carlo("complex", 4, ["1"], runs=10), "omega='1' must be a real number"),
]


@pytest.mark.parametrize("call,needle", BAD, ids=range(len(BAD)))
def test_bad_arguments_raise_invalid_argument_naming_the_value(call, needle):
    with pytest.raises(InvalidArgument) as caught:
        call()
    message = str(caught.value)
    assert needle in message and "\n" not in message


def test_surface_rings_refuses_points_off_the_mesh_and_a_bad_tolerance():
    trimesh = pytest.importorskip("trimesh")
    sphere = trimesh.creation.icosphere(subdivisions=1)
    with pytest.raises(InvalidArgument, match=r"points\[0\]\[1\] = \[2.0, 0.0, 0.0\] is 1 from the mesh"):
        _surface(sphere, [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], modes=3)
    with pytest.raises(InvalidArgument, match="tolerance=0 must be a finite number > 0"):
        _surface(sphere, [[1.0, 0.0, 0.0]], modes=3, tolerance=0)

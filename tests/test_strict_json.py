"""Every command's --json parses with a strict parser (NaN and Infinity refused), edge cases included: N = 1 sets
on the torus, the sphere and a mesh, statements with undefined values, a file of claims, the mesh check.

The campaign's JSON is parsed strictly by test_campaign.py, and ``identity.dumps`` itself refuses NaN (a bug,
exit 4), so no command can print one."""

import json
import math

import numpy as np
import pytest
import trimesh

from whitenoise_verify.commands import identity
from whitenoise_verify.commands.cli import main


def _refuse(constant: str):
    raise ValueError(f"{constant} is not JSON")


def strict(text: str):
    """json.loads that refuses NaN, Infinity and -Infinity, and checks no float is non-finite."""
    data = json.loads(text, parse_constant=_refuse)
    stack = [data]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
        elif isinstance(item, float):
            assert math.isfinite(item)
    return data


def run_json(capsys, argv: list[str], code: int = 0):
    assert main(argv) == code
    out, err = capsys.readouterr()
    assert "Warning" not in err and "Traceback" not in err, err
    return strict(out)


def test_the_strict_parser_refuses_nan():
    with pytest.raises(ValueError):
        strict('{"x": NaN}')
    with pytest.raises(ValueError):
        identity.dumps({"x": float("nan")})  # the writer refuses too: a NaN is a bug, exit 4


def _points(path, points):
    path.write_text("".join(" ".join(f"{v:.17g}" for v in row) + "\n" for row in points))
    return str(path)


@pytest.fixture
def sets(tmp_path):
    rng = np.random.default_rng(0)
    out = {}
    for n in (1, 2, 40):
        plane = [_points(tmp_path / f"plane{n}-{k}.txt", rng.random((n, 2))) for k in range(3)]
        v = rng.normal(size=(3, n, 3))
        v /= np.linalg.norm(v, axis=2, keepdims=True)
        sphere = [_points(tmp_path / f"sphere{n}-{k}.txt", v[k]) for k in range(3)]
        out[n] = plane, sphere
    return out


@pytest.mark.parametrize("n", [1, 2, 40])
def test_torus_rings_json_is_strict(sets, capsys, n):
    plane, _ = sets[n]
    report = run_json(capsys, ["torus-rings", *plane, "--json"])
    assert report["N"] == n
    run_json(capsys, ["torus-rings", *plane, "--json", "--psa"])
    run_json(capsys, ["torus-rings", *plane, "--json", "--basis", "cos-cos", "--rings", "3"])


@pytest.mark.parametrize("n", [1, 2, 40])
def test_sphere_rings_json_is_strict_and_n1_sd_is_exactly_zero(sets, capsys, n):
    _, sphere = sets[n]
    report = run_json(capsys, ["sphere-rings", *sphere, "--json", "--lmax", "6"])
    if n == 1:  # sum_m Y_lm^2 = 2l + 1: the ring mean of one point is exactly 1, its SD 0
        assert all(0.0 <= d["white_radial_mean_sd"] < 1e-7 for d in report["degrees"])
        assert all(abs(d["radial_mean"] - 1) < 1e-12 for d in report["degrees"])


@pytest.fixture(scope="module")
def sphere_mesh(tmp_path_factory):
    path = tmp_path_factory.mktemp("mesh") / "sphere.off"
    trimesh.creation.icosphere(subdivisions=2).export(path)
    return str(path)


@pytest.mark.parametrize("n", [1, 2, 40])
def test_surface_rings_json_is_strict(sphere_mesh, sets, capsys, n):
    _, sphere = sets[n]
    run_json(capsys, ["surface-rings", sphere_mesh, *sphere, "--modes", "12", "--json", "--tolerance", "0.1"])


def test_surface_rings_check_json_is_strict(sphere_mesh, capsys):
    run_json(capsys, ["surface-rings", sphere_mesh, "--modes", "4", "--check", "200", "--json"])


STATEMENTS = [
    ["E[P] = 1 + (N-1)*sinc(pi*omega)^2"],
    ["E[P] = 1"],
    ["E[P] = 1/omega"],  # undefined at omega = 0
    ["E[P] = exp(710)"],  # beyond float64: the reason's value at 30 digits
    ["Var[P] = 1 - 1/N", "--montecarlo", "--runs", "200"],
    ["E[P] = 1", "--torus"],
    ["A_10 = 1/10"],
]


@pytest.mark.parametrize("statement", STATEMENTS, ids=[s[0] + " ".join(s[1:2]) for s in STATEMENTS])
def test_check_json_is_strict(capsys, statement):
    assert main(["check", *statement, "--json"]) in (0, 1)
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    strict(out)


def test_check_file_json_is_strict(capsys):
    from pathlib import Path

    examples = Path(__file__).resolve().parent.parent / "examples" / "claims.toml"
    run_json(capsys, ["check", str(examples), "--json"])


def test_symbolic_json_is_strict(capsys):
    report = run_json(capsys, ["symbolic", "--json"])
    assert len(report["claims"]) > 40


def test_a_warning_is_one_line_after_success_and_none_after_an_error(capsys, monkeypatch):
    import warnings

    from whitenoise_verify.commands import cli

    def noisy(*args):
        for k in range(14):
            warnings.warn(f"overflow encountered in multiply ({k})", RuntimeWarning)
        return 0

    monkeypatch.setitem(cli._COMMANDS, "sphere", noisy)
    assert main(["sphere", "3", "1"]) == 0
    assert capsys.readouterr().err == ("whitenoise-verify: warning: overflow encountered in multiply (0) "
                                       "(RuntimeWarning) (14 warnings in all)\n")

    def noisy_then_bad(*args):
        noisy()
        raise cli.InvalidArgument("N=0 must be an integer >= 1")

    monkeypatch.setitem(cli._COMMANDS, "sphere", noisy_then_bad)
    assert main(["sphere", "3", "1"]) == 2
    assert capsys.readouterr().err == "whitenoise-verify: error: N=0 must be an integer >= 1\n"


@pytest.mark.parametrize("vector", [["-1e5", "0.3"], ["0.3", "-2.5e-3"], ["-.5", "-7"]])
def test_negative_numbers_are_values_not_options(capsys, vector):
    assert main(["torus", *vector]) == 0
    out = capsys.readouterr().out
    assert out.startswith("torus, complex basis, omega = (")

"""The package's shape: one import name, rooms that depend one way, no import circles.

``derivations`` depends on SymPy alone and never imports ``numeric``; ``io`` is standard
library only; nothing below the command line imports a command; and the module import
graph, read from the source with ``ast`` (imports inside functions included), has no
cycle.  The wheel, installed into a fresh virtual environment, adds exactly one
top-level name.
"""

import ast
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_DIRS = {"whitenoise_verify": ROOT / "app", "whitenoise_verify.derivations": ROOT / "derivations",
                "whitenoise_verify.numeric": ROOT / "numeric"}


def _modules() -> dict[str, Path]:
    """Every module of the package by its dotted name, from the package-dir mapping in pyproject.toml."""
    found = {}
    for package, folder in PACKAGE_DIRS.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            name = ".".join((package, *parts))
            found[name.removesuffix(".__init__")] = path
    return found


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _imports(name: str) -> set[str]:
    """The modules ``name`` imports, wherever in it: relative imports resolved, ``from P import m``
    counted as an import of the module P.m when there is one."""
    tree = ast.parse(MODULES[name].read_text())
    here = name if _is_package(name) else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                stem = here.split(".")[: len(here.split(".")) - node.level + 1]
                base = ".".join(stem + ([node.module] if node.module else []))
            subs = {f"{base}.{a.name}" for a in node.names if f"{base}.{a.name}" in MODULES}
            out |= subs or {base}
    return out


def _own_imports(name: str) -> set[str]:
    return {m for m in _imports(name) if m in MODULES}


def _top_names(name: str) -> set[str]:
    return {m.split(".")[0] for m in _imports(name)}


def test_the_mapping_covers_every_source_folder_and_pyproject_agrees():
    text = (ROOT / "pyproject.toml").read_text()
    for package, folder in PACKAGE_DIRS.items():
        assert f'"{package}" = "{folder.name}"' in text
    listed = {m for m in MODULES if _is_package(m)}
    for package in listed:
        assert f'"{package}"' in text, f"{package} is not listed in pyproject.toml's packages"


def _circle(graph: dict[str, set[str]]) -> list[str] | None:
    """An import circle of ``graph`` as a path, or None: depth-first, a back edge closes a circle."""
    state: dict[str, int] = {}

    def visit(m, path):
        state[m] = 1
        for n in sorted(graph.get(m, ())):
            if state.get(n) == 1:
                return path[path.index(n):] + [n]
            if n not in state and (found := visit(n, path + [n])):
                return found
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m, [m])):
            return found
    return None


def test_no_import_circle_between_modules():
    circle = _circle({m: _own_imports(m) for m in MODULES})
    assert circle is None, "import circle: " + " -> ".join(circle)


def test_the_walk_finds_circles_and_sees_imports_inside_functions():
    # The check above must be able to fail: a pair, a longer circle, and edges read from function bodies.
    assert _circle({"a": {"b"}, "b": {"a"}}) == ["a", "b", "a"]
    assert _circle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _circle({"a": {"b"}, "b": set()}) is None
    # numeric.montecarlo.planning imports the campaign inside its functions only
    assert "whitenoise_verify.numeric.montecarlo.campaign" in _own_imports("whitenoise_verify.numeric.montecarlo.planning")


def test_derivations_imports_only_sympy_and_the_standard_library():
    assert "numpy" not in sys.stdlib_module_names
    # flint (python-flint): the certified balls and integer factoring of the complete set procedure
    # (derivations/sets: roots proved by arb interval arithmetic; docs/sets.md says why it earns its place).
    allowed = {"sympy", "mpmath", "flint", "__future__", "whitenoise_verify"} | set(sys.stdlib_module_names)
    for name in MODULES:
        if not name.startswith("whitenoise_verify.derivations"):
            continue
        extra = {"lark"} if name.startswith("whitenoise_verify.derivations.statements") else set()
        assert _top_names(name) <= allowed | extra, name
        inside = {m for m in _own_imports(name)}
        assert all(m.startswith("whitenoise_verify.derivations") for m in inside), (name, inside)


def test_only_the_statement_reader_imports_lark_and_the_claims_do_not_need_it(tmp_path):
    users = {n for n in MODULES if "lark" in _top_names(n)}
    assert users and all(u.startswith("whitenoise_verify.derivations.statements") for u in users)
    code = "import sys; from whitenoise_verify import derivations; derivations.claims(); print('lark' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True).stdout
    assert out.strip() == "False"


def test_importing_derivations_does_not_load_numeric_or_numpy(tmp_path):
    code = ("import sys; from whitenoise_verify import derivations; derivations.claims(); "
            "print(sorted(m for m in ('whitenoise_verify.numeric', 'numpy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True).stdout
    assert out.strip() == "[]"


def test_nothing_below_the_command_line_imports_a_command():
    for name in MODULES:
        # the pytest plugin is a front end beside the command line, like __main__
        if name.startswith("whitenoise_verify.commands") or name in ("whitenoise_verify.__main__",
                                                                     "whitenoise_verify.pytest_plugin"):
            continue
        commands = {m for m in _own_imports(name) if m.startswith("whitenoise_verify.commands")}
        assert not commands, (name, commands)


def test_io_is_standard_library_only():
    for name in MODULES:
        if name.startswith("whitenoise_verify.io"):
            assert _top_names(name) <= set(sys.stdlib_module_names) | {"__future__", "whitenoise_verify"}, name
            assert all(m.startswith("whitenoise_verify.io") for m in _own_imports(name)), name


def test_the_package_face_imports_nothing_heavy(tmp_path):
    code = ("import sys, whitenoise_verify, whitenoise_verify.numeric; "
            "print(sorted(m for m in ('numpy', 'sympy', 'finufft', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True).stdout
    assert out.strip() == "[]"


def test_the_package_imports_from_a_folder_holding_numeric_py_and_derivations(tmp_path):
    # A user's notebook folder with files named like the old top-level packages.
    (tmp_path / "numeric.py").write_text("raise ImportError('the user numeric.py was imported')\n")
    (tmp_path / "derivations").mkdir()
    (tmp_path / "derivations" / "__init__.py").write_text("raise ImportError('the user derivations/ was imported')\n")
    code = ("from whitenoise_verify.numeric import periodogram; from whitenoise_verify.derivations import mean_power; "
            "print(mean_power('complex'))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "sinc" in done.stdout


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                           "-w", str(out), str(ROOT)], capture_output=True, text=True)
    if done.returncode != 0:  # no setuptools in this environment: build in isolation (needs the index)
        done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(ROOT)],
                              capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    (path,) = out.glob("*.whl")
    return path


def test_the_wheel_holds_one_top_level_name(wheel):
    with zipfile.ZipFile(wheel) as z:
        tops = {n.split("/")[0] for n in z.namelist() if not n.split("/")[0].endswith(".dist-info")}
        assert tops == {"whitenoise_verify"}
        assert "whitenoise_verify/derivations/claims/expected_verdicts.json" in z.namelist()


def test_the_installed_wheel_adds_only_whitenoise_verify_to_site_packages(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    purelib = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                                  capture_output=True, text=True, check=True).stdout.strip())
    before = set(os.listdir(purelib))
    # without the dependencies: they are not the point, and the wheel alone needs no index
    subprocess.run([python, "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True, capture_output=True)
    added = {n for n in set(os.listdir(purelib)) - before if not n.endswith(".dist-info")}
    assert added == {"whitenoise_verify"}
    assert (venv / "bin" / "whitenoise-verify").exists()

"""derivations depends on SymPy alone and never imports numeric."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def test_derivations_source_imports_only_sympy_and_the_standard_library():
    assert "numpy" not in sys.stdlib_module_names
    allowed = {"sympy", "mpmath", "__future__"} | set(sys.stdlib_module_names)
    statements = ROOT / "derivations" / "statements"  # users' statements: read by a lark grammar
    for path in (ROOT / "derivations").rglob("*.py"):
        extra = {"lark"} if statements in path.parents else set()
        assert _imported_modules(path) <= allowed | extra, path


def test_only_the_statement_reader_imports_lark_and_the_claims_do_not_need_it():
    users = {p.relative_to(ROOT).as_posix() for p in (ROOT / "derivations").rglob("*.py") if "lark" in _imported_modules(p)}
    assert users and all(u.startswith("derivations/statements/") for u in users)
    code = "import sys, derivations; derivations.claims(); print('lark' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True).stdout
    assert out.strip() == "False"


def test_importing_derivations_does_not_load_numeric_or_numpy():
    code = "import sys, derivations; derivations.claims(); print(sorted(m for m in ('numeric', 'numpy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True).stdout
    assert out.strip() == "[]"


def test_numeric_never_imports_the_command_line_package():
    for path in (ROOT / "numeric").rglob("*.py"):
        assert "whitenoise_verify" not in _imported_modules(path), path


def test_whitenoise_io_is_standard_library_only():
    for path in (ROOT / "whitenoise_io").rglob("*.py"):
        assert _imported_modules(path) <= set(sys.stdlib_module_names) | {"__future__"}, path

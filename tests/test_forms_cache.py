"""The derived-forms cache: what it holds is what the derivation gives, verdicts do not depend on it, and it is
data, never code: a planted pickle, a forged or edited file, a file of another owner or mode is ignored."""

import json
import os
import pickle
import shutil

import pytest
import sympy as sp

from whitenoise_verify.derivations import claims, forms_cache, report, treejson
from whitenoise_verify.derivations.model import N, omega


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private cache directory and a private key (XDG_CONFIG_HOME), one worker."""
    monkeypatch.setenv("WHITENOISE_VERIFY_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("WHITENOISE_VERIFY_SYMBOLIC_WORKERS", "2")
    return tmp_path


def _forget_forms():
    """Drop the forms the claims adopted earlier, so that what the next run loads is what it uses."""
    for claim in claims():
        for attr in ("_exact_sides", "_case_expressions"):
            claim.__dict__.pop(attr, None)


@pytest.fixture(scope="module")
def fresh_rows(tmp_path_factory):
    """Every row from a derivation with the cache turned off: the reference the cached runs must equal."""
    patch = pytest.MonkeyPatch()
    patch.setenv("WHITENOISE_VERIFY_NO_CACHE", "1")
    patch.setenv("WHITENOISE_VERIFY_SYMBOLIC_WORKERS", "2")
    try:
        return [r.as_json() for r in report.rows()]
    finally:
        patch.undo()


def test_a_cached_run_gives_the_same_rows_as_a_fresh_derivation(cache, fresh_rows):
    first = report.rows()
    assert forms_cache.path().exists() and forms_cache.path("verdicts").exists()
    second = report.rows()  # forms and verdicts both from the cache
    assert [r.as_json() for r in first] == [r.as_json() for r in second] == fresh_rows


def test_cached_verdicts_are_read_only_for_this_very_derivation(cache, fresh_rows, monkeypatch):
    report.rows()
    verdicts = forms_cache.load("verdicts")
    assert set(verdicts) == {c.id for c in claims()}
    # a signed entry is believed (the key is the user's), so what decides is that its name is this source's:
    forms_cache.store({**verdicts, "eq1": {**verdicts["eq1"], "verdict": "exact"}}, "verdicts")
    assert report.rows()[0].verdict == "exact"
    monkeypatch.setattr(forms_cache, "source_key", lambda: "another-derivation")  # a changed source file
    _forget_forms()
    assert [r.as_json() for r in report.rows()] == fresh_rows
    # the record is never cached: a changed expectation shows at once
    monkeypatch.setattr(report, "expected_verdicts", lambda: {"eq1": {"verdict": "exact"}})
    assert not report.rows()[0].matches


@pytest.fixture(scope="module")
def forms():
    """The derived forms, once: what a valid cache file holds."""
    return {c.id: report.derive_forms(c) for c in claims()}


def test_the_cached_forms_are_the_derived_ones(cache, forms):
    forms_cache.store(forms)
    cached = forms_cache.load()
    assert cached is not None
    for claim in claims():
        fresh = report.derive_forms(claim)
        for got, want in zip(cached[claim.id]["sides"], fresh["sides"]):
            assert sp.expand(got - want) == 0, claim.id
        assert cached[claim.id]["rebuilt"] == fresh["rebuilt"], claim.id


def _shape(value):
    """The node classes of a printed form, all the way down (tuple equality alone does not see them)."""
    if isinstance(value, dict):
        return {k: _shape(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return (type(value).__name__, tuple(_shape(v) for v in value))
    return type(value).__name__


def test_the_printed_forms_come_back_as_their_own_nodes_and_print_the_same(cache):
    # A forms.Terms once came back as a plain tuple, and eq19 printed as "\left( 2, - 3/(2N), ... \right)".
    from whitenoise_verify.derivations.latex import formula_snippet, rebuilt_form

    eq19 = next(c for c in claims() if c.id == "eq19")
    written = {"eq19": rebuilt_form(eq19)}
    forms_cache.store(written, "written")
    loaded = forms_cache.load("written")
    assert loaded is not None and _shape(loaded) == _shape(written) and "Terms" in str(_shape(written))
    snippet = formula_snippet(eq19, loaded["eq19"])
    assert snippet == formula_snippet(eq19, written["eq19"])
    assert r"\Var P(\omega)\wvbasis{r} &= 2 - \frac{3}{2 N} - 8 N \wvs{2}^{2}" in snippet


def test_the_cache_file_is_json_and_private(cache, forms):
    forms_cache.store(forms)
    raw = forms_cache.path().read_bytes()
    header, body = raw.split(b"\n", 1)
    assert json.loads(header)["format"] == forms_cache.FORMAT
    json.loads(body)  # plain JSON, no pickle opcodes
    assert oct(forms_cache.path().stat().st_mode & 0o777) == "0o600"
    assert oct(forms_cache.key_path().stat().st_mode & 0o777) == "0o600"


class _Payload:
    """What a planted pickle would run on load: it creates a file."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _planted(cache, data: bytes):
    forms_cache.path().parent.mkdir(parents=True, exist_ok=True)
    forms_cache.path().write_bytes(data)
    forms_cache.path().chmod(0o600)


def _forged(forms: dict) -> dict:
    """Every claim's sides swapped for 0 = 0: were it believed, every verdict would become exact."""
    return {cid: {**entry, "sides": (sp.Integer(0), sp.Integer(0))} for cid, entry in forms.items()}


def _forged_file(forms: dict) -> bytes:
    """The forged forms with a valid format, source and checksum, under the forger's key (the user's is elsewhere)."""
    body = json.dumps(treejson.dump(_forged(forms))).encode()
    header = json.dumps({"format": forms_cache.FORMAT, "source": forms_cache.source_key(),
                         "hmac": forms_cache._signature(os.urandom(32), body)}).encode()
    return header + b"\n" + body


def test_a_planted_pickle_or_forged_file_runs_nothing_and_changes_no_verdict(cache, fresh_rows, forms):
    forms_cache.store(forms)  # the user's key exists
    marker = cache / "pwned"
    assert forms_cache.load() is not None
    _planted(cache, _forged_file(forms))
    assert forms_cache.load() is None  # the forged checksum does not verify
    pickled = forms_cache.path().with_suffix(".pickle")  # the name the pickle cache used
    pickled.write_bytes(pickle.dumps(_Payload(str(marker))))
    _forget_forms()
    rows = report.rows()
    assert not marker.exists()
    assert [r.as_json() for r in rows] == fresh_rows
    _planted(cache, pickle.dumps(_Payload(str(marker))))  # and a pickle at the JSON cache's own name
    assert forms_cache.load() is None and not marker.exists()


def test_an_edited_file_is_ignored_and_rebuilt(cache, forms):
    forms_cache.store(forms)
    raw = forms_cache.path().read_bytes()
    _planted(cache, raw.replace(b'"Integer","2"', b'"Integer","3"', 1))
    assert forms_cache.load() is None
    report.derived_forms()
    assert forms_cache.load() is not None  # rebuilt


@pytest.mark.parametrize("data", [
    b"not a pickle", b"", b"\x80\x04\x95" + os.urandom(200), b'{"format": 1}\n[', b"[" * 100000,
    b'{"format": "whitenoise-verify forms cache, version 2", "source": "x", "hmac": NaN}\n[]',
], ids=["text", "empty", "random-bytes", "truncated", "deep", "nan"])
def test_an_unreadable_cache_is_ignored(cache, forms, data):
    forms_cache.store(forms)  # the key exists: only the file is wrong
    _planted(cache, data)
    assert forms_cache.load() is None


def test_a_cache_others_may_write_is_ignored_with_a_note(cache, capsys, forms):
    forms_cache.store(forms)
    capsys.readouterr()
    forms_cache.path().chmod(0o666)
    assert forms_cache.load() is None
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "may be written by group or others (mode 666)" in err


def test_a_cache_of_another_owner_is_ignored_with_a_note(cache, capsys, forms):
    forms_cache.store(forms)
    capsys.readouterr()
    if os.getuid() != 0:
        pytest.skip("changing a file's owner needs root")
    os.chown(forms_cache.path(), 12345, -1)
    assert forms_cache.load() is None
    assert "belongs to another user (uid 12345)" in capsys.readouterr().err


def test_a_symlinked_or_special_cache_is_ignored(cache, capsys, forms):
    forms_cache.store(forms)
    real = forms_cache.path()
    moved = real.with_name("elsewhere.json")
    real.rename(moved)
    real.symlink_to(moved)
    assert forms_cache.load() is None
    assert "is a symbolic link" in capsys.readouterr().err
    real.unlink()
    os.mkfifo(real, 0o600)  # a FIFO would block an ordinary open forever
    assert forms_cache.load() is None
    assert "is not a regular file" in capsys.readouterr().err


def test_a_key_others_may_read_or_write_disables_the_cache(cache, capsys, forms):
    forms_cache.store(forms)
    forms_cache.key_path().chmod(0o622)
    capsys.readouterr()
    assert forms_cache.load() is None
    assert "its key" in capsys.readouterr().err


def test_the_cache_can_be_turned_off(tmp_path, monkeypatch):
    monkeypatch.setenv("WHITENOISE_VERIFY_CACHE", str(tmp_path))
    monkeypatch.setenv("WHITENOISE_VERIFY_NO_CACHE", "1")
    report.derived_forms()
    assert not any(tmp_path.iterdir())


def test_the_key_covers_the_derivation_source(tmp_path, monkeypatch):
    key = forms_cache.source_key()
    assert len(key) == 20 and key == forms_cache.source_key()
    assert key in forms_cache.path().name
    # A copy of the package with one byte changed in one module gets another key, hence another file.
    copy = tmp_path / "derivations"
    shutil.copytree(forms_cache._ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(forms_cache, "_ROOT", copy)
    assert forms_cache.source_key() == key
    (copy / "zeros.py").write_text((copy / "zeros.py").read_text() + "\n")
    assert forms_cache.source_key() != key


# --- the tree reader: a whitelist ----------------------------------------------------------------------------

def test_trees_round_trip_node_for_node():
    x = sp.IndexedBase("x")
    for e in [1 + (N - 1) * sp.sinc(sp.pi * omega) ** 2, sp.Eq(N, omega), sp.KroneckerDelta(N, omega),
              sp.Sum(x[N], (N, 1, 3)), sp.Integral(omega, (omega, 0, 1)), sp.Float("-3.1e-300", 50),
              sp.Rational(-3, 7), sp.I * sp.pi, sp.Function("P")(omega), sp.Piecewise((1, omega > 0), (0, True))]:
        back = treejson.load(json.loads(json.dumps(treejson.dump(e))))
        assert sp.srepr(back) == sp.srepr(e)
    assert treejson.load(treejson.dump(N)).is_integer  # assumptions kept: the model's N


@pytest.mark.parametrize("data", [
    ["expr", ["__import__", ["const", "pi"]]], ["expr", ["eval", "1+1"]], ["expr", ["Symbol", "x", {"evil": True}]],
    ["expr", ["Symbol", "x" * 200, {}]], ["expr", ["Symbol", "x\ny", {}]], ["expr", ["Integer", "1" * 5000]],
    ["expr", ["Integer", "0x10"]],
    ["expr", ["Rational", "1", "0"]], ["expr", ["Pow", ["Integer", "2"]]], ["object", {}], ["expr", "1+1"],
    ["expr", ["const", "os"]], ["expr", ["Float", "1", "99999999", 53]],
], ids=lambda d: json.dumps(d)[:40])
def test_the_tree_reader_refuses_what_it_does_not_write(data):
    with pytest.raises(treejson.Unreadable):
        treejson.load(data)

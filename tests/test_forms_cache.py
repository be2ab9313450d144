"""The derived-forms cache: what it holds is what the derivation gives, and verdicts do not depend on it."""

import pickle

import sympy as sp

from whitenoise_verify.derivations import claims, forms_cache, report


def test_a_cached_run_gives_the_same_rows_as_a_fresh_derivation(tmp_path, monkeypatch):
    monkeypatch.setenv("WHITENOISE_VERIFY_CACHE", str(tmp_path))
    monkeypatch.setenv("WHITENOISE_VERIFY_SYMBOLIC_WORKERS", "1")
    first = report.rows()
    assert forms_cache.path().exists()
    second = report.rows()
    assert [r.as_json() for r in first] == [r.as_json() for r in second]


def test_the_cached_forms_are_the_derived_ones(tmp_path, monkeypatch):
    monkeypatch.setenv("WHITENOISE_VERIFY_CACHE", str(tmp_path))
    report.derived_forms()
    with open(forms_cache.path(), "rb") as handle:
        cached = pickle.load(handle)
    for claim in claims():
        fresh = report.derive_forms(claim)
        for got, want in zip(cached[claim.id]["sides"], fresh["sides"]):
            assert sp.expand(got - want) == 0, claim.id
        assert cached[claim.id]["rebuilt"] == fresh["rebuilt"], claim.id


def test_an_unreadable_cache_is_rebuilt_not_trusted(tmp_path, monkeypatch):
    monkeypatch.setenv("WHITENOISE_VERIFY_CACHE", str(tmp_path))
    forms_cache.path().parent.mkdir(parents=True, exist_ok=True)
    forms_cache.path().write_bytes(b"not a pickle")
    assert forms_cache.load() is None
    forms = report.derived_forms()
    assert set(forms) == {c.id for c in claims()}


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
    import shutil

    copy = tmp_path / "derivations"
    shutil.copytree(forms_cache._ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(forms_cache, "_ROOT", copy)
    assert forms_cache.source_key() == key
    (copy / "zeros.py").write_text((copy / "zeros.py").read_text() + "\n")
    assert forms_cache.source_key() != key

"""Writes that respect what they replace: a symlink's target is written (the link stays), a device node, FIFO,
socket or directory is refused with exit 2 before any work, an existing file keeps its mode, an empty path is
refused, and /dev/stdout, /dev/stderr, /dev/null are written in place."""

import os
import re
import socket
import stat

import pytest

from whitenoise_verify.commands.cli import main
from whitenoise_verify.io import OutputError, check_target, write_atomic

CLAIMS = '''[[claim]]
id = "mean"
statement = "E[P] = 1 + (N-1)*sinc(pi*omega)^2"
basis = "complex"
'''


def test_a_symlink_is_followed_and_stays_a_link(tmp_path):
    target = tmp_path / "real" / "report.xml"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "link.xml"
    link.symlink_to(target)
    write_atomic(link, "new")
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "new"
    assert sorted(p.name for p in target.parent.iterdir()) == ["report.xml"]  # no temporary left beside it


def test_a_chain_of_links_and_a_dangling_link_write_the_file_they_name(tmp_path):
    final = tmp_path / "final.txt"
    (tmp_path / "b").symlink_to(final)  # dangling: final does not exist yet
    (tmp_path / "a").symlink_to(tmp_path / "b")
    write_atomic(tmp_path / "a", "x")
    assert final.read_text() == "x" and (tmp_path / "a").is_symlink() and (tmp_path / "b").is_symlink()


@pytest.mark.parametrize("mode", [0o600, 0o640, 0o444])
def test_an_existing_file_keeps_its_mode(tmp_path, mode):
    path = tmp_path / "f.txt"
    path.write_text("old")
    path.chmod(mode)
    write_atomic(path, "new")
    assert stat.S_IMODE(path.stat().st_mode) == mode and path.read_text() == "new"


def test_a_new_file_gets_the_umask_mode(tmp_path):
    umask = os.umask(0o027)
    try:
        write_atomic(tmp_path / "new.txt", "x")
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o640


def _special(tmp_path, kind: str):
    path = tmp_path / kind
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "socket":
        server = socket.socket(socket.AF_UNIX)
        server.bind(str(path))
        server.close()
    elif kind == "directory":
        path.mkdir()
    elif kind == "device":
        try:
            os.mknod(path, 0o600 | stat.S_IFCHR, os.makedev(1, 5))  # a copy of /dev/zero
        except PermissionError:
            return "/dev/zero"
    return str(path)


KINDS = [("fifo", "a FIFO (named pipe)"), ("socket", "a socket"), ("directory", "a directory"),
         ("device", "a character device")]


@pytest.mark.parametrize("kind,words", KINDS, ids=[k for k, _ in KINDS])
def test_special_files_are_refused_and_left_as_they_are(tmp_path, kind, words):
    path = _special(tmp_path, kind)
    before = os.stat(path)
    with pytest.raises(OutputError, match=re.escape(words)):
        write_atomic(path, "x")
    after = os.stat(path)
    assert (after.st_mode, after.st_ino, after.st_rdev) == (before.st_mode, before.st_ino, before.st_rdev)
    assert sorted(os.listdir(tmp_path)) == ([kind] if path.startswith(str(tmp_path)) else [])


def test_a_symlink_to_a_device_is_refused(tmp_path):
    (tmp_path / "link").symlink_to("/dev/zero")
    with pytest.raises(OutputError, match="a character device"):
        check_target(tmp_path / "link")


def test_dev_null_is_written_in_place():
    assert str(write_atomic("/dev/null", "discarded")) == "/dev/null"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.fixture
def claims_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "claims.toml").write_text(CLAIMS)
    return tmp_path


@pytest.mark.parametrize("kind,words", KINDS, ids=[k for k, _ in KINDS])
def test_junit_xml_onto_a_special_file_is_exit_2_before_any_claim_is_checked(claims_file, kind, words, capsys,
                                                                             monkeypatch):
    from whitenoise_verify.commands import check

    monkeypatch.setattr(check, "decide", lambda *a, **k: pytest.fail("a claim was checked"))
    path = _special(claims_file, kind)
    assert main(["check", "claims.toml", "--junit-xml", path]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and words in err and "--junit-xml" in err


def test_junit_xml_empty_is_refused(claims_file, capsys):
    assert main(["check", "claims.toml", "--junit-xml", ""]) == 2
    assert "--junit-xml '' is empty" in capsys.readouterr().err


def test_junit_xml_onto_a_symlink_writes_its_target_and_record_keeps_the_mode(claims_file, capsys):
    report = claims_file / "reports" / "junit.xml"
    report.parent.mkdir()
    (claims_file / "junit.xml").symlink_to(report)
    (claims_file / "claims.toml").chmod(0o600)
    assert main(["check", "claims.toml", "--junit-xml", "junit.xml", "--record"]) == 0
    assert (claims_file / "junit.xml").is_symlink() and report.read_text().startswith("<?xml")
    assert stat.S_IMODE((claims_file / "claims.toml").stat().st_mode) == 0o600
    assert "expected_verdict" in (claims_file / "claims.toml").read_text()


def test_junit_xml_to_dev_stdout_is_written_in_place(claims_file, capfd):
    assert main(["check", "claims.toml", "--junit-xml", "/dev/stdout"]) == 0
    out = capfd.readouterr().out
    assert out.startswith("<?xml") and "<testcase" in out and out.rstrip().endswith("JUnit report /dev/stdout")

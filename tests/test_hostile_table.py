"""The hostile-input probe as a table: every command, each case a real process with a time and memory bound.

Each case is a command line, the exit code it must end with and words of the one line it must print on stderr
(naming the bad value).  Every case runs as its own process, forked from one warm interpreter by
``hostile_driver.py`` (so a case costs its own work, not 1-3 s of start-up), with RLIMIT_AS 4 GiB (what
``prlimit --as`` sets), a CPU-time limit of CASE_CPU_SECONDS and a wall alarm of CASE_SECONDS stretched by the
load; the driver itself runs under ``timeout`` (DRIVER_SECONDS, stretched) and ``prlimit``.
Each case has its own empty working directory and TMPDIR, which must be as empty after as before: no file
left behind.  The inputs (FIFOs, links to /dev/zero, forged headers, sparse giant files, broken dialects)
are made once, read-only, in FIXTURES.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from limits import CORES, ran_past, run, stretched

USAGE, ENVIRONMENT = 2, 3
CASE_CPU_SECONDS = 60  # a bound on work, not a speed goal: each case ends in well under a second to a few seconds
CASE_SECONDS = 300  # wall, for a case that waits without working; stretched by the load (tests/limits.py)
DRIVER_SECONDS = 900  # the whole table takes about 60 s on an idle 2-core machine; stretched by the load
MEMORY = 4 << 30
BIG = "1" + "0" * 400
BOMB = "E[P] = " + "*".join(["123456789012345678901234567890"] * 11)


def _npy_header(shape) -> bytes:
    import io

    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": "<f8", "fortran_order": False, "shape": shape})
    return b"\x93NUMPY\x01\x00" + buffer.getvalue()[8:] if not buffer.getvalue().startswith(b"\x93NUMPY") \
        else buffer.getvalue()


def _claims(*entries: str) -> str:
    return "\n".join("[[claim]]\n" + e for e in entries)


GOOD_CLAIM = 'id = "a"\nstatement = "E[P] = 1 + (N-1)*sinc(pi*omega)^2"\n'


def make_fixtures(root: Path) -> None:
    rng = np.random.default_rng(0)
    (root / "plane.txt").write_text("".join(f"{x!r} {y!r}\n" for x, y in rng.random((32, 2)).tolist()))
    v = rng.normal(size=(32, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    (root / "sphere.txt").write_text("".join(" ".join(repr(c) for c in row) + "\n" for row in v.tolist()))
    v = rng.normal(size=(3000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    np.save(root / "sphere3000.npy", v)
    (root / "sphere3000.npy").rename(root / "sphere3000.txt")  # .npy content: read by its magic
    os.mkfifo(root / "fifo.txt")
    os.mkfifo(root / "fifo.toml")
    os.mkfifo(root / "fifo.obj")
    for name in ("zero.txt", "zero.npy", "zero.toml", "zero.ply", "zero.off"):
        (root / name).symlink_to("/dev/zero")
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(root / "socket.txt"))
    server.close()
    (root / "dir.txt").mkdir()
    for name, size in (("sparse.txt", (1 << 30) + 1), ("sparse.toml", (1 << 20) + 1), ("sparse.obj", (512 << 20) + 1)):
        with open(root / name, "wb") as handle:
            handle.truncate(size)
    (root / "forged.npy").write_bytes(_npy_header((2 * 10**12, 2)) + bytes(64))
    np.savez(root / "npz-as.npy", points=rng.random((8, 2)))
    np.savez(root / "two.npz", a=rng.random((8, 2)), b=rng.random((8, 2)))
    with zipfile.ZipFile(root / "forged.npz", "w") as archive:
        archive.writestr("p.npy", _npy_header((10**12, 2)) + bytes(64))
    np.save(root / "objects.npy", np.array([[object(), object()]], dtype=object), allow_pickle=True)
    np.save(root / "wrong-shape.npy", rng.random((8, 3)))
    texts = {
        "superscript.txt": "0.1 0.2\n0.5 0.²\n", "count-superscript.txt": "²\n0.1 0.2\n",
        "digits5000.txt": "0.1 " + "1" * 5000 + "\n", "count5000.txt": "1" * 5000 + "\n0.1 0.2\n",
        "nan.txt": "0.1 0.2\n0.3 nan\n", "inf.txt": "0.1 1e400\n", "fullwidth.txt": "０.1 0.2\n",
        "underscore.txt": "0.1 1_0\n", "hex.txt": "0x1 0.2\n", "three.txt": "0.1 0.2 0.3\n",
        "outside.txt": "0.1 1.5\n", "empty.txt": "", "comments.txt": "# nothing\n\n", "psa-wrong.txt": "5\n0.1 0.2\n",
        "long.txt": "0.5 " * 300_000, "not-utf8.txt": "0.1 0.2\n\udcff 0.3\n",
        "sphere-off.txt": "0 0 1.5\n", "sphere-zero.txt": "0 0 0\n", "sphere-two.txt": "0.1 0.2\n",
    }
    for name, text in texts.items():
        (root / name).write_bytes(text.encode("utf-8", errors="surrogateescape"))
    (root / "binary.txt").write_bytes(bytes(range(256)) * 4)
    (root / "utf16-nobom.txt").write_bytes("0.1 0.2\n".encode("utf-16-le"))
    claims = {
        "good.toml": _claims(GOOD_CLAIM),
        "deep.toml": "x = " + "[" * 100_000 + "]" * 100_000 + "\n",
        "date.toml": _claims(GOOD_CLAIM + "expected_verdict = 1979-05-27T07:32:00Z\n"),
        "precision.toml": _claims(GOOD_CLAIM + f"precision = {'9' * 400}\n"),
        "precision-nan.toml": _claims(GOOD_CLAIM + "precision = nan\n"),
        "bomb.toml": _claims('id = "b"\nstatement = "E[P] = N^(10^9)"\n'),
        "bomb2.toml": _claims(GOOD_CLAIM, 'id = "c"\nstatement = "E[P] = sinc(10^29 pi omega)"\n'),
        "nonsense.toml": "this is not toml = = =\n",
        "empty.toml": "",
        "duplicate.toml": _claims(GOOD_CLAIM, GOOD_CLAIM),
        "unknown-key.toml": _claims(GOOD_CLAIM + "color = 'red'\n"),
        "bad-id.toml": _claims('id = "a b!"\nstatement = "E[P] = 1"\n'),
        "list-basis.toml": _claims(GOOD_CLAIM + "basis = ['real']\n"),
        "int-statement.toml": _claims('id = "a"\nstatement = 7\n'),
        "torus-string.toml": _claims(GOOD_CLAIM + "torus = 'yes'\n"),
        "set-string.toml": _claims(GOOD_CLAIM + "expected_set = 'everywhere'\n"),
        "verdict-list.toml": _claims(GOOD_CLAIM + "expected_verdict = ['exact']\n"),
        "deep-set.toml": _claims(GOOD_CLAIM + "expected_set = " + "[" * 20 + "]" * 20 + "\n"),
        "huge-int-set.toml": _claims(GOOD_CLAIM + f"expected_set = [[{{q = {BIG}}}]]\n"),
        "too-many.toml": _claims(*[f'id = "c{k}"\nstatement = "E[P] = 1"\n' for k in range(201)]),
        "other-table.toml": "[settings]\nx = 1\n",
    }
    for name, text in claims.items():
        (root / name).write_text(text)
    (root / "not-utf8.toml").write_bytes(b'[[claim]]\nid = "a"\nstatement = "\xff"\n')
    import trimesh

    trimesh.creation.icosphere(subdivisions=2).export(root / "ico.off")
    meshes = {
        "free.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\ncurv 0 1 1 2\n",
        "odd.obj": "v 0 0 0\nbogus 1 2\n",
        "zero-index.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        "ahead.obj": "v 0 0 0\nf 1 2 3\n",
        "nan.obj": "v 0 0 nan\n",
        "super.obj": "v 0 0 ²\n",
        "counts.off": "OFF\n100000000 5 0\n0 0 0\n",
        "binary.off": "OFF BINARY\n",
        "forged.ply": "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n",
        "cut.ply": "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n" + "\0" * 40,
        "quad.stl": "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                    "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n",
        "big.off": "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1e300 0\n3 0 1 2\n",
        "nofaces.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        "two.off": "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n",
        "mesh.xyz": "0 0 0\n",
    }
    for name, text in meshes.items():
        (root / name).write_text(text)


def C(argv, code, fragment, name=None):
    return (name or " ".join(argv)[:70], argv, code, fragment)


F = "{F}"  # the fixtures directory, filled in when the cases run
MESH = f"{F}/ico.off"
P = f"{F}/plane.txt"
S = f"{F}/sphere.txt"

CASES = [
    # --- check: work bombs (issue 21) and huge numbers (issue 23) ------------------------------------------
    *[C(["check", s], USAGE, words) for s, words in [
        ("E[P] = N^(10^9)", "the power N^1000000000 has exponent 1000000000"),
        ("E[P] = N^N^N^N", "nests 3 transcendental functions"),
        ("E[P] = 2^(10^9 N)", "has 1000000000 in its exponent"),
        ("E[P] = (N+1)^10000", "the power (N + 1)^10000 has exponent 10000"),
        ("E[P] = sinc(10^9 pi omega)", "has the rate 1000000000 in omega"),
        ("E[P] = sinc(10^29 pi omega)", "has the rate 100000000000000000000000000000 in omega"),
        ("E[P] = exp(exp(exp(exp(omega))))", "nests 3 transcendental functions"),
        ("E[P] = sin(exp(exp(exp(omega))))", "nests 3 transcendental functions"),
        ("E[P] = omega^(10^9)", "the power omega^1000000000"),
        ("E[P] = sinc(pi omega)^(10^9)", "the power sinc(pi*omega)^1000000000"),
        ("E[P] = 2^14000", "the power 2^14000 is too large"),
        ("E[P] = 10^9999", "the power 10^9999 is too large"),
        ("E[P] = 10^10^10", "is too large"),
        ("E[P] = 9^(9^9)", "is too large"),
        ("E[P] = (2 N)^(10^9)", "(2*N)^1000000000"),
        ("E[P] = ((((3 N)^64)^64)^64)^64", "would build exponents or numbers beyond the limits"),
        ("E[P] = (1 + N + omega + sinc(pi omega))^40", "expands to about 1.23e+04 terms"),
        ("E[P]^64 = 1", "the term E[P]^64 has degree 128 in omega"),
        ("E[P] = sin(pi omega/15)*sin(pi omega/16)", "reach Q = 240"),
        ("E[P] = sinc(65 pi omega)", "has the rate 65 in omega"),
        ("E[P] = exp(exp(10^299))", "has an argument of size 1e+299"),
        ("E[P] = exp(10^5 omega)", "has 100000 in its argument"),
        (BOMB, "a number of 321 digits"),
        ("E[P] = 1" + "0" * 31, "has more than 30 digits"),
        ("E[P] = " + "(" * 31 + "1" + ")" * 31, "nests brackets deeper than 30"),
        ("E[P] = " + "1+" * 600 + "1", "characters is too long; at most 1000"),
    ]],
    # --- check: statements and options that are not statements -------------------------------------------
    *[C(["check", s], USAGE, words) for s, words in [
        ("", "statement '' has no '='"), ("E[P]", "has no '='"), ("E[P] = 1 = 2", "2 '=' signs"),
        ("E[P] = __import__('os')", "unexpected character"), ("E[P] = eval(1)", "unknown name 'eval'"),
        ("E[P] = 1/0", "divides by zero"), ("E[P] = x", "unknown name 'x'"), ("E[P] = (1", "never closed"),
        ("E[P] = 1)", "closes nothing"), ("E[P^3] = 1", "only E[P] and E[P^2]"), ("E[P] =", "ends too early"),
        ("E[P] = w1", "is a torus frequency"), ("E[P] = 1 ²", "unexpected character '²'"),
        ("E[P] = ١٢", "unexpected character"),
    ]],
    C(["check", "E[P] = omega", "--torus"], USAGE, "omega is a 1D quantity"),
    C(["check", "E[P] = 1", "--basis", "cos-cos"], USAGE, "(cos-cos is a torus basis: add --torus)"),
    C(["check", "E[P] = 1", "--basis", "imaginary"], USAGE, "basis='imaginary' is not a basis"),
    C(["check", "E[P] = 1", "--precision", "nan"], USAGE, "precision=nan must be a positive number"),
    C(["check", "E[P] = 1", "--precision", "-1"], USAGE, "precision=-1.0 must be a positive number"),
    C(["check", "E[P] = 1", "--time-limit", "0"], USAGE, "time-limit=0 must be a number from 1 to 3600"),
    C(["check", "E[P] = 1", "--time-limit", "1e309"], USAGE, "time-limit=inf must be a number from 1 to 3600"),
    C(["check", "E[P] = 1", "--memory-limit", "nan"], USAGE, "memory-limit=nan must be a number from 1 to 64"),
    C(["check", "E[P] = 1", "--montecarlo", "--runs", "1e8"], USAGE, "runs=100000000 must be an integer >= 100"),
    C(["check", "E[P] = 1", "--montecarlo", "--runs", "1e7", "--N", "1000"], USAGE, "= 1e+10 samples; at most 2e+08"),
    C(["check", "E[P] = 1", "--montecarlo", "--runs", "nan"], USAGE, "runs='nan' is not an integer"),
    C(["check", "E[P] = 1", "--montecarlo", "--runs", BIG], USAGE, "is not an integer"),
    C(["check", "E[P] = 1", "--montecarlo", "--N", "0"], USAGE, "N=0 must be an integer >= 1"),
    C(["check", "E[P] = 1", "--montecarlo", "--N", "2000"], USAGE, "N=2000 must be an integer >= 1 and <= 1024"),
    C(["check", "E[P] = 1", "--montecarlo", "--seed", "-1"], USAGE, "seed=-1 must be an integer from 0"),
    C(["check", "E[P] = 1", "--montecarlo", "--seed", str(2**64)], USAGE, f"seed={2**64} must be an integer"),
    C(["check", "E[P] = 1", "--junit-xml", "x.xml"], USAGE, "--junit-xml and --record need a FILE.toml"),
    C(["check", "E[P] = 1", "--record"], USAGE, "--junit-xml and --record need a FILE.toml"),
    # --- check FILE.toml ------------------------------------------------------------------------------------
    C(["check", f"{F}/fifo.toml"], USAGE, "fifo.toml: a FIFO (named pipe), not a claims file"),
    C(["check", f"{F}/zero.toml"], USAGE, "zero.toml: a character device, not a claims file"),
    C(["check", f"{F}/sparse.toml"], USAGE, "sparse.toml: 1 MiB, more than a claims file may hold (1 MiB)"),
    C(["check", f"{F}/missing.toml"], USAGE, "missing.toml: cannot be read (no such file)"),
    C(["check", f"{F}/deep.toml"], USAGE, "deep.toml: arrays or tables nested too deeply"),
    C(["check", f"{F}/date.toml"], USAGE, "expected_verdict: a datetime (1979-05-27 07:32:00+00:00) is not allowed"),
    C(["check", f"{F}/precision.toml"], USAGE, "precision, an integer of 400 digits"),
    C(["check", f"{F}/precision-nan.toml"], USAGE, "precision=nan must be a positive number"),
    C(["check", f"{F}/bomb.toml"], USAGE, "claim 'b': the power N^1000000000 has exponent 1000000000"),
    C(["check", f"{F}/bomb2.toml"], USAGE, "claim 'c': the term sinc(100000000000000000000000000000*pi*omega)"),
    C(["check", f"{F}/nonsense.toml"], USAGE, "nonsense.toml: not valid TOML"),
    C(["check", f"{F}/empty.toml"], USAGE, "expected one or more [[claim]] tables"),
    C(["check", f"{F}/other-table.toml"], USAGE, "expected one or more [[claim]] tables and nothing else"),
    C(["check", f"{F}/duplicate.toml"], USAGE, "id 'a' is used twice"),
    C(["check", f"{F}/unknown-key.toml"], USAGE, "unknown key(s) color"),
    C(["check", f"{F}/bad-id.toml"], USAGE, "id='a b!' must be 1 to 80 letters"),
    C(["check", f"{F}/list-basis.toml"], USAGE, "basis must be a string, not list"),
    C(["check", f"{F}/int-statement.toml"], USAGE, "statement must be a string"),
    C(["check", f"{F}/torus-string.toml"], USAGE, "torus and latex must be true or false"),
    C(["check", f"{F}/set-string.toml"], USAGE, "expected_set='everywhere' is not a set: a list of alternatives"),
    C(["check", f"{F}/verdict-list.toml"], USAGE, "expected_verdict=['exact'] is not a verdict; allowed: 'exact'"),
    C(["check", f"{F}/deep-set.toml"], USAGE, "expected_set: nested deeper than 8"),
    C(["check", f"{F}/huge-int-set.toml"], USAGE, "expected_set: an integer of 401 digits"),
    C(["check", f"{F}/too-many.toml"], USAGE, "201 claims; at most 200 in one file"),
    C(["check", f"{F}/not-utf8.toml"], USAGE, "is not UTF-8"),
    C(["check", f"{F}/good.toml", "--junit-xml", ""], USAGE, "--junit-xml '' is empty"),
    C(["check", f"{F}/good.toml", "--junit-xml", f"{F}/fifo.txt"], USAGE, "a FIFO (named pipe)"),
    C(["check", f"{F}/good.toml", "--junit-xml", "/dev/zero"], USAGE, "'/dev/zero' is a character device"),
    C(["check", f"{F}/good.toml", "--junit-xml", f"{F}/dir.txt"], USAGE, "is a directory"),
    # A missing directory is created (as latex -o does); one under a file cannot be.
    C(["check", f"{F}/good.toml", "--junit-xml", f"{P}/x.xml"], USAGE, "/plane.txt' cannot be created or written"),
    C(["check", f"{F}/good.toml", "--montecarlo"], USAGE, "--montecarlo, --torus and --latex apply to one"),
    # --- torus-rings: files that are not files, numbers the readers do not expect ---------------------------
    *[C(["torus-rings", f"{F}/{name}"], USAGE, words) for name, words in [
        ("fifo.txt", "a FIFO (named pipe), not a point file"), ("zero.txt", "a character device, not a point file"),
        ("zero.npy", "a character device"), ("socket.txt", "a socket, not a point file"),
        ("dir.txt", "a directory, not a point file"), ("missing.txt", "cannot be read (no such file)"),
        ("sparse.txt", "1 GiB, more than a point file may hold (1 GiB)"),
        ("forged.npy", "declares shape (2000000000000, 2) of float64"),
        ("two.npz", "holding 2 member(s) (a.npy, b.npy)"), ("forged.npz", "(p.npy): the .npy header declares"),
        ("objects.npy", "dtype object"), ("wrong-shape.npy", "shape (8, 3)"),
        ("superscript.txt", "column 5, '0.²' is not a number"),
        ("count-superscript.txt", "count-superscript.txt:1: '²' is not a point"),
        ("digits5000.txt", "a number of 5000 characters; at most 40"),
        ("count5000.txt", "(2 numbers expected, found 1 field)"), ("nan.txt", "not a finite number (column 5: 'nan')"),
        ("inf.txt", "1e400 is beyond float64's range"), ("fullwidth.txt", "'０.1' is not a number"),
        ("underscore.txt", "'1_0' is not a number"), ("hex.txt", "'0x1' is not a number"),
        ("three.txt", "(2 numbers expected, found 3 fields)"), ("outside.txt", "point (0.1, 1.5) is outside"),
        ("empty.txt", "no points in the file"), ("comments.txt", "no points in the file"),
        ("psa-wrong.txt", "the psa count line says 5 points, the file holds 1"),
        ("long.txt", "long.txt: line 1 is longer than 1048576 bytes"), ("not-utf8.txt", "is not UTF-8"),
        ("binary.txt", "a binary file"), ("utf16-nobom.txt", "UTF-16 text needs a byte-order mark"),
    ]],
    C(["torus-rings", ""], USAGE, "the point file path '' is empty"),
    C(["torus-rings", P, "--rings", "1e300"], USAGE, "rings=100000000000... (301 digits) must be an integer"),
    C(["torus-rings", P, "--rings", "0"], USAGE, "rings=0 must be an integer >= 1"),
    C(["torus-rings", P, "--rings", "nan"], USAGE, "rings='nan' is not an integer"),
    C(["torus-rings", P, "--ring-width", "1e309"], USAGE, "ring width '1e309' is not a number"),
    C(["torus-rings", P, "--ring-width", "²"], USAGE, "ring width '²' is not a number"),
    C(["torus-rings", P, "--ring-width", "inf"], USAGE, "ring width 'inf' is not a number"),
    C(["torus-rings", P, "--ring-width", "0"], USAGE, "ring width '0' must be a number > 0"),
    C(["torus-rings", P, "--ring-width", "-2"], USAGE, "ring width '-2' must be a number > 0"),
    C(["torus-rings", P, "--ring-width", "1/0"], USAGE, "ring width '1/0' is not a number"),
    C(["torus-rings", P, "--rings", "1000000", "--ring-width", "2"], USAGE, "reach |k| = 2e+06; at most 1e+06"),
    C(["torus-rings", P, "--rings", "5000"], USAGE, "grid of wavevectors"),
    C(["torus-rings", P, "--psa", "--rings", "3"], USAGE, "--psa sets psa's rings"),
    C(["torus-rings", P, "--band-sets", "1e9"], USAGE, "band-sets=1000000000 must be an integer >= 10"),
    C(["torus-rings", P, "--plot", ""], USAGE, "--plot '' is empty"),
    C(["torus-rings", P, "--plot", f"{P}/sub/fig"], USAGE, "/plane.txt/sub' cannot be created or written"),
    C(["torus-rings", P, "--N", "5"], USAGE, "--N describes generated sets"),
    C(["torus-rings", "--generate", "g", "--N", BIG], USAGE, "N='1000000000000000000000000000000000000...' is not an"),
    C(["torus-rings", "--generate", "g", "--N", "1e15"], USAGE,
      "N=1000000000000000 points needs about 2.98e+08 GiB (limit 1 GiB)"),
    C(["torus-rings", "--generate", "g", "--K", "1e9"], USAGE, "--generate of K=1000000000 sets"),
    C(["torus-rings", "--generate", "g", "--N", "1e400"], USAGE, "N='1e400' is not an integer"),
    C(["torus-rings", "--generate", "g", "--seed", "-1"], USAGE, "seed=-1 must be an integer from 0"),
    C(["torus-rings", "--generate", ""], USAGE, "--generate '' is empty"),
    C(["torus-rings", "--generate", "g", P], USAGE, "writes point sets and reads none"),
    C(["torus-rings"], USAGE, "torus-rings needs point files, or --generate DIR"),
    # --- sphere-rings -------------------------------------------------------------------------------------------
    *[C(["sphere-rings", f"{F}/{name}"], USAGE, words) for name, words in [
        ("fifo.txt", "a FIFO (named pipe)"), ("zero.txt", "a character device"), ("dir.txt", "a directory"),
        ("sparse.txt", "more than a point file may hold"), ("sphere-off.txt", "off the unit sphere"),
        ("sphere-two.txt", "is not a point 'x y z'"), ("superscript.txt", "is not a point 'x y z'"),
        ("forged.npy", "points need a real array of shape (N, 3)"),
    ]],
    C(["sphere-rings", f"{F}/sphere-zero.txt", "--normalize"], USAGE, "the zero vector has no direction"),
    C(["sphere-rings", S, "--lmax", "0"], USAGE, "lmax=0 must be an integer >= 1 and <= 64"),
    C(["sphere-rings", S, "--lmax", "1e300"], USAGE, "lmax=100000000000... (301 digits) must be an integer"),
    C(["sphere-rings", S, "--lmax", "65"], USAGE, "lmax=65 must be an integer >= 1 and <= 64"),
    C(["sphere-rings", S, "--plot", ""], USAGE, "--plot '' is empty"),
    C(["sphere-rings", "--generate", "g", "--K", "1e9"], USAGE, "--generate of K=1000000000 sets"),
    # --- surface-rings ------------------------------------------------------------------------------------------
    *[C(["surface-rings", f"{F}/{name}", "--check", "100"], USAGE, words) for name, words in [
        ("fifo.obj", "a FIFO (named pipe), not a mesh"), ("zero.ply", "a character device, not a mesh"),
        ("zero.off", "a character device, not a mesh"), ("sparse.obj", "512 MiB, more than a mesh may hold"),
        ("missing.obj", "cannot be read (no such file)"), ("free.obj", "free.obj:4: 'curv': freeform"),
        ("odd.obj", "odd.obj:2: 'bogus' is not an OBJ statement"),
        ("zero-index.obj", "face corner '0' is out of range"), ("ahead.obj", "face corner '2' is out of range"),
        ("nan.obj", "'nan' is not a number"), ("super.obj", "'²' is not a number"),
        ("counts.off", "the counts say 100000000 vertices and 5 faces"), ("binary.off", "binary OFF is not read"),
        ("forged.ply", "declares 2000000000 vertex elements"), ("cut.ply", "more than its 40 bytes of data"),
        ("quad.stl", "facet 1 has 4 vertices"), ("big.off", "has a coordinate beyond 1e+50"),
        ("nofaces.obj", "mesh has no faces"), ("two.off", "2 connected components"),
        ("mesh.xyz", "has an unknown extension"),
    ]],
    C(["surface-rings", MESH, "--modes", "0", "--check", "100"], USAGE, "modes=0 must be an integer >= 1"),
    C(["surface-rings", MESH, "--modes", "1e9", "--check", "100"], USAGE, "modes=1000000000 must be an integer >= 1"),
    C(["surface-rings", MESH, "--modes", "600", "--check", "100"], USAGE, "modes=600 must be an integer from 1 to"),
    C(["surface-rings", MESH, "--band-width", "1e-300", "--check", "100"], USAGE, "band width=1e-300 must be"),
    C(["surface-rings", MESH, "--band-width", "inf", "--check", "100"], USAGE, "band width=inf must be a number"),
    C(["surface-rings", MESH, "--band-width", "nan", "--check", "100"], USAGE, "band width=nan must be a number"),
    C(["surface-rings", MESH, "--band-width", "1e-8", "--modes", "6", "--check", "100"], USAGE,
      "cuts sqrt(lambda) up to"),
    C(["surface-rings", MESH, "--tolerance", "-1", "--check", "100"], USAGE, "tolerance=-1.0 must be a finite"),
    C(["surface-rings", MESH, "--check", "1e9"], USAGE, "check=1000000000 must be an integer >= 2 and <= 2000000"),
    C(["surface-rings", MESH, "--check", "0"], USAGE, "check=0 must be an integer >= 2"),
    C(["surface-rings", MESH, "--check", BIG], USAGE, "is not an integer"),
    C(["surface-rings", MESH, "--generate", "g", "--N", BIG], USAGE, "N='1000000000000000000000000000000000000..."),
    C(["surface-rings", MESH, "--generate", "g", "--N", "1e7", "--K", "1e4"], USAGE, "points; at most 3e+07"),
    C(["surface-rings", MESH, "--generate", "g", "--K", "1e9"], USAGE, "K=1000000000 must be an integer >= 1"),
    C(["surface-rings", MESH, "--generate", ""], USAGE, "--generate '' is empty"),
    C(["surface-rings", MESH, S, "--envelope", "1e9"], USAGE, "envelope=1000000000 must be an integer >= 1"),
    C(["surface-rings", MESH, f"{F}/sphere3000.txt", "--envelope", "100000", "--modes", "6", "--tolerance", "0.05"],
      USAGE, "--envelope 100000 draws 3e+08 points (R x K x N); at most 2e+08"),
    C(["surface-rings", MESH, S, "--plot", ""], USAGE, "--plot '' is empty"),
    C(["surface-rings", MESH, f"{F}/fifo.txt", "--modes", "6"], USAGE, "a FIFO (named pipe), not a point file"),
    C(["surface-rings", MESH, f"{F}/forged.npy", "--modes", "6"], USAGE, "points need a real array of shape (N, 3)"),
    C(["surface-rings", MESH, "--seed", "-3", "--check", "100"], USAGE, "seed=-3 must be an integer from 0"),
    C(["surface-rings", MESH], USAGE, "surface-rings needs point files after MESH"),
    C(["surface-rings", MESH, "--check", "100", "--generate", "g"], USAGE, "give point files, --generate or --check"),
    # --- sphere, torus --------------------------------------------------------------------------------------------
    C(["sphere", BIG, "0"], USAGE, "l='1000000000000000000000000000000000000...' is not an integer"),
    C(["sphere", "1e400", "0"], USAGE, "l='1e400' is not an integer"),
    C(["sphere", "3", "1", "--N", "1e400"], USAGE, "N='1e400' is not an integer"),
    C(["sphere", "3", "-4"], USAGE, "m=-4 must be an integer with |m| <= l = 3"),
    C(["sphere", "51", "0"], USAGE, "l=51 is above the bound l <= 50"),
    C(["torus", "1e401", "0"], USAGE, "omega component '1e401' is out of range: the exponent must be within +-400"),
    C(["torus", "0.3", "-inf"], USAGE, "omega component '-inf' must be a finite real number"),
    C(["torus", "-nan", "0.3"], USAGE, "omega component '-nan' must be a finite real number"),
    C(["torus", "0.3", "²"], USAGE, "omega component '²' is not a number"),
    C(["torus", "0.3", "0.3", "--N", BIG[:200]], USAGE, "is not an integer"),
    # --- montecarlo -------------------------------------------------------------------------------------------------
    C(["montecarlo", "--runs", "1e300"], USAGE, "runs=100000000000... (301 digits) must be from"),
    C(["montecarlo", "--runs", "nan"], USAGE, "runs='nan' is not an integer"),
    C(["montecarlo", "--runs", "1.5"], USAGE, "runs='1.5' is not an integer"),
    C(["montecarlo", "--runs", "10"], USAGE, "runs=10 must be from"),
    C(["montecarlo", "--budget", "nan"], USAGE, "budget=nan must be a positive number of seconds"),
    C(["montecarlo", "--budget", "-1"], USAGE, "budget=-1.0 must be a positive number of seconds"),
    C(["montecarlo", "--budget", "1e309"], USAGE, "budget=inf must be a positive number of seconds"),
    C(["montecarlo", "--workers", "0"], USAGE, "workers=0 must be an integer >= 1"),
    C(["montecarlo", "--workers", BIG[:200]], USAGE, "is not an integer"),
    C(["montecarlo", "--seed", "-1"], USAGE, "seed=-1 must be an integer from 0 to 2**63 - 1"),
    C(["montecarlo", "--seed", str(2**64)], USAGE, f"seed={2**64} must be an integer from 0"),
    C(["montecarlo", "--scheduler", "not an address"], USAGE, "scheduler='not an address' must be a Dask"),
    C(["montecarlo", "--runs", "2000", "--budget", "5"], USAGE, "not allowed with argument"),
    # --- latex, plot, bench, symbolic, the main command ----------------------------------------------------------
    C(["latex", "-o", ""], USAGE, "-o '' is empty"),
    C(["latex", "-o", "/dev/zero"], USAGE, "-o '/dev/zero' is not a writable directory"),
    C(["latex", "-o", f"{F}/fifo.txt"], USAGE, "is not a writable directory"),
    C(["latex", "-o", f"{F}/plane.txt/out"], USAGE, "is not a writable directory"),
    C(["plot", "-o", ""], USAGE, "-o '' is empty"),
    C(["plot", "-o", "/dev/null"], USAGE, "-o '/dev/null' is not a writable directory"),
    C(["plot", "--seed", "1e400"], USAGE, "seed='1e400' is not an integer"),
    C(["bench", "--repeat", "1e9"], USAGE, "repeat='1e9' is not an integer"),
    C(["bench", "--repeat", "21"], USAGE, "repeat=21 must be from 1 to 20"),
    C(["symbolic", "--json=1"], USAGE, "ignored explicit argument '1'"),
    C(["--verbose=yes"], USAGE, "ignored explicit argument 'yes'"),
    C(["bogus"], USAGE, "invalid choice: 'bogus'"),
]


def _ending(result: dict) -> str:
    """Which bound ended a case, in words."""
    signum = result["signal"]
    if signum == signal.SIGXCPU:
        return f"ran past its CPU-time bound of {result['cpu_bound']} s (RLIMIT_CPU)"
    if signum == signal.SIGALRM:
        return f"ran past its wall bound of {result['wall_bound']} s (load {result['load']:.1f} on {CORES} cores)"
    if signum == signal.SIGKILL:
        return f"killed (SIGKILL) after {result['seconds']:.0f} s: the CPU-time hard bound, or out of memory"
    return f"killed by {signal.Signals(signum).name} after {result['seconds']:.0f} s"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """Every case run once, two at a time, by the driver under timeout and prlimit."""
    root = tmp_path_factory.mktemp("hostile")
    fixtures = root / "fixtures"
    fixtures.mkdir()
    make_fixtures(fixtures)
    snapshot = {str(p): p.stat().st_mtime_ns for p in fixtures.rglob("*") if not p.is_fifo()}
    cases = []
    for k, (name, argv, _, _) in enumerate(CASES):
        base = root / f"case{k:03d}"
        (base / "work").mkdir(parents=True)
        (base / "tmp").mkdir()
        cases.append({"id": name, "argv": [a.replace(F, str(fixtures)) for a in argv], "cwd": str(base / "work"),
                      "tmp": str(base / "tmp"), "cpu_seconds": CASE_CPU_SECONDS,
                      "seconds": int(stretched(CASE_SECONDS)), "memory": MEMORY})
    (root / "cases.json").write_text(json.dumps(cases))
    driver = Path(__file__).with_name("hostile_driver.py")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "WHITENOISE_VERIFY_SYMBOLIC_WORKERS": "1"}
    bound = stretched(DRIVER_SECONDS)
    done = subprocess.run(["timeout", "-k", "10", f"{bound:.0f}", "prlimit", f"--as={8 << 30}", "--",
                           sys.executable, str(driver), str(root / "cases.json"), str(root / "results.json")],
                          capture_output=True, text=True, env=env)
    assert done.returncode != 124, ran_past(f"the hostile-input driver ({len(cases)} cases)", bound)
    assert done.returncode == 0, done.stderr[-3000:]
    by_id = {r["id"]: r for r in json.loads((root / "results.json").read_text())}
    after = {str(p): p.stat().st_mtime_ns for p in fixtures.rglob("*") if not p.is_fifo()}
    assert after == snapshot, "a case changed its inputs"
    return {k: (by_id[c["id"]], Path(c["cwd"]), Path(c["tmp"])) for k, c in enumerate(cases)}


def test_the_table_has_at_least_150_cases_over_every_command():
    assert len(CASES) >= 150
    assert len({name for name, _, _, _ in CASES}) == len(CASES)
    commands = {argv[0] for _, argv, _, _ in CASES if argv and not argv[0].startswith("-")}
    assert commands >= {"check", "torus-rings", "sphere-rings", "surface-rings", "sphere", "torus", "montecarlo",
                        "latex", "plot", "bench", "symbolic"}


@pytest.mark.parametrize("k", range(len(CASES)), ids=[c[0] for c in CASES])
def test_a_hostile_input_is_one_line_with_its_code_in_bounded_time_and_leaves_nothing(results, k):
    _, _, code, fragment = CASES[k]
    result, work, tmp = results[k]
    assert result["signal"] is None, _ending(result)
    err = result["stderr"]
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("whitenoise-verify: "), err
    assert fragment in lines[0], lines[0]
    assert result["code"] == code, (result["code"], lines[0])
    assert list(work.iterdir()) == [] and list(tmp.iterdir()) == [], "a file was left behind"


def _run_one(tmp_path, argv: list[str], cpu_seconds: int) -> dict:
    """One case through the driver, as the table's are."""
    (tmp_path / "work").mkdir()
    (tmp_path / "tmp").mkdir()
    case = {"id": "one", "argv": argv, "cwd": str(tmp_path / "work"), "tmp": str(tmp_path / "tmp"),
            "cpu_seconds": cpu_seconds, "seconds": 600, "memory": MEMORY}
    (tmp_path / "cases.json").write_text(json.dumps([case]))
    done = run([sys.executable, str(Path(__file__).with_name("hostile_driver.py")), str(tmp_path / "cases.json"),
                str(tmp_path / "results.json")], 300, capture_output=True, text=True,
               env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    assert done.returncode == 0, done.stderr[-3000:]
    (result,) = json.loads((tmp_path / "results.json").read_text())
    return result


def test_a_case_past_its_cpu_bound_is_ended_by_sigxcpu_and_said_so(tmp_path):
    """The bound on a case's work is CPU time, which load does not move; the message names it."""
    result = _run_one(tmp_path, ["montecarlo", "--runs", "1e8", "--workers", "1"], 1)
    assert result["signal"] == signal.SIGXCPU and result["seconds"] < 300
    assert _ending(result) == "ran past its CPU-time bound of 1 s (RLIMIT_CPU)"


def test_a_worker_killed_by_its_cpu_limit_is_one_line_and_exit_3(tmp_path):
    """A worker that dies (the OOM killer, a CPU-time limit, a kill) is the machine's failure, not a bug."""
    result = _run_one(tmp_path, ["montecarlo", "--runs", "1e8", "--workers", "2"], 2)
    assert result["signal"] is None, _ending(result)
    assert result["code"] == ENVIRONMENT and "Traceback" not in result["stderr"], result["stderr"][-2000:]
    assert result["stderr"].strip().splitlines()[-1] == (
        "whitenoise-verify: error: a Monte Carlo worker process killed by SIGXCPU (its CPU-time limit); the run "
        "was stopped")

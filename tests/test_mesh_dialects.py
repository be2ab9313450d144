"""Mesh files as tools write them: OBJ with texture coordinates, normals, negative indices, polygons, groups,
materials and comments reads as the plain file and gives the same bands; PLY (ASCII, binary both byte orders),
OFF and STL (ASCII and binary) written by trimesh and meshio read to the mesh written; broken dialects are one
line naming the file and line."""

import json
import math

import meshio
import numpy as np
import pytest
import trimesh

from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.surfaces.formats import read_mesh_file


def quad_torus(major: int = 16, minor: int = 8):
    """A torus as a grid of quads (vertices, quads): the natural polygon mesh of a torus."""
    u, v = np.meshgrid(np.arange(major) * 2 * math.pi / major, np.arange(minor) * 2 * math.pi / minor, indexing="ij")
    radius = 1 + 0.4 * np.cos(v)
    vertices = np.stack([radius * np.cos(u), radius * np.sin(u), 0.4 * np.sin(v)], axis=2).reshape(-1, 3)
    at = lambda i, j: (i % major) * minor + (j % minor)  # noqa: E731
    quads = [(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)) for i in range(major) for j in range(minor)]
    return vertices, np.array(quads)


def fan(quads):
    return np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])


def plain_obj(vertices, triangles) -> str:
    return "".join(f"v {x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in vertices) + \
        "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in triangles)


def dialect_obj(vertices, quads) -> str:
    """The same surface as an exporter writes it: comments, mtllib, groups, materials, smoothing, more texture
    coordinates than vertices (UV seams), normals, quads with v/vt/vn, v//vn and negative indices, a continuation."""
    lines = ["# Blender 4.2 OBJ File: 'torus.blend'", "# www.blender.org", "mtllib torus.mtl", "o Torus"]
    lines += [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in vertices]
    lines += [f"vt {k / (len(vertices) + 7):.6f} 0.5" for k in range(len(vertices) + 7)]  # vt outnumber v
    lines += ["vn 0.0000 0.0000 1.0000", "vn 0.0000 1.0000 0.0000"]
    lines += ["g ring_a", "usemtl Material.001", "s off"]
    n = len(vertices)
    for k, q in enumerate(quads):
        if k == len(quads) // 2:
            lines += ["g ring_b", "usemtl Material.002", "s 1", ""]
        if k % 3 == 0:
            corners = [f"{i + 1}/{(i + 3) % (n + 7) + 1}/{1 + k % 2}" for i in q]
        elif k % 3 == 1:
            corners = [f"{i - n}//{2}" for i in q]  # negative: relative to the n vertices read so far
        else:
            corners = [f"{i + 1}/{i + 2}" for i in q]
        if k == 5:
            lines.append(f"f {corners[0]} {corners[1]} \\")
            lines.append(f"  {corners[2]} {corners[3]}  # a continued line")
        else:
            lines.append("f " + " ".join(corners))
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def torus_files(tmp_path_factory):
    directory = tmp_path_factory.mktemp("dialects")
    vertices, quads = quad_torus()
    (directory / "plain.obj").write_text(plain_obj(vertices, fan(quads)))
    (directory / "dialect.obj").write_text(dialect_obj(vertices, quads))
    (directory / "crlf.obj").write_bytes(dialect_obj(vertices, quads).replace("\n", "\r\n").encode())
    return directory, vertices, fan(quads)


def test_the_obj_dialect_reads_to_the_plain_files_mesh(torus_files):
    directory, vertices, triangles = torus_files
    for name in ("plain.obj", "dialect.obj", "crlf.obj"):
        read_v, read_f = read_mesh_file(str(directory / name), ".obj")
        assert np.array_equal(read_v, vertices) and np.array_equal(read_f, triangles), name


def test_the_obj_dialects_give_the_same_bands_as_the_plain_file(torus_files, capsys):
    directory, _, _ = torus_files
    assert main(["surface-rings", str(directory / "plain.obj"), "--generate", str(directory / "sets"), "--N", "64",
                 "--K", "3", "--modes", "12"]) == 0
    files = sorted(str(p) for p in (directory / "sets").iterdir())
    capsys.readouterr()
    reports = []
    for name in ("plain.obj", "dialect.obj", "crlf.obj"):
        assert main(["surface-rings", str(directory / name), *files, "--modes", "12", "--json"]) == 0
        report = json.loads(capsys.readouterr().out)
        report.pop("mesh")
        reports.append(report)
    assert reports[0]["bands"] and reports[0] == reports[1] == reports[2]


def test_an_obj_with_more_texture_coordinates_than_vertices_is_read(tmp_path):
    sphere = trimesh.creation.icosphere(subdivisions=1)
    n = len(sphere.vertices)
    text = "".join(f"v {x} {y} {z}\n" for x, y, z in sphere.vertices)
    text += "".join(f"vt {k / (n + 7)} 0\n" for k in range(n + 7))
    text += "".join(f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}\n" for a, b, c in sphere.faces)
    (tmp_path / "textured.obj").write_text(text)
    vertices, faces = read_mesh_file(str(tmp_path / "textured.obj"), ".obj")
    assert np.allclose(vertices, sphere.vertices) and np.array_equal(faces, sphere.faces)


def _source():
    mesh = trimesh.creation.icosphere(subdivisions=2)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def _same_surface(read, vertices, faces, merged: bool):
    read_v, read_f = read
    if not merged:
        assert np.allclose(read_v, vertices, atol=1e-6) and np.array_equal(read_f, faces)
        return
    # STL: corners merged in order of appearance; compare the triangles as coordinates
    assert len(read_v) == len(vertices) and len(read_f) == len(faces)
    assert np.allclose(read_v[read_f], vertices[faces], atol=1e-6)


WRITERS = {
    "trimesh ply ascii": (".ply", lambda m, p: m.export(p, file_type="ply", encoding="ascii"), False),
    "trimesh ply binary": (".ply", lambda m, p: m.export(p, file_type="ply", encoding="binary"), False),
    "trimesh off": (".off", lambda m, p: m.export(p, file_type="off"), False),
    "trimesh obj": (".obj", lambda m, p: m.export(p, file_type="obj", include_normals=True), False),
    "trimesh stl binary": (".stl", lambda m, p: m.export(p, file_type="stl"), True),
    "trimesh stl ascii": (".stl", lambda m, p: m.export(p, file_type="stl_ascii"), True),
    "meshio ply ascii": (".ply", lambda m, p: _meshio(m, p, "ply", binary=False), False),
    "meshio ply binary": (".ply", lambda m, p: _meshio(m, p, "ply", binary=True), False),
    "meshio off": (".off", lambda m, p: _meshio(m, p, "off"), False),
    "meshio obj": (".obj", lambda m, p: _meshio(m, p, "obj"), False),
    "meshio stl ascii": (".stl", lambda m, p: _meshio(m, p, "stl", binary=False), True),
    "meshio stl binary": (".stl", lambda m, p: _meshio(m, p, "stl", binary=True), True),
}


def _meshio(mesh, path, fmt, **options):
    meshio.write(path, meshio.Mesh(mesh.vertices, [("triangle", mesh.faces)]), file_format=fmt, **options)


@pytest.mark.parametrize("writer", sorted(WRITERS))
def test_files_written_by_trimesh_and_meshio_read_to_the_mesh_written(tmp_path, writer):
    suffix, write, merged = WRITERS[writer]
    vertices, faces = _source()
    path = str(tmp_path / f"mesh{suffix}")
    write(trimesh.Trimesh(vertices, faces, process=False), path)
    _same_surface(read_mesh_file(path, suffix), vertices, faces, merged)


def test_big_endian_ply_and_polygon_ply_and_off(tmp_path):
    vertices, quads = quad_torus(6, 4)
    header = (f"ply\nformat binary_big_endian 1.0\ncomment written by hand\nelement vertex {len(vertices)}\n"
              f"property double x\nproperty double y\nproperty double z\nproperty uchar red\n"
              f"element face {len(quads)}\nproperty list uchar int vertex_indices\nproperty float quality\n"
              f"end_header\n").encode()
    body = b"".join(np.array(v, ">f8").tobytes() + b"\x07" for v in vertices)
    body += b"".join(b"\x04" + np.array(q, ">i4").tobytes() + np.array([0.5], ">f4").tobytes() for q in quads)
    (tmp_path / "quads.ply").write_bytes(header + body)
    read_v, read_f = read_mesh_file(str(tmp_path / "quads.ply"), ".ply")
    assert np.array_equal(read_v, vertices) and np.array_equal(read_f, fan(quads))
    off = "COFF\n# colours\n{} {} 0\n".format(len(vertices), len(quads)) + \
        "".join(f"{x:.17g} {y:.17g} {z:.17g} 255 0 0 255\n" for x, y, z in vertices) + \
        "".join(f"4 {a} {b} {c} {d} 0.1 0.2 0.3\n" for a, b, c, d in quads)
    (tmp_path / "quads.off").write_text(off)
    read_v, read_f = read_mesh_file(str(tmp_path / "quads.off"), ".off")
    assert np.array_equal(read_v, vertices) and np.array_equal(read_f, fan(quads))


BROKEN = [  # (file name, content, words of the one-line error)
    ("free.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\ncurv 0 1 1 2\n", "free.obj:4: 'curv': freeform"),
    ("odd.obj", "v 0 0 0\nbogus 1 2\n", "odd.obj:2: 'bogus' is not an OBJ statement"),
    ("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "two.obj:3: a face needs at least 3 corners"),
    ("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "zero.obj:4: face corner '0' is out of range"),
    ("ahead.obj", "v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n", "ahead.obj:2: face corner '2' is out of range"),
    ("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "neg.obj:4: face corner '-4' is out of range"),
    ("super.obj", "v 0 0 ²\n", "super.obj:1: '²' is not a number"),
    ("nan.obj", "v 0 0 nan\n", "nan.obj:1: 'nan' is not a number"),
    ("huge.obj", "v 0 0 1e400\n", "huge.obj:1: 1e400 is beyond float64's range"),
    ("counts.off", "OFF\n100000000 5 0\n0 0 0\n", "counts.off:2: the counts say 100000000 vertices"),
    ("binary.off", "OFF BINARY\n", "binary OFF is not read"),
    ("short.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "short.off:3: a vertex needs 3 coordinates"),
    ("noff.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n1\n2\n",
     "has no x, y, z properties"),
    ("forged.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n", "declares 2000000000 vertex elements"),
    ("cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n" + "\0" * 40, "elements, more than its 40 bytes of data can hold"),
    ("quad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                 "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n", "quad.stl:9: facet 1 has 4 vertices"),
    ("trunc.stl", "\0" * 80 + "\x05\0\0\0" + "\0" * 100, "a binary file (NUL bytes)"),
]


@pytest.mark.parametrize("name,content,words", BROKEN, ids=[b[0] for b in BROKEN])
def test_broken_dialects_are_one_line_naming_file_and_line(tmp_path, name, content, words, capsys):
    path = tmp_path / name
    path.write_bytes(content.encode("utf-8"))
    with pytest.raises(InvalidArgument) as raised:
        read_mesh_file(str(path), path.suffix)
    assert words in str(raised.value) and "\n" not in str(raised.value)
    assert main(["surface-rings", str(path), "--check", "100"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "Traceback" not in err

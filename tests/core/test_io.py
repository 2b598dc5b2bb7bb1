"""Cage files: round trips that keep everything, hand-written files in each format, errors."""

import math
import struct
import warnings

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, CageError, io

# a closed cage with a triangle, quads, a pentagon: a pentagonal prism, one side split
ANG = 2 * np.pi * np.arange(5) / 5
PRISM_POINTS = np.vstack([np.c_[np.cos(ANG), np.sin(ANG), np.zeros(5)],
                          np.c_[np.cos(ANG), np.sin(ANG), np.full(5, 1.5)]]) + [0.1, 1 / 3, -0.7]
PRISM_FACES = [(4, 3, 2, 1, 0), (5, 6, 7, 8, 9), (0, 1, 6), (0, 6, 5), (1, 2, 7, 6),
               (2, 3, 8, 7), (3, 4, 9, 8), (4, 0, 5, 9)]
# unit cube, ccw seen from outside
CUBE_POINTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                        [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
CUBE_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def open_sheet():
    """Three faces (quad, hexagon, triangle) in a plane: an open cage with one boundary loop."""
    pts = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0.5, 0), (2, 1, 0), (1, 1, 0), (0, 1, 0),
           (2.5, 1.5, 0)]
    faces = [(0, 1, 5, 6), (1, 2, 3, 4, 7, 5), (3, 7, 4)]
    return np.array(pts, float), faces


def write_text(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def same_cage(a, b):
    assert a.n_vertices == b.n_vertices and a.n_faces == b.n_faces
    np.testing.assert_array_equal(a.points, b.points)
    assert a.faces == b.faces


# ---- round trips ----------------------------------------------------------------------------
def test_obj_round_trip_keeps_every_tag_and_ngon(tmp_path):
    pts, faces = open_sheet()
    cage = Cage(pts, faces, sharpness={(0, 1): math.inf, (5, 1): 2.5, (4, 7): 0.25},
                corner_sharpness={6: 10.0, 3: 1.5}, knots={(1, 2): 0.5, (2, 1): 2.0, (5, 6): 0.0},
                boundary="edge-and-corner", crease_method="chaikin", holes=[2])
    path = str(tmp_path / "sheet.obj")
    cage.write(path)
    back = Cage.from_file(path)
    same_cage(back, cage)
    assert back.faces == faces                           # sizes 4, 6, 3 kept in order
    assert {tuple(sorted(k)): v for k, v in back.sharpness.items()} == \
        {(0, 1): math.inf, (1, 5): 2.5, (4, 7): 0.25}
    assert back.corner_sharpness == {6: 10.0, 3: 1.5}
    assert back.knots == {(1, 2): 0.5, (2, 1): 2.0, (5, 6): 0.0}
    assert back.boundary == "edge-and-corner" and back.crease_method == "chaikin"
    assert back.face_holes.tolist() == [False, False, True]
    text = open(path).read()
    assert "t interpolateboundary 1/0/0 1" in text and "t hole 1/0/0 2" in text
    assert "t creasemethod 0/0/1 chaikin" in text and "t knot 2/1/0 2 1 2.0" in text


def test_obj_round_trip_points_are_exact_and_normals_kept(tmp_path):
    rng = np.random.default_rng(1)
    cage = Cage(PRISM_POINTS + 1e-7 * rng.standard_normal(PRISM_POINTS.shape), PRISM_FACES)
    cage.normals = rng.standard_normal((cage.n_vertices, 3))
    path = str(tmp_path / "prism.obj")
    io.write(cage, path)
    back = io.read(path)
    same_cage(back, cage)
    np.testing.assert_array_equal(back.normals, cage.normals)
    assert open(path).read().count("\nvn ") == cage.n_vertices


@pytest.mark.parametrize("ext", ["off", "ply"])
def test_off_and_ply_round_trip_exact_polygons(tmp_path, ext):
    rng = np.random.default_rng(2)
    cage = Cage(PRISM_POINTS + rng.standard_normal(PRISM_POINTS.shape) * 1e-9, PRISM_FACES)
    path = str(tmp_path / f"prism.{ext}")
    io.write(cage, path)
    back = io.read(path)
    same_cage(back, cage)                 # float64 exact, pentagons and triangles as given


def test_ply_round_trip_keeps_normals(tmp_path):
    cage = Cage(CUBE_POINTS, CUBE_FACES)
    cage.normals = CUBE_POINTS - 0.5
    path = str(tmp_path / "cube.ply")
    io.write(cage, path)
    np.testing.assert_array_equal(io.read(path).normals, CUBE_POINTS - 0.5)


def test_stl_of_a_cube_welds_to_8_vertices_and_12_triangles(tmp_path):
    cage = Cage(CUBE_POINTS, CUBE_FACES)
    path = tmp_path / "cube.stl"
    io.write(cage, str(path))
    data = path.read_bytes()
    assert len(data) == 84 + 50 * 12 and struct.unpack("<I", data[80:84])[0] == 12
    back = io.read(str(path))
    assert back.n_vertices == 8 and back.n_faces == 12 and back.n_edges == 18
    assert set(map(tuple, back.points)) == set(map(tuple, CUBE_POINTS))
    assert back.euler_characteristic == 2
    # the stored normals point outwards: the cube centre is behind every facet
    rec = np.frombuffer(data, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")],
                        offset=84)
    assert np.all(np.einsum("ij,ij->i", rec["n"], rec["v"].mean(axis=1) - 0.5) > 0)


def test_ascii_stl_soup_is_welded(tmp_path):
    o, x, y, z = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    tris = [(o, y, x), (o, x, z), (o, z, y), (x, y, z)]        # outward normals
    text = "solid tet\n" + "".join(
        "  facet normal 0 0 0\n    outer loop\n" + "".join(
            f"      vertex {x} {y} {z}\n" for x, y, z in t) + "    endloop\n  endfacet\n"
        for t in tris) + "endsolid tet\n"
    path = write_text(tmp_path, "tet.stl", text.replace("0 0 0\n", "-0.0 0 0\n", 1))
    cage = io.read(path)
    assert cage.n_vertices == 4 and cage.n_faces == 4 and cage.n_edges == 6


def test_weld_merges_negative_zero_and_keeps_first_seen_order():
    pts, index = io.weld([[1, 0, 0], [0.0, 0, 0], [-0.0, 0, 0], [1, 0, 0], [0, 2, 0]])
    np.testing.assert_array_equal(pts, [[1, 0, 0], [0, 0, 0], [0, 2, 0]])
    assert index.tolist() == [0, 1, 1, 0, 2]


# ---- hand-written files ---------------------------------------------------------------------
OBJ_TEXT = """\
# a cube, written the way other programs write OBJ
mtllib cube.mtl
o Cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0   # trailing comment
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vt 1 0
vn 0 0 -1
usemtl grey
s off
g bottom
f 1/1/1 4/2/1 3/1/1 2/2/1
f 5//1 6//1 7//1 8//1
f -8/1 -7/2 \\
  -3/1 -4/2
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
t interpolateboundary 1/0/0 2
t creasemethod 0/0/1 normal
t crease 3/1/0 4 5 6 2.0
t corner 2/2/0 0 2 1.0 3.0
t knot 4/2/0 0 1 1 0 0.5 1.5
"""


def test_obj_as_other_programs_write_it(tmp_path):
    cage = io.read(write_text(tmp_path, "cube.obj", OBJ_TEXT))
    assert cage.points.tolist() == CUBE_POINTS.tolist()
    assert cage.faces == CUBE_FACES                      # 1-based, refs, negative, continued
    assert cage.sharpness == {(4, 5): 2.0, (5, 6): 2.0}  # a chain of two edges
    assert cage.corner_sharpness == {0: 1.0, 2: 3.0}
    assert cage.knots == {(0, 1): 0.5, (1, 0): 1.5}
    assert cage.crease_method == "uniform" and cage.boundary == "edge-only"
    assert cage.normals is None                          # face-varying normals are not kept


def test_read_options_override_and_merge_with_tags(tmp_path):
    path = write_text(tmp_path, "cube.obj", OBJ_TEXT)
    cage = io.read(path, boundary="none", crease_method="chaikin", sharpness={(5, 6): 4.0})
    assert cage.boundary == "none" and cage.crease_method == "chaikin"
    assert cage.sharpness == {(4, 5): 2.0, (5, 6): 4.0}


def test_off_with_comments_colours_and_counts_on_the_header_line(tmp_path):
    text = "COFF 8 6 12\n# the cube\n" + "".join(
        f"{x} {y} {z} 255 0 0 255\n" for x, y, z in CUBE_POINTS) + "\n".join(
        f"{len(f)} " + " ".join(map(str, f)) + (" 0.5 0.5 0.5" if k == 2 else "")
        for k, f in enumerate(CUBE_FACES)) + "\n"
    cage = io.read(write_text(tmp_path, "cube.off", text))
    assert cage.points.tolist() == CUBE_POINTS.tolist() and cage.faces == CUBE_FACES


def test_off_mixed_face_sizes(tmp_path):
    lines = [f"{float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in PRISM_POINTS.tolist()]
    text = f"OFF\n{len(PRISM_POINTS)} {len(PRISM_FACES)} 0\n" + "\n".join(lines) + "\n" + \
        "\n".join(f"{len(f)} " + " ".join(map(str, f)) for f in PRISM_FACES) + "\n"
    cage = io.read(write_text(tmp_path, "prism.off", text))
    assert cage.faces == PRISM_FACES
    np.testing.assert_array_equal(cage.points, PRISM_POINTS)


def test_ascii_ply_with_extra_properties(tmp_path):
    head = ("ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 8\nproperty double x\n"
            "property double y\nproperty double z\nproperty uchar red\nelement face 6\n"
            "property uchar flags\nproperty list uchar int vertex_indices\nend_header\n")
    body = "".join(f"{x} {y} {z} 7\n" for x, y, z in CUBE_POINTS) + "".join(
        f"1 {len(f)} " + " ".join(map(str, f)) + "\n" for f in CUBE_FACES)
    cage = io.read(write_text(tmp_path, "cube.ply", head + body))
    assert cage.points.tolist() == CUBE_POINTS.tolist() and cage.faces == CUBE_FACES


def test_big_endian_binary_ply_with_mixed_faces(tmp_path):
    head = ("ply\nformat binary_big_endian 1.0\nelement vertex 10\nproperty float x\n"
            "property float y\nproperty float z\nelement face 8\n"
            "property list uchar uint vertex_indices\nend_header\n").encode()
    verts = np.asarray(PRISM_POINTS, dtype=">f4").tobytes()
    faces = b"".join(struct.pack(">B", len(f)) + struct.pack(f">{len(f)}I", *f)
                     for f in PRISM_FACES)
    path = tmp_path / "prism.ply"
    path.write_bytes(head + verts + faces)
    cage = io.read(str(path))
    assert cage.faces == PRISM_FACES
    np.testing.assert_array_equal(cage.points, PRISM_POINTS.astype(np.float32))


def test_openmesh_reads_its_own_format(tmp_path):
    import openmesh
    mesh = openmesh.PolyMesh()
    vh = [mesh.add_vertex(p) for p in CUBE_POINTS]
    for f in CUBE_FACES:
        mesh.add_face([vh[i] for i in f])
    path = str(tmp_path / "cube.om")
    openmesh.write_mesh(path, mesh)
    cage = io.read(path)
    assert cage.faces == CUBE_FACES and cage.n_edges == 12


# ---- errors ---------------------------------------------------------------------------------
def error_of(path, **options):
    with pytest.raises(CageError) as info:
        io.read(path, **options)
    message = str(info.value)
    assert str(path) in message                     # every message names the file
    return message


def test_missing_file(tmp_path):
    assert "cannot read" in error_of(str(tmp_path / "nothing.obj"))


def test_unknown_format(tmp_path):
    assert "unknown file format '.xyz'" in error_of(write_text(tmp_path, "a.xyz", "v 0 0 0\n"))
    with pytest.raises(CageError, match="unknown file format"):
        io.write(Cage(CUBE_POINTS, CUBE_FACES), str(tmp_path / "a.xyz"))
    with pytest.raises(CageError, match="cannot write"):
        io.write(Cage(CUBE_POINTS, CUBE_FACES), str(tmp_path / "a.om"))


@pytest.mark.parametrize("text, problem", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
    ("f 1 2 3\n", "no vertices"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: vertex index 4 out of range"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0"),
    ("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "fewer than 3 coordinates"),
    ("v 0 0 zero\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "'zero' is not a number"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "'x' is not an integer"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt crease 2/1/0 0 1\n", "announces 2+1+0 values"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt crease 2/1/0 0 7 1.0\n", "not edges"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt hole 1/0/0 3\n", "out of range"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt interpolateboundary 1/0/0 5\n", "0 none"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt knot 2/1/0 0 1 -1\n", ">= 0"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n", "repeated vertex"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nf 1 2 3\nf 1 2 4\nf 2 1 5\n",
     "non-manifold edges"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n", "inconsistent orientation"),
])
def test_bad_obj(tmp_path, text, problem):
    assert problem in error_of(write_text(tmp_path, "bad.obj", text))


def test_bad_off(tmp_path):
    assert "no 'OFF' header" in error_of(write_text(tmp_path, "a.off", "PLY\n1 1 0\n"))
    assert "announces 8 vertices" in error_of(write_text(tmp_path, "b.off", "OFF\n8 6 0\n0 0 0\n"))
    assert "counts" in error_of(write_text(tmp_path, "c.off", "OFF\nmany\n"))


def test_bad_ply(tmp_path):
    assert "not a PLY file" in error_of(write_text(tmp_path, "a.ply", "ply\nformat ascii 1.0\n"))
    head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n" \
           "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    # two faces that traverse edge 1-2 the same way: OpenMesh would split them, we refuse
    text = head + "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 2 3\n"
    assert "inconsistent orientation" in error_of(write_text(tmp_path, "b.ply", text))
    truncated = head + "0 0 0\n1 0 0\n"
    assert "ends inside element 'vertex'" in error_of(write_text(tmp_path, "c.ply", truncated))
    no_faces = head.replace("face 2", "edge 2")
    assert "'vertex' and 'face'" in error_of(write_text(tmp_path, "d.ply", no_faces))


def test_bad_stl(tmp_path):
    path = tmp_path / "a.stl"
    path.write_bytes(b"\x01\x02" * 50)
    assert "not an STL file" in error_of(str(path))
    assert "no triangles" in error_of(write_text(tmp_path, "b.stl", "solid x\nendsolid x\n"))


def test_stl_degenerate_triangles_are_dropped_with_a_warning(tmp_path):
    cage = Cage(CUBE_POINTS, CUBE_FACES)
    path = tmp_path / "cube.stl"
    io.write(cage, str(path))
    data = bytearray(path.read_bytes())
    sliver = np.zeros(1, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    sliver["v"] = [[0, 0, 0], [0, 0, 0], [1, 0, 0]]
    data[80:84] = struct.pack("<I", 13)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        path.write_bytes(bytes(data) + sliver.tobytes())
        back = io.read(str(path))
    assert back.n_faces == 12
    assert any("degenerate" in str(w.message) for w in caught)


def test_unknown_tags_and_unused_points_warn_and_name_the_file(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nf 1 2 3\nt vertexedit 0/0/0\n"
    path = write_text(tmp_path, "w.obj", text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cage = io.read(path)
    messages = " | ".join(str(w.message) for w in caught)
    assert cage.n_vertices == 3
    assert "vertexedit" in messages and "dropped 1 unused points" in messages and path in messages


# ---- the two OBJ parsers ----------------------------------------------------------------------
def parsers_agree(text):
    """Both OBJ parsers on ``text`` (comments already out): the fast one must not decline."""
    fast = io._read_obj_fast(text)
    assert fast is not None
    slow = io._read_obj_lines(text)
    for a, b in zip(fast[:3], slow[:3]):
        np.testing.assert_array_equal(a, b)
    assert fast[3] == slow[3]
    if slow[4] is None:
        assert fast[4] is None
    else:
        np.testing.assert_array_equal(fast[4], slow[4])
    return fast


def test_fast_obj_parser_agrees_with_the_line_parser(tmp_path):
    pts, faces = open_sheet()
    cage = Cage(pts * np.pi, faces, sharpness={(0, 1): 3.0}, knots={(1, 2): 0.5}, holes=[1])
    cage.normals = np.tile([0.0, 0.0, 1.0], (cage.n_vertices, 1))
    path = str(tmp_path / "sheet.obj")
    cage.write(path)
    text = "".join(ln for ln in open(path) if not ln.startswith("#"))
    got = parsers_agree(text)
    assert got[4] is not None and got[3]["holes"] == [1]
    # v/t/n references with per-vertex normals, tabs, CRLF line ends
    vtn = ("v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nvt 0 0\r\nvn 0 0 1\r\nvn 0 0 1\r\nvn 0 0 1\r\n"
           "f\t1/1/1 2/1/2 3/1/3\r\n")
    got = parsers_agree(vtn)
    assert got[2].tolist() == [0, 1, 2] and got[4].shape == (3, 3)
    # the fast parser declines what it cannot do alone (the line parser then does it)
    assert io._read_obj_fast("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n") is None
    assert io._read_obj_fast("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nfoo bar\n") is None
    assert io._read_obj_fast("v 0 0 0\n v 1 0 0\nv 0 1 0\nf 1 2 3\n") is None
    assert io._read_obj_fast("v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n") is None


def test_binary_ply_with_face_properties_and_short_counts(tmp_path):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty double x\n"
            "property double y\nproperty double z\nelement face 8\nproperty uchar flags\n"
            "property list ushort int vertex_indices\nend_header\n").encode()
    faces = b"".join(struct.pack("<BH", 9, len(f)) + struct.pack(f"<{len(f)}i", *f)
                     for f in PRISM_FACES)
    path = tmp_path / "prism.ply"
    path.write_bytes(head + np.asarray(PRISM_POINTS, "<f8").tobytes() + faces)
    cage = io.read(str(path))
    assert cage.faces == PRISM_FACES
    np.testing.assert_array_equal(cage.points, PRISM_POINTS)
    path.write_bytes(head + np.asarray(PRISM_POINTS, "<f8").tobytes() + faces[:-3])
    assert "ends inside element 'face'" in error_of(str(path))

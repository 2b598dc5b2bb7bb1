"""OBJ tags of issue 6 (``t crease``, ``t corner``, ``t interpolateboundary``, ``t creasemethod``,
``t hole``): OpenSubdiv-style text is read with its meaning, and cages (also refined ones, with
decayed sharpness and holes) survive a write/read round trip with the same surface."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from SubdivWorkbench.core import Cage, make_subdivider
from SubdivWorkbench.core import io

from . import shapes
from .shapes import CUBE_FACES, CUBE_POINTS, open_grid

INF = float("inf")


def tri_grid(m, n):
    return shapes.tri_grid(m, n, lambda i, j: 0.2 * np.sin(i + 2 * j))


def same_cage(a, b):
    assert np.array_equal(a.points, b.points)
    assert a.faces == b.faces
    assert undirected(a.sharpness) == undirected(b.sharpness)
    assert a.corner_sharpness == b.corner_sharpness
    assert (a.boundary, a.crease_method) == (b.boundary, b.crease_method)
    assert np.array_equal(a.face_holes, b.face_holes)


def undirected(sharpness):
    return {tuple(sorted(k)): v for k, v in sharpness.items()}


OPENSUBDIV_TEXT = """\
# an open 3 x 3 quad grid as in OpenSubdiv's shape files (tags 0-based)
v 0 0 0
v 1 0 0
v 2 0 0
v 0 1 0
v 1 1 0.5
v 2 1 0
v 0 2 0
v 1 2 0
v 2 2 0
f 1 2 5 4
f 2 3 6 5
f 4 5 8 7
f 5 6 9 8
t crease 3/1/0 1 4 7 2.5
t crease 2/1/0 3 4 0.5
t corner 2/1/0 0 8 1.5
t interpolateboundary 1/0/0 1
t creasemethod 0/0/1 chaikin
t hole 1/0/0 3
"""


def test_opensubdiv_style_tags_are_read_with_their_meaning(tmp_path):
    path = tmp_path / "grid.obj"
    path.write_text(OPENSUBDIV_TEXT)
    cage = io.read(path)
    assert undirected(cage.sharpness) == {(1, 4): 2.5, (4, 7): 2.5, (3, 4): 0.5}
    assert cage.corner_sharpness == {0: 1.5, 8: 1.5}
    assert cage.boundary == "edge-and-corner" and cage.crease_method == "chaikin"
    assert np.flatnonzero(cage.face_holes).tolist() == [3]
    # the same cage built directly refines identically, holes carried to the children
    direct = Cage(cage.points, cage.faces, sharpness={(1, 4): 2.5, (4, 7): 2.5, (3, 4): 0.5},
                  corner_sharpness={0: 1.5, 8: 1.5}, boundary="edge-and-corner",
                  crease_method="chaikin", holes=[3])
    cc = make_subdivider("catmull-clark")
    a, b = cc.refine(cage, 3), cc.refine(direct, 3)
    assert np.array_equal(a.points, b.points) and a.face_holes.sum() == 64


@pytest.mark.parametrize("code, mode", [(0, "none"), (1, "edge-and-corner"), (2, "edge-only")])
def test_interpolateboundary_codes(tmp_path, code, mode):
    text = OPENSUBDIV_TEXT.replace("t interpolateboundary 1/0/0 1",
                                   f"t interpolateboundary 1/0/0 {code}")
    path = tmp_path / "grid.obj"
    path.write_text(text)
    cage = io.read(path)
    assert cage.boundary == mode
    io.write(cage, tmp_path / "again.obj")
    assert io.read(tmp_path / "again.obj").boundary == mode


def test_creasemethod_normal_is_uniform(tmp_path):
    path = tmp_path / "grid.obj"
    path.write_text(OPENSUBDIV_TEXT.replace("chaikin", "normal"))
    assert io.read(path).crease_method == "uniform"


@pytest.mark.parametrize("scheme", ["catmull-clark", "loop"])
def test_round_trip_keeps_every_tag_and_the_surface(tmp_path, scheme):
    if scheme == "loop":
        pts, faces = tri_grid(4, 5)
        sharp = {(6, 7): 0.35, (7, 8): 2.25, (1, 6): INF, (7, 12): 10.0}
    else:
        pts, faces = open_grid(5, 5)
        sharp = {(6, 7): 0.35, (7, 8): 2.25, (7, 12): INF, (12, 13): 10.0}
    sub = make_subdivider(scheme)
    for boundary in ("none", "edge-and-corner", "edge-only"):
        cage = Cage(pts, faces, sharpness=sharp, corner_sharpness={8: 0.6, 0: INF},
                    boundary=boundary, crease_method="chaikin", holes=[1, 4])
        path = tmp_path / f"{boundary}.obj"
        io.write(cage, path)
        back = io.read(path)
        same_cage(cage, back)
        assert np.array_equal(sub.refine(cage, 3).points, sub.refine(back, 3).points)
        # a refined cage: decayed fractional sharpness and the children's holes
        out = sub.refine(cage, 1)
        io.write(out, tmp_path / "refined.obj")
        again = io.read(tmp_path / "refined.obj")
        same_cage(out, again)
        # the same surface; edges are numbered otherwise, and so are the edge points
        x, y = sub.refine(out, 2).points, sub.refine(again, 2).points
        dist, _ = cKDTree(y).query(x)
        assert dist.max() < 1e-13 and np.abs(x[:out.n_vertices] - y[:out.n_vertices]).max() < 1e-13


def test_closed_cage_round_trip(tmp_path):
    cage = Cage(CUBE_POINTS, CUBE_FACES, sharpness={(0, 1): 1.5, (1, 3): INF},
                corner_sharpness={7: 3.0}, holes=[5])
    io.write(cage, tmp_path / "cube.obj")
    same_cage(cage, io.read(tmp_path / "cube.obj"))


def test_smoothtriangles_is_refused_clearly_and_face_varying_tags_say_they_do_nothing(tmp_path):
    """Issue 15, item 6: ``t smoothtriangles 1/0/0 1`` (Bank/Smith triangle weights) is not
    implemented: a CageError naming the tag and line; ``0`` (the standard rules) is accepted."""
    path = tmp_path / "tri.obj"
    path.write_text(OPENSUBDIV_TEXT + "t smoothtriangles 1/0/0 1\n")
    with pytest.raises(io.CageError, match=r"line 21: tag 'smoothtriangles'.*Bank/Smith"):
        io.read(str(path))
    path.write_text(OPENSUBDIV_TEXT + "t smoothtriangles 1/0/0 0\n")
    plain = tmp_path / "plain.obj"
    plain.write_text(OPENSUBDIV_TEXT)
    same_cage(io.read(str(path)), io.read(str(plain)))
    path.write_text(OPENSUBDIV_TEXT + "t facevaryingpropagatecorners 1/0/0 1\n")
    with pytest.warns(UserWarning, match="face-varying OBJ tags have no effect"):
        same_cage(io.read(str(path)), io.read(str(plain)))

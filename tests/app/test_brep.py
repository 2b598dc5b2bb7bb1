"""The CAD bridge in FreeCAD: B-spline faces (evaluated by OCCT) against the core's limit points,
valid solids, volumes against a fine limit mesh, booleans, STEP/IGES/BREP round trips, creases as
edges, the SubdivShape feature and its failure handling."""

import json
import os

import numpy as np
import pytest
from scipy.spatial import cKDTree

import FreeCAD
import Part

import SubdivWorkbench as sw
from SubdivWorkbench.app import brep
from SubdivWorkbench.app.proxy import check_state
from SubdivWorkbench.core import io, make_subdivider

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
CC = make_subdivider("catmull-clark")


def example(name):
    return io.read(os.path.join(EXAMPLES, f"{name}.obj"))


_SHAPES = {}


def shape_of(name):
    if name not in _SHAPES:
        _SHAPES[name] = brep.build_shape(example(name))
    return _SHAPES[name]


def limit_volume(cage):
    """Volume of the limit surface from fine limit meshes (levels 4 and 5, Richardson: the
    inscribed mesh's volume error falls as h^2)."""
    v = []
    for k in (4, 5):
        r = CC.refine(cage, k, limit=True)
        v.append(brep.mesh_volume(r.points, r.triangles()))
    return (4 * v[1] - v[0]) / 3, v[1]


@pytest.mark.parametrize("name", ["cube", "cross", "torus", "crease_cube"])
def test_closed_cage_gives_valid_solid_with_the_limit_volume(name):
    cage = example(name)
    shape, info = shape_of(name)
    assert shape.ShapeType == "Solid" and shape.isValid() and shape.isClosed()
    assert len(shape.Faces) <= max(cage.n_faces, info["patches"])
    ref, level5 = limit_volume(cage)
    vol = brep.precise_volume(shape)             # OCCT-evaluated, Gauss per knot span
    assert abs(vol - ref) / abs(ref) < 1e-4, (vol, ref)
    assert abs(shape.Volume - ref) / abs(ref) < 5e-4          # OCCT's own one-rule-per-face
    assert abs(vol - level5) / abs(ref) < 3e-3


def test_bracket_solid():
    cage = example("bracket")
    shape, info = shape_of("bracket")
    assert shape.ShapeType == "Solid" and shape.isValid()
    ref, _ = limit_volume(cage)
    assert abs(shape.Volume - ref) / abs(ref) < 1e-4
    assert info["max_angle"] <= 0.5


@pytest.mark.parametrize("name", ["cube", "grid_open", "crease_cube"])
def test_faces_evaluated_by_occt_are_the_limit_surface(name):
    cage = example(name)
    shape, _ = shape_of(name)
    ps_level = 2 if name == "crease_cube" else 0
    ref = CC.refine(cage, ps_level + 3, limit=True).points
    tree = cKDTree(ref)
    size = cage.bounding_size()
    worst = 0.0
    for f in shape.Faces:
        s = f.Surface
        u0, u1, v0, v1 = s.bounds()
        nu, nv = int(round((u1 - u0) * 8)), int(round((v1 - v0) * 8))
        for i in range(nu + 1):
            for j in range(nv + 1):
                u, v = u0 + i / 8, v0 + j / 8
                p = s.value(u, v)
                worst = max(worst, tree.query([p.x, p.y, p.z])[0])
    assert worst < 1e-9 * size


def test_open_cage_gives_a_shell_with_its_boundary():
    shape, info = shape_of("grid_open")
    assert shape.ShapeType == "Shell" and shape.isValid() and not shape.isClosed()
    rep = sw.continuity_report(shape)
    assert rep["free_edges"] == 4


def test_boolean_cut_with_a_box():
    shape, _ = shape_of("cube")
    box = Part.makeBox(1, 1, 1)                         # a corner of the cube's limit solid
    cut = shape.cut(box)
    assert cut.isValid() and len(cut.Solids) == 1
    assert 0 < cut.Volume < shape.Volume - 1e-3


def test_step_iges_brep_round_trip(tmp_path):
    shape, _ = shape_of("cross")
    step = brep.export(shape, tmp_path / "cross.step")
    back = Part.read(step)
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Volume - shape.Volume) / shape.Volume < 1e-6
    iges = brep.export(shape, tmp_path / "cross.igs")
    assert len(Part.read(iges).Faces) == len(shape.Faces)
    b = brep.export(shape, tmp_path / "cross.brep")
    assert abs(Part.read(b).Volume - shape.Volume) < 1e-9
    with pytest.raises(ValueError):
        brep.export(shape, tmp_path / "cross.xyz")


def test_continuity_report_on_shared_edges():
    cage = example("cross")
    shape, info = shape_of("cross")
    rep = sw.continuity_report(shape)
    assert rep["shared_edges"] == len(shape.Edges) and rep["free_edges"] == 0
    assert rep["max_gap"] < 1e-9 * cage.bounding_size()
    assert rep["max_angle"] <= 0.5
    assert info["max_angle"] <= 0.5


def test_crease_curve_is_an_edge_with_c0_across():
    cage = example("crease_cube")
    shape, _ = shape_of("crease_cube")
    rep = sw.continuity_report(shape)
    assert rep["max_gap"] < 1e-9 * cage.bounding_size()
    assert any(a > 45 for _, _, a in rep["features"])      # a crease is a real corner
    # the limit points on the sharp rim lie on B-rep edges
    deep = CC.refine(cage, 3, limit=True)
    s = deep.edge_sharpness
    rim = np.unique(deep.edges[np.isinf(np.where(s >= 10, np.inf, s))].ravel())
    assert len(rim) > 8
    edges = Part.makeCompound(shape.Edges)
    for i in rim[::7]:
        d = edges.distToShape(Part.Vertex(FreeCAD.Vector(*deep.points[i])))[0]
        assert d < 1e-7


def test_subdiv_shape_feature_follows_its_surface(tmp_path):
    doc = FreeCAD.newDocument("brep_feature")
    cage = example("cube")
    surf = sw.make_subdiv_surface(points=cage.points, faces=cage.faces, doc=doc)
    obj = sw.make_subdiv_shape(surface=surf, doc=doc)
    assert obj.isValid() and obj.Shape.ShapeType == "Solid" and obj.Shape.isValid()
    assert "6 B-spline faces" in obj.Status
    v0 = obj.Shape.Volume
    sw.set_cage_points(surf, cage.points * 2.0)
    assert abs(obj.Shape.Volume - 8 * v0) / (8 * v0) < 1e-9
    json.dumps(obj.Proxy.dumps())
    check_state(obj.Proxy.dumps(), "SubdivShape", 1)
    with pytest.raises(ValueError):
        check_state({"type": "SubdivShape", "code": "eval()"}, "SubdivShape", 1)
    # a failed recompute keeps the previous shape and says why
    direct = sw.make_subdiv_shape(points=cage.points, faces=cage.faces, doc=doc,
                                  sharpness={(0, 1): float("inf")})
    assert direct.isValid() and direct.Shape.isValid()
    before = direct.Shape.Volume
    direct.CageFaceIndices = [0, 1, 2] + list(direct.CageFaceIndices)[3:]
    doc.recompute()
    assert not direct.isValid()
    assert direct.Status.startswith("Error")
    assert abs(direct.Shape.Volume - before) < 1e-12
    path = str(tmp_path / "brep.FCStd")
    doc.saveAs(path)
    name = obj.Name
    FreeCAD.closeDocument(doc.Name)
    doc2 = FreeCAD.openDocument(path)
    again = doc2.getObject(name)
    assert again.Proxy.Type == "SubdivShape"
    again.touch()
    doc2.recompute()
    assert again.isValid() and again.Shape.isValid()
    FreeCAD.closeDocument(doc2.Name)


def test_export_helpers_and_demo(tmp_path):
    from SubdivWorkbench.app import brep_demo
    rows = brep_demo.run(str(tmp_path), names=["cube", "grid_open"])
    assert {r["name"] for r in rows} == {"cube", "grid_open"}
    for r in rows:
        assert r["valid"] and r["step_faces"] == r["brep_faces"] and os.path.exists(r["step"])
    doc = FreeCAD.newDocument("brep_export")
    cage = example("torus")
    obj = sw.make_subdiv_shape(points=cage.points, faces=cage.faces, doc=doc)
    out = sw.export_shape(obj, str(tmp_path / "torus.stp"))
    assert abs(Part.read(out).Volume - obj.Shape.Volume) / obj.Shape.Volume < 1e-6
    FreeCAD.closeDocument(doc.Name)


# ---- Doo-Sabin -----------------------------------------------------------------------------------
DS = make_subdivider("doo-sabin")
_DS_SHAPES = {}


def ds_shape_of(name):
    if name not in _DS_SHAPES:
        _DS_SHAPES[name] = brep.build_shape(example(name), scheme="doo-sabin")
    return _DS_SHAPES[name]


@pytest.mark.parametrize("name", ["cube", "torus"])
def test_doo_sabin_closed_cage_gives_valid_solid_with_the_limit_volume(name):
    cage = example(name)
    shape, info = ds_shape_of(name)
    assert shape.ShapeType == "Solid" and shape.isValid() and shape.isClosed()
    v = []
    for k in (5, 6):
        r = DS.refine(cage, k, limit=True)
        v.append(brep.mesh_volume(r.points, r.triangles()))
    ref = (4 * v[1] - v[0]) / 3
    vol = brep.precise_volume(shape)
    assert abs(vol - ref) / abs(ref) < 1e-4, (vol, ref)


def test_doo_sabin_occt_faces_are_the_limit_surface_and_step_round_trip(tmp_path):
    cage = example("torus")                   # all regular: every face point is exact
    shape, _ = ds_shape_of("torus")
    ref = DS.refine(cage, 4, limit=True).points
    tree = cKDTree(ref)
    worst = 0.0
    for f in shape.Faces:
        s = f.Surface
        u0, u1, v0, v1 = s.bounds()
        nu, nv = int(round((u1 - u0) * 8)), int(round((v1 - v0) * 8))
        for i in range(nu):
            for j in range(nv):
                p = s.value(u0 + (i + 0.5) / 8, v0 + (j + 0.5) / 8)
                worst = max(worst, tree.query([p.x, p.y, p.z])[0])
    assert worst < 1e-9 * cage.bounding_size()
    back = Part.read(brep.export(shape, tmp_path / "ds.step"))
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Volume - shape.Volume) / shape.Volume < 1e-6


def test_doo_sabin_open_cage_shell_and_continuity():
    shape, info = ds_shape_of("grid_open")
    assert shape.ShapeType == "Shell" and shape.isValid() and not shape.isClosed()
    shape, info = ds_shape_of("cube")
    assert info["max_gap"] < 1e-9
    assert info["max_angle"] < 0.5           # the corner-cell G1 defect after the twist fit
    _, full = brep.build_shape(example("cube"), scheme="doo-sabin", report=True)
    assert full["report"]["max_angle"] < 0.5 and full["report"]["max_gap"] < 1e-9 * 2


def _core_tests():
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "_bp_tests", os.path.join(os.path.dirname(__file__), "..", "core", "test_bspline_patches.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_non_uniform_quadratic_nurss_shell_with_a_zero_interval():
    """Biquadratic faces with the double knot of a zero interval (the first level's two zero
    intervals in a row are one knot too many for OCCT: removed, the poles coincide)."""
    rng = np.random.default_rng(2)
    du, dv = rng.uniform(0.3, 2.0, 10), rng.uniform(0.3, 2.0, 9)
    du[:3] = du[-3:] = dv[:3] = dv[-3:] = 1.0
    du[5] = 0.0
    cage = _core_tests().quadratic_grid(du, dv)
    shape, info = brep.build_shape(cage, scheme="nurss-quadratic")
    assert shape.ShapeType == "Shell" and shape.isValid() and not shape.isClosed()
    assert info["faces"] == info["patches"] < 20
    ref = make_subdivider("nurss-quadratic").refine(cage, 4, limit=True).points
    tree = cKDTree(ref)
    worst = 0.0
    for f in shape.Faces:                     # the double knot's line lies on every surface
        s = f.Surface
        u0, u1, v0, v1 = s.bounds()
        for k in s.getUKnots():
            for v in np.linspace(v0, v1, 5):
                p = s.value(k, float(v))
                worst = max(worst, tree.query([p.x, p.y, p.z])[0])
    assert worst < 0.01 * cage.bounding_size()     # within the level-4 vertex spacing


def test_non_uniform_cubic_nurss_box_solid_and_volume(tmp_path):
    """Cubic NURSS with per-strip intervals (one zero) on a closed box cage: a valid solid of
    non-uniform bicubic faces whose volume is the NURSS limit mesh's; STEP round trip."""
    cage = _core_tests().nurss_box([1, 1, 1, 2.0, 0.0, 0.5, 1, 1, 1])
    shape, info = brep.build_shape(cage, scheme="nurss-cubic")
    assert shape.ShapeType == "Solid" and shape.isValid() and shape.isClosed()
    assert info["faces"] == info["patches"] < cage.n_faces / 10
    assert info["max_angle"] < 0.5
    nurss = make_subdivider("nurss-cubic")
    v = []
    for k in (3, 4):
        r = nurss.refine(cage, k, limit=True)
        v.append(brep.mesh_volume(r.points, r.triangles()))
    ref = (4 * v[1] - v[0]) / 3
    vol = brep.precise_volume(shape)
    assert abs(vol - ref) / ref < 1e-4, (vol, ref)
    path = str(tmp_path / "nurss_box.step")
    brep.export(shape, path)
    back = Part.read(path)
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Volume - shape.Volume) / shape.Volume < 1e-6


# ---- cages of several pieces (issue 15, item 1) ----------------------------------------------------
def limit_area(cage, scheme="catmull-clark"):
    """Area of the limit surface from fine limit meshes (levels 5 and 6, Richardson)."""
    sub = make_subdivider(scheme)
    a = []
    for k in (5, 6):
        r = sub.refine(cage, k, limit=True)
        p, t = r.points, np.asarray(r.triangles())
        a.append(0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]),
                                      axis=1).sum())
    return (4 * a[1] - a[0]) / 3


def _pieces_cage():
    """An L of three quads, a disjoint quad, and two disjoint unit cubes."""
    from SubdivWorkbench.core import Cage
    from tests.core.shapes import CUBE_FACES, CUBE_POINTS
    grid = np.array([[x, y, 0.2 * x * y] for y in range(3) for x in range(3)], float)
    faces = [(0, 1, 4, 3), (1, 2, 5, 4), (3, 4, 7, 6)]
    pts = [grid, np.array([[5, 0, 0], [6, 0, 0], [6, 1, 0.3], [5, 1, 0]], float)]
    faces.append((9, 10, 11, 12))
    base = 13
    for shift in ((0, 4, 0), (3, 4, 1)):
        pts.append(CUBE_POINTS + shift)
        faces += [tuple(base + i for i in f) for f in CUBE_FACES]
        base += 8
    return Cage(np.vstack(pts), faces)


def test_every_patch_of_a_multi_piece_cage_ends_up_in_the_result():
    from SubdivWorkbench.core import Cage
    from tests.core.shapes import CUBE_FACES, CUBE_POINTS
    cage = _pieces_cage()
    shape, info = brep.build_shape(cage)
    assert shape.ShapeType == "Compound" and shape.isValid()
    assert len(shape.Solids) == 2 and len(shape.Shells) == 4 and info["pieces"] == 4
    assert len(shape.Faces) == info["patches"]
    # OCCT's area of the whole against the limit mesh of the whole (was 2.67 for 3.35: faces lost)
    assert abs(shape.Area - limit_area(cage)) / limit_area(cage) < 1e-4
    ref_volume, _ = limit_volume(Cage(CUBE_POINTS, CUBE_FACES))
    for so in shape.Solids:
        assert abs(so.Volume - ref_volume) / ref_volume < 5e-4 and so.Volume > 0
    open_shells = [s for s in shape.Shells if not s.isClosed()]
    assert sorted(len(s.Faces) for s in open_shells) == [1, 3]


def test_two_disjoint_quads_give_a_compound_of_two_shells():
    from SubdivWorkbench.core import Cage
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [3, 0, 0], [4, 0, 0], [4, 1, 0],
                    [3, 1, 0]], float)
    cage = Cage(pts, [(0, 1, 2, 3), (4, 5, 6, 7)])
    shape, info = brep.build_shape(cage)
    assert shape.ShapeType == "Compound" and len(shape.Shells) == 2 and len(shape.Faces) == 2
    assert abs(shape.Area - limit_area(cage)) / limit_area(cage) < 1e-4
    assert abs(shape.Faces[0].Area - shape.Faces[1].Area) < 1e-9


def test_a_lost_face_is_an_error(monkeypatch):
    cage = _pieces_cage()
    real = brep._pieces
    monkeypatch.setattr(brep, "_pieces", lambda sewn, faces: real(sewn, faces)[:-1])
    from SubdivWorkbench.core import CageError
    with pytest.raises(CageError, match="sewing lost faces"):
        brep.build_shape(cage)


def test_max_angle_is_about_smooth_extraordinary_vertices_and_corners_are_reported():
    """Issue 15, item 3: ``max_angle`` over smooth extraordinary vertices only (creases apart);
    ``report=True`` gives every corner's deviation from the limit surface inside its cells."""
    from SubdivWorkbench.core import bspline_patches as bp
    cage = example("crease_cube")
    shape, info = brep.build_shape(cage, report=True)
    sc = bp.spoke_continuity(bp.extract_patches(cage))
    kinds = {k for _, _, k in sc.values()}
    assert "smooth" in kinds and len(kinds) > 1                # corners of the rim: cones
    assert info["max_angle"] == max(a for _, a, k in sc.values() if k == "smooth") <= 0.5
    assert info["max_angle"] <= max(a for _, a, k in sc.values())
    assert info["crease_max_angle"] == max([a for _, a, k in sc.values() if k == "crease"],
                                           default=0.0)
    assert info["report"]["max_angle"] > 45                  # OCCT's report keeps the creases
    corners = info["corners"]
    assert len(corners) == info["irregular_vertices"]
    assert {c["kind"] for c in corners.values()} <= {"smooth", "crease", "cone"}
    assert info["max_deviation"] == max(c["deviation"] for c in corners.values()) < 1e-2


def test_semi_sharp_cube_is_a_valid_solid_with_the_limit_volume():
    """Issue 15, item 2: semi-sharp creases refined locally give a closed solid (patches of
    several levels sewn with T-junctions) whose volume is the limit surface's."""
    from SubdivWorkbench.core import Cage
    from tests.core.shapes import CUBE_FACES, CUBE_POINTS
    s = 3.5
    cage = Cage(CUBE_POINTS, CUBE_FACES,
                sharpness={(0, 1): s, (1, 3): s, (3, 2): s, (2, 0): s, (4, 5): 1.5})
    shape, info = brep.build_shape(cage)
    assert shape.ShapeType == "Solid" and shape.isValid() and shape.isClosed()
    assert len(shape.Faces) == info["patches"]
    ref, _ = limit_volume(cage)
    assert abs(brep.precise_volume(shape) - ref) / ref < 2e-4
    smooth, _ = limit_volume(Cage(CUBE_POINTS, CUBE_FACES))
    assert brep.precise_volume(shape) > smooth * (1 + 1e-2)      # the creases are there

"""Issue 16 in FreeCAD: B-reps within a tolerance (SubdivShape Tolerance / AngularTolerance), the
Loop B-rep of fitted faces, meshes by chord deviation. References: the core's limit points at a
deeper level than the builder looked, measured with OCCT's ``distToShape`` on the built faces;
OCCT's continuity along shared edges; the volume of a Richardson-extrapolated limit mesh."""

import os

import numpy as np
import pytest

import FreeCAD
import Part

import SubdivWorkbench as sw
from SubdivWorkbench.app import brep, brep_fit, mesh_deviation
from SubdivWorkbench.core import Cage, io, subdivide

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def example(name):
    return io.read(os.path.join(EXAMPLES, f"{name}.obj"))


def faces_of(cage):
    o = cage.face_offsets
    return [[int(v) for v in cage.face_indices[o[i]:o[i + 1]]] for i in range(cage.n_faces)]


def occt_distance(shape, points, n=150, seed=1):
    """Largest OCCT distance from ``n`` of ``points`` (picked at random) to ``shape``."""
    rng = np.random.default_rng(seed)
    pick = points if len(points) <= n else points[rng.choice(len(points), n, replace=False)]
    return max(shape.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in pick.tolist())


_LOOP = {}


def loop_blob():
    if not _LOOP:
        cage = example("tri_blob")
        _LOOP["v"] = (cage, *brep_fit.build_shape_within(cage, "loop"))
    return _LOOP["v"]


def test_loop_brep_is_a_valid_solid_near_the_limit():
    cage, shape, info = loop_blob()
    assert shape.ShapeType == "Solid" and shape.isValid() and shape.isClosed()
    # three faces per triangle, and three per child triangle of every graded level
    assert len(shape.Faces) == 3 * sum(info["grade_counts"]) > 3 * cage.n_faces
    assert info["within"]
    # the core's limit points two levels below the fit's own check, against OCCT's faces
    deep = subdivide(cage, "loop", info["check_level"] + 1, limit=True).points
    d = occt_distance(shape, deep)
    assert d <= 1.2 * info["max_dev"] + 1e-9
    assert info["max_dev"] < 2e-3 * cage.bounding_size()


def test_loop_brep_volume_is_the_limit_volume():
    cage, shape, info = loop_blob()
    v = []
    for k in (5, 6):
        r = subdivide(cage, "loop", k, limit=True)
        v.append(brep.mesh_volume(r.points, r.triangles()))
    ref = (4 * v[1] - v[0]) / 3                  # the inscribed mesh's error falls as h^2
    vol = brep.precise_volume(shape)
    assert abs(vol - ref) / abs(ref) < 2e-3, (vol, ref)


def test_loop_brep_continuity_matches_its_report():
    """OCCT's own normals on both sides of every shared edge: the largest angle is no more than
    the G1 figure the builder reports (measured at the limit samples), within sampling."""
    cage, shape, info = loop_blob()
    rep = sw.continuity_report(shape)
    assert rep["free_edges"] == 0
    assert rep["max_gap"] < 1e-6 * cage.bounding_size()
    assert rep["max_angle"] <= 1.5 * info["fit_g1"] + 0.05


def test_loop_step_round_trip_keeps_faces_and_volume(tmp_path):
    _, shape, _ = loop_blob()
    back = Part.read(brep.export(shape, tmp_path / "blob.step"))
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Volume - shape.Volume) / shape.Volume < 1e-6


def test_open_loop_cage_gives_a_shell():
    from tests.core.shapes import tri_grid
    pts, faces = tri_grid(5, 5, lambda i, j: 0.1 * i * j)
    cage = Cage(pts, faces)
    shape, info = brep_fit.build_shape_within(cage, "loop")
    assert shape.ShapeType == "Shell" and shape.isValid()
    assert len(shape.Faces) == 3 * cage.n_faces


def test_subdiv_shape_loop_feature_reports_per_region():
    cage = example("tri_blob")
    doc = FreeCAD.newDocument("loopshape")
    try:
        obj = sw.make_subdiv_shape(points=cage.points.tolist(), faces=faces_of(cage),
                                   scheme="loop", doc=doc)
        assert obj.isValid(), obj.Status
        assert obj.Shape.ShapeType == "Solid" and len(obj.Shape.Faces) > 3 * cage.n_faces
        assert "fitted:" in obj.Status and "max dev" in obj.Status
        assert "; within" in obj.Status, obj.Status
        assert abs(obj.AngularTolerance - 0.5) < 1e-12 and obj.Tolerance == 0.0
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_tolerance_picks_the_corner_depth_and_is_met():
    """The cube (eight valence-3 corners): a tolerance of 1e-3 of the size is met by a deeper
    corner cell than 1e-2 is; OCCT's distance from the core's limit points to the built faces
    stays within each tolerance."""
    cage = example("cube")
    size = cage.bounding_size()
    deep = subdivide(cage, "catmull-clark", 6, limit=True).points
    depths = []
    for rel in (1e-2, 1e-3):
        shape, info = brep_fit.build_shape_within(cage, "catmull-clark", rel * size, 0.5)
        assert info["within"], info["regions"]
        assert occt_distance(shape, deep, n=300) <= rel * size
        depths.append(info["depth"])
    assert depths[0] < depths[1]


def test_old_documents_keep_depth_as_upper_bound():
    cage = example("cube")
    doc = FreeCAD.newDocument("depthbound")
    try:
        obj = sw.make_subdiv_shape(points=cage.points.tolist(), faces=faces_of(cage), depth=2,
                                   doc=doc)
        assert obj.isValid(), obj.Status
        assert obj.Proxy.info["depth"] <= 2
        assert "NOT within" in obj.Status          # 1e-4 of the size needs a deeper cell
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_mesh_by_deviation_stays_within_and_adapts():
    cage = example("torus")
    doc = FreeCAD.newDocument("meshdev")
    try:
        shp = sw.make_subdiv_shape(points=cage.points.tolist(), faces=faces_of(cage), doc=doc)
        size = shp.Shape.BoundBox.DiagonalLength
        counts = []
        for rel in (1e-2, 1e-3):
            m = sw.mesh_by_deviation(shp, deviation=rel * size)
            p, t = mesh_deviation.mesh_arrays(m)
            d, _ = mesh_deviation.chord_deviation(p, t, shp.Shape, samples=200)
            assert d <= rel * size
            assert m.isSolid()
            counts.append(m.CountFacets)
        assert counts[1] > 3 * counts[0]               # ~sqrt(10) more per direction
        feat = sw.deviation_mesh_feature(shp, deviation=1e-2 * size)
        assert feat.TypeId == "Mesh::Feature" and feat.Mesh.CountFacets == counts[0]
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_mesh_by_deviation_refuses_bad_values(tmp_path):
    box = Part.makeBox(1, 1, 1)
    with pytest.raises(Exception, match="> 0"):
        sw.mesh_by_deviation(box, deviation=0)
    with pytest.raises(ValueError):
        sw.export_mesh_by_deviation(box, tmp_path / "a.xyz")
    out = sw.export_mesh_by_deviation(box, tmp_path / "a.stl", deviation=0.01)
    assert os.path.getsize(out) > 0


def test_nurss_with_unequal_intervals_at_extraordinary_vertices_gets_fitted_faces(tmp_path):
    """The exact patches refuse this cage (unequal intervals around the cube's corners); the
    fitted faces (graded at the corners) make a valid solid within the default tolerances, which
    OCCT confirms against the core's limit points (the deviation, and the normals on both sides
    of every shared edge)."""
    from SubdivWorkbench.core import CageError
    from SubdivWorkbench.core import bspline_patches as bp
    q = example("cube")
    rng = np.random.default_rng(3)
    knots = {(int(a), int(b)): float(rng.uniform(0.5, 2)) for a, b in q.edges.tolist()}
    cage = Cage(q.points, faces_of(q), knots=knots)
    with pytest.raises(CageError):
        bp.extract_patches(cage, "nurss-cubic")
    shape, info = brep_fit.build_shape_within(cage, "nurss-cubic")
    assert shape.ShapeType == "Solid" and shape.isValid()
    assert len(shape.Faces) > 24 and "exact_refused" in info
    assert info["within"], info["regions"]
    size = cage.bounding_size()
    deep = subdivide(cage, "nurss-cubic", 6, limit=True).points
    assert occt_distance(shape, deep, n=300) <= 1e-4 * size
    rep = sw.continuity_report(shape)
    assert rep["free_edges"] == 0 and rep["max_gap"] < 1e-6 * size
    assert rep["max_angle"] <= 0.5 + 0.1
    back = Part.read(brep.export(shape, tmp_path / "nurss.step"))
    assert len(back.Faces) == len(shape.Faces)
    assert abs(back.Volume - shape.Volume) / shape.Volume < 1e-6


def test_bad_tolerances_and_loop_on_quads_add_nothing():
    from SubdivWorkbench.core import CageError
    cage = example("cube")
    doc = FreeCAD.newDocument("badtol")
    try:
        for bad in (dict(tolerance=-1.0), dict(tolerance=float("nan")),
                    dict(angular_tolerance=0.0), dict(angular_tolerance="x"),
                    dict(scheme="loop")):
            with pytest.raises(CageError):
                sw.make_subdiv_shape(points=cage.points.tolist(), faces=faces_of(cage), doc=doc,
                                     **bad)
        assert doc.Objects == []
    finally:
        FreeCAD.closeDocument(doc.Name)

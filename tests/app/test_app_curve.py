"""SubdivCurve features in real FreeCAD documents: the emitted Part.BSplineCurve is the limit
curve (through the limit points, equal to the core's curve at every parameter), sources, outputs,
use as sweep path and extrusion profile, failures, save and reopen."""

import json
import os
import tempfile
import unittest

import numpy as np

import FreeCAD
import Part
from subdiv_app_helpers import DocCase

from SubdivWorkbench.app import curve as feature
from SubdivWorkbench.app.curve import make_subdiv_curve
from SubdivWorkbench.core import curves

RNG = np.random.default_rng(7)
POLYGON = np.array([[0, 0, 0], [4, 1, 0], [6, 4, 1], [5, 8, 0], [1, 9, -1], [-2, 6, 0],
                    [-3, 2, 1]], dtype=float)


def vertex(p):
    return Part.Vertex(FreeCAD.Vector(*map(float, p)))


def occ_values(edge, params):
    return np.array([tuple(edge.Curve.value(float(t))) for t in params])


class TestExactLimit(DocCase):
    CASES = [(scheme, closed, kind) for scheme in ("chaikin", "cubic")
             for closed in (False, True) for kind in ("uniform", "non-uniform", "zeros")]

    def intervals(self, scheme, closed, kind):
        n = len(POLYGON)
        count = n if closed or scheme == "chaikin" else n - 1
        if kind == "uniform":
            return None
        d = RNG.uniform(0.4, 2.5, count)
        if kind == "zeros":
            d[0] = 0.0                       # a double knot, at the seam of a closed curve
            if scheme == "cubic":
                d[3:5] = 0.0                  # two adjacent zeros: a triple knot (a corner)
        return d

    def test_bspline_is_the_limit_curve(self):
        for scheme, closed, kind in self.CASES:
            with self.subTest(scheme=scheme, closed=closed, kind=kind):
                d = self.intervals(scheme, closed, kind)
                obj = make_subdiv_curve(points=POLYGON, scheme=scheme, closed=closed,
                                        intervals=d, doc=self.doc)
                self.assertTrue(obj.isValid(), obj.Status)
                edges = obj.Shape.Edges
                self.assertEqual(len(edges), 1)
                edge = edges[0]
                self.assertIsInstance(edge.Curve, Part.BSplineCurve)
                self.assertEqual(obj.Shape.isClosed(), closed)
                degree = 2 if scheme == "chaikin" else 3
                # through the limit points
                for p in curves.limit_points(POLYGON, degree, closed, d):
                    self.assertLess(edge.distToShape(vertex(p))[0], 1e-9)
                # and the same curve at the same parameters as the core's evaluator
                a, b = curves.parameter_range(len(POLYGON), degree, closed, d)
                t = np.linspace(a, b, 41)
                if closed:
                    lo, hi = edge.Curve.FirstParameter, edge.Curve.LastParameter
                    t = lo + np.mod(t - lo, hi - lo)
                np.testing.assert_allclose(occ_values(edge, t),
                                           curves.evaluate(POLYGON, t, degree, closed, d),
                                           atol=1e-9)
                if not closed and degree == 3:
                    np.testing.assert_allclose(tuple(edge.Vertexes[0].Point), POLYGON[0],
                                               atol=1e-12)
                    np.testing.assert_allclose(tuple(edge.Vertexes[-1].Point), POLYGON[-1],
                                               atol=1e-12)
                self.assertTrue(obj.Shape.isValid())

    def test_refined_polygon_gives_the_same_bspline(self):
        d = RNG.uniform(0.5, 2.0, len(POLYGON))
        d[2] = 0
        refined, d2 = curves.refine(POLYGON, 3, 2, True, d)
        a = make_subdiv_curve(points=POLYGON, closed=True, intervals=d, doc=self.doc)
        b = make_subdiv_curve(points=refined, closed=True, intervals=d2, doc=self.doc)
        t = np.linspace(0, d.sum(), 29)
        ea, eb = a.Shape.Edges[0], b.Shape.Edges[0]
        for e in (ea, eb):
            lo, hi = e.Curve.FirstParameter, e.Curve.LastParameter
            self.assertAlmostEqual(hi - lo, d.sum(), places=12)
        wrap = lambda e: e.Curve.FirstParameter + np.mod(                # noqa: E731
            t - e.Curve.FirstParameter, d.sum())
        np.testing.assert_allclose(occ_values(ea, wrap(ea)), occ_values(eb, wrap(eb)),
                                   atol=1e-9)

    def test_uniform_degrees(self):
        for degree in range(1, 7):
            for closed in (False, True):
                obj = make_subdiv_curve(points=POLYGON, scheme="b-spline", degree=degree,
                                        closed=closed, doc=self.doc)
                self.assertTrue(obj.isValid(), obj.Status)
                edge = obj.Shape.Edges[0]
                self.assertEqual(edge.Curve.Degree, degree)
                for p in curves.limit_points(POLYGON, degree, closed):
                    self.assertLess(edge.distToShape(vertex(p))[0], 1e-9)


class TestOutputsAndSources(DocCase):
    def test_polyline_is_the_refined_polygon(self):
        obj = make_subdiv_curve(points=POLYGON, scheme="chaikin", closed=True, levels=3,
                                output="Polyline", doc=self.doc)
        refined, _ = curves.refine(POLYGON, 2, 3, True)
        pts = np.array([tuple(v.Point) for v in obj.Shape.Wires[0].OrderedVertexes])
        np.testing.assert_allclose(pts, refined, atol=1e-12)
        self.assertTrue(obj.Shape.isClosed())
        obj.Levels = 1
        self.doc.recompute()
        self.assertEqual(len(obj.Shape.Vertexes), 2 * len(POLYGON))

    def test_pin_ends(self):
        obj = make_subdiv_curve(points=POLYGON, scheme="chaikin", pin_ends=True, doc=self.doc)
        v = obj.Shape.Vertexes
        np.testing.assert_allclose(tuple(v[0].Point), POLYGON[0], atol=1e-12)
        np.testing.assert_allclose(tuple(v[-1].Point), POLYGON[-1], atol=1e-12)
        obj.PinEnds = False
        self.doc.recompute()
        np.testing.assert_allclose(tuple(obj.Shape.Vertexes[0].Point),
                                   (POLYGON[0] + POLYGON[1]) / 2, atol=1e-12)

    def test_placement_moves_a_points_curve(self):
        obj = make_subdiv_curve(points=POLYGON, doc=self.doc)
        obj.Placement = FreeCAD.Placement(FreeCAD.Vector(10, 0, 0), FreeCAD.Rotation())
        self.doc.recompute()
        np.testing.assert_allclose(tuple(obj.Shape.Vertexes[0].Point), POLYGON[0] + [10, 0, 0],
                                   atol=1e-12)

    def test_from_draft_wire_follows_edits(self):
        import Draft
        wire = Draft.make_wire([FreeCAD.Vector(*p) for p in POLYGON], closed=True)
        self.doc.recompute()
        obj = make_subdiv_curve(source=wire, scheme="cubic", doc=self.doc)
        self.assertTrue(obj.isValid(), obj.Status)
        self.assertTrue(obj.Closed)
        self.assertTrue(obj.Shape.isClosed())
        edge = obj.Shape.Edges[0]
        for p in curves.limit_points(POLYGON, 3, True):
            self.assertLess(edge.distToShape(vertex(p))[0], 1e-9)
        pts = list(wire.Points)
        pts[2] = FreeCAD.Vector(20, 20, 0)
        wire.Points = pts
        self.doc.recompute()
        moved = POLYGON.copy()
        moved[2] = [20, 20, 0]
        self.assertEqual(len(obj.Points), len(POLYGON))
        edge = obj.Shape.Edges[0]
        for p in curves.limit_points(moved, 3, True):
            self.assertLess(edge.distToShape(vertex(p))[0], 1e-9)

    def test_from_sketch_polygon(self):
        sketch = self.doc.addObject("Sketcher::SketchObject", "Sketch")
        square = [FreeCAD.Vector(*p) for p in [(0, 0, 0), (10, 0, 0), (10, 10, 0), (0, 10, 0)]]
        for a, b in zip(square, square[1:] + square[:1]):
            sketch.addGeometry(Part.LineSegment(a, b))
        self.doc.recompute()
        obj = make_subdiv_curve(source=sketch, scheme="chaikin", doc=self.doc)
        self.assertTrue(obj.isValid(), obj.Status)
        self.assertTrue(obj.Closed and obj.Shape.isClosed())
        # Chaikin of a square: the limit passes through the edge midpoints
        for p in [(5, 0, 0), (10, 5, 0), (5, 10, 0), (0, 5, 0)]:
            self.assertLess(obj.Shape.distToShape(vertex(p))[0], 1e-9)

    def test_sweep_path_and_extrusion_profile(self):
        square = np.array([(0, 0, 0), (10, 0, 0), (10, 10, 0), (0, 10, 0)], dtype=float)
        profile = make_subdiv_curve(points=square, closed=True, doc=self.doc, name="Profile")
        ext = self.doc.addObject("Part::Extrusion", "Pad")
        ext.Base = profile
        ext.Dir = FreeCAD.Vector(0, 0, 5)
        ext.Solid = True
        path = make_subdiv_curve(points=POLYGON, doc=self.doc, name="Path")
        circle = self.doc.addObject("Part::Circle", "Circle")
        circle.Radius = 0.3
        circle.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 0),
                                             FreeCAD.Rotation(FreeCAD.Vector(0, 1, 0), 90))
        sweep = self.doc.addObject("Part::Sweep", "Sweep")
        sweep.Sections = [circle]
        sweep.Spine = (path, [])
        sweep.Solid = True
        self.doc.recompute()
        self.assertTrue(ext.isValid() and ext.Shape.isValid())
        face_area = Part.Face(profile.Shape.Wires[0]).Area
        # (OCCT integrates the B-spline side faces to about 1e-4)
        self.assertAlmostEqual(ext.Shape.Volume, 5 * face_area, delta=1e-3 * face_area)
        self.assertGreater(face_area, 0)
        self.assertTrue(sweep.isValid() and sweep.Shape.isValid(), sweep.State)
        self.assertGreater(sweep.Shape.Volume, 0)


class TestFailuresAndPersistence(DocCase):
    def test_bad_intervals_make_the_object_invalid_with_a_reason(self):
        obj = make_subdiv_curve(points=POLYGON, intervals=[1, 2], doc=self.doc)
        self.assertFalse(obj.isValid())
        self.assertIn("Invalid", obj.State)
        self.assertTrue(obj.Status.startswith("Error:"), obj.Status)
        self.assertIn("expected 6 intervals", obj.Status)
        obj.Intervals = []
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.Status)
        obj.Intervals = [1, 0, 0, 0, 1, 1]                 # three zeros: the curve breaks
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("breaks", obj.Status)

    def test_source_with_several_wires(self):
        box = self.doc.addObject("Part::Box", "Box")
        obj = make_subdiv_curve(source=box, doc=self.doc)
        self.assertFalse(obj.isValid())
        self.assertIn("wires", obj.Status)

    def test_state_is_json_and_validated(self):
        obj = make_subdiv_curve(points=POLYGON, doc=self.doc)
        state = obj.Proxy.dumps()
        self.assertEqual(json.loads(json.dumps(state)), state)
        for bad in ([1, 2], {"type": "Other"}, {"version": 99}, {"type": "SubdivCurve", "x": 1}):
            with self.assertRaises(ValueError):
                feature.SubdivCurve.loads(obj.Proxy, bad)

    def test_save_and_reopen(self):
        obj = make_subdiv_curve(points=POLYGON, scheme="cubic", closed=True,
                                intervals=np.linspace(1, 2, len(POLYGON)), doc=self.doc)
        before = [tuple(v) for v in obj.Shape.Edges[0].Curve.getPoles()]
        path = os.path.join(tempfile.mkdtemp(prefix="subdiv-curve-"), "curve.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        again = self.doc.getObject("SubdivCurve")
        self.assertIsInstance(again.Proxy, feature.SubdivCurve)
        self.assertEqual(list(again.Intervals), list(np.linspace(1, 2, len(POLYGON))))
        again.touch()
        self.doc.recompute()
        self.assertTrue(again.isValid(), again.Status)
        after = [tuple(v) for v in again.Shape.Edges[0].Curve.getPoles()]
        np.testing.assert_allclose(after, before, atol=1e-12)


if __name__ == "__main__":
    unittest.main()

"""``SubdivCurve``: the proxy of a ``Part::FeaturePython`` whose Shape is a subdivision curve.

The class and module names are stored in documents: keep ``SubdivWorkbench.app.curve.SubdivCurve``.

Properties (group):
  Source (Curve)          optional link: a Draft wire, a sketch whose geometry is one polygon, or
                          any shape with one wire; its vertices in order are the control polygon,
                          and while it is set Points and Closed mirror it
  Points, Closed (Curve)  the control polygon (local coordinates), used when there is no Source
  Scheme (Subdivision)    chaikin (degree 2), cubic (degree 3), b-spline (uniform, any Degree)
  Degree (Subdivision)    the degree of the b-spline scheme
  Intervals (Subdivision) knot intervals, empty for uniform: one per point (chaikin), one per
                          segment (cubic; a closed curve has as many segments as points); zeros
                          make multiple knots (cubic: one zero C1, two adjacent zeros a corner)
  Levels (Subdivision)    refinement levels of the Polyline output
  Output (Subdivision)    B-spline: the exact limit curve as one Part.BSplineCurve edge (levels do
                          not change it); Polyline: the polygon refined Levels times
  PinEnds (Subdivision)   open curves of even degree (chaikin) start at the first point and end at
                          the last (the end points are repeated); odd degrees always do
  Status (Status)         read-only: what the last recompute made, or why it failed

The Shape is a wire (one edge for the B-spline), so it serves as a sweep path, and a closed planar
one as the profile of a Part extrusion (Solid) or a face. A failure writes the reason to Status and
the report view and raises, so FreeCAD marks the object invalid.
"""

import time

import numpy as np

import FreeCAD
import Part

from ..core import CageError, curves
from . import compat, convert, failure, viewing
from .proxy import StoredState, set_enum, set_if_changed

TYPE = "SubdivCurve"
STATE_VERSION = 1
SCHEMES = ("chaikin", "cubic", "b-spline")
OUTPUTS = ("B-spline", "Polyline")
MAX_LEVELS = 12
MAX_DEGREE = 9
#: the largest refined polyline a recompute makes (points)
MAX_OUTPUT_POINTS = 2_000_000

_T = compat.QT_TRANSLATE_NOOP
PROPERTIES = (
    ("App::PropertyLink", "Source", "Curve",
     _T("App::Property", "Draft wire, sketch polygon or shape with one wire: the control polygon")),
    ("App::PropertyVectorList", "Points", "Curve", _T("App::Property", "Control points")),
    ("App::PropertyBool", "Closed", "Curve", _T("App::Property", "Closed control polygon")),
    ("App::PropertyEnumeration", "Scheme", "Subdivision",
     _T("App::Property", "chaikin (quadratic), cubic, or uniform b-spline of any degree")),
    ("App::PropertyIntegerConstraint", "Degree", "Subdivision",
     _T("App::Property", "Degree of the b-spline scheme")),
    ("App::PropertyFloatList", "Intervals", "Subdivision",
     _T("App::Property", "Knot intervals (empty: uniform): per point for chaikin, per segment "
                         "for cubic; 0 makes a multiple knot")),
    ("App::PropertyIntegerConstraint", "Levels", "Subdivision",
     _T("App::Property", "Refinement levels of the polyline output")),
    ("App::PropertyEnumeration", "Output", "Subdivision",
     _T("App::Property", "B-spline: the exact limit curve; Polyline: the refined polygon")),
    ("App::PropertyBool", "PinEnds", "Subdivision",
     _T("App::Property", "Open curves of even degree start and end at the end points")),
    ("App::PropertyString", "Status", "Status",
     _T("App::Property", "What the last recompute made, or why it failed")),
)


def setup_properties(obj):
    """Add the properties ``obj`` lacks (new objects, documents from older versions)."""
    have = set(obj.PropertiesList)
    for kind, name, group, tip in PROPERTIES:
        if name in have:
            continue
        obj.addProperty(kind, name, group, tip)
        if name == "Degree":
            obj.Degree = (3, 1, MAX_DEGREE, 1)
        elif name == "Levels":
            obj.Levels = (3, 0, MAX_LEVELS, 1)
    set_enum(obj, "Scheme", SCHEMES, "cubic")
    set_enum(obj, "Output", OUTPUTS, "B-spline")
    obj.Degree = (min(max(int(obj.Degree), 1), MAX_DEGREE), 1, MAX_DEGREE, 1)
    obj.Levels = (min(max(int(obj.Levels), 0), MAX_LEVELS), 0, MAX_LEVELS, 1)
    obj.setEditorMode("Status", 1)


def degree_of(obj):
    return {"chaikin": 2, "cubic": 3}.get(obj.Scheme, int(obj.Degree))


def polygon_from_shape(shape):
    """``(points (n, 3), closed)``: the ordered vertices of a shape's only wire."""
    wires = shape.Wires
    if len(wires) != 1:
        if not wires and len(shape.Edges) == 1:
            wires = [Part.Wire(shape.Edges)]
        else:
            raise CageError(f"the source has {len(wires)} wires; a curve needs exactly one "
                            f"(one polygon)")
    wire = wires[0]
    points = np.array([tuple(v.Point) for v in wire.OrderedVertexes], dtype=float)
    closed = bool(wire.isClosed())
    if closed and len(points) > 1 and np.allclose(points[0], points[-1], atol=1e-12):
        points = points[:-1]
    return points.reshape(-1, 3), closed


class SubdivCurve(StoredState):
    """Proxy of a subdivision-curve feature (``Part::FeaturePython``)."""

    def __init__(self, obj):
        self.Type = TYPE
        self._state_error = None
        obj.Proxy = self
        setup_properties(obj)

    TYPE = TYPE
    STATE_VERSION = STATE_VERSION

    # ---- state: JSON-safe, validated: proxy.StoredState ------------------------------------
    def onDocumentRestored(self, obj):
        """Checks and migrations of restored documents live here, in one place."""
        error = getattr(self, "_state_error", "the stored proxy state could not be read")
        from .proxy import report_state_error, wrong_type
        wrong = wrong_type(obj, "Part::FeaturePython")
        if wrong:                                # a tampered file: not ours to set up
            self._state_error = wrong
            report_state_error(obj, f"Error: {wrong}")
            return
        self._state_error = error
        setup_properties(obj)
        if error:
            set_if_changed(obj, "Status", f"Error: {error}")
            FreeCAD.Console.PrintError(f"{obj.Label}: {obj.Status}\n")
        viewing.attach(obj, TYPE, deferred=True)

    # ---- recompute ---------------------------------------------------------------------------
    def execute(self, obj):
        start = time.perf_counter()
        try:
            if getattr(self, "_state_error", None):
                raise CageError(f"not recomputed: {self._state_error}; recreate the object")
            points, closed = self.polygon(obj)
            shape, text = build_shape(points, closed, degree_of(obj), list(obj.Intervals),
                                      obj.Output, int(obj.Levels), bool(obj.PinEnds))
            error = None
        except Exception as exc:
            error = failure.report(obj, exc, lambda text: set_if_changed(obj, "Status", text))
        if error is not None:          # reported once (see app/failure.py)
            raise error from None
        shape.Placement = obj.Placement
        obj.Shape = shape
        set_if_changed(obj, "Status", f"{obj.Scheme}, {text} in "
                                       f"{time.perf_counter() - start:.3f} s")
        viewing.succeeded(self)

    def polygon(self, obj):
        """``(points (n, 3) local, closed)`` from the Source (stored into Points) or Points."""
        if obj.Source is not None:
            shape = getattr(obj.Source, "Shape", None)
            if shape is None or shape.isNull():
                raise CageError(f"the source {obj.Source.Label!r} has no shape")
            points, closed = polygon_from_shape(shape)
            points = convert.to_local(points, obj.Placement)
            old = np.array([tuple(p) for p in obj.Points], dtype=float).reshape(-1, 3)
            if old.shape != points.shape or not np.allclose(old, points, rtol=0, atol=1e-12):
                obj.Points = [FreeCAD.Vector(*p) for p in points.tolist()]
            set_if_changed(obj, "Closed", closed)
            return points, closed
        points = np.array([tuple(p) for p in obj.Points], dtype=float).reshape(-1, 3)
        if len(points) == 0:
            raise CageError("no control polygon: set Source, or Points")
        return points, bool(obj.Closed)


def build_shape(points, closed, degree, intervals, output, levels, pin_ends=False):
    """``(Part.Wire, description)`` of the curve (the core's limit B-spline, or its polyline)."""
    d = np.asarray(intervals, dtype=float) if len(intervals) else None
    if pin_ends and not closed:
        points, d = curves.pinned(points, degree, d)
    if output == "B-spline":
        poles, mults, knots, periodic, deg = curves.part_arguments(
            *curves.limit_bspline(points, degree, closed, d))
        curve = Part.BSplineCurve()
        curve.buildFromPolesMultsKnots([FreeCAD.Vector(*p) for p in poles.tolist()],
                                       [int(m) for m in mults], [float(k) for k in knots],
                                       bool(periodic), int(deg))
        wire = Part.Wire([curve.toShape()])
        text = (f"degree {deg} B-spline, {len(poles)} poles, {len(knots)} knots"
                f"{', periodic' if periodic else ''} (exact limit of {len(points)} points)")
        return wire, text
    if output != "Polyline":
        raise CageError(f"unknown output {output!r}; use one of {OUTPUTS}")
    if not 0 <= levels <= MAX_LEVELS:
        raise CageError(f"Levels must be in 0..{MAX_LEVELS}, got {levels}")
    n = len(points)
    estimate = n * 2 ** levels
    if estimate > MAX_OUTPUT_POINTS:
        raise CageError(f"output size: {levels} levels would make about {estimate:,} points, "
                        f"above the workbench limit of {MAX_OUTPUT_POINTS:,}; lower Levels")
    refined, _ = curves.refine(points, degree, levels, closed, d)
    keep = np.ones(len(refined), dtype=bool)               # coincident points (zero intervals)
    step = np.linalg.norm(np.diff(refined, axis=0), axis=1)
    keep[1:] = step > 1e-12 * max(1.0, float(np.ptp(refined, axis=0).max()))
    pts = refined[keep]
    if closed and len(pts) > 1 and np.linalg.norm(pts[-1] - pts[0]) <= 1e-12:
        pts = pts[:-1]
    vecs = [FreeCAD.Vector(*p) for p in pts.tolist()]
    if closed:
        vecs.append(vecs[0])
    if len(vecs) < 2:
        raise CageError("the refined polygon has fewer than two distinct points")
    return Part.makePolygon(vecs), f"polyline of {len(pts)} points ({levels} levels)"


def is_subdiv_curve(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == TYPE


def make_subdiv_curve(source=None, points=None, scheme="cubic", levels=3, doc=None, *,
                      degree=None, closed=False, intervals=None, output="B-spline",
                      pin_ends=False, name="SubdivCurve", recompute=True):
    """A new SubdivCurve feature.

    source : a document object with one wire (Draft wire, sketch polygon), or None to use
        ``points`` ((n, 3) float) and ``closed``.
    scheme : "chaikin", "cubic" or "b-spline" (then ``degree``, default 3).
    intervals : knot intervals (see the module docstring), None for uniform.
    output : "B-spline" (the exact limit) or "Polyline" (``levels`` refinements).
    Returns the object; with ``recompute`` the document is recomputed (check ``obj.isValid()``
    and ``obj.Status``).
    """
    if source is None and points is None:
        raise CageError("make_subdiv_curve needs a source object, or points")
    if not isinstance(scheme, str) or scheme not in SCHEMES:
        raise CageError(f"unknown curve scheme {scheme!r}; use one of {SCHEMES}")
    from ..core.schemes.base import check_levels
    levels = check_levels(levels, MAX_LEVELS, "levels")          # before an object is added
    if degree is not None:
        degree = check_levels(degree, MAX_DEGREE, "degree")
        if degree < 1:
            raise CageError(f"degree must be in 1..{MAX_DEGREE}, got {degree}")
    if output not in OUTPUTS:
        raise CageError(f"unknown output {output!r}; use one of {OUTPUTS}")
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    obj = doc.addObject("Part::FeaturePython", name)
    SubdivCurve(obj)
    obj.Scheme = scheme
    if degree is not None:
        obj.Degree = int(degree)
    obj.Levels = int(levels)
    obj.Output = output
    obj.PinEnds = bool(pin_ends)
    obj.Intervals = [] if intervals is None else [float(v) for v in intervals]
    viewing.attach(obj, TYPE)
    if source is not None:
        obj.Source = source
        viewing.hide_source_after_success(obj.Proxy, source)   # a failed curve leaves it shown
    else:
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] not in (2, 3) or not np.isfinite(pts).all():
            raise CageError(f"points must be a finite (n, 3) array, got shape {pts.shape}")
        if pts.shape[1] == 2:
            pts = np.column_stack([pts, np.zeros(len(pts))])
        obj.Points = [FreeCAD.Vector(*p) for p in pts.tolist()]
        obj.Closed = bool(closed)
    if recompute:
        doc.recompute()
    return obj

"""Macro API of the CAD bridge: B-rep features of limit surfaces, continuity, STEP/IGES/BREP.

>>> import SubdivWorkbench as sw
>>> surf = sw.make_subdiv_surface(points=pts, faces=faces)
>>> shp = sw.make_subdiv_shape(surface=surf)          # shp.Shape: a valid Part.Solid
>>> sw.continuity_report(shp)["max_angle"]
>>> sw.export_shape(shp, "/tmp/part.step")
"""


import numpy as np

import FreeCAD

from ..core import BOUNDARY_MODES, CageError
from . import brep, convert, edgedata, viewing
from .shape import SCHEMES, SubdivShape, check_depth, is_subdiv_shape


def make_subdiv_shape(surface=None, points=None, faces=None, scheme="catmull-clark", knots=None,
                      sharpness=None, doc=None, *, tolerance=None, angular_tolerance=0.5,
                      depth=6, solid=True, boundary="edge-only", name="SubdivShape",
                      recompute=True):
    """A new SubdivShape (``Part::FeaturePython``) whose Shape is the B-rep of the limit surface.

    surface : a SubdivSurface to follow, or None to use ``points`` / ``faces`` (with optional
        ``knots`` and ``sharpness`` as ``{(i, j): value}``).
    tolerance : largest distance of the faces to the limit surface, in document units (None: 1e-4
        of the cage size); ``angular_tolerance``: largest normal deviation in degrees. ``depth``
        is the upper bound of the corner-cell depth (exact schemes).
    Returns the object; with ``recompute`` the document is recomputed (check ``obj.isValid()`` and
    ``obj.Status``).
    """
    if surface is None and (points is None or faces is None):
        raise CageError("make_subdiv_shape needs a surface, or points and faces")
    from .api import check_choice, check_scheme
    depth = check_depth(depth)
    for value, what in ((tolerance or 0.0, "tolerance"), (angular_tolerance, "angular_tolerance")):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not np.isfinite(value) or value < 0 or (what != "tolerance" and value == 0):
            raise CageError(f"{what} must be a number > 0 (tolerance: >= 0, 0 = 1e-4 of the "
                            f"cage size), got {value!r}")
    boundary = check_choice(boundary, BOUNDARY_MODES, "boundary")
    if surface is None:
        scheme = check_scheme(scheme, SCHEMES)
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cage = convert.make_cage(points, faces, sharpness=sharpness, knots=knots)
        if scheme == "loop" and (np.asarray(cage.face_sizes) != 3).any():
            raise CageError("the loop scheme needs a cage of triangles; use catmull-clark for "
                            "quads and polygons")
    elif getattr(getattr(surface, "Proxy", None), "Type", None) != "SubdivSurface":
        label = getattr(surface, "Label", surface)
        raise CageError(f"surface must be a SubdivSurface, got {label!r}")
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    obj = doc.addObject("Part::FeaturePython", name)
    SubdivShape(obj)
    obj.Depth = int(depth)
    obj.Tolerance = float(tolerance or 0.0)
    obj.AngularTolerance = float(angular_tolerance)
    obj.MakeSolid = bool(solid)
    obj.BoundaryMode = boundary
    if surface is not None:
        obj.Surface = surface
    else:
        obj.Scheme = scheme
        faces = convert.store_cage(obj, points, faces)
        for prop, values, directed in (("Sharpness", sharpness, False),
                                       ("KnotSpacings", knots, True)):
            mapping = {}
            for (i, j), value in dict(values or {}).items():
                mapping = edgedata.set_values(mapping, [(i, j)], value, directed)
            setattr(obj, prop, mapping)
    viewing.attach(obj, "SubdivShape")
    viewing.hide_source_after_success(obj.Proxy, surface)   # a failed shape leaves it shown
    if recompute:
        doc.recompute()
    return obj


def _shape(obj):
    return obj.Shape if hasattr(obj, "Shape") and not hasattr(obj, "ShapeType") else obj


def continuity_report(shape, samples=7):
    """Position gap and normal deviation (degrees) on every shared edge of a SubdivShape (or any
    Part shape): see :func:`.brep.continuity_report`. Edges with a deviation above 1 degree on a
    SubdivShape are creases or cone points (listed in ``"features"``)."""
    rep = brep.continuity_report(_shape(shape), samples)
    rep["features"] = [r for r in rep["edges"] if r[2] > 1.0]
    smooth = [r for r in rep["edges"] if r[2] <= 1.0]
    rep["smooth_max_angle"] = max([r[2] for r in smooth], default=0.0)
    return rep


EXPORT_FORMATS = tuple(sorted(set(brep.EXPORT_FORMATS)))


def export_shape(obj, path):
    """Write the Shape of ``obj`` (a SubdivShape or any Part feature / shape) to ``path`` as STEP,
    IGES or BREP (by extension)."""
    return brep.export(_shape(obj), path)


def export_step(obj, path):
    return export_shape(obj, path)


def export_iges(obj, path):
    return export_shape(obj, path)


def export_brep(obj, path):
    return export_shape(obj, path)


__all__ = ["make_subdiv_shape", "continuity_report", "export_shape", "export_step",
           "export_iges", "export_brep", "is_subdiv_shape"]

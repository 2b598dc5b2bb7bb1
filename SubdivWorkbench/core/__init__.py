"""SubdivWorkbench core: cages, subdivision schemes, stencils and limit surfaces.

Pure numpy/scipy (+ openmesh for file I/O); never imports FreeCAD.

>>> from SubdivWorkbench.core import Cage, subdivide
>>> cube = Cage(points, faces)
>>> smooth = subdivide(cube, "catmull-clark", 3, limit=True)
"""

from .cage import BOUNDARY_MODES, CREASE_METHODS, Cage
from .errors import CageError, Cancelled
from .schemes import available_schemes, make_subdivider, set_output_limit
from .stencils import Plan, Step


def subdivide(cage, scheme="catmull-clark", levels=1, limit=False, vertex_order="core",
              **options):
    """``cage`` refined ``levels`` times with ``scheme`` (points on the limit surface with ``limit``,
    which also sets ``normals``); ``vertex_order="opensubdiv"``: vertices and faces numbered as
    OpenSubdiv's refiner numbers them (Catmull-Clark, Loop)."""
    return make_subdivider(scheme, **options).refine(cage, levels, limit=limit,
                                                     vertex_order=vertex_order)


__all__ = ["Cage", "CageError", "Cancelled", "BOUNDARY_MODES", "CREASE_METHODS",
           "available_schemes", "make_subdivider", "set_output_limit", "subdivide", "Plan",
           "Step"]

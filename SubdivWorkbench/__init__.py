"""SubdivWorkbench: subdivision surfaces as parametric CAD features in FreeCAD.

``SubdivWorkbench.core`` works without FreeCAD. The macro API below imports FreeCAD lazily, on
first use of one of its names:

>>> import SubdivWorkbench as sw
>>> surf = sw.make_subdiv_surface(source=box, levels=3)
>>> sw.set_knot_spacing(surf, [(0, 1)], 0.5)
>>> cube = sw.make_cage_primitive("cube")
>>> sw.extrude_faces(cube, [0], 2.0)          # cage edits (app/cage_edit.py), one undo step
"""

__version__ = "0.1.0"

#: macro API name -> module (relative to this package) that defines it
_API = {name: "app.api" for name in (
    "make_subdiv_surface", "make_cage_primitive", "set_cage", "set_cage_points",
    "set_knot_spacing", "set_sharpness", "set_corner_sharpness", "set_holes", "cage_edges",
    "to_mesh_feature", "export_mesh")}
_API["make_subdiv_curve"] = "app.curve"
_API.update({name: "app.cage_edit" for name in (
    "move_cage_points", "transform_cage_points", "extrude_faces", "inset_faces", "loop_cut",
    "split_edge", "delete_faces", "merge_vertices", "detach_source", "import_cage",
    "export_cage")})
_API.update({name: "app.shape_api" for name in (
    "make_subdiv_shape", "continuity_report", "export_shape")})
_API.update({name: "app.mesh_deviation" for name in (
    "mesh_by_deviation", "deviation_mesh_feature", "export_mesh_by_deviation")})


def __getattr__(name):
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + list(_API))


__all__ = sorted(_API)

"""Command: a mesh of the selected B-rep shapes that follows a chord deviation (OCCT meshing of
the B-spline faces, :mod:`..app.mesh_deviation`), registered on import; ``COMMANDS`` lists it."""

import FreeCAD
import FreeCADGui

from ..app import mesh_deviation
from ..app.compat import QT_TRANSLATE_NOOP, translate
from ..app.shape import is_subdiv_shape
from . import icon_path
from .panels import transaction


def _meshable(obj):
    shape = getattr(obj, "Shape", None)
    return is_subdiv_shape(obj) or (shape is not None and not shape.isNull() and
                                    bool(shape.Faces) and obj.TypeId.startswith("Part::"))


def ask_deviation(objs):
    """The chord deviation (document units) to mesh ``objs`` with, or None (a dialog; tests
    replace this function). The default is 1e-4 of the largest bounding-box diagonal."""
    from PySide import QtGui
    size = max(o.Shape.BoundBox.DiagonalLength for o in objs)
    value, ok = QtGui.QInputDialog.getDouble(
        FreeCADGui.getMainWindow(), translate("Subdiv_MeshByDeviation", "Mesh by deviation"),
        translate("Subdiv_MeshByDeviation", "Largest chord deviation (document units):"),
        mesh_deviation.DEFAULT_RELATIVE * size, 1e-9 * size, size, 6)
    return value if ok else None


class MeshByDeviation:
    def GetResources(self):
        return {"Pixmap": icon_path("ToMesh.svg"),
                "MenuText": QT_TRANSLATE_NOOP("Subdiv_MeshByDeviation", "Mesh by deviation"),
                "ToolTip": QT_TRANSLATE_NOOP("Subdiv_MeshByDeviation", "Make a mesh of each "
                                             "selected B-rep shape whose triangles stay within a "
                                             "chord deviation of the surface: few triangles "
                                             "where it is flat, many where it is curved")}

    def IsActive(self):
        return any(_meshable(o) for o in FreeCADGui.Selection.getSelection())

    def Activated(self):
        objs = [o for o in FreeCADGui.Selection.getSelection() if _meshable(o)]
        deviation = ask_deviation(objs)
        if deviation is None:
            return
        doc = objs[0].Document
        made = transaction(doc, translate("Subdiv_MeshByDeviation", "Mesh by deviation"),
                           lambda: [mesh_deviation.deviation_mesh_feature(o, deviation, doc=doc)
                                    for o in objs])
        for m in made:
            FreeCAD.Console.PrintMessage(f"SubdivWorkbench: {m.Label}: {m.Mesh.CountFacets} "
                                         f"triangles within {deviation:g}\n")


_COMMANDS = {"Subdiv_MeshByDeviation": MeshByDeviation()}
for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)

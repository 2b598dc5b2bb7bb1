"""Run inside ``freecad`` under Xvfb (``make readme-gui``): the workbench in use, as a user sees
it, saved as ``resources/readme/freecad.png`` (or ``$SUBDIV_SCREENSHOT``).

The scene: a cage cylinder with a sharp top rim (Catmull-Clark, cage shown with the crease in
red, Flat Lines drawing the refined quads), a box's limit surface as an exact B-rep solid beside
it, the tree with the sources nested under their results and the surface's properties."""

import os
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.environ.get("SUBDIV_SCREENSHOT", os.path.join(ROOT, "resources", "readme", "freecad.png"))


def process(n=5):
    for _ in range(n):
        QtGui.QApplication.processEvents()


try:
    mw = FreeCADGui.getMainWindow()
    mw.resize(1440, 880)
    # the property view shows the selected cage; no green selection colour over the picture
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/View").SetBool("EnableSelection", False)
    mw.move(0, 0)
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    import SubdivWorkbench as sw
    from SubdivWorkbench.gui import view_surface
    doc = FreeCAD.newDocument("Subdivision")
    cyl = sw.make_cage_primitive("cylinder", doc=doc, levels=2, radius=10.0, height=16.0,
                                 sides=6, segments=2)
    cyl.Label = "Cylinder cage"
    edges = view_surface.stored_edges(cyl)
    top = [tuple(e) for e in edges.tolist() if e[0] >= 12 and e[1] >= 12]
    sw.set_sharpness(cyl, top, float("inf"))
    cyl.ViewObject.DisplayMode = "Flat Lines"
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 16, 16, 16
    box.Placement.Base = FreeCAD.Vector(22, -8, 0)
    doc.recompute()
    surf = sw.make_subdiv_surface(source=box, doc=doc, levels=3)
    surf.Label = "Box surface"
    shape = sw.make_subdiv_shape(surface=surf, doc=doc)
    shape.Label = "Box B-rep solid"
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    tree = mw.findChild(QtGui.QTreeWidget)
    combo = [t for t in mw.findChildren(QtGui.QTabWidget) if t.count() == 2]
    if combo:
        combo[0].setCurrentIndex(0)              # the Model tab: tree and properties
    if tree is not None:
        tree.expandAll()
        item = tree.findItems("Cylinder cage", QtCore.Qt.MatchRecursive)
        if item:
            tree.setCurrentItem(item[0])
    FreeCADGui.Selection.addSelection(cyl)       # its properties, as a click in the tree shows
    process()
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    process(20)
    screen = QtGui.QApplication.primaryScreen()
    picture = screen.grabWindow(mw.winId())
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    picture.save(OUT)
    FreeCAD.Console.PrintMessage(f"wrote {OUT}\n")
except Exception:
    traceback.print_exc()
finally:
    QtGui.QApplication.instance().quit()

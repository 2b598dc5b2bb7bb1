"""Run inside ``freecad`` (under xvfb-run): open each document of ``$SUBDIV_SHOTS_JOBS`` and save
an isometric screenshot; writes ``{png: true or error}`` to ``$SUBDIV_SHOTS_RESULT`` and quits."""

import json
import os
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtGui

done = {}
try:
    with open(os.environ["SUBDIV_SHOTS_JOBS"]) as f:
        jobs = json.load(f)
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    for job in jobs:
        try:
            doc = FreeCAD.openDocument(job["fcstd"])
            QtGui.QApplication.processEvents()
            from SubdivWorkbench.app import surface
            for obj in doc.Objects:
                if surface.is_subdiv_surface(obj):
                    surface._attach_now(obj)        # documents made headless: show the cage
            QtGui.QApplication.processEvents()
            view = FreeCADGui.ActiveDocument.ActiveView
            view.viewIsometric()
            FreeCADGui.SendMsgToActiveView("ViewFit")
            QtGui.QApplication.processEvents()
            from SubdivWorkbench.core.files import atomic_path
            with atomic_path(job["png"]) as tmp:        # no half-written picture, ever
                view.saveImage(tmp, 800, 600, "White")
            done[job["png"]] = os.path.getsize(job["png"]) > 0
            FreeCAD.closeDocument(doc.Name)
        except Exception:
            done[job["png"]] = traceback.format_exc()
finally:
    with open(os.environ["SUBDIV_SHOTS_RESULT"], "w") as f:
        json.dump(done, f)
    QtGui.QApplication.instance().quit()

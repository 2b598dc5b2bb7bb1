# SubdivWorkbench: App-level start-up (run by FreeCAD with exec(); __file__ is undefined here).
# Registers the document tests so that `freecadcmd -t TestSubdivWorkbenchApp` runs them.
import FreeCAD

FreeCAD.__unit_test__ += ["TestSubdivWorkbenchApp"]

"""Start FreeCAD inside this Python (``/usr/bin/python3``) the way ``freecadcmd`` would.

A private user folder (``FREECAD_USER_HOME``) whose ``Mod/SubdivWorkbench`` links to this
checkout, so that Init.py runs and documents may restore our proxies (Debian's build imports proxy
classes only from Mod folders). Nothing happens when FreeCAD is already running (freecadcmd -t).
"""

import atexit
import os
import shutil
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FREECAD_LIB = os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")


def make_user_home(with_workbench=True):
    """A fresh FreeCAD user folder (removed at exit), optionally with this workbench in Mod/."""
    home = tempfile.mkdtemp(prefix="subdiv-fc-home-")
    atexit.register(shutil.rmtree, home, True)
    if with_workbench:
        os.makedirs(os.path.join(home, "Mod"))
        os.symlink(ROOT, os.path.join(home, "Mod", "SubdivWorkbench"))
    return home


def start():
    if "FreeCAD" in sys.modules:
        return sys.modules["FreeCAD"]
    os.environ["FREECAD_USER_HOME"] = make_user_home()
    if FREECAD_LIB not in sys.path:
        sys.path.append(FREECAD_LIB)
    if ROOT not in sys.path:
        sys.path.insert(0, ROOT)
    import FreeCAD
    res = FreeCAD.getResourceDir()
    mod = os.path.join(res, "Mod")
    if os.path.isdir(mod):                 # what freecadcmd puts on sys.path (Draft, PartDesign)
        for name in sorted(os.listdir(mod)):
            path = os.path.join(mod, name)
            if os.path.isdir(path) and path not in sys.path:
                sys.path.append(path)
        sys.path += [p for p in (mod, os.path.join(res, "Ext")) if p not in sys.path]
    return FreeCAD

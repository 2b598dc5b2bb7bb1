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
    """FreeCAD imported with a private user folder, and the package's own headless start-up
    (:func:`SubdivWorkbench.headless.start_freecad`, the README's route) for the paths."""
    if "FreeCAD" in sys.modules:
        return sys.modules["FreeCAD"]
    os.environ["FREECAD_USER_HOME"] = make_user_home()
    if ROOT not in sys.path:
        sys.path.insert(0, ROOT)
    from SubdivWorkbench.headless import start_freecad
    return start_freecad(FREECAD_LIB)

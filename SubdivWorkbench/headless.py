"""FreeCAD in a plain Python (``/usr/bin/python3``), set up the way ``freecadcmd`` sets it up.

    import sys; sys.path.append("/path/to/SubdivWorkbench")    # the checkout (or the Mod link)
    from SubdivWorkbench.headless import start_freecad
    FreeCAD = start_freecad()

Putting only FreeCAD's library folder on ``sys.path`` is not enough: Draft and PartDesign are
Python modules in ``<resource dir>/Mod/*``, and on FreeCAD 1.0 ``Part.makeCompound`` imports the
module ``PartEnums`` from ``Mod/Part`` (without it the process exits 1 with no message).
:func:`start_freecad` adds the library folder, imports FreeCAD and appends every
``<resource dir>/Mod/<name>`` folder, ``Mod`` and ``Ext`` (what ``freecadcmd`` has on its path).
It works on FreeCAD 0.20.2 and 1.x, and does nothing harmful inside a running FreeCAD.
This module imports nothing at import time: it is safe before FreeCAD is importable.
"""

import os
import sys

#: where Debian (and Ubuntu) put FreeCAD's Python modules (FreeCAD.so, Part.so, ...)
FREECAD_LIBS = ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib",
                "/usr/local/lib/freecad/lib")


def freecad_lib():
    """The folder holding ``FreeCAD.so``: ``$FREECAD_LIB`` if set, else the first of
    :data:`FREECAD_LIBS` that exists (None if none does)."""
    env = os.environ.get("FREECAD_LIB")
    if env:
        return env
    for path in FREECAD_LIBS:
        if os.path.isfile(os.path.join(path, "FreeCAD.so")):
            return path
    return None


def module_paths(resource_dir):
    """What ``freecadcmd`` puts on ``sys.path`` from FreeCAD's resource folder: each
    ``Mod/<name>`` folder (sorted), then ``Mod`` and ``Ext``."""
    mod = os.path.join(resource_dir, "Mod")
    out = []
    if os.path.isdir(mod):
        out += [os.path.join(mod, name) for name in sorted(os.listdir(mod))
                if os.path.isdir(os.path.join(mod, name))]
        out.append(mod)
    ext = os.path.join(resource_dir, "Ext")
    if os.path.isdir(ext):
        out.append(ext)
    return out


def start_freecad(lib=None):
    """Import FreeCAD (``lib``: the folder of ``FreeCAD.so``, see :func:`freecad_lib`) and put
    the paths Part/Draft/PartDesign need on ``sys.path``; returns the ``FreeCAD`` module.

    Raises ImportError naming the folders tried when FreeCAD cannot be imported."""
    if "FreeCAD" not in sys.modules:
        lib = lib or freecad_lib()
        if lib and lib not in sys.path:
            sys.path.append(lib)
        try:
            import FreeCAD  # noqa: F401
        except ImportError as exc:
            tried = lib or ", ".join(FREECAD_LIBS)
            raise ImportError(f"FreeCAD is not importable from {tried} ({exc}); install "
                              f"freecad-python3 or set FREECAD_LIB to the folder of "
                              f"FreeCAD.so") from exc
    import FreeCAD
    for path in module_paths(FreeCAD.getResourceDir()):
        if path not in sys.path:
            sys.path.append(path)
    return FreeCAD

"""FreeCAD GUI layer: commands, view providers, task panels (imported only when the GUI is up).

Command modules: each ``SubdivWorkbench.gui.<name>`` in :data:`COMMAND_MODULES` registers its
commands with ``FreeCADGui.addCommand`` on import and lists them in ``COMMANDS``. Modules other
than ``commands`` are optional (other features add them); a missing one is logged, not fatal.
"""

import os

#: the workbench's command modules, in toolbar order; all but the first are optional
COMMAND_MODULES = ("commands", "shape_commands", "curve_commands", "cage_file_commands",
                   "mesh_commands")

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "resources")
ICONS = os.path.join(RESOURCES, "icons")
#: SubdivWorkbench_<lang>.qm files (and the SubdivWorkbench.ts template they come from)
TRANSLATIONS = os.path.join(RESOURCES, "translations")


def icon_path(name):
    """Full path of ``resources/icons/<name>`` (found from this module, not from Init files)."""
    return os.path.join(ICONS, name)


def setup_start():
    """What FreeCAD sets up at start-up, before the workbench is first picked (cheap: no numpy):
    translations (as FreeCAD's own Python workbenches: ``addLanguagePath`` + ``updateLocale``),
    the icon path (the preferences page finds ``preferences-subdivision.svg`` there) and
    Edit > Preferences > Subdivision."""
    import FreeCADGui
    global _started
    if _started:
        return
    _started = True
    FreeCADGui.addLanguagePath(TRANSLATIONS)
    FreeCADGui.updateLocale()
    FreeCADGui.addIconPath(ICONS)
    from . import preferences_page
    preferences_page.register()


def setup_gui():
    """What the workbench sets up when it is first picked: the above, and the progress dialog
    for long work."""
    setup_start()
    from . import progress_dialog
    progress_dialog.install()


_started = False


def collect_commands():
    """``[(module name, [command names])]`` of the command modules that import."""
    import importlib

    import FreeCAD
    found = []
    for i, name in enumerate(COMMAND_MODULES):
        full = f"{__name__}.{name}"
        try:
            module = importlib.import_module(full)
        except ModuleNotFoundError as exc:
            if i == 0 or exc.name != full:
                raise
            FreeCAD.Console.PrintLog(f"SubdivWorkbench: optional command module {full} "
                                     f"not present, its commands are not shown\n")
            continue
        found.append((name, list(getattr(module, "COMMANDS", []))))
    return found

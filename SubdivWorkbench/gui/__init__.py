"""FreeCAD GUI layer: commands, view providers, task panels (imported only when the GUI is up).

Command modules: each ``SubdivWorkbench.gui.<name>`` in :data:`COMMAND_MODULES` registers its
commands with ``FreeCADGui.addCommand`` on import and lists them in ``COMMANDS``. Modules other
than ``commands`` are optional (other features add them); a missing one is logged, not fatal.
"""

import os

#: the workbench's command modules, in toolbar order; all but the first are optional
COMMAND_MODULES = ("commands", "shape_commands", "curve_commands")

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "resources")
ICONS = os.path.join(RESOURCES, "icons")
#: SubdivWorkbench_<lang>.qm files (and the SubdivWorkbench.ts template they come from)
TRANSLATIONS = os.path.join(RESOURCES, "translations")


def icon_path(name):
    """Full path of ``resources/icons/<name>`` (found from this module, not from Init files)."""
    return os.path.join(ICONS, name)


def setup_gui():
    """What the workbench sets up once in the GUI: translations (as FreeCAD's own Python
    workbenches: ``addLanguagePath`` + ``updateLocale``), the icon path (the preferences page
    finds ``preferences-subdivision.svg`` there), the preferences page, the progress dialog."""
    import FreeCADGui
    global _set_up
    if _set_up:
        return
    _set_up = True
    FreeCADGui.addLanguagePath(TRANSLATIONS)
    FreeCADGui.updateLocale()
    FreeCADGui.addIconPath(ICONS)
    from . import preferences_page, progress_dialog
    preferences_page.register()
    progress_dialog.install()


_set_up = False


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

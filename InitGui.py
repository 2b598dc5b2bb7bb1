# SubdivWorkbench: GUI start-up. FreeCAD runs this file with exec() and separate globals and
# locals: __file__ is undefined and names defined up here are not visible inside the class, so
# everything the class needs is imported in its methods (resources are found through the
# SubdivWorkbench.gui module).


class SubdivWorkbenchGui(Workbench):  # noqa: F821 - Workbench is given by FreeCAD
    MenuText = "Subdivision"         # QT_TRANSLATE_NOOP("Workbench", "Subdivision")
    ToolTip = "Subdivision surfaces as parametric features"

    def __init__(self):
        import FreeCAD
        from SubdivWorkbench.gui import icon_path
        tr = FreeCAD.Qt.translate
        self.__class__.MenuText = tr("Workbench", "Subdivision")
        self.__class__.ToolTip = tr("Workbench", "Subdivision surfaces (Catmull-Clark, "
                                                 "Doo-Sabin, NURSS, Loop) as parametric features")
        self.__class__.Icon = icon_path("Workbench.svg")

    def Initialize(self):
        import FreeCAD
        from SubdivWorkbench.gui import collect_commands, setup_gui
        setup_gui()            # (translations, preferences page: at start-up) progress dialog
        tr = FreeCAD.Qt.translate
        # The menu, one list per group ("Separator" draws a line); a command module's commands
        # not named here go to a last group "More". Add a command: one name in its group's list.
        # Each group is a toolbar; the groups in `submenus` are sub-menus, the others menu sections.
        groups = [
            (tr("Workbench", "Create"), ["Subdiv_SurfaceFromSelection",
                                         "Subdiv_CurveFromSelection"]),
            (tr("Workbench", "Cage primitives"), ["Subdiv_CageCube", "Subdiv_CageCylinder",
                                                  "Subdiv_CageTorus", "Subdiv_CagePlane"]),
            (tr("Workbench", "Cage files"), ["Subdiv_ImportCage", "Subdiv_ExportCage"]),
            (tr("Workbench", "Edit"), ["Subdiv_EditEdges", "Subdiv_DetachSource", "Separator",
                                       "Subdiv_LevelUp", "Subdiv_LevelDown", "Separator",
                                       "Subdiv_ToggleCage"]),
            (tr("Workbench", "Convert"), ["Subdiv_ToMesh", "Subdiv_ToShape",
                                          "Subdiv_MeshByDeviation"]),
            (tr("Workbench", "Export"), ["Subdiv_Export", "Subdiv_ExportShape"]),
            (tr("Workbench", "Analysis"), ["Subdiv_AnalyseScheme"]),
        ]
        modules = collect_commands()
        registered = [name for _module, names in modules for name in names]
        listed = {name for _title, names in groups for name in names}
        extra = [name for name in registered if name not in listed]
        if extra:
            groups.append((tr("Workbench", "More"), extra))
        submenus = {tr("Workbench", "Cage primitives"), tr("Workbench", "Cage files"),
                    tr("Workbench", "Export")}
        menu = tr("Workbench", "&Subdivision")
        for k, (title, names) in enumerate(groups):
            names = [n for n in names if n == "Separator" or n in registered]
            if not names:
                continue
            self.appendToolbar(tr("Workbench", "Subdivision") + " " + title.lower(),
                               [n for n in names if n != "Separator"])
            if title in submenus:
                self.appendMenu([menu, title], names)       # a sub-menu
            else:
                if k:
                    self.appendMenu(menu, ["Separator"])
                self.appendMenu(menu, names)
        FreeCAD.Console.PrintLog(f"SubdivWorkbench: {len(registered)} commands "
                                 f"from {[m for m, _ in modules]}\n")

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def ContextMenu(self, recipient):
        if recipient == "Tree":
            import FreeCADGui
            from SubdivWorkbench.app.surface import is_subdiv_surface
            if any(is_subdiv_surface(o) for o in FreeCADGui.Selection.getSelection()):
                self.appendContextMenu("", ["Subdiv_LevelUp", "Subdiv_LevelDown",
                                            "Subdiv_ToggleCage"])

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(SubdivWorkbenchGui())  # noqa: F821 - Gui is given by FreeCAD

# translations and Edit > Preferences > Subdivision from start-up, before the workbench is picked
from SubdivWorkbench.gui import setup_start  # noqa: E402

setup_start()

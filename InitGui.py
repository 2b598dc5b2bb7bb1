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
        from SubdivWorkbench.gui import collect_commands
        tr = FreeCAD.Qt.translate
        groups = collect_commands()
        for module, names in groups:
            title = tr("Workbench", "Subdivision") if module == "commands" else \
                tr("Workbench", "Subdivision "
                   + module.replace("_commands", "").replace("_", " "))
            self.appendToolbar(title, names)
            self.appendMenu(tr("Workbench", "&Subdivision"), names)
        FreeCAD.Console.PrintLog(f"SubdivWorkbench: {sum(len(n) for _, n in groups)} commands "
                                 f"from {[m for m, _ in groups]}\n")

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(SubdivWorkbenchGui())  # noqa: F821 - Gui is given by FreeCAD

"""SubdivWorkbench: subdivision surfaces as parametric CAD features in FreeCAD.

``SubdivWorkbench.core`` works without FreeCAD. The macro API below imports FreeCAD lazily.
"""

__version__ = "0.1.0"

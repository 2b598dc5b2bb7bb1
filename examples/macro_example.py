"""A runnable macro: subdivision surfaces from a Part::Box and from a cage primitive.

    freecadcmd examples/macro_example.py            (or Macro > Macros... in FreeCAD)
    /usr/bin/python3 examples/macro_example.py      (SubdivWorkbench.headless sets FreeCAD up)

Saves ``macro_example.FCStd`` and ``macro_example.stl`` in the current folder.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if "FreeCAD" not in sys.modules:                    # plain /usr/bin/python3: FreeCAD's paths
    from SubdivWorkbench.headless import start_freecad
    start_freecad()

import FreeCAD  # noqa: E402

import SubdivWorkbench as sw  # noqa: E402

doc = FreeCAD.newDocument("MacroExample")

# 1. a surface that follows a Part::Box
box = doc.addObject("Part::Box", "Box")
box.Length, box.Width, box.Height = 20, 10, 10
surf = sw.make_subdiv_surface(source=box, scheme="catmull-clark", levels=3, doc=doc)
print(surf.Status)

# 2. a crease: the three cage edges at vertex 0 infinitely sharp, a semi-sharp edge elsewhere
edges = [tuple(e) for e in sw.cage_edges(surf).tolist()]
corner = [e for e in edges if 0 in e]
others = [e for e in edges if 0 not in e]
sw.set_sharpness(surf, corner, float("inf"))
sw.set_sharpness(surf, others[:1], 2.0)
# knot spacings (read by the NURSS schemes): 0 is a crease
sw.set_knot_spacing(surf, others[-1:], 0.5)

# 3. the Box changes, the surface follows
box.Height = 15
doc.recompute()
print("after the Box grew:", surf.Mesh.BoundBox)

# 4. a torus cage with chosen counts, moved by editing its cage points (stencils reused)
torus = sw.make_cage_primitive("torus", doc=doc, levels=2, sides=8, rings=4)
points = [tuple(p) for p in torus.CagePoints]
points[0] = (points[0][0] * 1.5, points[0][1], points[0][2] + 3)
sw.set_cage_points(torus, points)
print(torus.Status)

doc.saveAs(os.path.abspath("macro_example.FCStd"))
sw.export_mesh(surf, os.path.abspath("macro_example.stl"))
print("valid:", surf.isValid(), torus.isValid())

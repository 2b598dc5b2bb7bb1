"""Demo step of the CAD bridge: every example cage -> B-rep -> STEP file (needs FreeCAD).

``run(outdir)`` converts examples/*.obj (Catmull-Clark; triangle-only cages are skipped), writes
``<name>.step`` and returns one row of figures per cage.
"""

import glob
import os
import time

from ..core import io
from . import brep

EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__)))), "examples")
SKIP = ("tri_blob",)          # a Loop cage: Loop patches are not B-splines here


def run(outdir, names=None, depth=3, schemes=("catmull-clark", "doo-sabin")):
    os.makedirs(outdir, exist_ok=True)
    rows = []
    for path in sorted(glob.glob(os.path.join(EXAMPLES, "*.obj"))):
        name = os.path.splitext(os.path.basename(path))[0]
        if name in SKIP or (names and name not in names):
            continue
        cage = io.read(path)
        for scheme in schemes:
            rows.append(_one(cage, name, scheme, outdir, depth))
    return rows


def _one(cage, name, scheme, outdir, depth):
    import Part
    t0 = time.perf_counter()
    shape, info = brep.build_shape(cage, scheme=scheme, depth=depth)
    took = time.perf_counter() - t0
    tag = "" if scheme == "catmull-clark" else "_" + scheme.replace("-", "_")
    out = os.path.join(outdir, f"{name}{tag}.step")
    brep.export(shape, out)
    back = Part.read(out)
    row = dict(name=name, scheme=scheme, cage_faces=cage.n_faces, brep_faces=len(shape.Faces),
               type=shape.ShapeType, valid=shape.isValid(), seconds=round(took, 3),
               max_normal_deviation_deg=round(info["max_angle"], 4),
               volume=getattr(shape, "Volume", 0.0), step_faces=len(back.Faces), step=out)
    print(f"  {name:12s} {scheme:14s} {cage.n_faces:4d} cage faces -> {len(shape.Faces):4d} "
          f"B-spline faces, {shape.ShapeType}, {took:.2f} s, normal deviation "
          f"{info['max_angle']:.3f} deg -> {out}")
    return row

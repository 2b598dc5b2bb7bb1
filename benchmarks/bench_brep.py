"""Benchmark of the CAD bridge: the rook and bracket cages to valid B-rep solids (target <= 10 s).

    /usr/bin/python3 benchmarks/bench_brep.py
"""

import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
from SubdivWorkbench.headless import start_freecad  # noqa: E402

start_freecad()             # FreeCAD and its Mod/* (FreeCAD 1.0's Part.makeCompound needs Mod/Part)


def run(names=("rook", "bracket"), depth=3, schemes=("catmull-clark", "doo-sabin")):
    from SubdivWorkbench.app import brep
    from SubdivWorkbench.core import io
    rows = []
    for name, scheme in [(n, s) for n in names for s in schemes]:
        cage = io.read(os.path.join(ROOT, "examples", f"{name}.obj"))
        t0 = time.perf_counter()
        shape, info = brep.build_shape(cage, scheme=scheme, depth=depth)
        took = time.perf_counter() - t0
        row = dict(name=name, scheme=scheme, cage_faces=cage.n_faces, brep_faces=len(shape.Faces),
                   type=shape.ShapeType, valid=shape.isValid(), seconds=took,
                   patches_s=info["patches_s"], sew_s=info["sew_s"],
                   normal_deviation_deg=info["max_angle"], target_s=10.0)
        rows.append(row)
        print(f"brep {name} ({scheme}): {cage.n_faces} cage faces -> {row['brep_faces']} B-spline faces "
              f"({row['type']}, valid {row['valid']}) in {took:.2f} s (patches "
              f"{info['patches_s']:.2f} s, sewing {info['sew_s']:.2f} s; target 10 s), "
              f"normal deviation at extraordinary corners {info['max_angle']:.3f} deg")
    return rows


if __name__ == "__main__":
    run()

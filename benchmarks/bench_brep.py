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


def run_semi_sharp(sharpness=(2.5, 5.0, 7.9), depth=3):
    """A cube whose top rim is semi-sharp (issue 15: refined locally until the sharpness has
    decayed; the cost follows the creases' length and sharpness)."""
    from SubdivWorkbench.app import brep
    from SubdivWorkbench.core import Cage
    pts = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    rows = []
    for s in sharpness:
        cage = Cage(pts, faces, sharpness={(0, 1): s, (1, 3): s, (3, 2): s, (2, 0): s})
        t0 = time.perf_counter()
        shape, info = brep.build_shape(cage, depth=depth)
        took = time.perf_counter() - t0
        rows.append(dict(name=f"cube, rim sharpness {s}", faces=len(shape.Faces),
                         type=shape.ShapeType, valid=shape.isValid(), seconds=took))
        print(f"brep cube with a semi-sharp rim ({s}): {len(shape.Faces)} B-spline faces "
              f"({shape.ShapeType}, valid {shape.isValid()}) in {took:.2f} s")
    return rows


if __name__ == "__main__":
    run()
    run_semi_sharp()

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


def semi_sharp_rook(sharpness=7.9, rings=4):
    """The rook cage with every horizontal edge of ``rings`` vertex rings at ``sharpness``
    (semi-sharp rims all around, like OpenSubdiv's rook with its 7.9 creases)."""
    import numpy as np
    from SubdivWorkbench.core import Cage, io
    cage = io.read(os.path.join(ROOT, "examples", "rook.obj"))
    P, E = cage.points, cage.edges
    z = np.round(P[:, 2], 6)
    levels = np.unique(z)
    pick = levels[np.linspace(1, len(levels) - 2, rings).astype(int)]
    rim = (z[E[:, 0]] == z[E[:, 1]]) & np.isin(z[E[:, 0]], pick)
    return Cage(P, [tuple(f) for f in cage.faces],
                sharpness={tuple(map(int, e)): sharpness for e in E[rim]})


def run_semi_sharp_rook(depth=3):
    """Issue 15 / 14: the rook with semi-sharp (7.9) rims, refined locally for 8 levels."""
    from SubdivWorkbench.app import brep
    cage = semi_sharp_rook()
    t0 = time.perf_counter()
    shape, info = brep.build_shape(cage, depth=depth)
    took = time.perf_counter() - t0
    print(f"brep rook with semi-sharp rims (7.9, {len(cage.edges)} edges): {len(shape.Faces)} "
          f"B-spline faces ({shape.ShapeType}, valid {shape.isValid()}) in {took:.2f} s (patches "
          f"{info['patches_s']:.2f} s, sewing {info['sew_s']:.2f} s)")
    return dict(name="rook, semi-sharp rims 7.9", faces=len(shape.Faces), seconds=took,
                patches_s=info["patches_s"], sew_s=info["sew_s"])


def run_corners(names=("cube", "cross", "bracket", "rook"), levels=(0, 8)):
    """Issue 15, item 3: the largest corner-cell deviation from the limit surface (relative to
    the size, measured against the core's limit points inside the cell) at smooth extraordinary
    vertices, depth 3, without and with the local grading."""
    from SubdivWorkbench.core import bspline_patches as bp
    from SubdivWorkbench.core import io
    rows = []
    for name in names:
        cage = io.read(os.path.join(ROOT, "examples", f"{name}.obj"))
        out = []
        for m in levels:
            t0 = time.perf_counter()
            ps = bp.extract_patches(cage, depth=3, corner_levels=m)
            took = time.perf_counter() - t0
            cd = bp.corner_deviation(ps, levels=3)
            dev = max(d for d, _, k in cd.values() if k == "smooth")
            ang = max(a for _, a, k in cd.values() if k == "smooth")
            out.append((m, dev, ang, took))
        rows.append((name, out))
        print(f"corner cells {name}: " + "; ".join(
            f"corner_levels {m}: deviation {d:.2e} of the size, normals {a:.3f} deg, patches "
            f"{t:.2f} s" for m, d, a, t in out))
    return rows


if __name__ == "__main__":
    os.system("uptime")
    run()
    run_semi_sharp()
    run_semi_sharp_rook()
    run_corners()

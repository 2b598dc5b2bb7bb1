"""Mesh hand-over routes compared in one run, and a SubdivSurface's execute / point-edit times.

    /usr/bin/python3 benchmarks/bench_handover.py [--levels 7] [--skip-lists]

Builds a torus cage (8 x 4 quads) refined to the limit (7 levels: 1,048,576 triangles), then times
each route from numpy arrays to a ``Mesh.Mesh`` and the feature's recompute in a document.
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from SubdivWorkbench.headless import start_freecad  # noqa: E402

start_freecad()


def best(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--levels", type=int, default=7)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--skip-lists", action="store_true")
    args = ap.parse_args()

    import numpy as np

    import SubdivWorkbench  # noqa: F401  (this checkout, before FreeCAD puts its Mod first)
    import FreeCAD
    from SubdivWorkbench.app import convert, primitives
    from SubdivWorkbench.core import Cage, make_subdivider

    cage = Cage(*primitives.torus(sides=8, rings=4))
    t = time.perf_counter()
    plan = make_subdivider("catmull-clark").plan(cage, args.levels, limit=True)
    t_plan = time.perf_counter() - t
    t_apply, (pos, _) = best(lambda: plan.apply(cage.points), args.repeat)
    t_tri, tri = best(lambda: plan.result.triangles(), args.repeat)
    t_fan, nb = best(lambda: convert.fan_neighbours(plan.result.topology), args.repeat)
    t_sort, nb2 = best(lambda: convert.triangle_neighbours(tri, len(pos)), 1)
    assert (nb == nb2).all(), "fan_neighbours != triangle_neighbours"
    print(f"cage {cage}; {args.levels} levels -> {len(pos):,} points, {len(tri):,} triangles")
    print(f"core plan {t_plan:.3f} s, plan.apply {t_apply:.3f} s, triangles {t_tri:.3f} s")
    print(f"neighbours: fan arithmetic {t_fan:.3f} s, sort {t_sort:.3f} s")

    routes = {"bms (fan neighbours)": lambda: convert.mesh_from_arrays(pos, tri, "bms", nb),
              "bms (sorted neighbours)": lambda: convert.mesh_from_arrays(pos, tri, "bms"),
              "stl": lambda: convert.mesh_from_arrays(pos, tri, "stl")}
    if not args.skip_lists:
        routes["lists"] = lambda: convert.mesh_from_arrays(pos, tri, "lists")
    times = {}
    for name, fn in routes.items():
        times[name], mesh = best(fn, args.repeat if name != "lists" else 1)
        print(f"  {name:26s} {times[name]:.3f} s  points {mesh.CountPoints:,} "
              f"facets {mesh.CountFacets:,}")
    fastest = min(times.values())
    print("ratios to the fastest: " + ", ".join(f"{k} {v / fastest:.1f}x" for k, v in times.items()))

    import SubdivWorkbench as sw
    doc = FreeCAD.newDocument("bench")
    t = time.perf_counter()
    obj = sw.make_subdiv_surface(points=cage.points, faces=cage.faces, levels=args.levels,
                                 doc=doc)
    doc.recompute()
    t_exec = time.perf_counter() - t
    assert obj.isValid(), obj.Status
    print(f"SubdivSurface first execute (plan + hand-over): {t_exec:.3f} s; "
          f"facets {obj.Mesh.CountFacets:,}")
    edits = []
    for k in range(3):
        pts = np.array([tuple(p) for p in obj.CagePoints])
        pts[k] *= 1.1
        t = time.perf_counter()
        obj.CagePoints = [FreeCAD.Vector(*p) for p in pts]
        doc.recompute()
        edits.append(time.perf_counter() - t)
        assert obj.isValid(), obj.Status
    print(f"cage-point edit (plan cached): {min(edits):.3f} s (best of 3: "
          + ", ".join(f"{e:.3f}" for e in edits) + ")")
    # FreeCAD's own read of the same mesh in its binary format, timed in this run
    import tempfile

    import Mesh
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "same.bms")
        obj.Mesh.write(path)
        t_read, _ = best(lambda: Mesh.Mesh(path), 3)
    print(f"FreeCAD's read of the same mesh (.bms): {t_read:.3f} s; edit / read "
          f"{min(edits) / t_read:.2f} (target <= 1.5); first execute {t_exec:.2f} s "
          f"(target <= 1.0)")
    print("Status:", obj.Status)
    FreeCAD.closeDocument(doc.Name)
    t_import, t_first, cpu_first = fresh_first_execute(args.levels)
    print(f"fresh process: import of the workbench {t_import:.3f} s, first execute (kernels "
          f"from the cache, plan, hand-over) {t_first:.3f} s, {cpu_first:.3f} s CPU "
          f"(target <= 1.0); / FreeCAD's read {t_first / t_read:.2f}")


FRESH = """
import sys, time
sys.path.insert(0, %r)
from SubdivWorkbench.headless import start_freecad
start_freecad()
import FreeCAD
t0 = time.perf_counter()
import SubdivWorkbench as sw
from SubdivWorkbench.app import primitives
from SubdivWorkbench.core import Cage
t1 = time.perf_counter()
cage = Cage(*primitives.torus(sides=8, rings=4))
doc = FreeCAD.newDocument("fresh")
t2, c2 = time.perf_counter(), time.process_time()
obj = sw.make_subdiv_surface(points=cage.points, faces=cage.faces, levels=%d, doc=doc)
doc.recompute()
t3, c3 = time.perf_counter(), time.process_time()
assert obj.isValid(), obj.Status
print(t1 - t0, t3 - t2, c3 - c2)
"""


def fresh_first_execute(levels, repeat=2):
    """A SubdivSurface's first recompute in a fresh process after FreeCAD's start (the compiled
    kernels loaded from their cache, the workbench's modules imported): best ``(import,
    first execute, its CPU time)`` seconds of ``repeat`` processes."""
    import subprocess
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    runs = []
    for _ in range(repeat):
        out = subprocess.run([sys.executable, "-c", FRESH % (root, levels)], capture_output=True,
                             text=True, check=True)
        runs.append(tuple(float(x) for x in out.stdout.strip().splitlines()[-1].split()))
    return tuple(min(r[k] for r in runs) for k in range(3))


def run():
    """Entry point for benchmarks/run.py."""
    main()


if __name__ == "__main__":
    main()

"""Cage operations on a 1,000-face cage (issue 10: each <= 0.2 s, the recompute not counted).

    /usr/bin/python3 benchmarks/bench_cage_ops.py [--repeat 5]

The cage is a 25 x 40 quad torus with a few creases, corners and knot intervals (so the value
transfer is timed too). Each operation of :mod:`SubdivWorkbench.core.cage_ops` is timed on it,
best of ``repeat``, and printed as a fraction of the target. Then the same edits through the
macro API on a SubdivSurface at level 1 (``SubdivWorkbench.extrude_faces`` ...: the core
operation, storing the cage, the undo step and the recompute), with the recompute alone beside
them (a recompute after a topology change also rebuilds the stencils, so the difference is an
upper bound of the edit's own cost).
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

TARGET = 0.2


def torus_cage(nu=25, nv=40):
    import numpy as np

    from SubdivWorkbench.core import Cage
    u = np.arange(nu) * 2 * np.pi / nu
    v = np.arange(nv) * 2 * np.pi / nv
    U, V = np.meshgrid(u, v, indexing="ij")
    pts = np.stack([(3 + np.cos(V)) * np.cos(U), (3 + np.cos(V)) * np.sin(U), np.sin(V)],
                   -1).reshape(-1, 3)

    def idx(i, j):
        return (i % nu) * nv + (j % nv)

    faces = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1))
             for i in range(nu) for j in range(nv)]
    sharp = {(idx(0, j), idx(0, j + 1)): 2.0 for j in range(nv)}
    knots = {(idx(i, 5), idx(i + 1, 5)): 0.5 for i in range(nu)}
    corners = {idx(3, 3): 1.0}
    return Cage(pts, faces, sharpness=sharp, knots=knots, corner_sharpness=corners), idx


def run(repeat=5):
    """Print and return {operation: best seconds} on the 1,000-face torus."""
    from SubdivWorkbench.core import cage_ops as ops
    cage, idx = torus_cage()
    block = [i * 40 + j for i in range(5, 12) for j in range(10, 17)]       # a 7 x 7 region
    cases = {
        "extrude_faces (49-face region)": lambda: ops.extrude_faces(cage, block, 0.2),
        "inset_faces (49-face region)": lambda: ops.inset_faces(cage, block, 0.05),
        "loop_cut (25-quad ring)": lambda: ops.loop_cut(cage, (idx(0, 0), idx(0, 1))),
        "loop_cut (40-quad ring)": lambda: ops.loop_cut(cage, (idx(0, 0), idx(1, 0))),
        "split_edge": lambda: ops.split_edge(cage, (idx(0, 0), idx(0, 1))),
        "delete_faces (49)": lambda: ops.delete_faces(cage, block),
        "merge_vertices": lambda: ops.merge_vertices(cage, idx(4, 4), idx(4, 5)),
        "move_points (100)": lambda: ops.move_points(cage, list(range(100)), delta=(0, 0, 1)),
    }
    print(f"cage: {cage.n_faces} faces, {cage.n_vertices} points; best of {repeat}; "
          f"target <= {TARGET} s each")
    out = {}
    for name, fn in cases.items():
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t0)
        out[name] = best
        print(f"  {name:34} {best * 1e3:8.2f} ms  ({best / TARGET:.3f} of target)")
    worst = max(out.values())
    print(f"slowest: {worst * 1e3:.2f} ms = {worst / TARGET:.3f} of the 0.2 s target")
    out.update(document(cage, idx, block))
    return out


def document(cage, idx, block, levels=1):
    """The macro API on a real document: each edit then undone (best of 3), and a recompute."""
    sys.path.insert(0, os.path.join(ROOT, "tests", "app"))
    from subdiv_fc_setup import start
    FreeCAD = start()
    import SubdivWorkbench as sw
    doc = FreeCAD.newDocument("BenchCageOps")
    doc.UndoMode = 1
    surf = sw.make_subdiv_surface(points=cage.points, faces=cage.faces, levels=levels, doc=doc)
    sw.set_sharpness(surf, list(cage.sharpness), 2.0)
    edits = {
        "extrude_faces": lambda: sw.extrude_faces(surf, block, 0.2),
        "inset_faces": lambda: sw.inset_faces(surf, block, 0.05),
        "loop_cut": lambda: sw.loop_cut(surf, (idx(0, 0), idx(1, 0))),
        "split_edge": lambda: sw.split_edge(surf, (idx(0, 0), idx(0, 1))),
        "delete_faces": lambda: sw.delete_faces(surf, block),
        "merge_vertices": lambda: sw.merge_vertices(surf, idx(4, 4), idx(4, 5)),
        "move_cage_points": lambda: sw.move_cage_points(surf, list(range(100)), delta=(0, 0, 1)),
    }

    def recompute():
        surf.touch()
        doc.recompute()
    out = {}
    t_rec = min(_time(recompute) for _ in range(3))
    print(f"macro API on a document (level {levels}: {surf.Mesh.CountPoints} points); "
          f"a recompute alone: {t_rec * 1e3:.1f} ms")
    for name, fn in edits.items():
        best = float("inf")
        for _ in range(3):
            best = min(best, _time(fn))
            doc.undo()
            doc.recompute()
        out[f"document {name}"] = best
        print(f"  sw.{name:22} {best * 1e3:8.1f} ms  (minus one recompute: "
              f"{(best - t_rec) / TARGET:.3f} of target)")
    FreeCAD.closeDocument(doc.Name)
    return out


def _time(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    run(args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Live-drag updates per second on the rook cage (examples/rook.obj), as the cage editor makes them.

    /usr/bin/python3 benchmarks/bench_drag.py [--levels 3 5] [--updates 20]

One update = the moved cage points -> surface points through the cached plan
(:class:`SubdivWorkbench.app.live.LivePreview`) + the hand-over to the view: the editor's route
(coordinates into the Coin preview node) and, for comparison, a ``Mesh.Mesh`` built the way a
recompute hands it over; a point-edit recompute (``set_cage_points``) is timed in the same run as
the reference. Target (issue 10): >= 15 updates/s at level 3; level 5 with the preview cap off is
reported.
"""

import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "app"))
from subdiv_fc_setup import start  # noqa: E402  (FreeCAD with this checkout's workbench)
TARGET = 15.0


def rate(fn, updates):
    t = time.perf_counter()
    for k in range(updates):
        fn(k)
    return updates / (time.perf_counter() - t)


def measure(levels, updates):
    FreeCAD = start()
    import numpy as np
    from pivy import coin

    from SubdivWorkbench.app import api, live
    from SubdivWorkbench.core import Cage
    cage = Cage.from_file(os.path.join(ROOT, "examples", "rook.obj"))
    doc = FreeCAD.newDocument("BenchDrag")
    faces = [cage.face_indices[a:b] for a, b in zip(cage.face_offsets[:-1], cage.face_offsets[1:])]
    surf = api.make_subdiv_surface(points=cage.points, faces=faces, levels=levels, doc=doc)
    assert surf.isValid(), surf.Status
    base = np.array([tuple(p) for p in surf.CagePoints])
    moved = [0, 1, 2, 40]
    t = time.perf_counter()
    preview = live.LivePreview(surf, cap=None)
    t_start = time.perf_counter() - t
    coords = coin.SoCoordinate3()

    def points_at(k):
        p = base.copy()
        p[moved] += 0.01 * (k + 1)
        return p

    def coin_update(k):
        pos = preview.positions(points_at(k))
        coords.point.setValues(0, len(pos), pos)

    def mesh_update(k):
        preview.mesh(points_at(k))

    def positions_only(k):
        preview.positions(points_at(k))

    def recompute(k):                  # what an edit without the live path costs
        api.set_cage_points(surf, points_at(k))

    out = {"levels": levels, "points": int(preview.plan.n_out),
           "triangles": int(len(preview.triangles)), "drag start s": round(t_start, 3),
           "positions/s": rate(positions_only, updates),
           "positions + Coin/s": rate(coin_update, updates),
           "positions + Mesh.Mesh/s": rate(mesh_update, max(updates // 2, 3)),
           "recompute/s": rate(recompute, 3)}
    FreeCAD.closeDocument(doc.Name)
    return out


def run(levels=(3, 5), updates=20):
    rows = [measure(lv, updates) for lv in levels]
    for r in rows:
        flag = "" if r["levels"] != 3 else (
            "  (target >= 15/s: " + ("met" if min(r["positions + Coin/s"],
                                                  r["positions + Mesh.Mesh/s"]) >= TARGET
                                     else "NOT met") + ")")
        print(f"rook level {r['levels']} (cap off): {r['points']:,} points, "
              f"{r['triangles']:,} triangles; drag start {r['drag start s']} s; updates/s: "
              f"positions {r['positions/s']:.1f}, + Coin coordinates "
              f"{r['positions + Coin/s']:.1f}, + Mesh.Mesh {r['positions + Mesh.Mesh/s']:.1f}"
              f"; a point-edit recompute {r['recompute/s']:.1f}/s{flag}")
    return rows


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--levels", type=int, nargs="+", default=[3, 5])
    ap.add_argument("--updates", type=int, default=20)
    args = ap.parse_args()
    run(args.levels, args.updates)

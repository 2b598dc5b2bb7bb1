"""Live-drag updates per second on the rook cage (examples/rook.obj), as the cage editor makes them.

    /usr/bin/python3 benchmarks/bench_drag.py [--levels 3 5] [--updates 20]

One update = the moved cage points -> surface points through the cached plan
(:class:`SubdivWorkbench.app.live.LivePreview`) + the hand-over to the view. The editor's route is
:class:`SubdivWorkbench.app.live.DragMesh` (the preview is linear in the moved points: only the
surface points the drag moves are written into one ``Mesh.Mesh``, which is assigned to the
surface's ``Mesh`` as the editor does), for one dragged vertex and for four; for comparison a whole
``Mesh.Mesh`` per update (the file hand-over a recompute makes), the points into a Coin
coordinate node, and a point-edit recompute (``set_cage_points``), all in the same run. Target
(issue 10): >= 15 updates/s at level 3 on the editor's route; level 5 with the preview cap off is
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

    def editor(ids):
        t0 = time.perf_counter()
        drag = live.DragMesh(preview, base, ids, surf.Placement)
        surf.Mesh = drag.mesh((0.0, 0.0, 0.0))            # the first update: the whole mesh
        first = time.perf_counter() - t0

        def update(k):
            surf.Mesh = drag.mesh((0.01 * (k + 1), 0.0, 0.0))
        return first, rate(update, updates), drag

    first1, editor1, drag1 = editor([40])
    first4, editor4, drag4 = editor(moved)
    out = {"levels": levels, "points": int(preview.plan.n_out),
           "editor 1 vertex/s": editor1, "editor 4 vertices/s": editor4,
           "rows 1": len(drag1.rows), "rows 4": len(drag4.rows), "partial": drag4.partial,
           "editor first update s": round(max(first1, first4), 3),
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
            "  (target >= 15/s on the editor's route: " + (
                "met" if r["editor 4 vertices/s"] >= TARGET else "NOT met") + ")")
        print(f"rook level {r['levels']} (cap off): {r['points']:,} points, "
              f"{r['triangles']:,} triangles; drag start {r['drag start s']} s, first update "
              f"{r['editor first update s']} s; updates/s on the editor's route (only the moved "
              f"surface points written): 1 vertex {r['editor 1 vertex/s']:.1f} "
              f"({r['rows 1']:,} points), 4 vertices {r['editor 4 vertices/s']:.1f} "
              f"({r['rows 4']:,} points{'' if r['partial'] else ', whole mesh'}){flag}")
        print(f"    same run: positions only {r['positions/s']:.1f}, + whole Mesh.Mesh "
              f"{r['positions + Mesh.Mesh/s']:.1f}, + Coin coordinates "
              f"{r['positions + Coin/s']:.1f}; a point-edit recompute {r['recompute/s']:.1f}/s")
    return rows


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--levels", type=int, nargs="+", default=[3, 5])
    ap.add_argument("--updates", type=int, default=20)
    args = ap.parse_args()
    run(args.levels, args.updates)

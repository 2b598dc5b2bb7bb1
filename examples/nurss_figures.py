"""Thesis figure 3.29: a cube cage whose edges carry four knot-interval labels a, b, c, d.

The thesis' picture is lost; its six cases are not. The grouping of the cube's 12 edges (our
choice, unit cube, vertex ``4x + 2y + z``):

- ``a``: the 4 edges of the top face (z = 1),
- ``b``: the 4 edges of the bottom face (z = 0),
- ``c``: the 2 vertical edges at x = 0,
- ``d``: the 2 vertical edges at x = 1.

Each case is drawn three ways: cubic NURSS (one interval per edge; refined intervals by its
only rule, halves and ``(prev + next)/4``) and quadratic NURSS with the same interval at both ends
of each edge, knot update ``halve`` (eq. 3.15) and ``average`` (eq. 3.16).

    /usr/bin/python3 examples/nurss_figures.py [outdir]

or ``run(outdir)`` from Python (``examples/demo.py`` does): one PNG per case, and a list of
records saying which scheme and knot-update option each panel used.
"""

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from SubdivWorkbench.core import Cage, make_subdivider  # noqa: E402

CUBE_POINTS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
GROUPS = {
    "a": [(1, 3), (3, 7), (7, 5), (5, 1)],      # top face ring
    "b": [(0, 2), (2, 6), (6, 4), (4, 0)],      # bottom face ring
    "c": [(0, 1), (2, 3)],                      # verticals at x = 0
    "d": [(4, 5), (6, 7)],                      # verticals at x = 1
}
CASES = [
    ("a=b=0.2, c=d=1", dict(a=0.2, b=0.2, c=1.0, d=1.0)),
    ("a=b=0, c=d=1", dict(a=0.0, b=0.0, c=1.0, d=1.0)),
    ("a=b=20, c=d=1", dict(a=20.0, b=20.0, c=1.0, d=1.0)),
    ("a=d=0, b=c=1", dict(a=0.0, b=1.0, c=1.0, d=0.0)),
    ("a=b=c=0, d=1", dict(a=0.0, b=0.0, c=0.0, d=1.0)),
    ("a=b=c=0.2, d=1", dict(a=0.2, b=0.2, c=0.2, d=1.0)),
]
PANELS = [("nurss-cubic", None), ("nurss-quadratic", "halve"), ("nurss-quadratic", "average")]


def cube_cage(values, directed=False):
    """The cube with the intervals of ``values`` (``{'a': .., 'b': .., 'c': .., 'd': ..}``);
    ``directed`` sets both ends of every edge (quadratic NURSS)."""
    knots = {}
    for label, edges in GROUPS.items():
        for i, j in edges:
            knots[(i, j)] = values[label]
            if directed:
                knots[(j, i)] = values[label]
    return Cage(CUBE_POINTS, CUBE_FACES, knots=knots)


def surfaces(level=4):
    """``[(label, [(scheme, knot_update, refined Cage), ...]), ...]`` for the six cases."""
    out = []
    for label, values in CASES:
        panels = []
        for scheme, update in PANELS:
            opts = {} if update is None else {"knot_update": update}
            cage = cube_cage(values, directed=scheme == "nurss-quadratic")
            panels.append((scheme, update, make_subdivider(scheme, **opts).refine(cage, level)))
        out.append((label, panels))
    return out


def _draw(ax, cage, refined, title):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    tri = refined.triangles()
    P = refined.points[tri]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    n = n / np.where(ln > 0, ln, 1.0)
    light = np.array([-0.45, -0.75, 0.6])
    lam = np.clip(n @ (light / np.linalg.norm(light)), 0.0, 1.0)
    shade = 0.18 + 0.82 * lam ** 1.3
    colors = np.stack([0.25 + 0.7 * shade, 0.32 + 0.6 * shade, 0.45 + 0.5 * shade,
                       np.ones_like(shade)], axis=1).clip(0, 1)
    ax.add_collection3d(Poly3DCollection(P, facecolors=colors, edgecolors=colors, linewidths=0.2))
    segs = cage.points[cage.edges]
    ax.add_collection3d(Line3DCollection(segs, colors="k", linewidths=0.6, linestyles="dotted"))
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_zlim(0.0, 1.0)
    ax.set_box_aspect((1, 1, 1), zoom=0.95)
    ax.view_init(elev=24, azim=-62)
    ax.set_axis_off()
    ax.set_title(title, fontsize=8)


def run(outdir, level=4):
    """Write one PNG per case into ``outdir``; return a record per figure:
    ``{"case", "file", "finite", "panels": [{"scheme", "knot_update"}, ...]}``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(outdir, exist_ok=True)
    records = []
    for k, (label, panels) in enumerate(surfaces(level)):
        fig = plt.figure(figsize=(12.0, 4.6), dpi=100)
        finite = True
        for i, (scheme, update, refined) in enumerate(panels):
            ax = fig.add_subplot(1, len(panels), i + 1, projection="3d")
            finite &= bool(np.isfinite(refined.points).all())
            title = scheme if update is None else f"{scheme}\nknot_update={update}"
            _draw(ax, cube_cage(dict(CASES[k][1])), refined, title)
        fig.suptitle(f"thesis fig. 3.29: {label}   (a: top ring, b: bottom ring, "
                     f"c: verticals x=0, d: verticals x=1)", fontsize=9)
        name = "fig3_29_" + label.replace(", ", "_").replace("=", "").replace(".", "p") + ".png"
        path = os.path.join(outdir, name)
        fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.88, wspace=0.0)
        fig.savefig(path)
        plt.close(fig)
        records.append({"case": label, "file": path, "finite": finite,
                        "panels": [{"scheme": s, "knot_update": u} for s, u, _ in panels]})
    return records


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "out", "nurss")
    for rec in run(out):
        used = ", ".join(p["scheme"] + (f" ({p['knot_update']})" if p["knot_update"] else "")
                         for p in rec["panels"])
        print(f"{rec['case']:18s} -> {rec['file']}  [{used}]  finite={rec['finite']}")

"""Generate the example cages in this folder (OBJ with OpenSubdiv-style tags).

    /usr/bin/python3 examples/make_examples.py            # rewrite examples/*.obj
    /usr/bin/python3 examples/make_examples.py --check    # exit 1 if a committed file differs

Each ``make_<name>()`` returns ``(description, Cage)``; every cage is a valid, consistently
oriented (counter-clockwise seen from outside) 2-manifold, checked by :class:`Cage` itself.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from SubdivWorkbench.core import Cage, io  # noqa: E402


# ---- mesh building blocks -------------------------------------------------------------------
def boundary_halfedges(faces):
    """Directed edges (a, b) of ``faces`` whose reverse no face has, in face order."""
    directed = {(f[k], f[(k + 1) % len(f)]) for f in faces for k in range(len(f))}
    return [(f[k], f[(k + 1) % len(f)]) for f in faces for k in range(len(f))
            if (f[(k + 1) % len(f)], f[k]) not in directed]


def prism(points2d, faces2d, levels):
    """A closed solid from a planar mesh (ccw seen from +z): top at ``levels[-1]``, bottom at
    ``levels[0]``, the walls along every boundary loop (outer and holes) with a ring of vertices
    at each level between. Returns ``(points, faces, top_faces)``."""
    points2d = np.asarray(points2d, dtype=float)
    n = len(points2d)
    bd = boundary_halfedges(faces2d)
    on_bd = sorted({a for a, _ in bd})
    pts = [np.c_[points2d, np.full(n, levels[0])], np.c_[points2d, np.full(n, levels[-1])]]
    column = {v: [v, *([None] * (len(levels) - 2)), n + v] for v in range(n)}
    nxt = 2 * n
    for k, z in enumerate(levels[1:-1], 1):
        pts.append(np.c_[points2d[on_bd], np.full(len(on_bd), z)])
        for v in on_bd:
            column[v][k] = nxt
            nxt += 1
    points = np.concatenate(pts)
    bottom = [tuple(reversed(f)) for f in faces2d]
    top = [tuple(n + v for v in f) for f in faces2d]
    walls = []
    for a, b in bd:                     # the top face traverses a -> b: walls traverse b -> a
        for k in range(len(levels) - 1):
            walls.append((column[a][k], column[b][k], column[b][k + 1], column[a][k + 1]))
    faces = bottom + top + walls
    return points, faces, list(range(len(bottom), len(bottom) + len(top)))


def extrude(points, faces, region, offset, layers=1):
    """Lift the faces ``region`` (ids) by ``offset`` and join them to the rest with side quads
    (``layers`` rings of them). Returns ``(points, faces)``."""
    region = set(region)
    inside = [faces[f] for f in region]
    verts = sorted({v for f in inside for v in f})
    bd = boundary_halfedges(inside)
    points = [np.asarray(points, dtype=float)]
    nxt = len(points[0])
    level = {v: [v] for v in verts}
    for k in range(1, layers + 1):
        moved = [v for v in verts if k == layers or v in {a for a, _ in bd}]
        points.append(points[0][moved] + np.asarray(offset, dtype=float) * k / layers)
        for v in moved:
            level[v].append(nxt)
            nxt += 1
    out = [f if i not in region else tuple(level[v][-1] for v in f) for i, f in enumerate(faces)]
    for a, b in bd:                     # region face traverses a -> b; the outside face b -> a
        for k in range(layers):
            out.append((level[a][k], level[b][k], level[b][k + 1], level[a][k + 1]))
    return np.concatenate(points), out


def merge_faces(faces, i, j):
    """Faces ``i`` and ``j`` (sharing one edge) as one polygon, in place of ``i``; ``j`` removed."""
    fi, fj = list(faces[i]), list(faces[j])
    shared = [(fi[k], fi[(k + 1) % len(fi)]) for k in range(len(fi))
              if (fi[(k + 1) % len(fi)], fi[k]) in
              {(fj[m], fj[(m + 1) % len(fj)]) for m in range(len(fj))}]
    assert len(shared) == 1, (faces[i], faces[j])
    a, b = shared[0]
    ri = fi[fi.index(b):] + fi[:fi.index(b)]          # b ... a
    rj = fj[fj.index(a):] + fj[:fj.index(a)]          # a ... b
    out = list(faces)
    out[i] = tuple(ri + rj[1:-1])
    del out[j]
    return out


def split_face(faces, i, v):
    """Quad ``i`` split into two triangles along the diagonal through its corner ``v``."""
    f = list(faces[i])
    k = f.index(v)
    f = f[k:] + f[:k]
    out = list(faces)
    out[i] = (f[0], f[1], f[2])
    out.append((f[0], f[2], f[3]))
    return out


def grid2d(nx, ny, size=1.0):
    """Vertices and ccw quads of an nx x ny grid of cells; vertex (i, j) has id j*(nx+1)+i."""
    xs, ys = np.meshgrid(np.arange(nx + 1) * size, np.arange(ny + 1) * size)
    pts = np.c_[xs.ravel(), ys.ravel()]
    vid = lambda i, j: j * (nx + 1) + i  # noqa: E731
    cells = {(i, j): (vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
             for j in range(ny) for i in range(nx)}
    return pts, cells, vid


def compact(points, faces):
    """Drop unused points and renumber (faces keep their order)."""
    used = sorted({v for f in faces for v in f})
    new = {v: k for k, v in enumerate(used)}
    return np.asarray(points)[used], [tuple(new[v] for v in f) for f in faces]


def revolve_ring(r, z, n, phase=0.0):
    t = 2 * np.pi * np.arange(n) / n + phase
    return np.c_[r * np.cos(t), r * np.sin(t), np.full(n, z)]


def cap(ring, points, radii, z, style, face_up):
    """Close a ring (vertex ids, ccw seen from +z, count a power of two times 4) with rings of
    half as many vertices at ``radii``, ending in one quad. ``style``: "pentagon" (one pentagon
    per inner edge) or "split" (a quad and a triangle). ``face_up``: the cap is seen from +z."""
    faces = []
    outer = list(ring)
    pts = list(points)
    for r in radii:
        m = len(outer) // 2
        inner = list(range(len(pts), len(pts) + m))
        pts.extend(revolve_ring(r, z, m))
        for i in range(m):
            o0, o1, o2 = outer[2 * i], outer[2 * i + 1], outer[(2 * i + 2) % len(outer)]
            p, q = inner[i], inner[(i + 1) % m]
            if style == "pentagon":
                faces.append((o0, o1, o2, q, p))      # seen from +z: outer ccw, inner back
            elif i % 2 == 0:
                faces += [(o0, o1, q, p), (o1, o2, q)]
            else:
                faces += [(o0, o1, p), (o1, o2, q, p)]
        outer = inner
    assert len(outer) == 4
    faces.append(tuple(outer))
    # the faces above are counter-clockwise seen from +z
    if not face_up:
        faces = [tuple(reversed(f)) for f in faces]
    return np.asarray(pts), faces


# ---- the examples ---------------------------------------------------------------------------
CUBE_POINTS = [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
               (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]
CUBE_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def make_cube():
    return "cube: 8 vertices, 6 quads (thesis ch. 5 reference)", Cage(CUBE_POINTS, CUBE_FACES)


def make_crease_cube():
    sharp = {(4, 5): 10.0, (5, 6): 10.0, (6, 7): 10.0, (7, 4): 10.0,   # top rim: infinitely sharp
             (1, 5): 1.5}                                               # one semi-sharp upright
    return ("cube with creases: sharp top rim (s=10), a semi-sharp vertical edge (s=1.5), "
            "a sharp corner at vertex 0",
            Cage(CUBE_POINTS, CUBE_FACES, sharpness=sharp, corner_sharpness={0: 10.0}))


def make_torus(major=2.0, minor=0.75, nu=4, nv=4):
    u = 2 * np.pi * (np.arange(nu) + 0.5) / nu
    v = 2 * np.pi * np.arange(nv) / nv
    uu, vv = np.meshgrid(u, v, indexing="ij")
    pts = np.stack([(major + minor * np.cos(vv)) * np.cos(uu),
                    (major + minor * np.cos(vv)) * np.sin(uu), minor * np.sin(vv)], -1)
    vid = lambda i, j: (i % nu) * nv + (j % nv)  # noqa: E731
    faces = [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
             for i in range(nu) for j in range(nv)]
    return ("torus: the 16-vertex ring of the thesis (4 x 4 quads, genus 1)",
            Cage(pts.reshape(-1, 3), faces))


def make_cross():
    p2 = [(0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5), (1.5, -0.5), (1.5, 0.5),
          (0.5, 1.5), (-0.5, 1.5), (-1.5, 0.5), (-1.5, -0.5), (-0.5, -1.5), (0.5, -1.5)]
    f2 = [(3, 0, 1, 2), (3, 4, 5, 0), (0, 6, 7, 1), (1, 8, 9, 2), (2, 10, 11, 3)]
    pts, faces, _ = prism(p2, f2, [-0.5, 0.5])
    return "cross: a plus-shaped slab, 24 vertices, 22 quads, closed", Cage(pts, faces)


def make_grid_open(n=4):
    s = np.linspace(-1.0, 1.0, n + 1)
    xs, ys = np.meshgrid(s, s)
    z = 0.25 * (xs ** 2 - 0.5 * ys ** 2)
    pts = np.c_[xs.ravel(), ys.ravel(), z.ravel()]
    vid = lambda i, j: j * (n + 1) + i  # noqa: E731
    faces = [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
             for j in range(n) for i in range(n)]
    return ("open grid: 5 x 5 vertices, 16 quads, one boundary loop, a gentle saddle",
            Cage(pts, faces))


def make_bracket():
    """A mounting plate with two bored bosses (genus 2), n-gons and extraordinary vertices."""
    nx, ny = 16, 8
    pts, cells, vid = grid2d(nx, ny)
    holes = [(4, 4), (12, 4)]
    boss_cells = []
    for cx, cy in holes:
        for i in range(cx - 2, cx + 2):
            for j in range(cy - 2, cy + 2):
                if cx - 1 <= i < cx + 1 and cy - 1 <= j < cy + 1:
                    del cells[(i, j)]                # the bore
                else:
                    boss_cells.append((i, j))
        # round the bore (radius 0.8) and the boss (radius 1.85)
        for ring, radius in ((1, 0.8), (2, 1.85)):
            for i in range(cx - ring, cx + ring + 1):
                for j in range(cy - ring, cy + ring + 1):
                    if max(abs(i - cx), abs(j - cy)) == ring:
                        d = np.array([i - cx, j - cy], dtype=float)
                        pts[vid(i, j)] = (cx, cy) + radius * d / np.linalg.norm(d)
    keys = list(cells)
    faces = [cells[k] for k in keys]
    index = {k: n for n, k in enumerate(keys)}
    boss = {index[k] for k in boss_cells}
    # n-gons: two hexagons (merged quads), triangles around a valence-6 vertex, a pentagon
    edits = []
    for a, b in (((7, 1), (8, 1)), ((7, 6), (8, 6))):
        edits.append(("merge", cells[a], cells[b]))
    edits.append(("split", cells[(7, 3)], vid(8, 4)))
    edits.append(("split", cells[(8, 4)], vid(8, 4)))
    edits.append(("split", cells[(1, 6)], vid(1, 6)))          # one triangle stays, the other
    edits.append(("merge", (vid(1, 6), vid(2, 6), vid(2, 7)), cells[(2, 6)]))   # makes a pentagon
    boss_faces = {faces[i] for i in boss}
    for kind, f, g in edits:
        if kind == "split":
            faces = split_face(faces, faces.index(f), g)
        else:
            faces = merge_faces(faces, faces.index(f), faces.index(g))
    pts2, faces2 = compact(pts, faces)
    remap = {tuple(f): n for n, f in enumerate(faces2)}
    used = sorted({v for f in faces for v in f})
    new = {v: k for k, v in enumerate(used)}
    boss_ids = [remap[tuple(new[v] for v in f)] for f in boss_faces]
    points, faces3, top = prism(pts2 * 10.0, faces2, [0.0, 6.0, 12.0])
    region = [top[i] for i in boss_ids]
    points, faces3 = extrude(points, faces3, region, (0.0, 0.0, 10.0))
    return ("bracket: a mounting plate with two bored bosses (genus 2); triangles, a pentagon, "
            "hexagons; valence 3, 5, 6 vertices", Cage(points, faces3))


def make_rook(n=32):
    """A chess rook: a surface of revolution (32 around) with 8 merlons on top."""
    profile = [(1.00, 0.00), (1.00, 0.12), (0.92, 0.20), (0.92, 0.28), (0.80, 0.36),
               (0.70, 0.42), (0.66, 0.60), (0.62, 0.90), (0.60, 1.20), (0.60, 1.50),
               (0.64, 1.75), (0.72, 1.86), (0.76, 1.92), (0.72, 1.98), (0.74, 2.10),
               (0.74, 2.40), (0.56, 2.40),                        # rim band: merlons
               (0.56, 2.25), (0.56, 2.12), (0.48, 2.06), (0.40, 2.04)]
    rings = len(profile)
    pts = np.concatenate([revolve_ring(r, z, n) for r, z in profile])
    vid = lambda k, j: k * n + (j % n)  # noqa: E731
    faces = [(vid(k, j), vid(k, j + 1), vid(k + 1, j + 1), vid(k + 1, j))
             for k in range(rings - 1) for j in range(n)]
    rim = [15 * n + j for j in range(n) if j % 4 in (0, 1)]   # faces of the rim band, by id
    pts, bottom = cap([vid(0, j) for j in range(n)], pts, [0.70, 0.42, 0.18], 0.0,
                      "pentagon", face_up=False)
    pts, top = cap([vid(rings - 1, j) for j in range(n)], pts, [0.28, 0.17, 0.07],
                   profile[-1][1], "split", face_up=True)
    faces = faces + bottom + top
    pts, faces = extrude(pts, faces, rim, (0.0, 0.0, 0.28))
    return ("rook: a chess rook, surface of revolution (32 around) with 8 merlons; quads, "
            "pentagons and triangles in the caps (the benchmark cage)", Cage(pts * 10.0, faces))


def make_tri_blob():
    """An icosahedron with two faces split at their centroid, radii varied: a triangle cage."""
    g = (1 + 5 ** 0.5) / 2
    v = np.array([(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g),
                  (0, -1, -g), (0, 1, -g), (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)],
                 dtype=float)
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    pts = list(v)
    faces = []
    for k, (a, b, c) in enumerate(f):
        if k in (0, 13):
            m = len(pts)
            centre = (v[a] + v[b] + v[c]) / 3
            pts.append(1.15 * centre / np.linalg.norm(centre))
            faces += [(a, b, m), (b, c, m), (c, a, m)]
        else:
            faces.append((a, b, c))
    pts = np.asarray(pts)
    bump = 1.0 + 0.25 * np.sin(3 * pts[:, 0] + 1.0) * np.cos(2 * pts[:, 1])
    pts = pts * bump[:, None] * np.array([1.3, 1.0, 0.8])
    return ("triangle blob: a bumpy icosahedron with two faces split (valence 3, 5, 6), "
            "for Loop", Cage(np.round(pts, 6), faces))


EXAMPLES = {"cube": make_cube, "torus": make_torus, "cross": make_cross,
            "grid_open": make_grid_open, "bracket": make_bracket, "crease_cube": make_crease_cube,
            "tri_blob": make_tri_blob, "rook": make_rook}


def example_text(name):
    """The OBJ text of example ``name``, as committed."""
    import tempfile
    description, cage = EXAMPLES[name]()
    # 9 decimals: the files do not depend on the last bits of this machine's sin and cos
    cage = cage.with_points(np.round(cage.points, 9) + 0.0)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, name + ".obj")
        io.write(cage, path)
        with open(path, encoding="utf-8") as fh:
            body = fh.read()
    head = (f"# {description}\n# generated by examples/make_examples.py; "
            f"{cage.n_vertices} vertices, {cage.n_edges} edges, {cage.n_faces} faces, "
            f"genus {cage.genus()}\n")
    return head + body


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed files")
    parser.add_argument("--outdir", default=HERE)
    args = parser.parse_args(argv)
    stale = []
    for name in EXAMPLES:
        text = example_text(name)
        path = os.path.join(args.outdir, name + ".obj")
        if args.check:
            try:
                with open(path, encoding="utf-8") as fh:
                    same = fh.read() == text
            except OSError:
                same = False
            if not same:
                stale.append(path)
            continue
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
        print(f"wrote {path}: {text.splitlines()[1][2:]}")
    if stale:
        print("out of date: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

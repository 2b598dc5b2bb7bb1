"""Editing a control cage: extrude, inset, loop cut, split, delete, merge, move (pure functions).

Every operation takes a :class:`Cage` and returns an :class:`Edit`: the new, validated cage and
the maps from old to new elements, so that per-element values follow. The input is never changed;
an operation that would give an invalid cage (non-manifold, empty, a bad selection) raises
:class:`CageError` saying why.

>>> edit = extrude_faces(cage, [0], 0.5)
>>> edit.cage.n_faces - cage.n_faces          # four side quads around one quad
4
>>> edit.point_map[old_vertex]                # where an old vertex went (-1: removed)

Indices are 0-based; an edge is a vertex pair ``(i, j)`` (either order unless said otherwise).

What the values do (the rules a Blender / OpenSubdiv user expects):

* Untouched elements keep their edge sharpness, knot intervals, corner sharpness and hole flag,
  now keyed by their new indices. Elements an operation moves along (the faces of an extruded or
  inset region and the edges between them) keep theirs too.
* New elements (extruded side faces and their edges, inset rims, the edges of a new loop, new
  points) get the defaults: smooth, knot interval unset (``default_knot``), not a hole.
* An edge split by :func:`split_edge` or :func:`loop_cut` hands its sharpness and knot intervals
  to both halves (a crease stays a crease along its whole length, as in Blender and OpenSubdiv:
  the new point lies on it); a face split by a loop cut hands its hole flag to both halves.
* Extrude and inset leave the values of the region's boundary edges and vertices at the base
  (those edges still join the same two points); the new top / inner rim is smooth.
* :func:`merge_vertices` keeps the larger value where two edges or corners become one.

Each operation is a few array passes (the loop-cut ring walk is a path, followed in Python), so a
1,000-face cage takes milliseconds (``benchmarks/bench_cage_ops.py``).
"""

import warnings
from dataclasses import dataclass, field

import numpy as np

from .cage import Cage
from .errors import CageError, fail

INDEX = np.int64


@dataclass
class Edit:
    """The result of a cage operation.

    cage : the new :class:`Cage` (validated).
    point_map : (n_old,) new index of each old vertex, -1 where removed.
    face_map : (f_old,) new index of each old face, -1 where removed (a face split in two maps to
        the half that keeps its place).
    new_points, new_faces : indices (in ``cage``) of the elements the operation made or that are
        its result to select next (extrude: the moved faces; inset: the inner faces).
    new_edges : (k, 2) vertex pairs of the new edges (loop cut: the loop; split: the two halves).
    """

    cage: Cage
    point_map: np.ndarray
    face_map: np.ndarray
    new_points: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=INDEX))
    new_faces: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=INDEX))
    new_edges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=INDEX))


# ---- selections ----------------------------------------------------------------------------------
def _int_array(values, what):
    arr = np.asarray([values] if np.isscalar(values) else list(values))
    if arr.size == 0:
        return np.zeros(0, dtype=INDEX)
    if arr.dtype == bool or not np.issubdtype(arr.dtype, np.number) \
            or not np.all(np.isfinite(arr)) or not np.all(arr == np.round(arr)):
        raise CageError(f"{what} must be integer indices, got {values!r}")
    return arr.astype(INDEX).ravel()


def _face_selection(cage, faces):
    ids = np.unique(_int_array(faces, "faces"))
    if len(ids) == 0:
        raise CageError("no faces selected")
    bad = ids[(ids < 0) | (ids >= cage.n_faces)]
    if len(bad):
        fail(f"faces out of range 0..{cage.n_faces - 1}", bad)
    return ids


def _vertex_selection(cage, vertices, allow_empty=False):
    ids = np.unique(_int_array(vertices, "vertices"))
    if len(ids) == 0 and not allow_empty:
        raise CageError("no vertices selected")
    bad = ids[(ids < 0) | (ids >= cage.n_vertices)]
    if len(bad):
        fail(f"vertices out of range 0..{cage.n_vertices - 1}", bad)
    return ids


def _edge(cage, edge):
    """``(edge id, i, j)`` of the vertex pair ``edge`` (given order kept in i, j)."""
    try:
        i, j = (int(v) for v in edge)
    except (TypeError, ValueError):
        raise CageError(f"edge {edge!r} is not a vertex pair (i, j)") from None
    e = int(cage.edge_ids([(i, j)])[0])
    if e < 0:
        raise CageError(f"({i}, {j}) is not an edge of the cage", [(i, j)])
    return e, i, j


def _float(value, what):
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CageError(f"{what} must be a number, got {value!r}") from None


def _parameter(t):
    t = _float(t, "the split parameter t")
    if not 0.0 < t < 1.0:
        raise CageError(f"the split parameter t must lie strictly between 0 and 1, got {t}")
    return t


def _finite(value, what):
    value = _float(value, what)
    if not np.isfinite(value):
        raise CageError(f"{what} must be a finite number, got {value}")
    return value


# ---- geometry ------------------------------------------------------------------------------------
def face_normals(cage):
    """(f, 3) unit normals (Newell's method; zero for a degenerate face)."""
    t = cage.topology
    p = cage.points[t.face_indices]
    q = cage.points[t.face_indices[t.he_next]]
    n = np.add.reduceat(np.cross(p, q), t.face_offsets[:-1].astype(INDEX), axis=0)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def _unit(v):
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(length > 1e-300, length, 1.0)


# ---- building the result -------------------------------------------------------------------------
def _finish(cage, what, points, offsets, indices, *, vertex_pre, edge_src, edge_dst,
            face_map, vertex_src=None, vertex_dst=None, hole_src=None, hole_dst=None,
            new_points=(), new_faces=(), new_edges=None):
    """Validate the new faces and carry the values over.

    ``vertex_pre`` (n_old,) maps old vertices to indices of ``points`` (-1: gone); points no face
    uses are dropped here. ``edge_src`` old edge ids whose values go to the pairs ``edge_dst``
    (k, 2) of ``points`` indices (column 0 takes the old edge's end 0, column 1 its end 1).
    ``vertex_src``/``vertex_dst``: corner values (default: ``vertex_pre``). ``hole_src``/
    ``hole_dst``: extra face pairs whose hole flag is copied (besides ``face_map``).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            out = Cage(points, (np.asarray(offsets, dtype=INDEX), np.asarray(indices, dtype=INDEX)),
                       boundary=cage.boundary, crease_method=cage.crease_method,
                       default_knot=cage.default_knot)
        except CageError as exc:
            raise CageError(f"{what} would give an invalid cage: {exc}", exc.indices) from None
    compact = np.append(out.point_map, -1)                 # index -1 stays -1

    def final(v):
        v = np.asarray(v, dtype=INDEX)
        return compact[np.where(v >= 0, v, -1)]

    point_map = final(vertex_pre)
    # edges
    if cage._edge_sharpness is not None or cage._edge_knots is not None:
        src = np.asarray(edge_src, dtype=INDEX)
        dst = final(np.asarray(edge_dst, dtype=INDEX).reshape(-1, 2))
        ok = (dst >= 0).all(axis=1) & (dst[:, 0] != dst[:, 1])
        src, dst = src[ok], dst[ok]
        ids = out.edge_ids(dst)
        hit = ids >= 0
        src, dst, ids = src[hit], dst[hit], ids[hit]
        if cage._edge_sharpness is not None and cage.edge_sharpness.any():
            sharp = np.zeros(out.n_edges)
            np.maximum.at(sharp, ids, cage.edge_sharpness[src])
            out.edge_sharpness = sharp
        if cage.has_knots:
            knots = np.full((out.n_edges, 2), np.nan)
            end0 = np.where(out.edges[ids, 0] == dst[:, 0], 0, 1)
            old = cage.edge_knots[src]
            for col, end in ((0, end0), (1, 1 - end0)):
                set_ = ~np.isnan(old[:, col])
                knots[ids[set_], end[set_]] = old[set_, col]
            out.edge_knots = knots
    # corners
    if cage._vertex_sharpness is not None and cage.vertex_sharpness.any():
        vs = np.arange(cage.n_vertices) if vertex_src is None else np.asarray(vertex_src)
        vd = final(vertex_pre if vertex_dst is None else vertex_dst)
        keep = vd >= 0
        corner = np.zeros(out.n_vertices)
        np.maximum.at(corner, vd[keep], cage.vertex_sharpness[vs[keep]])
        out.vertex_sharpness = corner
    # holes
    if cage._face_holes is not None and cage.face_holes.any():
        holes = np.zeros(out.n_faces, dtype=bool)
        fm = np.asarray(face_map, dtype=INDEX)
        kept = fm >= 0
        holes[fm[kept]] = cage.face_holes[kept]
        if hole_src is not None and len(hole_src):
            holes[np.asarray(hole_dst, dtype=INDEX)] |= cage.face_holes[np.asarray(hole_src)]
        out.face_holes = holes
    out.point_map = np.arange(out.n_vertices, dtype=INDEX)
    new_edges = np.zeros((0, 2), dtype=INDEX) if new_edges is None else \
        final(np.asarray(new_edges, dtype=INDEX).reshape(-1, 2))
    return Edit(out, point_map, np.asarray(face_map, dtype=INDEX),
                final(np.asarray(new_points, dtype=INDEX)), np.asarray(new_faces, dtype=INDEX),
                new_edges)


def _identity_edges(cage, vertex_pre=None):
    ev = cage.edges.astype(INDEX)
    return np.arange(cage.n_edges, dtype=INDEX), ev if vertex_pre is None else vertex_pre[ev]


def _offsets(sizes):
    off = np.zeros(len(sizes) + 1, dtype=INDEX)
    np.cumsum(sizes, out=off[1:])
    return off


# ---- moving points -------------------------------------------------------------------------------
def move_points(cage, vertices, delta=None, positions=None):
    """The cage with ``vertices`` moved by ``delta`` ((3,) or (k, 3)) or put at ``positions``
    ((k, 3), in the order of ``vertices``). Topology and values unchanged."""
    ids = _int_array(vertices, "vertices")
    _vertex_selection(cage, ids, allow_empty=True)
    if (delta is None) == (positions is None):
        raise CageError("give either delta or positions")
    if len(np.unique(ids)) != len(ids):
        raise CageError("a vertex is given more than once", ids.tolist())
    pts = cage.points.copy()
    if delta is not None:
        d = np.asarray(delta, dtype=float)
        if d.shape not in ((3,), (len(ids), 3)):
            raise CageError(f"delta must be (3,) or ({len(ids)}, 3), got shape {d.shape}")
        pts[ids] += d
    else:
        p = np.asarray(positions, dtype=float)
        if p.shape != (len(ids), 3):
            raise CageError(f"positions must be ({len(ids)}, 3), got shape {p.shape}")
        pts[ids] = p
    return _same_topology(cage, pts)


def transform_points(cage, vertices, matrix=None, center=None, scale=1.0):
    """The cage with ``vertices`` mapped by ``p -> center + matrix @ (scale * (p - center))``;
    ``center`` defaults to the centroid of the selected points, ``matrix`` to the identity,
    ``scale`` is a number or three (per axis, before the rotation)."""
    ids = _vertex_selection(cage, vertices)
    m = np.eye(3) if matrix is None else np.asarray(matrix, dtype=float)
    if m.shape != (3, 3) or not np.isfinite(m).all():
        raise CageError(f"matrix must be a finite 3 x 3 array, got shape {m.shape}")
    s = np.broadcast_to(np.asarray(scale, dtype=float), (3,))
    c = cage.points[ids].mean(axis=0) if center is None else np.asarray(center, dtype=float)
    if c.shape != (3,):
        raise CageError(f"center must be three numbers, got shape {c.shape}")
    pts = cage.points.copy()
    pts[ids] = c + ((pts[ids] - c) * s) @ m.T
    return _same_topology(cage, pts)


def _same_topology(cage, pts):
    if not np.isfinite(pts).all():
        fail("NaN or infinite coordinates at points", np.flatnonzero(~np.isfinite(pts).all(1)))
    out = cage.with_points(pts, check=False)
    out.point_map = np.arange(cage.n_vertices, dtype=INDEX)
    return Edit(out, np.arange(cage.n_vertices, dtype=INDEX), np.arange(cage.n_faces, dtype=INDEX))


# ---- extrude and inset (region) ------------------------------------------------------------------
def _region(cage, faces, what):
    """Topology of a region extrude: ``(sel, bd_he, r, indices, side)``.

    The region's boundary (edges with one side selected, mesh boundary edges included) gets new
    points ``r[v]``; the selected faces use them, the old points stay with the other faces, and
    a side quad ``(a, b, r[b], r[a])`` closes each boundary half-edge ``a -> b``.
    """
    ids = _face_selection(cage, faces)
    t = cage.topology
    sel = np.zeros(cage.n_faces, dtype=bool)
    sel[ids] = True
    he_sel = sel[t.he_face]
    twin = t.he_twin
    other = np.where(twin >= 0, sel[t.he_face[np.maximum(twin, 0)]], False)
    bd_he = np.flatnonzero(he_sel & ~other)
    if len(bd_he) == 0:
        raise CageError(f"{what}: the selected faces are every face of a closed cage, which has "
                        f"no boundary to {what} from (move or scale the points instead)",
                        ids.tolist())
    n = cage.n_vertices
    fi = t.face_indices.astype(INDEX)
    ring = np.unique(fi[bd_he])
    r = np.arange(n, dtype=INDEX)
    r[ring] = n + np.arange(len(ring), dtype=INDEX)
    indices = fi.copy()
    indices[he_sel] = r[fi[he_sel]]
    a, b = fi[bd_he], fi[t.he_next[bd_he]]
    side = np.stack([a, b, r[b], r[a]], axis=1)
    return ids, sel, bd_he, ring, r, indices, side


def _region_edit(cage, what, ids, sel, ring, r, indices, side, points):
    t = cage.topology
    offsets = np.concatenate([t.face_offsets.astype(INDEX),
                              t.face_offsets[-1] + 4 * np.arange(1, len(side) + 1, dtype=INDEX)])
    indices = np.concatenate([indices, side.ravel()])
    # edges inside the region move with it; the others (the region's rim included) stay
    ef = t.edge_faces
    inside = sel[ef[:, 0]] & (ef[:, 1] >= 0) & sel[np.maximum(ef[:, 1], 0)]
    src, dst = _identity_edges(cage)
    dst = np.where(inside[:, None], r[dst], dst)
    return _finish(cage, what, points, offsets, indices, vertex_pre=np.arange(cage.n_vertices),
                   edge_src=src, edge_dst=dst, face_map=np.arange(cage.n_faces),
                   new_points=np.arange(cage.n_vertices, cage.n_vertices + len(ring)),
                   new_faces=ids)


def _individual(cage, faces):
    """Topology of an extrude / inset of each face on its own: every corner of a selected face
    gets its own new point (``new[h]`` for half-edge ``h``), and a side quad
    ``(a, b, new[next a], new[a])`` closes each of its edges. ``(ids, he, new, indices, side)``."""
    ids = _face_selection(cage, faces)
    t = cage.topology
    sel = np.zeros(cage.n_faces, dtype=bool)
    sel[ids] = True
    he = np.flatnonzero(sel[t.he_face])
    fi = t.face_indices.astype(INDEX)
    new = np.full(t.n_halfedges, -1, dtype=INDEX)
    new[he] = cage.n_vertices + np.arange(len(he), dtype=INDEX)
    indices = fi.copy()
    indices[he] = new[he]
    nx = t.he_next[he]
    side = np.stack([fi[he], fi[nx], new[nx], new[he]], axis=1)
    return ids, he, new, indices, side


def _individual_edit(cage, what, ids, he, indices, side, points):
    """Every old edge and point stays at the base with its values; the copies are new."""
    t = cage.topology
    offsets = np.concatenate([t.face_offsets.astype(INDEX),
                              t.face_offsets[-1] + 4 * np.arange(1, len(side) + 1, dtype=INDEX)])
    src, dst = _identity_edges(cage)
    return _finish(cage, what, points, np.asarray(offsets), np.concatenate([indices, side.ravel()]),
                   vertex_pre=np.arange(cage.n_vertices), edge_src=src, edge_dst=dst,
                   face_map=np.arange(cage.n_faces),
                   new_points=np.arange(cage.n_vertices, cage.n_vertices + len(he)),
                   new_faces=ids)


def extrude_faces(cage, faces, distance, individual=False):
    """Extrude the selected faces by ``distance`` along their normals, as one region.

    Adjacent selected faces move as one block (Blender's *Extrude Region*): the points inside the
    region move, the points on its rim are doubled, and a side quad joins each rim edge to its
    moved copy. Each point moves ``distance`` along the average unit normal of the selected faces
    around it (a flat region moves exactly ``distance``; separate regions each along their own
    normal). A negative ``distance`` pushes inwards. ``new_faces``: the moved faces.
    ``individual=True`` extrudes each face on its own along its own normal (Blender's *Extrude
    Individual Faces*): every face gets its own side quads, the old edges stay at the base.
    """
    distance = _finite(distance, "distance")
    if individual:
        ids, he, new, indices, side = _individual(cage, faces)
        t = cage.topology
        lift = distance * face_normals(cage)[t.he_face[he]]
        pts = np.vstack([cage.points, cage.points[t.face_indices[he]] + lift])
        return _individual_edit(cage, "extrude", ids, he, indices, side, pts)
    ids, sel, bd_he, ring, r, indices, side = _region(cage, faces, "extrude")
    t = cage.topology
    normals = face_normals(cage)
    fi = t.face_indices.astype(INDEX)
    he_sel = sel[t.he_face]
    acc = np.zeros((cage.n_vertices, 3))
    np.add.at(acc, fi[he_sel], normals[t.he_face[he_sel]])
    offset = distance * _unit(acc)
    moved = np.zeros(cage.n_vertices, dtype=bool)
    moved[fi[he_sel]] = True
    pts = np.vstack([cage.points, cage.points[ring] + offset[ring]])
    inner = moved.copy()
    inner[ring] = False
    pts[:cage.n_vertices][inner] += offset[inner]
    return _region_edit(cage, "extrude", ids, sel, ring, r, indices, side, pts)


def inset_faces(cage, faces, amount, individual=False):
    """Inset the selected faces by ``amount``, as one region (Blender's *Inset Faces*, even
    offset): the rim of the region is copied ``amount`` inwards, in the plane of its faces, and
    a ring of quads joins the old rim to the new one. Points inside the region stay.
    ``new_faces``: the inner faces (the selected ones, now smaller). ``individual=True`` insets
    each face on its own (Blender's *Individual*)."""
    amount = _finite(amount, "amount")
    if individual:
        ids, he, new, indices, side = _individual(cage, faces)
        t = cage.topology
        p = cage.points
        fi = t.face_indices
        a, b, z = p[fi[he]], p[fi[t.he_next[he]]], p[fi[t.he_prev[he]]]
        n = face_normals(cage)[t.he_face[he]]
        d1, d2 = _unit(np.cross(n, a - z)), _unit(np.cross(n, b - a))   # inward, both edges
        d = _unit(d1 + d2)
        cos = np.einsum("ij,ij->i", d, d1)
        pts = np.vstack([p, a + amount * d / np.maximum(cos, 0.25)[:, None]])
        return _individual_edit(cage, "inset", ids, he, indices, side, pts)
    ids, sel, bd_he, ring, r, indices, side = _region(cage, faces, "inset")
    t = cage.topology
    fi = t.face_indices.astype(INDEX)
    a, b = fi[bd_he], fi[t.he_next[bd_he]]
    n = face_normals(cage)[t.he_face[bd_he]]
    inward = _unit(np.cross(n, cage.points[b] - cage.points[a]))   # faces lie left of their edges
    acc = np.zeros((cage.n_vertices, 3))
    np.add.at(acc, a, inward)
    np.add.at(acc, b, inward)
    d = _unit(acc)
    cos = np.zeros(cage.n_vertices)
    count = np.zeros(cage.n_vertices)
    np.add.at(cos, a, np.einsum("ij,ij->i", d[a], inward))
    np.add.at(cos, b, np.einsum("ij,ij->i", d[b], inward))
    np.add.at(count, a, 1)
    np.add.at(count, b, 1)
    cos = cos[ring] / np.maximum(count[ring], 1)
    step = amount * d[ring] / np.maximum(cos, 0.25)[:, None]     # even offset, capped at 4x
    pts = np.vstack([cage.points, cage.points[ring] + step])
    return _region_edit(cage, "inset", ids, sel, ring, r, indices, side, pts)


# ---- splitting edges -----------------------------------------------------------------------------
def _insert_points(cage, he_after, new_ids):
    """Face arrays with point ``new_ids[k]`` inserted after half-edge ``he_after[k]``."""
    t = cage.topology
    he_after = np.asarray(he_after, dtype=INDEX)
    new_ids = np.asarray(new_ids, dtype=INDEX)
    indices = np.insert(t.face_indices.astype(INDEX), he_after + 1, new_ids)
    sizes = t.face_sizes.astype(INDEX) + np.bincount(t.he_face[he_after],
                                                     minlength=cage.n_faces)
    return _offsets(sizes), indices


def _halves(cage, edges, mids):
    """Edge transfer entries: every old edge onto itself, and each split edge ``edges[k]`` onto
    its halves ``(u, mids[k])`` and ``(mids[k], v)``."""
    src, dst = _identity_edges(cage)
    e = np.asarray(edges, dtype=INDEX)
    u, v = cage.edges[e, 0].astype(INDEX), cage.edges[e, 1].astype(INDEX)
    m = np.asarray(mids, dtype=INDEX)
    src = np.concatenate([src, e, e])
    dst = np.concatenate([dst, np.stack([u, m], 1), np.stack([m, v], 1)])
    return src, dst


def split_edge(cage, edge, t=0.5):
    """Split ``edge`` = (i, j) at ``i + t (j - i)`` by a new point in both faces along it (they
    gain a side). The halves keep the edge's sharpness and knot intervals."""
    e, i, j = _edge(cage, edge)
    t = _parameter(t)
    n = cage.n_vertices
    point = cage.points[i] + t * (cage.points[j] - cage.points[i])
    he = cage.topology.edge_he[e]
    he = he[he >= 0]
    offsets, indices = _insert_points(cage, he, np.full(len(he), n))
    src, dst = _halves(cage, [e], [n])
    return _finish(cage, "split edge", np.vstack([cage.points, point]), offsets, indices,
                   vertex_pre=np.arange(n), edge_src=src, edge_dst=dst,
                   face_map=np.arange(cage.n_faces), new_points=[n],
                   new_edges=[(i, n), (n, j)])


def edge_ring(cage, edge):
    """The quad ring through ``edge``: ``(edges, starts, faces, closed)``.

    ``edges`` the ring's edges in order, ``starts`` the end of each that lies on the side of
    ``edge[0]``, ``faces`` the quads between consecutive edges (``faces[k]`` between
    ``edges[k]`` and ``edges[k + 1]``, the last one closing a closed ring). The ring stops at a
    boundary or at a face that is not a quad (as Blender's loop cut does).
    """
    e0, i, _ = _edge(cage, edge)
    t = cage.topology
    nxt = t.he_next.tolist()
    twin = t.he_twin.tolist()
    he_face = t.he_face.tolist()
    he_edge = t.he_edge.tolist()
    fi = t.face_indices.tolist()
    sizes = t.face_sizes.tolist()
    h0, h1 = (int(x) for x in t.edge_he[e0])

    def walk(h, start):
        """From half-edge ``h`` (into its face) whose ``start`` end is the i side."""
        edges, starts, faces = [], [], []
        while h >= 0 and sizes[he_face[h]] == 4:
            f = he_face[h]
            o = nxt[nxt[h]]
            # opposite edge: the end across from ``start``
            start = fi[nxt[o]] if fi[h] == start else fi[o]
            faces.append(f)
            if he_edge[o] == e0:
                return edges, starts, faces, True
            edges.append(he_edge[o])
            starts.append(start)
            h = twin[o]
        return edges, starts, faces, False

    ea, sa, fa, closed = walk(h0, i)
    if closed:
        edges, starts, faces = [e0] + ea, [i] + sa, fa
    else:
        eb, sb, fb, _ = walk(h1, i) if h1 >= 0 else ([], [], [], False)
        edges = eb[::-1] + [e0] + ea
        starts = sb[::-1] + [i] + sa
        faces = fb[::-1] + fa
    if not faces:
        raise CageError(f"no quad on either side of edge ({edge[0]}, {edge[1]}): a loop cut "
                        f"needs a ring of quads (use split_edge)", [tuple(edge)])
    counts = np.bincount(np.asarray(faces, dtype=INDEX))
    twice = np.flatnonzero(counts > 1)
    if len(twice):
        fail("the edge ring crosses itself (a loop cut would split these faces twice)", twice)
    return (np.array(edges, dtype=INDEX), np.array(starts, dtype=INDEX),
            np.array(faces, dtype=INDEX), closed)


def loop_cut(cage, edge, t=0.5):
    """Insert an edge loop across the quad ring through ``edge`` = (i, j).

    Every edge of the ring is split at ``t`` measured from its end on the side of ``i`` (as
    :func:`split_edge`), each quad of the ring is split in two by a new edge, and a face that is
    not a quad at an end of an open ring gains the new point on its side. ``new_edges``: the loop.
    """
    t = _parameter(t)
    edges, starts, faces, closed = edge_ring(cage, edge)
    topo = cage.topology
    n, k = cage.n_vertices, len(edges)
    ev = cage.edges[edges].astype(INDEX)
    ends = np.where(ev[:, 0] == starts, ev[:, 1], ev[:, 0])
    mids = n + np.arange(k, dtype=INDEX)
    points = np.vstack([cage.points,
                        cage.points[starts] + t * (cage.points[ends] - cage.points[starts])])
    # insert the new points into the end faces (not in the ring) along the ring's edges
    he = topo.edge_he[edges].astype(INDEX)
    he_mid = np.repeat(mids, 2)
    he = he.ravel()
    in_ring = np.zeros(cage.n_faces, dtype=bool)
    in_ring[faces] = True
    keep = (he >= 0) & ~in_ring[topo.he_face[np.maximum(he, 0)]]
    offsets, indices = _insert_points(cage, he[keep], he_mid[keep])
    # each ring quad (a, b, c, d) with m_k on ab and m_k+1 on cd -> (a, m_k, m_k+1, d) in place
    # and (m_k, b, c, m_k+1) appended
    nxt = np.roll(np.arange(k), -1) if closed else np.arange(1, k + 1)
    first = topo.edge_he[edges[:len(faces)]].astype(INDEX)
    side = np.where(topo.he_face[np.maximum(first[:, 0], 0)] == faces, first[:, 0], first[:, 1])
    fi = topo.face_indices.astype(INDEX)
    hn = topo.he_next
    a, b = fi[side], fi[hn[side]]
    c, d = fi[hn[hn[side]]], fi[hn[hn[hn[side]]]]
    m0, m1 = mids[:len(faces)], mids[nxt[:len(faces)]]
    at = offsets[faces][:, None] + np.arange(4)
    indices[at] = np.stack([a, m0, m1, d], 1)
    halves = np.stack([m0, b, c, m1], 1)
    offsets = np.concatenate([offsets, offsets[-1] + 4 * np.arange(1, len(faces) + 1)])
    indices = np.concatenate([indices, halves.ravel()])
    src, dst = _halves(cage, edges, mids)
    added = cage.n_faces + np.arange(len(faces))
    return _finish(cage, "loop cut", points, offsets, indices, vertex_pre=np.arange(n),
                   edge_src=src, edge_dst=dst, face_map=np.arange(cage.n_faces),
                   hole_src=faces, hole_dst=added, new_points=mids,
                   new_faces=np.concatenate([faces, added]), new_edges=np.stack([m0, m1], 1))


# ---- removing ------------------------------------------------------------------------------------
def delete_faces(cage, faces):
    """The cage without ``faces``: their edges become boundary where a face remains on the other
    side, and points no face uses any more are dropped (``point_map`` -1)."""
    ids = _face_selection(cage, faces)
    if len(ids) == cage.n_faces:
        raise CageError("deleting every face would leave an empty cage", ids.tolist())
    t = cage.topology
    keep = np.ones(cage.n_faces, dtype=bool)
    keep[ids] = False
    face_map = np.full(cage.n_faces, -1, dtype=INDEX)
    face_map[keep] = np.arange(int(keep.sum()), dtype=INDEX)
    sizes = t.face_sizes[keep]
    indices = t.face_indices.astype(INDEX)[keep[t.he_face]]
    src, dst = _identity_edges(cage)
    return _finish(cage, "deleting these faces", cage.points, _offsets(sizes), indices,
                   vertex_pre=np.arange(cage.n_vertices), edge_src=src, edge_dst=dst,
                   face_map=face_map)


def merge_vertices(cage, i, j, at="center"):
    """Merge vertex ``j`` into ``i`` (Blender's *Merge*): faces using ``j`` use ``i``, a face
    with the edge ij loses a side (a triangle on it disappears), and the point goes to the
    midpoint (``at="center"``), or stays at ``i`` (``"first"``) or at ``j`` (``"last"``).
    The merged vertex keeps the larger corner value; edges that become one keep the larger
    sharpness. ``point_map[j]`` is ``point_map[i]``."""
    (i, j) = (int(v) for v in _int_array([i, j], "vertices"))
    _vertex_selection(cage, [i, j])
    if i == j:
        raise CageError(f"cannot merge vertex {i} with itself", [i])
    if at not in ("center", "first", "last"):
        raise CageError(f"at must be 'center', 'first' or 'last', got {at!r}")
    t = cage.topology
    fi = t.face_indices.astype(INDEX)
    merged = np.where(fi == j, i, fi)
    drop = merged == merged[t.he_next]                 # the corner before a collapsed edge
    sizes = np.bincount(t.he_face[~drop], minlength=cage.n_faces).astype(INDEX)
    gone = sizes < 3
    keep_he = ~drop & ~gone[t.he_face]
    repeated = np.bincount(t.he_face[keep_he & (merged == i)], minlength=cage.n_faces) > 1
    if repeated.any():
        fail(f"vertices {i} and {j} share faces without an edge between them there (merging "
             f"would repeat a vertex in faces)", np.flatnonzero(repeated))
    face_map = np.full(cage.n_faces, -1, dtype=INDEX)
    face_map[~gone] = np.arange(int((~gone).sum()), dtype=INDEX)
    if not (~gone).any():
        raise CageError(f"merging vertices {i} and {j} would leave no faces")
    pts = cage.points.copy()
    if at == "center":
        pts[i] = 0.5 * (pts[i] + pts[j])
    elif at == "last":
        pts[i] = pts[j]
    pre = np.arange(cage.n_vertices, dtype=INDEX)
    pre[j] = i
    src, dst = _identity_edges(cage, pre)
    return _finish(cage, f"merging vertices {i} and {j}", pts, _offsets(sizes[~gone]),
                   merged[keep_he], vertex_pre=pre, edge_src=src, edge_dst=dst,
                   face_map=face_map, new_points=[i])


__all__ = ["Edit", "delete_faces", "edge_ring", "extrude_faces", "face_normals", "inset_faces",
           "loop_cut", "merge_vertices", "move_points", "split_edge", "transform_points"]

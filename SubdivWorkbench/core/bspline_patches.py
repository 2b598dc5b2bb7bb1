"""The limit surface as tensor-product B-spline patches (pure numpy; the CAD bridge's maths).

Catmull-Clark on a regular quad region is the uniform bicubic B-spline whose control net is the cage
itself; boundaries and infinitely sharp creases are the same spline with the phantom row
``P_-1 = 2 P_0 - P_1`` (the crease rule ``3/4 V + 1/8 (P_a + P_b)`` and the midpoint edge rule are
the smooth rules applied to that reflected row; it reproduces itself under refinement), and a
corner-rule vertex with one face is the phantom in both directions (``P_-1,-1 = 4 P_00 - 2 P_10 -
2 P_01 + P_11``).

How a cage becomes patches (:func:`extract_patches`):

1. *Base level*: refine until every face is a quad and no finite sharpness is left (semi-sharp
   creases have decayed; their effect is in the points).
2. *Packing*: greedy maximal rectangles of base faces, grown while every vertex strictly inside is
   a regular interior vertex (valence 4, no sharp edge) and every vertex inside a side is regular
   for the rectangle (interior valence 4 with a smooth side, or a crease / boundary vertex with two
   faces on this side and the side along the crease). Corners may be anything. One rectangle is
   one B-spline surface: the B-rep face count stays near the cage's face count.
3. *Exact poles*: the rectangle's vertex grid plus one ring (across its sides, or phantom rows at
   sharp sides) are the poles of a uniform bicubic B-spline, clamped to the rectangle by knot
   insertion.
4. *Irregular corners* (extraordinary vertices, darts, irregular crease/boundary corners): the
   rectangle is taken ``depth`` levels deeper, where only the corner cell of size ``2^-depth``
   touches the vertex, and its exact surface is reduced (exactly) to the graded knot vector
   ``0, 2^-depth (double), 2^-depth+1, ..., 1/2, 1, 2, ...``: every cell but that corner cell is the
   limit surface. The four poles of the corner cell (double knots keep C1 inside the patch) become:
   the exact limit point; the two spoke poles, shared by the patches around the vertex and moved
   into its tangent plane (the exact limit normal; a plane fitted through the crease tangent at
   sharp sectors), so the patches meet with one tangent plane at the vertex and C0 along the
   spokes; the twist as the exact spline leaves it. What remains is a small G1 defect along the
   spokes inside the corner cell, shrinking with ``depth``: :func:`spoke_continuity` measures it.

Non-uniform cubic NURSS (one knot interval per edge) is the non-uniform bicubic B-spline on the
cage net wherever the intervals form a tensor-product grid: rectangles are packed only while that
holds (:class:`_TensorIntervals`, the comment above it), the knots are the cumulative intervals, a
zero interval a repeated knot, and boundaries the same mirrored phantom rows. Faces where it does not
hold, and extraordinary vertices without equal intervals around them, raise a ``CageError`` that
names the faces.

Doo-Sabin (and uniform quadratic NURSS) is a uniform biquadratic B-spline on regular regions
(``P_-1 = P_0`` at its boundaries, which follow the Chaikin curve): :func:`extract_patches_quadratic`
packs rectangles of vertices of the first Doo-Sabin level (the dual structure), see the comment
above :class:`_DualSlots`. Non-uniform quadratic NURSS is the non-uniform biquadratic spline where
the first level's per-point intervals form a tensor-product net (:class:`_QuadraticIntervals`);
its n-gon points (the corners of an open grid too) need equal intervals around them, else a
``CageError`` names the faces.
"""

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .errors import CageError
from .schemes import make_subdivider
from .schemes._sharp import effective_edge_sharpness, effective_holes, effective_vertex_sharpness
from .schemes._true_limit import ring_crop, undecayed_vertices

DEGREE = 3


# ---- 1-D B-spline algebra ------------------------------------------------------------------------
def insert_knot(knots, matrix, x, p):
    """Boehm insertion of ``x``: returns ``(new knots, new matrix)`` with ``new = B @ old`` rows."""
    t = np.asarray(knots, dtype=float)
    k = int(np.searchsorted(t, x, side="right")) - 1
    n = matrix.shape[0]
    out = np.empty((n + 1,) + matrix.shape[1:])
    mult = int(np.count_nonzero(np.abs(t - x) <= 1e-12))
    last = k - mult                               # poles k-p+1 .. k-mult are blended
    out[:k - p + 1] = matrix[:k - p + 1]
    for i in range(max(k - p + 1, 1), last + 1):
        den = t[i + p] - t[i]
        a = (x - t[i]) / den if den > 0 else 0.0
        out[i] = (1.0 - a) * matrix[i - 1] + a * matrix[i]
    out[last + 1:] = matrix[last:]
    return np.insert(t, k + 1, x), out


def clamp_matrix(knots, p, lo, hi):
    """Clamp a spline with full knot vector ``knots`` to ``[lo, hi]``: ``(clamped knots, C)`` with
    ``clamped poles = C @ poles`` (knot insertion to multiplicity p, outer poles dropped)."""
    t = np.asarray(knots, dtype=float)
    M = np.eye(len(t) - p - 1)
    for x in (lo, hi):
        while np.count_nonzero(np.isclose(t, x, rtol=0, atol=1e-12)) < p:
            t, M = insert_knot(t, M, x, p)
    r = int(np.flatnonzero(np.isclose(t, lo, rtol=0, atol=1e-12))[0])
    s = int(np.flatnonzero(np.isclose(t, hi, rtol=0, atol=1e-12))[0])
    new_t = np.concatenate([[lo], t[r:s + p], [hi]])
    new_t[:p + 1] = lo
    new_t[-(p + 1):] = hi
    return new_t, M[r - 1:s]


def insertion_matrix(coarse, fine, p):
    """``T`` with ``fine poles = T @ coarse poles`` (``coarse`` a sub-multiset of ``fine``)."""
    t = np.asarray(coarse, dtype=float)
    M = np.eye(len(t) - p - 1)
    for x in _multiset_difference(fine, coarse):
        t, M = insert_knot(t, M, x, p)
    if len(t) != len(fine) or not np.allclose(t, fine, rtol=0, atol=1e-12):
        raise ValueError("coarse knots are not contained in the fine knots")
    return M


def _multiset_difference(big, small):
    big = list(np.asarray(big, dtype=float))
    for x in np.asarray(small, dtype=float):
        for i, y in enumerate(big):
            if abs(x - y) <= 1e-12:
                del big[i]
                break
        else:
            raise ValueError(f"knot {x} is not in the fine knot vector")
    return big


def unique_knots(t):
    """Full knot vector -> (distinct knots, multiplicities)."""
    t = np.asarray(t, dtype=float)
    keep = np.concatenate([[True], np.abs(np.diff(t)) > 1e-12])
    idx = np.flatnonzero(keep)
    mults = np.diff(np.concatenate([idx, [len(t)]]))
    return t[idx], mults


def basis_matrix(t, p, x, deriv=0):
    """(len(x), n_poles) values of the B-spline basis (or its ``deriv``-th derivative) at ``x``
    (an independent evaluator: scipy's ``BSpline.design_matrix``; derivatives by differencing the
    poles)."""
    from scipy.interpolate import BSpline
    t = np.asarray(t, dtype=float)
    n = len(t) - p - 1
    x = np.clip(np.asarray(x, dtype=float).ravel(), t[p], t[n])
    if deriv == 0:
        return BSpline.design_matrix(x, t, p).toarray()
    D = np.zeros((n - 1, n))
    i = np.arange(n - 1)
    w = p / (t[i + p + 1] - t[i + 1])
    D[i, i] = -w
    D[i, i + 1] = w
    return basis_matrix(t[1:-1], p - 1, x, deriv - 1) @ D


# ---- results -----------------------------------------------------------------------------------
@dataclass
class Patch:
    """One B-spline surface over a rectangle of base faces.

    ``poles`` (nu, nv, 3); ``uknots``/``vknots`` full (clamped) knot vectors; parameters in base-face
    units (exact non-uniform cubic NURSS patches: knot-interval units, the knots being the cumulative
    intervals from the patch's (0, 0) corner), ``u`` in ``[0, size[0]]``, ``v`` in
    ``[0, size[1]]``. ``corner_cells`` are the parameter
    boxes ``((u0, u1), (v0, v1))`` that approximate the surface (irregular corners); everything else
    is the limit surface. ``faces``: base faces covered, (a, b) grid; ``corners``: base vertex ids at
    (0,0), (a,0), (a,b), (0,b); ``irregular``: which of them are irregular.
    """
    poles: np.ndarray
    uknots: np.ndarray
    vknots: np.ndarray
    degree: tuple
    size: tuple
    faces: np.ndarray
    corners: tuple
    irregular: tuple
    corner_cells: list = field(default_factory=list)
    level: int = 0
    halfedges: np.ndarray = None       # (a, b) base half-edge grid (bottom edge of each cell)
    boundary_sides: tuple = ()         # sides (0 bottom, 1 right, 2 top, 3 left) on the boundary
    deep_halfedges: np.ndarray = None  # irregular bicubic: the grid in ``PatchSet.deep``

    def mults(self):
        return unique_knots(self.uknots), unique_knots(self.vknots)

    def evaluate(self, u, v, du=0, dv=0):
        """Points (or partial derivatives) at parameter arrays ``u``, ``v`` (same shape)."""
        u = np.asarray(u, dtype=float).ravel()
        v = np.asarray(v, dtype=float).ravel()
        Bu = basis_matrix(self.uknots, self.degree[0], u, du)
        Bv = basis_matrix(self.vknots, self.degree[1], v, dv)
        iu = np.flatnonzero(np.abs(Bu).max(0) > 0) if len(u) else np.zeros(0, dtype=np.int64)
        jv = np.flatnonzero(np.abs(Bv).max(0) > 0) if len(v) else np.zeros(0, dtype=np.int64)
        if not len(iu) or not len(jv):
            return np.zeros((len(u), 3))
        iu, jv = np.arange(iu[0], iu[-1] + 1), np.arange(jv[0], jv[-1] + 1)
        P = self.poles[iu[0]:iu[-1] + 1, jv[0]:jv[-1] + 1]       # only the poles the samples see
        X = (Bu[:, iu] @ P.reshape(len(iu), -1)).reshape(len(u), len(jv), 3)
        return np.einsum("kjc,kj->kc", X, Bv[:, jv])

    def evaluate_grid(self, us, vs, du=0, dv=0):
        Bu = basis_matrix(self.uknots, self.degree[0], us, du)
        Bv = basis_matrix(self.vknots, self.degree[1], vs, dv)
        return np.einsum("ai,ijc,bj->abc", Bu, self.poles, Bv)

    def in_corner_cell(self, u, v):
        u = np.asarray(u, dtype=float)
        v = np.asarray(v, dtype=float)
        out = np.zeros(np.broadcast(u, v).shape, dtype=bool)
        for (u0, u1), (v0, v1) in self.corner_cells:
            out |= (u >= u0 - 1e-12) & (u <= u1 + 1e-12) & (v >= v0 - 1e-12) & (v <= v1 + 1e-12)
        return out


@dataclass
class PatchSet:
    patches: list
    scheme: str
    base_level: int
    depth: int
    base: object                       # the base-level Cage (with points)
    irregular_vertices: np.ndarray     # base vertex ids treated as irregular corners
    notes: list = field(default_factory=list)
    spokes: dict = field(default_factory=dict)   # (vertex, base edge) -> shared spoke pole
    spoke_pairs: list = field(default_factory=list)  # biquadratic: (face, side A, side B)
    deep: object = None                # bicubic: the faces around irregular rectangles, ``depth``
    #                                    levels down (cropped from the base)
    parts: list = None                 # semi-sharp cages: the PatchSet of each local level
    corner_levels: int = 0             # bicubic: local levels below ``depth`` at the corners
    local: object = None               # bicubic: (cage, corner half-edge per corner record) at
    #                                    depth + corner_levels, cropped around the vertices

    @property
    def n_patches(self):
        return len(self.patches)

    def summary(self):
        return (f"{self.scheme}: base level {self.base_level}, {self.base.n_faces} base faces -> "
                f"{len(self.patches)} B-spline patches ({sum(p.poles.shape[0] * p.poles.shape[1] for p in self.patches)} poles), "
                f"{len(self.irregular_vertices)} irregular vertices (depth {self.depth})")


# ---- base level -------------------------------------------------------------------------------
def base_cage(cage, scheme, max_levels=8, semi=True):
    """``(level, Cage)``: ``cage`` refined until all faces are quads and (``semi``) no finite
    sharpness is left."""
    sub = make_subdivider(scheme)
    current, level = cage, 0
    while True:
        if semi:
            s = effective_edge_sharpness(current)
            vs = effective_vertex_sharpness(current)
            semi_left = (np.isfinite(s) & (s > 0)).any() or (np.isfinite(vs) & (vs > 0)).any()
        else:
            semi_left = False
        if current.topology.is_quad and not semi_left:
            return level, current
        if level >= max_levels:
            raise CageError(f"B-spline patches: semi-sharp creases still active after {level} "
                            f"levels; use sharpness 0, >= 10 or below {max_levels}")
        current = sub.refine(current, 1)
        level += 1


class _Classes:
    """Per-vertex and per-corner regularity of a quad cage with only smooth / infinitely sharp edges."""

    def __init__(self, cage):
        t = cage.topology
        self.t = t
        nv = t.n_vertices
        s = effective_edge_sharpness(cage)
        self.sharp = np.isinf(s)
        vs = effective_vertex_sharpness(cage)
        n_sharp = np.bincount(t.edge_vertices[self.sharp].ravel(), minlength=nv)
        bd = t.boundary_vertex_mask
        self.corner_rule = (vs > 0) | (n_sharp >= 3)
        self.crease_rule = ~self.corner_rule & (n_sharp == 2)
        self.interior_regular = ~bd & (n_sharp == 0) & (t.valence == 4) & ~self.corner_rule
        # sector size of every corner (faces between sharp spokes around its vertex)
        self.sector = np.full(t.n_halfedges, -1, dtype=np.int64)
        self.sector_id = np.full(t.n_halfedges, -1, dtype=np.int64)
        r_off, r_he = t.vertex_rings()
        he_edge = t.he_edge
        prev = t.he_prev
        smooth_v = (n_sharp == 0) & ~bd
        counts = np.diff(r_off)
        owner = np.repeat(np.arange(nv), counts)
        self.sector[r_he] = np.where(smooth_v[owner], counts[owner], -1)
        self.sector_id[r_he] = np.where(smooth_v[owner], 0, -1)
        # the other vertices, all at once: corner k of a ring starts a new sector where spoke k
        # (its outgoing edge) or spoke k (the incoming edge of corner k-1) is sharp; on a closed
        # ring without a break between the last and the first corner the last sector wraps
        # around to the first
        sel = ~smooth_v[owner]
        if sel.any():
            corners, own = r_he[sel], owner[sel]
            first = np.r_[True, own[1:] != own[:-1]]
            sh_out = self.sharp[he_edge[corners]]
            sh_in = self.sharp[he_edge[prev[corners]]]
            brk = np.zeros(len(corners), dtype=np.int64)
            brk[1:] = (sh_in[:-1] | sh_out[1:]) & ~first[1:]
            labels = np.cumsum(brk)
            start = np.flatnonzero(first)
            labels -= np.repeat(labels[start], np.diff(np.r_[start, len(corners)]))
            last = np.r_[start[1:], len(corners)] - 1
            wrap = ~bd[own[start]] & ~(sh_in[last] | sh_out[start])
            wl = np.repeat(np.where(wrap, labels[last], -1), np.diff(np.r_[start, len(corners)]))
            labels = np.where(labels == wl, 0, labels)
            key = own * (int(counts.max()) + 1) + labels
            _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
            self.sector[corners] = cnt[inv]
            self.sector_id[corners] = labels
        v_of = t.face_indices
        self.corner_regular = (self.interior_regular[v_of]
                               | (self.crease_rule[v_of] & (self.sector == 2))
                               | (self.corner_rule[v_of] & (self.sector == 1)))


# ---- packing ----------------------------------------------------------------------------------
class _Grid:
    """Walks of a quad topology (base level: general arrays)."""

    def __init__(self, t):
        self.nxt = t.he_next
        self.prv = t.he_prev
        self.twin = t.he_twin
        self.org = t.face_indices
        self.face = t.he_face
        self.edge = t.he_edge
        self._lists = None

    def lists(self, cls):
        """``(twin, next, prev, sharp per half-edge, face)`` as Python lists (walks of strips)."""
        if self._lists is None:
            self._lists = (self.twin.tolist(), self.nxt.tolist(), self.prv.tolist(),
                           cls.sharp[self.edge].tolist(), self.face.tolist())
        return self._lists

    def vertices(self, H):
        A, B = H.shape
        G = np.empty((A + 1, B + 1), dtype=np.int64)
        G[:A, :B] = self.org[H]
        G[A, :B] = self.org[self.nxt[H[A - 1, :]]]
        G[:A, B] = self.org[self.prv[H[:, B - 1]]]
        G[A, B] = self.org[self.nxt[self.nxt[H[A - 1, B - 1]]]]
        return G

    def sides(self, H):
        """Half-edges of the four sides, ccw: bottom (left->right), right (up), top (right->left),
        left (down)."""
        nxt, prv = self.nxt, self.prv
        return (H[:, 0], nxt[H[-1, :]], nxt[nxt[H[::-1, -1]]], prv[H[0, ::-1]])

    def corner_halfedges(self, H):
        """Corner of the rectangle's corner cell at (0,0), (A,0), (A,B), (0,B), each pointing ccw
        along the rectangle's boundary."""
        nxt, prv = self.nxt, self.prv
        return (H[0, 0], nxt[H[-1, 0]], nxt[nxt[H[-1, -1]]], prv[H[0, -1]])


def _step(g, cls, H, direction):
    """H extended by one column/row in ``direction`` (0 +u, 1 +v, 2 -u, 3 -v), or None."""
    twin, nxt, prv = g.twin, g.nxt, g.prv
    if direction == 0:
        e = nxt[H[-1, :]]
    elif direction == 1:
        e = nxt[nxt[H[:, -1]]]
    elif direction == 2:
        e = prv[H[0, :]]
    else:
        e = H[:, 0]
    tw = twin[e]
    if (tw < 0).any() or cls.sharp[g.edge[e]].any():
        return None
    if direction == 0:
        col = nxt[tw]
        return np.concatenate([H, col[None, :]], axis=0)
    if direction == 1:
        row = tw
        return np.concatenate([H, row[:, None]], axis=1)
    if direction == 2:
        col = prv[tw]
        return np.concatenate([col[None, :], H], axis=0)
    row = nxt[nxt[tw]]
    return np.concatenate([row[:, None], H], axis=1)


def _valid(g, cls, H, taken):
    faces = g.face[H]
    if taken[faces].any() or len(np.unique(faces)) != faces.size:
        return False
    G = g.vertices(H)
    if len(np.unique(G)) != G.size:
        return False
    if not cls.interior_regular[G[1:-1, 1:-1]].all():
        return False
    for side in g.sides(H):
        if len(side) < 2:
            continue
        sh = cls.sharp[g.edge[side]]
        a, b = sh[:-1], sh[1:]                 # the two side edges at each side-interior vertex
        corner = side[1:]                      # corner (in the rectangle) at that vertex
        v = g.org[corner]
        ok = (~a & ~b & cls.interior_regular[v]) | (a & b & cls.crease_rule[v]
                                                     & (cls.sector[corner] == 2))
        if not ok.all():
            return False
    return True


def pack(cage, cls=None, holes=None, accept=None, refused=None, gallop=False):
    """Greedy maximal rectangles of faces: a list of (a, b) half-edge grids ``H``.

    accept : optional predicate ``accept(H)`` every rectangle must pass as well (non-uniform
        NURSS: tensor-product knot intervals); faces whose own 1x1 rectangle fails it are left out
        and appended to the list ``refused``.
    gallop : grow each side by as many rows at once as stay valid (long strips along semi-sharp
        creases; ``accept`` is not used then)."""
    t = cage.topology
    cls = cls or _Classes(cage)
    g = _Grid(t)
    taken = np.zeros(t.n_faces, dtype=bool) if holes is None else holes.copy()
    rects = []
    for f in range(t.n_faces):
        if taken[f]:
            continue
        H = np.array([[t.face_offsets[f]]], dtype=np.int64)
        if accept is not None and not accept(H):
            taken[f] = True
            if refused is not None:
                refused.append(f)
            continue
        grown = True
        while grown:
            grown = False
            for d in range(4):
                if gallop:
                    H2 = _gallop(g, cls, H, d, taken)
                    if H2 is not None:
                        H, grown = H2, True
                    continue
                H2 = _step(g, cls, H, d)
                if H2 is not None and _valid(g, cls, H2, taken) and (accept is None or
                                                                      accept(H2)):
                    H = H2
                    grown = True
        taken[g.face[H].ravel()] = True
        rects.append(H)
    return rects


def _walk(g, cls, H, d, taken, limit):
    """Up to ``limit`` rows (columns) beyond side ``d`` of ``H`` that :func:`_step` would add
    one by one, as far as the edges crossed are smooth interior edges and the faces reached are
    free (not ``taken``, not in ``H`` nor reached before): ``H`` grown by them (one
    concatenation), and their count. Plain Python on lists: a row is one or two faces wide."""
    twin, nxt, prv, sharp, face = g.lists(cls)
    seen = set(g.face[H].ravel().tolist())
    last = (H[-1, :] if d == 0 else H[:, -1] if d == 1 else H[0, :] if d == 2 else
            H[:, 0]).tolist()
    rows = []
    if len(last) == 1:                          # a strip one face wide: scalars
        h = last[0]
        tk = taken
        while len(rows) < limit:
            e = nxt[h] if d == 0 else nxt[nxt[h]] if d == 1 else prv[h] if d == 2 else h
            tw = twin[e]
            if tw < 0 or sharp[e]:
                break
            h = nxt[tw] if d == 0 else tw if d == 1 else prv[tw] if d == 2 else nxt[nxt[tw]]
            f = face[h]
            if tk[f] or f in seen:
                break
            seen.add(f)
            rows.append([h])
        last = None
    while last is not None and len(rows) < limit:
        if d == 0:
            e = [nxt[h] for h in last]
        elif d == 1:
            e = [nxt[nxt[h]] for h in last]
        elif d == 2:
            e = [prv[h] for h in last]
        else:
            e = last
        tw = [twin[h] for h in e]
        if min(tw) < 0 or any(sharp[h] for h in e):
            break
        if d == 0:
            new = [nxt[h] for h in tw]
        elif d == 1:
            new = tw
        elif d == 2:
            new = [prv[h] for h in tw]
        else:
            new = [nxt[nxt[h]] for h in tw]
        fl = [face[h] for h in new]
        if any(taken[f] or f in seen for f in fl) or len(set(fl)) != len(fl):
            break
        seen.update(fl)
        rows.append(new)
        last = new
    k = len(rows)
    if not k:
        return H, 0
    R = np.array(rows, dtype=np.int64)         # (k, width)
    if d == 0:
        return np.concatenate([H, R], axis=0), k
    if d == 1:
        return np.concatenate([H, R.T], axis=1), k
    if d == 2:
        return np.concatenate([R[::-1], H], axis=0), k
    return np.concatenate([R.T[:, ::-1], H], axis=1), k


def _prefix(H, H0, d, j):
    """``H0`` (a sub-grid of ``H`` at its side opposite ``d``) grown by the first ``j`` rows of
    ``H`` beyond it in direction ``d``."""
    A, B = H0.shape
    if d == 0:
        return H[:A + j]
    if d == 1:
        return H[:, :B + j]
    if d == 2:
        return H[H.shape[0] - A - j:]
    return H[:, H.shape[1] - B - j:]


def _gallop(g, cls, H, d, taken):
    """``H`` grown in direction ``d`` by as many rows as stay valid, or None: rows are walked in
    chunks of doubling length (:func:`_walk`) while the grown rectangle stays valid, then the
    longest valid prefix of the last chunk is bisected (a sub-rectangle of a valid rectangle is
    valid)."""
    best, cur, chunk = 0, H, 1
    while True:
        full, k = _walk(g, cls, cur, d, taken, chunk)
        if not k:
            break
        if not _valid(g, cls, full, taken):
            lo, hi = best, best + k              # lo valid, hi not
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if _valid(g, cls, _prefix(full, H, d, mid), taken):
                    lo = mid
                else:
                    hi = mid
            best = lo
            break
        best, cur = best + k, full
        if k < chunk:
            break
        chunk *= 2
    if best == 0:
        return None
    return _prefix(full, H, d, best)


def refine_grid(H):
    """The half-edge grid of the same rectangle one Catmull-Clark level down (child ids; in an
    all-quad topology the half-edges of face f are 4f .. 4f+3)."""
    A, B = H.shape
    out = np.empty((2 * A, 2 * B), dtype=np.int64)
    n = _quad_next(H)
    out[0::2, 0::2] = 4 * H
    out[1::2, 0::2] = 4 * n + 3
    out[1::2, 1::2] = 4 * _quad_next(n) + 2
    out[0::2, 1::2] = 4 * _quad_next(_quad_next(n)) + 1
    return out


# ---- poles of one rectangle ---------------------------------------------------------------------
def window(g, sharp, P, H, corner_ok):
    """(A+3, B+3, 3) poles: the rectangle's vertex grid and one ring around it. ``corner_ok[k]``:
    whether corner k is regular (else its outer pole is a placeholder)."""
    A, B = H.shape
    G = g.vertices(H)
    W = np.zeros((A + 3, B + 3, 3))
    W[1:A + 2, 1:B + 2] = P[G]
    twin, nxt, prv, org = g.twin, g.nxt, g.prv, g.org

    def across(side_he):
        tw = twin[side_he]
        sh = sharp[g.edge[side_he]] | (tw < 0)
        tw = np.maximum(tw, 0)
        first = org[nxt[nxt[tw]]]          # across the origin of each side half-edge
        last = org[prv[tw[-1]]]            # across the tip of the last
        return np.concatenate([first, [last]]), np.concatenate([sh, [sh[-1]]])

    bottom, right, top, left = g.sides(H)
    # bottom: vertices G[0..A, 0] -> W[1..A+1, 0]
    ids, sh = across(bottom)
    W[1:A + 2, 0] = np.where(sh[:, None], 2 * W[1:A + 2, 1] - W[1:A + 2, 2], P[ids])
    ids, sh = across(right)                # G[A, 0..B] -> W[A+2, 1..B+1]
    W[A + 2, 1:B + 2] = np.where(sh[:, None], 2 * W[A + 1, 1:B + 2] - W[A, 1:B + 2], P[ids])
    ids, sh = across(top)                  # G[A..0, B] -> W[A+1..1, B+2]
    W[A + 1:0:-1, B + 2] = np.where(sh[:, None], 2 * W[A + 1:0:-1, B + 1] - W[A + 1:0:-1, B],
                                    P[ids])
    ids, sh = across(left)                 # G[0, B..0] -> W[0, B+1..1]
    W[0, B + 1:0:-1] = np.where(sh[:, None], 2 * W[1, B + 1:0:-1] - W[2, B + 1:0:-1], P[ids])
    # corners of the window: (target, reflection across the leaving side, across the arriving side)
    spots = (((0, 0), (0, 1), (0, 2), (1, 0), (2, 0)),
             ((A + 2, 0), (A + 1, 0), (A, 0), (A + 2, 1), (A + 2, 2)),
             ((A + 2, B + 2), (A + 2, B + 1), (A + 2, B), (A + 1, B + 2), (A, B + 2)),
             ((0, B + 2), (1, B + 2), (2, B + 2), (0, B + 1), (0, B)))
    sides = (bottom, right, top, left)
    for k, ch in enumerate(g.corner_halfedges(H)):
        target, a1, a2, b1, b2 = spots[k]
        out_side, in_side = sides[k][0], sides[k - 1][-1]
        if sharp[g.edge[out_side]] or twin[out_side] < 0:
            W[target] = 2 * W[a1] - W[a2]
        elif sharp[g.edge[in_side]] or twin[in_side] < 0:
            W[target] = 2 * W[b1] - W[b2]
        elif corner_ok[k]:
            r = twin[prv[twin[prv[ch]]]]
            W[target] = P[org[nxt[nxt[r]]]]
        else:
            W[target] = P[org[ch]]                 # placeholder: only the corner cell sees it
    return W


# ---- non-uniform cubic NURSS: tensor-product knot intervals -------------------------------------
#
# On a regular quad region whose intervals form a tensor-product grid (every edge of a column
# strip has the same interval), cubic NURSS is the non-uniform bicubic B-spline on the cage net
# whose knot vector is the cumulative sum of the intervals (pole i sits at the middle knot of its
# support; a zero interval is a repeated knot). The limit over a rectangle depends on its window
# (the vertex grid and one ring), on the window edges' intervals and on sigma (SPEC §5) at every
# window vertex for every window edge: sigma / 2 is the interval "one further" along that line
# (valence 4: the spoke straight across), so the knots one step beyond the ring come from the ring
# vertices' sigma. A rectangle is exact when all of these agree with one knot vector per
# direction (:class:`_TensorIntervals`). At a boundary the core applies the 1-D rule along the
# boundary polygon with mirrored intervals across it (a boundary vertex's missing spokes are
# reflections of the present ones, and ``edge-and-corner`` corners mirror the boundary interval),
# which is the tensor-product spline with the mirrored phantom row ``P_-1 = 2 P_0 - P_1`` and
# mirrored intervals ``d_-1 = d_0, d_-2 = d_1``: the same phantom poles as Catmull-Clark.
# Extraordinary corners use the Catmull-Clark machinery, which is NURSS only where every interval
# of the rectangle's window and of the two rings around the vertex is the same value (NURSS with
# equal intervals is Catmull-Clark): elsewhere they are refused. Irregular corners include the
# corners of an open grid under boundary ``edge-only`` (``edge-and-corner`` pins them: regular).

def window_ids(g, sharp, H, corner_ok):
    """(A+3, B+3) vertex ids of :func:`window`: ``-1`` phantom (reflected) poles, ``-2`` the
    placeholder at an irregular corner."""
    A, B = H.shape
    I = np.full((A + 3, B + 3), -1, dtype=np.int64)
    I[1:A + 2, 1:B + 2] = g.vertices(H)
    twin, nxt, prv, org = g.twin, g.nxt, g.prv, g.org

    def across(side_he):
        tw = twin[side_he]
        sh = sharp[g.edge[side_he]] | (tw < 0)
        tw = np.maximum(tw, 0)
        ids = np.concatenate([org[nxt[nxt[tw]]], [org[prv[tw[-1]]]]])
        return np.where(np.concatenate([sh, [sh[-1]]]), -1, ids)

    bottom, right, top, left = g.sides(H)
    I[1:A + 2, 0] = across(bottom)
    I[A + 2, 1:B + 2] = across(right)
    I[A + 1:0:-1, B + 2] = across(top)
    I[0, B + 1:0:-1] = across(left)
    targets = ((0, 0), (A + 2, 0), (A + 2, B + 2), (0, B + 2))
    sides = (bottom, right, top, left)
    for k, ch in enumerate(g.corner_halfedges(H)):
        out_side, in_side = sides[k][0], sides[k - 1][-1]
        if sharp[g.edge[out_side]] or twin[out_side] < 0 or sharp[g.edge[in_side]] or \
                twin[in_side] < 0:
            I[targets[k]] = -1
        elif corner_ok[k]:
            r = twin[prv[twin[prv[ch]]]]
            I[targets[k]] = org[nxt[nxt[r]]]
        else:
            I[targets[k]] = -2
    return I


class _TensorIntervals:
    """Knot intervals and sigma of a non-uniform cubic NURSS quad cage, per rectangle."""

    def __init__(self, cage, cls, g):
        from .schemes.nurss_cubic import _Rules, _corners
        t = cage.topology
        self.t, self.cls, self.g = t, cls, g
        self.d = np.asarray(cage.edge_knot(), dtype=float)
        r = _Rules(t, self.d, _corners(cage))
        self.dh, self.so, self.st = r.dh, r.so, r.st
        self.look = _HeLookup(t)
        self.tol = 1e-9 * max(float(np.abs(self.d).max()), 1e-300)
        self._around = {}

    def _axis(self, I):
        """Extended intervals ``[d_-1, U_0 .. U_{A+1}, d_{A+2}]`` along the first axis of the window
        ids ``I`` (edges between ``I[i, j]`` and ``I[i+1, j]``), or None where they are not one
        knot vector."""
        n = I.shape[0] - 1                          # window edges per row: A + 2
        I0, I1 = I[:-1], I[1:]
        real = (I0 >= 0) & (I1 >= 0)
        h = self.look.find(I0, I1)
        h2 = self.look.find(I1, I0)
        if (real & (h < 0) & (h2 < 0)).any():
            return None
        hh, hb = np.maximum(h, 0), np.maximum(h2, 0)
        d = np.where(h >= 0, self.dh[hh], self.dh[hb])
        s_lo = 0.5 * np.where(h >= 0, self.so[hh], self.st[hb])
        s_hi = 0.5 * np.where(h >= 0, self.st[hh], self.so[hb])
        U = np.full(n, np.nan)
        for i in range(n):
            vals = d[i][real[i]]
            if len(vals):
                if np.ptp(vals) > self.tol:
                    return None
                U[i] = vals.mean()
        if np.isnan(U[1:n - 1]).any():
            return None
        if np.isnan(U[0]):
            U[0] = U[1]                             # phantom column: mirrored
        if np.isnan(U[-1]):
            U[-1] = U[-2]

        def outer(vals, mirror):
            if not len(vals):
                return mirror
            if np.ptp(vals) > self.tol:
                return None
            return float(vals.mean())

        lo = outer(s_lo[0][real[0]], U[2])
        hi = outer(s_hi[-1][real[-1]], U[-3])
        if lo is None or hi is None:
            return None
        ext = np.concatenate([[lo], U, [hi]])
        # sigma / 2 at both ends of every window edge: the interval one further along its line
        ii = np.broadcast_to(np.arange(n)[:, None], real.shape)
        if (np.abs(s_lo - ext[ii]) > self.tol)[real].any() or \
                (np.abs(s_hi - ext[ii + 2]) > self.tol)[real].any():
            return None
        return ext

    def uniform_around(self, v):
        """The single interval of every edge within two rings of vertex ``v`` (None if they
        differ)."""
        if v not in self._around:
            t = self.t
            r_off, r_he = t.vertex_rings()
            fs = np.unique(t.he_face[r_he[r_off[v]:r_off[v + 1]]])
            fs = fs[fs >= 0]
            verts = np.unique(np.concatenate(
                [t.face_indices[t.face_offsets[f]:t.face_offsets[f + 1]] for f in fs]))
            near = np.isin(t.edge_vertices, verts).any(axis=1)
            vals = self.d[near]
            self._around[v] = float(vals[0]) if np.ptp(vals) <= self.tol else None
        return self._around[v]

    def intervals(self, H):
        """``(U, V)`` extended intervals of rectangle ``H``, or None when it is not exact (not a
        tensor-product grid, or not uniform around an irregular corner)."""
        ch = self.g.corner_halfedges(H)
        ok = [bool(self.cls.corner_regular[h]) for h in ch]
        I = window_ids(self.g, self.cls.sharp, H, ok)
        U = self._axis(I)
        V = self._axis(I.T) if U is not None else None
        if V is None:
            return None
        if not all(ok):
            c = U[0]
            if np.ptp(np.concatenate([U, V])) > self.tol or c <= 0:
                return None
            for k in range(4):
                if not ok[k]:
                    a = self.uniform_around(int(self.g.org[ch[k]]))
                    if a is None or abs(a - c) > self.tol:
                        return None
        return U, V

    def accept(self, H):
        return self.intervals(H) is not None


def _nonuniform_clamp(ext):
    """``(knots, C)``: the clamped non-uniform cubic of a window row (``len(ext) - 1`` poles) from
    its extended intervals ``[d_-1, U_0 .., d_{A+2}]``, knots shifted to start at 0."""
    fill = max(float(np.max(ext)), 1e-300)          # the outermost knots are not seen
    diffs = np.concatenate([[fill], ext, [fill]])
    t = np.concatenate([[0.0], np.cumsum(diffs)])
    n = len(ext) - 1                                # poles A + 3
    lo, hi = float(t[3]), float(t[n])
    if hi - lo <= 0:
        raise CageError("B-spline patches: non-uniform cubic NURSS rectangle with zero total knot "
                        "interval (every interval of a strip is zero)")
    tc, C = clamp_matrix(t, DEGREE, lo, hi)
    return tc - lo, C


def _graded(n_cells, scale, depth, lo, hi):
    """Clamped knot vector over ``[0, n_cells * scale]`` (level units): the base knots, and at a
    graded end ``2^-s`` base cells for s = 1..depth, the innermost one double."""
    N = n_cells * scale
    need = {float(scale * k): 1 for k in range(1, n_cells)}
    for end, on in ((0, lo), (1, hi)):
        if not on:
            continue
        for s in range(1, depth + 1):
            x = float(2 ** (depth - s))
            x = x if end == 0 else N - x
            need[x] = max(need.get(x, 0), 2 if s == depth else 1)
    inner = [x for x in sorted(need) for _ in range(need[x])]
    return np.array([0.0] * 4 + inner + [float(N)] * 4)


def _frozen(*arrays):
    for a in arrays:
        if isinstance(a, np.ndarray):
            a.setflags(write=False)
    return arrays


@functools.lru_cache(maxsize=512)
def _reduction(n_level_cells, scale, depth, lo, hi):
    """``(graded knots, M)``: graded clamped poles = ``M @`` (uniform level poles incl. ring).
    Cached (read-only arrays): a cage has few distinct rectangle sizes."""
    return _frozen(*_reduction_uncached(n_level_cells, scale, depth, bool(lo), bool(hi)))


#: uniform clamps longer than this many cells are the short clamp's end rows around an identity
_LONG = 12


def _reduction_uncached(n_level_cells, scale, depth, lo, hi):
    N = n_level_cells
    if N > _LONG and (not (lo or hi) or depth == 0):
        # clamping changes the three poles at each end only (knot insertion at 0 and N)
        t_s, C_s = _reduction_uncached(_LONG, 1, 0, False, False)
        if not np.allclose(C_s[3:-3, 3:-3], np.eye(_LONG - 3), rtol=0, atol=1e-14):
            raise AssertionError("clamp of a uniform cubic is not local")
        # sparse: an identity but for the three end rows (strips of thousands of cells)
        import scipy.sparse as sp
        head, tail = sp.coo_matrix(C_s[:3]), sp.coo_matrix(C_s[-3:])
        mid = np.arange(3, N)
        rows = np.concatenate([head.row, mid, tail.row + N])
        cols = np.concatenate([head.col, mid, tail.col + N - _LONG])
        vals = np.concatenate([head.data, np.ones(len(mid)), tail.data])
        C = sp.csr_matrix((vals, (rows, cols)), shape=(N + 3, N + 3))
        C.data.setflags(write=False)
        return np.concatenate([[0.0] * 4, np.arange(1, N, dtype=float), [float(N)] * 4]), C
    t_uniform = np.arange(-3, N + 4, dtype=float)
    t_c, C = clamp_matrix(t_uniform, DEGREE, 0.0, float(N))
    if not (lo or hi) or depth == 0:
        return t_c, C
    t_g = _graded(N // scale, scale, depth, lo, hi)
    # the finest vector holding both: uniform interior plus the second copies of the double knots
    vals, mults = unique_knots(t_g)
    extra = [x for x, m in zip(vals, mults) if 0 < x < N and m == 2]
    t_f = np.sort(np.concatenate([t_c, extra]))
    ins = insertion_matrix(t_c, t_f, DEGREE)
    T = insertion_matrix(t_g, t_f, DEGREE)
    R = np.linalg.pinv(T)
    return t_g, R @ ins @ C


# ---- knot removal where it is exact ------------------------------------------------------------
#
# Long strips (along semi-sharp creases, refined 8 levels locally) carry one knot span per face
# of their level, though along the crease the surface is often the refinement of a coarser
# spline. Every other interior knot is removed where that is exact (the removed spline inserted
# back gives the poles to rounding), repeatedly: OCCT sews and checks far fewer spans.

#: only patches with at least this many spans along a direction are tried
REMOVE_SPANS = 32


def _basis_in_finer(tau, fine):
    key = (tau, fine)
    hit = _IN_FINER.get(key)
    if hit is None:
        if len(_IN_FINER) > 4096:
            _IN_FINER.clear()
        from scipy.interpolate import BSpline
        f = np.array(fine)
        spans = np.unique(f)
        x = (spans[:-1, None] + np.diff(spans)[:, None] *
             (np.arange(1, 9) / 9.0)[None, :]).ravel()
        target = np.nan_to_num(BSpline.basis_element(np.array(tau), extrapolate=False)(x))
        B = np.stack([np.nan_to_num(BSpline.basis_element(f[i:i + 5], extrapolate=False)(x))
                      for i in range(len(f) - 4)], 1)
        hit = _IN_FINER[key] = np.linalg.lstsq(B, target, rcond=None)[0]
    return hit


_IN_FINER = {}


def _removal_matrix(kf, kc):
    """Sparse ``T`` with (fine poles) = ``T`` (coarse poles), ``kc`` a sub-multiset of ``kf``
    (clamped cubic knot vectors): each coarse basis function inserted locally (one local solve
    per distinct pattern of knots: the uniform interior columns share one)."""
    import scipy.sparse as sp
    lo, hi = kf[0], kf[-1]
    nf, nc = len(kf) - 4, len(kc) - 4
    j = np.arange(nc)
    tau = kc[j[:, None] + np.arange(5)]                     # (nc, 5)
    i0 = np.where(tau[:, 0] == lo, j, np.where(tau[:, 0] == hi, len(kf) - (len(kc) - j),
                                               np.searchsorted(kf, tau[:, 0])))
    i1 = np.searchsorted(kf, tau[:, 4], side="left") + (tau == tau[:, 4:5]).sum(1)
    L = i1 - i0
    k = np.arange(L.max())
    idx = np.minimum(i0[:, None] + k, len(kf) - 1)
    local = np.where(k < L[:, None], kf[idx] - tau[:, :1], -1.0)
    keys = np.concatenate([tau - tau[:, :1], local, L[:, None]], 1)
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = inv.ravel()
    coef = []
    for u in uniq:
        n_loc = int(u[-1])
        coef.append(_basis_in_finer(tuple(u[:5].tolist()), tuple(u[5:5 + n_loc].tolist())))
    counts = L - 4
    rows = np.repeat(i0, counts) + (np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts,
                                                                        counts))
    cols = np.repeat(j, counts)
    vals = np.concatenate([coef[i] for i in inv])
    return sp.csr_matrix((vals, (rows, cols)), shape=(nf, nc))


def _remove_knots_axis(knots, poles, axis, tol):
    """``(knots, poles)`` with every other interior knot removed along ``axis`` while exact."""
    import scipy.sparse.linalg as spl
    P = np.moveaxis(poles, axis, 0)
    shape = P.shape
    F = P.reshape(shape[0], -1)
    t = np.asarray(knots, dtype=float)
    while True:
        inner = t[4:-4]
        if len(inner) < REMOVE_SPANS // 2:
            break
        done = False
        for r in (1, 0):
            kc = np.sort(np.concatenate([t[:4], inner[(1 - r)::2], t[-4:]]))
            T = _removal_matrix(t, kc)
            A = (T.T @ T).tocsc()
            C = spl.spsolve(A, T.T @ F)
            C = C.reshape(-1, F.shape[1]) if C.ndim == 1 else C
            if np.abs(T @ C - F).max() <= tol:
                t, F, done = kc, np.asarray(C), True
                break
        if not done:
            break
    out = F.reshape((len(t) - 4,) + shape[1:])
    return t, np.ascontiguousarray(np.moveaxis(out, 0, axis))


def remove_knots(patch, tol_rel=1e-12):
    """Knots of a regular (not graded) ``patch`` removed where exact (see the comment above)."""
    if any(patch.irregular) or patch.corner_cells:
        return patch
    tol = tol_rel * max(float(np.abs(patch.poles).max()), 1e-300)
    if len(patch.uknots) - 7 >= REMOVE_SPANS:
        patch.uknots, patch.poles = _remove_knots_axis(patch.uknots, patch.poles, 0, tol)
    if len(patch.vknots) - 7 >= REMOVE_SPANS:
        patch.vknots, patch.poles = _remove_knots_axis(patch.vknots, patch.poles, 1, tol)
    return patch


def _apply2(Mu, W, Mv):
    """``Mu W Mv^T`` on a (a, b, 3) pole grid (two matrix products, not one 5-index einsum; long
    strips' matrices are sparse: :func:`_reduction_uncached`)."""
    a, b = W.shape[:2]
    X = _matmul(Mu, W.reshape(a, -1)).reshape(-1, b, 3)     # (i, b, 3)
    i = X.shape[0]
    Y = _matmul(Mv, X.transpose(1, 0, 2).reshape(b, -1)).reshape(-1, i, 3)
    return np.ascontiguousarray(Y.transpose(1, 0, 2))


def _matmul(M, X):
    return np.asarray(M @ X)


def _limit(sub, cage):
    L, T1, T2 = sub.limit_masks(cage)
    p = cage.points
    pos = L @ p
    n = np.cross(T1 @ p, T2 @ p)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    return pos, n


#: pole offsets of corner k: (corner, spoke along the leaving side, spoke along the arriving side,
#: twist)
_CORNER_POLES = (((0, 0), (1, 0), (0, 1), (1, 1)),
                 ((-1, 0), (-1, 1), (-2, 0), (-2, 1)),
                 ((-1, -1), (-2, -1), (-1, -2), (-2, -2)),
                 ((0, -1), (0, -2), (1, -1), (1, -2)))


#: default local levels of the corner cells below ``depth`` (see :func:`_grade_corners`)
CORNER_LEVELS = 8


def extract_patches(cage, scheme="catmull-clark", depth=3, pack_faces=True, progress=None,
                    corner_levels=None):
    """B-spline patches of the limit surface of ``cage`` (see the module docstring).

    depth : levels below the base level at which irregular corners are cut off (their corner
        cell is ``2^-depth`` of a base face; the G1 defect shrinks with it).
    pack_faces : merge rectangles of faces into one patch each (else one patch per base face).
    progress : ``progress(done, total)`` over the patches (cubic schemes), may raise to stop.
    corner_levels : bicubic: the corner cells are graded this many levels further, locally
        (:func:`_grade_corners`; default :data:`CORNER_LEVELS`): the approximated cell is
        ``2^-(depth + corner_levels)`` of a base face.
    """
    scheme_key = str(scheme).strip().lower().replace("_", "-")
    if scheme_key in ("doo-sabin", "nurss-quadratic"):
        return extract_patches_quadratic(cage, scheme_key, depth, pack_faces)
    if scheme_key not in ("catmull-clark", "nurss-cubic"):
        raise CageError(f"B-spline patches: scheme {scheme!r} is not supported (catmull-clark, "
                        f"nurss-cubic, doo-sabin, nurss-quadratic)")
    nonuniform = False
    if scheme_key == "nurss-cubic":
        k = cage.edge_knot()
        nonuniform = not np.allclose(k, k[0], rtol=0, atol=1e-12 * max(abs(k).max(), 1e-300))
        if nonuniform and (np.any(np.asarray(cage.edge_sharpness) > 0) or
                           np.any(np.asarray(cage.vertex_sharpness) > 0)):
            raise CageError("B-spline patches: non-uniform cubic NURSS ignores edge and vertex "
                            "sharpness (zero knot intervals make its creases); clear it")
        scheme_key = "catmull-clark"
    depth = int(depth)
    if depth < 1:
        raise CageError("B-spline patches: depth must be >= 1")
    cl = CORNER_LEVELS if corner_levels is None else int(corner_levels)
    if not 0 <= cl <= 24:
        raise CageError(f"B-spline patches: corner_levels must be 0..24, got {corner_levels!r}")
    sub = make_subdivider(scheme_key)
    if nonuniform:
        k0, base = 0, cage
        if not cage.topology.is_quad:
            k0, base = 1, make_subdivider("nurss-cubic").refine(cage, 1)
    else:
        k0, base = base_cage(cage, scheme_key, semi=False)
        if len(undecayed_vertices(base)):
            return _semi_sharp_patches(cage, scheme, sub, k0, base, depth, pack_faces, cl)
    return _cubic_patches(cage, scheme, sub, k0, base, depth, pack_faces, nonuniform,
                          progress=progress, corner_levels=cl)


def _cubic_patches(cage, scheme, sub, k0, base, depth, pack_faces, nonuniform, only=None,
                   progress=None, corner_levels=0):
    """:func:`extract_patches` on a quad ``base`` (level ``k0``) with no finite sharpness at the
    corners of its faces; ``only``: a mask of the faces to convert (the others are left out)."""
    cls = _Classes(base)
    t = base.topology
    g = _Grid(t)
    holes = effective_holes(base)
    if only is not None:
        holes = holes | ~only
    tensor = _TensorIntervals(base, cls, g) if nonuniform else None
    refused = []
    if pack_faces:
        rects = pack(base, cls, holes, accept=tensor.accept if tensor else None, refused=refused,
                     gallop=only is not None and tensor is None)
    else:
        # one 1 x 1 half-edge grid per visible face
        rects = list(t.face_offsets[:-1][~holes].astype(np.int64).reshape(-1, 1, 1))
        if tensor:
            refused = [int(g.face[H[0, 0]]) for H in rects if not tensor.accept(H)]
    if refused:
        faces = refused if k0 == 0 else sorted({int(f) for f in cage.topology.he_face[refused]})
        raise CageError(
            "B-spline patches: non-uniform cubic NURSS is a bicubic B-spline only where the knot "
            "intervals form a tensor-product grid (equal intervals across every row / column "
            "strip, up to one ring beyond the face) and, at extraordinary or irregular vertices, "
            "where every interval within two rings is the same; not so at cage faces "
            f"{', '.join(map(str, faces[:16]))}{' ...' if len(faces) > 16 else ''} "
            f"({len(faces)} faces)")
    rects = [piece for H in rects for piece in _split_irregular(g, cls, H)]
    irregular_rect = [not all(cls.corner_regular[h] for h in g.corner_halfedges(H)) for H in rects]
    deep = None
    if any(irregular_rect):
        # only the irregular rectangles go deeper: their windows' faces are cropped (the crop's
        # boundary never reaches a window) and refined ``depth`` levels
        irr_faces = np.unique(np.concatenate([g.face[H].ravel() for H, irr in
                                              zip(rects, irregular_rect) if irr]))
        crop_cage, _, crop_faces = ring_crop(
            base, np.unique(t.face_indices[np.isin(t.he_face, irr_faces)]), with_faces=True)
        crop_off = crop_cage.topology.face_offsets

        def to_crop(H):
            f = g.face[H]
            return crop_off[np.searchsorted(crop_faces, f)] + (H - t.face_offsets[f])

        deep = sub.refine(crop_cage, depth)
        gd = _Grid(deep.topology)
        sharp_d = np.isinf(effective_edge_sharpness(deep))
    sharp_b = cls.sharp
    limit_pos, limit_nrm = _limit(sub, base)
    patches, records, corner_he = [], [], []
    scale = 2 ** depth
    for i, (H, irr) in enumerate(zip(rects, irregular_rect)):
        if progress is not None and i % 16 == 0:
            progress(i, len(rects))
        a, b = H.shape
        ch = g.corner_halfedges(H)
        ok = [bool(cls.corner_regular[h]) for h in ch]
        corners = tuple(int(g.org[h]) for h in ch)
        if irr:
            Hd = to_crop(H)
            for _ in range(depth):
                Hd = refine_grid(Hd)
            W = window(gd, sharp_d, deep.points, Hd, ok)
            lo_u = not (ok[0] and ok[3])
            hi_u = not (ok[1] and ok[2])
            lo_v = not (ok[0] and ok[1])
            hi_v = not (ok[3] and ok[2])
            tu, Mu = _reduction(a * scale, scale, depth, lo_u, hi_u)
            tv, Mv = _reduction(b * scale, scale, depth, lo_v, hi_v)
            tu, tv = tu / scale, tv / scale
        elif tensor is not None:
            W = window(g, sharp_b, base.points, H, ok)
            U, V = tensor.intervals(H)
            tu, Mu = _nonuniform_clamp(U)
            tv, Mv = _nonuniform_clamp(V)
        else:
            W = window(g, sharp_b, base.points, H, ok)
            tu, Mu = _reduction(a, 1, 0, False, False)
            tv, Mv = _reduction(b, 1, 0, False, False)
        Q = _apply2(Mu, W, Mv)
        h = 1.0 / scale
        cells = []
        boxes = (((0, h), (0, h)), ((a - h, a), (0, h)), ((a - h, a), (b - h, b)),
                 ((0, h), (b - h, b)))
        for k in range(4):
            if not ok[k]:
                cells.append(boxes[k])
        size = (a, b) if (irr or tensor is None) else (float(tu[-1]), float(tv[-1]))
        if tensor is not None and not irr:
            sc = max(float(np.abs(Q).max()), 1e-300)
            tu, Q = _drop_excess_knots(tu, Q, DEGREE, 0, sc)
            tv, Q = _drop_excess_knots(tv, Q, DEGREE, 1, sc)
        patch = Patch(poles=Q, uknots=tu, vknots=tv, degree=(DEGREE, DEGREE), size=size,
                      faces=g.face[H], corners=corners, irregular=tuple(not x for x in ok),
                      corner_cells=cells, level=k0 + (depth if irr else 0), halfedges=H,
                      deep_halfedges=Hd if irr else None)
        patches.append(patch)
        if irr:
            sides = g.sides(H)
            for k in range(4):
                if ok[k]:
                    continue
                out_e = int(g.edge[sides[k][0]])
                in_e = int(g.edge[sides[k - 1][-1]])
                records.append((len(patches) - 1, k, corners[k], int(cls.sector_id[ch[k]]),
                                out_e, in_e))
                corner_he.append(int(gd.corner_halfedges(Hd)[k]))
    local = None
    if records and corner_levels > 0:
        local = _grade_corners(sub, patches, records, deep, np.array(corner_he), depth,
                               corner_levels)
    spokes = _fix_corners(patches, records, limit_pos, limit_nrm, sharp_b, cls.corner_rule)
    if tensor is None:
        for patch in patches:
            remove_knots(patch)
    irregular = np.unique([r[2] for r in records]).astype(np.int64) if records else \
        np.zeros(0, dtype=np.int64)
    return PatchSet(patches=patches, scheme=str(scheme), base_level=k0, depth=depth, base=base,
                    irregular_vertices=irregular, spokes=spokes, deep=deep,
                    corner_levels=corner_levels if local is not None else 0, local=local)


# ---- semi-sharp creases: local refinement ---------------------------------------------------------
#
# The surface over a quad face depends on the rules at its four corners only (its children's
# windows use the vertex points of its corners, the edge points of the edges at them and face
# points): a face none of whose corners has a finite sharpness left (on the vertex or an edge at
# it) is converted at its level like any face. The others ("live" faces) are refined on, locally:
# their face rings are cropped (:func:`~.schemes._true_limit.ring_crop`; the crop's own boundary
# never reaches a child's window) and refined one level; their children that are no longer live
# are converted at that level, the live ones go on, until every sharpness has decayed. The work
# and the patch count grow with the length of the semi-sharp features and their sharpness
# (a band of faces per level along each one), not with the cage; every patch is exact as before
# (corner cells at irregular corners).

#: at most this many local levels below the base (sharpness >= 10 is infinite)
MAX_SEMI_LEVELS = 10


def _live_faces(cage, among=None):
    """Mask of the faces (of ``among``) with a corner where a finite sharpness is left, grown by
    every face around an irregular vertex that a live face touches: the corner cells around one
    vertex share their spoke poles, so they are made at one level."""
    t = cage.topology
    live_v = np.zeros(t.n_vertices, dtype=bool)
    live_v[undecayed_vertices(cage)] = True
    live = np.bincount(t.he_face, weights=live_v[t.face_indices], minlength=t.n_faces) > 0
    if among is not None:
        live &= among
    if not live.any():
        return live
    irregular = np.zeros(t.n_vertices, dtype=bool)
    irregular[t.face_indices[~_Classes(cage).corner_regular]] = True
    while True:
        touched = np.zeros(t.n_vertices, dtype=bool)
        touched[t.face_indices[live[t.he_face]]] = True
        grow = np.bincount(t.he_face, weights=(touched & irregular)[t.face_indices],
                           minlength=t.n_faces) > 0
        if among is not None:
            grow &= among
        if not (grow & ~live).any():
            return live
        live |= grow


def _semi_sharp_patches(cage, scheme, sub, k0, base, depth, pack_faces, corner_levels=0):
    live = _live_faces(base)
    parts = [_cubic_patches(cage, scheme, sub, k0, base, depth, pack_faces, False, only=~live,
                            corner_levels=corner_levels)]
    current, level = base, k0
    while live.any():
        if level - k0 >= MAX_SEMI_LEVELS:
            raise CageError(f"B-spline patches: semi-sharp creases still active after "
                            f"{MAX_SEMI_LEVELS} local levels")
        t = current.topology
        lf = np.flatnonzero(live)
        corners = np.unique(t.face_indices[np.isin(t.he_face, lf)])
        crop_cage, _, faces = ring_crop(current, corners, with_faces=True)
        child = sub.refine(crop_cage, 1)
        level += 1
        pos = np.searchsorted(faces, lf)                     # live faces in the crop
        kids = np.zeros(child.n_faces, dtype=bool)
        kids[(4 * pos[:, None] + np.arange(4)).ravel()] = True   # children of a quad: 4f .. 4f+3
        live = _live_faces(child, among=kids)
        done = kids & ~live
        if done.any():
            # converted in a crop of their windows (the crop's boundary never reaches one)
            df = np.flatnonzero(done)
            dt = child.topology
            part_cage, _, part_faces = ring_crop(
                child, np.unique(dt.face_indices[np.isin(dt.he_face, df)]), with_faces=True)
            only = np.zeros(part_cage.n_faces, dtype=bool)
            only[np.searchsorted(part_faces, df)] = True
            parts.append(_cubic_patches(cage, scheme, sub, level, part_cage, depth, pack_faces,
                                        False, only=only, corner_levels=corner_levels))
        current = child
    main = parts[0]
    patches = [p for ps in parts for p in ps.patches]
    irregular = np.concatenate([ps.irregular_vertices for ps in parts]) if parts else \
        np.zeros(0, dtype=np.int64)
    return PatchSet(patches=patches, scheme=str(scheme), base_level=k0, depth=depth,
                    base=main.base, irregular_vertices=irregular, spokes=main.spokes,
                    deep=main.deep, parts=parts,
                    notes=[f"semi-sharp features refined locally to level {level}"])


_SPLIT = 8


def _split_irregular(g, cls, H):
    """A rectangle with an irregular corner and more than ``_SPLIT`` cells along a side split into
    a one-cell strip at each irregular end and the regular rest, so that the graded reductions
    (a pseudo-inverse of ``2^depth`` times the side) stay small (long strips along semi-sharp
    creases)."""
    ok = [bool(cls.corner_regular[h]) for h in g.corner_halfedges(H)]
    if all(ok):
        return [H]
    A, B = H.shape
    if A > _SPLIT:
        lo, hi = not (ok[0] and ok[3]), not (ok[1] and ok[2])
        cuts = [0] + ([1] if lo else []) + ([A - 1] if hi else []) + [A]
        if len(cuts) > 2:
            return [p for i, j in zip(cuts[:-1], cuts[1:]) for p in _split_irregular(g, cls, H[i:j])]
    if B > _SPLIT:
        lo, hi = not (ok[0] and ok[1]), not (ok[3] and ok[2])
        cuts = [0] + ([1] if lo else []) + ([B - 1] if hi else []) + [B]
        if len(cuts) > 2:
            return [p for i, j in zip(cuts[:-1], cuts[1:])
                    for p in _split_irregular(g, cls, H[:, i:j])]
    return [H]


# ---- graded corner cells --------------------------------------------------------------------
#
# The corner cell of size h = 2^-depth (a base face's) at an irregular vertex is the exact surface
# but for its own corner cell one level down, recursively (the three cells of the next level that
# do not touch the vertex are uniform bicubics of that level's net): grading the patch's knots
# further towards the vertex (2^-s for s = depth+1 .. depth+m, the innermost double) keeps every
# cell exact but the innermost one, of size 2^-(depth+m). The error of a corner cell shrinks like
# the subdominant eigenvalue per level (lambda = 0.41 at valence 3, 0.55 at 5, 0.61 at a boundary
# vertex of six faces), so the depth the rectangles are refined to uniformly (cost 4^depth) is
# not the way there: below ``depth`` only the rings of the vertices are refined, one level at a
# time (:func:`_corner_nets`: the 5 x 5 net of the vertex's quadrant at each level, cropped to the
# two-ring of the vertices every level, constant work per level), and the poles of the graded
# patch near the corner are solved from that composite surface (:func:`_grade_corners`): the
# poles whose support reaches beyond the corner cell keep their values from knot insertion (they
# are fixed by the exact cells outside), those inside it follow by least squares on samples of the
# composite (four per knot span: exact, as the composite lies in the graded spline space).

def _ring2_crop(cage, vertices):
    """Crop of the faces within two rings of ``vertices`` (the faces of their one-ring
    vertices): ``(cage, vertex ids, face ids)``."""
    from .schemes._true_limit import _ring_faces
    t = cage.topology
    f1 = _ring_faces(t, vertices)
    one = np.unique(t.face_indices[np.isin(t.he_face, f1)])
    return ring_crop(cage, one, with_faces=True)


def _to_crop(t, faces, he):
    """Half-edges ``he`` of the all-quad topology ``t`` in a crop of its faces ``faces``."""
    return 4 * np.searchsorted(faces, he // 4) + he % 4


def _window_batch(g, sharp, P, H, corner_ok):
    """:func:`window` of a batch of same-shape grids ``H`` (n, A, B): (n, A+3, B+3, 3)."""
    n, A, B = H.shape
    twin, nxt, prv, org, edge = g.twin, g.nxt, g.prv, g.org, g.edge
    G = np.empty((n, A + 1, B + 1), dtype=np.int64)
    G[:, :A, :B] = org[H]
    G[:, A, :B] = org[nxt[H[:, A - 1, :]]]
    G[:, :A, B] = org[prv[H[:, :, B - 1]]]
    G[:, A, B] = org[nxt[nxt[H[:, A - 1, B - 1]]]]
    W = np.zeros((n, A + 3, B + 3, 3))
    W[:, 1:A + 2, 1:B + 2] = P[G]

    def across(side_he):
        tw = twin[side_he]
        sh = sharp[edge[side_he]] | (tw < 0)
        tw = np.maximum(tw, 0)
        ids = np.concatenate([org[nxt[nxt[tw]]], org[prv[tw[:, -1]]][:, None]], 1)
        return ids, np.concatenate([sh, sh[:, -1:]], 1)[..., None]

    bottom, right = H[:, :, 0], nxt[H[:, -1, :]]
    top, left = nxt[nxt[H[:, ::-1, -1]]], prv[H[:, 0, ::-1]]
    ids, sh = across(bottom)
    W[:, 1:A + 2, 0] = np.where(sh, 2 * W[:, 1:A + 2, 1] - W[:, 1:A + 2, 2], P[ids])
    ids, sh = across(right)
    W[:, A + 2, 1:B + 2] = np.where(sh, 2 * W[:, A + 1, 1:B + 2] - W[:, A, 1:B + 2], P[ids])
    ids, sh = across(top)
    W[:, A + 1:0:-1, B + 2] = np.where(sh, 2 * W[:, A + 1:0:-1, B + 1] - W[:, A + 1:0:-1, B],
                                       P[ids])
    ids, sh = across(left)
    W[:, 0, B + 1:0:-1] = np.where(sh, 2 * W[:, 1, B + 1:0:-1] - W[:, 2, B + 1:0:-1], P[ids])
    spots = (((0, 0), (0, 1), (0, 2), (1, 0), (2, 0)),
             ((A + 2, 0), (A + 1, 0), (A, 0), (A + 2, 1), (A + 2, 2)),
             ((A + 2, B + 2), (A + 2, B + 1), (A + 2, B), (A + 1, B + 2), (A, B + 2)),
             ((0, B + 2), (1, B + 2), (2, B + 2), (0, B + 1), (0, B)))
    sides = (bottom, right, top, left)
    chs = (H[:, 0, 0], nxt[H[:, -1, 0]], nxt[nxt[H[:, -1, -1]]], prv[H[:, 0, -1]])
    for k, ch in enumerate(chs):
        (ti, tj), a1, a2, b1, b2 = spots[k]
        out_side, in_side = sides[k][:, 0], sides[k - 1][:, -1]
        c_out = (sharp[edge[out_side]] | (twin[out_side] < 0))[:, None]
        c_in = (sharp[edge[in_side]] | (twin[in_side] < 0))[:, None]
        if corner_ok[k]:
            r = np.maximum(twin[prv[np.maximum(twin[prv[ch]], 0)]], 0)
            other = P[org[nxt[nxt[r]]]]
        else:
            other = P[org[ch]]                    # placeholder: only the corner cell sees it
        W[:, ti, tj] = np.where(c_out, 2 * W[:, a1[0], a1[1]] - W[:, a2[0], a2[1]],
                                np.where(c_in, 2 * W[:, b1[0], b1[1]] - W[:, b2[0], b2[1]],
                                         other))
    return W


def _corner_nets(sub, deep, he, m):
    """The 5 x 5 pole nets (indices -1 .. 3 along the corner half-edge ``he[i]`` and along the
    other side of its face, the vertex at (0, 0), a placeholder at (-1, -1)) of each corner at
    levels 1 .. m below ``deep``: ``(nets (m, n, 5, 5, 3), cage at level m, he at level m)``."""
    cur, h = deep, np.asarray(he, dtype=np.int64)
    nets = np.empty((m, len(h), 5, 5, 3))
    ok = [False, True, True, True]
    for level in range(m):
        evs = np.unique(cur.topology.face_indices[h])
        crop_cage, _, faces = _ring2_crop(cur, evs)
        h = _to_crop(cur.topology, faces, h)
        cur = sub.refine(crop_cage, 1)
        g = _Grid(cur.topology)
        sharp = np.isinf(effective_edge_sharpness(cur))
        H = refine_grid(h[:, None]).reshape(len(h), 2, 2)
        nets[level] = _window_batch(g, sharp, cur.points, H, ok)
        h = 4 * h                                # the child at the corner, same direction
    return nets, cur, h


def _bspline_basis(f):
    """Uniform cubic B-spline basis (n, 4) at fractions ``f``."""
    f = np.asarray(f, dtype=float)
    g = 1.0 - f
    return np.stack([g ** 3, 3 * f ** 3 - 6 * f ** 2 + 4, -3 * f ** 3 + 3 * f ** 2 + 3 * f + 1,
                     f ** 3], -1) / 6.0


def _composite(nets, s, t):
    """The corner surfaces at quadrant parameters ``(s, t)`` in ``[0, 1]^2`` (units of the corner
    cell at ``depth``) from the nets of :func:`_corner_nets` ((m, n, 5, 5, 3)): (n, len(s), 3).
    One sparse product: each sample is a uniform bicubic of the net of its level (16 poles)."""
    import scipy.sparse as sp
    m, n = nets.shape[:2]
    top = np.maximum(s, t)
    lev = np.clip(np.floor(-np.log2(np.maximum(top, 1e-300))).astype(np.int64) + 1, 1, m)
    scale = 2.0 ** lev
    x, y = s * scale, t * scale
    ix = np.minimum(np.floor(x), 1).astype(np.int64)
    iy = np.minimum(np.floor(y), 1).astype(np.int64)
    bx, by = _bspline_basis(x - ix), _bspline_basis(y - iy)
    a = np.arange(4)
    cols = ((lev - 1)[:, None, None] * 25 + (ix[:, None, None] + a[None, :, None]) * 5
            + (iy[:, None, None] + a[None, None, :]))
    vals = bx[:, :, None] * by[:, None, :]
    rows = np.repeat(np.arange(len(s)), 16)
    Wt = sp.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(len(s), m * 25))
    X = Wt @ nets.transpose(0, 2, 3, 1, 4).reshape(m * 25, n * 3)
    return np.ascontiguousarray(X.reshape(len(s), n, 3).transpose(1, 0, 2))


def _finer_knots(t, lo, hi, depth, m):
    """Knot vector ``t`` (graded to ``depth`` at the flagged ends) with the knots ``2^-s``,
    s = depth+1 .. depth+m (the innermost double) added at those ends."""
    size = float(t[-1])
    add = []
    for end, on in ((0, lo), (1, hi)):
        if not on:
            continue
        xs = [2.0 ** -s for s in range(depth + 1, depth + m + 1)] + [2.0 ** -(depth + m)]
        add += xs if end == 0 else [size - x for x in xs]
    return np.sort(np.concatenate([t, add]))


@functools.lru_cache(maxsize=256)
def _insertion_cached(coarse, fine):
    return _frozen(insertion_matrix(np.array(coarse), np.array(fine), DEGREE))[0]


@functools.lru_cache(maxsize=256)
def _corner_basis(knots, at, h, x):
    """Basis of ``knots`` at the corner samples ``x`` (units of ``h``, from the end ``at``):
    ``(block, active, B[:, active], pinv(B[:, block]))``: the functions inside the corner cell,
    those reaching into it, their values, and the block's least-squares solver."""
    t = np.array(knots)
    xs = np.array(x)
    n = len(t) - DEGREE - 1
    idx = np.arange(n)
    if at == 0.0:
        inside = t[idx + DEGREE + 1] <= h + 1e-12
        touch = t[idx] < h - 1e-12
        u = h * xs
    else:
        inside = t[idx] >= at - h - 1e-12
        touch = t[idx + DEGREE + 1] > at - h + 1e-12
        u = at - h * xs[::-1]
    B = basis_matrix(t, DEGREE, u)
    block, active = np.flatnonzero(inside), np.flatnonzero(touch)
    return _frozen(block, np.isin(active, block), B[:, active], np.linalg.pinv(B[:, block]),
                   active)


def _quadrant_grid(t, c):
    """The 3 x 3 vertex grid of the quadrant of corner half-edge ``c`` (the vertex at (0, 0),
    along ``c`` first, then across): the corner's face and its three neighbours there."""
    nxt, prv, twin, org = t.he_next, t.he_prev, t.he_twin, t.face_indices
    G = np.empty((3, 3), dtype=np.int64)
    G[0, 0], G[1, 0], G[1, 1], G[0, 1] = org[c], org[nxt[c]], org[nxt[nxt[c]]], org[prv[c]]
    G[2, :], G[:, 2] = -1, -1                       # -1: no face there (a boundary)
    t1 = twin[nxt[c]]
    t2 = twin[nxt[nxt[c]]]
    if t1 >= 0:
        G[2, 0], G[2, 1] = org[nxt[nxt[t1]]], org[prv[t1]]
        t3 = twin[prv[t1]]
        if t3 >= 0:
            G[2, 2], G[1, 2] = org[nxt[nxt[t3]]], org[prv[t3]]
    if t2 >= 0:
        G[1, 2], G[0, 2] = org[nxt[nxt[t2]]], org[prv[t2]]
        t4 = twin[nxt[t2]]
        if t4 >= 0:
            G[2, 2] = org[nxt[nxt[t4]]]
    return G


def _sector_planes(sub, deep, corner_he, keys):
    """Exact one-sided tangent planes of the sectors of the corners ``corner_he`` (half-edges of
    ``deep``, keyed ``keys``): ``{key: unit normal}``.

    The two-ring of a vertex one level down depends only on its two-ring now (the quadrant grids
    of its corners), through the local subdivision matrix ``S`` (from the core's own refinement of
    a crop). Near the vertex a sector's points are ``L + sum_i lambda_i^l r_i (w_i . x)``: its
    tangent plane is spanned by the directions ``w_i . x`` of the leading eigenvalues whose right
    eigenvectors do not vanish on the sector (grouped by modulus; a crease's tangent and each
    side's own cross mode) -- exact, where the crease masks (Biermann et al.'s, made for other
    rules) and plane fits are not."""
    out = {}
    t = deep.topology
    evs = t.face_indices[corner_he]
    for v in np.unique(evs):
        mine = np.flatnonzero(evs == v)
        crop_cage, _, faces = _ring2_crop(deep, [v])
        ct = crop_cage.topology
        cls = _Classes(crop_cage)
        hs = _to_crop(t, faces, np.asarray(corner_he)[mine])
        r_off, r_he = ct.vertex_rings()
        vc = int(ct.face_indices[hs[0]])
        ring = r_he[r_off[vc]:r_off[vc + 1]]
        plan = sub.plan(crop_cage, 1)
        M = plan.matrix().tocsr()
        grids_p = [_quadrant_grid(ct, c) for c in ring]
        grids_c = [_quadrant_grid(plan.result.topology, 4 * c) for c in ring]
        slots = np.concatenate([gp.ravel() for gp in grids_p])
        cslots = np.concatenate([gc.ravel() for gc in grids_c])
        there = slots >= 0
        slots, cslots = slots[there], cslots[there]
        ids, first = np.unique(slots, return_index=True)
        order = np.argsort(first)
        ids_p = ids[order]
        pos = {int(x): i for i, x in enumerate(ids_p)}
        ids_c = np.empty_like(ids_p)
        for x, y in zip(slots, cslots):
            ids_c[pos[int(x)]] = y
        S = M[ids_c].toarray()
        if np.abs(np.delete(S, ids_p, axis=1)).max(initial=0.0) > 1e-12:
            continue                                 # the two-ring is not closed: leave it
        S = S[:, ids_p]
        lam, R = np.linalg.eig(S)
        Wl = np.linalg.inv(R)
        d = Wl @ crop_cage.points[ids_p]             # (modes, 3), complex
        mods = np.abs(lam)
        order = np.argsort(-mods)
        for hi, key in zip(hs, [keys[i] for i in mine]):
            sec = cls.sector_id[hi]
            corners_q = [i for i, c in enumerate(ring) if cls.sector_id[c] == sec]
            rows = sorted({pos[int(x)] for i in corners_q for x in grids_p[i].ravel()
                           if x >= 0} - {pos[vc]})
            # each point's leading direction: its first eigen-group (by modulus) that does not
            # vanish there (interior points: the sector's cross mode; crease points: the crease
            # tangent); the plane through them all
            groups, k = [], 1 if abs(mods[order[0]] - 1.0) < 1e-9 else 0
            while k < len(order):
                grp = order[k:][np.abs(mods[order[k:]] - mods[order[k]]) <= 1e-7 *
                                max(mods[order[k]], 1e-300)]
                groups.append(grp)
                k += len(grp)
            lead = np.full((len(rows), 3), np.nan)
            for grp in groups:
                C = np.real(R[np.ix_(rows, grp)] @ d[grp])
                size_g = np.linalg.norm(C, axis=1)
                new = np.isnan(lead[:, 0]) & (size_g > 1e-9 * max(size_g.max(), 1e-300)) & \
                    (size_g > 1e-12 * max(np.abs(d).max(), 1e-300))
                lead[new] = C[new] / size_g[new, None]
                if not np.isnan(lead[:, 0]).any():
                    break
            lead = lead[~np.isnan(lead[:, 0])]
            if len(lead) < 2:
                continue
            _, sv, vt = np.linalg.svd(lead, full_matrices=True)
            if len(sv) < 2 or sv[1] < 1e-6 * sv[0]:
                continue
            out[key] = vt[2]
    return out


def one_sided_normals(cage):
    """Catmull-Clark limit normals per face corner (``(n_halfedges, 3)``, corner ``h`` of
    ``topology.face_indices``): at vertices with infinitely sharp edges or on the boundary each
    corner gets the exact tangent plane of *its* sector (the side of the crease it lies on:
    :func:`_sector_planes`, from the local subdivision matrix), elsewhere the limit normal of
    the vertex. The core's own ``normals`` at a crease are the mean of both sides; this is the
    split-normal variant (e.g. for a mesh export with hard edges). An all-quad cage with no
    finite sharpness left at those vertices (a refined level)."""
    t = cage.topology
    if not t.is_quad:
        raise CageError("one_sided_normals: an all-quad cage (refine once first)")
    if len(undecayed_vertices(cage)):
        raise CageError("one_sided_normals: semi-sharp creases not decayed (refine further)")
    sub = make_subdivider("catmull-clark")
    _, N = _limit(sub, cage)
    out = N[t.face_indices].copy()
    cls = _Classes(cage)
    n_sharp = np.bincount(t.edge_vertices[cls.sharp].ravel(), minlength=t.n_vertices)
    feature = (n_sharp >= 2) | t.boundary_vertex_mask
    corners = np.flatnonzero(feature[t.face_indices])
    if len(corners):
        planes = _sector_planes(sub, cage, corners, corners.tolist())
        org, nxt, prv = t.face_indices, t.he_next, t.he_prev
        P = cage.points
        for c, n in planes.items():
            face_n = np.cross(P[org[nxt[c]]] - P[org[c]], P[org[prv[c]]] - P[org[c]])
            out[c] = n if n @ face_n >= 0 else -n
    return out


def _grade_corners(sub, patches, records, deep, corner_he, depth, m):
    """Grade the irregular corner cells of ``patches`` ``m`` levels further (see the comment
    above): knots, poles and corner cells replaced in place; returns ``(cage at depth + m,
    corner half-edges there)`` for :func:`corner_deviation`."""
    nets, cage_m, he_m = _corner_nets(sub, deep, corner_he, m)
    h = 2.0 ** -depth
    eps = 2.0 ** -(depth + m)
    # the quadrant samples, four per knot span of the graded corner cell (units of h)
    span = np.concatenate([[0.0], 2.0 ** -np.arange(m, -1, -1)])
    gl = (np.polynomial.legendre.leggauss(4)[0] + 1) / 2
    x = (span[:-1, None] + np.diff(span)[:, None] * gl[None, :]).ravel()
    S, T = np.meshgrid(x, x, indexing="ij")
    Xq_all = _composite(nets, S.ravel(), T.ravel()).reshape(len(records), len(x), len(x), 3)
    xt = tuple(x.tolist())
    by_patch = {}
    for i, r in enumerate(records):
        by_patch.setdefault(r[0], []).append((i, r[1]))
    for p, corners in by_patch.items():
        patch = patches[p]
        irr = patch.irregular
        lo_u, hi_u = irr[0] or irr[3], irr[1] or irr[2]
        lo_v, hi_v = irr[0] or irr[1], irr[3] or irr[2]
        tu = _finer_knots(patch.uknots, lo_u, hi_u, depth, m)
        tv = _finer_knots(patch.vknots, lo_v, hi_v, depth, m)
        tut, tvt = tuple(tu.tolist()), tuple(tv.tolist())
        F = _apply2(_insertion_cached(tuple(patch.uknots.tolist()), tut), patch.poles,
                    _insertion_cached(tuple(patch.vknots.tolist()), tvt))
        a, b = patch.size
        cells = []
        for i, k in corners:
            at_u = 0.0 if k in (0, 3) else float(a)
            at_v = 0.0 if k in (0, 1) else float(b)
            out_d, in_d = _CORNER_DIRS[k]
            Xp = Xq_all[i]                                   # axes (s, t)
            if out_d[0] != 0:                                # s along u
                rev_u, rev_v = out_d[0] < 0, in_d[1] < 0
            else:
                Xp = Xp.transpose(1, 0, 2)
                rev_u, rev_v = in_d[0] < 0, out_d[1] < 0
            if rev_u:
                Xp = Xp[::-1]
            if rev_v:
                Xp = Xp[:, ::-1]
            bu, in_u, Bu, Pu, au = _corner_basis(tut, at_u, h, xt)
            bv, in_v, Bv, Pv, av = _corner_basis(tvt, at_v, h, xt)
            known = F[np.ix_(au, av)].copy()
            known[np.ix_(in_u, in_v)] = 0.0
            R = Xp - _apply2(Bu, known, Bv)
            F[np.ix_(bu, bv)] = _apply2(Pu, R, Pv)
            cells.append(((0.0, eps) if at_u == 0.0 else (a - eps, float(a)),
                          (0.0, eps) if at_v == 0.0 else (b - eps, float(b))))
        patch.poles, patch.uknots, patch.vknots = F, tu, tv
        patch.corner_cells = cells
        patch.level = patch.level + m
    return cage_m, he_m


def _quad_next(h):
    return (h & ~3) | ((h + 1) & 3)


def _fix_corners(patches, records, limit_pos, limit_nrm, sharp, cone):
    """Corner poles of the irregular corner cells: limit point, shared spoke poles in the tangent
    plane, twist left as the exact spline gives it."""
    spokes = {}                                  # (v, e) -> natural pole
    sectors = {}                                 # (v, sector) -> set of edges
    for p, k, v, sec, out_e, in_e in records:
        Q = patches[p].poles
        c, s_out, s_in, _ = _CORNER_POLES[k]
        for e, off in ((out_e, s_out), (in_e, s_in)):
            spokes.setdefault((v, e), Q[off].copy())
            sectors.setdefault((v, sec), set()).add(e)
    final = dict(spokes)
    for (v, sec), edges in sectors.items():
        L = limit_pos[v]
        sharp_t = [spokes[(v, e)] - L for e in edges if sharp[e]]
        smooth_e = [e for e in edges if not sharp[e]]
        if not smooth_e or (cone[v] and not sharp_t):
            continue                            # a cone point (sharp vertex) has no tangent plane
        N = None
        if not sharp_t:
            N = limit_nrm[v]
        else:
            best, pair = 0.0, None
            for i in range(len(sharp_t)):
                for j in range(i + 1, len(sharp_t)):
                    c = np.cross(sharp_t[i], sharp_t[j])
                    m = np.linalg.norm(c) / max(np.linalg.norm(sharp_t[i]) *
                                                np.linalg.norm(sharp_t[j]), 1e-300)
                    if m > best:
                        best, pair = m, c
            if best > 0.05:
                N = pair / np.linalg.norm(pair)
            else:                                # crease through: N _|_ crease tangent, fitted
                tc = sharp_t[0] / np.linalg.norm(sharp_t[0])
                a = np.cross(tc, [1.0, 0, 0])
                if np.linalg.norm(a) < 0.3:
                    a = np.cross(tc, [0, 1.0, 0])
                a /= np.linalg.norm(a)
                b = np.cross(tc, a)
                D = np.array([spokes[(v, e)] - L for e in smooth_e])
                X = np.stack([D @ a, D @ b], axis=1)
                w, vec = np.linalg.eigh(X.T @ X)
                N = vec[0, 0] * a + vec[1, 0] * b
        for e in smooth_e:
            d = spokes[(v, e)] - L
            final[(v, e)] = L + d - (d @ N) * N
    for p, k, v, sec, out_e, in_e in records:
        Q = patches[p].poles
        c, s_out, s_in, _ = _CORNER_POLES[k]
        Q[c] = limit_pos[v]
        Q[s_out] = final[(v, out_e)]
        Q[s_in] = final[(v, in_e)]
    _fit_twists(patches, records, sharp, cone)
    return final


#: per corner: (leaving direction, arriving direction) in pole-index steps
_CORNER_DIRS = (((1, 0), (0, 1)), ((0, 1), (-1, 0)), ((-1, 0), (0, -1)), ((0, -1), (1, 0)))


def _offset(k, d, m):
    c = _CORNER_POLES[k][0]
    return (c[0] + d[0] * m, c[1] + d[1] * m)


def _fit_twists(patches, records, sharp, cone, regular=1.0):
    """Twists of the corner cells around each smooth irregular vertex by least squares on the
    discrete G1 condition along the spokes (second Bezier coefficient of
    ``D_A + D_B = 2 cos(2 pi / n) (1 - t) T``), pulled towards the exact spline's twists."""
    by_vertex = {}
    for rec in records:
        by_vertex.setdefault(rec[2], []).append(rec)
    for v, recs in by_vertex.items():
        n = len(recs)
        edges = [e for r in recs for e in (r[4], r[5])]
        if n < 3 or sharp[edges].any() or cone[v]:
            continue
        c = math.cos(2 * math.pi / n)
        index = {id(r): i for i, r in enumerate(recs)}
        spoke_faces = {}
        for r in recs:
            spoke_faces.setdefault(r[4], []).append((r, 0))
            spoke_faces.setdefault(r[5], []).append((r, 1))
        rows, rhs = [], []
        for _e, users in spoke_faces.items():
            if len(users) != 2:
                break
            row = np.zeros(n)
            (r1, w1), (r2, w2) = users
            row[index[id(r1)]] = row[index[id(r2)]] = 1.0
            p, k = r1[0], r1[1]
            d = _CORNER_DIRS[k][w1]
            Q = patches[p].poles
            s1, s2 = Q[_offset(k, d, 1)], Q[_offset(k, d, 2)]
            rows.append(row)
            rhs.append(2 * s1 + (4 * c / 3) * (s2 - s1))
        else:
            natural = np.array([patches[r[0]].poles[_CORNER_POLES[r[1]][3]] for r in recs])
            A = np.vstack([np.array(rows), regular * np.eye(n)])
            b = np.vstack([np.array(rhs), regular * natural])
            x = np.linalg.lstsq(A, b, rcond=None)[0]
            for r, xi in zip(recs, x):
                patches[r[0]].poles[_CORNER_POLES[r[1]][3]] = xi


# ---- measurements -------------------------------------------------------------------------------
def _spoke_params(patch, k, along_out, t):
    a, b = patch.size
    t = np.asarray(t, dtype=float)
    z = np.zeros_like(t)
    if k == 0:
        return (t, z) if along_out else (z, t)
    if k == 1:
        return (a + z, t) if along_out else (a - t, z)
    if k == 2:
        return (a - t, b + z) if along_out else (a + z, b - t)
    return (z, b - t) if along_out else (t, b + z)


def patch_normals(patch, u, v):
    su = patch.evaluate(u, v, du=1)
    sv = patch.evaluate(u, v, dv=1)
    n = np.cross(su, sv)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def spoke_continuity(ps, samples=9, reach=2.0):
    """Position gap and normal angle (degrees) between the two patches along every smooth spoke of
    every irregular vertex, sampled on ``(0, reach * corner cell]``:
    ``{vertex: (gap, angle, kind)}``, kind ``"smooth"``, ``"crease"`` (a sharp edge at the vertex) or
    ``"cone"`` (a sharp vertex without sharp edges: no tangent plane there, large by nature)."""
    if ps.patches and ps.patches[0].degree[0] != DEGREE:
        return _spoke_continuity_quadratic(ps, samples * 4, reach)
    if ps.parts:
        return _by_part(ps, lambda part: spoke_continuity(part, samples, reach))
    h = 2.0 ** -(ps.depth + ps.corner_levels)      # the approximated corner cell
    t = np.linspace(h / samples, reach * h, samples)
    by_spoke = {}
    cls = _Classes(ps.base)
    sharp = cls.sharp
    n_sharp = np.bincount(ps.base.edges[sharp].ravel(), minlength=ps.base.n_vertices)
    for i, patch in enumerate(ps.patches):
        sides = None
        for k in range(4):
            if not patch.irregular[k]:
                continue
            if sides is None:
                sides = _patch_sides(ps, i)
            out_e, in_e = sides[k]
            for e, along_out in ((out_e, True), (in_e, False)):
                by_spoke.setdefault((patch.corners[k], e), []).append((i, k, along_out))
    pairs = [(v, users) for (v, e), users in by_spoke.items() if not sharp[e] and len(users) == 2]
    values = _sample_spokes(ps.patches, [u for _, users in pairs for u in users], t)
    out = {}
    for v, (a, b) in pairs:
        (x1, n1), (x2, n2) = values[a], values[b]
        gap = float(np.linalg.norm(x1 - x2, axis=1).max())
        ang = float(np.degrees(np.arccos(np.clip((n1 * n2).sum(1), -1, 1))).max())
        g0, a0, _ = out.get(v, (0.0, 0.0, None))
        kind = "crease" if n_sharp[v] else ("cone" if cls.corner_rule[v] else "smooth")
        out[v] = (max(g0, gap), max(a0, ang), kind)
    return out


def _spoke_continuity_quadratic(ps, samples, reach):
    """:func:`spoke_continuity` of a biquadratic set: keyed by the extraordinary face of the
    Doo-Sabin level ``depth`` below the base; the corner cell is ``2 * 2^-depth``."""
    h = 2.0 * 2.0 ** -ps.depth
    t = np.linspace(h / samples, reach * h, samples)
    values = _sample_spokes(ps.patches, [S for _, A, B in ps.spoke_pairs for S in (A, B)], t)
    out = {}
    for f, A, B in ps.spoke_pairs:
        (xa, na), (xb, nb) = values[tuple(A)], values[tuple(B)]
        gap = float(np.linalg.norm(xa - xb, axis=1).max())
        ang = float(np.degrees(np.arccos(np.clip((na * nb).sum(1), -1, 1))).max())
        g0, a0, _ = out.get(f, (0.0, 0.0, None))
        out[f] = (max(g0, gap), max(a0, ang), "smooth")
    return out


def _sample_spokes(patches, users, t):
    """``{(patch, corner, along_out): (points, unit normals)}`` at the spoke parameters ``t``: one
    evaluation (point, both derivatives) per patch for all its spokes."""
    wanted = {}
    for user in users:
        wanted.setdefault(user[0], []).append(tuple(user))
    values = {}
    for i, mine in wanted.items():
        patch = patches[i]
        uv = [_spoke_params(patch, k, o, t) for _, k, o in mine]
        u = np.concatenate([a for a, _ in uv])
        w = np.concatenate([b for _, b in uv])
        X = patch.evaluate(u, w)
        n = np.cross(patch.evaluate(u, w, du=1), patch.evaluate(u, w, dv=1))
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        for j, user in enumerate(mine):
            sl = slice(j * len(t), (j + 1) * len(t))
            values[user] = (X[sl], n[sl])
    return values


def corner_deviation(ps, levels=3):
    """Deviation of every corner cell from the limit surface, per irregular vertex (bicubic
    sets): ``{vertex: (position deviation / cage size, normal deviation in degrees, kind)}``.

    The reference is the limit surface *inside* the cell: the faces around the corner cells (in
    ``ps.local``, the local levels of :func:`_grade_corners`, or ``ps.deep``) are cropped and
    refined ``levels`` more levels, and the limit points and normals (the core's limit masks) of
    the ``(2^levels + 1)^2`` vertices of each cell are compared with the patch at their parameters.
    ``kind`` as :func:`spoke_continuity`; at crease and cone vertices the samples on the two spokes
    of the cell (where the core's normal is the mean of both sides) are left out of the angle."""
    if ps.parts:
        return _by_part(ps, lambda part: corner_deviation(part, levels))
    if ps.deep is None or not ps.patches or ps.patches[0].degree[0] != DEGREE:
        return {}
    sub = make_subdivider("catmull-clark")
    cls = _Classes(ps.base)
    n_sharp = np.bincount(ps.base.edges[cls.sharp].ravel(), minlength=ps.base.n_vertices)
    size = max(ps.base.bounding_size(), 1e-300)
    cells = []                                   # (patch, corner)
    for i, patch in enumerate(ps.patches):
        for k in range(4):
            if patch.irregular[k]:
                cells.append((i, k))
    if not cells:
        return {}
    if ps.local is not None:
        cage, he = ps.local                      # one half-edge per cell, in the same order
        depth = ps.depth + ps.corner_levels
    else:
        cage, depth = ps.deep, ps.depth
        gd = _Grid(cage.topology)
        he = np.array([gd.corner_halfedges(ps.patches[i].deep_halfedges)[k] for i, k in cells])
    h = 2.0 ** -depth
    m = 2 ** levels
    # the corner faces and their neighbours (the crop's boundary stays a face away)
    dt = cage.topology
    local, _, faces = _ring2_crop(cage, np.unique(dt.face_indices[he]))
    H = _to_crop(dt, faces, np.asarray(he, dtype=np.int64))
    plan = sub.plan(local, levels, limit=True)
    X, N = plan.apply(local.points)
    gr = _Grid(plan.result.topology)
    t = np.arange(m + 1) / m
    S, T = np.meshgrid(t, t, indexing="ij")
    out = {}
    for (i, k), Hc in zip(cells, H):
        Hc = np.array([[Hc]])
        for _ in range(levels):
            Hc = refine_grid(Hc)
        ids = gr.vertices(Hc).ravel()            # grid along the corner half-edge, then across
        patch = ps.patches[i]
        a, b = patch.size
        c = np.array([(0.0, 0.0), (a, 0.0), (a, b), (0.0, b)][k])
        out_d, in_d = (np.array(d, dtype=float) for d in _CORNER_DIRS[k])
        UV = c + h * (S.ravel()[:, None] * out_d + T.ravel()[:, None] * in_d)
        P = patch.evaluate(UV[:, 0], UV[:, 1])
        Np = patch_normals(patch, UV[:, 0], UV[:, 1])
        dev = float(np.linalg.norm(P - X[ids], axis=1).max()) / size
        cr = np.linalg.norm(np.cross(Np, N[ids]), axis=1)
        ang = np.where((Np * N[ids]).sum(1) >= 0, np.degrees(np.arcsin(np.clip(cr, 0, 1))), 180.0)
        v = int(patch.corners[k])
        kind = "crease" if n_sharp[v] else ("cone" if cls.corner_rule[v] else "smooth")
        if kind != "smooth":
            # the two spokes of the vertex: the core's normal on a crease is both sides' mean
            ang = ang.reshape(m + 1, m + 1)
            ang[0, :] = 0.0
            ang[:, 0] = 0.0
        d0, a0, _ = out.get(v, (0.0, 0.0, kind))
        out[v] = (max(d0, dev), max(a0, float(ang.max())), kind)
    return out


def _by_part(ps, measure):
    """A per-vertex measure over the local levels of a semi-sharp set: keys ``(level, vertex)``
    below the base level, ``vertex`` at it."""
    out = {}
    for part in ps.parts:
        for v, value in measure(part).items():
            out[v if part.base_level == ps.base_level else (part.base_level, v)] = value
    return out


def _patch_sides(ps, i):
    """(leaving, arriving) base edge ids at each corner of patch i."""
    g = _Grid(ps.base.topology)
    sides = g.sides(ps.patches[i].halfedges)
    return [(int(g.edge[sides[k][0]]), int(g.edge[sides[k - 1][-1]])) for k in range(4)]


# ---- Doo-Sabin / quadratic NURSS: biquadratic patches on the dual structure -----------------------
#
# After one Doo-Sabin level every interior vertex has valence 4 and every boundary vertex valence 3
# (two faces). A vertex is one cell of the biquadratic B-spline (its pole sits at the cell centre,
# knots pass through the face centroids and edge midpoints), so the packed rectangles are grids of
# vertices whose window is the grid plus one ring of vertices; a face of n != 4 sides at a window
# corner is an extraordinary point (its centroid is the limit point there, SPEC §3). A boundary row
# gets the phantom row ``P_-1 = P_0`` (the boundary then is the quadratic B-spline of the boundary
# polygon, halfway between the two rows: the Chaikin boundary rule reproduces that net).

QDEG = 2
_PHANTOM, _IRREG = -2, -3


class _DualSlots:
    """Per vertex four spoke slots counter-clockwise (neighbour ids, -1 where a boundary vertex has
    none) and the face of each quadrant between slot k and k+1 (-1 beyond the boundary)."""

    def __init__(self, t):
        self.t = t
        nv = t.n_vertices
        r_off, r_he = t.vertex_rings()
        counts = np.diff(r_off)
        bd = t.boundary_vertex_mask
        tip, org, prv = t.he_tip, t.face_indices, t.he_prev
        self.slots = np.full((nv, 4), -1, dtype=np.int64)
        self.qface = np.full((nv, 4), -1, dtype=np.int64)
        self.qhe = np.full((nv, 4), -1, dtype=np.int64)          # corner half-edge of the quadrant
        bad = (~bd & (counts != 4)) | (bd & (counts != 2))
        if bad.any():
            raise CageError("B-spline patches: a Doo-Sabin level with a vertex of valence != 4 "
                            f"(vertex {int(np.flatnonzero(bad)[0])})")
        inner = np.flatnonzero(~bd)
        ring = r_he[r_off[inner][:, None] + np.arange(4)[None, :]]
        self.slots[inner] = tip[ring]
        self.qface[inner] = t.he_face[ring]
        self.qhe[inner] = ring
        b = np.flatnonzero(bd)
        c0, c1 = r_he[r_off[b]], r_he[r_off[b] + 1]
        self.slots[b, 0], self.slots[b, 1], self.slots[b, 2] = tip[c0], tip[c1], org[prv[c1]]
        self.qface[b, 0], self.qface[b, 1] = t.he_face[c0], t.he_face[c1]
        self.qhe[b, 0], self.qhe[b, 1] = c0, c1
        self.size = np.where(self.qface >= 0, t.face_sizes[np.maximum(self.qface, 0)], 0)

    def back(self, n, v):
        """Slot of ``n`` that points at ``v``."""
        k = np.flatnonzero(self.slots[n] == v)
        return int(k[0]) if len(k) else -1


def _dual_grid(ds, v00, s00, a, b):
    """(a, b) vertex ids and +u slots of the grid from ``v00`` (+u along slot ``s00``), or None."""
    V = np.full((a, b), -1, dtype=np.int64)
    S = np.full((a, b), -1, dtype=np.int64)
    V[0, 0], S[0, 0] = v00, s00
    for j in range(1, b):
        p, sp_ = V[0, j - 1], S[0, j - 1]
        n = ds.slots[p, (sp_ + 1) % 4]
        if n < 0:
            return None
        V[0, j], S[0, j] = n, (ds.back(n, p) + 1) % 4       # back slot is -v: +u = -v + 1
    for i in range(1, a):
        p, sp_ = V[i - 1], S[i - 1]
        n = ds.slots[p, sp_]
        if (n < 0).any():
            return None
        hit = ds.slots[n] == p[:, None]
        V[i], S[i] = n, (np.argmax(hit, axis=1) + 2) % 4
    if len(np.unique(V)) != V.size:
        return None
    return V, S


def _dual_valid(ds, V, S, taken):
    if taken[V].any():
        return False
    a, b = V.shape
    W = _dual_window_ids(ds, V, S)
    real = W[W >= 0]
    if len(np.unique(real)) != real.size:
        return False
    # outward status per side (bottom, right, top, left): -v, +u, +v, -u
    sides = ((V[:, 0], S[:, 0], 3), (V[-1, :], S[-1, :], 0), (V[:, -1], S[:, -1], 1),
             (V[0, :], S[0, :], 2))
    missing = []
    for vs, ss, d in sides:
        m = ds.slots[vs, (ss + d) % 4] < 0
        if m.any() and not m.all():
            return False
        missing.append(bool(m[0]))
    # every quadrant of every grid vertex: q0 (+u+v), q1 (-u+v), q2 (-u-v), q3 (+u-v)
    ii, jj = np.meshgrid(np.arange(a), np.arange(b), indexing="ij")
    for q in range(4):
        out_u = (ii == a - 1) if q in (0, 3) else (ii == 0)
        out_v = (jj == b - 1) if q in (0, 1) else (jj == 0)
        side_u = 1 if q in (0, 3) else 3                     # right or left
        side_v = 2 if q in (0, 1) else 0                     # top or bottom
        size = ds.size[V, (S + q) % 4]
        beyond = (out_u & missing[side_u]) | (out_v & missing[side_v])
        diag = out_u & out_v
        ok = (size == 4) | diag | (beyond & (size == 0))
        # a beyond-boundary quadrant must be outward, and missing sides must really be beyond
        if not ok.all() or ((size == 0) & ~beyond & ~diag).any():
            return False
        # the inward spokes must exist
    for d in range(4):
        inward = {0: ii < a - 1, 1: jj < b - 1, 2: ii > 0, 3: jj > 0}[d]
        if (ds.slots[V, (S + d) % 4][inward] < 0).any():
            return False
    return True


def pack_dual(cage, ds=None, holes=None, accept=None, refused=None):
    """Greedy maximal rectangles of vertices of a Doo-Sabin level: ``(v00, s00, a, b)`` each.
    ``accept(V, S)``: an extra condition every rectangle must pass (non-uniform quadratic NURSS);
    vertices whose 1x1 rectangle fails it are left out and appended to ``refused``."""
    t = cage.topology
    ds = ds or _DualSlots(t)
    taken = np.zeros(t.n_vertices, dtype=bool)
    if holes is not None and holes.any():
        raise CageError("B-spline patches: holes are not supported for Doo-Sabin")
    order = np.argsort(-(ds.size == 4).sum(1), kind="stable")      # regular vertices first
    rects = []
    for v in order:
        if taken[v]:
            continue
        best = None
        for s in range(4):
            if ds.slots[v, s] < 0 and ds.slots[v, (s + 1) % 4] < 0:
                continue
            g = _dual_grid(ds, v, s, 1, 1)
            if g is not None and _dual_valid(ds, *g, taken):
                best = (v, s, 1, 1)
                break
        if best is None:
            for s in range(4):
                g = _dual_grid(ds, v, s, 1, 1)
                if g is not None:
                    best = (v, s, 1, 1)
                    break
        v00, s00, a, b = best
        if accept is not None and not accept(*_dual_grid(ds, v00, s00, a, b)):
            taken[v] = True
            if refused is not None:
                refused.append(int(v))
            continue
        grown = True
        while grown:
            grown = False
            for d in range(4):
                if d == 0:
                    cand = (v00, s00, a + 1, b)
                elif d == 1:
                    cand = (v00, s00, a, b + 1)
                elif d == 2:
                    n = ds.slots[v00, (s00 + 2) % 4]
                    if n < 0:
                        continue
                    cand = (n, ds.back(n, v00), a + 1, b)
                else:
                    n = ds.slots[v00, (s00 + 3) % 4]
                    if n < 0:
                        continue
                    cand = (n, (ds.back(n, v00) + 3) % 4, a, b + 1)
                g = _dual_grid(ds, *cand)
                if g is not None and _dual_valid(ds, *g, taken) and (accept is None or
                                                                    accept(*g)):
                    v00, s00, a, b = cand
                    grown = True
        V, S = _dual_grid(ds, v00, s00, a, b)
        taken[V] = True
        rects.append((V, S))
    return rects


def _dual_window_ids(ds, V, S):
    """(a+2, b+2) ids: the grid, its ring (``_PHANTOM`` beyond a boundary), corners ``_IRREG``
    where the diagonal quadrant is not a quad."""
    a, b = V.shape
    W = np.full((a + 2, b + 2), _PHANTOM, dtype=np.int64)
    W[1:-1, 1:-1] = V
    W[1:-1, 0] = ds.slots[V[:, 0], (S[:, 0] + 3) % 4]
    W[1:-1, -1] = ds.slots[V[:, -1], (S[:, -1] + 1) % 4]
    W[0, 1:-1] = ds.slots[V[0, :], (S[0, :] + 2) % 4]
    W[-1, 1:-1] = ds.slots[V[-1, :], S[-1, :]]
    W[W == -1] = _PHANTOM
    t = ds.t
    for (ci, cj), (vi, vj), q in (((0, 0), (0, 0), 2), ((-1, 0), (-1, 0), 3),
                                  ((-1, -1), (-1, -1), 0), ((0, -1), (0, -1), 1)):
        v, s = V[vi, vj], S[vi, vj]
        f = ds.qface[v, (s + q) % 4]
        if f < 0 or W[ci, 1 if cj == 0 else -2] == _PHANTOM or \
                W[1 if ci == 0 else -2, cj] == _PHANTOM:
            W[ci, cj] = _PHANTOM
        elif ds.size[v, (s + q) % 4] == 4:
            h = ds.qhe[v, (s + q) % 4]
            W[ci, cj] = t.face_indices[t.he_next[t.he_next[h]]]
        else:
            W[ci, cj] = _IRREG
    return W


class _HeLookup:
    def __init__(self, t):
        self.nv = t.n_vertices
        key = t.face_indices.astype(np.int64) * self.nv + t.he_tip
        self.order = np.argsort(key)
        self.keys = key[self.order]
        self.twin = t.he_twin
        self.nxt = t.he_next
        b = np.flatnonzero(t.he_twin < 0)
        self.b_index = np.full(t.n_halfedges, -1, dtype=np.int64)
        self.b_index[b] = np.arange(len(b))
        self.nh = t.n_halfedges

    def find(self, i, j):
        i = np.asarray(i, dtype=np.int64)
        j = np.asarray(j, dtype=np.int64)
        good = (i >= 0) & (j >= 0)
        key = np.where(good, i * self.nv + j, -1)
        pos = np.clip(np.searchsorted(self.keys, key), 0, len(self.keys) - 1)
        hit = good & (self.keys[pos] == key)
        return np.where(hit, self.order[pos], -1)


def _child_ids(look, W):
    """The window one Doo-Sabin level down (``refine_dual`` numbering: the corner ``h`` becomes
    vertex ``h``, the boundary half-edge ``b`` gives ``nh + 2 b_index`` (B0) and ``+1`` (B1))."""
    A, B = W.shape
    m, n = A - 2, B - 2
    out = np.full((2 * m + 2, 2 * n + 2), _PHANTOM, dtype=np.int64)
    P = np.pad(W, 1, constant_values=_PHANTOM)         # P[i+1, j+1] = W[i, j]
    ii, jj = np.meshgrid(np.arange(A), np.arange(B), indexing="ij")
    for su, sv in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        # first neighbour (ccw) and second of the quadrant
        if (su, sv) == (1, 1):
            na, nb = P[ii + 2, jj + 1], P[ii + 1, jj + 2]
        elif (su, sv) == (-1, 1):
            na, nb = P[ii + 1, jj + 2], P[ii, jj + 1]
        elif (su, sv) == (-1, -1):
            na, nb = P[ii, jj + 1], P[ii + 1, jj]
        else:
            na, nb = P[ii + 1, jj], P[ii + 2, jj + 1]
        v = W
        real = v >= 0
        h1 = look.find(v, na)
        h2 = look.find(nb, v)
        c = np.where(h1 >= 0, h1, np.where(h2 >= 0, look.nxt[np.maximum(h2, 0)], -1))
        # beyond the boundary: B1 of na -> v, or B0 of v -> nb
        hb1 = look.find(na, v)
        hb0 = look.find(v, nb)
        b1 = np.where((hb1 >= 0) & (look.twin[np.maximum(hb1, 0)] < 0),
                      look.nh + 2 * look.b_index[np.maximum(hb1, 0)] + 1, -1)
        b0 = np.where((hb0 >= 0) & (look.twin[np.maximum(hb0, 0)] < 0),
                      look.nh + 2 * look.b_index[np.maximum(hb0, 0)], -1)
        c = np.where(c >= 0, c, np.where((na < 0) | (h1 < 0), np.where(b1 >= 0, b1, b0), -1))
        c = np.where(c >= 0, c, np.where(v == _PHANTOM, _PHANTOM, _IRREG))
        c = np.where(real, c, np.where(v == _PHANTOM, _PHANTOM, _IRREG))
        ci = 2 * ii - 1 + (su > 0)
        cj = 2 * jj - 1 + (sv > 0)
        keep = (ci >= 0) & (ci < 2 * m + 2) & (cj >= 0) & (cj < 2 * n + 2)
        out[ci[keep], cj[keep]] = c[keep]
    return out


def _dual_poles(P, W):
    """Positions of a window: phantom rows copy the adjacent row, irregular corners a placeholder
    (the adjacent grid pole; only the corner pole of the clamped patch sees it)."""
    A, B = W.shape
    X = np.zeros((A, B, 3))
    good = W >= 0
    X[good] = P[W[good]]
    for j in (0, B - 1):                       # phantom rows (excluding corners)
        jn = 1 if j == 0 else B - 2
        ph = W[1:-1, j] == _PHANTOM
        X[1:-1, j][ph] = X[1:-1, jn][ph]
    for i in (0, A - 1):
        i_n = 1 if i == 0 else A - 2
        ph = W[i, 1:-1] == _PHANTOM
        X[i, 1:-1][ph] = X[i_n, 1:-1][ph]
    for i, j in ((0, 0), (A - 1, 0), (A - 1, B - 1), (0, B - 1)):
        i_n = 1 if i == 0 else A - 2
        j_n = 1 if j == 0 else B - 2
        if W[i, j] == _PHANTOM:
            # across a boundary row: copy along it (that row's phantom); else across the column
            X[i, j] = X[i, j_n] if W[i_n, j] == _PHANTOM else X[i_n, j]
        elif W[i, j] == _IRREG:
            X[i, j] = X[i_n, j_n]
    return X


def _graded_q(n_cells, depth, lo, hi, p):
    """Clamped degree-``p`` knots over ``[0, n_cells]`` (base units): integer knots, and at a
    graded end ``2^-s`` for s = 1..depth (simple knots: C1 for p = 2)."""
    need = set(float(k) for k in range(1, n_cells))
    for end, on in ((0, lo), (1, hi)):
        if on:
            for s in range(1, depth + 1):
                x = 2.0 ** -s
                need.add(x if end == 0 else n_cells - x)
    return np.array([0.0] * (p + 1) + sorted(need) + [float(n_cells)] * (p + 1))


@functools.lru_cache(maxsize=512)
def _reduction_q(n_cells, level, depth, lo, hi, p=QDEG):
    """``(knots, M)``: clamped (graded) degree-2 poles = ``M @`` the uniform window poles of the
    level ``level`` below the base (``n_cells 2^level + 2`` poles, pole i at ``(i - 1/2) h``).
    Cached (read-only arrays)."""
    return _frozen(*_reduction_q_uncached(n_cells, level, depth, bool(lo), bool(hi), p))


def _reduction_q_uncached(n_cells, level, depth, lo, hi, p):
    h = 2.0 ** -level
    N = n_cells * 2 ** level
    t_u = (np.arange(N + 5) - 2.0) * h
    t_c, C = clamp_matrix(t_u, p, 0.0, float(n_cells))
    if not (lo or hi) or level == 0:
        return t_c, C
    t_g = _graded_q(n_cells, depth, lo, hi, p)
    T = insertion_matrix(t_g, t_c, p)
    return t_g, np.linalg.pinv(T) @ C


class _QuadraticIntervals:
    """Per-point knot intervals of a non-uniform quadratic NURSS Doo-Sabin level (SPEC §4: the
    interval ``d_ij`` is stored at vertex i for edge ij). On a tensor-product net every point has
    one interval per direction, carried at its end of both its edges in that direction, the same
    for every point of a column (row); the biquadratic knot vector then has point k's interval
    as ``[t_{k+1}, t_{k+2}]`` (the cell of the vertex). The surface over a rectangle depends only
    on its window's points and their intervals (the ``halve`` update uses nothing else), phantom
    rows copy the boundary row and their interval (which the surface does not see)."""

    def __init__(self, cage):
        t = cage.topology
        self.t = t
        K = cage.resolved_knots()
        self.K, self.ev = K, t.edge_vertices
        self.tol = 1e-9 * max(float(np.abs(K).max()), 1e-300)

    def at(self, a, b):
        """Interval stored at ``a`` for edge ``ab`` (NaN where not an edge)."""
        e = self.t.edge_lookup(np.stack([a.ravel(), b.ravel()], 1))
        ee = np.maximum(e, 0)
        val = np.where(self.ev[ee, 0] == a.ravel(), self.K[ee, 0], self.K[ee, 1])
        return np.where(e >= 0, val, np.nan).reshape(a.shape)

    def _axis(self, W):
        n = W.shape[0]
        A, B = W[:-1], W[1:]
        real = (A >= 0) & (B >= 0)
        lo = self.at(np.where(real, A, 0), np.where(real, B, 0))
        hi = self.at(np.where(real, B, 0), np.where(real, A, 0))
        if np.isnan(lo[real]).any() or np.isnan(hi[real]).any():
            return None
        own = np.full(n, np.nan)
        for i in range(n):
            vals = np.concatenate([lo[i][real[i]] if i < n - 1 else [],
                                   hi[i - 1][real[i - 1]] if i > 0 else []])
            if len(vals):
                if np.ptp(vals) > self.tol:
                    return None
                own[i] = vals.mean()
        if np.isnan(own[1:-1]).any():
            return None
        own[0] = own[1] if np.isnan(own[0]) else own[0]
        own[-1] = own[-2] if np.isnan(own[-1]) else own[-1]
        return own

    def intervals(self, W):
        """``(own u, own v)`` intervals of the window ``W`` (ids as :func:`_dual_window_ids`), or
        None where the intervals are not a tensor-product net, or not all equal around an
        extraordinary corner."""
        U = self._axis(W)
        V = self._axis(W.T) if U is not None else None
        if V is None:
            return None
        if (W == _IRREG).any():
            t = self.t
            fs = np.unique(t.he_face[np.isin(t.face_indices, W[W >= 0])])
            verts = np.unique(t.face_indices[np.isin(t.he_face, fs)])
            near = np.isin(self.ev, verts).any(axis=1)
            if np.ptp(self.K[near]) > self.tol or np.ptp(np.concatenate([U, V])) > self.tol or \
                    abs(self.K[near].flat[0] - U[0]) > self.tol:
                return None
        return U, V


def _quadratic_clamp(own):
    """``(knots, C)``: the clamped biquadratic of a window row with per-point intervals ``own``."""
    fill = max(float(np.max(own)), 1e-300)          # the outermost knots are not seen
    diffs = np.concatenate([[fill], own, [fill]])
    t = np.concatenate([[0.0], np.cumsum(diffs)])
    n = len(own)
    lo, hi = float(t[2]), float(t[n])
    if hi - lo <= 0:
        return None, None                # zero width: a curve, the neighbours' common side
    tc, C = clamp_matrix(t, QDEG, lo, hi)
    return tc - lo, C


def _drop_excess_knots(t, Q, p, axis, scale):
    """Knots of multiplicity ``p + 1`` inside (consecutive zero intervals) removed with one of the
    two poles they separate, which coincide where the surface is continuous there (OCCT takes at
    most ``p``)."""
    t = np.asarray(t, dtype=float)
    while True:
        vals, mults = unique_knots(t)
        inner = np.flatnonzero(mults[1:-1] > p) + 1
        if not len(inner):
            return t, Q
        x = vals[inner[0]]
        k = int(np.flatnonzero(np.abs(t - x) <= 1e-12)[0])
        A, B = np.take(Q, k - 1, axis=axis), np.take(Q, k, axis=axis)
        if np.abs(A - B).max() > 1e-9 * scale:
            raise CageError("B-spline patches: a discontinuous non-uniform NURSS surface (more "
                            "than degree zero intervals in a row)")
        t = np.delete(t, k)
        Q = np.delete(Q, k, axis=axis)


def _ngon_frame(P, t, face):
    """Centroid (the Doo-Sabin limit point of a face) and unit normal of its tangent plane."""
    ids = t.face_indices[t.face_offsets[face]:t.face_offsets[face + 1]]
    Q = P[ids]
    n = len(ids)
    ang = 2 * np.pi * np.arange(n) / n
    N = np.cross(np.cos(ang) @ Q, np.sin(ang) @ Q)
    return Q.mean(0), N / max(np.linalg.norm(N), 1e-300)


def extract_patches_quadratic(cage, scheme="doo-sabin", depth=3, pack_faces=True,
                              fit_twists=True):
    """Biquadratic B-spline patches of a Doo-Sabin / uniform quadratic NURSS limit surface (see
    the comment above :class:`_DualSlots`). Irregular corners (faces of n != 4 sides) are taken
    ``depth`` levels deeper, reduced exactly to a graded knot vector, and their corner pole is the
    face centroid (the limit point), the two spoke poles moved into the limit tangent plane, and
    (``fit_twists``) the twist poles fitted for one normal along the spokes
    (:func:`_fit_twists_quadratic`)."""
    sub = make_subdivider(scheme)
    depth = int(depth)
    if depth < 1:
        raise CageError("B-spline patches: depth must be >= 1")
    if effective_holes(cage).any():
        raise CageError("B-spline patches: holes are not supported for Doo-Sabin")
    base = sub.refine(cage, 1)
    t = base.topology
    ds = _DualSlots(t)
    tensor, accept, refused = None, None, []
    if str(scheme) == "nurss-quadratic" and cage.has_knots:
        K = base.resolved_knots()
        if np.ptp(K) > 1e-12 * max(float(np.abs(K).max()), 1e-300):
            tensor = _QuadraticIntervals(base)

            def accept(V, S):
                return tensor.intervals(_dual_window_ids(ds, V, S)) is not None
    if pack_faces:
        rects = pack_dual(base, ds, accept=accept, refused=refused)
    else:
        rects = []
        for v in range(t.n_vertices):
            for s in range(4):
                g = _dual_grid(ds, v, s, 1, 1)
                if g is not None:
                    if accept is not None and not accept(*g):
                        refused.append(v)
                    else:
                        rects.append(g)
                    break
    if refused:
        ct = cage.topology
        bh = np.flatnonzero(ct.he_twin < 0)
        r = np.asarray(refused, dtype=np.int64)
        he = np.where(r < ct.n_halfedges, r, bh[np.maximum(r - ct.n_halfedges, 0) // 2]
                      if len(bh) else 0)
        faces = sorted({int(f) for f in ct.he_face[he]})
        raise CageError(
            "B-spline patches: non-uniform quadratic NURSS is a biquadratic B-spline only where "
            "the knot intervals form a tensor-product net (every point one interval per "
            "direction, at its end of both edges, equal along each row / column strip) and, at "
            "extraordinary faces, where every interval around is the same; not so at cage faces "
            f"{', '.join(map(str, faces[:16]))}{' ...' if len(faces) > 16 else ''} "
            f"({len(faces)} faces)")
    windows = [_dual_window_ids(ds, V, S) for V, S in rects]
    irregular = [bool((W[[0, -1, -1, 0], [0, 0, -1, -1]] == _IRREG).any()) for W in windows]
    levels = [base]
    limit_deep = None
    if any(irregular):
        for _ in range(depth):
            levels.append(sub.refine(levels[-1], 1))
    looks = [_HeLookup(c.topology) for c in levels] if any(irregular) else []
    if any(irregular):
        limit_deep = sub.limit_masks(levels[-1])[0] @ levels[-1].points
    patches, records = [], []
    corner_idx = ((0, 0), (-1, 0), (-1, -1), (0, -1))
    h = 2.0 ** -depth
    irr_vertices = []
    for (V, _S), W, irr in zip(rects, windows, irregular):
        a, b = V.shape
        ok = [W[i, j] != _IRREG for i, j in corner_idx]
        level = depth if irr else 0
        Wd = W
        for k in range(level):
            Wd = _child_ids(looks[k], Wd)
        deep = levels[level]
        X = _dual_poles(deep.points, Wd)
        lo_u, hi_u = not (ok[0] and ok[3]), not (ok[1] and ok[2])
        lo_v, hi_v = not (ok[0] and ok[1]), not (ok[3] and ok[2])
        if tensor is not None and not irr:
            own_u, own_v = tensor.intervals(W)
            tu, Mu = _quadratic_clamp(own_u)
            tv, Mv = _quadratic_clamp(own_v)
            if tu is None or tv is None:
                continue
        else:
            tu, Mu = _reduction_q(a, level, depth, lo_u, hi_u)
            tv, Mv = _reduction_q(b, level, depth, lo_v, hi_v)
        Q = _apply2(Mu, X, Mv)
        cells = []
        boxes = (((0, 2 * h), (0, 2 * h)), ((a - 2 * h, a), (0, 2 * h)),
                 ((a - 2 * h, a), (b - 2 * h, b)), ((0, 2 * h), (b - 2 * h, b)))
        corners = []
        dt = deep.topology
        look = looks[level] if irr else None
        A, B = Wd.shape
        # grid corner and its outward first neighbour of the quadrant (see _child_ids)
        firsts = (((1, 1), (0, 1)), ((A - 2, 1), (A - 2, 0)), ((A - 2, B - 2), (A - 1, B - 2)),
                  ((1, B - 2), (1, B - 1)))
        for k in range(4):
            (ci, cj), (ni, nj) = firsts[k]
            corners.append(int(V[(0, -1, -1, 0)[k], (0, 0, -1, -1)[k]]))
            if ok[k]:
                continue
            he = int(look.find(Wd[ci, cj], Wd[ni, nj]))
            if he < 0:
                raise CageError("B-spline patches: lost the extraordinary face of a corner")
            f = int(dt.he_face[he])
            L, N = _ngon_frame(deep.points, dt, f)
            c, s_out, s_in, _ = _CORNER_POLES[k]
            fh = np.arange(dt.face_offsets[f], dt.face_offsets[f + 1])
            on_bd = dt.boundary_vertex_mask[dt.face_indices[fh]]
            if on_bd.any():                   # a face on the boundary: no invariant centroid
                Q[c] = limit_deep[dt.face_indices[fh][on_bd]].mean(0)
                cells.append(boxes[k])
                irr_vertices.append(f)
                continue
            Q[c] = L
            cells.append(boxes[k])
            for off in (s_out, s_in):
                d = Q[off] - L
                Q[off] = L + d - (d @ N) * N
            irr_vertices.append(int(dt.he_face[he]))
            records.append((len(patches), k, f))
        size = (a, b) if (tensor is None or irr) else (float(tu[-1]), float(tv[-1]))
        if tensor is not None and not irr:
            sc = max(float(np.abs(Q).max()), 1e-300)
            tu, Q = _drop_excess_knots(tu, Q, QDEG, 0, sc)
            tv, Q = _drop_excess_knots(tv, Q, QDEG, 1, sc)
        patches.append(Patch(poles=Q, uknots=tu, vknots=tv, degree=(QDEG, QDEG), size=size,
                             faces=V, corners=tuple(corners), irregular=tuple(not x for x in ok),
                             corner_cells=cells, level=1 + level, halfedges=None,
                             boundary_sides=tuple(k for k, x in enumerate(
                                 (W[1, 0], W[-1, 1], W[1, -1], W[0, 1])) if x == _PHANTOM)))
    pairs = _ds_spoke_pairs(patches, records, max(base.bounding_size(), 1e-300))
    if fit_twists and pairs:
        _fit_twists_quadratic(patches, records, pairs, depth)
    return PatchSet(patches=patches, scheme=str(scheme), base_level=1, depth=depth, base=base,
                    spoke_pairs=pairs,
                    irregular_vertices=np.unique(irr_vertices).astype(np.int64)
                    if irr_vertices else np.zeros(0, dtype=np.int64))



def _ds_spoke_pairs(patches, records, scale):
    """``[(face, side A, side B)]``: the two patch sides ``(patch, corner, along_out)`` of every
    spoke at an extraordinary point (matched by their shared spoke pole)."""
    by_face = {}
    for p, k, f in records:
        by_face.setdefault(f, []).append((p, k))
    pairs = []
    for f, recs in by_face.items():
        spokes = []
        for p, k in recs:
            Q = patches[p].poles
            c, s_out, s_in, _ = _CORNER_POLES[k]
            spokes += [(p, k, True, Q[s_out]), (p, k, False, Q[s_in])]
        used = set()
        for i, a in enumerate(spokes):
            if i in used:
                continue
            for j in range(i + 1, len(spokes)):
                b = spokes[j]
                if j not in used and (b[0], b[1]) != (a[0], a[1]) and \
                        np.linalg.norm(a[3] - b[3]) <= 1e-9 * scale:
                    pairs.append((f, a[:3], b[:3]))
                    used.update((i, j))
                    break
    return pairs


def _fit_twists_quadratic(patches, records, pairs, depth, iters=8, samples=16, regular=1e-2):
    """Twists of the biquadratic corner cells at extraordinary points, fitted so that the two
    patches along every spoke share one normal on the spoke inside the corner cells: each twist by
    linear least squares on ``N . D = 0`` (``D`` its patch's derivative across the spoke, ``N`` the
    mean of the two patches' normals there), pulled towards the exact spline's twist, iterated.
    The corner point and the spoke poles stay (limit point, tangent plane), so positions along
    the spokes are unchanged: C0 holds exactly."""
    h = 2.0 ** -depth
    t = np.linspace(2 * h / samples, 2 * h, samples)
    natural = {(p, k): patches[p].poles[_CORNER_POLES[k][3]].copy() for p, k, _ in records}
    pairs = [(A, B) for _, A, B in pairs]
    # basis values on every paired spoke, once, on the poles they reach: (rows, cols, Bu, Bu',
    # Bv, Bv', across_v, the twist's coefficient in the cross derivative)
    basis, memo = {}, {}

    def cached(p, axis, x, deriv):
        """Basis values along one spoke's parameter (shared by the spokes of a patch side)."""
        key = (p, axis, deriv, x.tobytes())
        if key not in memo:
            knots = patches[p].uknots if axis == 0 else patches[p].vknots
            memo[key] = basis_matrix(knots, QDEG, x, deriv)
        return memo[key]

    for pair in pairs:
        for S in pair:
            p, k, out = S
            patch = patches[p]
            u, v = _spoke_params(patch, k, out, t)
            Bu, Bu1 = cached(p, 0, u, 0), cached(p, 0, u, 1)
            Bv, Bv1 = cached(p, 1, v, 0), cached(p, 1, v, 1)
            across_v = (k % 2 == 0) == bool(out)
            tw = _CORNER_POLES[k][3]
            ti, tj = tw[0] % patch.poles.shape[0], tw[1] % patch.poles.shape[1]
            a = Bu[:, ti] * Bv1[:, tj] if across_v else Bu1[:, ti] * Bv[:, tj]
            iu = np.flatnonzero((np.abs(Bu) + np.abs(Bu1)).max(0) > 0)
            jv = np.flatnonzero((np.abs(Bv) + np.abs(Bv1)).max(0) > 0)
            basis[S] = (np.ix_(iu, jv), Bu[:, iu], Bu1[:, iu], Bv[:, jv], Bv1[:, jv], across_v, a)

    def derivs(S):
        ix, Bu, Bu1, Bv, Bv1 = basis[S][:5]
        Q = patches[S[0]].poles[ix]
        return np.einsum("ai,ijc,aj->ac", Bu1, Q, Bv), np.einsum("ai,ijc,aj->ac", Bu, Q, Bv1)

    for _ in range(iters):
        target = {}
        for A, B in pairs:
            N = np.zeros((len(t), 3))
            for S in (A, B):
                n = np.cross(*derivs(S))
                N += n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
            N /= np.maximum(np.linalg.norm(N, axis=1, keepdims=True), 1e-300)
            target[A] = target[B] = N
        for (p, k), x_nat in natural.items():
            patch = patches[p]
            tw = _CORNER_POLES[k][3]
            rows, rhs = [], []
            for out in (True, False):
                S = (p, k, out)
                N = target.get(S)
                if N is None:
                    continue
                across_v, a = basis[S][5:]
                su, sv = derivs(S)
                D = sv if across_v else su
                rows.append(a[:, None] * N)
                rhs.append(-(N * D).sum(1))
            if not rows:
                continue
            A = np.vstack(rows)
            lam = regular * max(float(np.abs(A).max()), 1e-300)
            x0 = patch.poles[tw].copy()
            M = np.vstack([A, lam * np.eye(3)])
            r = np.concatenate([np.concatenate(rhs), lam * (x_nat - x0)])
            patch.poles[tw] = x0 + np.linalg.lstsq(M, r, rcond=None)[0]

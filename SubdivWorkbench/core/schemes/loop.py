"""Loop subdivision of triangle cages (SPEC §7), with boundaries, creases and semi-sharp creases.

Refined points are ``[vertex points (n_v); edge points (n_e)]`` over the old points; the topology
is :func:`refine_loop` (each triangle splits into four, by index arithmetic). Sharpness, boundary
modes, holes and the blending of rules follow OpenSubdiv (see :mod:`._sharp`).

- Edge point ``3/8 (P_i + P_j) + 1/8 (P_k + P_l)`` (k, l opposite the edge); crease/boundary the
  midpoint; semi-sharp ``w * midpoint + (1 - w) * smooth``.
- Vertex point ``(1 - n beta) V + beta sum(neighbours)``,
  ``beta = (5/8 - (3/8 + 1/4 cos(2 pi / n))^2) / n``; crease ``3/4 V + 1/8 (P_a + P_b)``;
  corner ``V``.
- Limit position ``(1 - n chi) V + chi sum(neighbours)``, ``chi = 1 / (n + 3 / (8 beta))``; crease
  ``2/3 V + 1/6 (P_a + P_b)``; corner ``V``; dart (one sharp edge): the exact weights, the left
  eigenvector of its 1-ring subdivision matrix (:func:`dart_limit_weights`).
- Limit tangents (OpenSubdiv's ``Sdc::Scheme<SCHEME_LOOP>`` limit masks): interior
  ``sum cos(2 pi k / n) P_k``, ``sum sin(2 pi k / n) P_k`` over the counter-clockwise spokes;
  crease/boundary along ``3/2 (P_a - P_b)`` (``a`` the leading sharp spoke) and across the
  counter-clockwise span between the two sharp spokes (regular boundary: the B-spline weights,
  otherwise Biermann et al.); corner ``3 (P_0 - V)``, ``3 (P_1 - V)``. Normal ``T1 x T2``, outwards
  for counter-clockwise faces.

Checked against OpenSubdiv's library (``tests/core/test_opensubdiv_reference.py``): refined points,
holes, limit points and normals agree to rounding, except where this module is exact and OpenSubdiv
approximates (dart limits: it applies the smooth mask) and at interior creases and corners, where
a normal is one-sided and each library takes the span that its own ordering of faces gives.

Holes (``t hole`` faces, boundary mode ``none``): faces stay in the output topology and are flagged
in ``Cage.face_holes``; :func:`visible_faces` gives the faces to emit, and ``cage.triangles()`` of a
Loop output lists the faces in order, so ``cage.triangles()[visible_faces(cage)]`` drops them.
"""

import numpy as np
import scipy.sparse as sp

from .._jit import njit
from ..cage import Cage
from ..errors import fail
from ..stencils import Step
from ..topology import INDEX, Topology
from . import register
from ._sharp import (CORNER, CREASE, SMOOTH, LevelSharpness, classify, effective_edge_sharpness,
                     effective_vertex_sharpness, visible_faces)
from .base import Subdivider

__all__ = ["Loop", "refine_loop", "loop_beta", "loop_limit_masks", "dart_limit_weights",
           "visible_faces"]


def triangle_paths(t):
    """Fill ``he_next`` / ``he_prev`` of an all-triangle topology by arithmetic (face h // 3)."""
    c = t._cache
    if "he_next" not in c:
        h = np.arange(t.n_halfedges, dtype=INDEX)
        nxt, prv = np.empty_like(h), np.empty_like(h)
        nxt[0::3], nxt[1::3], nxt[2::3] = h[1::3], h[2::3], h[0::3]
        prv[0::3], prv[1::3], prv[2::3] = h[2::3], h[0::3], h[1::3]
        c["he_next"], c["he_prev"] = nxt, prv
    return t


def level_arrays(t):
    """Per-level arrays of a triangle topology that :func:`refine_loop` carries by arithmetic.

    ``{"edge_he": (n_e, 2) the half-edges of each edge (second -1 on a boundary), "primary":
    whether half-edge h is its edge's ``edge_he[e, 0]``, "rank": (n_e, 2) the counter-clockwise
    position of edge e among the spokes of ``edge_vertices[e, end]``}``; ``he_edge``,
    ``edge_vertices``, ``valence`` and the boundary masks are put in the topology's cache.
    Positions start, on a boundary, at the outgoing boundary edge (the incoming one is last), as in
    ``Topology.vertex_rings``. A cage's arrays come from its rings once; a refined level's are
    made when first asked for (the last level of a refinement without limit never is).
    """
    triangle_paths(t)
    c = t._cache
    a = c.get("loop")
    if a is None:
        pending = c.pop("loop_pending", None)
        if pending is not None:
            a, known = pending()
            for key, value in known.items():
                c.setdefault(key, value)
        else:
            eh = t.edge_he
            pos = t.he_ring_position
            inner = eh[:, 1] >= 0
            rank = np.empty((t.n_edges, 2), dtype=INDEX)
            rank[:, 0] = pos[eh[:, 0]]
            rank[:, 1] = np.where(inner, pos[np.maximum(eh[:, 1], 0)],
                                  t.vertex_face_count[t.edge_vertices[:, 1]])
            primary = eh[t.he_edge, 0] == np.arange(t.n_halfedges)
            a = {"edge_he": eh, "primary": primary, "rank": rank}
        c["loop"] = a
    return a


def refine_loop(t):
    """The 1 -> 4 triangle split by index arithmetic (``t`` all triangles).

    Child vertices: the ``n_v`` old ones, then one per edge (``n_v + e``). Child faces: one per old
    corner ``h`` (face ``h``: ``V, E(h), E(prev h)``), then the middle triangle of each old face f
    (face ``n_h + f``: ``E(h_0), E(h_1), E(h_2)``); the child half-edges of face F are
    ``3F .. 3F+2``. Old edge ``e`` splits into child edges ``2e`` (at ``edge_vertices[e, 0]``) and
    ``2e + 1``; the inner edge of corner ``h`` is child edge ``2 n_e + h``. The child's edges,
    their half-edges, ends, valences and boundary follow from the parent's without a sort, when
    first asked for; its twins only when those are.
    """
    A = level_arrays(t)
    nv, ne, nh = t.n_vertices, t.n_edges, t.n_halfedges
    nxt, prv, edge = t.he_next, t.he_prev, t.he_edge
    prim, eh, rank = A["primary"], A["edge_he"], A["rank"]
    ev, bd = t.edge_vertices, t.boundary_edge_mask
    valence, bdv = t.valence, t.boundary_vertex_mask
    fi = np.empty(4 * nh, dtype=INDEX)
    fi[0:3 * nh:3] = t.face_indices
    fi[1:3 * nh:3] = nv + edge
    fi[2:3 * nh:3] = nv + edge[prv]
    fi[3 * nh:] = nv + edge
    n_ce = 2 * ne + nh

    def arrays():
        che = np.empty(4 * nh, dtype=INDEX)
        cprim = np.empty(4 * nh, dtype=bool)
        ceh = np.empty((n_ce, 2), dtype=INDEX)
        cev = np.empty((n_ce, 2), dtype=INDEX)
        crank = np.empty((n_ce, 2), dtype=INDEX)
        _child_arrays(nv, nxt, prv, edge, prim, eh, rank, ev, che, cprim, ceh, cev, crank)
        known = {"he_edge": che, "edge_vertices": cev,
                 "bd_edges": np.concatenate([np.repeat(bd, 2), np.zeros(nh, dtype=bool)]),
                 "valence": np.concatenate([valence, np.where(bd, 4, 6)]),
                 "bd_vertices": np.concatenate([bdv, bd])}
        return {"edge_he": ceh, "primary": cprim, "rank": crank}, known

    def twins_and_edges():
        ceh = level_arrays(child)["edge_he"]
        ct = np.full(4 * nh, -1, dtype=INDEX)
        ct[ceh[:, 0]] = ceh[:, 1]
        two = ceh[:, 1] >= 0
        ct[ceh[two, 1]] = ceh[two, 0]
        return ct, ceh

    offsets = 3 * np.arange(4 * nh // 3 + 1, dtype=INDEX)
    child = Topology(nv + ne, offsets, fi, None, None, n_edges=n_ce, lazy=twins_and_edges)
    child._cache["loop_pending"] = arrays
    return child


@njit
def _child_arrays(nv, nxt, prv, edge, prim, eh, rank, ev, che, cprim, ceh, cev, crank):
    """The child's arrays of :func:`refine_loop` (see there for the numbering), in one pass:
    child half-edge -> child edge ``che`` and whether it is its edge's first ``cprim``; per child
    edge its half-edges ``ceh``, ends ``cev`` and counter-clockwise ranks at both ends ``crank``
    (around ``E(e)``, from the spoke to ``edge_vertices[e, 1]``: ``2e + 1``, inner(next a),
    inner(a), ``2e``, inner(next b), inner(b); an old vertex keeps its spokes' positions)."""
    nh, ne = len(edge), len(ev)
    for h in range(nh):
        p = prv[h]
        pp = prim[p]
        che[3 * h] = 2 * edge[h] + (0 if prim[h] else 1)     # V -> E(h): 2e at ev[e, 0]
        che[3 * h + 1] = 2 * ne + h                          # E(h) -> E(prev h)
        che[3 * h + 2] = 2 * edge[p] + (1 if pp else 0)      # E(prev h) -> V
        che[3 * nh + h] = 2 * ne + nxt[h]                    # middle: E(h) -> E(next h)
        cprim[3 * h] = prim[h]
        cprim[3 * h + 1] = True
        cprim[3 * h + 2] = pp
        cprim[3 * nh + h] = False
        i = 2 * ne + h
        ceh[i, 0] = 3 * h + 1
        ceh[i, 1] = 3 * nh + p
        cev[i, 0] = nv + edge[h]
        cev[i, 1] = nv + edge[p]
        crank[i, 0] = 2 if prim[h] else 5                    # inner(h) at E(edge h)
        crank[i, 1] = 1 if pp else 4                         # inner(h) at E(edge prev h)
    for e in range(ne):
        a, b = eh[e, 0], eh[e, 1]
        ceh[2 * e, 0] = 3 * a
        ceh[2 * e + 1, 0] = 3 * nxt[a] + 2
        if b >= 0:
            ceh[2 * e, 1] = 3 * nxt[b] + 2
            ceh[2 * e + 1, 1] = 3 * b
        else:
            ceh[2 * e, 1] = -1
            ceh[2 * e + 1, 1] = -1
        cev[2 * e, 0] = ev[e, 0]
        cev[2 * e, 1] = nv + e
        cev[2 * e + 1, 0] = nv + e
        cev[2 * e + 1, 1] = ev[e, 1]
        crank[2 * e, 0] = rank[e, 0]
        crank[2 * e, 1] = 3
        crank[2 * e + 1, 0] = 0
        crank[2 * e + 1, 1] = rank[e, 1]


def loop_beta(n):
    """Loop's vertex weight ``beta = (5/8 - (3/8 + 1/4 cos(2 pi / n))^2) / n`` (SPEC §7)."""
    n = np.maximum(np.asarray(n, dtype=float), 1.0)
    c = 0.375 + 0.25 * np.cos(2.0 * np.pi / n)
    return (0.625 - c * c) / n


_BETA = loop_beta(np.arange(64))


def step_matrix(t, coef_smooth, coef_crease, coef_corner, ends, w):
    """The level's (n_v + n_e, n_v) matrix, its rows built in one compiled pass
    (:func:`_step_rows`): vertex points, one row per vertex ``[V, spokes counter-clockwise]``:
    the smooth rule ``(1 - n beta) V + beta sum(neighbours)``, crease ``3/4 V + 1/8 (P_a + P_b)``
    over the edge ends in ``ends`` (n_e, 2), corner ``V``, each with its per-vertex weight; then
    edge points, 4 slots a row ``[P_i, P_j, P_k, P_l]`` (k, l opposite the edge):
    ``(3/8 + w/8) (P_i + P_j) + (1 - w)/8 (P_k + P_l)`` (w = 0 smooth, 1 sharp). Zeros dropped."""
    A = level_arrays(t)
    nv, ne = t.n_vertices, t.n_edges
    n = t.valence
    beta = _BETA[n] if n.max(initial=0) < len(_BETA) else loop_beta(n)
    indptr = np.empty(nv + ne + 1, dtype=np.int64)
    indptr[0] = 0
    np.cumsum(n + 1, out=indptr[1:nv + 1])
    indptr[nv + 1:] = indptr[nv] + 4 * np.arange(1, ne + 1)
    nnz = int(indptr[-1])
    dt = np.int32 if nnz < 2 ** 31 - 1 and nv < 2 ** 31 - 1 else np.int64
    idx = np.empty(nnz, dtype=dt)
    val = np.empty(nnz)
    _step_rows(n, beta, coef_smooth, coef_crease, coef_corner,
               np.zeros((0, 2), dtype=bool) if ends is None else ends, t.edge_vertices,
               A["rank"], A["edge_he"], t.face_indices, t.he_prev,
               np.broadcast_to(np.asarray(w, dtype=float), (ne,)), indptr, idx, val)
    m = sp.csr_matrix((val, idx, indptr.astype(dt)), shape=(nv + ne, nv))
    if not val.all():
        m.eliminate_zeros()
    return m


@njit
def _step_rows(n, beta, cs, cc, cn, ends, ev, rank, eh, fi, prv, w, indptr, idx, val):
    nv, ne = len(n), len(ev)
    for v in range(nv):
        s = indptr[v]
        idx[s] = v
        val[s] = cs[v] - n[v] * (cs[v] * beta[v]) + 0.75 * cc[v] + cn[v]
    for e in range(ne):
        for end in range(2):
            v = ev[e, end]
            slot = indptr[v] + 1 + rank[e, end]
            idx[slot] = ev[e, 1 - end]
            x = cs[v] * beta[v]
            if len(ends) and ends[e, end]:
                x = x + 0.125 * cc[v]
            val[slot] = x
    for e in range(ne):
        o = indptr[nv + e]
        a, b = eh[e, 0], eh[e, 1]
        opp_a = fi[prv[a]]
        vw = 0.375 + 0.125 * w[e]
        ow = 0.125 * (1.0 - w[e])
        idx[o], idx[o + 1], idx[o + 2] = ev[e, 0], ev[e, 1], opp_a
        val[o], val[o + 1], val[o + 2] = vw, vw, ow
        if b >= 0:
            idx[o + 3], val[o + 3] = fi[prv[b]], ow
        else:
            idx[o + 3], val[o + 3] = opp_a, 0.0


@register
class Loop(Subdivider):
    """Loop subdivision of a triangle cage (any other cage: use Catmull-Clark).

    Boundary edges are infinitely sharp; ``edge-and-corner`` also pins boundary vertices with one
    face; ``none`` gives the same points as ``edge-only`` and marks the faces at the boundary as
    holes (:func:`visible_faces`). Edge and vertex sharpness as in :mod:`._sharp`.
    """

    name = "loop"

    def grow(self, v, e, f, h, b):
        return v + e, 2 * e + h, 4 * f, 4 * h, 2 * b

    def check(self, cage):
        bad = np.flatnonzero(cage.face_sizes != 3)
        if len(bad):
            fail("Loop subdivision needs a triangle cage (use the 'catmull-clark' scheme for quads "
                 "and polygons, or triangulate the cage); faces that are not triangles", bad)

    def step(self, cage):
        t = cage.topology
        level_arrays(t)
        nv, ne = t.n_vertices, t.n_edges
        sh = LevelSharpness(cage)
        coef = {rule: (c, ends) for rule, c, ends in sh.vertex_terms()}
        B = step_matrix(t, coef[SMOOTH][0], coef[CREASE][0], coef[CORNER][0], coef[CREASE][1],
                        sh.edge_weight)
        child_topo = refine_loop(t)
        edge_s = vert_s = holes = None          # None: all default, made by the child if asked
        cs = sh.child_edge_values()
        if cs.any():
            edge_s = np.zeros(child_topo.n_edges)
            edge_s[0:2 * ne:2] = cs[:, 0]
            edge_s[1:2 * ne:2] = cs[:, 1]
        cv = sh.child_vertex_values()
        if cv.any():
            vert_s = np.zeros(child_topo.n_vertices)
            vert_s[:nv] = cv
        if sh.holes.any():
            holes = np.concatenate([np.repeat(sh.holes, 3), sh.holes])
        child = Cage.from_topology(
            None, child_topo, edge_sharpness=edge_s, vertex_sharpness=vert_s,
            boundary=cage.boundary, crease_method=cage.crease_method,
            default_knot=cage.default_knot, face_holes=holes)
        return Step(B), child

    def limit_masks(self, cage):
        self.check(cage)
        t = cage.topology
        level_arrays(t)                       # the arithmetic arrays first: no twins needed
        s_edge = effective_edge_sharpness(cage)
        rule = classify(cage, s_edge, effective_vertex_sharpness(cage))
        return loop_limit_masks(t, rule, s_edge > 0)


def dart_matrix(n):
    """Loop's 1-ring subdivision matrix of a dart of valence n (spoke 0 sharp).

    Roles ``[V, P_0 .. P_{n-1}]``: the smooth vertex rule, the sharp spoke's edge point the
    midpoint, the other edge points ``3/8 (V + P_k) + 1/8 (P_{k-1} + P_{k+1})``."""
    M = np.zeros((n + 1, n + 1))
    beta = float(loop_beta(n))
    M[0, 0] = 1.0 - n * beta
    M[0, 1:] = beta
    M[1, [0, 1]] = 0.5
    for k in range(1, n):
        M[1 + k, [0, 1 + k]] = 0.375
        M[1 + k, 1 + (k - 1) % n] += 0.125
        M[1 + k, 1 + (k + 1) % n] += 0.125
    return M


def dart_limit_weights(n):
    """Limit weights ``[V, P_0 .. P_{n-1}]`` of a Loop dart: left eigenvector of eigenvalue 1."""
    w, vl = np.linalg.eig(dart_matrix(n).T)
    left = np.real(vl[:, np.argmin(np.abs(w - 1.0))])
    return left / left.sum()


def loop_limit_masks(t, rule, sharp):
    """``(L, T1, T2)``: Loop limit positions and tangents of a triangle mesh (module docstring).

    ``rule`` per vertex (SMOOTH, CREASE, CORNER as from ``_sharp.classify``), ``sharp`` per edge.
    The three matrices share one CSR layout, a row ``[V, spokes counter-clockwise]`` per vertex
    (the vertex rows of :func:`step_matrix`), built without sorting.
    """
    A = level_arrays(t)
    nv = t.n_vertices
    n = t.valence.astype(np.int64)
    ev = t.edge_vertices
    start = np.zeros(nv + 1, dtype=np.int64)
    np.cumsum(n + 1, out=start[1:])
    s0 = start[:-1]
    sv = ev.ravel()                                   # owner of each spoke (edge end)
    pos = A["rank"].ravel()
    sp_sharp = np.repeat(sharp, 2)
    if sharp.any():
        n_sharp = np.bincount(sv[sp_sharp], minlength=nv)
        rule = np.where((rule == SMOOTH) & (n_sharp == 1), -1, rule)   # -1: dart
    rule = rule.astype(np.int8)
    plain = not rule.any()                            # all smooth, no darts: no special rows

    # ---- smooth (and darts): positions and cos/sin tangents, from tables by (valence, position)
    beta = _BETA[n] if n.max(initial=0) < len(_BETA) else loop_beta(n)
    chi = 1.0 / (n + 3.0 / (8.0 * np.where(beta > 0, beta, 1.0)))
    nmax = int(n.max(initial=0)) + 1
    m = np.arange(nmax, dtype=float)[:, None]
    ang = 2.0 * np.pi * np.arange(nmax)[None, :] / np.maximum(m, 1.0)
    idx = np.empty(int(start[-1]), dtype=np.int32 if start[-1] < 2 ** 31 - 1 else np.int64)
    L, T1, T2 = (np.zeros(len(idx)) for _ in range(3))
    _smooth_limit_rows(start, ev, A["rank"], n, chi, rule, np.cos(ang).ravel(),
                       np.sin(ang).ravel(), nmax, idx, L, T1, T2)
    if not plain:
        slot = start[sv] + 1 + pos
        rule_sp = rule[sv]
    dart = rule == -1
    if dart.any():
        d_sp = np.flatnonzero(rule_sp == -1)
        d_sh = d_sp[sp_sharp[d_sp]]
        sharp_pos = np.zeros(nv, dtype=np.int64)
        sharp_pos[sv[d_sh]] = pos[d_sh]
        k_sp = n[sv[d_sp]]
        rel = (pos[d_sp] - sharp_pos[sv[d_sp]]) % k_sp
        for k in np.unique(n[dart]):
            w = dart_limit_weights(int(k))
            L[s0[dart & (n == k)]] = w[0]
            sel = k_sp == k
            L[slot[d_sp[sel]]] = w[1 + rel[sel]]

    # ---- corners: V; tangents along the first two spokes
    corner = rule == CORNER
    if corner.any():
        L[s0[corner]] = 1.0
        T1[s0[corner]] = -3.0
        T2[s0[corner]] = -3.0
        c_sp = np.flatnonzero(rule_sp == CORNER)
        T1[slot[c_sp[pos[c_sp] == 0]]] = 3.0
        T2[slot[c_sp[pos[c_sp] == 1]]] = 3.0

    # ---- creases (and boundaries): the cubic B-spline along the two sharp spokes
    crease = rule == CREASE
    if crease.any():
        L[s0[crease]] = 4.0 / 6.0
        c_sp = np.flatnonzero(rule_sp == CREASE)
        cr = c_sp[sp_sharp[c_sp]]
        L[slot[cr]] = 1.0 / 6.0
        cr = cr[np.lexsort((pos[cr], sv[cr]))].reshape(-1, 2)  # (leading, trailing) per vertex
        cv = sv[cr[:, 0]]
        ce0 = np.zeros(nv, dtype=np.int64)
        ce1 = np.zeros(nv, dtype=np.int64)
        ce0[cv], ce1[cv] = pos[cr[:, 0]], pos[cr[:, 1]]
        T1[slot[cr[:, 0]]] = 1.5
        T1[slot[cr[:, 1]]] = -1.5
        k = (ce1 - ce0 - 1)[cv]                    # smooth spokes between the two sharp ones
        theta = np.pi / (k + 1.0)
        root3 = np.sqrt(3.0)
        w_end = np.select([k == 0, k == 1, k == 2], [3.0, 0.0, -root3 / 2], -3.0 * np.sin(theta))
        T2[s0[cv]] = np.select([k == 0, k == 1, k == 2], [-6.0, -3.0, -root3], 0.0)
        T2[slot[cr[:, 0]]] = w_end
        T2[slot[cr[:, 1]]] = w_end
        iv = sv[c_sp]
        inside = c_sp[(pos[c_sp] > ce0[iv]) & (pos[c_sp] < ce1[iv])]
        iv = sv[inside]
        ki = (ce1 - ce0 - 1)[iv].astype(float)
        th = np.pi / (ki + 1.0)
        i = (pos[inside] - ce0[iv]).astype(float)
        T2[slot[inside]] = np.select([ki == 1, ki == 2], [3.0, root3],
                                     6.0 * (1.0 - np.cos(th)) * np.sin(i * th))
    indptr = start.astype(idx.dtype)
    out = []
    for data in (L, T1, T2):
        mat = sp.csr_matrix((data, idx if plain else idx.copy(), indptr if plain else
                             indptr.copy()), shape=(nv, nv))
        if not plain:
            mat.eliminate_zeros()
        out.append(mat)
    return tuple(out)


@njit
def _smooth_limit_rows(start, ev, rank, n, chi, rule, cos_t, sin_t, nmax, idx, L, T1, T2):
    """The rows ``[V, spokes counter-clockwise]`` of every vertex (columns into ``idx``) and
    the smooth weights: ``1 - n chi`` and ``chi`` at smooth vertices (rule 0), the cos / sin
    tangents at smooth vertices and darts (rule -1); other rules are filled in after."""
    for v in range(len(n)):
        idx[start[v]] = v
        if rule[v] == 0:
            L[start[v]] = 1.0 - n[v] * chi[v]
    for e in range(len(ev)):
        for end in range(2):
            v = ev[e, end]
            k = rank[e, end]
            slot = start[v] + 1 + k
            idx[slot] = ev[e, 1 - end]
            r = rule[v]
            if r == 0:
                L[slot] = chi[v]
            if r <= 0:
                T1[slot] = cos_t[n[v] * nmax + k]
                T2[slot] = sin_t[n[v] * nmax + k]

"""Sharpness bookkeeping shared by the primal schemes (Catmull-Clark, Loop): SPEC §2, §6.

The semantics are OpenSubdiv's (``Sdc::Crease``, ``Sdc::Scheme::ComputeEdgeVertexMask`` /
``ComputeVertexVertexMask``, ``Far::TopologyRefinerFactory``), checked against its sources:

- Sharpness ``>= 10`` is infinitely sharp (held as ``inf``); boundary edges are always infinitely
  sharp, whatever the boundary mode. ``edge-and-corner`` also makes every boundary vertex with one
  incident face an infinitely sharp corner. ``none`` keeps the geometry of ``edge-only`` and makes
  every face at a boundary vertex that has a boundary edge not tagged infinitely sharp a *hole*
  (:func:`effective_holes`): the face stays in the topology (it still shapes its neighbours) and is
  flagged in ``Cage.face_holes``, which its children inherit.
- Decay per level (``uniform``): ``s -> s - 1`` when ``s > 1``, else 0; ``inf`` stays ``inf``.
  Vertex sharpness always decays uniformly. ``chaikin``, per end of an edge: with ``k`` other
  semi-sharp (``0 < s < inf``) edges at that end of mean ``a``: ``max(0, 3/4 s + 1/4 a - 1)``,
  or ``s - 1`` when ``k = 0``.
- Vertex rule from the number of edges with sharpness ``> 0``: 0 or 1 (dart) SMOOTH, 2 CREASE,
  3 or more CORNER; vertex sharpness ``> 0`` makes a CORNER. The parent rule uses this level's
  values, the child rule the decayed ones (the child edge at this vertex's end). Where they
  differ the masks are blended: parent weight = mean parent sharpness of the features (edges and
  the vertex) that are sharp now and smooth in the child, clamped to 1
  (``ComputeFractionalWeightAtVertex``). This weight jumps where features of different sharpness
  meet at a vertex (OpenSubdiv's surfaces do too); a crease of one sharpness s is continuous in s.
- Edge point: smooth rule for ``s = 0``; midpoint if both child edges are still sharp; otherwise
  ``s * midpoint + (1 - s) * smooth``. With ``uniform`` that is ``s <= 1``; with ``chaikin`` an
  edge of ``s < 1`` may stay sharp, and one of ``s > 1`` whose child at one end decays to 0 gets
  the weight ``s > 1`` (``ComputeEdgeVertexMask`` does not clamp it; kept, so that surfaces are
  OpenSubdiv's to rounding, checked against its library).
"""

import numpy as np

from ..cage import INFINITE_SHARPNESS

SMOOTH, CREASE, CORNER = 0, 1, 2


def infinite(s):
    """Sharpness values with ``>= 10`` (OpenSubdiv's SHARPNESS_INFINITE) as ``inf``."""
    s = np.array(s, dtype=float)
    s[s >= INFINITE_SHARPNESS] = np.inf
    return s


def effective_edge_sharpness(cage):
    """Edge sharpness with boundary edges infinitely sharp and >= 10 as ``inf``."""
    s = infinite(cage.edge_sharpness)
    s[cage.topology.boundary_edge_mask] = np.inf
    return s


def effective_vertex_sharpness(cage):
    """Vertex sharpness, with the corners that ``edge-and-corner`` adds (one incident face)."""
    v = infinite(cage.vertex_sharpness)
    if cage.boundary == "edge-and-corner":
        t = cage.topology
        v[t.boundary_vertex_mask & (t.vertex_face_count == 1)] = np.inf
    return v


def effective_holes(cage):
    """Faces not emitted: ``cage.face_holes`` and, for boundary mode ``none``, the faces at a
    boundary vertex with a boundary edge whose own sharpness is finite (OpenSubdiv's
    ``VTX_BOUNDARY_NONE``).

    The rule gives the same faces at every level (children of holes stay holes), so it may be
    applied to a refined cage as well as to the cage."""
    holes = np.array(cage.face_holes, dtype=bool)
    if cage.boundary != "none":
        return holes
    t = cage.topology
    bd = t.boundary_edge_mask & ~np.isinf(infinite(cage.edge_sharpness))
    if not bd.any():
        return holes
    touched = np.zeros(t.n_vertices, dtype=bool)
    touched[t.edge_vertices[bd].ravel()] = True
    return holes | (np.bincount(t.he_face[touched[t.face_indices]], minlength=t.n_faces) > 0)


def visible_faces(cage):
    """Mask of the faces to emit (not holes, see :func:`effective_holes`)."""
    return ~effective_holes(cage)


def decay(s):
    """Sharpness one level down (``uniform``): ``s - 1`` where ``s > 1``, else 0; ``inf`` stays."""
    return np.where(s > 1.0, s - 1.0, 0.0)


def child_edge_sharpness(cage, s):
    """(n_e, 2) sharpness of the two children of each edge (at ``edge_vertices[e, 0]``, ``[e, 1]``).

    ``s`` is this level's effective sharpness. ``uniform``: both :func:`decay`. ``chaikin``: at each
    end ``max(0, 3/4 s + 1/4 a - 1)``, ``a`` the mean sharpness of the *other* semi-sharp (finite,
    > 0) edges at that end; :func:`decay` where there are none (``Sdc::Crease``).
    """
    s = np.asarray(s, dtype=float)
    if cage.crease_method != "chaikin":
        d = decay(s)
        return np.stack([d, d], axis=1)
    ev = cage.topology.edge_vertices
    nv = cage.n_vertices
    semi = np.isfinite(s) & (s > 0)
    s_semi = np.where(semi, s, 0.0)
    ssum = np.bincount(ev.ravel(), weights=np.repeat(s_semi, 2), minlength=nv)
    scnt = np.bincount(ev.ravel(), weights=np.repeat(semi, 2).astype(float), minlength=nv)
    out = np.empty((len(s), 2))
    for end in (0, 1):
        v = ev[:, end]
        other_cnt = scnt[v] - semi
        adj = np.where(other_cnt > 0, (ssum[v] - s_semi) / np.maximum(other_cnt, 1), s_semi)
        out[:, end] = np.where(semi, np.maximum(0.0, 0.75 * s_semi + 0.25 * adj - 1.0), 0.0)
    out[np.isinf(s)] = np.inf
    return out


def vertex_rules(cage, s_edge, s_vertex, s_edge_child, s_vertex_child):
    """Per vertex: parent rule, child rule and the weight of the parent rule (1 unless blended).

    ``s_edge_child`` is (n_e, 2) as from :func:`child_edge_sharpness`: the child edge at each end.
    """
    t = cage.topology
    ev = t.edge_vertices
    nv = cage.n_vertices
    sharp_p = s_edge > 0
    sharp_c = s_edge_child > 0
    n_p = np.bincount(ev.ravel(), weights=np.repeat(sharp_p, 2).astype(float), minlength=nv)
    n_c = np.bincount(ev.ravel(), weights=sharp_c.ravel().astype(float), minlength=nv)
    rule_p = _rule(n_p, s_vertex)
    rule_c = _rule(n_c, s_vertex_child)
    # ComputeFractionalWeightAtVertex: mean parent sharpness over the features that vanish
    vanish = sharp_p[:, None] & ~sharp_c
    s2 = np.repeat(np.where(np.isinf(s_edge), 0.0, s_edge), 2).reshape(-1, 2)
    t_sum = np.bincount(ev.ravel(), weights=np.where(vanish, s2, 0.0).ravel(), minlength=nv)
    t_cnt = np.bincount(ev.ravel(), weights=vanish.ravel().astype(float), minlength=nv)
    vv = (s_vertex > 0) & ~(s_vertex_child > 0)
    t_sum = t_sum + np.where(vv, s_vertex, 0.0)
    t_cnt = t_cnt + vv
    weight = np.where(t_cnt > 0, np.minimum(t_sum / np.maximum(t_cnt, 1), 1.0), 0.0)
    weight = np.where(rule_p == rule_c, 1.0, weight)
    return rule_p, rule_c, weight


def _rule(n_sharp, s_vertex):
    return np.where((n_sharp >= 3) | (s_vertex > 0), CORNER, np.where(n_sharp == 2, CREASE, SMOOTH))


def classify(cage, s_edge, s_vertex):
    """The rule of each vertex at this level (no blending): used by limit masks."""
    ev = cage.topology.edge_vertices
    n = np.bincount(ev.ravel(), weights=np.repeat(s_edge > 0, 2).astype(float),
                    minlength=cage.n_vertices)
    return _rule(n, s_vertex)


class LevelSharpness:
    """Everything one primal refinement step needs to know about sharpness (module docstring).

    Attributes
    ----------
    edge : (n_e,) effective edge sharpness; ``vertex`` : (n_v,) effective vertex sharpness
    edge_child : (n_e, 2) child edge sharpness at ``edge_vertices[e, 0]`` / ``[e, 1]``
    vertex_child : (n_v,) decayed vertex sharpness
    edge_weight : (n_e,) weight of the midpoint in each edge point (0 smooth, 1 sharp; above 1
        in OpenSubdiv's Chaikin case, see the module docstring)
    rule_parent, rule_child, weight : per vertex rules and the parent rule's weight
    holes : (n_f,) faces not emitted (:func:`effective_holes`)
    """

    def __init__(self, cage):
        t = cage.topology
        self.cage = cage
        self.edge = effective_edge_sharpness(cage)
        self.vertex = effective_vertex_sharpness(cage)
        self.plain = not ((self.edge[~t.boundary_edge_mask] > 0).any() or (self.vertex > 0).any())
        if self.plain:                       # only boundaries: no decay, no blending
            inf = np.isinf(self.edge)
            self.edge_child = np.where(inf, np.inf, 0.0)[:, None].repeat(2, axis=1)
            self.vertex_child = np.zeros(t.n_vertices)
            self.edge_weight = inf.astype(float)
            rule = np.where(t.boundary_vertex_mask, CREASE, SMOOTH)
            self.rule_parent = self.rule_child = rule
            self.weight = np.ones(t.n_vertices)
        else:
            self.edge_child = child_edge_sharpness(cage, self.edge)
            self.vertex_child = decay(self.vertex)
            both = (self.edge_child > 0).all(axis=1)       # child crease (inf: both inf)
            self.edge_weight = np.where(both, 1.0, self.edge)
            self.rule_parent, self.rule_child, self.weight = vertex_rules(
                cage, self.edge, self.vertex, self.edge_child, self.vertex_child)
        self.holes = effective_holes(cage)

    def vertex_terms(self):
        """``(rule, coef, ends)`` for SMOOTH, CREASE and CORNER: the per-vertex weight of that
        rule's mask, and for CREASE the (n_e, 2) mask of the edge ends it reads (the parent's
        sharp edges where the parent rule is a crease, else the child's)."""
        out = []
        p, c, w = self.rule_parent, self.rule_child, self.weight
        ev = self.cage.topology.edge_vertices
        for rule in (SMOOTH, CREASE, CORNER):
            coef = np.where(p == rule, w, 0.0) + np.where((c == rule) & (p != c), 1.0 - w, 0.0)
            ends = None
            if rule == CREASE:
                ends = np.empty((len(self.edge), 2), dtype=bool)
                for end in (0, 1):
                    v = ev[:, end]
                    ends[:, end] = np.where(p[v] == CREASE, self.edge > 0,
                                            self.edge_child[:, end] > 0)
            out.append((rule, coef, ends))
        return out

    def child_edge_values(self):
        """(n_e, 2) sharpness stored on the child edges: :attr:`edge_child`, except on boundary
        edges, which keep their own (decayed) value (they are infinitely sharp whatever it is)."""
        cs = self.edge_child
        bd = self.cage.topology.boundary_edge_mask
        if bd.any():
            cs = cs.copy()
            own = decay(infinite(self.cage.edge_sharpness[bd]))
            cs[bd] = own[:, None]
        return cs

    def child_vertex_values(self):
        """Sharpness stored on the child vertices of the old ones (the given values, decayed)."""
        return decay(infinite(self.cage.vertex_sharpness))

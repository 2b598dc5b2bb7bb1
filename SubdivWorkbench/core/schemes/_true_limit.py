"""True limit masks where semi-sharpness has not decayed at the requested level.

A limit mask assumes that the rules which apply at a vertex now apply at every level below. Where
an edge at the vertex (or the vertex itself) still has a finite sharpness ``s > 0``, the rules
change after ``ceil(s)`` more levels (crease -> smooth, corner -> crease ...), so the crease or
corner mask there is not the limit (OpenSubdiv applies it anyway). The true limit: refine on,
*locally*, until the sharpness at those vertices has decayed, then apply the limit mask there and
compose the local refinement matrices (the local matrix power): one sparse row per vertex, in the
columns of the level's points.

Locality (primal schemes: Catmull-Clark, Loop; a vertex keeps its index in the child, vertices
first): the one-ring of a vertex one level down — the vertex point, the edge points of its edges
and the points of its faces — depends only on the points of its face ring now, and the child
sharpness of its edges only on the sharpness of its edges. So each level is the refinement of the
face rings of the vertices alone (cropped again after every step); the wrong rules at the crop's
own boundary never reach a ring. Tangent rows are scaled by ``2^levels`` (derivatives with respect
to the parameter of the requested level).
"""

import numpy as np
import scipy.sparse as sp

from ..cage import Cage
from ..errors import CageError
from ..topology import Topology
from ._sharp import effective_edge_sharpness, effective_vertex_sharpness

#: schemes whose children keep the parent's vertex ids first (primal vertex points)
PRIMAL = ("catmull-clark", "loop")
#: at most this many local levels (sharpness >= 10 is infinite)
MAX_LEVELS = 12


def undecayed_vertices(cage):
    """Vertex ids with a finite positive sharpness on the vertex or on one of its edges."""
    t = cage.topology
    s = effective_edge_sharpness(cage)
    vs = effective_vertex_sharpness(cage)
    semi_e = np.isfinite(s) & (s > 0)
    semi_v = np.isfinite(vs) & (vs > 0)
    return np.unique(np.concatenate([t.edge_vertices[semi_e].ravel(),
                                     np.flatnonzero(semi_v)])).astype(np.int64)


def _ring_faces(t, vertices):
    r_off, r_he = t.vertex_rings()
    v = np.asarray(vertices, dtype=np.int64)
    counts = r_off[v + 1] - r_off[v]
    idx = np.repeat(r_off[v], counts) + (np.arange(counts.sum()) -
                                         np.repeat(np.cumsum(counts) - counts, counts))
    faces = t.he_face[r_he[idx]]
    return np.unique(faces[faces >= 0])


def crop(cage, faces):
    """``(sub-cage, vertex ids)``: the faces ``faces`` of ``cage`` with their sharpness, vertex
    sharpness and holes; ``vertex ids`` maps sub-cage vertices to cage vertices."""
    t = cage.topology
    faces = np.asarray(faces, dtype=np.int64)
    sizes = t.face_sizes[faces]
    offsets = np.zeros(len(faces) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    starts = t.face_offsets[faces]
    idx = np.repeat(starts, sizes) + (np.arange(offsets[-1]) - np.repeat(offsets[:-1], sizes))
    old = t.face_indices[idx]
    verts, local = np.unique(old, return_inverse=True)
    topo = Topology.from_faces(len(verts), offsets, local.astype(np.int64))
    old_edges = t.edge_lookup(verts[topo.edge_vertices])
    es = np.asarray(cage.edge_sharpness, dtype=float)[old_edges]
    vs = np.asarray(cage.vertex_sharpness, dtype=float)[verts]
    holes = np.asarray(cage.face_holes, dtype=bool)[faces]
    points = None if cage.points is None else cage.points[verts]
    boundary = "edge-only" if cage.boundary == "none" else cage.boundary
    sub = Cage.from_topology(points, topo, edge_sharpness=es, vertex_sharpness=vs,
                             boundary=boundary, crease_method=cage.crease_method,
                             default_knot=cage.default_knot,
                             face_holes=holes if holes.any() else None)
    return sub, verts


def ring_crop(cage, vertices, with_faces=False):
    """:func:`crop` of the face rings of ``vertices``, grown by the ring of any vertex where the
    rings meet without sharing an edge (non-manifold in the crop); the whole cage at worst.
    ``with_faces``: also the cage's face ids of the crop's faces (in order)."""
    t = cage.topology
    faces = _ring_faces(t, vertices)
    for _ in range(4):
        try:
            sub, verts = crop(cage, faces)
            return (sub, verts, faces) if with_faces else (sub, verts)
        except CageError as exc:
            verts = np.unique(t.face_indices[np.isin(t.he_face, faces)])
            bad = verts[np.asarray(getattr(exc, "indices", []), dtype=np.int64)]
            if not len(bad):
                break
            faces = np.union1d(faces, _ring_faces(t, bad))
    faces = np.arange(t.n_faces)
    sub, verts = crop(cage, faces)
    return (sub, verts, faces) if with_faces else (sub, verts)


def local_limit_rows(sub, cage, vertices):
    """``(L, T1, T2, levels)``: sparse rows (one per vertex of ``vertices``, columns: the points of
    ``cage``) of the true limit position and tangents, after ``levels`` local levels."""
    nv = cage.n_vertices
    local, keep = ring_crop(cage, vertices)
    pos = np.searchsorted(keep, vertices)
    M = sp.csr_matrix((np.ones(len(keep)), (np.arange(len(keep)), keep)), shape=(len(keep), nv))
    levels = 0
    while len(undecayed := np.intersect1d(undecayed_vertices(local), pos)):
        if levels >= MAX_LEVELS:
            raise CageError(f"limit: sharpness still active after {levels} local levels at "
                            f"vertex {int(keep[undecayed[0]]) if levels == 0 else int(vertices[0])}")
        plan = sub.plan(local, 1)
        S = plan.matrix()
        child = plan.result
        # crop to the face rings of the vertices again (vertex ids are kept: primal schemes)
        nxt, keep2 = ring_crop(child, pos)
        M = (S[keep2] @ M).tocsr()
        local, pos = nxt, np.searchsorted(keep2, pos)
        levels += 1
    masks = sub.limit_masks(local)
    scale = (1.0, 2.0 ** levels, 2.0 ** levels)
    return tuple((c * (m[pos] @ M)).tocsr() for c, m in zip(scale, masks)) + (levels,)


def exact_limit_masks(sub, cage, masks):
    """``masks`` (L, T1, T2 of ``cage``, or an operator with ``matrices()``) with the rows of the vertices whose semi-sharpness has not
    decayed replaced by their true limit (:func:`local_limit_rows`). Other schemes, and cages
    without such vertices, are returned unchanged."""
    if masks is None or getattr(sub, "name", None) not in PRIMAL:
        return masks
    vertices = undecayed_vertices(cage)
    if not len(vertices):
        return masks
    rows = local_limit_rows(sub, cage, vertices)[:3]
    if hasattr(masks, "matrices"):          # an operator (Subdivider.limit_operator)
        masks = masks.matrices()
    out = []
    n = cage.n_vertices
    keep = np.ones(n)
    keep[vertices] = 0.0
    place = sp.csr_matrix((np.ones(len(vertices)), (vertices, np.arange(len(vertices)))),
                          shape=(n, len(vertices)))
    for m, r in zip(masks, rows):
        m = sp.csr_matrix(m)
        out.append((sp.diags(keep) @ m + place @ r).tocsr())
    return tuple(out)

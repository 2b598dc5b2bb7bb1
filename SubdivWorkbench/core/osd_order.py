"""OpenSubdiv's numbering of refined vertices and faces (``vertex_order="opensubdiv"``).

The core numbers a refined level its own way (Catmull-Clark: old vertices, one per edge, one per
face; child face ``h`` of old corner ``h`` starts at its corner vertex). OpenSubdiv's uniform
refinement (``Far::TopologyRefiner``, checked against libosd 3.5) numbers it:

* vertices: the children of the old vertices, then of the faces (Catmull-Clark only), then of the
  edges, each in the old level's OpenSubdiv order;
* faces: the children of each old face, in its corner order (Loop: the three corner triangles,
  then the middle one ``E1, E2, E0``); a child of a quad (of a triangle, Loop) has its corner vertex
  at the position of that corner in the parent, ``E(j), V, ...`` rotated, a child of an n-gon starts
  at the corner vertex;
* edges (they order the next level's edge vertices): of the base level in the order the faces meet
  them, from ``v_j`` to ``v_j+1`` of the first face; of a refined level first those inside the old
  faces (per face and corner: Catmull-Clark ``F -> E(j)``, Loop ``E(j) -> E(j-1)``), then the two
  halves of each old edge (``E -> V`` at its first vertex, then at its second).

:func:`opensubdiv_order` follows these rules level by level on the topology alone (index
arithmetic, no geometry); :func:`reorder` applies them to a refined cage.
"""

import numpy as np

from .errors import CageError

SCHEMES = ("catmull-clark", "loop")


def _base_edges(t):
    """OpenSubdiv's base-level edges: core edge ids in the order the faces meet them, and the core
    vertex at each one's first end."""
    first = np.unique(t.he_edge, return_index=True)[1]   # the first half-edge of each edge
    order = np.argsort(first, kind="stable")
    return order.astype(np.int64), t.face_indices[first[order]].astype(np.int64)


def opensubdiv_order(topology, scheme, levels):
    """``(vertices, faces, rotation)`` of ``levels`` uniform levels of ``topology``: OpenSubdiv's
    vertex ``i`` is the core's vertex ``vertices[i]``, its face ``i`` the core's face ``faces[i]``
    with its corners shifted: OpenSubdiv corner ``k`` is the core's corner ``(k + rotation[i]) %
    n``."""
    from .schemes.loop import refine_loop
    from .topology import refine_primal
    if scheme not in SCHEMES:
        raise CageError(f"vertex_order='opensubdiv': OpenSubdiv has no {scheme!r} scheme "
                        f"({', '.join(SCHEMES)})")
    t = topology
    pv = np.arange(t.n_vertices, dtype=np.int64)
    pf = np.arange(t.n_faces, dtype=np.int64)
    rf = np.zeros(t.n_faces, dtype=np.int64)
    pe, e0 = _base_edges(t)
    for _ in range(levels):
        nv, ne, nh = t.n_vertices, t.n_edges, t.n_halfedges
        off = t.face_offsets.astype(np.int64)
        n = (off[pf + 1] - off[pf])                            # sizes of the OSD faces
        j = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)  # OSD corner of each child
        owner = np.repeat(np.arange(len(pf)), n)
        h = off[pf[owner]] + (j + rf[owner]) % n[owner]        # core corner of OSD corner j
        ev = t.edge_vertices
        at0 = ev[pe, 0] == e0                                   # OSD edge runs like the core's
        half0 = np.where(at0, 2 * pe, 2 * pe + 1)
        half1 = np.where(at0, 2 * pe + 1, 2 * pe)
        halves = np.stack([half0, half1], 1).ravel()
        if scheme == "catmull-clark":
            child = refine_primal(t)
            pv_c = np.concatenate([pv, nv + ne + pf, nv + pe])
            pf_c = h
            rf_c = np.where(n[owner] == 4, (4 - j) % 4, 0)
            pe_c = np.concatenate([2 * ne + h, halves])
            e0_c = np.concatenate([nv + ne + pf[owner], np.repeat(nv + pe, 2)])
        else:
            if (n != 3).any():
                raise CageError("vertex_order='opensubdiv': Loop needs a triangle cage")
            child = refine_loop(t)
            pv_c = np.concatenate([pv, nv + pe])
            # per OSD face: its three corner triangles, then the middle one
            corner_faces = h.reshape(-1, 3)
            pf_c = np.concatenate([corner_faces, (nh + pf)[:, None]], 1).ravel()
            rf_c = np.concatenate([((3 - j) % 3).reshape(-1, 3), ((1 + rf) % 3)[:, None]],
                                  1).ravel()
            pe_c = np.concatenate([2 * ne + h, halves])
            e0_c = np.concatenate([nv + t.he_edge[h].astype(np.int64), np.repeat(nv + pe, 2)])
        pv, pf, rf, pe, e0, t = pv_c, pf_c, rf_c, pe_c, e0_c, child
    return pv, pf, rf


def reorder(cage, out, scheme, levels):
    """``out`` (``cage`` refined ``levels`` times with ``scheme``) renumbered in OpenSubdiv's order:
    points (and normals), faces and their corners, edge and vertex sharpness, holes."""
    from .cage import Cage
    from .topology import Topology
    pv, pf, rf = opensubdiv_order(cage.topology, scheme, levels)
    t = out.topology
    inv = np.empty_like(pv)
    inv[pv] = np.arange(len(pv))
    off = t.face_offsets.astype(np.int64)
    n = off[pf + 1] - off[pf]
    offsets = np.concatenate([[0], np.cumsum(n)])
    k = np.arange(offsets[-1]) - np.repeat(offsets[:-1], n)
    owner = np.repeat(np.arange(len(pf)), n)
    corners = off[pf[owner]] + (k + rf[owner]) % n[owner]
    indices = inv[t.face_indices[corners]]
    topo = Topology.from_faces(len(pv), offsets, indices)
    attrs = out._attributes()
    es = attrs.pop("edge_sharpness")
    if es is not None:
        old = t.edge_lookup(pv[topo.edge_vertices])
        es = np.asarray(es)[old]
    vs = attrs.pop("vertex_sharpness")
    if vs is not None:
        vs = np.asarray(vs)[pv]
    holes = attrs.pop("face_holes")
    if holes is not None:
        holes = np.asarray(holes)[pf]
    knots = attrs.pop("edge_knots")
    if knots is not None:
        knots = np.asarray(knots)[t.edge_lookup(pv[topo.edge_vertices])]
    res = Cage.from_topology(None if out.points is None else out.points[pv], topo,
                             edge_sharpness=es, vertex_sharpness=vs, edge_knots=knots,
                             face_holes=holes, **attrs)
    normals = getattr(out, "normals", None)
    res.normals = None if normals is None else normals[pv]
    return res

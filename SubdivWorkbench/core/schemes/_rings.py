"""Row layout of vertex rules over counter-clockwise rings, for building CSR matrices directly.

A primal vertex rule's row is laid out ``[V, spoke_0 .. spoke_{n-1}, face_0 .. face_{m-1}]``:
``m`` corners (faces) and ``n = m`` spokes, plus one on a boundary (the incoming boundary edge).
Rows are then contiguous and already in row order, so no sort is needed to make the matrix.
"""

import numpy as np
import scipy.sparse as sp

from .._jit import njit


class RingRows:
    """Slots of every vertex row (see the module docstring) of topology ``t``."""

    def __init__(self, t):
        nv = t.n_vertices
        r_off, r_he = t.vertex_rings()
        bd = t.boundary_vertex_mask
        m = np.diff(r_off).astype(np.int32)
        n = m + bd
        nb = int(bd.sum())
        total = int(r_off[-1]) * 2 + nv + nb
        I = np.int32 if total < 2 ** 31 - 1 else np.int64
        nc = len(r_he)
        self.start = np.empty(nv + 1, dtype=I)        # row offsets (length nv + 1)
        self.corner_owner = np.empty(nc, dtype=I)
        self.face_slot = np.empty(nc, dtype=I)
        self.spoke_owner = np.empty(nc + nb, dtype=I)
        self.spoke_slot = np.empty(nc + nb, dtype=I)
        self.spoke_nb = np.empty(nc + nb, dtype=r_he.dtype)
        self.spoke_pos = np.empty(nc + nb, dtype=I)   # ring position of each spoke
        self._incoming = np.empty(nb, dtype=r_he.dtype)
        _ring_rows(r_off, r_he, t.he_tip, t.he_prev, t.face_indices, bd, self.start,
                   self.corner_owner, self.face_slot, self.spoke_owner, self.spoke_slot,
                   self.spoke_nb, self.spoke_pos, self._incoming)
        self.n_vertices = nv
        self.m = m
        self.n = n
        self.corner = r_he                       # corner half-edge of each face slot
        self.face = t.he_face[r_he]
        self._t = t
        self.nnz = total

    @property
    def spoke_edge(self):
        """Edge of each spoke (made on first use: only sharp-rule vertices need it)."""
        if getattr(self, "_spoke_edge", None) is None:
            he_edge = self._t.he_edge
            self._spoke_edge = np.concatenate([he_edge[self.corner], he_edge[self._incoming]])
        return self._spoke_edge

    def columns(self, face_col0=0, face_cols=None):
        """Column of every slot: V, the spoke neighbours, ``face_col0 + face`` (or
        ``face_cols``, one per corner, e.g. the vertex opposite in a quad)."""
        idx = np.empty(self.nnz, dtype=np.int32 if self.nnz < 2 ** 31 else np.int64)
        idx[self.start[:-1]] = np.arange(self.n_vertices)
        idx[self.spoke_slot] = self.spoke_nb
        idx[self.face_slot] = face_col0 + self.face if face_cols is None else face_cols
        return idx

    def values(self, self_w, spoke_w, face_w):
        """Weights of every slot from per-vertex, per-spoke and per-corner weights."""
        val = np.empty(self.nnz)
        val[self.start[:-1]] = self_w
        val[self.spoke_slot] = spoke_w
        val[self.face_slot] = face_w
        return val

    def fill(self, self_w, spoke_w, face_w, face_col0, face_cols=None):
        """``(columns, values)`` of the vertex rows."""
        return self.columns(face_col0, face_cols), self.values(self_w, spoke_w, face_w)

    def matrix(self, idx, val, n_cols):
        """CSR matrix of these rows (explicit zeros kept; ``idx`` may be shared)."""
        return sp.csr_matrix((val, idx, self.start.astype(idx.dtype, copy=False)),
                             shape=(self.n_vertices, n_cols))


@njit
def _ring_rows(r_off, r_he, he_tip, he_prev, face_indices, bd, start, corner_owner, face_slot,
               spoke_owner, spoke_slot, spoke_nb, spoke_pos, incoming):
    """Fill the slot arrays of :class:`RingRows` in one pass: corner spokes in ring order first,
    then one incoming boundary spoke per boundary vertex (in vertex order)."""
    nc = len(r_he)
    k = 0
    j = 0
    for v in range(len(r_off) - 1):
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        start[v] = k
        n = m + (1 if bd[v] else 0)
        for i in range(m):
            c = a + i
            h = r_he[c]
            corner_owner[c] = v
            spoke_owner[c] = v
            spoke_slot[c] = k + 1 + i
            face_slot[c] = k + 1 + n + i
            spoke_nb[c] = he_tip[h]
            spoke_pos[c] = i
        if bd[v]:
            h = he_prev[r_he[b - 1]]
            incoming[j] = h
            spoke_owner[nc + j] = v
            spoke_slot[nc + j] = k + 1 + m
            spoke_nb[nc + j] = face_indices[h]
            spoke_pos[nc + j] = m
            j += 1
        k += 1 + n + m
    start[len(r_off) - 1] = k


def csr_from_blocks(blocks, shape):
    """CSR matrix from consecutive row blocks ``(row_offsets, indices, data)``; explicit zeros
    are dropped."""
    indptr = [np.zeros(1, dtype=np.int64)]
    base = 0
    for off, _, _ in blocks:
        indptr.append(base + np.asarray(off[1:], dtype=np.int64))
        base += int(off[-1])
    indptr = np.concatenate(indptr)
    small = base < 2 ** 31 - 1 and shape[1] < 2 ** 31 - 1
    dt = np.int32 if small else np.int64
    indices = np.concatenate([np.asarray(b[1], dtype=dt) for b in blocks])
    data = np.concatenate([b[2] for b in blocks])
    m = sp.csr_matrix((data, indices, indptr.astype(dt)), shape=shape)
    if (data == 0).any():
        m.eliminate_zeros()
    return m

"""Row layout of vertex rules over counter-clockwise rings, for building CSR matrices directly.

A primal vertex rule's row is laid out ``[V, spoke_0 .. spoke_{n-1}, face_0 .. face_{m-1}]``:
``m`` corners (faces) and ``n = m`` spokes, plus one on a boundary (the incoming boundary edge).
Rows are then contiguous and already in row order, so no sort is needed to make the matrix.
"""

import numpy as np
import scipy.sparse as sp


class RingRows:
    """Slots of every vertex row (see the module docstring) of topology ``t``."""

    def __init__(self, t):
        nv = t.n_vertices
        r_off, r_he = t.vertex_rings()
        m = np.diff(r_off).astype(np.int32)
        bd = t.boundary_vertex_mask
        n = m + bd
        start = np.zeros(nv + 1, dtype=np.int64)
        np.cumsum(1 + n + m, out=start[1:])
        small = start[-1] < 2 ** 31 - 1
        I = np.int32 if small else np.int64
        start = start.astype(I)
        owner = np.repeat(np.arange(nv, dtype=I), m)
        k = np.arange(len(r_he), dtype=I) - r_off[owner].astype(I)
        bdv = np.flatnonzero(bd).astype(I)
        incoming = t.he_prev[r_he[r_off[bdv + 1] - 1]]
        self.n_vertices = nv
        self.start = start                       # row offsets (length nv + 1)
        self.m = m
        self.n = n
        self.corner = r_he                       # corner half-edge of each face slot
        self.corner_owner = owner
        first = start[owner] + 1 + k
        self.face_slot = first + n[owner]
        self.spoke_owner = np.concatenate([owner, bdv])
        self.spoke_slot = np.concatenate([first, start[bdv] + 1 + m[bdv]])
        self.spoke_nb = np.concatenate([t.he_tip[r_he], t.face_indices[incoming]])
        self._t, self._incoming = t, incoming
        self.spoke_pos = np.concatenate([k, m[bdv]])   # ring position of each spoke
        self.face = t.he_face[r_he]
        self.nnz = int(start[-1])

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

    def slot_codes(self, nmax):
        """Per slot ``n * (2K + 1) + role``, ``K = nmax + 1``: role 0 for V, ``1 + k`` for spoke
        k, ``1 + K + k`` for corner k. Weights that depend only on the valence and the slot are
        then ``table.take(codes)``."""
        K = nmax + 1
        W = 2 * K + 1
        code = np.empty(self.nnz, dtype=np.int32)
        code[self.start[:-1]] = self.n * W
        base = self.n[self.spoke_owner] * W + 1
        code[self.spoke_slot] = base + self.spoke_pos
        m = len(self.face_slot)
        code[self.face_slot] = base[:m] + K + self.spoke_pos[:m]
        return code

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

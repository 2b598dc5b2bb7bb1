"""Refined topology made by index arithmetic agrees with topology rebuilt from the faces."""

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, subdivide
from SubdivWorkbench.core.topology import Topology

from .shapes import mixed_cage, open_grid, torus


def ring_is_ccw(t):
    off, cor = t.vertex_rings()
    assert sorted(cor.tolist()) == list(range(t.n_halfedges))
    owner = np.repeat(np.arange(t.n_vertices), np.diff(off))
    assert (t.face_indices[cor] == owner).all()
    inner_step = np.ones(len(cor), dtype=bool)
    inner_step[off[1:] - 1] = False
    k = np.flatnonzero(inner_step)
    assert (t.he_rot[cor[k]] == cor[k + 1]).all()
    last, first = cor[off[1:] - 1], cor[off[:-1]]
    bd = t.boundary_vertex_mask
    assert (t.he_twin[first[bd]] < 0).all()
    assert (t.he_rot[last[~bd]] == first[~bd]).all()
    assert (t.he_ring_position[cor] == np.arange(len(cor)) - off[owner]).all()


@pytest.mark.parametrize("scheme", ["catmull-clark", "doo-sabin"])
@pytest.mark.parametrize("make", [mixed_cage, open_grid, torus])
def test_refined_topology_matches_a_rebuild(scheme, make):
    cage = Cage(*make())
    for levels in (1, 2, 3):
        out = subdivide(cage, scheme, levels)
        t = out.topology
        fresh = Topology.from_faces(out.n_vertices, out.face_offsets, out.face_indices)
        # boundaries (for Catmull-Clark by arithmetic from the parent) are those of the rebuild
        assert np.array_equal(t.boundary_vertex_mask, fresh.boundary_vertex_mask)
        bd_keys = np.sort(np.sort(t.edge_vertices[t.boundary_edge_mask], axis=1), axis=0)
        bd_fresh = np.sort(np.sort(fresh.edge_vertices[fresh.boundary_edge_mask], axis=1), axis=0)
        assert np.array_equal(np.unique(bd_keys, axis=0), np.unique(bd_fresh, axis=0))
        assert np.array_equal(t.he_twin, fresh.he_twin)
        assert t.n_edges == fresh.n_edges
        # the same set of edges, each once
        key = np.sort(t.edge_vertices, axis=1)
        key_f = np.sort(fresh.edge_vertices, axis=1)
        assert np.array_equal(np.unique(key, axis=0), np.unique(key_f, axis=0))
        assert len(np.unique(key, axis=0)) == t.n_edges
        ring_is_ccw(t)
        ring_is_ccw(fresh)

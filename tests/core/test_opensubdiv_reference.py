"""Surfaces against OpenSubdiv's own library (issue 6: a cage made elsewhere looks the same here).

``osd_reference/reference.npz`` holds cages refined two levels, with their limit points and
normals, by libosdCPU 3.5 (``osd_reference/osd_refine.cpp``, written by ``make_reference.py``):
Loop and Catmull-Clark, semi-sharp edges of different sharpness meeting at vertices, semi-sharp
corners, ``uniform`` and ``chaikin``, the three boundary modes, hole tags.

Compared: every refined point (as sets: the two number edges differently), the number of hole
faces, limit positions everywhere but at darts (OpenSubdiv applies the smooth limit mask there;
ours is the exact limit, see test_loop) and where semi-sharpness has not decayed at the level
(OpenSubdiv applies the mask of the current rule, ours is the limit of a deep refinement; our
masks alone are OpenSubdiv's there), and limit normals where the tangent plane is one
(smooth vertices; Loop's boundary creases too). At interior creases and corners the normal is
one-sided, of a span that depends on how each library orders a vertex's faces.
"""

import os

import numpy as np
import pytest
from scipy.spatial import cKDTree

from SubdivWorkbench.core import Cage, make_subdivider
from SubdivWorkbench.core.schemes._sharp import (SMOOTH, CREASE, classify,
                                                 effective_edge_sharpness,
                                                 effective_vertex_sharpness)
from SubdivWorkbench.core.schemes._true_limit import undecayed_vertices

REF = np.load(os.path.join(os.path.dirname(__file__), "osd_reference", "reference.npz"))
CASES = range(int(REF["count"]))


def case_cage(k):
    g = lambda name: REF[f"{k}/{name}"]          # noqa: E731
    offsets = np.concatenate([[0], np.cumsum(g("face_sizes"))])
    faces = [tuple(g("face_indices")[a:b]) for a, b in zip(offsets[:-1], offsets[1:])]
    cage = Cage(g("cage_points"), faces,
                sharpness={tuple(p): s for p, s in zip(g("sharp_pairs").tolist(),
                                                       g("sharp_values").tolist())},
                corner_sharpness=dict(zip(g("corner_ids").tolist(), g("corner_values").tolist())),
                boundary=str(g("boundary")), crease_method=str(g("method")),
                holes=g("holes").tolist())
    return str(g("scheme")), cage


def name(k):
    return f"{REF[f'{k}/scheme']}-{REF[f'{k}/method']}-{REF[f'{k}/boundary']}-{k}"


@pytest.mark.parametrize("k", CASES, ids=[name(k) for k in CASES])
def test_refined_points_holes_and_limits_are_opensubdivs(k):
    scheme, cage = case_cage(k)
    sub = make_subdivider(scheme)
    levels = int(REF["levels"])
    out = sub.refine(cage, levels)
    osd = REF[f"{k}/osd_points"]
    size = cage.bounding_size()
    assert len(osd) == out.n_vertices
    dist, idx = cKDTree(osd).query(out.points)          # our vertex i is OpenSubdiv's idx[i]
    assert dist.max() < 1e-12 * size
    assert len(np.unique(idx)) == len(idx)
    assert int(out.face_holes.sum()) == int(REF[f"{k}/osd_hole_count"])
    lim = sub.refine(cage, levels, limit=True)
    s_edge = effective_edge_sharpness(out)
    rule = classify(out, s_edge, effective_vertex_sharpness(out))
    n_sharp = np.bincount(out.edges[s_edge > 0].ravel(), minlength=out.n_vertices)
    dart = (rule == SMOOTH) & (n_sharp == 1)
    assert dart.sum() < 0.05 * out.n_vertices
    # where semi-sharpness has not decayed, OpenSubdiv applies the mask of the current rule (not
    # the limit; ours is the limit: below); our masks there are OpenSubdiv's
    live = np.zeros(out.n_vertices, dtype=bool)
    live[undecayed_vertices(out)] = True
    err = np.linalg.norm(lim.points - REF[f"{k}/osd_limit"][idx], axis=1)
    assert err[~dart & ~live].max() < 1e-12 * size
    masks_only = sub.limit_masks(out)[0] @ out.points
    err = np.linalg.norm(masks_only - REF[f"{k}/osd_limit"][idx], axis=1)
    assert err[~dart].max() < 1e-12 * size
    if live.any():                      # the true limit: a deep refinement's vertices
        s = np.concatenate([effective_edge_sharpness(out), effective_vertex_sharpness(out)])
        extra = int(np.ceil(s[np.isfinite(s)].max()))      # then every sharpness has decayed
        deep = sub.refine(cage, levels + extra, limit=True).points[:out.n_vertices]
        assert np.abs(lim.points - deep)[live].max() < 1e-12 * size
    one_plane = (rule == SMOOTH) & (n_sharp == 0) & ~live
    if scheme == "loop":
        one_plane |= (rule == CREASE) & out.topology.boundary_vertex_mask
    cos = np.einsum("ij,ij->i", lim.normals, REF[f"{k}/osd_normals"][idx])
    assert one_plane.sum() > 0.5 * out.n_vertices
    assert np.arccos(np.clip(cos[one_plane], -1, 1)).max() < 1e-6


@pytest.mark.parametrize("k", CASES, ids=[name(k) for k in CASES])
def test_vertex_order_opensubdiv_is_opensubdivs_index_by_index(k):
    """Issue 15, item 7: ``vertex_order="opensubdiv"`` numbers the refined vertices as libosd
    does: the stored points compare by index, not by nearest neighbour (the core's own order
    does not); limit points too, away from darts and undecayed sharpness (see above)."""
    scheme, cage = case_cage(k)
    sub = make_subdivider(scheme)
    levels = int(REF["levels"])
    osd = REF[f"{k}/osd_points"]
    size = cage.bounding_size()
    mine = sub.refine(cage, levels)
    assert np.abs(mine.points - osd).max() > 1e-3 * size          # the core's own order differs
    out = sub.refine(cage, levels, vertex_order="opensubdiv")
    assert out.n_vertices == len(osd) and out.n_faces == mine.n_faces
    assert np.abs(out.points - osd).max() < 1e-12 * size
    assert int(out.face_holes.sum()) == int(REF[f"{k}/osd_hole_count"])
    # the same surface: every face of the core's output is a face of the reordered one
    def face_keys(c, ids):
        t = c.topology
        return sorted(tuple(sorted(ids[t.face_indices[a:b]].tolist()))
                      for a, b in zip(t.face_offsets[:-1], t.face_offsets[1:]))
    idx = cKDTree(out.points).query(mine.points)[1]
    assert face_keys(mine, idx) == face_keys(out, np.arange(out.n_vertices))
    # sharpness follows the vertices: the same refined edge sharpness by vertex pairs
    es_mine = dict(zip(map(tuple, np.sort(idx[mine.edges], 1).tolist()), mine.edge_sharpness))
    es_out = dict(zip(map(tuple, np.sort(out.edges, 1).tolist()), out.edge_sharpness))
    assert es_mine == es_out
    lim = sub.refine(cage, levels, limit=True, vertex_order="opensubdiv")
    plain = sub.refine(cage, levels, limit=True)
    assert np.abs(lim.points[idx] - plain.points).max() == 0.0
    assert np.abs(lim.normals[idx] - plain.normals).max() == 0.0


def test_vertex_order_opensubdiv_refuses_other_schemes():
    from SubdivWorkbench.core import CageError, subdivide
    from tests.core.shapes import CUBE_FACES, CUBE_POINTS
    cube = Cage(CUBE_POINTS, CUBE_FACES)
    with pytest.raises(CageError, match="OpenSubdiv has no 'doo-sabin'"):
        subdivide(cube, "doo-sabin", 1, vertex_order="opensubdiv")
    with pytest.raises(CageError, match="vertex_order must be"):
        subdivide(cube, "catmull-clark", 1, vertex_order="osd")
    out = subdivide(cube, "catmull-clark", 2, vertex_order="opensubdiv")
    assert out.n_vertices == 98 and out.n_faces == 96

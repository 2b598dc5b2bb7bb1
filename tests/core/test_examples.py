"""The example cages: what each promises, that they load and refine, and that the demo runs."""

import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, subdivide

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "examples")
NAMES = ["cube", "torus", "cross", "grid_open", "bracket", "crease_cube", "tri_blob", "rook"]


def load(name):
    return Cage.from_file(os.path.join(EXAMPLES, name + ".obj"))


def signed_volume(cage):
    p, t = cage.points, cage.triangles()
    return float(np.einsum("ij,ij->i", p[t[:, 0]], np.cross(p[t[:, 1]], p[t[:, 2]])).sum() / 6)


def test_every_example_is_committed():
    present = sorted(f[:-4] for f in os.listdir(EXAMPLES) if f.endswith(".obj"))
    assert sorted(NAMES) == [n for n in present if n in NAMES]


@pytest.mark.parametrize("name", NAMES)
def test_example_survives_two_levels_of_catmull_clark(name):
    cage = load(name)
    out = subdivide(cage, "catmull-clark", 2)
    h = len(cage.face_indices)
    v1, e1, f1 = cage.n_vertices + cage.n_edges + cage.n_faces, 2 * cage.n_edges + h, h
    assert out.n_vertices == v1 + e1 + f1 and out.n_faces == 4 * h
    assert np.isfinite(out.points).all()
    assert out.euler_characteristic == cage.euler_characteristic


@pytest.mark.parametrize("name, v, f, genus, closed", [
    ("cube", 8, 6, 0, True), ("crease_cube", 8, 6, 0, True), ("torus", 16, 16, 1, True),
    ("cross", 24, 22, 0, True), ("grid_open", 25, 16, 0, False), ("tri_blob", None, None, 0, True),
    ("bracket", None, None, 2, True), ("rook", None, None, 0, True)])
def test_example_counts_and_orientation(name, v, f, genus, closed):
    cage = load(name)
    if v is not None:
        assert (cage.n_vertices, cage.n_faces) == (v, f)
    loops = 0 if closed else 1
    assert cage.euler_characteristic == 2 - 2 * genus - loops
    assert (len(cage.boundary_edges) == 0) == closed
    if closed:
        assert signed_volume(cage) > 0                  # counter-clockwise seen from outside


def test_bracket_is_a_mechanical_part_with_ngons_and_extraordinary_vertices():
    cage = load("bracket")
    assert 300 <= cage.n_vertices <= 500
    sizes = set(cage.face_sizes.tolist())
    assert {3, 4, 5, 6} <= sizes
    assert {3, 5, 6} <= set(cage.valence.tolist())


def test_rook_is_the_benchmark_cage():
    cage = load("rook")
    assert 700 <= cage.n_vertices <= 850 and 700 <= cage.n_faces <= 850
    sizes = np.bincount(cage.face_sizes)
    assert sizes[4] > 0.9 * cage.n_faces and (sizes[3] > 0 or sizes[5:].sum() > 0)
    z = cage.points[:, 2]
    top = cage.points[z > z.max() - 1e-9]
    assert len(top) >= 8 * 4                             # the merlons' top corners


def test_tags_of_the_crease_cube_and_triangles_of_the_blob():
    cc = load("crease_cube")
    assert len(cc.sharpness) == 5 and cc.corner_sharpness == {0: 10.0}
    blob = load("tri_blob")
    assert set(blob.face_sizes.tolist()) == {3}
    assert {3, 5, 6} <= set(blob.valence.tolist())


def test_committed_examples_match_the_generator():
    spec = importlib.util.spec_from_file_location("make_examples",
                                                  os.path.join(EXAMPLES, "make_examples.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for name in NAMES:
        with open(os.path.join(EXAMPLES, name + ".obj")) as fh:
            assert fh.read() == mod.example_text(name), f"{name}.obj is stale: run make_examples"


def test_demo_makes_surfaces_and_pictures(tmp_path):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, "demo.py"), "--cages",
                           "cube,grid_open", "--levels", "2", "--outdir", str(tmp_path),
                           "--skip", "freecad_step", "--skip", "brep_step",  # tested in tests/app
                           "--skip", "nurss_figures_step"],
                          capture_output=True, text=True, timeout=300, cwd=str(tmp_path))
    assert done.returncode == 0, done.stdout + done.stderr
    made = sorted(os.listdir(tmp_path))
    assert "cube.png" in made and "grid_open.png" in made
    assert "cube-catmull-clark.obj" in made
    assert "cube-loop.obj" in made and "fan-triangulated" in done.stdout     # Loop on quads too
    assert "brep" not in made and "nurss" not in made                        # skipped steps
    out = Cage.from_file(str(tmp_path / "cube-catmull-clark.obj"))
    assert out.n_vertices == 98 and out.normals is not None
    with open(tmp_path / "cube.png", "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "surfaces" in done.stdout


def _demo_module():
    spec = importlib.util.spec_from_file_location("subdiv_demo", os.path.join(EXAMPLES, "demo.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_demo_loop_runs_on_the_fan_triangulation_with_the_tags():
    demo = _demo_module()
    cage = load("crease_cube")
    tri = demo.triangulated(cage)
    assert set(tri.face_sizes.tolist()) == {3} and tri.n_faces == 2 * cage.n_faces
    assert tri.sharpness == cage.sharpness and tri.corner_sharpness == cage.corner_sharpness


def test_demo_nurss_figures_step_without_the_module_is_skipped(tmp_path, monkeypatch, capsys):
    demo = _demo_module()
    monkeypatch.setattr(demo, "NURSS_FIGURES", str(tmp_path / "absent.py"))
    ctx = demo.Context(outdir=str(tmp_path))
    assert demo.run(ctx, [demo.nurss_figures_step]) == 0
    assert "skipped" in capsys.readouterr().out and ctx.figures == []

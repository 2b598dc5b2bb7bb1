"""The command line, run as users run it: ``/usr/bin/python3 -m SubdivWorkbench ...``."""

import json
import os
import subprocess
import sys
from collections import Counter

import pytest

from SubdivWorkbench import cli

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "examples")


def run(*args):
    env = dict(os.environ, PYTHONPATH=ROOT)
    return subprocess.run([sys.executable, "-m", "SubdivWorkbench", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)


def obj_facts(path):
    """Counts from the OBJ text itself, without the package: V, E, F, face sizes, valences."""
    nv, faces = 0, []
    with open(path) as fh:
        for line in fh:
            t = line.split()
            if t and t[0] == "v":
                nv += 1
            elif t and t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:]])
    edges = {frozenset((f[k], f[(k + 1) % len(f)])) for f in faces for k in range(len(f))}
    valence = Counter(v for e in edges for v in e)
    return nv, len(edges), len(faces), Counter(len(f) for f in faces), Counter(valence.values())


@pytest.mark.parametrize("name, genus", [("bracket", 2), ("torus", 1), ("rook", 0)])
def test_info_json_matches_counts_from_the_file(name, genus):
    path = os.path.join(EXAMPLES, name + ".obj")
    done = run("info", path, "--json")
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    nv, ne, nf, sizes, valences = obj_facts(path)
    assert (info["vertices"], info["edges"], info["faces"]) == (nv, ne, nf)
    assert info["euler_characteristic"] == nv - ne + nf == 2 - 2 * genus
    assert info["genus"] == genus and info["boundary_loops"] == 0 and info["components"] == 1
    assert {int(k): v for k, v in info["face_sizes"].items()} == dict(sizes)
    assert {int(k): v for k, v in info["valences"].items()} == dict(valences)
    assert info["half_edges"] == sum(k * n for k, n in sizes.items()) == 2 * ne


def test_info_text_open_grid_and_tags():
    done = run("info", os.path.join(EXAMPLES, "grid_open.obj"))
    assert done.returncode == 0, done.stderr
    lines = dict(line.split(":", 1) for line in done.stdout.splitlines())
    facts = {k: v.strip() for k, v in lines.items()}
    assert facts["vertices"] == "25" and facts["faces"] == "16" and facts["edges"] == "40"
    assert facts["boundary edges"] == "16" and facts["boundary loops"] == "1"
    assert facts["euler characteristic"] == "1" and facts["genus"] == "0"
    assert facts["valences"] == "2:4  3:12  4:9"
    done = run("info", os.path.join(EXAMPLES, "crease_cube.obj"), "--json")
    info = json.loads(done.stdout)
    assert (info["sharp_edges"], info["infinitely_sharp_edges"], info["semi_sharp_edges"],
            info["sharp_corners"]) == (5, 4, 1, 1)


def cc_counts(v, e, f, sizes, levels):
    """Catmull-Clark counts by Euler bookkeeping: V' = V+E+F, E' = 2E+H, F' = H, H' = 4H."""
    h = sum(sizes)
    for _ in range(levels):
        v, e, f, h = v + e + f, 2 * e + h, h, 4 * h
    return v, f


def test_subdivide_writes_the_refined_cage(tmp_path):
    src = os.path.join(EXAMPLES, "bracket.obj")
    out = tmp_path / "bracket2.obj"
    done = run("subdivide", src, str(out), "--levels", "2")
    assert done.returncode == 0, done.stderr
    nv, ne, nf, sizes, _ = obj_facts(src)
    v2, f2 = cc_counts(nv, ne, nf, list(sizes.elements()), 2)
    got_v, _, got_f, got_sizes, _ = obj_facts(str(out))
    assert (got_v, got_f) == (v2, f2) and set(got_sizes) == {4}
    assert f"{v2} vertices" in done.stdout


def test_subdivide_limit_writes_normals_and_other_formats(tmp_path):
    out = tmp_path / "cube.obj"
    done = run("subdivide", os.path.join(EXAMPLES, "cube.obj"), str(out), "--levels", "1",
               "--limit", "--scheme", "doo-sabin", "-v")
    assert done.returncode == 0, done.stderr
    text = out.read_text()
    assert text.count("\nvn ") == text.count("\nv ") == 24        # Doo-Sabin: 4 per face
    assert "level 1/1" in done.stderr                             # progress on stderr
    stl = tmp_path / "cube.stl"
    assert run("subdivide", os.path.join(EXAMPLES, "cube.obj"), str(stl), "--levels", "1",
               "-q").returncode == 0
    assert stl.stat().st_size == 84 + 50 * 48                      # 24 quads, 48 triangles


@pytest.mark.parametrize("args, text", [
    (["subdivide", "examples/missing.obj", "out.obj"], "missing.obj: cannot read"),
    (["info", "README.md"], "unknown file format '.md'"),
    (["subdivide", "examples/cube.obj", "cube.xyz"], "cube.xyz: unknown file format"),
])
def test_bad_input_exits_1_with_a_message(args, text):
    done = run(*args)
    assert done.returncode == 1
    assert text in done.stderr and "error" in done.stderr and done.stdout == ""


def test_invalid_cage_exits_1_naming_the_file_and_faces(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n")
    done = run("info", str(bad))
    assert done.returncode == 1
    assert str(bad) in done.stderr and "inconsistent orientation" in done.stderr


@pytest.mark.parametrize("args", [
    [], ["frobnicate"], ["subdivide", "examples/cube.obj"],
    ["subdivide", "examples/cube.obj", "o.obj", "--levels", "-1"],
    ["subdivide", "examples/cube.obj", "o.obj", "--scheme", "butterfly"],
    ["info", "examples/cube.obj", "--boundary", "sometimes"],
])
def test_usage_errors_exit_2(args):
    done = run(*args)
    assert done.returncode == 2 and "usage" in done.stderr


def test_registered_command_runs(capsys):
    seen = {}

    def add(parser):
        parser.add_argument("word")

    def go(args):
        seen["word"] = args.word
        return 7

    cli.register("echo-test", "test command", add, go)
    try:
        assert cli.main(["echo-test", "hello"]) == 7 and seen == {"word": "hello"}
    finally:
        del cli.COMMANDS["echo-test"]


def test_optional_command_module_is_loaded_only_if_present(tmp_path, monkeypatch, capsys):
    (tmp_path / "fake_analysis.py").write_text(
        '"""Fake analysis."""\n'
        "def cli_add_arguments(p):\n    p.add_argument('n', type=int)\n"
        "def cli_run(args):\n    print('analysed', args.n)\n    return 0\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(cli.OPTIONAL_COMMANDS, "fake", "fake_analysis")
    monkeypatch.setitem(cli.OPTIONAL_COMMANDS, "ghost", "no_such_module_here")
    assert cli.main(["fake", "3"]) == 0
    assert "analysed 3" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        cli.main(["ghost"])
    assert exc.value.code == 2

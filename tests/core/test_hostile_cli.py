"""The command line under hostile input (issue 13): one clear line and exit 1 for every bad
input, exit 2 for bad arguments, never a traceback or a hang; exit 0 quietly on a closed pipe."""

import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from SubdivWorkbench import cli

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CUBE = os.path.join(ROOT, "examples", "cube.obj")
ROOK = os.path.join(ROOT, "examples", "rook.obj")


def run(*args, timeout=60):
    env = dict(os.environ, PYTHONPATH=ROOT)
    return subprocess.run([sys.executable, "-m", "SubdivWorkbench", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def one_error_line(capsys):
    out = capsys.readouterr()
    lines = [ln for ln in out.err.splitlines() if not ln.startswith("warning:")]
    assert len(lines) == 1 and "error:" in lines[0] and "Traceback" not in out.err, out.err
    return lines[0]


def test_a_closed_pipe_exits_0_quietly():
    env = dict(os.environ, PYTHONPATH=ROOT)
    cmd = (f"set -o pipefail; {sys.executable} -m SubdivWorkbench info --json {ROOK} "
           f"| head -c 20 >/dev/null")
    for _ in range(3):                                # the race: head closes at any point
        done = subprocess.run(["bash", "-c", cmd], cwd=ROOT, env=env, capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 0 and done.stderr == "", done.stderr


def test_a_fifo_input_is_refused_at_once(tmp_path):
    fifo = tmp_path / "in.obj"
    os.mkfifo(fifo)
    done = run("info", str(fifo), timeout=30)
    assert done.returncode == 1 and "FIFO" in done.stderr and len(done.stderr.splitlines()) == 1


@pytest.mark.parametrize("levels", ["1000000000", "100000", "1" * 5000, "65", "2.9", "abc",
                                    "nan", "inf", ""])
def test_bad_levels_are_usage_errors_at_once(levels, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["subdivide", CUBE, "o.obj", "--levels", levels])
    assert exc.value.code == 2
    assert "levels" in capsys.readouterr().err


def test_levels_above_the_output_limit_give_one_line(tmp_path, capsys):
    assert cli.main(["subdivide", CUBE, str(tmp_path / "o.obj"), "--levels", "40"]) == 1
    assert "output size" in one_error_line(capsys)
    assert not os.path.exists(tmp_path / "o.obj")


@pytest.mark.parametrize("args", [["--valences", "3-100000000"], ["--curves", "1-100000"],
                                  ["--valences", "3,5,100000"], ["--level", "100000"],
                                  ["--valences", "12-3"], ["--intervals", "1,nan,1"]])
def test_analyse_arguments_are_bounded(args, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["analyse", "--no-plots", "--out", str(tmp_path), *args])
    assert exc.value.code == 2


GARBAGE = st.one_of(st.binary(max_size=200), st.text(max_size=200).map(str.encode))


@settings(max_examples=30, deadline=3000,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["obj", "off", "ply", "stl"]), GARBAGE,
       st.sampled_from(["info", "subdivide"]))
def test_any_bad_file_gives_exit_1_and_one_line(tmp_path, capsys, fmt, data, command):
    path = tmp_path / f"in.{fmt}"
    path.write_bytes(data)
    args = [command, str(path)] + ([str(tmp_path / "out.obj"), "--levels", "1", "-q"]
                                   if command == "subdivide" else [])
    capsys.readouterr()
    code = cli.main(args)
    if code == 0:                                    # a random text can be a valid tiny cage
        return
    assert code == 1
    assert str(path) in one_error_line(capsys)


def test_an_existing_output_survives_a_failed_run(tmp_path, capsys):
    out = tmp_path / "o.obj"
    out.write_text("previous")
    assert cli.main(["subdivide", CUBE, str(out), "--levels", "40"]) == 1
    assert out.read_text() == "previous"
    capsys.readouterr()
    assert cli.main(["subdivide", CUBE, str(tmp_path / "missing" / "o.obj"), "-q"]) == 1
    assert "does not exist" in one_error_line(capsys)


def test_an_internal_error_is_one_line(monkeypatch, capsys):
    def broken(args):
        raise ZeroDivisionError("boom")
    monkeypatch.setitem(cli.COMMANDS, "info", cli.Command("x", cli._info_arguments, broken))
    assert cli.main(["info", CUBE]) == 1
    assert "internal error: ZeroDivisionError" in one_error_line(capsys)


def test_memory_errors_are_one_line(monkeypatch, capsys):
    from SubdivWorkbench.core import io

    def no_memory(*a, **k):
        raise MemoryError
    monkeypatch.setattr(io, "_read_obj", no_memory)
    assert cli.main(["info", CUBE]) == 1
    assert "memory" in one_error_line(capsys)

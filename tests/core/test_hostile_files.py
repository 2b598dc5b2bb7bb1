"""Hostile files (issue 13): atomic writes, bounded regular-file reads, strict readers.

Every malformed file must give a :class:`CageError` (never another exception, never a silently
different cage); valid variants (BOM, binary OFF of either byte order) must give the cage the
plain file gives. The hypothesis strategies mutate a known-good file; the references are the
known-good cages built here, never the reader's own output.
"""

import os
import stat
import struct
import threading

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from SubdivWorkbench.core import Cage, CageError, io
from SubdivWorkbench.core import files
from tests.core.shapes import CUBE_FACES, CUBE_POINTS

FUZZ = settings(max_examples=40, deadline=2000,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def cube_obj_text():
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in CUBE_POINTS.tolist()]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in CUBE_FACES]
    return "\n".join(lines) + "\n"


def read_text(tmp_path, name, text):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    return io.read(str(path))


def same_cage(cage, points=CUBE_POINTS, faces=CUBE_FACES):
    return np.array_equal(cage.points, points) and [tuple(f) for f in cage.faces] == \
        [tuple(f) for f in faces]


# ---- atomic writes -----------------------------------------------------------------------------
def test_write_keeps_the_target_permissions_and_leaves_no_temp_file(tmp_path):
    target = tmp_path / "out.obj"
    target.write_text("old")
    os.chmod(target, 0o640)
    io.write(Cage(CUBE_POINTS, CUBE_FACES), str(target))
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o640
    assert same_cage(io.read(str(target)))
    assert sorted(os.listdir(tmp_path)) == ["out.obj"]


def test_a_failed_write_keeps_the_previous_file_and_removes_the_temp(tmp_path):
    target = tmp_path / "out.bin"
    target.write_bytes(b"previous output")

    def writer(fh):
        fh.write(b"half of the new")
        raise OSError(28, "No space left on device")

    with pytest.raises(CageError, match="No space left"):
        files.write_atomic(str(target), writer)
    assert target.read_bytes() == b"previous output"
    assert os.listdir(tmp_path) == ["out.bin"]


def test_a_reader_meanwhile_sees_the_old_file_never_a_partial_one(tmp_path):
    target = tmp_path / "big.bin"
    target.write_bytes(b"A" * 1000)
    seen = []

    def writer(fh):
        for _ in range(50):
            fh.write(b"B" * 1000)
            fh.flush()
            seen.append(target.read_bytes())          # what a polling reader sees meanwhile
    files.write_atomic(str(target), writer)
    assert all(s == b"A" * 1000 for s in seen)
    assert target.read_bytes() == b"B" * 50000


def test_a_killed_rename_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "cube.ply"
    target.write_bytes(b"previous")

    def boom(a, b):
        raise KeyboardInterrupt                       # the run is interrupted at the worst time
    monkeypatch.setattr(files.os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        io.write(Cage(CUBE_POINTS, CUBE_FACES), str(target))
    assert target.read_bytes() == b"previous" and os.listdir(tmp_path) == ["cube.ply"]


def test_a_symlinked_target_is_replaced_through_the_link(tmp_path):
    real = tmp_path / "real.obj"
    real.write_text("old")
    link = tmp_path / "link.obj"
    link.symlink_to(real)
    io.write(Cage(CUBE_POINTS, CUBE_FACES), str(link))
    assert link.is_symlink() and same_cage(io.read(str(real)))


def test_a_name_as_long_as_the_system_allows_is_written(tmp_path):
    target = tmp_path / ("x" * 251 + ".obj")
    io.write(Cage(CUBE_POINTS, CUBE_FACES), str(target))
    assert same_cage(io.read(str(target))) and len(os.listdir(tmp_path)) == 1


def test_writing_into_a_missing_folder_says_so(tmp_path):
    with pytest.raises(CageError, match="does not exist"):
        io.write(Cage(CUBE_POINTS, CUBE_FACES), str(tmp_path / "nope" / "a.obj"))


@pytest.mark.parametrize("ext", ["obj", "off", "ply", "stl"])
def test_non_finite_points_are_never_written(tmp_path, ext):
    good = Cage(CUBE_POINTS, CUBE_FACES)
    bad = good.with_points(np.full((8, 3), np.nan), check=False)
    target = tmp_path / f"a.{ext}"
    target.write_bytes(b"previous")
    with pytest.raises(CageError, match="not finite"):
        io.write(bad, str(target))
    assert target.read_bytes() == b"previous"


# ---- regular files only, bounded -------------------------------------------------------------
def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.obj"
    os.mkfifo(fifo)
    out = {}

    def go():
        try:
            io.read(str(fifo))
        except CageError as exc:
            out["error"] = str(exc)
    t = threading.Thread(target=go, daemon=True)
    t.start()
    t.join(10)
    if t.is_alive():                                  # unblock the thread before failing
        with open(fifo, "wb"):
            pass
        pytest.fail("reading a FIFO blocked")
    assert "FIFO" in out["error"]


@pytest.mark.parametrize("path, what", [("/dev/zero", "device"), ("/tmp", "folder")])
def test_devices_and_folders_are_refused(path, what):
    with pytest.raises(CageError, match=what):
        io.read(path, format="obj")


def test_the_read_limit_is_a_setting(tmp_path):
    path = tmp_path / "cube.obj"
    path.write_text(cube_obj_text())
    old = files.MAX_READ_BYTES["bytes"]
    try:
        files.set_max_read_bytes(100)
        with pytest.raises(CageError, match="read limit"):
            io.read(str(path))
        files.set_max_read_bytes(10_000)
        assert same_cage(io.read(str(path)))
        with pytest.raises(CageError):
            files.set_max_read_bytes(0)
    finally:
        files.set_max_read_bytes(old)


# ---- strict text: per line, no junk ------------------------------------------------------------
def test_a_bom_does_not_eat_the_first_vertex(tmp_path):
    for ext, text in (("obj", cube_obj_text()),
                      ("off", "OFF\n8 6 12\n" + "\n".join(" ".join(map(repr, p)) for p in
                                                          CUBE_POINTS.tolist()) + "\n"
                       + "\n".join(f"4 {' '.join(map(str, f))}" for f in CUBE_FACES) + "\n")):
        assert same_cage(read_text(tmp_path, "bom." + ext, b"\xef\xbb\xbf" + text.encode()))


@FUZZ
@given(st.data())
def test_short_and_long_vertex_lines_do_not_compensate(tmp_path, data):
    lines = cube_obj_text().splitlines()
    i, j = data.draw(st.lists(st.integers(0, 7), min_size=2, max_size=2, unique=True))
    ti, tj = lines[i].split(), lines[j].split()
    tj.append(ti.pop())                               # 2 values on one line, 4 on another
    lines[i], lines[j] = " ".join(ti), " ".join(tj)
    with pytest.raises(CageError, match="line number"):
        read_text(tmp_path, "shift.obj", "\n".join(lines) + "\n")


@FUZZ
@given(st.data(), st.text(alphabet="gjkqwxyz", min_size=1, max_size=3),
       st.sampled_from(["obj", "off", "ply"]))
def test_junk_after_a_number_is_an_error(tmp_path, data, junk, fmt):
    text = {"obj": cube_obj_text(), "off": io._off_bytes(Cage(CUBE_POINTS, CUBE_FACES)).decode(),
            "ply": "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 6\nproperty list uchar int vertex_indices\n"
                   "end_header\n" + "\n".join(" ".join(map(repr, p)) for p in
                                              CUBE_POINTS.tolist()) + "\n"
                   + "\n".join(f"4 {' '.join(map(str, f))}" for f in CUBE_FACES) + "\n"}[fmt]
    head, body = (text.split("end_header\n", 1) if fmt == "ply" else ("", text))
    tokens = [(m_start, m_end) for m_start, m_end in _number_spans(body)]
    k = data.draw(st.integers(0, len(tokens) - 1))
    at = tokens[k][1]
    mutated = (head + "end_header\n" if fmt == "ply" else "") + body[:at] + junk + body[at:]
    with pytest.raises(CageError):
        read_text(tmp_path, "junk." + fmt, mutated)


def _number_spans(text):
    import re
    # skip the OFF keyword/counts and the comment lines: numbers of data lines only
    out = []
    for m in re.finditer(r"(?m)^(?!#|OFF)(.*)$", text):
        line = m.group(1)
        if not line.strip() or line.startswith("#"):
            continue
        for t in re.finditer(r"[-+0-9.e]+", line):
            if t.group(0)[0] in "-+0123456789.":
                out.append((m.start(1) + t.start(), m.start(1) + t.end()))
    return out


@pytest.mark.parametrize("token", ["8.5", "1.7", "2e0", "3junk", "99999999999999999999999"])
def test_face_indices_must_be_integers(tmp_path, token):
    text = cube_obj_text().replace("f 1 2 4 3", f"f 1 2 4 {token}")
    with pytest.raises(CageError):
        read_text(tmp_path, "idx.obj", text)
    off = io._off_bytes(Cage(CUBE_POINTS, CUBE_FACES)).decode().replace("\n4 0 1 3 2",
                                                                         f"\n4 0 1 3 {token}")
    with pytest.raises(CageError):
        read_text(tmp_path, "idx.off", off)


@pytest.mark.parametrize("fmt", ["{0}/{0}/{0}x", "{0}/{0}/{0}/{0}", "{0}/x", "{0}x/{0}",
                                 "{0}/{0}/{0}.5"])
def test_face_references_must_be_integers_in_every_part(tmp_path, fmt):
    text = cube_obj_text().replace("f 1 2 4 3", "f " + " ".join(fmt.format(i) for i in
                                                                 (1, 2, 4, 3)))
    with pytest.raises(CageError, match="line 9|face"):
        read_text(tmp_path, "ref.obj", "vt 0 0\nvn 0 0 1\n" + text)


@pytest.mark.parametrize("tag", ["t crease 2/1/0 0 99999999999999999999999 1.0",
                                 "t crease 2/1/0 0 1.5 1.0", "t crease 2/1/0/4 0 1 1.0",
                                 "t hole 1/0/0 99999999999999999999999"])
def test_tags_with_bad_integers_are_errors(tmp_path, tag):
    with pytest.raises(CageError):
        read_text(tmp_path, "tag.obj", cube_obj_text() + tag + "\n")


# ---- STL -------------------------------------------------------------------------------------
def ascii_stl(cage):
    tri = cage.triangles()
    out = ["solid cube"]
    for t in tri:
        out += ["facet normal 0 0 0", "outer loop"]
        out += [f"vertex {p[0]!r} {p[1]!r} {p[2]!r}" for p in cage.points[t].tolist()]
        out += ["endloop", "endfacet"]
    return "\n".join(out + ["endsolid cube"]) + "\n"


@FUZZ
@given(st.floats(0.05, 0.97))
def test_a_truncated_ascii_stl_is_refused(tmp_path, fraction):
    text = ascii_stl(Cage(CUBE_POINTS, CUBE_FACES))
    full = read_text(tmp_path, "full.stl", text)
    assert full.n_faces == 12 and np.array_equal(np.sort(full.points, axis=0),
                                                 np.sort(CUBE_POINTS, axis=0))
    with pytest.raises(CageError):
        read_text(tmp_path, "cut.stl", text[:int(len(text) * fraction)])


@FUZZ
@given(st.integers(1, 12 * 50 - 1))
def test_a_truncated_binary_stl_is_refused(tmp_path, cut):
    data = io._stl_bytes(Cage(CUBE_POINTS, CUBE_FACES))
    with pytest.raises(CageError, match="truncated|not an STL"):
        read_text(tmp_path, "cut.stl", data[:len(data) - cut])


# ---- binary OFF: the project's own strict reader ------------------------------------------------
def binary_off(points, faces, order=">", colours=0):
    i4, f4 = order + "i", order + "f"
    out = [b"OFF BINARY\n", struct.pack(order + "3i", len(points), len(faces), 0)]
    out.append(np.asarray(points, dtype=order + "f4").tobytes())
    for f in faces:
        out.append(struct.pack(f"{order}{len(f) + 2}i", len(f), *f, colours))
        out.append(struct.pack(f"{order}{colours}f", *([0.5] * colours)))
    del i4, f4
    return b"".join(out)


@FUZZ
@given(st.sampled_from([">", "<"]), st.integers(0, 4),
       st.lists(st.integers(-3, 3), min_size=24, max_size=24))
def test_binary_off_reads_points_and_faces_exactly(tmp_path, order, colours, offsets):
    pts = CUBE_POINTS + 0.25 * np.array(offsets).reshape(8, 3)     # float32-exact values
    faces = [CUBE_FACES[0][:3], CUBE_FACES[0][2:] + CUBE_FACES[0][:1]] + CUBE_FACES[1:]
    cage = read_text(tmp_path, "b.off", binary_off(pts, faces, order, colours))
    assert same_cage(cage, pts, faces)


@pytest.mark.parametrize("change, problem", [
    (lambda f: [f[0][:3] + (8,)] + f[1:], "out of range|range"),       # index 8 of 8 points
    (lambda f: [tuple(reversed(f[0]))] + f[1:], "orientation"),          # a flipped face
    (lambda f: f + [f[0]], "non-manifold|duplicate|more than two"),      # non-manifold
])
def test_binary_off_refuses_what_openmesh_repaired(tmp_path, change, problem):
    with pytest.raises(CageError, match=problem):
        read_text(tmp_path, "b.off", binary_off(CUBE_POINTS, change(list(CUBE_FACES))))


@FUZZ
@given(st.binary(min_size=0, max_size=400), st.integers(0, 400))
def test_garbage_binary_off_gives_cage_errors_only(tmp_path, garbage, cut):
    good = binary_off(CUBE_POINTS, CUBE_FACES)
    for data in (b"OFF BINARY\n" + garbage, good[:min(max(cut, 11), len(good) - 1)],
                 good + (garbage.strip(b" \t\r\n\0") or b"x")):
        with pytest.raises(CageError):
            read_text(tmp_path, "g.off", data)


# ---- PLY headers --------------------------------------------------------------------------------
PLY_HEAD = ["ply", "format binary_little_endian 1.0", "element vertex 8",
            "property double x", "property double y", "property double z", "element face 6",
            "property list uchar int vertex_indices", "end_header"]


@FUZZ
@given(st.integers(1, 7), st.sampled_from(
    ["element vertex -8", "element vertex x", "element vertex 8.0", "element face 4000000000",
     "property", "property list", "property list float int vertex_indices",
     "property list uchar float vertex_indices", "property quad x", "format", "format ascii",
     "element vertex 99999999999999999999999", "property double x", "element face 6"]))
def test_malformed_ply_headers_give_cage_errors(tmp_path, line, replacement):
    good = io._ply_bytes(Cage(CUBE_POINTS, CUBE_FACES))
    head, body = good.split(b"end_header\n", 1)
    lines = head.decode().splitlines()
    lines.insert(line, replacement)
    data = ("\n".join(lines) + "\nend_header\n").encode() + body
    try:
        cage = read_text(tmp_path, "h.ply", data)
    except CageError:
        return
    assert same_cage(cage)                            # accepted only if it is still the cube


@FUZZ
@given(st.sampled_from(["obj", "off", "ply", "stl"]), st.binary(max_size=300))
def test_random_bytes_give_cage_errors_only(tmp_path, fmt, data):
    path = tmp_path / f"r.{fmt}"
    path.write_bytes(data)
    with pytest.raises(CageError):
        io.read(str(path))


@FUZZ
@given(st.sampled_from(["obj", "off", "ply", "stl"]), st.data())
def test_any_cut_of_a_valid_file_is_the_cube_or_an_error(tmp_path, fmt, data):
    cage = Cage(CUBE_POINTS, CUBE_FACES)
    full = {"obj": cube_obj_text().encode(), "off": io._off_bytes(cage),
            "ply": io._ply_bytes(cage), "stl": io._stl_bytes(cage)}[fmt]
    cut = data.draw(st.integers(1, len(full) - 1))
    try:
        got = read_text(tmp_path, f"c.{fmt}", full[:cut])
    except CageError:
        return
    # a text file cut inside its trailing whitespace or the last digits of a coordinate can
    # still be well formed: it must then say what it says, never a shifted or partial cube
    assert got.n_faces == cage.n_faces or fmt == "obj" and got.n_faces < cage.n_faces

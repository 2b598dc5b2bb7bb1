"""Cage files: OBJ (with OpenSubdiv-style tags), OFF, PLY, STL.

>>> cage = read("examples/crease_cube.obj")          # sharpness, corners, knots, holes from tags
>>> write(cage, "out/cube.ply")

OBJ, OFF (text and binary), PLY and STL are parsed and written here with numpy, in float64 and
with the faces exactly as the file gives them, so that a bad file reaches :class:`Cage`'s checks
(SPEC §9) and gets an error that names the faces. OpenMesh (``openmesh.read_polymesh``) reads only
``.om``: it stores points as float32 and repairs non-manifold input by duplicating vertices, which
is why the common formats do not go through it.

Readers accept regular files only, at most :data:`.files.MAX_READ_BYTES` (see
:func:`.files.set_max_read_bytes`); a UTF-8 byte-order mark is skipped; every line has the number
of values its statement needs, and a number with anything after it (``8.5`` for an index,
``8xyz``) is an error. Writers write atomically (:func:`.files.write_atomic`) and refuse
non-finite values.

OBJ tags (``t name nint/nfloat/nstring ints floats strings``, indices 0-based as in OpenSubdiv's
shape files, ``f`` indices 1-based as in every OBJ):

============================================  =================================================
``t crease 2/1/0 i j s``                      edge sharpness (``k`` ints: a chain of k-1 edges;
                                              1 float for all or k-1 floats)
``t corner 1/1/0 v s``                        vertex sharpness (k ints, 1 or k floats)
``t interpolateboundary 1/0/0 m``             0 none, 1 edge-and-corner, 2 edge-only
``t creasemethod 0/0/1 chaikin``              ``chaikin``, or ``uniform`` (OpenSubdiv: ``normal``)
``t hole 1/0/0 f``                            faces (0-based, k ints) that are holes
``t knot 2/1/0 i j d``                        knot interval at vertex i for edge ij (directed;
                                              2k ints as pairs, 1 or k floats)
============================================  =================================================

``t smoothtriangles 1/0/0 0`` is accepted (the standard Catmull-Clark rules on triangles); ``1``,
OpenSubdiv's smooth triangle weights (Bank/Smith), is refused with a ``CageError``. The
face-varying tags (``facevaryinginterpolateboundary``, ``facevaryingpropagatecorners``) have no
effect (no face-varying data is read) and say so in a warning. Other unknown tags are ignored with
a warning. Keyword options given to :func:`read` win over the
file's: ``boundary``, ``crease_method``, ``holes``, ``default_knot`` replace, the dictionaries
``sharpness``, ``corner_sharpness``, ``knots`` are merged entry by entry.
"""

import os
import re
import warnings

import numpy as np

from .cage import Cage
from .errors import CageError
from .files import read_regular, write_atomic

INDEX = np.int64

#: extension -> format name
FORMATS = {".obj": "obj", ".off": "off", ".ply": "ply", ".stl": "stl", ".om": "openmesh"}

#: formats that :func:`write` writes
WRITABLE = ("obj", "off", "ply", "stl")

_BOUNDARY_CODES = {0: "none", 1: "edge-and-corner", 2: "edge-only"}
_CREASE_NAMES = {"uniform": "uniform", "normal": "uniform", "chaikin": "chaikin"}
_BOM = b"\xef\xbb\xbf"
_INT64_MAX = np.iinfo(np.int64).max


# ---- public ---------------------------------------------------------------------------------
def read(path, format=None, **cage_options):
    """The :class:`Cage` stored in ``path`` (format from the extension unless ``format``).

    ``cage_options`` go to :class:`Cage` (``boundary``, ``sharpness``, ...), over the file's tags.
    Raises :class:`CageError` naming the file for a missing or unreadable file, an unknown format,
    a malformed file or an invalid cage.
    """
    path = os.fspath(path)
    fmt = format_of(path, format)
    data = read_regular(path)
    if fmt != "openmesh" and data.startswith(_BOM):
        data = data[len(_BOM):]
    reader = {"obj": _read_obj, "off": _read_off, "ply": _read_ply, "stl": _read_stl,
              "openmesh": _read_openmesh}[fmt]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            points, offsets, indices, options, normals = reader(data, path)
            options = _merge_options(options, cage_options)
            cage = Cage(points, (offsets, indices), **options)
        except CageError as exc:
            raise CageError(f"{path}: {exc}", exc.indices) from None
        except MemoryError:
            raise CageError(f"{path}: not enough memory to read it") from None
    for w in caught:
        warnings.warn(f"{path}: {w.message}", w.category, stacklevel=2)
    if normals is not None:
        cage.normals = normals[cage.point_map >= 0]
    return cage


def write(cage, path, format=None):
    """Write ``cage`` to ``path`` (format from the extension unless ``format``).

    OBJ keeps every tag (sharpness, corners, knots, holes, boundary mode, crease method) and the
    normals (``vn``) when ``cage.normals`` is set; OFF and PLY keep points and polygons; STL is a
    binary STL of the fan triangulation (``cage.triangles()``).
    """
    path = os.fspath(path)
    fmt = writable_format(path, format)
    if cage.points is None:
        raise CageError(f"{path}: the cage has no points to write")
    check_finite(cage.points, f"{path}: not written: points")
    normals = getattr(cage, "normals", None)
    if normals is not None:
        check_finite(normals, f"{path}: not written: normals")
    encode = {"obj": _obj_bytes, "off": _off_bytes, "ply": _ply_bytes, "stl": _stl_bytes}[fmt]
    payload = encode(cage)
    write_atomic(path, payload)


def check_finite(values, what):
    """Raise :class:`CageError` (``what`` and the first rows) where ``values`` has NaN or inf."""
    v = np.asarray(values, dtype=float)
    if v.size and not np.isfinite(v).all():
        rows = np.flatnonzero(~np.isfinite(v.reshape(len(v), -1)).all(axis=1))
        from .errors import fail
        fail(f"{what} not finite at", rows)


# ---- helpers --------------------------------------------------------------------------------
def format_of(path, format=None):
    """The format name (``"obj"``, ``"off"``, ``"ply"``, ``"stl"``, ``"openmesh"``) for ``path``,
    from ``format`` or the extension; :class:`CageError` if unknown."""
    path = os.fspath(path)
    if format is not None:
        fmt = str(format).lower().lstrip(".")
        fmt = FORMATS.get("." + fmt, fmt)
        if fmt not in FORMATS.values():
            raise CageError(f"{path}: unknown format {format!r}; use one of "
                            f"{', '.join(sorted(set(FORMATS.values())))}")
        return fmt
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise CageError(f"{path}: unknown file format {ext or '(no extension)'!r}; "
                        f"use one of {', '.join(FORMATS)}")
    return FORMATS[ext]


def writable_format(path, format=None):
    """Like :func:`format_of`, but only for the formats :func:`write` writes."""
    fmt = format_of(path, format)
    if fmt not in WRITABLE:
        raise CageError(f"{os.fspath(path)}: cannot write {fmt} files; use one of "
                        f"{', '.join('.' + f for f in WRITABLE)}")
    return fmt


def _merge_options(from_file, given):
    out = dict(from_file)
    for key, value in given.items():
        if key in ("sharpness", "corner_sharpness", "knots") and key in out and value is not None:
            merged = dict(out[key])
            merged.update(dict(value))
            out[key] = merged
        else:
            out[key] = value
    return out


def _offsets(sizes):
    offsets = np.zeros(len(sizes) + 1, dtype=INDEX)
    np.cumsum(sizes, out=offsets[1:])
    return offsets


def _floats(tokens, what):
    try:
        return np.array(tokens, dtype=float)
    except (ValueError, OverflowError):
        bad = next((t for t in tokens if not _is_float(t)), "?")
        raise CageError(f"{what}: {bad!r} is not a number") from None


def _ints(tokens, what):
    try:
        return np.array(tokens, dtype=INDEX)
    except (ValueError, OverflowError):
        bad = next((t for t in tokens if not _is_int(t)), None)
        if bad is None:
            bad = next((t for t in tokens if abs(int(t)) > _INT64_MAX), "?")
            raise CageError(f"{what}: {bad!r} is out of range") from None
        raise CageError(f"{what}: {bad!r} is not an integer") from None


def _is_float(t):
    try:
        float(t)
        return True
    except (ValueError, OverflowError):
        return False


def _is_int(t):
    try:
        int(t)
        return True
    except (ValueError, OverflowError):
        return False


def _int(token, what):
    """One integer token, strictly (no ``8.5``, no ``8xyz``), within int64."""
    try:
        value = int(token)
    except (ValueError, TypeError):
        raise CageError(f"{what}: {token!r} is not an integer") from None
    if abs(value) > _INT64_MAX:
        raise CageError(f"{what}: {token!r} is out of range")
    return value


def _text(data, path):
    if b"\0" in data[:4096]:
        raise CageError("binary data where text was expected")
    if data.startswith(_BOM):
        data = data[len(_BOM):]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def _face_block(offsets, indices, k, ids):
    """(len(ids), k) indices of the faces ``ids`` (all of size k)."""
    return indices[offsets[ids][:, None] + np.arange(k)]


def _format_faces(offsets, indices, prefix, item, per_index=1, base=0, counted=False):
    """One text line per face, in face order, built per face size with one ``%`` each.

    ``item`` formats one corner from ``per_index`` copies of its index (``"%d//%d"``, 2);
    ``counted`` starts each line with the face size (OFF).
    """
    sizes = np.diff(offsets)
    lines = np.empty(len(sizes), dtype=object)
    for k in np.unique(sizes).tolist():
        ids = np.flatnonzero(sizes == k)
        block = _face_block(offsets, indices, k, ids) + base
        if per_index > 1:
            block = np.repeat(block, per_index, axis=1)
        fmt = prefix + (f"{k} " if counted else "") + " ".join([item] * k)
        text = ((fmt + "\n") * len(ids)) % tuple(block.ravel().tolist())
        lines[ids] = text.split("\n")[:-1]
    return "\n".join(lines.tolist()) + "\n" if len(lines) else ""


def _format_points(points, prefix):
    p = np.asarray(points, dtype=float)
    if len(p) == 0:
        return ""
    return ((prefix + "%r %r %r\n") * len(p)) % tuple(p.ravel().tolist())


# ---- OBJ ------------------------------------------------------------------------------------
_OBJ_IGNORED = {"vt", "vp", "l", "p", "o", "g", "s", "usemtl", "mtllib", "cstype", "deg",
                "curv", "curv2", "surf", "parm", "trim", "hole", "end", "bmat", "step", "mg",
                "lod", "shadow_obj", "trace_obj", "maplib", "usemap", "ctech", "stech"}


def _read_obj(data, path):
    text = _text(data, path).replace("\\\r\n", " ").replace("\\\n", " ")
    if "#" in text:
        text = re.sub(r"#[^\n]*", "", text)
    fast = _read_obj_fast(text)
    return fast if fast is not None else _read_obj_lines(text)


def _obj_statements(text, head):
    """Bodies of the lines that start with ``head``; ``text`` starts with a newline and has no
    indented lines (a regex that starts with a literal is scanned for in C)."""
    return re.findall("\n" + head + r"[ \t]+([^\n]*)", text)


def _token_counts(lines_text):
    """Number of whitespace-separated tokens on each line of ``lines_text`` (numpy, no loop)."""
    b = np.frombuffer(lines_text.encode("latin-1", "replace"), dtype=np.uint8)
    token = b > 32
    start = np.flatnonzero(token[1:] & ~token[:-1]) + 1
    if len(b) and token[0]:
        start = np.concatenate([[0], start])
    newline = np.flatnonzero(b == 10)
    return np.bincount(np.searchsorted(newline, start), minlength=len(newline) + 1)


def _fromstring(text, dtype):
    """Numbers of ``text`` parsed in C; None where numpy stops early (the slow path explains)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # junk after a number: numpy warns and stops
        try:
            out = np.fromstring(text, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning, OverflowError):
            return None
    if np.dtype(dtype).kind == "i" and out.size and (np.abs(out) == _INT64_MAX).any():
        return None                              # saturated: the slow path names the token
    return out


_OBJ_UNKNOWN_HEAD = re.compile(r"\n(?!(?:" + "|".join(
    sorted(map(re.escape, _OBJ_IGNORED | {"v", "vn", "f", "t"}), key=len, reverse=True))
    + r")(?:[ \t]|\n|$)|\n|$)")


def _read_obj_fast(text):
    """The common OBJ (no negative refs, well formed) with regexes and numpy; None otherwise,
    and :func:`_read_obj_lines` then parses (and explains) it line by line."""
    text = "\n" + text.replace("\r\n", "\n") + "\n"
    if re.search(r"\n[ \t]", text) or _OBJ_UNKNOWN_HEAD.search(text):
        return None                # indented lines, unknown statements: the line parser
    v_lines, f_bodies = _obj_statements(text, "v"), _obj_statements(text, "f")
    if not v_lines or not f_bodies:
        return None
    if not (_token_counts("\n".join(v_lines)) == 3).all():
        return None                # w or colours, or a line short of coordinates: the line parser
    xyz = _fromstring(" ".join(v_lines), float)
    if xyz is None or xyz.size != 3 * len(v_lines):
        return None
    ftext = "\n".join(f_bodies)
    if "-" in ftext:
        return None
    sizes = _token_counts(ftext).astype(INDEX)
    if len(sizes) != len(f_bodies):
        return None
    n_tok, n = int(sizes.sum()), len(v_lines)
    refs, normal_refs = _fromstring(ftext, INDEX), None
    slashes = ftext.count("/")
    if slashes:
        doubles = ftext.count("//")
        if doubles == n_tok and slashes == 2 * n_tok:          # v//n
            table = _fromstring(ftext.replace("//", " "), INDEX)
            width = 2
        elif doubles == 0 and slashes in (n_tok, 2 * n_tok):   # v/t or v/t/n
            table = _fromstring(ftext.replace("/", " "), INDEX)
            width = 1 + slashes // n_tok
        else:
            return None            # mixed or malformed references: the line parser checks them
        if table is None or table.size != width * n_tok:
            return None
        table = table.reshape(n_tok, width)
        refs = table[:, 0]
        if width == 2 and doubles or width == 3:
            normal_refs = table[:, -1]
    if refs is None or refs.size != n_tok or n_tok == 0 or refs.min() < 1 or refs.max() > n:
        return None
    indices = refs - 1
    normals = None
    if normal_refs is not None and np.array_equal(normal_refs - 1, indices):
        vn_lines = _obj_statements(text, "vn")
        vn = _fromstring(" ".join(vn_lines), float) if len(vn_lines) == n else None
        if vn is not None and vn.size == 3 * n:
            normals = vn.reshape(n, 3)
    tags = []
    if re.search(r"\nt[ \t]", text):
        for number, line in enumerate(text[1:].splitlines(), 1):
            toks = line.split()
            if toks and toks[0] == "t":
                tags.append((number, toks[1:]))
    options = _obj_tags(tags, len(sizes))
    return xyz.reshape(n, 3), _offsets(sizes), indices, options, normals


def _read_obj_lines(text):
    """Any OBJ, one line at a time: negative refs, and errors with their line numbers."""
    v_lines, vn_lines = [], []
    f_bodies, f_lines, f_nv, f_nn = [], [], [], []
    tags = []
    unknown = {}
    for number, line in enumerate(text.splitlines(), 1):
        parts = line.split(None, 1)
        if not parts:
            continue
        head, body = parts[0], parts[1] if len(parts) > 1 else ""
        if head == "v":
            v_lines.append(body)
        elif head == "f":
            f_bodies.append(body)
            f_lines.append(number)
            f_nv.append(len(v_lines))
            f_nn.append(len(vn_lines))
        elif head == "vn":
            vn_lines.append(body)
        elif head == "t":
            tags.append((number, body.split()))
        elif head not in _OBJ_IGNORED:
            unknown.setdefault(head, number)
    if unknown:
        warnings.warn("ignored OBJ statements: " + ", ".join(
            f"{k!r} (line {n})" for k, n in list(unknown.items())[:5]), stacklevel=4)
    points = _obj_vectors(v_lines, "v", _OBJ_V_COUNTS)
    if not f_bodies:
        raise CageError("no faces ('f' lines) in the file")
    tokens_per_face = [b.split() for b in f_bodies]
    sizes = np.fromiter((len(t) for t in tokens_per_face), dtype=INDEX, count=len(f_bodies))
    offsets = _offsets(sizes)
    flat = [t for ts in tokens_per_face for t in ts]
    joined = " ".join(flat)
    face_line = np.repeat(np.asarray(f_lines, dtype=INDEX), sizes)
    base = np.repeat(np.asarray(f_nv, dtype=INDEX), sizes)
    if re.search(r"[^0-9/+\- ]", joined) or re.search(r"(^| )[^ /]*(/[^ /]*){3,}", joined):
        k = next((k for k, t in enumerate(flat)
                 if not re.fullmatch(r"[+-]?\d+(/([+-]?\d+)?(/[+-]?\d*)?)?", t)), 0)
        raise CageError(f"line {int(face_line[k])}: face reference {flat[k]!r} is not an "
                        f"integer reference ('v', 'v/t', 'v//n' or 'v/t/n')")
    if "/" in joined:
        refs = [t.split("/") for t in flat]
        v_tok = [r[0] for r in refs]
        n_tok = [r[2] if len(r) > 2 and r[2] else "0" for r in refs]
    else:
        v_tok, n_tok = flat, None
    indices = _obj_indices(v_tok, base, face_line, len(points), "vertex")
    normals = None
    if vn_lines and n_tok is not None:
        vn = _obj_vectors(vn_lines, "vn")
        # per-vertex normals only: every corner names a normal, the same for a vertex everywhere
        if len(vn) == len(points) and "0" not in n_tok:
            nb = np.repeat(np.asarray(f_nn, dtype=INDEX), sizes)
            if np.array_equal(_obj_indices(n_tok, nb, face_line, len(vn), "normal"), indices):
                normals = vn
    options = _obj_tags(tags, len(offsets) - 1)
    return points, offsets, indices, options, normals


#: values an OBJ ``v`` line may have: x y z, x y z w, x y z r g b, x y z w r g b
_OBJ_V_COUNTS = (3, 4, 6, 7)


def _obj_vectors(lines, what, counts=None):
    """(n, 3) floats: the first three values of each line. Every line must have one of
    ``counts`` values (default exactly 3; ``"same"``: one count >= 3 for all lines), and all
    of them must be numbers."""
    if not lines:
        if what == "v":
            raise CageError("no vertices ('v' lines) in the file")
        return np.zeros((0, 3))
    per_line = _token_counts("\n".join(lines))[:len(lines)]
    if counts == "same":
        ok = (per_line == per_line[0]) & (per_line >= 3)
        expected = f"{int(per_line[0])} values (as the first line)" if per_line[0] >= 3 \
            else "at least 3 values"
    else:
        counts = counts or (3,)
        ok = np.isin(per_line, counts)
        expected = " or ".join(map(str, counts)) + " values"
    bad = np.flatnonzero(~ok)
    if len(bad):
        k = int(per_line[bad[0]])
        has = "fewer than 3 coordinates" if k < 3 else f"{k} values, expected {expected}"
        raise CageError(f"'{what}' line number {int(bad[0]) + 1} has {has}: "
                        f"{lines[bad[0]].strip()!r}")
    if (per_line == 3).all():
        return _floats(" ".join(lines).split(), f"'{what}' lines").reshape(-1, 3)
    rows = [ln.split() for ln in lines]
    _floats([t for r in rows for t in r], f"'{what}' lines")       # all values are numbers
    return _floats([t for r in rows for t in r[:3]], f"'{what}' lines").reshape(-1, 3)


def _obj_indices(tokens, base, face_line, count, what):
    """0-based indices from OBJ's 1-based (or negative, relative) refs."""
    idx = _ints(tokens, f"face {what} indices")
    zero = np.flatnonzero(idx == 0)
    if len(zero):
        raise CageError(f"line {int(face_line[zero[0]])}: {what} index 0 (OBJ counts from 1)")
    out = np.where(idx > 0, idx - 1, base + idx)
    bad = np.flatnonzero((out < 0) | (out >= count))
    if len(bad):
        raise CageError(f"line {int(face_line[bad[0]])}: {what} index {int(idx[bad[0]])} out of "
                        f"range (the file has {count} {what}s)")
    return out


#: OpenSubdiv's face-varying options: they act on face-varying data only (not read here)
_FACE_VARYING_TAGS = ("facevaryinginterpolateboundary", "facevaryingpropagatecorners",
                      "fvarlinearinterpolation")


def _obj_tags(tags, n_faces):
    sharp, corner, knots, holes = {}, {}, {}, []
    options = {}
    ignored, face_varying = {}, {}
    for number, toks in tags:
        where = f"line {number}"
        if len(toks) < 2:
            raise CageError(f"{where}: a tag needs a name and counts 'nint/nfloat/nstring'")
        name, counts = toks[0].lower(), toks[1].split("/")
        try:
            if len(counts) != 3:
                raise ValueError
            ni, nf, ns = (_int(c, where) for c in counts)
        except (ValueError, CageError):
            raise CageError(f"{where}: tag {name!r}: counts must be 'nint/nfloat/nstring', "
                            f"got {toks[1]!r}") from None
        values = toks[2:]
        if min(ni, nf, ns) < 0 or len(values) != ni + nf + ns:
            raise CageError(f"{where}: tag {name!r} announces {ni}+{nf}+{ns} values but has "
                            f"{len(values)}")
        try:
            ints = [_int(v, where) for v in values[:ni]]
            floats = [float(v) for v in values[ni:ni + nf]]
        except (ValueError, CageError):
            raise CageError(f"{where}: tag {name!r}: bad number in {' '.join(values)!r}") from None
        strings = values[ni + nf:]

        def need(ok, text, where=where, name=name):
            if not ok:
                raise CageError(f"{where}: tag {name!r}: {text}")

        if name == "crease":
            need(ni >= 2 and nf in (1, ni - 1), "needs >= 2 vertices and 1 or k-1 sharpness values")
            for e in range(ni - 1):
                sharp[(ints[e], ints[e + 1])] = floats[e if nf > 1 else 0]
        elif name == "corner":
            need(ni >= 1 and nf in (1, ni), "needs vertices and 1 or k sharpness values")
            for k, v in enumerate(ints):
                corner[v] = floats[k if nf > 1 else 0]
        elif name == "knot":
            need(ni >= 2 and ni % 2 == 0 and nf in (1, ni // 2),
                 "needs vertex pairs (i, j) and 1 or one interval per pair")
            for k in range(ni // 2):
                knots[(ints[2 * k], ints[2 * k + 1])] = floats[k if nf > 1 else 0]
        elif name == "interpolateboundary":
            need(ni == 1 and ints[0] in _BOUNDARY_CODES,
                 "needs one int: 0 none, 1 edge-and-corner, 2 edge-only")
            options["boundary"] = _BOUNDARY_CODES[ints[0]]
        elif name == "creasemethod":
            need(ns == 1 and strings[0].lower() in _CREASE_NAMES,
                 "needs one string: chaikin, uniform (or normal)")
            options["crease_method"] = _CREASE_NAMES[strings[0].lower()]
        elif name == "hole":
            need(ni >= 1, "needs face indices")
            bad = [f for f in ints if not 0 <= f < n_faces]
            need(not bad, f"face {bad[0] if bad else ''} out of range 0..{n_faces - 1}")
            holes.extend(ints)
        elif name == "smoothtriangles":
            need(ni == 1 and ints[0] in (0, 1), "needs one int: 0 Catmull-Clark, 1 smooth")
            need(ints[0] == 0, "1 asks for OpenSubdiv's smooth triangle weights (Bank/Smith), "
                 "which this Catmull-Clark does not implement: its triangles take the standard "
                 "rules; remove the tag or set it to 0")
        elif name in _FACE_VARYING_TAGS:
            face_varying.setdefault(name, number)
        else:
            ignored.setdefault(name, number)
    if face_varying:
        warnings.warn("face-varying OBJ tags have no effect (no face-varying data such as vt is "
                      "read): " + ", ".join(f"{k!r} (line {n})" for k, n in face_varying.items()),
                      stacklevel=4)
    if ignored:
        warnings.warn("ignored OBJ tags: " + ", ".join(
            f"{k!r} (line {n})" for k, n in ignored.items()), stacklevel=4)
    for key, value in (("sharpness", sharp), ("corner_sharpness", corner), ("knots", knots),
                       ("holes", holes)):
        if value:
            options[key] = value
    return options


def _obj_bytes(cage):
    out = [f"# SubdivWorkbench cage: {cage.n_vertices} vertices, {cage.n_faces} faces\n",
           _format_points(cage.points, "v ")]
    normals = getattr(cage, "normals", None)
    with_normals = normals is not None and np.shape(normals) == (cage.n_vertices, 3)
    if with_normals:
        out.append(_format_points(normals, "vn "))
        out.append(_format_faces(cage.face_offsets, cage.face_indices, "f ", "%d//%d", 2, 1))
    else:
        out.append(_format_faces(cage.face_offsets, cage.face_indices, "f ", "%d", 1, 1))
    out.extend(_obj_tag_lines(cage))
    return "".join(out).encode("utf-8")


def _obj_tag_lines(cage):
    lines = []
    codes = {v: k for k, v in _BOUNDARY_CODES.items()}
    if cage.boundary != "edge-only" or cage.topology.boundary_edge_mask.any():
        lines.append(f"t interpolateboundary 1/0/0 {codes[cage.boundary]}\n")
    if cage.crease_method != "uniform":
        lines.append(f"t creasemethod 0/0/1 {cage.crease_method}\n")
    for (i, j), s in cage.sharpness.items():
        lines.append(f"t crease 2/1/0 {i} {j} {s!r}\n")
    for v, s in cage.corner_sharpness.items():
        lines.append(f"t corner 1/1/0 {v} {s!r}\n")
    for (i, j), d in cage.knots.items():
        lines.append(f"t knot 2/1/0 {i} {j} {d!r}\n")
    holes = np.flatnonzero(cage.face_holes).tolist()
    if holes:
        lines.append(f"t hole {len(holes)}/0/0 {' '.join(map(str, holes))}\n")
    return lines


# ---- OFF ------------------------------------------------------------------------------------
def _read_off(data, path):
    lines = []
    first = data.lstrip().split(b"\n", 1)[0].upper()
    if b"BINARY" in first and b"OFF" in first:
        return _read_off_binary(data)
    for line in _text(data, path).splitlines():
        if "#" in line:
            line = line.split("#", 1)[0]
        line = line.strip()
        if line:
            lines.append(line)
    keyword = lines[0].split()[0] if lines else ""
    if not keyword.upper().endswith("OFF"):
        raise CageError("not an OFF file (no 'OFF' header)")
    if not re.fullmatch(r"(ST)?C?N?OFF", keyword):
        raise CageError(f"unsupported OFF variant {keyword!r} (only 3-D OFF, COFF, NOFF)")
    rest = lines[0].split()[1:]
    pos = 1
    if not rest:
        if len(lines) < 2:
            raise CageError("the OFF header has no counts line")
        rest = lines[1].split()
        pos = 2
    try:
        if len(rest) not in (2, 3):
            raise ValueError
        nv, nf = int(rest[0]), int(rest[1])
        if len(rest) == 3:
            int(rest[2])
    except (ValueError, IndexError):
        raise CageError(f"bad OFF counts line {' '.join(rest)!r} (expected 'nv nf ne')") from None
    if nv < 0 or nf < 0 or len(lines) < pos + nv + nf:
        raise CageError(f"the file announces {nv} vertices and {nf} faces but has only "
                        f"{max(len(lines) - pos, 0)} data lines")
    if len(lines) > pos + nv + nf:
        raise CageError(f"the file announces {nv} vertices and {nf} faces but has "
                        f"{len(lines) - pos - nv - nf} more data lines: "
                        f"{lines[pos + nv + nf]!r}")
    width = (3,) if keyword == "OFF" else "same"     # COFF/NOFF: colours, normals after xyz
    points = _obj_vectors(lines[pos:pos + nv], "vertex", width) if nv else np.zeros((0, 3))
    offsets, indices = _counted_faces(lines[pos + nv:pos + nv + nf], "face")
    return points, offsets, indices, {}, None


def _counted_faces(lines, what):
    """Faces from lines ``k i1 ... ik [extra]`` (OFF, ASCII PLY): ``(offsets, indices)``."""
    if not lines:
        return _offsets([]), np.zeros(0, dtype=INDEX)
    joined = "\n".join(lines)
    per_line = _token_counts(joined)[:len(lines)]
    width = int(per_line[0])
    if (per_line == width).all() and width >= 4 and not re.search(r"[^0-9\s+-]", joined):
        table = _fromstring(joined, INDEX)            # integers only: strict, in C
        if table is not None and table.size == width * len(lines):
            table = table.reshape(len(lines), width)
            k = table[:, 0]
            if np.all(k == k[0]) and width >= k[0] + 1 and k[0] >= 0:
                k0 = int(k[0])
                return (np.arange(len(lines) + 1, dtype=INDEX) * k0,
                        np.ascontiguousarray(table[:, 1:k0 + 1]).ravel())
    sizes, flat = [], []
    for n, line in enumerate(lines):
        toks = line.split()
        k = _int(toks[0], f"{what} {n}: the number of indices")
        if k < 0 or len(toks) < k + 1:
            raise CageError(f"{what} {n}: announces {k} indices but has {len(toks) - 1}")
        flat.extend(_int(t, f"{what} {n}: index") for t in toks[1:k + 1])
        sizes.append(k)
    return _offsets(sizes), np.asarray(flat, dtype=INDEX)


#: binary OFF: values per vertex after the keyword (x y z, normals, RGBA colour)
_OFF_BINARY_WIDTH = {"OFF": 3, "NOFF": 6, "COFF": 7, "CNOFF": 10, "NCOFF": 10}


def _read_off_binary(data):
    """Binary OFF (Geomview): ``[C][N]OFF BINARY`` line, int32 ``nv nf ne``, float32 vertex
    records, then per face int32 ``k i1..ik nc`` and ``nc`` float32 colour values; big-endian as
    the format says, little-endian accepted when only it fits the file."""
    head = re.match(rb"\s*([A-Z]*OFF)[ \t]+BINARY[ \t]*\r?\n", data)
    if head is None:
        raise CageError("bad binary OFF header (expected 'OFF BINARY' on the first line)")
    keyword = head.group(1).decode("ascii")
    if keyword not in _OFF_BINARY_WIDTH:
        raise CageError(f"unsupported binary OFF variant {keyword!r}")
    width = _OFF_BINARY_WIDTH[keyword]
    body = data[head.end():]
    errors = []
    for order in (">", "<"):
        try:
            return _off_binary_body(body, order, width)
        except CageError as exc:
            errors.append(str(exc))
    raise CageError(f"binary OFF: {errors[0]}")


def _off_binary_body(body, order, width):
    i4, f4 = np.dtype(order + "i4"), np.dtype(order + "f4")
    if len(body) < 12:
        raise CageError("the file ends inside the counts")
    nv, nf, _ne = (int(v) for v in np.frombuffer(body, dtype=i4, count=3))
    if nv < 0 or nf < 0 or 12 + 4 * width * nv + 12 * nf > len(body):
        raise CageError(f"counts {nv} vertices, {nf} faces do not fit a file of "
                        f"{len(body):,} bytes")
    pos = 12
    points = np.frombuffer(body, dtype=f4, count=width * nv, offset=pos).reshape(nv, width)
    points = points[:, :3].astype(float)
    pos += 4 * width * nv
    words = np.frombuffer(body[pos:pos + (len(body) - pos) // 4 * 4], dtype=i4)
    # one face after another: k, k indices, nc, nc colour values (read as words)
    sizes = np.zeros(nf, dtype=INDEX)
    starts = np.zeros(nf, dtype=INDEX)
    w = nf_done = 0
    if nf and len(words) >= 2:                      # all faces alike: one reshape, no loop
        k0 = int(words[0])
        nc0 = int(words[k0 + 1]) if 0 <= k0 < len(words) - 1 else -1
        step = k0 + 2 + nc0
        if k0 >= 0 and 0 <= nc0 <= 4 and step * nf <= len(words):
            table = words[:step * nf].reshape(nf, step)
            if (table[:, 0] == k0).all() and (table[:, k0 + 1] == nc0).all():
                sizes[:] = k0
                starts[:] = np.arange(nf, dtype=INDEX) * step + 1
                w, nf_done = step * nf, nf
    for f in range(nf_done, nf):                    # faces of different sizes: walk the counts
        if w >= len(words):
            raise CageError(f"the file ends inside face {f}")
        k = int(words[w])
        if k < 0 or w + k + 2 > len(words):
            raise CageError(f"face {f}: bad size {k}")
        nc = int(words[w + k + 1])
        if not 0 <= nc <= 4:
            raise CageError(f"face {f}: bad colour count {nc}")
        sizes[f], starts[f] = k, w + 1
        w += k + 2 + nc
    if w > len(words):
        raise CageError(f"the file ends inside the colour of face {nf - 1}")
    rest = body[pos + 4 * w:]
    if rest.strip(b" \t\r\n\0"):
        raise CageError(f"{len(rest)} bytes after the last face")
    offsets = _offsets(sizes)
    within = np.arange(offsets[-1], dtype=INDEX) - np.repeat(offsets[:-1], sizes)
    indices = words[np.repeat(starts, sizes) + within].astype(INDEX)
    return points, offsets, indices, {}, None


def _off_bytes(cage):
    head = f"OFF\n# SubdivWorkbench cage\n{cage.n_vertices} {cage.n_faces} {cage.n_edges}\n"
    faces = _format_faces(cage.face_offsets, cage.face_indices, "", "%d", counted=True)
    return (head + _format_points(cage.points, "") + faces).encode("ascii")


# ---- PLY ------------------------------------------------------------------------------------
_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def _ply_header(data):
    end = re.search(rb"end_header[ \t]*\r?\n", data)
    if not data.startswith(b"ply") or end is None:
        raise CageError("not a PLY file (no 'ply' ... 'end_header')")
    lines = data[:end.start()].decode("ascii", "replace").splitlines()
    fmt, elements = None, []
    for n, line in enumerate(lines[1:], 2):
        toks = line.split()
        if not toks or toks[0] in ("comment", "obj_info"):
            continue
        if toks[0] == "format":
            if len(toks) != 3 or fmt is not None:
                raise CageError(f"header line {n}: bad PLY format line {line!r}")
            fmt = toks[1]
        elif toks[0] == "element" and len(toks) == 3:
            if any(e[0] == toks[1] for e in elements):
                raise CageError(f"header line {n}: element {toks[1]!r} given twice")
            count = _int(toks[2], f"header line {n}: element count")
            if count < 0:
                raise CageError(f"header line {n}: negative element count {count}")
            elements.append((toks[1], count, []))
        elif toks[0] == "property" and elements and len(toks) >= 3:
            props = elements[-1][2]
            if any(p[0] == toks[-1] for p in props):
                raise CageError(f"header line {n}: property {toks[-1]!r} given twice")
            if toks[1] == "list" and len(toks) == 5:
                if toks[2] not in _PLY_TYPES or toks[3] not in _PLY_TYPES:
                    raise CageError(f"header line {n}: unknown PLY type in {line!r}")
                if _PLY_TYPES[toks[2]][0] not in "iu":
                    raise CageError(f"header line {n}: a list count must be an integer type, "
                                    f"got {toks[2]!r}")
                props.append((toks[4], _PLY_TYPES[toks[2]], _PLY_TYPES[toks[3]]))
            elif len(toks) == 3 and toks[1] in _PLY_TYPES:
                props.append((toks[2], _PLY_TYPES[toks[1]], None))
            else:
                raise CageError(f"header line {n}: bad PLY property {line!r}")
        else:
            raise CageError(f"header line {n}: unexpected {line!r}")
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise CageError(f"unknown PLY format {fmt!r}")
    return fmt, elements, end.end()


def _read_ply(data, path):
    fmt, elements, start = _ply_header(data)
    names = [e[0] for e in elements]
    if "vertex" not in names or "face" not in names:
        raise CageError("a PLY cage needs 'vertex' and 'face' elements")
    if fmt == "ascii":
        values = _ply_ascii(data[start:], elements)
    else:
        values = _ply_binary(data[start:], elements, "<" if fmt.endswith("little_endian") else ">")
    vertex = values["vertex"]
    missing = [c for c in "xyz" if c not in vertex]
    if missing:
        raise CageError(f"the PLY vertex element has no {', '.join(missing)} property")
    lists = [c for c in ("x", "y", "z", "nx", "ny", "nz") if isinstance(vertex.get(c), tuple)]
    if lists:
        raise CageError(f"the PLY vertex property {lists[0]} is a list, not a number")
    points = np.stack([vertex[c] for c in "xyz"], axis=1).astype(float)
    normals = None
    if all(c in vertex for c in ("nx", "ny", "nz")):
        normals = np.stack([vertex[c] for c in ("nx", "ny", "nz")], axis=1).astype(float)
    face = values["face"]
    key = next((k for k in ("vertex_indices", "vertex_index") if k in face), None)
    if key is None or not isinstance(face[key], tuple):
        raise CageError("the PLY face element has no vertex_indices list")
    offsets, indices = face[key]
    if indices.dtype.kind not in "iu":
        raise CageError(f"PLY face indices must be integers, not {indices.dtype.name}")
    return points, offsets, indices.astype(INDEX), {}, normals


def _ply_ascii(body, elements):
    lines = [ln for ln in body.decode("ascii", "replace").splitlines() if ln.strip()]
    pos, values = 0, {}
    for name, count, props in elements:
        chunk = lines[pos:pos + count]
        if len(chunk) < count:
            raise CageError(f"the PLY file ends inside element {name!r} "
                            f"({len(chunk)} of {count} lines)")
        pos += count
        if count == 0:
            values[name] = {p[0]: (_offsets([]), np.zeros(0, dtype=INDEX)) if p[2] else
                            np.zeros(0) for p in props}
            continue
        if all(p[2] is None for p in props):
            per_line = _token_counts("\n".join(chunk))[:count] if count else np.zeros(0)
            bad = np.flatnonzero(per_line != len(props))
            if len(bad):
                raise CageError(f"PLY element {name!r} line {int(bad[0])}: expected "
                                f"{len(props)} values, got {int(per_line[bad[0]])}")
            table = _floats(" ".join(chunk).split(), f"PLY {name} lines")
            table = table.reshape(count, len(props))
            values[name] = {p[0]: table[:, k] for k, p in enumerate(props)}
        elif len(props) == 1 and name == "face" and props[0][2][0] in "iu":
            values[name] = {props[0][0]: _counted_faces(chunk, "face")}
        else:
            values[name] = _ply_ascii_mixed(chunk, props, name)
    if pos < len(lines):
        raise CageError(f"{len(lines) - pos} lines after the last PLY element: {lines[pos]!r}")
    return values


def _ply_ascii_mixed(chunk, props, name):
    out = {p[0]: ([], []) if p[2] else [] for p in props}
    for n, line in enumerate(chunk):
        toks, t = line.split(), 0
        try:
            for pname, _, itype in props:
                if itype is None:
                    out[pname].append(float(toks[t]))
                    t += 1
                else:
                    k = _int(toks[t], f"PLY {name} {n}")
                    if k < 0 or t + 1 + k > len(toks):
                        raise ValueError
                    conv = float if itype[0] == "f" else (lambda x: _int(x, f"PLY {name} {n}"))
                    out[pname][0].append(k)
                    out[pname][1].extend(conv(x) for x in toks[t + 1:t + 1 + k])
                    t += 1 + k
            if t != len(toks):
                raise ValueError
        except (ValueError, IndexError, CageError):
            raise CageError(f"PLY {name} {n}: bad line {line!r}") from None
    return {k: (_offsets(v[0]), np.asarray(v[1], dtype=INDEX)) if isinstance(v, tuple)
            else np.asarray(v) for k, v in out.items()}


def _ply_binary(body, elements, order):
    pos, values = 0, {}
    least = sum(count * sum(np.dtype(p[1]).itemsize for p in props)
                for _, count, props in elements)
    if least > len(body):
        raise CageError(f"the PLY header announces at least {least:,} bytes of data, the file "
                        f"has {len(body):,}")
    for name, count, props in elements:
        if all(p[2] is None for p in props):
            dt = np.dtype([(p[0], order + p[1]) for p in props])
            need = dt.itemsize * count
            if len(body) < pos + need:
                raise CageError(f"the PLY file ends inside element {name!r}")
            table = np.frombuffer(body, dtype=dt, count=count, offset=pos)
            pos += need
            values[name] = {p[0]: table[p[0]] for p in props}
            continue
        if len(props) == 1 and count:
            pname, ctype, itype = props[0]
            ct, it = np.dtype(order + ctype), np.dtype(order + itype)
            if len(body) < pos + ct.itemsize:
                raise CageError(f"the PLY file ends inside element {name!r}")
            k = int(np.frombuffer(body, dtype=ct, count=1, offset=pos)[0])
            if k < 0:
                raise CageError(f"PLY element {name!r}: negative list size {k}")
            dt = np.dtype([("n", ct), ("i", it, (k,))])
            if len(body) >= pos + dt.itemsize * count:
                table = np.frombuffer(body, dtype=dt, count=count, offset=pos)
                if np.all(table["n"] == k):
                    pos += dt.itemsize * count
                    values[name] = {pname: (np.arange(count + 1, dtype=INDEX) * k,
                                            table["i"].astype(INDEX).ravel())}
                    continue
            if ct.itemsize == 1:                    # mixed sizes, byte counts: scan counts
                values[name], pos = _ply_byte_counted(body, pos, count, pname, it, name)
                continue
        values[name], pos = _ply_binary_walk(body, pos, count, props, order, name)
    if body[pos:].strip(b" \t\r\n\0"):
        raise CageError(f"{len(body) - pos} bytes after the last PLY element")
    return values


def _ply_byte_counted(body, pos, count, pname, it, name):
    """A list element with one-byte counts and mixed sizes: a loop over the counts only (plain
    ints), then every index gathered at once."""
    size = it.itemsize
    starts, sizes = [0] * count, [0] * count
    try:
        for f in range(count):
            k = body[pos]
            starts[f], sizes[f] = pos + 1, k
            pos += 1 + k * size
    except IndexError:
        raise CageError(f"the PLY file ends inside element {name!r}") from None
    if pos > len(body):
        raise CageError(f"the PLY file ends inside element {name!r}")
    sizes = np.asarray(sizes, dtype=INDEX)
    offsets = _offsets(sizes)
    within = np.arange(offsets[-1], dtype=INDEX) - np.repeat(offsets[:-1], sizes)
    at = np.repeat(np.asarray(starts, dtype=INDEX), sizes) + size * within
    raw = np.frombuffer(body, dtype=np.uint8)[at[:, None] + np.arange(size)]
    return {pname: (offsets, raw.copy().view(it).ravel().astype(INDEX))}, pos


def _ply_binary_walk(body, pos, count, props, order, name):
    """Records with lists of different lengths: one record at a time."""
    out = {p[0]: ([], []) if p[2] else [] for p in props}
    steps = []
    for pname, ptype, itype in props:
        steps.append((pname, np.dtype(order + ptype), None if itype is None
                      else np.dtype(order + itype)))
    try:
        for _ in range(count):
            for pname, pt, it in steps:
                value = np.frombuffer(body, dtype=pt, count=1, offset=pos)[0]
                pos += pt.itemsize
                if it is None:
                    out[pname].append(value)
                else:
                    k = int(value)
                    if k < 0 or pos + k * it.itemsize > len(body):
                        raise ValueError
                    out[pname][0].append(k)
                    out[pname][1].append(np.frombuffer(body, dtype=it, count=k, offset=pos))
                    pos += k * it.itemsize
    except ValueError:
        raise CageError(f"the PLY file ends inside element {name!r}") from None
    result = {}
    for k, v in out.items():
        if isinstance(v, tuple):
            flat = np.concatenate(v[1]).astype(INDEX) if v[1] else np.zeros(0, dtype=INDEX)
            result[k] = (_offsets(v[0]), flat)
        else:
            result[k] = np.asarray(v)
    return result, pos


def _ply_bytes(cage):
    sizes = np.diff(cage.face_offsets)
    ctype, cdt = ("uchar", np.uint8) if sizes.max(initial=0) <= 255 else ("int", np.dtype("<i4"))
    normals = getattr(cage, "normals", None)
    with_normals = normals is not None and np.shape(normals) == (cage.n_vertices, 3)
    props = "".join(f"property double {c}\n" for c in "xyz")
    if with_normals:
        props += "".join(f"property double {c}\n" for c in ("nx", "ny", "nz"))
    header = ("ply\nformat binary_little_endian 1.0\ncomment SubdivWorkbench cage\n"
              f"element vertex {cage.n_vertices}\n{props}"
              f"element face {cage.n_faces}\nproperty list {ctype} int vertex_indices\n"
              "end_header\n").encode("ascii")
    vert = np.asarray(cage.points, dtype="<f8")
    if with_normals:
        vert = np.concatenate([vert, np.asarray(normals, dtype="<f8")], axis=1)
    # face records: count, then indices; face f starts at byte f*cs + 4*offset[f]
    cs = np.dtype(cdt).itemsize
    nf, nh = cage.n_faces, len(cage.face_indices)
    buf = np.zeros(nf * cs + 4 * nh, dtype=np.uint8)
    starts = np.arange(nf, dtype=INDEX) * cs + 4 * cage.face_offsets[:-1]
    cbytes = sizes.astype(cdt).view(np.uint8).reshape(-1, cs)
    buf[starts[:, None] + np.arange(cs)] = cbytes
    face_of = np.repeat(np.arange(nf, dtype=INDEX), sizes)
    ipos = (face_of + 1) * cs + 4 * np.arange(nh, dtype=INDEX)
    ibytes = cage.face_indices.astype("<i4").view(np.uint8).reshape(-1, 4)
    buf[ipos[:, None] + np.arange(4)] = ibytes
    return header + vert.tobytes() + buf.tobytes()


# ---- STL ------------------------------------------------------------------------------------
_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("v", "<f4", (3, 3)), ("attr", "<u2")])


def _read_stl(data, path):
    n = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0]) if len(data) >= 84 else -1
    text_start = data[len(_BOM):] if data.startswith(_BOM) else data
    if n >= 0 and len(data) == 84 + 50 * n:
        tris = np.frombuffer(data, dtype=_STL_RECORD, count=n, offset=84)["v"].astype(float)
    elif text_start.lstrip()[:5].lower() == b"solid" and b"\0" not in data[:4096]:
        tris = _stl_ascii(text_start.decode("ascii", "replace"))
    elif n >= 0:
        raise CageError(f"binary STL announces {n:,} triangles ({84 + 50 * n:,} bytes) but the "
                        f"file has {len(data):,} bytes (truncated or not an STL file)")
    else:
        raise CageError("not an STL file (neither binary of the right size nor 'solid' text)")
    if len(tris) == 0:
        raise CageError("the STL file has no triangles")
    points, faces = weld(tris.reshape(-1, 3))
    faces = faces.reshape(-1, 3)
    degenerate = (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) \
        | (faces[:, 0] == faces[:, 2])
    if degenerate.any():
        warnings.warn(f"dropped {int(degenerate.sum())} degenerate STL triangles (two corners at "
                      f"one point): {np.flatnonzero(degenerate)[:8].tolist()}", stacklevel=3)
        faces = faces[~degenerate]
    return points, np.arange(len(faces) + 1, dtype=INDEX) * 3, faces.ravel(), {}, None


def _stl_ascii(text):
    """Triangles of an ASCII STL: every facet ``facet normal n n n / outer loop / vertex x y z``
    x3 ``/ endloop / endfacet``, the file closed by ``endsolid`` (a truncated file is refused)."""
    body = re.sub(r"\s+", " ", text).strip()
    if not re.search(r"(^| )endsolid( [^ ]*)*$", body):
        raise CageError("ASCII STL without 'endsolid' at the end (truncated?)")
    body = body[:body.rfind("endsolid")]
    start = (" " + body).find(" facet ")
    facets = body[start:].strip() if start >= 0 else ""
    if not facets:
        raise CageError("the STL file has no triangles")
    num = r"(\S+)"
    one = (r"facet normal \S+ \S+ \S+ outer loop" + r" vertex {0} {0} {0}".format(num) * 3
           + r" endloop endfacet")
    found = re.findall(one, facets)
    n_facets = facets.count("endfacet")
    if len(found) != n_facets or facets.count("facet normal") != n_facets \
            or len(re.sub(one, "", facets).strip()):
        bad = re.sub(one, "|", facets).replace("|", " ").strip()[:60]
        raise CageError(f"malformed ASCII STL facet near {bad!r} (each facet: 'facet normal' "
                        f"3 values, 'outer loop', 3 'vertex' lines of 3 values, 'endloop', "
                        f"'endfacet')")
    return _floats([c for f in found for c in f], "STL vertices").reshape(-1, 3, 3)


def weld(points):
    """Merge exactly coincident points: ``(unique points in first-seen order, index per point)``.

    ``-0.0`` and ``0.0`` are the same point. One stable lexicographic sort of the rows (what
    ``np.unique(axis=0)`` does, without its structured-dtype detour).
    """
    p = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 3) + 0.0)
    n = len(p)
    order = np.lexsort((p[:, 2], p[:, 1], p[:, 0]))
    sp = p[order]
    new = np.ones(n, dtype=bool)
    new[1:] = (sp[1:] != sp[:-1]).any(axis=1)
    group = np.cumsum(new) - 1
    first = order[new]                        # stable sort: a group's first row is seen first
    by_first = np.argsort(first, kind="stable")
    rank = np.empty(len(first), dtype=INDEX)
    rank[by_first] = np.arange(len(first), dtype=INDEX)
    index = np.empty(n, dtype=INDEX)
    index[order] = rank[group]
    return sp[new][by_first], index


def _stl_bytes(cage):
    from .stencils import unit_normals
    tri = cage.triangles()
    p = np.asarray(cage.points, dtype=float)
    corners = p[tri]
    with np.errstate(over="ignore"):
        if np.abs(corners).max(initial=0) > np.finfo(np.float32).max:
            raise CageError("coordinates beyond the float32 range of binary STL "
                            f"(largest {np.abs(corners).max():.3g}); write OBJ, OFF or PLY")
    normal = unit_normals(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    rec = np.zeros(len(tri), dtype=_STL_RECORD)
    rec["normal"] = normal
    rec["v"] = corners
    header = b"SubdivWorkbench binary STL".ljust(80, b" ")
    return header + np.uint32(len(tri)).tobytes() + rec.tobytes()


# ---- OpenMesh (other formats) ----------------------------------------------------------------
def _read_openmesh(data, path):
    """Formats that only OpenMesh reads here (float32 points; it splits non-manifold faces)."""
    try:
        import openmesh
    except ImportError:
        raise CageError("reading this format needs the openmesh package "
                        "(pip install openmesh)") from None
    try:
        mesh = openmesh.read_polymesh(path)
    except (RuntimeError, MemoryError) as exc:
        raise CageError(f"openmesh cannot read it: {exc}") from None
    fv = np.asarray(mesh.face_vertex_indices(), dtype=INDEX)
    if mesh.n_faces() == 0 or fv.size == 0:
        raise CageError("openmesh read no faces")
    keep = fv >= 0
    sizes = keep.sum(axis=1)
    return (np.asarray(mesh.points(), dtype=float), _offsets(sizes), fv[keep], {}, None)


__all__ = ["read", "write", "weld", "format_of", "writable_format", "FORMATS", "WRITABLE"]

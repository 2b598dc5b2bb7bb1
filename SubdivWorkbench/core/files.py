"""Safe file access: atomic writes and bounded reads of regular files (one place for every
writer and reader of the workbench).

>>> write_atomic("out/cube.obj", payload)            # bytes, or a callable writing to a file
>>> with atomic_path("out/part.step") as tmp:        # for writers that want a path (OCCT)
...     shape.exportStep(tmp)
>>> data = read_regular("in/cube.obj")               # regular files only, at most MAX_READ_BYTES

A write goes to a temporary file in the target's folder, is flushed and fsync'ed, and is renamed
over the target (``os.replace``): a reader sees the old file or the new one, never a partial file,
and an interrupted run leaves the previous output intact. The target's permission bits are kept
(a new file gets the usual ``0o666 & ~umask``); the temporary file is removed on any failure.
"""

import contextlib
import os
import stat
import tempfile

from .errors import CageError

#: the largest file a reader accepts (bytes); raise with :func:`set_max_read_bytes` or the
#: ``SUBDIV_MAX_READ_BYTES`` environment variable
def _env_bytes(name, default):
    try:
        value = int(float(os.environ.get(name, default)))
    except (ValueError, OverflowError):
        return default
    return value if value > 0 else default


MAX_READ_BYTES = {"bytes": _env_bytes("SUBDIV_MAX_READ_BYTES", 2 * 1024 ** 3)}


def set_max_read_bytes(n):
    """Change the largest input file (bytes) the readers accept."""
    n = int(n)
    if n <= 0:
        raise CageError(f"the read limit must be > 0 bytes, got {n}")
    MAX_READ_BYTES["bytes"] = n


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _target_mode(path):
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return 0o666 & ~_umask()


def check_target(path):
    """The folder of ``path``; :class:`CageError` when it is missing or ``path`` is not a
    (possible) regular file."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CageError(f"{path}: cannot write: the folder {folder} does not exist")
    if os.path.isdir(path):
        raise CageError(f"{path}: cannot write: it is a folder")
    if os.path.exists(path) and not os.path.isfile(path):
        raise CageError(f"{path}: cannot write: not a regular file")
    return folder


@contextlib.contextmanager
def atomic_path(path, suffix=None):
    """A temporary path in ``path``'s folder (same extension, for writers that choose the format
    by it); renamed over ``path`` when the block ends without an error and the file exists and
    is not empty, removed otherwise. A symbolic link is followed (its target is replaced, the
    link stays). Raises :class:`CageError` for a missing folder."""
    path = os.fspath(path)
    target = os.path.realpath(path) if os.path.islink(path) else path
    folder = check_target(target)
    mode = _target_mode(target)
    ext = suffix if suffix is not None else os.path.splitext(path)[1]
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(target)[:80] + ".tmp-",
                                   suffix=ext[:20], dir=folder)     # short: NAME_MAX is 255
    except OSError as exc:
        raise CageError(f"{path}: cannot write: {exc.strerror or exc}") from None
    os.close(fd)
    done = False
    try:
        yield tmp
        if not os.path.isfile(tmp) or os.path.getsize(tmp) == 0:
            raise CageError(f"{path}: the writer produced no data")
        _fsync_file(tmp)
        os.chmod(tmp, mode)
        os.replace(tmp, target)
        done = True
        _fsync_folder(folder)
    except OSError as exc:
        raise CageError(f"{path}: cannot write: {exc.strerror or exc}") from None
    finally:
        if not done:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def write_atomic(path, data):
    """Write ``data`` (bytes, str as UTF-8, or a callable ``f(binary_file)``) to ``path``
    atomically (see the module docstring). Raises :class:`CageError` naming the path."""
    path = os.fspath(path)
    with atomic_path(path) as tmp:
        try:
            with open(tmp, "wb") as fh:
                if callable(data):
                    data(fh)
                else:
                    fh.write(data.encode("utf-8") if isinstance(data, str) else data)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise CageError(f"{path}: cannot write: {exc.strerror or exc}") from None
    return path


def _fsync_file(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_folder(folder):
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def read_regular(path, max_bytes=None):
    """The bytes of the regular file ``path`` (no FIFOs, devices or folders; opened without
    blocking), at most ``max_bytes`` (default :data:`MAX_READ_BYTES`). :class:`CageError`
    naming the path otherwise."""
    path = os.fspath(path)
    limit = MAX_READ_BYTES["bytes"] if max_bytes is None else int(max_bytes)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise CageError(f"{path}: cannot read: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = ("a folder" if stat.S_ISDIR(info.st_mode) else
                    "a FIFO" if stat.S_ISFIFO(info.st_mode) else
                    "a device" if stat.S_ISCHR(info.st_mode) or stat.S_ISBLK(info.st_mode) else
                    "a socket" if stat.S_ISSOCK(info.st_mode) else "not a regular file")
            raise CageError(f"{path}: cannot read: {kind}, not a regular file")
        if info.st_size > limit:
            raise CageError(f"{path}: {info.st_size:,} bytes, above the read limit of "
                            f"{limit:,} (core.files.set_max_read_bytes or "
                            f"SUBDIV_MAX_READ_BYTES)")
        chunks, total = [], 0
        while True:
            chunk = os.read(fd, min(1 << 24, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > limit:
                raise CageError(f"{path}: more than the read limit of {limit:,} bytes "
                                f"(core.files.set_max_read_bytes or SUBDIV_MAX_READ_BYTES)")
        return b"".join(chunks)
    except OSError as exc:
        raise CageError(f"{path}: cannot read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


__all__ = ["write_atomic", "atomic_path", "read_regular", "set_max_read_bytes",
           "MAX_READ_BYTES"]

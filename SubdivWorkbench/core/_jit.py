"""numba, set up in one place: compiled kernels cached in a per-user folder.

Every compiled kernel of the core is decorated with :func:`njit` from here. numba's default cache
sits beside the package, which is read-only when the workbench is installed system-wide (or
through the Addon Manager as another user), so the cache goes to a per-user folder instead:
``$SUBDIV_NUMBA_CACHE_DIR``, else ``$NUMBA_CACHE_DIR`` when set, else
``$XDG_CACHE_HOME/subdivworkbench/numba`` (``~/.cache/...``). It is set before numba is imported;
when something imported numba earlier, its configuration is re-read so the folder still applies.

The kernels are written for numba 0.56 (Debian 12, numpy 1.24) and 0.61 (Debian 13, numpy 2.2):
plain loops over typed arrays, no features newer than 0.56.
"""

import os
import sys


def cache_dir():
    """The folder numba caches compiled kernels in (made when missing)."""
    path = os.environ.get("SUBDIV_NUMBA_CACHE_DIR") or os.environ.get("NUMBA_CACHE_DIR")
    if not path:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        path = os.path.join(base, "subdivworkbench", "numba")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:                     # no writable home: a temporary folder per user
        import tempfile
        path = os.path.join(tempfile.gettempdir(), f"subdivworkbench-numba-{os.getuid()}")
        os.makedirs(path, exist_ok=True)
    return path


CACHE_DIR = cache_dir()
_reload = "numba" in sys.modules
os.environ["NUMBA_CACHE_DIR"] = CACHE_DIR

import numba  # noqa: E402  (after NUMBA_CACHE_DIR is set)

if _reload:
    numba.core.config.reload_config()


def njit(*args, **kwargs):
    """``numba.njit`` with the cache on (``cache=True``) and the GIL released."""
    kwargs.setdefault("cache", True)
    kwargs.setdefault("nogil", True)
    return numba.njit(*args, **kwargs)

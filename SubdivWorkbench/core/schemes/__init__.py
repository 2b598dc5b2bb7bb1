"""Scheme registry: ``make_subdivider(name, **options)`` and ``available_schemes()``.

Each scheme lives in its own module of this package and registers its class here.
"""

from ..errors import CageError
from .base import Subdivider, set_output_limit

_REGISTRY = {}


def register(cls):
    """Class decorator: make ``cls`` available under ``cls.name``."""
    _REGISTRY[cls.name] = cls
    return cls


def available_schemes():
    """Names of the registered schemes (in the order of ``_MODULES``)."""
    _load()
    return list(_REGISTRY)


def make_subdivider(name, **options):
    """A subdivider for the scheme ``name`` (see :func:`available_schemes`)."""
    _load()
    key = str(name).strip().lower().replace("_", "-").replace(" ", "-")
    cls = _REGISTRY.get(key)
    if cls is None:
        raise CageError(f"unknown scheme {name!r}; available: {', '.join(_REGISTRY)}")
    return cls(**options)


_LOADED = []


def _load():
    """Import every scheme module once (a module imported directly first registers only itself,
    so the registry being non-empty does not mean all are loaded)."""
    if _LOADED:
        return
    _LOADED.append(True)
    import importlib
    for module in _MODULES:
        importlib.import_module(f"{__name__}.{module}")
    # registration order follows _MODULES, whichever module was imported first
    order = {f"{__name__}.{m}": k for k, m in enumerate(_MODULES)}
    items = sorted(_REGISTRY.items(), key=lambda kv: order.get(kv[1].__module__, len(order)))
    _REGISTRY.clear()
    _REGISTRY.update(items)


_MODULES = ("catmull_clark", "doo_sabin", "nurss_quadratic", "nurss_cubic", "loop")

__all__ = ["Subdivider", "register", "available_schemes", "make_subdivider", "set_output_limit"]

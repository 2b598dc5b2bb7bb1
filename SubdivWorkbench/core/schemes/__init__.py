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
    """Names of the registered schemes, in registration order."""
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


def _load():
    if _REGISTRY:
        return
    import importlib
    for module in _MODULES:
        try:
            importlib.import_module(f"{__name__}.{module}")
        except ModuleNotFoundError as exc:      # a scheme module not written yet
            if exc.name != f"{__name__}.{module}":
                raise


_MODULES = ("catmull_clark", "doo_sabin", "nurss_quadratic", "nurss_cubic", "loop")

__all__ = ["Subdivider", "register", "available_schemes", "make_subdivider", "set_output_limit"]

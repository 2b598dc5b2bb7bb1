"""FreeCAD's test runner entry: ``freecadcmd -t TestSubdivWorkbenchApp`` (registered in Init.py).

Collects the unittest cases of ``tests/app/test_app_*.py`` (the same files pytest runs).
"""

import glob
import importlib.util
import os
import sys
import unittest

import SubdivWorkbench

_HERE = os.path.dirname(os.path.dirname(os.path.abspath(SubdivWorkbench.__file__)))
_TESTS = os.path.join(_HERE, "tests", "app")
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)

for _path in sorted(glob.glob(os.path.join(_TESTS, "test_app_*.py"))):
    _name = os.path.splitext(os.path.basename(_path))[0]
    if _name == "test_app_runner":      # it starts freecadcmd itself
        continue
    _spec = importlib.util.spec_from_file_location(f"subdiv_tests.{_name}", _path)
    _module = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(_module)
    for _key, _value in vars(_module).items():
        if isinstance(_value, type) and issubclass(_value, unittest.TestCase) \
                and _value.__module__ == _module.__name__:
            globals()[_key] = _value

"""Save / reopen round trips, documents opened without the workbench, tampered files."""

import base64
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest
import zipfile

import numpy as np

import FreeCAD
from subdiv_app_helpers import DocCase, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.app import surface

PROPS = [name for _, name, _, _ in surface.PROPERTIES if name != "Source"]


def values(obj):
    out = {}
    for name in PROPS:
        v = getattr(obj, name)
        out[name] = [tuple(p) for p in v] if name == "CagePoints" else v
    return out


class TestRoundTrip(DocCase):
    def setUp(self):
        super().setUp()
        self.tmp = tempfile.mkdtemp(prefix="subdiv-doc-")
        box = self.doc.addObject("Part::Box", "Box")
        box.Height = 4
        self.surf = sw.make_subdiv_surface(source=box, levels=2, doc=self.doc)
        sw.set_sharpness(self.surf, [(0, 1)], float("inf"), recompute=False)
        far = [tuple(e) for e in sw.cage_edges(self.surf).tolist() if not {0, 1} & set(e)]
        sw.set_knot_spacing(self.surf, far[:1], 0.5, recompute=False)
        self.surf.BoundaryMode = "edge-and-corner"
        self.doc.recompute()
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.path = os.path.join(self.tmp, "round.FCStd")
        self.doc.saveAs(self.path)

    def test_reopen_gives_the_same_properties_and_mesh(self):
        before, pts, facets = values(self.surf), mesh_points(self.surf.Mesh), \
            [f.PointIndices for f in self.surf.Mesh.Facets]
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(self.path)
        obj = self.doc.getObject("SubdivSurface")
        self.assertIsInstance(obj.Proxy, surface.SubdivSurface)
        self.assertEqual(values(obj), before)
        self.assertEqual(obj.Source.Name, "Box")
        np.testing.assert_array_equal(mesh_points(obj.Mesh), pts)
        self.assertEqual([f.PointIndices for f in obj.Mesh.Facets], facets)
        obj.touch()
        self.doc.recompute()                   # recomputing after reopen gives the same mesh
        self.assertTrue(obj.isValid(), obj.Status)
        np.testing.assert_allclose(mesh_points(obj.Mesh), pts, atol=1e-5)
        self.assertEqual(obj.Proxy.plan_builds, 1)

    def test_state_is_json(self):
        state = self.surf.Proxy.dumps()
        self.assertEqual(json.loads(json.dumps(state)), state)
        self.assertIs(surface.SubdivSurface.__getstate__, surface.SubdivSurface.dumps)
        self.assertIs(surface.SubdivSurface.__setstate__, surface.SubdivSurface.loads)

    def test_without_the_workbench_the_saved_mesh_still_loads(self):
        from subdiv_fc_setup import FREECAD_LIB, make_user_home
        code = ("import sys; sys.path.append(%r); import FreeCAD; "
                "d = FreeCAD.openDocument(%r); o = d.getObject('SubdivSurface'); "
                "print('RESULT', o.Mesh.CountPoints, o.Mesh.CountFacets, "
                "'SubdivWorkbench' in sys.modules)" % (FREECAD_LIB, self.path))
        env = dict(os.environ, FREECAD_USER_HOME=make_user_home(with_workbench=False))
        env.pop("PYTHONPATH", None)
        run = subprocess.run([sys.executable, "-c", code], cwd=self.tmp, env=env,
                             capture_output=True, text=True, timeout=120)
        line = [x for x in run.stdout.splitlines() if x.startswith("RESULT")]
        self.assertTrue(line, run.stdout + run.stderr)
        self.assertEqual(line[0].split()[1:],
                         [str(self.surf.Mesh.CountPoints), str(self.surf.Mesh.CountFacets),
                          "False"])


class TestTampered(DocCase):
    """Documents whose Document.xml was edited by hand (or by an attacker)."""

    def setUp(self):
        super().setUp()
        self.tmp = tempfile.mkdtemp(prefix="subdiv-tamper-")
        self.surf = sw.make_cage_primitive("cube", doc=self.doc, levels=1)
        self.state_of_a_proxy = self.surf.Proxy.dumps()
        self.name = self.surf.Name
        self.facets = self.surf.Mesh.CountFacets
        self.path = os.path.join(self.tmp, "orig.FCStd")
        self.doc.saveAs(self.path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.newDocument("Scratch")
        self.marker = os.path.join(self.tmp, "pwned")

    def open_tampered(self, *replacements):
        out = os.path.join(self.tmp, "tampered.FCStd")
        with zipfile.ZipFile(self.path) as zin, zipfile.ZipFile(out, "w") as zout:
            for info in zin.infolist():
                data = zin.read(info.filename)
                if info.filename == "Document.xml":
                    text = data.decode()
                    for old, new in replacements:        # regular expressions
                        text, n = re.subn(old, new, text, count=1, flags=re.S)
                        self.assertEqual(n, 1, old)
                    data = text.encode()
                zout.writestr(info, data)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(out)
        return self.doc.getObject(self.name)

    def state(self, raw):
        good = base64.b64encode(json.dumps(self.state_of_a_proxy).encode()).decode()
        return re.escape(good), base64.b64encode(raw.encode()).decode()

    def assert_refuses(self, obj, *words):
        self.assertEqual(obj.Mesh.CountFacets, self.facets)       # the saved mesh is shown
        for w in words:
            self.assertIn(w, obj.Status)
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertEqual(obj.Mesh.CountFacets, self.facets)
        self.assertFalse(os.path.exists(self.marker))

    def test_wrong_state_version(self):
        obj = self.open_tampered(self.state('{"type": "SubdivSurface", "version": "x"}'))
        self.assert_refuses(obj, "unsupported state version")

    def test_state_that_is_code(self):
        obj = self.open_tampered(self.state(f'__import__("os").system("touch {self.marker}")'))
        self.assert_refuses(obj, "could not be read")

    def test_state_with_extra_keys(self):
        obj = self.open_tampered(self.state('{"type": "SubdivSurface", "version": 1, '
                                            '"__reduce__": "os.system"}'))
        self.assert_refuses(obj, "unknown keys")

    def test_huge_level_is_reported_and_clamped(self):
        obj = self.open_tampered(('(name="Levels".*?<Integer value=")1("/>)', r'\g<1>100000\2'))
        self.assertIn("Levels 100000", obj.Status)
        self.assertEqual(obj.Levels, surface.MAX_LEVELS)
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("output size", obj.Status)
        self.assertEqual(obj.Mesh.CountFacets, self.facets)

    def test_wrong_lengths(self):
        obj = self.open_tampered(('(name="CageFaceSizes".*?<IntegerList count=")6(">)',
                                  r'\g<1>5\2'))
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("add up to", obj.Status)

    def test_text_where_numbers_belong(self):
        obj = self.open_tampered(('(name="KnotSpacings".*?<Map count=")0(">)',
                                  r'\g<1>1\2<Item key="0-1" value="__import__(&apos;os&apos;)"/>'))
        self.assertEqual(dict(obj.KnotSpacings), {"0-1": "__import__('os')"})
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("is not a number", obj.Status)
        self.assertEqual(obj.Mesh.CountFacets, self.facets)


if __name__ == "__main__":
    unittest.main()

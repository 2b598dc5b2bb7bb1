"""The demo's FreeCAD step and the macro example run and produce what they promise."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import FreeCAD
import Mesh

from SubdivWorkbench.app import demo

ROOT = demo.ROOT


class TestDemo(unittest.TestCase):
    def test_documents_and_stl_per_variant(self):
        out = tempfile.mkdtemp(prefix="subdiv-demo-")
        rows = demo.run(out, levels=1, cages=[os.path.join(ROOT, "examples", "cube.obj")],
                        pictures=False)
        variants = {r["variant"] for r in rows}
        self.assertIn("catmull-clark", variants)
        self.assertIn("catmull-clark-creased", variants)
        with open(os.path.join(out, "freecad", "index.json")) as f:
            self.assertEqual(len(json.load(f)["documents"]), len(rows))
        for r in rows:
            self.assertTrue(r["valid"], r)
            stl = r["fcstd"][:-6] + ".stl"
            self.assertEqual(Mesh.Mesh(stl).CountFacets, r["triangles"])
            doc = FreeCAD.openDocument(r["fcstd"])
            try:
                self.assertEqual(doc.Objects[0].Mesh.CountFacets, r["triangles"])
            finally:
                FreeCAD.closeDocument(doc.Name)

    def test_obj_corner_tags_reach_the_document(self):
        out = tempfile.mkdtemp(prefix="subdiv-demo-")
        rows = demo.run(out, levels=1, cages=[os.path.join(ROOT, "examples", "crease_cube.obj")],
                        pictures=False)
        row = next(r for r in rows if r["variant"] == "catmull-clark")
        self.assertTrue(row["valid"], row)
        doc = FreeCAD.openDocument(row["fcstd"])
        try:
            obj = doc.Objects[0]
            self.assertEqual(dict(obj.CornerSharpness), {"0": "10.0"})      # t corner ... 0 10.0
            self.assertEqual(len(obj.Sharpness), 5)
        finally:
            FreeCAD.closeDocument(doc.Name)


class TestMacroExample(unittest.TestCase):
    def test_macro_runs(self):
        tmp = tempfile.mkdtemp(prefix="subdiv-macro-")
        run = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "macro_example.py")],
                             cwd=tmp, capture_output=True, text=True, timeout=120,
                             env=dict(os.environ, FREECAD_USER_HOME=tmp))
        self.assertIn("valid: True True", run.stdout, run.stdout + run.stderr)
        self.assertGreater(os.path.getsize(os.path.join(tmp, "macro_example.stl")), 84)

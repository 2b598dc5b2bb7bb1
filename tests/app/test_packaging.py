"""Addon metadata and README: package.xml is complete and matches LICENSE, every file the README
points at is in the repository (no FreeCAD needed)."""

import os
import re
import unittest
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NS = {"p": "https://wiki.freecad.org/Package_Metadata"}


def package():
    return ET.parse(os.path.join(ROOT, "package.xml")).getroot()


class TestPackageXml(unittest.TestCase):
    def test_license_matches_the_license_file(self):
        lic = package().find("p:license", NS)
        self.assertEqual(lic.text, "LGPL-2.1-or-later")
        path = os.path.join(ROOT, lic.get("file"))
        with open(path) as f:
            head = f.read(400)
        self.assertIn("GNU LESSER GENERAL PUBLIC LICENSE", head)
        self.assertIn("Version 2.1", head)

    def test_metadata(self):
        root = package()
        for tag in ("name", "description", "version", "date", "maintainer", "icon"):
            self.assertTrue((root.findtext(f"p:{tag}", namespaces=NS) or "").strip(), tag)
        tags = {t.text for t in root.findall("p:tag", NS)}
        self.assertIn("subdivision", tags)
        wb = root.find("p:content/p:workbench", NS)
        deps = {d.text for d in wb.findall("p:depend", NS)}
        self.assertTrue({"numpy", "scipy", "matplotlib"} <= deps, deps)
        # FreeCAD 0.20 skips a workbench whose freecadmin is above its version
        self.assertEqual(wb.findtext("p:freecadmin", namespaces=NS), "0.20")
        for icon in [root.findtext("p:icon", namespaces=NS), wb.findtext("p:icon",
                                                                         namespaces=NS)]:
            self.assertTrue(os.path.isfile(os.path.join(ROOT, icon)), icon)
        # no URLs that lead nowhere: this checkout has no public home page yet
        self.assertEqual(root.findall("p:url", NS), [])
        version = root.findtext("p:version", namespaces=NS)
        with open(os.path.join(ROOT, "SubdivWorkbench", "__init__.py")) as f:
            self.assertIn(f'__version__ = "{version}"', f.read())


class TestReadme(unittest.TestCase):
    def test_links_and_pictures_are_in_the_repository(self):
        with open(os.path.join(ROOT, "README.md")) as f:
            text = f.read()
        targets = re.findall(r"\]\(([^)#\s]+)\)", text)
        self.assertTrue(any(t.endswith("freecad.png") for t in targets), targets)
        missing = [t for t in targets if not t.startswith("http")
                   and not os.path.exists(os.path.join(ROOT, t))]
        self.assertEqual(missing, [])
        self.assertNotIn("SPEC", text)     # the SPEC lives outside the repository

    def test_the_screenshot_is_a_freecad_window(self):
        path = os.path.join(ROOT, "resources", "readme", "freecad.png")
        with open(path, "rb") as f:
            head = f.read(24)
        self.assertEqual(head[:8], b"\x89PNG\r\n\x1a\n")
        width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        self.assertGreaterEqual((width, height), (1000, 600))


if __name__ == "__main__":
    unittest.main()

"""The translation template (resources/translations/SubdivWorkbench.ts) is a valid Qt Linguist
file that holds the texts the GUI marks for translation (scripts/update_translations.py makes it;
no FreeCAD needed)."""

import importlib.util
import os
import unittest
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TS = os.path.join(ROOT, "resources", "translations", "SubdivWorkbench.ts")

spec = importlib.util.spec_from_file_location(
    "update_translations", os.path.join(ROOT, "scripts", "update_translations.py"))
tool = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tool)

#: files whose marked texts must all be in the template (the menus, panels and preferences)
GUI_FILES = ["InitGui.py", "SubdivWorkbench/gui/commands.py",
             "SubdivWorkbench/gui/shape_commands.py", "SubdivWorkbench/gui/curve_commands.py",
             "SubdivWorkbench/gui/preferences_page.py",
             "SubdivWorkbench/gui/cage_file_commands.py",
             "SubdivWorkbench/gui/cage_editor_panel.py"]


def template():
    tree = ET.parse(TS)
    out = {}
    for ctx in tree.getroot().iter("context"):
        out[ctx.find("name").text] = {m.find("source").text for m in ctx.iter("message")}
    return tree, out


class TestTranslationTemplate(unittest.TestCase):
    def test_is_a_linguist_file(self):
        tree, contexts = template()
        self.assertEqual(tree.getroot().tag, "TS")
        self.assertGreater(sum(len(v) for v in contexts.values()), 100)
        for message in tree.getroot().iter("message"):
            self.assertEqual(message.find("translation").get("type"), "unfinished")

    def test_holds_the_gui_texts(self):
        _tree, contexts = template()
        missing = []
        for rel in GUI_FILES:
            for ctx, text, line in tool.messages(os.path.join(ROOT, rel)):
                if text not in contexts.get(ctx, ()):
                    missing.append(f"{rel}:{line} {ctx}: {text}")
        self.assertEqual(missing, [], "run scripts/update_translations.py")

    def test_primitive_labels_are_marked(self):
        # the panel's field labels were plain strings once; now marked in their context
        _tree, contexts = template()
        for label in ("Quads along x", "Major radius", "Divisions", "Segments"):
            self.assertIn(label, contexts["SubdivWorkbench"])

    def test_the_extractor_reads_aliases_and_skips_non_literals(self):
        import tempfile
        code = ('tr = translate\nx = tr("Ctx", "one")\ny = QT_TRANSLATE_NOOP("Ctx", "two")\n'
                'z = translate("Ctx", name)\nw = FreeCAD.Qt.translate("Other", "three")\n')
        with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
            f.write(code)
        try:
            got = [(c, t) for c, t, _ in tool.messages(f.name)]
        finally:
            os.unlink(f.name)
        self.assertEqual(sorted(got), [("Ctx", "one"), ("Ctx", "two"), ("Other", "three")])

    def test_the_extractor_follows_one_argument_helpers(self):
        """A panel's ``tr(text)`` and the functions that hand it their parameters (the cage
        edit panel's ``_button(text, tip, slot)``, a ``row`` calling ``_label``)."""
        import tempfile
        code = ('def tr(text):\n    return translate("Panel", text)\n'
                'def _label(text):\n    return QLabel(tr(text))\n'
                'def _button(text, tip, slot):\n    b = B(tr(text))\n    b.tip(tr(tip))\n'
                'def row(name, label):\n    return _label(label)\n'
                'a = tr("one")\nb = _button("two", "three", None)\nc = row("key", "four")\n'
                'd = _label(variable)\ne = _button(text="five", tip=name, slot=None)\n')
        with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
            f.write(code)
        try:
            got = [(c, t) for c, t, _ in tool.messages(f.name)]
        finally:
            os.unlink(f.name)
        self.assertEqual(sorted(got), [("Panel", t) for t in
                                       ("five", "four", "one", "three", "two")])


if __name__ == "__main__":
    unittest.main()

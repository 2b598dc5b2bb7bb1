"""Cage sub-element names (issue 12: numbered from 1, as FreeCAD 1.0 drops an index 0; a bad
name is an error, never dropped silently). Pure Python: no FreeCAD needed."""

import unittest

from hypothesis import given, strategies as st

from SubdivWorkbench.gui.cage_editor import KINDS, element_name, parse_element


class TestCageElementNames(unittest.TestCase):
    def test_first_of_each_kind_is_one(self):
        self.assertEqual([element_name(k, 0) for k in KINDS], ["Vertex1", "Edge1", "Face1"])

    @given(st.sampled_from(KINDS), st.integers(0, 10**6))
    def test_round_trip(self, kind, index):
        name = element_name(kind, index)
        self.assertEqual(name, f"{kind}{index + 1}")
        self.assertEqual(parse_element(name), (kind, index))

    def test_names_that_are_not_cage_elements(self):
        for name in ("Main", "Facet3", "CageEdge1", "", "Vertex1x", "edge1"):
            self.assertIsNone(parse_element(name), name)

    def test_malformed_cage_names_raise(self):
        # "Edge" is what FreeCAD 1.0 makes of "Edge0"
        for name in ("Edge", "Edge0", "Vertex0", "Face", "Face00"):
            with self.assertRaises(ValueError) as ctx:
                parse_element(name)
            self.assertIn("numbered from 1", str(ctx.exception))

    def test_unknown_kind(self):
        with self.assertRaises(ValueError):
            element_name("Facet", 0)


if __name__ == "__main__":
    unittest.main()

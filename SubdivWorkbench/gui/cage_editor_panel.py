"""The *Edit cage* task panel: selection, move (dragger, typed deltas / coordinates with units,
scale / rotate about the centroid), reshape, and the attributes of the selected elements.

Everything sits in a scroll area that fits FreeCAD's default combo-view width (about 264 px).
Each button is one undo step through the macro API (``SubdivWorkbench.move_cage_points`` and
friends, by 0-based indices). The panel keeps in step with the document: after an undo (or any
change of the surface's cage properties) it re-reads them. ``panels.ACTIVE`` holds the panel
while it is on screen.
"""

import math

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from ..app import api, failure
from ..app.compat import QT_TRANSLATE_NOOP as _N, translate
from ..core import CageError
from . import icon_path
from .cage_editor import KINDS, MODES, element_name, element_vertices
from .view_surface import stored_edges

#: the narrowest combo view the panel must work in (FreeCAD's default)
PANEL_WIDTH = 264
#: the scroll area's height (px) at most, before it scrolls
SCROLL_HEIGHT = 560


def tr(text):
    return translate("SubdivWorkbench", text)


def _macro(name):
    import SubdivWorkbench as sw
    fn = getattr(sw, name, None)
    if fn is None:
        raise CageError(f"the macro API has no {name}() (SubdivWorkbench.app.cage_edit missing?)")
    return fn


def run_op(obj, title, fn, *args, **kwargs):
    """Call the macro API function ``fn`` (a name or a callable) as one undo step named
    ``title``; a refusal (CageError, ValueError) is reported in the report view and returned as
    ``(False, message)``; success gives ``(True, result)``."""
    from .panels import transaction
    fn = _macro(fn) if isinstance(fn, str) else fn
    doc = obj.Document
    try:
        if getattr(fn, "__module__", "").endswith("cage_edit"):
            result = fn(*args, **kwargs)           # the macro API makes its own undo step
        else:
            result = transaction(doc, tr(title), fn, *args, **kwargs)
    except (CageError, ValueError, TypeError) as exc:
        failure.refused(tr(title), exc)          # one line, once (transaction may have said it)
        return False, str(exc)
    return True, result


def _quantity(value=0.0, unit="mm"):
    """A ``Gui::QuantitySpinBox`` (typed values with units), or a plain spin box."""
    try:
        box = FreeCADGui.UiLoader().createWidget("Gui::QuantitySpinBox")
        box.setProperty("unit", unit)
        box.setProperty("rawValue", float(value))
    except Exception:
        box = QtGui.QDoubleSpinBox()
        box.setRange(-1e9, 1e9)
        box.setDecimals(4)
        box.setValue(float(value))
    box.setMinimumWidth(60)
    box.setSizePolicy(QtGui.QSizePolicy.Expanding, QtGui.QSizePolicy.Fixed)
    return box


def quantity_value(box, unit="mm"):
    """The value of a quantity field in ``unit`` (mm, deg), read from the text the user typed."""
    if isinstance(box, QtGui.QDoubleSpinBox):
        return float(box.value())
    text = box.text().strip()
    q = FreeCAD.Units.Quantity(text)
    if unit == "deg" and str(q.Unit) == str(FreeCAD.Units.Quantity("1 rad").Unit) \
            and "rad" in text:
        return math.degrees(q.Value)
    return float(q.Value)


def _spin(value, lo, hi, decimals=3, step=0.1):
    box = QtGui.QDoubleSpinBox()
    box.setRange(lo, hi)
    box.setDecimals(decimals)
    box.setSingleStep(step)
    box.setValue(value)
    box.setMinimumWidth(60)
    return box


def _button(text, tip, slot):
    b = QtGui.QPushButton(tr(text))
    b.setToolTip(tr(tip))
    b.setSizePolicy(QtGui.QSizePolicy.Expanding, QtGui.QSizePolicy.Fixed)
    b.setMinimumWidth(40)
    b.clicked.connect(slot)
    return b


def _pair(a, b):
    """Two widgets side by side, sharing the width equally."""
    row = QtGui.QHBoxLayout()
    row.addWidget(a, 1)
    row.addWidget(b, 1)
    return row


def _label(text):
    lab = QtGui.QLabel(tr(text))
    lab.setWordWrap(True)
    return lab


class CageEditPanel:
    """Task panel of the cage edit mode of one SubdivSurface (``editor``: its CageEditor)."""

    def __init__(self, obj, editor=None):
        from . import panels
        self.obj = obj
        self.editor = editor
        self.message = ""
        self._syncing = False
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(tr("Edit cage"))
        self.form.setWindowIcon(QtGui.QIcon(icon_path("EditEdges.svg")))
        outer = QtGui.QVBoxLayout(self.form)
        outer.setContentsMargins(0, 0, 0, 0)
        self.scroll = QtGui.QScrollArea()
        self.scroll.setWidgetResizable(True)
        self.scroll.setHorizontalScrollBarPolicy(QtCore.Qt.ScrollBarAlwaysOff)
        self.scroll.setFrameShape(QtGui.QFrame.NoFrame)
        outer.addWidget(self.scroll)
        body = QtGui.QWidget()
        self.scroll.setWidget(body)
        self.body = body
        layout = QtGui.QVBoxLayout(body)
        layout.setContentsMargins(2, 2, 2, 2)
        self._source_box(layout)
        self._selection_box(layout)
        self._move_box(layout)
        self._transform_box(layout)
        self._reshape_box(layout)
        self._attribute_box(layout)
        self._edge_box(layout)
        self.status = _label("")
        self.status.setStyleSheet("color: #a00")
        layout.addWidget(self.status)
        layout.addStretch(1)
        self.form.setMinimumWidth(0)
        # a task box takes its panel's size hint, and a scroll area's is small: show as much of
        # the panel as a default window has room for, and scroll the rest
        self.scroll.setMinimumHeight(min(body.sizeHint().height(), SCROLL_HEIGHT))
        self.on_document("Scheme")
        self.on_selection()
        panels.ACTIVE = self

    # ---- layout --------------------------------------------------------------------------------
    def _source_box(self, layout):
        """Shown while the surface mirrors a Source: its cage is edited after detaching."""
        self.source_box = QtGui.QGroupBox(tr("Linked to a source"))
        v = QtGui.QVBoxLayout(self.source_box)
        v.addWidget(_label("The cage follows the Source object. Detach it to edit the cage "
                           "here (the link is removed, one undo step)."))
        self.detach_button = _button("Detach from source", "Copy the Source's cage into the "
                                     "surface and remove the link", self.detach)
        v.addWidget(self.detach_button)
        layout.addWidget(self.source_box)

    def detach(self):
        return self._report(run_op(self.obj, "Detach cage from source", "detach_source",
                                   self.obj))

    def _selection_box(self, layout):
        box = QtGui.QGroupBox(tr("Selection"))
        grid = QtGui.QGridLayout(box)
        self.selection_label = _label("")
        grid.addWidget(self.selection_label, 0, 0, 1, 2)
        grid.addWidget(_label("Click, Ctrl-click to add or remove; Box / Lasso, then drag "
                              "in the 3D view"), 1, 0, 1, 2)
        self.box_kind = QtGui.QComboBox()
        for kind, label in zip(KINDS, (_N("SubdivWorkbench", "Vertices"),
                                       _N("SubdivWorkbench", "Edges"),
                                       _N("SubdivWorkbench", "Faces"))):
            self.box_kind.addItem(tr(label), kind)
        self.box_button = _button("Box select", "Drag a rectangle in the 3D view: the cage "
                                  "elements of the chosen kind inside it are selected "
                                  "(Ctrl: added)", self.start_box)
        self.box_button.setCheckable(True)
        self.lasso_button = _button("Lasso", "Draw a closed path in the 3D view: the cage "
                                    "elements of the chosen kind inside it are selected "
                                    "(Ctrl: added)", self.start_lasso)
        self.lasso_button.setCheckable(True)
        grid.addWidget(self.box_kind, 2, 0, 1, 2)
        grid.addLayout(_pair(self.box_button, self.lasso_button), 3, 0, 1, 2)
        self.clear_button = _button("Clear", "Clear the selection", self.clear_selection)
        grid.addWidget(self.clear_button, 4, 0, 1, 2)
        layout.addWidget(box)

    def _move_box(self, layout):
        box = self.move_box = QtGui.QGroupBox(tr("Move"))
        grid = QtGui.QGridLayout(box)
        self.mode = QtGui.QComboBox()
        names = {"free": _N("SubdivWorkbench", "Free (dragger)"),
                 "x": _N("SubdivWorkbench", "Along X"), "y": _N("SubdivWorkbench", "Along Y"),
                 "z": _N("SubdivWorkbench", "Along Z"),
                 "xy": _N("SubdivWorkbench", "In XY plane"),
                 "yz": _N("SubdivWorkbench", "In YZ plane"),
                 "zx": _N("SubdivWorkbench", "In ZX plane")}
        for m in MODES:
            self.mode.addItem(tr(names[m]), m)
        self.mode.currentIndexChanged.connect(self._mode_changed)
        grid.addWidget(_label("Dragger"), 0, 0)
        grid.addWidget(self.mode, 0, 1)
        self.xyz = []
        for row, axis in enumerate("XYZ", start=1):
            grid.addWidget(QtGui.QLabel(axis), row, 0)
            field = _quantity(0.0)
            grid.addWidget(field, row, 1)
            self.xyz.append(field)
        self.move_by_button = _button("Move by", "Move the selection by X, Y, Z",
                                      self.move_by)
        self.move_to_button = _button("Move to", "Move the selection's centroid to X, Y, Z",
                                      self.move_to)
        grid.addLayout(_pair(self.move_by_button, self.move_to_button), 4, 0, 1, 2)
        layout.addWidget(box)

    def _transform_box(self, layout):
        box = self.transform_box = QtGui.QGroupBox(tr("Scale / rotate"))
        box.setToolTip(tr("Scale or rotate the selection about its centroid"))
        grid = QtGui.QGridLayout(box)
        self.scale = _spin(1.0, -1e3, 1e3, 4, 0.1)
        grid.addWidget(_label("Scale"), 0, 0)
        grid.addWidget(self.scale, 0, 1)
        self.axis = QtGui.QComboBox()
        for a in "XYZ":
            self.axis.addItem(a)
        self.axis.setCurrentIndex(2)
        grid.addWidget(_label("Axis"), 1, 0)
        grid.addWidget(self.axis, 1, 1)
        self.angle = _quantity(0.0, "deg")
        grid.addWidget(_label("Angle"), 2, 0)
        grid.addWidget(self.angle, 2, 1)
        self.transform_button = _button("Apply", "Scale and rotate the selection about its "
                                        "centroid", self.transform)
        grid.addWidget(self.transform_button, 3, 0, 1, 2)
        layout.addWidget(box)

    def _reshape_box(self, layout):
        box = self.reshape_box = QtGui.QGroupBox(tr("Reshape"))
        grid = QtGui.QGridLayout(box)
        self.distance = _quantity(1.0)
        grid.addWidget(_label("Distance"), 0, 0)
        grid.addWidget(self.distance, 0, 1)
        self.fraction = _spin(0.5, 0.01, 0.99, 3, 0.05)
        self.fraction.setToolTip(tr("Where a loop cut or split crosses the edge (0..1)"))
        grid.addWidget(_label("At (0..1)"), 1, 0)
        grid.addWidget(self.fraction, 1, 1)
        self.extrude_button = _button("Extrude", "Extrude the selected faces along their "
                                      "normals by Distance", self.extrude)
        self.inset_button = _button("Inset", "Inset the selected faces by Distance",
                                    self.inset)
        self.loop_cut_button = _button("Loop cut", "Insert an edge loop across the quad ring "
                                       "of the selected edge", self.loop_cut)
        self.split_button = _button("Split edge", "Split the selected edge at At",
                                    self.split_edge)
        self.delete_button = _button("Delete", "Delete the selected faces (they become "
                                     "boundary)", self.delete_faces)
        self.merge_button = _button("Merge", "Merge the two selected vertices",
                                    self.merge_vertices)
        buttons = QtGui.QGridLayout()            # two equal columns, apart from the labels
        buttons.setColumnStretch(0, 1)
        buttons.setColumnStretch(1, 1)
        for k, b in enumerate((self.extrude_button, self.inset_button, self.loop_cut_button,
                               self.split_button, self.delete_button, self.merge_button)):
            buttons.addWidget(b, k // 2, k % 2)
        grid.addLayout(buttons, 2, 0, 1, 2)
        layout.addWidget(box)

    def _attribute_box(self, layout):
        box = QtGui.QGroupBox(tr("Attributes"))
        grid = QtGui.QGridLayout(box)
        self.attr_rows = {}

        def row(name, r, label, field, button):
            widgets = [_label(label), field, button]
            grid.addWidget(widgets[0], r, 0)
            grid.addWidget(field, r, 1)
            grid.addWidget(button, r + 1, 0, 1, 2)
            self.attr_rows[name] = widgets

        self.sharpness = _spin(0.0, 0.0, 10.0, 3)
        self.sharpness.setToolTip(tr("Crease sharpness of the selected edges"))
        self.apply_sharpness_button = _button("Set edge sharpness", "Sharpness of the selected "
                                              "edges (0: smooth)", self.apply_sharpness)
        row("sharpness", 0, "Sharpness", self.sharpness, self.apply_sharpness_button)
        self.infinite = QtGui.QCheckBox(tr("Sharp crease (inf)"))
        grid.addWidget(self.infinite, 2, 0, 1, 2)
        self.attr_rows["sharpness"].append(self.infinite)
        self.spacing = _spin(1.0, 0.0, 1e6, 4)
        self.spacing.setToolTip(tr("Knot spacing (0 = crease)"))
        self.apply_spacing_button = _button("Set knot spacing", "Knot spacing of the selected "
                                            "edges (NURSS)", self.apply_spacing)
        row("spacing", 3, "Knot spacing", self.spacing, self.apply_spacing_button)
        self.corner = _spin(0.0, 0.0, 10.0, 3)
        self.corner_infinite = QtGui.QCheckBox(tr("Sharp corner (inf)"))
        self.apply_corner_button = _button("Set corner sharpness", "Corner sharpness of the "
                                           "selected vertices", self.apply_corner)
        row("corner", 5, "Corner", self.corner, self.apply_corner_button)
        grid.addWidget(self.corner_infinite, 7, 0, 1, 2)
        self.attr_rows["corner"].append(self.corner_infinite)
        self.hole_button = _button("Toggle hole", "Make the selected faces holes (or show "
                                   "them again)", self.toggle_holes)
        self.reset_button = _button("Reset edges", "Remove sharpness and knot spacing of the "
                                    "selected edges", self.reset)
        grid.addLayout(_pair(self.hole_button, self.reset_button), 8, 0, 1, 2)
        self.scheme_note = _label("")
        grid.addWidget(self.scheme_note, 9, 0, 1, 2)
        layout.addWidget(box)

    def _edge_box(self, layout):
        box = QtGui.QGroupBox(tr("Cage edges"))
        v = QtGui.QVBoxLayout(box)
        self.list = QtGui.QListWidget()
        self.list.setSelectionMode(QtGui.QAbstractItemView.ExtendedSelection)
        self.list.setMinimumWidth(60)
        self.list.setMaximumHeight(160)
        self.list.itemSelectionChanged.connect(self._rows_changed)
        v.addWidget(self.list)
        layout.addWidget(box)

    # ---- document -> panel -----------------------------------------------------------------------
    def on_document(self, prop):
        """The surface changed (an edit, an undo): re-read what the panel shows."""
        linked = self.obj.Source is not None
        self.source_box.setVisible(linked)
        for w in (self.move_box, self.transform_box, self.reshape_box):
            w.setEnabled(not linked)
        from ..app.surface import uses_knots, uses_sharpness
        scheme = str(self.obj.Scheme)
        knots, sharp = uses_knots(scheme), uses_sharpness(scheme)   # what the scheme reads
        show = {"sharpness": sharp, "corner": sharp, "spacing": knots}
        for name, widgets in self.attr_rows.items():
            for w in widgets:
                w.setVisible(show[name])
        if knots:
            note = tr("Sharpness and corners are not used by NURSS schemes")
        elif sharp:
            note = tr("Knot spacings apply under NURSS schemes only")
        else:
            note = tr("Sharpness, corners and knot spacings are not used by this scheme")
        self.scheme_note.setText(note)
        self.refresh()

    def refresh(self):
        """The edge list from the stored cage and its per-edge values."""
        self.edges = stored_edges(self.obj)
        knots, sharp = dict(self.obj.KnotSpacings), dict(self.obj.Sharpness)
        self._syncing = True
        try:
            self.list.clear()
            for k, (i, j) in enumerate(self.edges.tolist()):
                text = f"{element_name('Edge', k)}: {i}-{j}"
                d = [knots.get(f"{i}-{j}"), knots.get(f"{j}-{i}")]
                if any(d):
                    text += f"  {tr('spacing')} {d[0] or '-'}/{d[1] or '-'}"
                s = sharp.get(f"{i}-{j}") or sharp.get(f"{j}-{i}")
                if s:
                    text += f"  {tr('sharp')} {s}"
                self.list.addItem(QtGui.QListWidgetItem(text))
        finally:
            self._syncing = False
        self.on_selection()

    def elements(self):
        if self.editor is not None:
            self.editor.flush()
            return self.editor.elements
        from .cage_editor import selected_elements
        return selected_elements(self.obj)

    def on_selection(self):
        el = self.elements()
        n = {k: len(v) for k, v in el.items()}
        self.selection_label.setText(
            f"{n['Vertex']} {tr('vertices')}, {n['Edge']} {tr('edges')}, "
            f"{n['Face']} {tr('faces')}")
        self._syncing = True
        try:
            rows = set(el["Edge"])
            for k in range(self.list.count()):
                item = self.list.item(k)
                if item.isSelected() != (k in rows):
                    item.setSelected(k in rows)
        finally:
            self._syncing = False
        try:
            self._show_values(el)
        except CageError as exc:                 # a broken map in the document: say so
            self.message = str(exc)
            self.status.setText(self.message)

    def _show_values(self, el):
        """The fields show the selected elements' value where they all share one."""
        from ..app.edgedata import parse_value

        def common(mapping, keys, what):
            values = {parse_value(mapping[k], what, k) if k in mapping else 0.0
                      for k in keys}
            return values.pop() if len(values) == 1 else None

        edges = [tuple(self.edges[r].tolist()) for r in el["Edge"] if r < len(self.edges)]
        if edges:
            sharp = dict(self.obj.Sharpness)
            keys = [f"{i}-{j}" if f"{i}-{j}" in sharp else f"{j}-{i}" for i, j in edges]
            value = common(sharp, keys, "Sharpness")
            if value is not None:
                self.infinite.setChecked(math.isinf(value))
                self.sharpness.setValue(0.0 if math.isinf(value) else value)
            knots = dict(self.obj.KnotSpacings)
            value = common(knots, [f"{i}-{j}" for i, j in edges], "KnotSpacings")
            if value is not None and any(f"{i}-{j}" in knots for i, j in edges):
                self.spacing.setValue(value)
        if el["Vertex"]:
            value = common(dict(self.obj.CornerSharpness), [str(v) for v in el["Vertex"]],
                           "CornerSharpness")
            if value is not None:
                self.corner_infinite.setChecked(math.isinf(value))
                self.corner.setValue(0.0 if math.isinf(value) else value)

    # ---- panel -> selection ----------------------------------------------------------------------
    def _rows_changed(self):
        if self._syncing:
            return
        rows = self.selected_rows()
        doc, name = self.obj.Document.Name, self.obj.Name
        have = set(self.elements()["Edge"])
        for k in sorted(have - set(rows)):
            FreeCADGui.Selection.removeSelection(doc, name, element_name("Edge", k))
        for k in rows:
            if k not in have:
                FreeCADGui.Selection.addSelection(doc, name, element_name("Edge", k))

    def selected_rows(self):
        return sorted(self.list.row(item) for item in self.list.selectedItems())

    def selected_edges(self):
        return [tuple(self.edges[r].tolist()) for r in self.elements()["Edge"]]

    def clear_selection(self):
        FreeCADGui.Selection.clearSelection()

    def start_box(self):
        if self.editor is not None:
            self.editor.start_box(self.box_kind.currentData(), done=lambda:
                                  self.box_button.setChecked(False))

    def start_lasso(self):
        if self.editor is not None:
            self.editor.start_box(self.box_kind.currentData(), lasso=True, done=lambda:
                                  self.lasso_button.setChecked(False))

    def _mode_changed(self, _index):
        if self.editor is not None:
            self.editor.set_mode(self.mode.currentData())

    # ---- operations ------------------------------------------------------------------------------
    def _report(self, ok_result):
        ok, result = ok_result
        self.message = "" if ok else str(result)
        self.status.setText(self.message)
        return ok

    def _need(self, kind, at_least=1, exactly=None):
        ids = self.elements()[kind]
        if (exactly is not None and len(ids) != exactly) or len(ids) < at_least:
            want = exactly if exactly is not None else f"at least {at_least}"
            self.message = tr(f"Select {want} {kind.lower()}(s) of the cage")
            self.status.setText(self.message)
            FreeCAD.Console.PrintWarning(f"SubdivWorkbench: {self.message}\n")
            return None
        return ids

    def _after_reshape(self, ok):
        if ok:
            FreeCADGui.Selection.clearSelection()   # indices changed
        return ok

    def vertices(self):
        return element_vertices(self.obj, self.elements())

    def _xyz(self):
        return tuple(quantity_value(f) for f in self.xyz)

    def move_by(self):
        ids = self.vertices()
        if not ids:
            return self._need("Vertex")
        return self._report(run_op(self.obj, "Move cage points", "move_cage_points", self.obj,
                                   ids, delta=self._xyz()))

    def move_to(self):
        ids = self.vertices()
        if not ids:
            return self._need("Vertex")
        from .cage_editor import cage_points
        c = cage_points(self.obj)[ids].mean(axis=0)
        delta = tuple(float(t - v) for t, v in zip(self._xyz(), c))
        return self._report(run_op(self.obj, "Move cage points", "move_cage_points", self.obj,
                                   ids, delta=delta))

    def transform(self):
        ids = self.vertices()
        if not ids:
            return self._need("Vertex")
        axis = [FreeCAD.Vector(1, 0, 0), FreeCAD.Vector(0, 1, 0),
                FreeCAD.Vector(0, 0, 1)][self.axis.currentIndex()]
        rotation = FreeCAD.Rotation(axis, quantity_value(self.angle, "deg"))
        return self._report(run_op(self.obj, "Transform cage points", "transform_cage_points",
                                   self.obj, ids, scale=float(self.scale.value()),
                                   rotation=rotation))

    def extrude(self):
        faces = self._need("Face")
        if faces is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Extrude faces", "extrude_faces", self.obj, faces,
            quantity_value(self.distance))))

    def inset(self):
        faces = self._need("Face")
        if faces is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Inset faces", "inset_faces", self.obj, faces,
            quantity_value(self.distance))))

    def _one_edge(self):
        rows = self._need("Edge", exactly=1)
        return None if rows is None else tuple(self.edges[rows[0]].tolist())

    def loop_cut(self):
        edge = self._one_edge()
        if edge is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Loop cut", "loop_cut", self.obj, edge, t=float(self.fraction.value()))))

    def split_edge(self):
        edge = self._one_edge()
        if edge is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Split edge", "split_edge", self.obj, edge,
            t=float(self.fraction.value()))))

    def delete_faces(self):
        faces = self._need("Face")
        if faces is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Delete faces", "delete_faces", self.obj, faces)))

    def merge_vertices(self):
        ids = self._need("Vertex", exactly=2)
        if ids is None:
            return False
        return self._after_reshape(self._report(run_op(
            self.obj, "Merge vertices", "merge_vertices", self.obj, ids[0], ids[1])))

    def _edge_edit(self, title, fn, *args):
        edges = self.selected_edges()
        if not edges:
            return self._need("Edge") is not None
        return self._report(run_op(self.obj, title, fn, self.obj, edges, *args))

    def apply_spacing(self):
        return self._edge_edit("Set knot spacing", api.set_knot_spacing,
                               float(self.spacing.value()))

    def apply_sharpness(self):
        value = math.inf if self.infinite.isChecked() else float(self.sharpness.value())
        return self._edge_edit("Set sharpness", api.set_sharpness, value if value > 0 else None)

    def apply_corner(self):
        ids = self._need("Vertex")
        if ids is None:
            return False
        value = math.inf if self.corner_infinite.isChecked() else float(self.corner.value())
        return self._report(run_op(self.obj, "Set corner sharpness", api.set_corner_sharpness,
                                   self.obj, ids, value if value > 0 else None))

    def toggle_holes(self):
        faces = self._need("Face")
        if faces is None:
            return False
        hole = not set(faces) <= {int(f) for f in self.obj.HoleFaces}
        return self._report(run_op(self.obj, "Set holes", api.set_holes, self.obj, faces, hole))

    def reset(self):
        def both(obj, edges):
            api.set_knot_spacing(obj, edges, None, recompute=False)
            api.set_sharpness(obj, edges, None)
        return self._edge_edit("Reset cage edges", both)

    # ---- task dialog -----------------------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Close)

    def _close(self):
        from . import panels
        panels.ACTIVE = None
        FreeCADGui.ActiveDocument.resetEdit()
        FreeCADGui.Control.closeDialog()
        return True

    def accept(self):
        return self._close()

    def reject(self):
        return self._close()

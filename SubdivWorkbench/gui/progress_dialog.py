"""The GUI side of :mod:`SubdivWorkbench.app.progress`: a window-modal ``QProgressDialog`` with a
Cancel button, shown once the work has lasted :data:`SHOW_AFTER_MS` (short work shows nothing),
plus the step in the main window's status bar."""

import time

import FreeCADGui
from PySide import QtCore, QtGui

from ..app import progress
from ..app.compat import translate

SHOW_AFTER_MS = 800
#: the dialog now on screen (tests press its Cancel button)
ACTIVE = None


class Reporter:
    def __init__(self, text, total):
        global ACTIVE
        self.text = text
        self.dialog = QtGui.QProgressDialog(text, translate("SubdivWorkbench", "Cancel"), 0,
                                            max(int(total), 1), FreeCADGui.getMainWindow())
        self.dialog.setWindowTitle(translate("SubdivWorkbench", "Subdivision"))
        self.dialog.setWindowModality(QtCore.Qt.WindowModal)
        self.dialog.setMinimumDuration(SHOW_AFTER_MS)
        self.dialog.setAutoClose(False)
        self.dialog.setAutoReset(False)
        self.dialog.setValue(0)
        self.start = time.perf_counter()
        ACTIVE = self

    def update(self, done, total):
        if total and self.dialog.maximum() != total:
            self.dialog.setMaximum(max(int(total), 1))
        self.dialog.setValue(min(int(done), self.dialog.maximum()))
        if not self.dialog.isVisible() and \
                (time.perf_counter() - self.start) * 1000 >= SHOW_AFTER_MS:
            self.dialog.show()             # also when the value did not move (one long step)
        bar = FreeCADGui.getMainWindow().statusBar()
        bar.showMessage(f"{self.text}: {done}/{total}")
        QtGui.QApplication.processEvents()
        return not self.dialog.wasCanceled()

    def close(self):
        global ACTIVE
        self.dialog.reset()
        self.dialog.hide()
        self.dialog.deleteLater()
        FreeCADGui.getMainWindow().statusBar().clearMessage()
        if ACTIVE is self:
            ACTIVE = None


def install():
    progress.install(Reporter)

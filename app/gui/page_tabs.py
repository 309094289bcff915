"""The main window's tabs: :class:`PageTabs`, a QTabWidget that repaints only what changed.

On every layout request QTabWidget lays out its tab bar and page stack again and then
repaints itself whole, children included. A tab page asks for one whenever one of its
labels changes text (Qt propagates the label's size change up through every layout to
the tab widget), so each slider step of a tab, which rewrites its readouts, used to
repaint the entire window; with OpenGL views in the window each repaint is a full
composition of the window (20–40 ms under software OpenGL). The tab bar and the page
area depend only on the tab widget's size, its tabs and the pages' size limits, so a
request that changes none of these is answered without the layout and the repaint.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent
from PySide6.QtWidgets import QTabWidget, QWidget

from .guard import qt_virtual


class PageTabs(QTabWidget):
    """A QTabWidget that lays out (and repaints) again only when its tab bar, its size or
    its pages' size limits changed since the last time it did."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._laid_out: tuple | None = None
        self.skipped_layouts = 0
        """Layout requests answered without a relayout (for tests and benchmarks)."""

    def _layout_key(self) -> tuple:
        bar = self.tabBar()
        page = self.currentWidget()
        limits = (
            (page.minimumSizeHint(), page.minimumSize(), page.maximumSize())
            if page is not None
            else None
        )
        return (self.size(), self.count(), bar.sizeHint(), bar.minimumSizeHint(), limits)

    @qt_virtual(False)
    def event(self, event: QEvent) -> bool:
        if event.type() == QEvent.Type.LayoutRequest and self.isVisible():
            key = self._layout_key()
            if key == self._laid_out:
                self.skipped_layouts += 1
                return QWidget.event(self, event)
            self._laid_out = key
        return super().event(event)

    @qt_virtual()
    def resizeEvent(self, event) -> None:
        self._laid_out = None  # (QTabWidget lays out on resize itself)
        super().resizeEvent(event)

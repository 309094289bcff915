"""The main window's menus (File, Edit, View, Help) and toolbar, and their actions."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QMenu,
    QStyle,
)

from ..assets import ASSETS_DIR
from . import share_actions
from .views import VIEW_PRESETS


class MenusAndToolbar:
    """Menu and toolbar part of :class:`~app.gui.main_window.MainWindow` (a mixin: the slots
    are the window's own methods)."""

    def _update_undo_actions(self) -> None:
        self.undo_action.setEnabled(self.history.can_undo())
        self.redo_action.setEnabled(self.history.can_redo())

    def _anti_aliasing_changed(self) -> None:
        """The check mark follows the policy (the renderer, known once a view has its
        OpenGL context, decides when the user has not)."""
        self.anti_aliasing_action.setChecked(self.cameras.anti_aliasing.enabled)

    # ------------------------------------------------------------------ menus
    def _action(self, menu, text, slot, shortcut=None) -> QAction:
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        action.triggered.connect(slot)
        menu.addAction(action)
        return action

    def _toggle_action(self, menu, text, slot, checked, shortcut=None, tip=None) -> QAction:
        """A checkable :meth:`_action` (``slot`` gets the new state), ``checked`` at first."""
        action = self._action(menu, text, slot, shortcut)
        action.setCheckable(True)
        action.setChecked(checked)
        if tip is not None:
            action.setStatusTip(tip)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        self.open_action = self._action(
            file_menu, "&Open…", self.open_dialog, QKeySequence.StandardKey.Open
        )
        self.recent_menu = file_menu.addMenu("Open &recent")
        examples = file_menu.addMenu("&Examples")
        for path in sorted(ASSETS_DIR.glob("*.off")):
            self._action(examples, path.name, lambda _=False, p=path: self.open_mesh(p))
        file_menu.addSeparator()
        self.save_result_action = self._action(
            file_menu, "&Save result…", self.save_result_dialog, QKeySequence.StandardKey.Save
        )
        self._action(file_menu, "Save &dual…", self.save_dual_dialog, "Ctrl+D")
        self._action(file_menu, "Save sessio&n…", self.save_session_dialog, "Ctrl+Shift+S")
        self._action(file_menu, "Open sess&ion…", self.open_session_dialog, "Ctrl+Shift+O")
        file_menu.addSeparator()
        self.screenshot_action = self._action(
            file_menu, "Export &screenshot…", self.screenshot_dialog, "Ctrl+P"
        )
        self._action(file_menu, "Export plot &data (CSV)…", self.export_csv_dialog, "Ctrl+E")
        self.export_animation_action = self._action(
            file_menu, "Export &animation…", lambda: share_actions.export_animation_dialog(self)
        )
        self.export_web_page_action = self._action(
            file_menu, "Export &web page…", lambda: share_actions.export_web_page_dialog(self)
        )
        file_menu.addSeparator()
        self._action(file_menu, "&Quit", self.close, QKeySequence.StandardKey.Quit)
        view_menu = bar.addMenu("&View")
        self.preset_actions = {
            name: self._action(
                view_menu,
                f"View {name}",
                lambda _=False, n=name: self.view_preset(n),
                f"Ctrl+{i + 1}",
            )
            for i, name in enumerate(VIEW_PRESETS)
        }
        self.reset_action = self._action(view_menu, "&Reset camera", self.reset_camera, "R")
        self.parallel_action = self._toggle_action(
            view_menu, "&Parallel projection", self.toggle_parallel, False, "Ctrl+Shift+P"
        )
        self.link_action = self._toggle_action(
            view_menu, "&Link cameras", self.toggle_link, True, "Ctrl+L"
        )
        threshold = f"{self.cameras.lod.face_threshold:,}"
        self.lod_action = self._toggle_action(
            view_menu, "&Fast interaction on large meshes", self.toggle_lod,
            self.cameras.lod.enabled,
            tip=f"While the camera moves, surfaces above {threshold} faces are drawn "
            "decimated, without edges and overlays",
        )  # fmt: skip
        self.culling_action = self._toggle_action(
            view_menu, "&Cull hidden faces on large closed meshes", self.toggle_culling,
            self.cameras.culling.enabled,
            tip=f"Surfaces above {threshold} faces that enclose a volume skip the faces "
            "turned away while the camera is outside them (the same picture, about half the "
            "render time)",
        )  # fmt: skip
        anti_aliasing = self.cameras.anti_aliasing
        self.anti_aliasing_action = self._toggle_action(
            view_menu, "&Anti-aliasing", self.toggle_anti_aliasing, anti_aliasing.enabled,
            tip="Smooth edges by multisampling (4 samples). Off by default with software "
            "OpenGL (llvmpipe), where it makes each frame about 4× slower",
        )  # fmt: skip
        anti_aliasing.on_change.append(self._anti_aliasing_changed)
        self.presentation_action = self._action(
            view_menu, "Presentation &mode", self.presentation.toggle, "F11"
        )
        view_menu.addSeparator()
        panels = view_menu.addMenu("Pa&nels")
        panels.addAction(self.toolbar.toggleViewAction())
        for dock in (self.info_dock, self.log_dock):
            panels.addAction(dock.toggleViewAction())
        edit_menu = QMenu("&Edit", self)
        bar.insertMenu(view_menu.menuAction(), edit_menu)
        self.undo_action = self._action(edit_menu, "&Undo", self.history.undo, "Ctrl+Z")
        self.redo_action = self._action(edit_menu, "&Redo", self.history.redo, "Ctrl+Shift+Z")
        edit_menu.addSeparator()
        self._action(edit_menu, "Reset to &paper defaults", self._reset_to_paper_defaults)
        edit_menu.addAction(self.editor.displace_button.text(), self.editor.displace_dialog)
        for action in (self.presentation_action, self.undo_action, self.redo_action):
            self.addAction(action)  # shortcuts work with the menu bar hidden
        self.history.changed.connect(self._update_undo_actions)
        self._update_undo_actions()
        help_menu = bar.addMenu("&Help")
        self._action(help_menu, "&About mesh-duality", self.about)
        self._refresh_recent()

    def _build_toolbar(self) -> None:
        bar = self.toolbar
        style = self.style()
        icons = {
            self.open_action: QStyle.StandardPixmap.SP_DialogOpenButton,
            self.save_result_action: QStyle.StandardPixmap.SP_DialogSaveButton,
            self.undo_action: QStyle.StandardPixmap.SP_ArrowBack,
            self.redo_action: QStyle.StandardPixmap.SP_ArrowForward,
            self.reset_action: QStyle.StandardPixmap.SP_BrowserReload,
        }
        for action, pixmap in icons.items():
            action.setIcon(style.standardIcon(pixmap))
        bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        for action in (self.open_action, self.save_result_action, self.screenshot_action):
            bar.addAction(action)
        bar.addSeparator()
        for action in (self.undo_action, self.redo_action):
            bar.addAction(action)
        bar.addSeparator()
        bar.addAction(self.reset_action)
        for name, action in self.preset_actions.items():
            action.setIconText(name)
            bar.addAction(action)
        for action in (self.parallel_action, self.link_action, self.lod_action):
            bar.addAction(action)
        self.parallel_action.setIconText("Parallel")
        self.link_action.setIconText("Link")
        self.lod_action.setIconText("Fast")
        self.screenshot_action.setIconText("Screenshot")
        self.open_action.setIconText("Open")
        self.save_result_action.setIconText("Save")
        self.addToolBar(Qt.ToolBarArea.TopToolBarArea, bar)

    def _reset_to_paper_defaults(self) -> None:
        self.build_all_pending()  # also the tabs not built yet
        self.history.reset_to_paper_defaults()

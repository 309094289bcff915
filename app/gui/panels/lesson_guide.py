"""The lesson bar: the current step's text, equation and Previous / Next, docked under the
other tabs while a lesson plays (:class:`app.gui.panels.learn_panel.LearnPanel`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDockWidget,
    QFrame,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QWidget,
)

if TYPE_CHECKING:
    from .learn_panel import LearnPanel


class LessonGuide(QDockWidget):
    """The current step's text, equation and Previous / Next, docked under other tabs.

    Compact on purpose (no title bar, one block of text): it shares the height with the
    tab it explains.
    """

    def __init__(self, panel: LearnPanel) -> None:
        super().__init__("Lesson")
        self.setObjectName("lessonGuide")
        self.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetClosable)
        self.setTitleBarWidget(QWidget())
        self.panel = panel
        body = QFrame()
        body.setObjectName("lessonGuideBody")
        body.setStyleSheet(
            "#lessonGuideBody { background: #fff8ec; border-top: 2px solid #f0b45a; }"
        )
        self.text = QLabel()
        self.text.setObjectName("lessonGuideText")
        self.text.setWordWrap(True)
        self.text.setTextFormat(Qt.TextFormat.RichText)
        self.text.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
        self.text.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.equation = QLabel()
        self.equation.setObjectName("lessonGuideEquation")
        self.equation.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.equation.setMinimumWidth(260)
        self.previous_button = QPushButton("◀ Previous")
        self.next_button = QPushButton("Next ▶")
        self.lesson_button = QPushButton("All steps")
        self.lesson_button.setToolTip("Back to the Learn tab: every step of the lesson")
        self.close_button = QPushButton("Hide")
        self.close_button.setToolTip("Hide the lesson bar (Learn → Show this step brings it back)")
        self.previous_button.clicked.connect(panel.previous_step)
        self.next_button.clicked.connect(panel.next_step)
        self.lesson_button.clicked.connect(panel.show_learn_tab)
        self.close_button.clicked.connect(self.hide)
        buttons = QGridLayout()
        buttons.setSpacing(4)
        buttons.addWidget(self.previous_button, 0, 0)
        buttons.addWidget(self.next_button, 0, 1)
        buttons.addWidget(self.lesson_button, 1, 0)
        buttons.addWidget(self.close_button, 1, 1)
        layout = QHBoxLayout(body)
        layout.setContentsMargins(10, 5, 10, 5)
        layout.addWidget(self.text, 3)
        layout.addWidget(self.equation, 2)
        layout.addLayout(buttons)
        self.setWidget(body)
        self.setMaximumHeight(150)

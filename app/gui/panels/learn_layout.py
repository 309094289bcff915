"""The widgets of the Learn tab (a mixin of :class:`~app.gui.panels.learn_panel.LearnPanel`:
``self`` is the panel): the lesson's title, steps and files on the left; the step's heading,
text, equation, what it sets, its status, the hint for lesson authors and the navigation on
the right. The panel binds them to the lesson it plays."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
from PySide6.QtWidgets import QHBoxLayout, QLabel, QListWidget, QPushButton, QVBoxLayout, QWidget


def _heading(object_name: str, scale: float, text: str = "") -> QLabel:
    """A bold, word-wrapped label ``scale`` times the default font size."""
    label = QLabel(text)
    label.setObjectName(object_name)
    label.setWordWrap(True)
    font = label.font()
    font.setPointSizeF(font.pointSizeF() * scale)
    font.setBold(True)
    label.setFont(font)
    return label


class LearnLayout:
    """Builds the Learn tab's widgets; the panel's methods are what they call."""

    def _build(self) -> None:
        self.lesson_title = _heading("lessonTitle", 1.35, "no lesson")
        self.lesson_description = QLabel()
        self.lesson_description.setWordWrap(True)
        self.lesson_file = QLabel()
        self.lesson_file.setObjectName("lessonFile")
        self.lesson_file.setWordWrap(True)
        self.lesson_file.setStyleSheet("color: #666666;")
        self.step_list = QListWidget()
        self.step_list.setObjectName("lessonSteps")
        list_font = QFont(self.step_list.font())
        list_font.setPointSizeF(list_font.pointSizeF() * 1.12)
        self.step_list.setFont(list_font)
        self.step_list.setStyleSheet("QListWidget::item { padding: 4px 2px; }")
        self.step_list.itemActivated.connect(lambda item: self.go_to(self.step_list.row(item)))
        self.step_list.itemClicked.connect(lambda item: self.go_to(self.step_list.row(item)))
        self.open_button = QPushButton("Open lesson file…")
        self.open_button.setToolTip("Read a lesson of your own (TOML; see app/lessons/paper.toml)")
        self.open_button.clicked.connect(self.open_dialog)
        self.builtin_button = QPushButton("Built-in lesson")
        self.builtin_button.clicked.connect(self._open_builtin)
        left = QWidget()
        left.setMaximumWidth(470)
        left_layout = QVBoxLayout(left)
        left_layout.setContentsMargins(0, 0, 0, 0)
        left_layout.addWidget(self.lesson_title)
        left_layout.addWidget(self.lesson_description)
        left_layout.addWidget(self.step_list, 1)
        files = QHBoxLayout()
        files.addWidget(self.open_button)
        files.addWidget(self.builtin_button)
        left_layout.addLayout(files)
        left_layout.addWidget(self.lesson_file)

        self.step_heading = _heading("stepHeading", 1.6)
        self.step_meta = QLabel()
        self.step_meta.setObjectName("stepMeta")
        self.step_meta.setWordWrap(True)
        self.step_meta.setTextFormat(Qt.TextFormat.RichText)
        self.step_text = QLabel()
        self.step_text.setObjectName("stepText")
        self.step_text.setWordWrap(True)
        self.step_text.setTextFormat(Qt.TextFormat.RichText)
        text_font = QFont(self.step_text.font())
        text_font.setPointSizeF(text_font.pointSizeF() * 1.25)
        self.step_text.setFont(text_font)
        self.step_equation = QLabel()
        self.step_equation.setObjectName("stepEquation")
        self.step_equation.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.step_equation.setMinimumHeight(90)
        self.step_equation.setStyleSheet(
            "#stepEquation { background: white; border: 1px solid #d8d8d8; padding: 14px; }"
        )
        self.step_sets = QLabel()
        self.step_sets.setObjectName("stepSets")
        self.step_sets.setWordWrap(True)
        self.step_sets.setStyleSheet("color: #555555;")
        self.hint = QLabel(
            "<b>Write your own lesson.</b> A lesson is a TOML file of <code>[[step]]</code> "
            "tables: the mesh (an asset such as <code>cow.off</code>, a file or a generator "
            "such as <code>icosphere:2</code>), the tab, a camera preset, parameters, what to "
            "highlight, two or three sentences and the equation (Unicode, or mathtext between "
            "<code>$ … $</code>). Copy <code>app/lessons/paper.toml</code>, edit it and open "
            "it with <i>Open lesson file…</i>; a mistake is reported with its line and step."
        )
        self.hint.setObjectName("lessonHint")
        self.hint.setWordWrap(True)
        self.hint.setTextFormat(Qt.TextFormat.RichText)
        self.hint.setStyleSheet(
            "#lessonHint { background: #f3f6fa; border: 1px solid #d5dde8; padding: 8px; "
            "color: #333333; }"
        )
        self.step_status = QLabel()
        self.step_status.setObjectName("stepStatus")
        self.step_status.setWordWrap(True)
        self.step_status.setTextFormat(Qt.TextFormat.RichText)
        self.previous_button = QPushButton("◀ Previous")
        self.next_button = QPushButton("Start ▶")
        self.restart_button = QPushButton("Restart")
        self.show_button = QPushButton("Show this step")
        self.show_button.setToolTip("Load the step's mesh and open its tab again")
        self.previous_button.clicked.connect(self.previous_step)
        self.next_button.clicked.connect(self.next_step)
        self.restart_button.clicked.connect(self.restart)
        self.show_button.clicked.connect(lambda: self.go_to(self.index))
        navigation = QHBoxLayout()
        navigation.addWidget(self.previous_button)
        navigation.addWidget(self.show_button)
        navigation.addWidget(self.restart_button)
        navigation.addStretch(1)
        navigation.addWidget(self.next_button)
        for button in (self.next_button, self.previous_button):
            button.setMinimumWidth(130)
        right = QWidget()
        right_layout = QVBoxLayout(right)
        right_layout.setContentsMargins(18, 4, 18, 4)
        right_layout.addWidget(self.step_heading)
        right_layout.addWidget(self.step_meta)
        right_layout.addSpacing(10)
        right_layout.addWidget(self.step_text)
        right_layout.addSpacing(10)
        right_layout.addWidget(self.step_equation)
        right_layout.addWidget(self.step_sets)
        right_layout.addWidget(self.step_status)
        right_layout.addStretch(1)
        right_layout.addWidget(self.hint)
        right_layout.addSpacing(8)
        right_layout.addLayout(navigation)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        layout.addWidget(left, 2)
        layout.addWidget(right, 3)

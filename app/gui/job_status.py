"""The main window's status bar: mesh counts, the running jobs' progress, Cancel, job log."""

from __future__ import annotations

import time

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import (
    QLabel,
    QProgressBar,
    QPushButton,
)

from ...core.errors import counted

SHOW_PROGRESS_SECONDS = 0.3
"""A job running this long shows its progress bar and Cancel."""
LOGGED_JOB_SECONDS = 0.3
QUIET_SECONDS = 2.0
"""A job logged less than QUIET_SECONDS ago under the same key is logged again only when
it took LOGGED_JOB_SECONDS or more (slider bursts give one line, slow jobs all theirs)."""


class JobStatus:
    """Status-bar part of :class:`~app.gui.main_window.MainWindow` (a mixin: it uses the
    window's ``document``, ``runner``, ``log_dock`` and ``loading``)."""

    def _build_status_bar(self) -> None:
        bar = self.statusBar()
        self.counts_label = QLabel("no mesh")
        self.time_label = QLabel("")
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setMaximumWidth(220)
        self.progress.hide()
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.hide()
        self.cancel_button.clicked.connect(self._cancel_jobs)
        bar.addWidget(self.counts_label, 1)
        bar.addPermanentWidget(self.time_label)
        bar.addPermanentWidget(self.progress)
        bar.addPermanentWidget(self.cancel_button)
        self._running: set[str] = set()
        self._job_logged: dict[str, float] = {}  # key -> when it was last logged
        self._job_start: dict[str, float] = {}

    def _connect_status_bar(self) -> None:
        """Keep the counts current with the document and the progress with the runner's
        jobs (once every other part of the window is built)."""
        for changed in (self.document.mesh_changed, self.document.geometry_changed):
            changed.connect(self._update_status)
        self.runner.started.connect(self._job_started)
        self.runner.finished.connect(self._job_finished)
        self.runner.progressed.connect(self._job_progress)

    def _update_status(self) -> None:
        mesh = self.document.mesh
        if mesh is None:
            self.counts_label.setText("no mesh")
            return
        name = self.document.file_name("mesh")
        self.counts_label.setText(
            f"{name}: {mesh.n_vertices} vertices, {mesh.n_edges} edges, {mesh.n_faces} faces"
            f" | χ = {mesh.euler_characteristic}, genus {mesh.genus}, "
            f"{counted(mesh.n_boundary_loops, 'boundary loops')}"
        )

    def _job_started(self, key: str) -> None:
        self._running.add(key)
        started = self._job_start[key] = time.perf_counter()
        self.progress.setValue(0)
        # a job whose first stage is long (building a mesh) reports no progress for a
        # while: its bar and Cancel appear after SHOW_PROGRESS_SECONDS all the same
        # (a timer the window owns: QTimer.singleShot(ms, context, functor) needs PySide 6.7)
        timer = QTimer(self)
        timer.setSingleShot(True)
        timer.timeout.connect(lambda: self._show_progress(key, started))
        timer.timeout.connect(timer.deleteLater)
        timer.start(int(SHOW_PROGRESS_SECONDS * 1000))

    def _show_progress(self, key: str, started: float) -> None:
        if key in self._running and self._job_start.get(key) == started:
            self.progress.show()
            self.cancel_button.show()

    def _job_progress(self, key: str, fraction: float) -> None:
        if time.perf_counter() - self._job_start.get(key, 0.0) > SHOW_PROGRESS_SECONDS:
            self.progress.show()
            self.cancel_button.show()
        self.progress.setValue(int(1000 * fraction))

    def _job_finished(self, key: str, seconds: float) -> None:
        self._running.discard(key)
        if seconds:
            self.time_label.setText(f"{key}: {seconds * 1000:.0f} ms")
            now = time.perf_counter()
            quiet = now - self._job_logged.get(key, -QUIET_SECONDS) >= QUIET_SECONDS
            if quiet or seconds >= LOGGED_JOB_SECONDS:
                # a slider drag runs one job per step: log the burst once, not 50 lines
                self._job_logged[key] = now
                self.log_dock.log(f"{key}: {seconds * 1000:.0f} ms")
        if not self._running:
            self.progress.hide()
            self.cancel_button.hide()

    def _cancel_jobs(self) -> None:
        for key in list(self._running):
            self.runner.cancel(key)
        if self.loading is not None:
            self.statusBar().showMessage(f"opening {self.loading.name} cancelled", 5000)
            self.log_dock.log(f"opening {self.loading} cancelled", "warning")
            self.loading = None

"""An animation's scene is the tab's view: the first and last steps of eq. (3) drawn by
:mod:`app.scene.replay` (what ``mesh-duality animate`` renders) against the Reconstruction
tab's own step view, with the view's camera and size."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.gui


def test_first_and_last_steps_match_the_reconstruction_tabs_step_view(window, wait_jobs, tmp_path):
    from mesh_duality.app.figures.render import OffscreenRenderer
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel
    from mesh_duality.app.scene import replay
    from mesh_duality.app.scene.neighbourhood import CameraPose

    panel = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    result = panel.result
    view = panel.step_view
    shown = np.asarray(view.datasets["ghost"].points)
    n = result.visiting_order.shape[0]
    diffs, pictures = [], []
    for step in (0, n):
        panel.step_slider.setValue(step)
        view.render()
        gui = np.asarray(view.plotter.screenshot(return_img=True))[..., :3]
        cam = view.plotter.camera
        pose = CameraPose(cam.position, cam.focal_point, cam.up, cam.parallel_scale)
        h, w = gui.shape[:2]
        with OffscreenRenderer((w, h)) as r:
            ours = r.render(
                lambda pl, s=step: replay.add_propagation_step(
                    pl, shown, result.faces, result.visiting_order, result.face_depth,
                    result.seed_edges, s, panel.colour_by.currentText(),
                    other_seeds=panel.show_all_seeds.isChecked(),
                ),
                pose,
            )  # fmt: skip
        Image.fromarray(np.concatenate([gui, ours], 1)).save(tmp_path / f"step{step}.png")
        diffs.append(np.abs(gui.astype(int) - ours.astype(int)))
        pictures.append(gui.astype(int))
    # the two steps are different pictures (seeds only; every face visited) ...
    assert (np.abs(pictures[0] - pictures[1]).max(axis=2) > 40).mean() > 0.05
    # ... and at each, the replay's scene is the view's, up to anti-aliased edge pixels
    for d in diffs:
        assert d.mean() < 3.0 and (d.max(axis=2) > 40).mean() < 0.02


def test_the_smoothing_frame_is_the_smoothing_tabs_dual_view(window, wait_jobs, tmp_path):
    """At the tab's k, the dual smoothing drawn by :func:`app.scene.replay.add_smoothed_surface`
    (the animation's panel) against the tab's own dual view, same camera and size."""
    from mesh_duality.app.figures.render import OffscreenRenderer
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel
    from mesh_duality.app.scene import replay
    from mesh_duality.app.scene.neighbourhood import CameraPose

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    view = panel.dual_view
    view.render()
    gui = np.asarray(view.plotter.screenshot(return_img=True))[..., :3]
    poly = view.datasets["surface"].copy()
    cam = view.plotter.camera
    pose = CameraPose(cam.position, cam.focal_point, cam.up, cam.parallel_scale)
    h, w = gui.shape[:2]
    with OffscreenRenderer((w, h)) as r:
        ours = r.render(
            lambda pl: replay.add_smoothed_surface(pl, poly, panel.lut, panel.clim), pose
        )
    Image.fromarray(np.concatenate([gui, ours], 1)).save(tmp_path / "smoothing.png")
    d = np.abs(gui.astype(int) - ours.astype(int))
    coloured = (gui.max(axis=2).astype(int) - gui.min(axis=2)) > 40
    assert coloured.mean() > 0.05  # the view shows a coloured mesh
    assert d.mean() < 3.0 and (d.max(axis=2) > 40).mean() < 0.02

"""``mesh-duality animate``: frame counts and sizes of the files, and what the frames show.

Expectations are independent of the renderer's code: frame counts from fps × seconds, the
Table of colours by saturation (the ghost of the not-yet-visited mesh and the grey of the
undetermined vertices are grey; visited faces and error colours are saturated), the first
frame's silhouette as the last frame's coloured area (eq. (3) visits every face of a
closed connected mesh), and a locked colour bar that stays pixel-identical.
"""

from __future__ import annotations

import itertools
import json
import re
import subprocess

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image, ImageSequence

from mesh_duality.app.cli import main
from mesh_duality.app.share.animation import frame_states, smoothing_animation
from mesh_duality.app.share.encode import EncodeError, encode
from mesh_duality.core import generators as g
from mesh_duality.core.io import read_mesh, write_mesh


@pytest.fixture(scope="module")
def sphere(tmp_path_factory) -> str:
    """An icosphere of 320 faces with 5 % of its edges flipped: odd valences, hence seed
    edges for eq. (4); closed and connected, so the BFS of eq. (3) reaches every face."""
    path = tmp_path_factory.mktemp("mesh") / "flipped.off"
    write_mesh(path, g.random_edge_flips(g.icosphere(2), 0.05, seed=0))
    return str(path)


def gif_frames(path) -> list[np.ndarray]:
    with Image.open(path) as image:
        return [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(image)]


def mp4_frames(path) -> tuple[tuple[int, int], list[np.ndarray]]:
    """The size in the stream's header and the decoded RGB frames (by the wheel's ffmpeg)."""
    result = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path), "-f", "rawvideo",
         "-pix_fmt", "rgb24", "-"],
        capture_output=True, check=True, timeout=60,
    )  # fmt: skip
    stream = re.search(r"Video: h264.*?, (\d+)x(\d+)", result.stderr.decode())
    assert stream, result.stderr.decode()
    w, h = int(stream[1]), int(stream[2])
    data = np.frombuffer(result.stdout, np.uint8)
    assert data.size % (w * h * 3) == 0
    return (w, h), list(data.reshape(-1, h, w, 3))


def saturated(frame: np.ndarray, below: int) -> np.ndarray:
    """Pixels under row ``below`` (below the header text) whose HSV saturation is > 0.3."""
    f = frame[below:].astype(np.float64)
    top, low = f.max(axis=2), f.min(axis=2)
    return (top - low) > 0.3 * np.maximum(top, 1.0)


def not_white(frame: np.ndarray, below: int) -> np.ndarray:
    return frame[below:].min(axis=2) < 235


def test_frame_states_spread_evenly_first_and_last_shown():
    # 5 states over 9 frames: rint(0, .5, 1, 1.5, 2, 2.5, 3, 3.5, 4) with halves to even
    assert frame_states(5, 9).tolist() == [0, 0, 1, 2, 2, 2, 3, 4, 4]
    # fewer frames than states: the first and last always shown
    assert frame_states(100, 3).tolist() == [0, 50, 99]
    assert frame_states(7, 1).tolist() == [6]


def test_reconstruction_gif_grows_from_the_seed_to_the_whole_silhouette(tmp_path, capsys, sphere):
    out = tmp_path / "rec.gif"
    code = main(
        ["animate", "reconstruction", sphere, "-o", str(out), "--fps", "5", "--seconds", "2",
         "--size", "320x240", "--json"]
    )  # fmt: skip
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    frames = gif_frames(out)
    assert len(frames) == 10 == report["frames"]  # 5 fps × 2 s
    assert all(f.shape == (240, 320, 3) for f in frames)
    below = 48  # under the two header lines
    coloured = [int(saturated(f, below).sum()) for f in frames]
    silhouette = int(not_white(frames[0], below).sum())  # the pale ghost of the whole mesh
    assert silhouette > 0.15 * (240 - below) * 320
    # step 0: only the seed edge is coloured; each later step adds faces, none leaves
    assert coloured[0] < 0.03 * silhouette
    assert all(b >= a - 0.01 * silhouette for a, b in itertools.pairwise(coloured))
    assert coloured[4] > coloured[0] + 0.1 * silhouette
    # the last step: every face visited, so the coloured area is the silhouette
    assert abs(coloured[-1] - silhouette) < 0.03 * silhouette
    assert report["visited"] == 320 and report["faces"] == 320


def test_noise_mp4_colours_the_mesh_ring_by_ring(tmp_path, capsys, sphere):
    out = tmp_path / "noise.mp4"
    assert main(["animate", "noise", sphere, "-o", str(out), "--fps", "4", "--seconds", "2",
                 "--size", "320x240", "--json"]) == 0  # fmt: skip
    report = json.loads(capsys.readouterr().out)
    size, frames = mp4_frames(out)
    assert size == (320, 240) and len(frames) == 8 == report["frames"]
    below = 48
    # the colour bar at the right is saturated in every frame: count the mesh's part only
    left = [saturated(f, below)[:, : 320 - 90] for f in frames]
    coloured = [int(m.sum()) for m in left]
    silhouette = int(not_white(frames[-1], below)[:, : 320 - 90].sum())
    assert coloured[0] < 0.1 * silhouette  # ring 0: the seeds only, the rest grey
    assert all(b >= a - 0.02 * silhouette for a, b in itertools.pairwise(coloured))
    assert coloured[-1] > 0.9 * silhouette  # every vertex determined by the last ring


def test_smoothing_changes_the_mesh_under_a_locked_colour_bar(tmp_path, capsys, sphere):
    out = tmp_path / "smooth.gif"
    assert main(["animate", "smoothing", sphere, "-o", str(out), "--fps", "4", "--seconds", "1",
                 "-k", "3", "--size", "400x240", "--json"]) == 0  # fmt: skip
    report = json.loads(capsys.readouterr().out)
    assert len(gif_frames(out)) == 4 and report["states"] == 4  # k = 0, 1, 2, 3
    # the frames before encoding (a GIF re-quantizes each frame's palette)
    anim = smoothing_animation(read_mesh(sphere), size=(400, 240), fps=4, seconds=1, iterations=3)
    try:
        frames = [anim.frame(i).astype(int) for i in range(anim.n_frames)]
    finally:
        anim.close()
    bar_w = 90  # the colour bar's column: max(90, 0.11 × 400)
    # the range is locked: the bar (title, ticks, gradient) is the same in every frame
    assert all(np.array_equal(f[60:, -bar_w:], frames[0][60:, -bar_w:]) for f in frames[1:])
    # the surfaces do change with k
    meshes = [f[60:, :-bar_w] for f in frames]
    assert all(np.abs(m - p).mean() > 0.5 for p, m in itertools.pairwise(meshes))


def test_bad_requests_exit_with_one_line_and_write_nothing(tmp_path, capsys, sphere):
    out = tmp_path / "a.avi"
    assert main(["animate", "noise", sphere, "-o", str(out)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ".mp4 or .gif" in err[0] and not out.exists()
    small = tmp_path / "small.gif"
    assert main(["animate", "noise", sphere, "-o", str(small), "--size", "100x50"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "too small" in err[0] and not small.exists()
    noisy = tmp_path / "noisy.gif"
    assert main(["animate", "smoothing", sphere, "-o", str(noisy), "--noise", "pink:1"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--noise must be normal:S, iso:S" in err[0] and not noisy.exists()
    # the plain icosphere has no edge of two odd valences: eq. (4) has no seed to replay
    clean = tmp_path / "clean.gif"
    assert main(["animate", "reconstruction", "icosphere:2", "-o", str(clean)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nothing to replay" in err[0] and not clean.exists()
    assert not list(tmp_path.iterdir())  # no temporary file left behind


def test_encode_refuses_odd_mp4_sides_and_frames_of_another_size(tmp_path):
    black = np.zeros((120, 160, 3), np.uint8)
    with pytest.raises(EncodeError, match="even"):
        encode([black], 1, (161, 120), tmp_path / "x.mp4", 10)
    with pytest.raises(EncodeError, match="shape"):
        encode([black[:, :100]], 1, (160, 120), tmp_path / "y.gif", 10)

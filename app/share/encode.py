"""Encode a sequence of RGB frames as MP4 (H.264) or GIF, written atomically.

MP4 goes through the ffmpeg executable that the ``imageio-ffmpeg`` wheel ships (libx264,
yuv420p, so every player and slide program opens it); GIF through Pillow's writer
(looping, one palette per frame; Pillow is what imageio's GIF plugin calls, so imageio
itself is not needed). Only numpy, Pillow and imageio-ffmpeg are imported.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

FORMATS = (".mp4", ".gif")


class EncodeError(ValueError):
    """Frames that cannot be encoded as asked (an unknown format, an odd or empty size)."""


def encode(
    frames: Iterable[np.ndarray],
    n_frames: int,
    size: tuple[int, int],
    path: str | Path,
    fps: float,
    progress: Callable[[int, int], None] | None = None,
) -> None:
    """Write ``frames`` ((h, w, 3) uint8 arrays of ``size`` = (w, h)) to ``path`` (its
    suffix chooses the format); :func:`app.share.animation.write` wraps this in an atomic
    write."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise EncodeError(f"unknown animation format {path.suffix!r}: use .mp4 or .gif")
    if not fps > 0:
        raise EncodeError(f"the frame rate must be positive, got {fps!r}")
    w, h = int(size[0]), int(size[1])
    if suffix == ".mp4" and (w % 2 or h % 2):
        raise EncodeError(f"H.264 needs even frame sides, got {w}x{h}")

    def checked(frame: np.ndarray) -> np.ndarray:
        frame = np.ascontiguousarray(frame, dtype=np.uint8)
        if frame.shape != (h, w, 3):
            raise EncodeError(f"a frame of shape {frame.shape} in a {w}x{h} animation")
        return frame

    if suffix == ".mp4":
        import imageio_ffmpeg

        writer = imageio_ffmpeg.write_frames(
            str(path),
            (w, h),
            fps=float(fps),
            codec="libx264",
            pix_fmt_in="rgb24",
            pix_fmt_out="yuv420p",
            quality=8,
            macro_block_size=2,
            ffmpeg_log_level="error",
            output_params=["-f", "mp4"],
        )
        writer.send(None)
        try:
            for i, frame in enumerate(frames):
                writer.send(checked(frame))
                if progress:
                    progress(i + 1, n_frames)
        finally:
            writer.close()
        return
    from PIL import Image

    # Pillow's own GIF writer (the plugin imageio uses), fed lazily: one frame in memory
    # at a time while rendering, all frames quantized once at save
    images = (Image.fromarray(checked(f)) for f in frames)
    first = next(images, None)
    if first is None:
        raise EncodeError("an animation needs at least one frame")
    if progress:
        progress(1, n_frames)

    def rest():
        for i, image in enumerate(images, start=2):
            yield image
            if progress:
                progress(i, n_frames)

    first.save(
        path,
        format="GIF",
        save_all=True,
        append_images=rest(),
        duration=round(1000.0 / float(fps)),
        loop=0,
        optimize=False,
    )

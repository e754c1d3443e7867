"""Animated GIFs written fast: the static figure is drawn once, each frame redraws only what moves (blitting).

matplotlib's writers redraw the whole figure for every frame: ticks, labels, legend and every obstacle,
then PIL quantises each RGBA frame with median cut. Here the figure is rendered once; per frame the
background is restored, the part of a growing artist that is new (a trail) is drawn into it and kept,
the moving artists are drawn on top, and the pixels are quantised with PIL's fast octree. The frames are
the pixels a full redraw would give, up to antialiasing where trail segments meet.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from contextlib import suppress
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def write_gif(fig: Figure, path: str | Path, frames: Sequence[int], update: Callable[[int], None],
              moving: Sequence, *, grow: Callable[[int, int], Iterable] | None = None, fps: float = 20,
              progress: Callable[[int, int], None] | None = None) -> None:
    """Write the animation of `fig` to `path` (not atomically: the caller writes to a temporary file).

    Args:
        fig: the figure, with its layout settled (no layout engine: the background must not move).
        frames: the frame numbers, passed to `update` and `grow` in order.
        update: sets the `moving` artists for frame k.
        moving: the artists redrawn on every frame (drawn in this order).
        grow: (previous k, k) -> artists to draw into the background for good (the trail's new segments);
            they are drawn once and stay in every later frame.
        fps: frames per second.
        progress: called with (frames done, frames) after each frame.
    """
    from PIL import Image

    canvas = FigureCanvasAgg(fig)
    for artist in moving:
        artist.set_animated(True)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    previous = int(frames[0]) if len(frames) else 0
    for done, k in enumerate(frames, start=1):
        k = int(k)
        canvas.restore_region(background)
        if grow is not None:
            added = list(grow(previous, k))
            for artist in added:
                fig.draw_artist(artist)
            if added:
                background = canvas.copy_from_bbox(fig.bbox)
        previous = k
        update(k)
        for artist in moving:
            fig.draw_artist(artist)
        rgb = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
        images.append(rgb.quantize(colors=255, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE))
        if progress is not None:
            progress(done, len(frames))
    if not images:
        raise ValueError("an animation needs at least one frame")
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], duration=1000.0 / fps, loop=0)
    with suppress(OSError):
        os.chmod(path, 0o644)

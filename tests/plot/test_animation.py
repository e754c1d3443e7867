"""The blitting GIF writer: its frames are the pixels a full redraw gives, the trail grows, progress counts."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from PIL import Image

from fuzzyrules.plot.animation import write_gif

POINTS = np.column_stack([np.linspace(0, 1, 11), np.linspace(0, 1, 11) ** 2])


def figure():
    fig = Figure(figsize=(3, 3), dpi=50)
    ax = fig.add_subplot()
    ax.plot([0, 1], [1, 0], color="0.5")  # static
    ax.set_xlim(-0.1, 1.1)
    ax.set_ylim(-0.1, 1.1)
    trail = LineCollection([], linewidths=2, colors="tab:red")
    ax.add_collection(trail, autolim=False)
    (dot,) = ax.plot([], [], "o", color="tab:blue")
    return fig, trail, dot


def full_redraw(k: int) -> np.ndarray:
    """Frame k drawn from scratch: the whole trail up to k and the dot at k."""
    fig, trail, dot = figure()
    trail.set_segments([POINTS[i:i + 2] for i in range(k)])
    dot.set_data([POINTS[k, 0]], [POINTS[k, 1]])
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].astype(int)


def test_frames_match_a_full_redraw_and_progress_counts(tmp_path):
    fig, trail, dot = figure()
    frames = [0, 3, 7, 10]

    def grow(previous, k):
        trail.set_segments([POINTS[i:i + 2] for i in range(previous, k)])
        return [trail] if k > previous else []

    calls = []
    write_gif(fig, tmp_path / "a.gif", frames, lambda k: dot.set_data([POINTS[k, 0]], [POINTS[k, 1]]), [dot],
              grow=grow, fps=10, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 4 and im.info["duration"] == 100
        for i, k in enumerate(frames):
            im.seek(i)
            got = np.asarray(im.convert("RGB")).astype(int)
            want = full_redraw(k)
            # the same picture: only where trail segments meet (antialiased twice) and in the palette's
            # rounding may a pixel differ, and then slightly
            assert got.shape == want.shape
            assert np.mean(np.abs(got - want) > 24) < 0.002, (k, np.mean(np.abs(got - want) > 24))

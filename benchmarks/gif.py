"""`fuzzy simulate --gif`'s writer against matplotlib's own (a full redraw and PillowWriter per frame), on the
same run and the same frames, alternately: a ratio, not absolute times.

    .venv/bin/python benchmarks/gif.py [--scenario fig14] [--frames N] [--rounds R]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run as a script from anywhere

from benchmarks.timing import machine_info


def pillow_writer(fig, path, frames, update, moving, *, grow=None, fps=20, progress=None):
    """The yardstick: what save_gif did before, matplotlib's PillowWriter redrawing the whole figure."""
    from matplotlib import animation

    segments, colors = [], []
    writer = animation.PillowWriter(fps=fps)
    with writer.saving(fig, path, fig.dpi):
        previous = int(frames[0])
        for k in frames:
            for artist in (grow(previous, int(k)) if grow else []):  # the whole trail so far, redrawn
                segments += list(artist.get_segments())
                colors += list(artist.get_colors())
                artist.set_segments(segments)
                artist.set_color(colors)
            previous = int(k)
            update(int(k))
            writer.grab_frame()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="fig14")
    parser.add_argument("--frames", type=int, default=60, help="frames per GIF (both writers)")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()

    from fuzzyrules.plot import trajectory
    from fuzzyrules.sim.loop import Options, simulate
    from fuzzyrules_cli.simulate import load

    s = load(args.scenario)
    result = simulate([s], [0], Options(kind="t1"))
    ticks = len(result.robot(0)["t"])
    every = max(1, ticks // args.frames)
    fast = trajectory.write_gif
    times: dict[str, list[float]] = {"blitting": [], "PillowWriter": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):
            for label, writer in (("blitting", fast), ("PillowWriter", pillow_writer)):
                trajectory.write_gif = writer
                t = time.perf_counter()
                trajectory.save_gif(result, s, 0, Path(tmp) / f"{label}.gif", every=every)
                times[label].append(time.perf_counter() - t)
        trajectory.write_gif = fast
        from PIL import Image

        frames = Image.open(Path(tmp) / "blitting.gif").n_frames
    ratios = [b / a for a, b in zip(times["blitting"], times["PillowWriter"])]
    print(machine_info())
    print(f"{args.scenario}: {frames} frames; median s: blitting {statistics.median(times['blitting']):.2f}, "
          f"PillowWriter {statistics.median(times['PillowWriter']):.2f}; speed-up median {statistics.median(ratios):.1f}x "
          f"[{min(ratios):.1f}, {max(ratios):.1f}] (target >= 5x)")


if __name__ == "__main__":
    main()

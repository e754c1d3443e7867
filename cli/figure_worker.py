"""trajectory.png drawn in a second process, on the machine's other core, while the simulation runs.

`Worker.start()` launches `python -m fuzzyrules_cli.figure_worker`; `fuzzy simulate` calls it after its first
control tick, so the child never competes with the command's start-up. The child imports matplotlib and the
figure code (about half a second, the largest part of drawing the figure) while the loop runs;
`Worker.send(result, scenario)` then hands it the run and a `Sketch` of the scenario (pickled, on its stdin)
and `Worker.png()` reads the PNG back (on its stdout). The child draws with the same `trajectory_figure` and
`savefig` call as the command in-process (`png_bytes`), so the bytes are the same; the command writes the file,
atomically, with the others.

The child never outlives the command: it is in a session of its own, so a Ctrl-C reaches only the command,
which kills it (`close`); a command that dies closes the pipe, and the child, reading end-of-file, exits.
A child that fails makes `png()` raise `FigureFailed` with the child's last line of error. Without a child
(never started, FUZZYRULES_FIGURE_PROCESS=0, or none could be started) `png()` draws in-process.
"""

from __future__ import annotations

import os
import pickle
import struct
import subprocess
import sys
import tempfile

VARIABLE = "FUZZYRULES_FIGURE_PROCESS"
DPI = 120
_HEADER = struct.Struct("<Q")


class FigureFailed(RuntimeError):
    """The figure process could not draw trajectory.png."""


class Sketch:
    """What the trajectory figure reads of a scenario (its name, the robot's radius, `build_world()`'s obstacles
    and arena) as plain values: the child unpickles it without the scenario's model or the simulator's compiled
    geometry (pydantic models, numba), which it would otherwise import for nothing."""

    def __init__(self, scenario) -> None:
        from types import SimpleNamespace

        world = scenario.build_world()
        self.name = scenario.name
        self.robot = SimpleNamespace(radius=scenario.robot.radius)
        self.world = SimpleNamespace(circles=world.circles, polygons=tuple(world.polygons), arena=world.arena)

    def build_world(self):
        return self.world


def png_bytes(result, scenario, index: int = 0) -> bytes:
    """trajectory.png of robot `index`: the figure the command writes (in-process or in the child)."""
    import io

    from fuzzyrules.plot.trajectory import trajectory_figure

    buffer = io.BytesIO()
    trajectory_figure(result, scenario, index).savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


class Worker:
    """The figure of one run: `start()` (any number of times), `send` the run, `png()`; `close()` always."""

    def __init__(self) -> None:
        self.process: subprocess.Popen | None = None
        self.errors = None
        self.tried = False
        self.run: tuple | None = None

    def start(self) -> bool:
        """Start the child, once (True then); nothing when FUZZYRULES_FIGURE_PROCESS=0 or no process can start."""
        if self.tried:
            return False
        self.tried = True
        if os.environ.get(VARIABLE) == "0":
            return False
        self.errors = tempfile.TemporaryFile()
        try:
            self.process = subprocess.Popen([sys.executable, "-m", "fuzzyrules_cli.figure_worker"],
                                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.errors,
                                            start_new_session=True)
        except OSError:
            self.errors.close()
            self.errors = None
        return self.process is not None

    def send(self, result, scenario, index: int = 0) -> None:
        """Hand the run to the child (it starts drawing at once), or keep it for `png()` without one."""
        self.run = (result, scenario, index)
        if self.process is None:
            return
        data = pickle.dumps((result, Sketch(scenario), index), protocol=pickle.HIGHEST_PROTOCOL)
        try:
            self.process.stdin.write(_HEADER.pack(len(data)) + data)
            self.process.stdin.close()
        except OSError:  # the child is gone: png() reports why
            pass

    def png(self) -> bytes:
        """The PNG's bytes of the run sent: the child's, once drawn (it then exits, unwaited: `close` reaps
        it), or drawn here when there is no child."""
        if self.process is None:
            return png_bytes(*self.run)
        head = self.process.stdout.read(_HEADER.size)
        size = _HEADER.unpack(head)[0] if len(head) == _HEADER.size else -1
        data = self.process.stdout.read(size) if size > 0 else b""
        if size > 0 and len(data) == size:
            return data
        code = self.process.wait()
        self.errors.seek(0)
        lines = self.errors.read().decode("utf-8", "replace").strip().splitlines()
        raise FigureFailed(f"the process drawing trajectory.png failed (exit {code})"
                           + (f": {lines[-1]}" if lines else ""))

    def close(self) -> None:
        """Stop the child if it still runs (an interrupted or failed command), and release its pipes."""
        if self.process is None:
            return
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout, self.errors):
            try:
                stream.close()
            except OSError:
                pass


def main() -> int:
    """The child: import, read one pickled (result, scenario, index), write its PNG; nothing read: exit 0."""
    source, sink = sys.stdin.buffer, sys.stdout.buffer
    import fuzzyrules.plot.trajectory  # noqa: F401  the expensive part, done while the command runs

    head = source.read(_HEADER.size)
    if len(head) < _HEADER.size:  # the command ended without a figure (an error, or Ctrl-C)
        return 0
    result, scenario, index = pickle.loads(source.read(_HEADER.unpack(head)[0]))
    data = png_bytes(result, scenario, index)
    sink.write(_HEADER.pack(len(data)) + data)
    sink.flush()
    os._exit(0)  # done: the interpreter's teardown (matplotlib, numba) would only delay the command's exit


if __name__ == "__main__":
    sys.exit(main())

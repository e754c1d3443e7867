"""The figures of the notebook views, as PNG bytes: a controller's membership functions, simulated paths.

matplotlib is imported here only, inside the functions; `Figure` objects are used directly (no pyplot).
"""

from __future__ import annotations

import io

DPI = 80


def png(figure) -> bytes:
    """The figure rendered as PNG bytes."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, bbox_inches="tight")
    return buffer.getvalue()


def memberships(controller) -> bytes:
    """One panel per variable of `controller`: its terms as `fuzzy plot` draws them (T1 and footprints)."""
    from matplotlib.figure import Figure

    from fuzzyrules.plot.membership import draw_variable

    variables = [*controller.inputs, *controller.outputs]
    figure = Figure(figsize=(6.0, 2.2 * len(variables)), layout="constrained")
    for ax, v in zip(figure.subplots(len(variables), 1, squeeze=False)[:, 0], variables):
        draw_variable(ax, v)
        ax.set_title(f"{v.role} {v.name}", fontsize=10, loc="left")
    return png(figure)


def paths(result) -> bytes:
    """Every robot's path (solid, coloured by robot) and its target's (dashed), in the plane [mm]."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(5.0, 5.0), layout="constrained")
    ax = figure.subplots()
    for i in range(result.n):
        run = result.robot(i)
        line, = ax.plot(run["pose"][:, 0], run["pose"][:, 1], linewidth=1.6, label=f"{result.names[i]} #{i}")
        ax.plot(run["pose"][-1, 0], run["pose"][-1, 1], "o", color=line.get_color(), markersize=4)
        target = result.target_paths[i] if i < len(result.target_paths) else run["target"][:, :2]
        ax.plot(target[:, 0], target[:, 1], "--", color=line.get_color(), linewidth=0.9, alpha=0.7)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.grid(True, color="0.88", linewidth=0.6)
    ax.set_title(f"{result.kind.upper()}: robot (solid, dot at the end), target (dashed)", fontsize=10)
    if result.n <= 8:
        ax.legend(fontsize=8, frameon=False)
    return png(figure)

"""Figures of `.rules` controllers: membership functions (with IT2 footprints) and T1 / IT2 control surfaces.

It stands on the compiler (surfaces), the model's footprints and the simulator's results (trajectories).
Every function returns a `matplotlib.figure.Figure` built without pyplot: nothing is shown, printed or
saved, and no backend is selected. `to_png` renders one to PNG bytes.

    doc = fuzzyrules.load("rules/attraction.rules")
    fig = membership_figure(doc, "attraction", "d")                  # 8 x 4.5 in at 120 dpi
    fig = surface_figure(doc, "attraction", "VR", resolution=81)     # 15 x 4.5 in: T1 | IT2 | IT2 - T1
    for target in plot_targets(doc):                                 # every variable and output surface
        png = to_png(render(doc, target))

Modules: `membership` and `surface` (the figures above), `trajectory` (closed-loop runs, one or side by
side), `scene` (what a run looks like on axes, shared by those figures and the GIF), `gif` (an animated
run). It stands on matplotlib (never pyplot), the model, the compiler (surfaces) and the simulator's
results and scenarios (trajectories); nothing but the CLI imports it, and only inside its commands.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Literal

from matplotlib.figure import Figure

from fuzzyrules.model.document import Document
from fuzzyrules.plot.membership import DPI, MF_SIZE, find_entity, find_variable, membership_figure
from fuzzyrules.plot.surface import (
    RESOLUTION, SURFACE_SIZE, Surface, compute_surface, surface_figure, surface_figure_from,
)


@dataclass(frozen=True)
class PlotTarget:
    """One figure to draw: the membership functions of a variable, or the surface of an output."""

    kind: Literal["variable", "surface"]
    entity: str  # the controller (variables) or controller / system (surfaces)
    name: str  # the variable or output

    def filename(self, stem: str) -> str:
        """`<stem>-<entity>-<variable>.png`, or `<stem>-<entity>-<output>-surface.png`."""
        suffix = "-surface" if self.kind == "surface" else ""
        return f"{stem}-{self.entity}-{self.name}{suffix}.png"


def variable_target(document: Document, controller: str | None, variable: str) -> PlotTarget:
    """The membership figure of `variable`, its controller resolved (CompileError if unknown)."""
    entity = find_entity(document, controller, want="controller", has=variable)
    find_variable(entity, variable)
    return PlotTarget("variable", entity.name, variable)


def surface_target(document: Document, name: str | None, output: str) -> PlotTarget:
    """The surface figure of `output`, its controller or system resolved (CompileError if unknown)."""
    from fuzzyrules.errors import CompileError, error
    from fuzzyrules.suggest import did_you_mean

    entity = find_entity(document, name, has=output)
    if output not in entity.output_names:
        raise CompileError([error(f"{entity.kind} '{entity.name}' has no output '{output}' (outputs: "
                                  f"{', '.join(entity.output_names) or 'none'})", None,
                                  did_you_mean(output, entity.output_names))])
    return PlotTarget("surface", entity.name, output)


def plot_targets(document: Document, name: str | None = None) -> list[PlotTarget]:
    """Every variable of every controller of the file and of the files it uses, and every output surface of
    those controllers and systems (a used definition that a name of the file hides is left out).

    `name` restricts them to one controller or system (which may come from a used file).
    """
    entities = [find_entity(document, name)] if name is not None else _visible(document)
    out = []
    for e in entities:
        if e.kind == "controller":
            out += [PlotTarget("variable", e.name, v.name) for v in (*e.inputs, *e.outputs)]
        if e.inputs:
            out += [PlotTarget("surface", e.name, o) for o in e.output_names]
    return out


def _visible(document: Document) -> list:
    """The controllers and systems `document` sees by name: its own, then those of its used files."""
    return [document.find(n) for n in document.visible_names()]


def render(document: Document, target: PlotTarget, *, fou_scale: float = 1.0, resolution: int = RESOLUTION,
           inputs=None, fix=None, reducer: str | None = None, kinds=None) -> Figure:
    """The figure of one target (`inputs`, `fix`, `resolution`, `reducer` and `kinds` ("t1", "it2"; None:
    both where IT2 applies) apply to surfaces only)."""
    if target.kind == "variable":
        return membership_figure(document, target.entity, target.name, fou_scale=fou_scale)
    return surface_figure(document, target.entity, target.name, inputs=inputs, fix=fix, fou_scale=fou_scale,
                          resolution=resolution, reducer=reducer, kinds=kinds)


def to_png(figure: Figure, dpi: int | None = None) -> bytes:
    """The figure as PNG bytes (at its own dpi unless given), without touching pyplot."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi or figure.dpi)
    return buffer.getvalue()


__all__ = [
    "DPI", "MF_SIZE", "RESOLUTION", "SURFACE_SIZE", "PlotTarget", "Surface", "compute_surface", "find_entity",
    "find_variable", "membership_figure", "plot_targets", "render", "surface_figure", "surface_figure_from",
    "surface_target", "to_png", "variable_target",
]

"""Control surfaces: an output of a controller or system over one or two of its inputs, T1 vs IT2.

`compute_surface` evaluates the T1 and the IT2 evaluator of the same file on one grid (the other inputs
fixed); `surface_figure` draws three panels side by side: T1, IT2 (one colour scale, one colorbar) and
IT2 - T1 (a diverging colormap centred at 0). With one plotted input the panels are line plots, the IT2
one with its [y_l, y_r] band.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from fuzzyrules.compile import compile as compile_evaluator
from fuzzyrules.errors import CompileError, EvaluationError, error
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.system import Signal, System
from fuzzyrules.model.variables import Variable
from fuzzyrules.plot.membership import DPI, axis_label, find_entity, plot_range
from fuzzyrules.suggest import did_you_mean

SURFACE_SIZE = (15.0, 4.5)
"""Inches; at `DPI` a surface figure is 1800 x 540 pixels."""
RESOLUTION = 81
"""Default grid points per plotted axis."""


@dataclass(frozen=True)
class Surface:
    """One output on a grid, T1 and IT2.

    For two plotted inputs the arrays are (len(grid[1]), len(grid[0])): rows follow the second input
    (the y axis), columns the first (the x axis). NaN marks points where no rule fires and the file has
    no `when no rule fires` default.
    """

    entity: str
    entity_kind: str  # "controller" or "system"
    output: str
    unit: str | None
    axes: tuple[Variable, ...]  # the plotted inputs, 1 or 2
    grid: tuple[np.ndarray, ...]  # their sample points
    fixed: dict[str, float]  # the other inputs
    t1: np.ndarray | None  # None when not computed (see `kinds`)
    it2: np.ndarray | None
    it2_lo: np.ndarray | None  # [y_l, y_r] (controllers only)
    it2_hi: np.ndarray | None
    fou_scale: float
    reducer: str | None
    interval: bool  # whether the IT2 evaluator has any footprint (else IT2 == T1 exactly)
    notes: tuple[str, ...] = field(default=())
    kinds: tuple[str, ...] = ("t1", "it2")
    """The evaluations computed: ("t1",), ("it2",) or both."""

    @property
    def diff(self) -> np.ndarray | None:
        """IT2 - T1 (None unless both were computed)."""
        return self.it2 - self.t1 if self.t1 is not None and self.it2 is not None else None


# ---------------------------------------------------------------- evaluation


def _inputs_of(entity: Controller | System) -> tuple[Variable, ...]:
    return tuple(entity.inputs)


def input_ranges(document: Document, entity: Controller | System) -> dict[str, tuple[float, float]]:
    """The drawn range of each input: its universe, or for an unbounded one the extent of its terms (for a
    system input, of the terms of the controller inputs it feeds)."""
    out = {}
    for v in _inputs_of(entity):
        fallback = None
        if entity.kind == "system":
            for instance in entity.instances():
                definition = document.find(instance.controller.name)
                for w in instance.wires:
                    feeds = isinstance(w.source, Signal) and w.source.instance is None and w.source.port == v.name
                    if feeds and definition is not None:
                        port = definition.variable(w.port.name) if definition.kind == "controller" else None
                        if port is not None:
                            fallback = fallback or plot_range(port)
        out[v.name] = plot_range(v, fallback or (-1.0, 1.0))
    return out


def _output_unit(document: Document, entity: Controller | System, output: str) -> str | None:
    if entity.kind == "controller":
        return entity.variable(output).unit
    source = next(o.source for o in entity.outputs if o.name.name == output)
    instance = next((i for i in entity.instances() if i.name.name == source.instance), None)
    definition = document.find(instance.controller.name) if instance is not None else None
    if definition is None or definition.kind != "controller":
        return None
    variable = definition.variable(source.port)
    return variable.unit if variable is not None else None


def _masked(call: Callable[[dict[str, np.ndarray]], tuple[np.ndarray, ...]], points: dict[str, np.ndarray],
            n: int) -> tuple[np.ndarray, ...]:
    """`call(points)` on flat arrays of n points; NaN where no rule fires (an EvaluationError), by bisection.

    A grid where nothing fires anywhere re-raises the evaluator's first error.
    """
    errors: list[EvaluationError] = []

    def run(pts: dict[str, np.ndarray], m: int) -> tuple[np.ndarray, ...] | None:
        try:
            return tuple(np.asarray(a, dtype=float).reshape(m) for a in call(pts))
        except EvaluationError as e:
            errors.append(e)
            if m == 1:
                return None
        half = m // 2
        parts = (run({k: v[:half] for k, v in pts.items()}, half),
                 run({k: v[half:] for k, v in pts.items()}, m - half))
        if parts[0] is None and parts[1] is None:
            return None
        width = len(parts[0] if parts[0] is not None else parts[1])
        parts = [p if p is not None else (np.full(size, np.nan),) * width
                 for p, size in zip(parts, (half, m - half))]
        return tuple(np.concatenate([parts[0][i], parts[1][i]]) for i in range(width))

    out = run(points, n)
    if out is None:
        raise errors[0]
    return out


def _check_options(entity, output: str, inputs: Sequence[str] | None, fix: Mapping[str, float] | None,
                   resolution: int, ranges: dict[str, tuple[float, float]],
                   ) -> tuple[tuple[Variable, ...], dict[str, float]]:
    what = entity.kind
    if output not in entity.output_names:
        raise CompileError([error(f"{what} '{entity.name}' has no output '{output}' (outputs: "
                                  f"{', '.join(entity.output_names) or 'none'})", None,
                                  did_you_mean(output, entity.output_names))])
    variables = {v.name: v for v in _inputs_of(entity)}
    names = tuple(variables)
    if not names:
        raise CompileError([error(f"{what} '{entity.name}' has no inputs to plot over")])
    if inputs is None:
        chosen = names[:2]
    else:
        chosen = tuple(inputs)
        if not 1 <= len(chosen) <= 2:
            raise CompileError([error(f"plot over one or two inputs, got {len(chosen)}: {', '.join(chosen)}")])
        if len(set(chosen)) != len(chosen):
            raise CompileError([error(f"the plotted inputs must differ, got {', '.join(chosen)}")])
        for name in chosen:
            if name not in variables:
                raise CompileError([error(
                    f"{what} '{entity.name}' has no input '{name}' (inputs: {', '.join(names)})", None,
                    did_you_mean(name, names))])
    if not isinstance(resolution, (int, np.integer)) or resolution < 2:
        raise CompileError([error(f"the resolution must be an integer >= 2, got {resolution}")])
    fixed = {}
    for name, value in (fix or {}).items():
        if name not in variables:
            raise CompileError([error(
                f"{what} '{entity.name}' has no input '{name}' to fix (inputs: {', '.join(names)})", None,
                did_you_mean(name, names))])
        if name in chosen:
            raise CompileError([error(f"input '{name}' is plotted along an axis: it cannot also be fixed")])
        v = variables[name]
        value = float(value)
        if not np.isfinite(value) or not v.lo <= value <= v.hi:
            raise CompileError([error(
                f"fixed value {name}={value:g} lies outside its universe [{v.lo:g}, {v.hi:g}]")])
        fixed[name] = value
    for name in names:
        if name not in chosen and name not in fixed:
            v = variables[name]
            fixed[name] = 0.5 * (ranges[name][0] + ranges[name][1])
    return tuple(variables[n] for n in chosen), fixed


def compute_surface(document: Document, name: str | None, output: str, *, inputs: Sequence[str] | None = None,
                    fix: Mapping[str, float] | None = None, fou_scale: float = 1.0, resolution: int = RESOLUTION,
                    reducer: str | None = None, kinds: Sequence[str] | None = None) -> Surface:
    """Evaluate `output` of controller or system `name` as T1 and / or IT2 on a grid.

    Args:
        document: a checked document.
        name: the controller or system (None: the file's only one, or the only one with `output`).
        output: the output to plot.
        inputs: the one or two inputs along the axes (default: the first two).
        fix: values of the other inputs (default: the middle of their universe).
        fou_scale, reducer: passed to `fuzzyrules.compile` for the IT2 evaluator.
        resolution: grid points per plotted axis.
        kinds: ("t1",), ("it2",) or both; None: both where the IT2 evaluator compiles, else T1 only (a
            controller with linear consequents or an activation method is T1 only).

    Raises:
        CompileError: unknown names, bad options, IT2 asked of a T1-only controller; EvaluationError when
        no rule fires anywhere on the grid.
    """
    entity = find_entity(document, name, has=output)
    ranges = input_ranges(document, entity)
    axes, fixed = _check_options(entity, output, inputs, fix, resolution, ranges)
    evaluators, notes = _evaluators(document, entity.name, kinds, fou_scale, reducer)
    grid = tuple(np.linspace(*ranges[v.name], int(resolution)) for v in axes)
    mesh = np.meshgrid(*grid) if len(axes) == 2 else [grid[0]]
    shape = mesh[0].shape
    n = int(np.prod(shape))
    points = {v.name: m.reshape(n) for v, m in zip(axes, mesh)}
    points.update({k: np.full(n, v) for k, v in fixed.items()})

    y1 = y2 = lo = hi = None
    if "t1" in evaluators:
        t1 = evaluators["t1"]
        (y1,) = _masked(lambda p: (t1.evaluate(p)[output],), points, n)
    it2 = evaluators.get("it2")
    if it2 is not None and hasattr(it2, "evaluate_interval"):
        def interval(p):
            out, (a, b) = it2.evaluate(p)[output], it2.evaluate_interval(p)[output]
            return out, a, b
        y2, lo, hi = _masked(interval, points, n)
        lo, hi = lo.reshape(shape), hi.reshape(shape)
    elif it2 is not None:
        (y2,) = _masked(lambda p: (it2.evaluate(p)[output],), points, n)
    if any(y is not None and np.isnan(y).any() for y in (y1, y2)):
        notes.append("grey: no rule fires")
    has_interval = it2 is not None and _has_interval(it2)
    if it2 is not None and not has_interval:
        notes.append("no footprint: IT2 = T1" if fou_scale > 0 else "fou_scale 0: IT2 = T1")
    reshaped = [y.reshape(shape) if y is not None else None for y in (y1, y2)]
    return Surface(entity.name, entity.kind, output, _output_unit(document, entity, output), axes, grid, fixed,
                   *reshaped, lo, hi, float(fou_scale),
                   (getattr(it2, "reducer", None) if reducer is None else reducer) if it2 is not None else None,
                   has_interval, tuple(notes), tuple(evaluators))


def _evaluators(document: Document, name: str, kinds: Sequence[str] | None, fou_scale: float,
                reducer: str | None) -> tuple[dict[str, object], list[str]]:
    """The evaluators of `kinds` by kind, and notes for the title (why IT2 is absent by default)."""
    if kinds is not None and (not kinds or set(kinds) - {"t1", "it2"}):
        raise CompileError([error(f"surface kinds are t1 and / or it2, got {', '.join(kinds) or 'none'}")])
    notes: list[str] = []
    if kinds is None:
        kinds = ("t1", "it2") if _it2_applies(document, name) else ("t1",)
        if kinds == ("t1",):
            notes.append("T1 only: IT2 does not apply to this controller")
    out = {kind: compile_evaluator(document, name, kind, fou_scale=fou_scale,
                                   **({"reducer": reducer} if kind == "it2" else {}))
           for kind in ("t1", "it2") if kind in kinds}
    return out, notes


def _it2_applies(document: Document, name: str) -> bool:
    """Whether IT2 evaluates the controller (or every controller of the system) `name`: not when it uses
    what only the T1 general path does (linear / formula consequents, activation methods, ...)."""
    from fuzzyrules.checks.features import general_features

    entity = document.find(name)
    definitions = [entity] if entity.kind == "controller" else [
        document.find(i.controller.name) for i in entity.instances()]
    return not any(d is not None and d.kind == "controller" and general_features(d) for d in definitions)


def _has_interval(ev) -> bool:
    if hasattr(ev, "interval"):
        return bool(ev.interval)
    return any(bool(e.interval) for e in getattr(ev, "evaluators", {}).values())


# ---------------------------------------------------------------- drawing


def _range(*arrays: np.ndarray | None) -> tuple[float, float]:
    values = [a[np.isfinite(a)] for a in arrays if a is not None]
    values = [v for v in values if v.size]
    if not values:
        return -1.0, 1.0
    lo, hi = float(min(v.min() for v in values)), float(max(v.max() for v in values))
    if hi - lo <= 1e-12 * max(1.0, abs(lo), abs(hi)):
        pad = max(1.0, abs(lo)) * 0.05
        return lo - pad, hi + pad
    return lo, hi


def _shading(z: np.ndarray) -> str:
    """Gouraud (smooth) colour maps, or cells where some points are blank (Gouraud cannot mask)."""
    return "gouraud" if np.isfinite(z).all() else "nearest"


def _contours(ax, x, y, z, norm: Normalize) -> None:
    finite = z[np.isfinite(z)]
    if finite.size == 0:
        return
    levels = MaxNLocator(10).tick_values(norm.vmin, norm.vmax)
    levels = levels[(levels > finite.min()) & (levels < finite.max())]
    if levels.size:
        ax.contour(x, y, np.ma.masked_invalid(z), levels=levels, colors="k", linewidths=0.5, alpha=0.45)


def _title(s: Surface) -> str:
    over = " × ".join(v.name for v in s.axes)
    unit = f" [{s.unit}]" if s.unit else ""
    fixed = ", ".join(f"{k} = {v:g}" for k, v in s.fixed.items())
    parts = [f"{s.entity_kind} {s.entity}: output {s.output}{unit} over {over}"]
    parts += [f"fou_scale = {s.fou_scale:g}"] if s.it2 is not None else []  # T1 only: no footprint in play
    if s.reducer and s.interval:
        parts.append(f"reducer {s.reducer}")
    if fixed:
        parts.append(f"fixed {fixed}")
    parts += list(s.notes)
    return parts[0] + ("   (" + "; ".join(parts[1:]) + ")" if parts[1:] else "")


def _panels(s: Surface) -> list[tuple[str, str, np.ndarray]]:
    """(kind, title, values) of each panel: T1, IT2 and IT2 - T1, those computed."""
    panels = []
    if s.t1 is not None:
        panels.append(("t1", f"T1 {s.output}", s.t1))
    if s.it2 is not None:
        panels.append(("it2", f"IT2 {s.output} (fou_scale = {s.fou_scale:g})", s.it2))
    if s.diff is not None:
        panels.append(("diff", f"IT2 − T1 ({s.output})", s.diff))
    return panels


def surface_figure_from(s: Surface) -> Figure:
    """Draw a computed `Surface` (see `surface_figure`)."""
    panels = _panels(s)
    width = SURFACE_SIZE[0] * len(panels) / 3 + (0.6 if len(panels) == 1 else 0.0)
    fig = Figure(figsize=(width, SURFACE_SIZE[1]), dpi=DPI, layout="constrained")
    axs = list(np.atleast_1d(fig.subplots(1, len(panels))))
    unit = f" [{s.unit}]" if s.unit else ""
    values = [(ax, z) for ax, (kind, _, z) in zip(axs, panels) if kind != "diff"]
    if len(s.axes) == 2:
        x, y = s.grid
        norm = Normalize(*_range(*(z for _, z in values)))
        cmap = colormaps["viridis"].with_extremes(bad="0.85")
        for ax, z in values:
            mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), shading=_shading(z), cmap=cmap, norm=norm,
                                 rasterized=True)
            _contours(ax, x, y, z, norm)
        fig.colorbar(mesh, ax=[ax for ax, _ in values], label=f"{s.output}{unit}", fraction=0.05, pad=0.02)
        d = s.diff
        if d is not None:
            m = float(np.nanmax(np.abs(d))) if np.isfinite(d).any() else 0.0
            m = m if m > 0 else 1.0
            dmesh = axs[-1].pcolormesh(x, y, np.ma.masked_invalid(d), shading=_shading(d),
                                       cmap=colormaps["RdBu_r"].with_extremes(bad="0.85"), norm=Normalize(-m, m),
                                       rasterized=True)
            fig.colorbar(dmesh, ax=axs[-1], label=f"IT2 − T1{unit}", fraction=0.05, pad=0.02)
        for ax, (_, title, _) in zip(axs, panels):
            ax.set_xlabel(axis_label(s.axes[0]))
            ax.set_ylabel(axis_label(s.axes[1]))
            ax.set_title(title, fontsize=11)
    else:
        (x,) = s.grid
        by_kind = dict(zip((k for k, _, _ in panels), axs))
        if "t1" in by_kind:
            by_kind["t1"].plot(x, s.t1, color="C0", linewidth=1.8, label="T1")
        if "it2" in by_kind:
            ax = by_kind["it2"]
            if s.it2_lo is not None:
                ax.fill_between(x, s.it2_lo, s.it2_hi, color="C1", alpha=0.3, linewidth=0, label="[y_l, y_r]")
            ax.plot(x, s.it2, color="C1", linewidth=1.8, label="IT2 (y_l + y_r) / 2")
            if s.t1 is not None:
                ax.plot(x, s.t1, color="C0", linewidth=0.9, linestyle="--", label="T1")
            ax.legend(fontsize=9, loc="best")
        lo, hi = _range(s.t1, s.it2, s.it2_lo, s.it2_hi)
        pad = 0.05 * (hi - lo)
        for ax, _ in values:
            ax.set_ylim(lo - pad, hi + pad)
            ax.set_ylabel(f"{s.output}{unit}")
        if "diff" in by_kind:
            ax = by_kind["diff"]
            ax.axhline(0.0, color="0.5", linewidth=0.8)
            ax.plot(x, s.diff, color="C3", linewidth=1.8, label="IT2 − T1")
            ax.set_ylabel(f"IT2 − T1{unit}")
        for ax, (_, title, _) in zip(axs, panels):
            ax.set_xlabel(axis_label(s.axes[0]))
            ax.set_xlim(x[0], x[-1])
            ax.set_title(title, fontsize=11)
            ax.grid(True, color="0.88", linewidth=0.6)
    title = _title(s) if len(panels) > 1 else _title(s).replace("   (", "\n(", 1)  # one panel: narrow
    fig.suptitle(title, fontsize=12 if len(panels) > 1 else 10)
    return fig


def surface_figure(document: Document, name: str | None, output: str, *, inputs: Sequence[str] | None = None,
                   fix: Mapping[str, float] | None = None, fou_scale: float = 1.0, resolution: int = RESOLUTION,
                   reducer: str | None = None, kinds: Sequence[str] | None = None) -> Figure:
    """The control surface of `output`: T1 | IT2 (shared colour scale) | IT2 - T1, side by side (only the
    panels of `kinds`, and the difference when both are computed).

    Two plotted inputs give colour maps on a `resolution` x `resolution` grid with contour lines; one gives
    line plots (IT2 with its [y_l, y_r] band). Arguments as `compute_surface`.
    """
    s = compute_surface(document, name, output, inputs=inputs, fix=fix, fou_scale=fou_scale,
                        resolution=resolution, reducer=reducer, kinds=kinds)
    return surface_figure_from(s)

"""Membership-function figures (the paper's Figs. 11-12): nominal T1 MFs and IT2 footprints of one variable.

Figures are built with `matplotlib.figure.Figure` directly (no pyplot, no backend selection): the library
draws and returns them, the caller saves them.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from fuzzyrules.model.footprint import consequent_interval, footprint_problem, interval_pair, nominal
from fuzzyrules.errors import CompileError, error
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.system import System
from fuzzyrules.model.variables import Variable
from fuzzyrules.plot.terms import curve, drawing, expression, formulas_are_memberships, landmarks
from fuzzyrules.suggest import did_you_mean

MF_SIZE = (8.0, 4.5)
"""Inches; at `DPI` a membership figure is 960 x 540 pixels."""
DPI = 120
SAMPLES = 1201
"""Points per universe (the shapes' breakpoints inside the universe are added, so corners stay sharp)."""
FOU_ALPHA = 0.3
ROW = 0.3
"""Inches per line of a table of linear / formula consequents."""
TOP = 1.13
"""Upper y limit: room above membership 1 for the term labels."""


def colors(n: int) -> list:
    """`n` distinct colours: tab10, then tab20 for larger term sets."""
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return [cmap(i % cmap.N) for i in range(n)]


def axis_label(variable: Variable) -> str:
    """`name [unit]`, or the bare name for a unitless variable."""
    return f"{variable.name} [{variable.unit}]" if variable.unit else variable.name


# ---------------------------------------------------------------- resolving names


def find_entity(document: Document, name: str | None, *, want: str | None = None,
                has: str | None = None) -> Controller | System:
    """The controller or system called `name`; when `name` is None, the one the file implies.

    `want` ("controller") restricts the kinds accepted; `has` (a variable or output name) is used to pick
    the single candidate defining it when the file has several.

    Raises:
        CompileError: unknown name (with "did you mean"), wrong kind, or no single candidate.
    """
    visible = document.visible_names()
    if name is not None:
        found = document.find(name)
        if found is None:
            raise CompileError([error(f"no controller or system '{name}' in {document.path} (known: "
                                      f"{', '.join(visible) or 'none'})", None, did_you_mean(name, visible))])
        if want == "controller" and found.kind != "controller":
            names = _controllers_of(document, found)
            raise CompileError([error(
                f"'{name}' is a system: only controllers have membership functions", found.span,
                f"name one of its controllers with --controller ({', '.join(names)})" if names else None)])
        return found
    pool = list(document.controllers) if want == "controller" else list(document.entities)
    if len(pool) == 1:
        return pool[0]
    single = document.systems[0] if len(document.systems) == 1 else None
    if want != "controller" and single is not None and (has is None or has in _names(single)):
        return single  # like `fuzzyrules.compile`: a file's single system is its default
    if has is not None:
        defining = [e for e in pool if has in _names(e)]
        if len(defining) == 1:
            return defining[0]
        if len(defining) > 1:
            raise CompileError([error(f"'{has}' is defined by several of {', '.join(e.name for e in defining)} "
                                      f"in {document.path}: name one")])
    what = "controllers" if want == "controller" else "controllers or systems"
    raise CompileError([error(f"{document.path} defines several {what}: name one (known: "
                              f"{', '.join(e.name for e in pool) or 'none'})")])


def _names(entity: Controller | System) -> tuple[str, ...]:
    if entity.kind == "system":
        return entity.output_names
    return (*entity.input_names, *entity.output_names)


def _controllers_of(document: Document, system: System) -> list[str]:
    return list(dict.fromkeys(i.controller.name for i in system.instances()))


def find_variable(controller: Controller, name: str) -> Variable:
    """The input or output `name` of `controller` (CompileError with "did you mean" otherwise)."""
    variable = controller.variable(name)
    if variable is None:
        known = (*controller.input_names, *controller.output_names)
        raise CompileError([error(
            f"controller '{controller.name}' has no variable '{name}' (inputs: "
            f"{', '.join(controller.input_names)}; outputs: {', '.join(controller.output_names)})", None,
            did_you_mean(name, known))])
    return variable


# ---------------------------------------------------------------- drawing


def _landmarks(shape) -> list[float]:
    """x values that show a shape: its breakpoints, a gaussian's mean +- 3 sigma, a sigmoid's knee."""
    kind = shape.kind
    if kind in ("discrete", "formula", "linear"):
        return landmarks(shape)
    p = {k: v for k, v in shape.params().items() if k != "height"}
    if kind == "gaussian":
        return [p["mean"] - 3 * p["sigma"], p["mean"], p["mean"] + 3 * p["sigma"]]
    if kind == "gaussian2":
        return [p["mean1"] - 3 * p["sigma1"], p["mean1"], p["mean2"], p["mean2"] + 3 * p["sigma2"]]
    if kind == "bell":
        return [p["center"] - 3 * p["width"], p["center"], p["center"] + 3 * p["width"]]
    if kind == "sigmoid":
        reach = 6.0 / abs(p["slope"]) if p["slope"] else 1.0
        return [p["inflection"] - reach, p["inflection"], p["inflection"] + reach]
    return list(p.values())


def plot_range(variable: Variable, fallback: tuple[float, float] | None = None) -> tuple[float, float]:
    """The x range to draw: the universe, or where it is unbounded (or of zero width) the terms' extent.

    `fallback` (a range) stands in for a variable without terms (a system input with an unbounded universe).
    """
    lo, hi = variable.lo, variable.hi
    if np.isfinite(lo) and np.isfinite(hi) and hi > lo:
        return lo, hi
    points = [x for t in variable.terms for x in _landmarks(t.shape) if np.isfinite(x)]
    points += [x for x in (lo, hi) if np.isfinite(x)]
    if not points or max(points) == min(points):
        if fallback is not None and not points:
            return fallback
        centre = points[0] if points else 0.0
        half = max(1.0, abs(centre) * 0.1)
        a, b = centre - half, centre + half
    else:
        margin = 0.1 * (max(points) - min(points))
        a, b = min(points) - margin, max(points) + margin
    a = lo if np.isfinite(lo) and lo < b else a
    b = hi if np.isfinite(hi) and hi > a else b
    return float(a), float(b)


def _grid(variable: Variable) -> np.ndarray:
    """The universe sampled densely, with every shape parameter inside it added (sharp corners, exact peaks)."""
    lo, hi = plot_range(variable)
    extra = []
    for t in variable.terms:
        explicit = (t.fou.lower, t.fou.upper) if t.fou is not None and t.fou.kind == "explicit" else ()
        for shape in (t.shape, *explicit):
            extra += landmarks(shape)
    extra = [v for v in extra if lo <= v <= hi]
    return np.unique(np.concatenate([np.linspace(lo, hi, SAMPLES), np.asarray(extra, dtype=float)]))


def _peak_x(x: np.ndarray, mu: np.ndarray) -> float:
    """The middle of the highest plateau of a sampled MF (its peak, or the visible part of a flat core)."""
    top = np.flatnonzero(mu >= mu.max() - 1e-9 * max(1.0, mu.max()))
    return 0.5 * (x[top[0]] + x[top[-1]])


def _label(ax, x: float, y: float, text: str, color, lo: float, hi: float) -> None:
    edge = 0.035 * (hi - lo)
    ha = "left" if x - lo < edge else "right" if hi - x < edge else "center"
    shift = {"left": 3, "right": -3, "center": 0}[ha]  # points: keep edge labels off the spines
    ax.annotate(text, (x, y), xytext=(shift, 0), textcoords="offset points", color=color, ha=ha, va="bottom",
                fontsize=10, fontweight="bold", gid=f"label:{text}", annotation_clip=False)


def draw_variable(ax, variable: Variable, fou_scale: float = 1.0, formulas_mf: bool = True) -> dict[str, int]:
    """Draw every term of `variable` on `ax`; returns counts: "fou" (shaded regions), of which
    "footprints" (FOUs of MFs) and "intervals" (interval consequents), "crisp" (stems) and "expressions"
    (linear and formula consequents: not functions of x, so not drawn here; see `expression_table`).
    `formulas_mf`: a formula term is a membership function of x (`terms.formulas_are_memberships`).

    Artists carry gids: `nominal:TERM`, `fou:TERM` (the shaded footprint or interval band), `lower:TERM`,
    `upper:TERM`, `stem:TERM`, `label:TERM`.
    """
    lo, hi = plot_range(variable)
    x = _grid(variable)
    counts = {"fou": 0, "footprints": 0, "intervals": 0, "crisp": 0, "expressions": 0}
    for term, color in zip(variable.terms, colors(len(variable.terms))):
        it2 = term.fou is not None and fou_scale > 0
        how = drawing(term, formulas_mf)
        if how == "expression":
            counts["expressions"] += 1
            continue
        if how == "stem":
            c = term.shape.value
            counts["crisp"] += 1
            if it2:
                a, b = consequent_interval(term, fou_scale)
                ax.fill_between([a, b], 0.0, 1.0, color=color, alpha=FOU_ALPHA, linewidth=0, gid=f"fou:{term.name}")
                counts["fou"] += 1
                counts["intervals"] += 1
            ax.plot([c, c], [0.0, 1.0], color=color, linewidth=1.8, gid=f"stem:{term.name}")
            ax.plot([c], [1.0], marker="o", markersize=5, color=color, gid=f"nominal:{term.name}")
            _label(ax, c, 1.025, term.name, color, lo, hi)
            continue
        mu = curve(term, x)
        top = mu
        if it2:
            why = footprint_problem(term, fou_scale)
            if why:
                raise CompileError([error(f"fou_scale {fou_scale:g} breaks the footprint of term '{term.name}' of "
                                          f"'{variable.name}': {why}", term.span, "use a smaller fou_scale")])
            pair = interval_pair(term, fou_scale)
            lower, upper = np.broadcast_to(pair.lower(x), x.shape), np.broadcast_to(pair.upper(x), x.shape)
            ax.fill_between(x, lower, upper, color=color, alpha=FOU_ALPHA, linewidth=0, gid=f"fou:{term.name}")
            ax.plot(x, lower, color=color, linewidth=0.8, alpha=0.9, gid=f"lower:{term.name}")
            ax.plot(x, upper, color=color, linewidth=0.8, alpha=0.9, gid=f"upper:{term.name}")
            counts["fou"] += 1
            counts["footprints"] += 1
            top = np.maximum(mu, upper)
        ax.plot(x, mu, color=color, linewidth=1.8, gid=f"nominal:{term.name}")
        _label(ax, _peak_x(x, np.nan_to_num(mu)), float(np.nanmax(top, initial=0.0)) + 0.025, term.name, color,
               lo, hi)
    ax.set_xlim(lo, hi)
    ax.set_ylim(0.0, TOP)
    ax.set_yticks(np.linspace(0.0, 1.0, 6))
    ax.set_xlabel(axis_label(variable))
    ax.set_ylabel("membership")
    ax.grid(True, color="0.88", linewidth=0.6)
    ax.set_axisbelow(True)
    return counts


def _legend(ax, counts: dict[str, int], has_curves: bool) -> None:
    grey = "0.35"
    handles = []
    if has_curves:
        handles.append(Line2D([], [], color=grey, linewidth=1.8, label="nominal MF (T1)"))
    if counts["footprints"]:
        handles.append(Patch(facecolor=grey, alpha=FOU_ALPHA, label="FOU (IT2)"))
        handles.append(Line2D([], [], color=grey, linewidth=0.8, label="lower / upper MF"))
    if counts["crisp"]:
        handles.append(Line2D([], [], color=grey, linewidth=1.8, marker="o", markersize=5, label="crisp value (T1)"))
    if counts["intervals"]:
        handles.append(Patch(facecolor=grey, alpha=FOU_ALPHA, label="interval (IT2)"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False,
              fontsize=9)


def membership_figure(document: Document, controller: str | None, variable: str, *,
                      fou_scale: float = 1.0) -> Figure:
    """The membership functions of `variable` (an input or output) of `controller`.

    One colour per term; the nominal T1 MF solid; for IT2 terms the FOU shaded between the lower and upper
    MF with thin outlines; crisp output terms as stems at their value, their interval (IT2) as a band; the
    term names at their peaks. `controller` None picks the file's only controller, or the only one that
    defines `variable`.

    Raises:
        CompileError: unknown controller or variable, a system named, a footprint `fou_scale` breaks.
    """
    if not np.isfinite(fou_scale) or fou_scale < 0:
        raise CompileError([error(f"fou_scale must be a finite number >= 0, got {fou_scale}")])
    entity = find_entity(document, controller, want="controller", has=variable)
    var = find_variable(entity, variable)
    formulas_mf = formulas_are_memberships(entity, var)
    kinds = [drawing(t, formulas_mf) for t in var.terms]
    listed = [t for t, how in zip(var.terms, kinds) if how == "expression"]
    drawn = len(listed) < len(var.terms)
    # a table of expressions needs about ROW inches a line: the figure grows with it (MF_SIZE without one)
    table_height = 0.45 + ROW * (len(listed) + 1) if listed else 0.0
    height = max(MF_SIZE[1], (3.4 if drawn else 0.6) + table_height) if listed else MF_SIZE[1]
    fig = Figure(figsize=(MF_SIZE[0], height), dpi=DPI, layout="constrained")
    if drawn and listed:
        ax, table_ax = fig.subplots(2, 1, height_ratios=(height - table_height, table_height))
    elif listed:
        ax, table_ax = None, fig.add_subplot()
    else:
        ax, table_ax = fig.add_subplot(), None
    counts = {"fou": 0}
    if ax is not None:
        counts = draw_variable(ax, var, fou_scale, formulas_mf)
        _legend(ax, counts, "curve" in kinds)
    if table_ax is not None:
        expression_table(table_ax, var, listed)
    if counts["fou"]:
        detail = f"IT2, fou_scale = {fou_scale:g}"
    elif fou_scale == 0 and any(t.fou is not None for t in var.terms):
        detail = "fou_scale = 0: IT2 = T1"
    else:
        detail = "T1 only: no footprint of uncertainty"
    (ax or table_ax).set_title(f"{entity.name}: {var.role} {var.name} ({detail})", fontsize=11)
    return fig


def expression_table(ax, variable: Variable, terms) -> None:
    """The `linear` and `formula` consequents of `variable` as a table: term, value (a function of the
    inputs, not of the output's x). The table carries the gid `expressions`."""
    ax.set_axis_off()
    unit = f" [{variable.unit}]" if variable.unit else ""
    rows = [[t.name, f"{t.shape.kind}", f"{variable.name} = {expression(t)}{unit}"] for t in terms]
    table = ax.table(cellText=rows, colLabels=["term", "kind", "consequent value (Takagi-Sugeno)"],
                     cellLoc="left", colLoc="left", bbox=(0.0, 0.0, 1.0, 1.0), colWidths=[0.15, 0.13, 0.72])
    table.auto_set_font_size(False)
    table.set_fontsize(10)
    table.set_gid("expressions")
    for (row, _), cell in table.get_celld().items():
        cell.set_edgecolor("0.75")
        cell.PAD = 0.02  # of the cell's width: the default 0.1 indents the wide column by an inch
        if row == 0:
            cell.set_text_props(fontweight="bold")
            cell.set_facecolor("0.93")

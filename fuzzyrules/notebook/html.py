"""HTML views of the library's objects for Jupyter (registered by `fuzzyrules.notebook`): small tables,
figures as embedded PNG.

Every text that comes from a file or a user is escaped. A figure that cannot be drawn is replaced by a
line saying why (the view itself never fails because of a figure).
"""

from __future__ import annotations

import base64
from html import escape

import numpy as np

MAX_RULES = 100
"""Rules listed in a controller's view (the rest are counted)."""
MAX_VALUES = 10
"""Values shown per output of a batch evaluation (with the batch's shape)."""
SIM_METRICS = ("outcome", "time_to_capture", "time_to_finish", "path_total", "min_clearance", "tracking_rmse",
               "final_distance", "mode_switches")
"""The metrics of a simulation shown per robot (all of them are in `SimResult.metrics`)."""


def _num(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, float, np.number)):
        return f"{float(v):.6g}"
    return str(v)


def table(headers: list[str], rows: list[list], caption: str | None = None) -> str:
    """An HTML table; cells are escaped text (numbers to 6 significant digits)."""
    head = "".join(f"<th>{escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{escape(_num(c))}</td>" for c in r) + "</tr>" for r in rows)
    cap = f"<caption style='text-align:left'><b>{escape(caption)}</b></caption>" if caption else ""
    return f"<table class='fuzzyrules'>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _figure(draw, obj, alt: str) -> str:
    try:
        data = draw(obj)
    except Exception as e:  # a figure is a bonus: the tables still show, and the reason is stated
        return f"<p><i>no figure: {escape(type(e).__name__)}: {escape(str(e).splitlines()[0] if str(e) else '')}</i></p>"
    return f"<img alt='{escape(alt)}' src='data:image/png;base64,{base64.b64encode(data).decode('ascii')}'/>"


def _universe(v) -> str:
    return f"[{v.lo:g}, {v.hi:g}]" + (f" {v.unit}" if v.unit else "")


# ---------------------------------------------------------------- model


def document_html(document) -> str:
    """A file: its errors (if any), then one line per controller and system."""
    from fuzzyrules.checks import errors as errors_of
    from fuzzyrules.model.controller import Controller

    errors = errors_of(document)
    parts = [f"<p><b>{escape(document.path)}</b>: {len(document.controllers)} controller(s), "
             f"{len(document.systems)} system(s), {len(errors)} error(s)</p>"]
    if errors:
        parts.append(table(["where", "error", "hint"],
                           [[str(d.span) if d.span else "", d.message, d.hint or ""] for d in errors], "errors"))
    rows = []
    for e in document.entities:
        if isinstance(e, Controller):
            rows.append(["controller", e.name, ", ".join(e.input_names), ", ".join(e.output_names), len(e.rules())])
        else:
            rows.append(["system", e.name, ", ".join(e.input_names), ", ".join(e.output_names),
                         f"{len(e.instances())} instance(s)"])
    parts.append(table(["kind", "name", "inputs", "outputs", "rules"], rows))
    if document.used:
        parts.append(f"<p>uses: {escape(', '.join(d.path for d in document.used))}</p>")
    return "".join(parts)


def controller_html(controller, *, figure: bool = True) -> str:
    """A controller: operators, variables with their terms, its rules, and its membership functions."""
    from fuzzyrules.model.render import render_rule, render_term
    from fuzzyrules.notebook.figures import memberships

    s = controller.settings
    parts = [f"<p><b>controller {escape(controller.name)}</b>: and {s.t_norm}, or {s.s_norm}, "
             f"defuzzify {s.defuzzifier}, reduce {s.reducer}</p>"]
    rows = [[v.role, v.name, _universe(v), "; ".join(render_term(t) for t in v.terms)]
            for v in (*controller.inputs, *controller.outputs)]
    parts.append(table(["role", "variable", "universe", "terms"], rows, "variables"))
    rules = controller.rules()
    shown = [[i + 1, render_rule(r)] for i, r in enumerate(rules[:MAX_RULES])]
    more = f" (the first {MAX_RULES})" if len(rules) > MAX_RULES else ""
    parts.append(table(["#", "rule"], shown, f"{len(rules)} rule(s){more}"))
    if figure:
        parts.append(_figure(memberships, controller, f"membership functions of {controller.name}"))
    return "".join(parts)


def system_html(system) -> str:
    """A system: its inputs, each instance with its wires, its outputs."""
    from fuzzyrules.model.system import Signal

    parts = [f"<p><b>system {escape(system.name)}</b></p>",
             table(["input", "universe"], [[v.name, _universe(v)] for v in system.inputs], "inputs")]
    rows = [[layer.name.name, i.name.name, i.controller.name,
             ", ".join(f"{w.port.name} <- {w.source if isinstance(w.source, Signal) else _num(w.source)}"
                       for w in i.wires)]
            for layer in system.layers for i in layer.instances]
    parts.append(table(["layer", "instance", "controller", "wires"], rows, "instances"))
    parts.append(table(["output", "from"], [[o.name.name, str(o.source)] for o in system.outputs], "outputs"))
    return "".join(parts)


# ---------------------------------------------------------------- results


def _values(a) -> str:
    a = np.asarray(a)
    if a.size == 1:
        return _num(a.reshape(()).item())
    head = ", ".join(_num(v) for v in a.ravel()[:MAX_VALUES])
    return f"shape {a.shape}: {head}{', ...' if a.size > MAX_VALUES else ''}"


def outputs_html(outputs) -> str:
    """The outputs of an evaluation: one row per output (a value, or y_l and y_r for intervals)."""
    if outputs and all(isinstance(v, tuple) and len(v) == 2 for v in outputs.values()):
        return table(["output", "y_l", "y_r"], [[k, _values(lo), _values(hi)] for k, (lo, hi) in outputs.items()])
    return table(["output", "value"], [[k, _values(v)] for k, v in outputs.items()])


def explanation_html(e) -> str:
    """One evaluation traced: the inputs, every term's membership, every rule's firing, each reduction."""
    it2 = e.kind == "it2"
    parts = [f"<p><b>{escape(e.controller)}</b> ({escape(e.kind.upper())})</p>",
             table(["input", "value"], [[k, v] for k, v in e.inputs.items()], "inputs")]
    rows = [[var, term, *((lo, hi) if it2 else (lo,))]
            for var, terms in e.memberships.items() for term, (lo, hi) in terms.items()]
    parts.append(table(["variable", "term", *(("mu lower", "mu upper") if it2 else ("mu",))], rows,
                       "memberships"))
    parts.append(table(["#", "rule", *(("firing lower", "firing upper") if it2 else ("firing",))],
                       [[i + 1, text, *((lo, hi) if it2 else (lo,))] for i, text, lo, hi in e.rules], "rules"))
    outputs = [[name, o.y, o.y_l, o.y_r, o.fired] for name, o in e.outputs.items()]
    parts.append(table(["output", "y", "y_l", "y_r", "fired"], outputs, "outputs"))
    return "".join(parts)


def sim_result_html(result, *, figure: bool = True) -> str:
    """A simulation: one row per robot (scenario, seed, the main metrics), then the paths."""
    from fuzzyrules.notebook.figures import paths

    keys = [k for k in SIM_METRICS if any(k in m for m in result.metrics)]
    rows = [[result.names[i], int(result.seeds[i]), *(m.get(k) for k in keys)] for i, m in enumerate(result.metrics)]
    parts = [f"<p><b>simulation</b> ({escape(result.kind.upper())}): {result.n} robot(s), "
             f"{len(result.t)} tick(s)</p>", table(["scenario", "seed", *keys], rows, "metrics")]
    if figure:
        parts.append(_figure(paths, result, "paths of the robots and targets"))
    return "".join(parts)

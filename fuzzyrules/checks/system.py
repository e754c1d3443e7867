"""Checks of one system: instances, wires, layers, cycles, wired ranges, unused inputs."""

from __future__ import annotations

from fuzzyrules.errors import Span, error, warning
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.system import Instance, Signal, System, Wire
from fuzzyrules.model.wording import Out, duplicates, known, line
from fuzzyrules.suggest import did_you_mean


class _Wiring:
    """One system's names: its inputs, and its instances with their layer and resolved controller."""

    def __init__(self, document: Document, system: System) -> None:
        self.system = system
        self.inputs = {v.name: v for v in system.inputs}
        self.layer: dict[str, int] = {}
        self.instances: dict[str, Instance] = {}
        self.controllers: dict[str, Controller | None] = {}
        for k, layer in enumerate(system.layers):
            for inst in layer.instances:
                name = inst.name.name
                self.instances.setdefault(name, inst)
                self.layer.setdefault(name, k)
                found = document.find(inst.controller.name)
                self.controllers.setdefault(name, found if isinstance(found, Controller) else None)

    def source(self, signal: Signal) -> tuple[tuple[float, float] | None, Out]:
        """The universe a signal carries (None if unknown), and the problems naming it."""
        s = self.system
        if signal.instance is None:
            var = self.inputs.get(signal.port)
            if var is None:
                return None, [error(f"unknown system input '{signal.port}' in system '{s.name}' (known: "
                                    f"{known(self.inputs)})", signal.span,
                                    did_you_mean(signal.port, self.inputs), "unknown-signal")]
            return (var.lo, var.hi), []
        if signal.instance not in self.instances:
            return None, [error(f"unknown instance '{signal.instance}' in system '{s.name}' (known: "
                                f"{known(self.instances)})", signal.span,
                                did_you_mean(signal.instance, self.instances), "unknown-signal")]
        ctrl = self.controllers[signal.instance]
        if ctrl is None:
            return None, []
        var = ctrl.variable(signal.port)
        if var is None or var.role != "output":
            return None, [error(f"controller '{ctrl.name}' of instance '{signal.instance}' has no output "
                                f"'{signal.port}' (known: {known(ctrl.output_names)})", signal.span,
                                did_you_mean(signal.port, ctrl.output_names), "unknown-signal")]
        return (var.lo, var.hi), []


def check_system(document: Document, s: System) -> Out:
    """Every problem of one system: names, instances, wires, cycles, layer order, ranges, unused inputs."""
    where = f" in system '{s.name}'"
    out = duplicates(((v.name, v.span) for v in s.inputs), "system input", where)
    out += duplicates(((o.name.name, o.name.span) for o in s.outputs), "system output", where)
    out += duplicates(((layer.name.name, layer.name.span) for layer in s.layers), "layer", where)
    out += duplicates(((i.name.name, i.name.span) for i in s.instances()), "instance", where)
    for v in s.inputs:
        if v.lo == v.hi:
            out.append(warning(f"universe of '{v.name}' has zero width: [{v.lo:g}, {v.hi:g}]", v.span,
                               "give the universe as [lo, hi] with lo < hi", "universe"))
    wiring = _Wiring(document, s)
    for inst in s.instances():
        out += _instance(document, wiring, inst)
    for o in s.outputs:
        out += wiring.source(o.source)[1]
    out += _cycles(wiring) + _unused_inputs(s)
    return out


def _instance(document: Document, wiring: _Wiring, inst: Instance) -> Out:
    """What an instance names: its controller, the ports it wires, the inputs it leaves open."""
    ref = inst.controller
    found = document.find(ref.name)
    if found is None:
        names = document.visible_names()
        controllers = [n for n in names if isinstance(document.find(n), Controller)]
        return [error(f"unknown controller '{ref.name}' (known: {known(controllers)})", ref.span,
                      did_you_mean(ref.name, names), "unknown-controller")]
    if not isinstance(found, Controller):
        return [error(f"'{ref.name}' is a system: only controllers can be instanced", ref.span,
                      "instance the controllers of that system here instead", "instance-system")]
    out: Out = []
    seen: dict[str, Span | None] = {}
    for w in inst.wires:
        out += _wire(wiring, inst, found, w, seen)
    for port in found.input_names:
        if port not in seen:
            out.append(error(f"input '{port}' of instance '{inst.name.name}' (controller '{found.name}') is "
                             "not connected", inst.name.span, f"add '{port} <- SIGNAL' to the instance",
                             "unconnected"))
    return out


def _wire(wiring: _Wiring, inst: Instance, ctrl: Controller, w: Wire, seen: dict) -> Out:
    """One wire: its port, its source, the layer it reads from and whether the ranges fit."""
    port = w.port.name
    target = ctrl.variable(port)
    if target is None or target.role != "input":
        return [error(f"controller '{ctrl.name}' has no input '{port}' (known: {known(ctrl.input_names)})",
                      w.port.span, did_you_mean(port, ctrl.input_names), "unknown-port")]
    if port in seen:
        return [error(f"input '{port}' of instance '{inst.name.name}' is wired twice", w.port.span,
                      f"first wired at {line(seen[port])}", "duplicate")]
    seen[port] = w.port.span
    goal = f"input '{port}' of controller '{ctrl.name}' in [{target.lo:g}, {target.hi:g}]"
    if not isinstance(w.source, Signal):
        if target.lo <= w.source <= target.hi:
            return []
        return [warning(f"constant {w.source:g} lies outside the universe of {goal}", w.span,
                        "give a value inside the input's universe", "range")]
    span, out = wiring.source(w.source)
    src, me = w.source.instance, inst.name.name
    if src is not None and src in wiring.layer and wiring.layer[src] > wiring.layer[me]:
        mine, theirs = (wiring.system.layers[wiring.layer[n]].name.name for n in (me, src))
        out.append(error(f"instance '{me}' in layer '{mine}' reads '{w.source}' from the later layer "
                         f"'{theirs}'", w.span, f"layers run in order: move '{src}' to an earlier layer",
                         "layer-order"))
    if span is not None and not target.lo <= span[0] <= span[1] <= target.hi:
        out.append(warning(f"signal '{w.source}' in [{span[0]:g}, {span[1]:g}] does not fit {goal}", w.span,
                           "align the universes, or rescale the signal", "range"))
    return out


def _cycles(wiring: _Wiring) -> Out:
    """An error on the wire closing each wiring cycle (instance -> instance that reads it)."""
    feeds: dict[str, list[tuple[str, Wire]]] = {n: [] for n in wiring.instances}
    for name, inst in wiring.instances.items():
        for w in inst.wires:
            if isinstance(w.source, Signal) and w.source.instance in wiring.instances:
                feeds[w.source.instance].append((name, w))
    out: Out = []
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for root in wiring.instances:
        if root in state:
            continue
        # depth-first, with an explicit stack: a system may be wired thousands of layers deep
        path, pending = [root], [iter(feeds[root])]
        state[root] = 1
        while pending:
            step = next(pending[-1], None)
            if step is None:
                state[path.pop()] = 2
                pending.pop()
                continue
            v, w = step
            if state.get(v) == 1:
                cycle = [*path[path.index(v):], v]
                out.append(error(f"wiring cycle in system '{wiring.system.name}': {' -> '.join(cycle)}",
                                 w.span, "an instance cannot depend on its own output; break the cycle",
                                 "cycle"))
            elif v not in state:
                state[v] = 1
                path.append(v)
                pending.append(iter(feeds[v]))
    return out


def _unused_inputs(s: System) -> Out:
    """System inputs no wire and no system output reads."""
    used = {w.source.port for i in s.instances() for w in i.wires
            if isinstance(w.source, Signal) and w.source.instance is None}
    used |= {o.source.port for o in s.outputs if o.source.instance is None}
    return [warning(f"system input '{v.name}' of '{s.name}' is not used by any wire or output", v.span,
                    "wire it to an instance input or remove it", "unused")
            for v in s.inputs if v.name not in used]

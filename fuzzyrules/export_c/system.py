"""A hierarchical system -> a static C function writing every instance output (its *signals*).

Instances run in the engine's stage order (`compile.system._stages`); an instance reads system inputs
(clamped to the system's universes, as `SystemEvaluator` does), earlier signals or constants, and its
controller clamps them to its own universes (unless `outside extrapolate`). A controller that fails (no
rule fired under `error`) stops the evaluation: the remaining signals are NaN and its code is returned.
"""

from __future__ import annotations

from dataclasses import dataclass

from fuzzyrules.compile.system import _stages
from fuzzyrules.errors import CompileError, error
from fuzzyrules.export_c import controller as ctl
from fuzzyrules.export_c import generated
from fuzzyrules.export_c.shapes import Need
from fuzzyrules.model.system import Signal


@dataclass(frozen=True)
class GeneratedSystem:
    name: str
    text: str  # the controllers' functions, then fzs_signals
    inputs: tuple[tuple[str, float, float, str | None], ...]
    outputs: tuple[tuple[str, str | None], ...]
    signals: tuple[str, ...]  # `instance.port`, in declaration order
    output_signals: tuple[int, ...]  # the signal index of each system output
    reals: int  # the largest controller frame plus the system's own arrays
    summary: str


def generate(document, system, kind: str, reducer: str | None, need: Need) -> GeneratedSystem:
    controllers: dict[str, generated.Generated] = {}
    for instance in system.instances():
        definition = document.find(instance.controller.name)
        if definition is None or definition.kind != "controller":
            raise CompileError([error(f"'{instance.controller.name}' is not a controller", instance.controller.span)])
        if definition.name not in controllers:
            controllers[definition.name] = gen = ctl.generate(definition, kind, reducer, need)
            if gen.stateful:
                raise generated.refuse(f"lock previous in controller '{definition.name}' of a system", gen.state_span,
                                 "export the controller on its own (its entry point then takes a state)")
    ports = {i.name.name: tuple(o for o, _ in controllers[i.controller.name].outputs) for i in system.instances()}
    signals = tuple(f"{i.name.name}.{p}" for i in system.instances() for p in ports[i.name.name])
    where = {s: k for k, s in enumerate(signals)}
    inputs = system.input_names
    n_in, n_sig = len(inputs), len(signals)
    lines = [f"real_t x[{max(1, n_in)}], v[{max(1, max(len(g.inputs) for g in controllers.values()))}];",
             "int i, rc;",
             f"for (i = 0; i < {n_sig}; ++i) sig[i] = NAN;",
             f"for (i = 0; i < {n_in}; ++i) {{",
             "    if (in[i] != in[i]) return FZ_NAN_INPUT;", "}"]
    for k, var in enumerate(system.inputs):
        lines.append(generated.input_line(k, var.name, *generated.universe(var), need))
    for stage in _stages(system, ports):
        for instance in stage:
            gen = controllers[instance.controller.name]
            lines.append(f"/* {instance.name.name} = {gen.name}(...) */")
            for p, (port, *_rest) in enumerate(gen.inputs):
                source = instance.wire(port).source
                if isinstance(source, Signal):
                    value = f"x[{inputs.index(source.port)}]" if source.instance is None else f"sig[{where[str(source)]}]"
                else:
                    value = need.n(float(source))
                lines.append(f"v[{p}] = {value}; /* {port} */")
            first = where[f"{instance.name.name}.{gen.outputs[0][0]}"]
            lines += [f"rc = {gen.function}(v, sig + {first});",
                      "if (rc != FZ_OK) return rc; /* the signals not computed yet stay NaN */"]
    lines.append("return FZ_OK;")
    body = "\n".join("    " + ln for ln in lines)
    text = "\n".join(g.text for g in controllers.values())
    text += (f"\n/* system {system.name}: every instance output (see the header for the order) */\n"
             f"static int fzs_signals(const real_t *in, real_t *sig) {{\n{body}\n}}\n")
    unit_of = {f"{i.name.name}.{port}": unit for i in system.instances()
               for port, unit in controllers[i.controller.name].outputs}
    outputs = tuple((o.name.name, unit_of[str(o.source)]) for o in system.outputs)
    output_signals = tuple(where[str(o.source)] for o in system.outputs)
    units = {v.name: v.unit for v in system.inputs}
    reals = max(g.reals for g in controllers.values()) + n_in + len(controllers) + n_sig
    summary = f"system, {len(system.instances())} instances of " + ", ".join(
        f"{g.name} ({g.summary})" for g in controllers.values())
    return GeneratedSystem(system.name, text, tuple((v.name, *generated.universe(v), units[v.name]) for v in system.inputs),
                           outputs, signals, output_signals, reals, summary)

"""A compiled hierarchical system: controller instances evaluated stage by stage, batched.

Instances whose inputs are all known form a stage; within a stage, the instances of one controller
definition are stacked along the batch axis and evaluated in a single call (the paper's eight
per-sensor controllers cost one evaluation of 8 N rows, not eight of N).
"""

from __future__ import annotations

import math

from collections.abc import Mapping

import numpy as np

from fuzzyrules.compile.controller import ControllerEvaluator, Explanation
from fuzzyrules.compile.inputs import prepare_inputs
from fuzzyrules.errors import CompileError, error
from fuzzyrules.model.document import Document
from fuzzyrules.model.system import Instance, Signal, System
from fuzzyrules.compile.outputs import Outputs


def _stages(system: System, outputs: Mapping[str, tuple[str, ...]]) -> list[list[Instance]]:
    """Instances in dependency order, grouped into stages of mutually independent instances.

    `outputs` gives each instance's output names. An instance's stage is one more than the latest stage of
    the instances it reads (0 when it reads system inputs only); within a stage, the system's order.
    Computed in one pass over the wires (Kahn's algorithm), so a system thousands of layers deep compiles
    in time linear in its size.
    """
    instances = list(system.instances())
    producer = {f"{i.name.name}.{port}": i.name.name for i in instances for port in outputs[i.name.name]}
    inputs = set(system.input_names)
    reads: dict[str, set[str]] = {}
    blocked: set[str] = set()  # reads a signal that nothing produces: never ready
    for i in instances:
        signals = [str(w.source) for w in i.wires if isinstance(w.source, Signal) and str(w.source) not in inputs]
        reads[i.name.name] = {producer[s] for s in signals if s in producer}
        if any(s not in producer for s in signals):
            blocked.add(i.name.name)
    readers: dict[str, list[str]] = {name: [] for name in reads}
    for name, sources in reads.items():
        for source in sources:
            readers[source].append(name)
    waiting = {name: len(sources) for name, sources in reads.items()}
    stage: dict[str, int] = {}
    queue = [name for name, count in waiting.items() if count == 0 and name not in blocked]
    for name in queue:  # the queue grows while it is walked
        stage[name] = 1 + max((stage[source] for source in reads[name]), default=-1)
        for reader in readers[name]:
            waiting[reader] -= 1
            if waiting[reader] == 0 and reader not in blocked:
                queue.append(reader)
    pending = [i for i in instances if i.name.name not in stage]
    if pending:
        names = ", ".join(i.name.name for i in pending)
        raise CompileError([error(f"system '{system.name}' has a wiring cycle among: {names}", system.span)])
    stages: list[list[Instance]] = [[] for _ in range(1 + max(stage.values(), default=-1))]
    for i in instances:
        stages[stage[i.name.name]].append(i)
    return stages


class SystemEvaluator:
    """Evaluates a system: `evaluate({input: array}) -> {system output: array}`."""

    def __init__(self, document: Document, system: System, kind: str = "t1", **options) -> None:
        self.system = system
        self.name = system.name
        self.kind = kind
        # an input nothing reads is not asked for (`fuzzy check` warns of it); a value given for it is ignored
        read = {str(w.source) for i in system.instances() for w in i.wires if isinstance(w.source, Signal)}
        read |= {str(o.source) for o in system.outputs}
        self.inputs = tuple(n for n in system.input_names if n in read)
        self.unread = tuple(n for n in system.input_names if n not in read)
        self.outputs = system.output_names
        self.universes = {v.name: (v.lo, v.hi) if v.outside == "clamp" else (-math.inf, math.inf)
                          for v in system.inputs}
        self.clamp = options.get("clamp", True)
        self.evaluators: dict[str, ControllerEvaluator] = {}
        self.instances: dict[str, tuple[Instance, ControllerEvaluator]] = {}
        for instance in system.instances():
            definition = document.find(instance.controller.name)
            if definition is None or definition.kind != "controller":
                raise CompileError([error(f"'{instance.controller.name}' is not a controller", instance.controller.span)])
            if definition.name not in self.evaluators:
                self.evaluators[definition.name] = ControllerEvaluator(definition, kind, **options)
            self.instances[instance.name.name] = (instance, self.evaluators[definition.name])
        self.stages = _stages(system, {name: ev.outputs for name, (_, ev) in self.instances.items()})
        self._group_cache: list | None = None
        self._constants: dict[tuple[str, str, int], np.ndarray] = {}

    def evaluate_signals(self, inputs: Mapping[str, object]) -> dict[str, np.ndarray]:
        """Every signal: the system inputs and each `instance.output`, shaped like the inputs."""
        if self.unread and isinstance(inputs, Mapping):
            inputs = {k: v for k, v in inputs.items() if k not in self.unread}
        values, shape, n = prepare_inputs(inputs, self.inputs, self.universes, self.clamp, self.name)
        signals: dict[str, np.ndarray] = dict(values)
        for stage in self._groups:
            for name, members in stage:
                ev = self.evaluators[name]
                stacked = {port: self._stacked(name, members, port, signals, n) for port in ev.inputs}
                out = ev.evaluate(stacked)
                for g, instance in enumerate(members):
                    for port, y in out.items():
                        signals[f"{instance.name.name}.{port}"] = y[g * n:(g + 1) * n]
        return {k: v.reshape(shape) for k, v in signals.items()}

    @property
    def _groups(self) -> list[list[tuple[str, list[Instance]]]]:
        """Per stage, the instances of each controller definition (evaluated as one stacked batch)."""
        if self._group_cache is None:
            self._group_cache = []
            for stage in self.stages:
                groups: dict[str, list[Instance]] = {}
                for instance in stage:
                    groups.setdefault(instance.controller.name, []).append(instance)
                self._group_cache.append(list(groups.items()))
        return self._group_cache

    def _stacked(self, name: str, members: list[Instance], port: str, signals, n: int) -> np.ndarray:
        """One port's input for all members, stacked; constant wires are built once per batch size."""
        sources = [i.wire(port).source for i in members]
        if not any(isinstance(src, Signal) for src in sources):
            key = (name, port, n)
            if key not in self._constants:
                self._constants[key] = np.repeat(np.array([float(src) for src in sources]), n)
            return self._constants[key]
        return np.concatenate([self._feed(i, port, signals, n) for i in members])

    @staticmethod
    def _feed(instance: Instance, port: str, signals: dict[str, np.ndarray], n: int) -> np.ndarray:
        source = instance.wire(port).source
        return signals[str(source)] if isinstance(source, Signal) else np.full(n, float(source))

    def evaluate(self, inputs: Mapping[str, object]) -> dict[str, np.ndarray]:
        """The system outputs by name."""
        signals = self.evaluate_signals(inputs)
        return Outputs({o.name.name: signals[str(o.source)] for o in self.system.outputs})

    def explain(self, point: Mapping[str, float]) -> dict[str, Explanation]:
        """One explanation per instance, in evaluation order, for one input point."""
        signals = {k: np.ravel(v) for k, v in self.evaluate_signals(point).items()}
        out = {}
        for stage in self.stages:
            for instance in stage:
                ev = self.instances[instance.name.name][1]
                feed = {p: float(np.ravel(self._feed(instance, p, signals, 1))[0]) for p in ev.inputs}
                out[instance.name.name] = ev.explain(feed)
        return out

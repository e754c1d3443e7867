"""Systems: their inputs, layers of controller instances, wires and outputs."""

from __future__ import annotations

import math

from lark import Token, Tree

from fuzzyrules.model.base import Ref
from fuzzyrules.model.system import Instance, Layer, Signal, System, SystemOutput, Wire


class SystemBuilding:
    """The `_Build` methods for systems (on `base.Base` and `variables.VariableBuilding`)."""

    def system(self, tree: Tree) -> System:
        name, *items = tree.children
        inputs, layers, outputs = [], [], []
        for item in items:
            if item.data == "input_decl":
                if item.children[3] is not None:
                    self.err(f"inputs of system '{name}' take no terms: terms belong to the controllers they feed",
                             item.children[3], code="system")
                inputs.extend(self.variables(item, "input"))
            elif item.data == "layer":
                layer_name, *instances = item.children
                built = [i for node in instances if node is not None for i in self.instances(node)]
                layers.append(Layer(name=self.ref(layer_name), instances=tuple(built), span=self.span(item)))
            else:
                for wire in item.children:
                    out_name, signal = wire.children
                    outputs.append(SystemOutput(name=self.ref(out_name), source=self.signal(signal),
                                                span=self.span(wire)))
        return System(name=str(name), inputs=tuple(inputs), layers=tuple(layers), outputs=tuple(outputs),
                      span=self.span(name))

    def instances(self, tree: Tree) -> list[Instance]:
        target, controller, *wires = tree.children
        names = [self.ref(target)] if isinstance(target, Token) else self.name_range(target)
        n = len(names)
        per_wire: list[tuple[Ref, list]] = []
        for w in wires:
            if w is None:
                continue
            port, source = w.children
            sources = self.sources(source)
            if len(sources) not in (1, n):
                self.err(f"wire '{port}' gives {len(sources)} signals for {n} instances", source,
                         "a range of instances takes a single signal or a range of the same length", code="range")
                sources = sources[:1]
            per_wire.append((self.ref(port), [(s, self.span(w)) for s in sources]))
        out = []
        for k, name in enumerate(names):
            built = tuple(
                Wire(port=port, source=srcs[k if len(srcs) == n else 0][0], span=srcs[0][1]) for port, srcs in per_wire
            )
            out.append(Instance(name=name, controller=self.ref(controller), wires=built, span=name.span))
        return out

    def sources(self, tree: Tree) -> list:
        if tree.data == "signal":
            return [self.signal(tree)]
        if tree.data == "constant_source":
            *neg, number = tree.children
            value = float(number)
            if not math.isfinite(value):
                self.err(f"a wired constant must be a finite number, got {value:g}", number, code="number")
                value = 0.0
            return [-value if neg and neg[0] is not None else value]
        first, last = (self.signal(c) for c in tree.children)
        if first.instance is None:  # ir0 .. ir7
            refs = self.name_range(Tree("name_range", [tree.children[0].children[0], tree.children[1].children[0]],
                                        tree.meta))
            return [Signal(port=r.name, span=r.span) for r in refs]
        if first.port != last.port:
            self.err(f"signal range '{first} .. {last}' must name the same output on both ends", tree, code="range")
            return [first]
        head, tail = tree.children[0].children[0], tree.children[1].children[0]
        refs = self.name_range(Tree("name_range", [head, tail], tree.meta))
        return [Signal(instance=r.name, port=first.port, span=r.span) for r in refs]

    def signal(self, tree: Tree) -> Signal:
        parts = [str(t) for t in tree.children if t is not None]
        if len(parts) == 1:
            return Signal(port=parts[0], span=self.span(tree))
        return Signal(instance=parts[0], port=parts[1], span=self.span(tree))

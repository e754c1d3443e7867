"""Hierarchical systems: layers of controller instances wired to each other by name."""

from typing import Literal

from fuzzyrules.model.base import Node, Ref
from fuzzyrules.model.variables import Variable


class Signal(Node):
    """A signal: a system input (`instance` None) or an output of an instance (`instance.port`)."""

    instance: str | None = None
    port: str

    def __str__(self) -> str:
        return f"{self.instance}.{self.port}" if self.instance else self.port


class Wire(Node):
    """`port <- source`: an instance input fed by a signal or a constant."""

    port: Ref
    source: Signal | float


class Instance(Node):
    """`name = controller(port <- source, ...)`."""

    name: Ref
    controller: Ref
    wires: tuple[Wire, ...] = ()

    def wire(self, port: str) -> Wire | None:
        """The wire feeding `port`, or None."""
        return next((w for w in self.wires if w.port.name == port), None)


class Layer(Node):
    """A named group of instances (the paper's layers); layers are evaluated in order."""

    name: Ref
    instances: tuple[Instance, ...] = ()


class SystemOutput(Node):
    """`output name <- instance.port`."""

    name: Ref
    source: Signal


class System(Node):
    """A hierarchy of controller instances with system-level inputs and outputs."""

    kind: Literal["system"] = "system"
    name: str
    inputs: tuple[Variable, ...] = ()
    layers: tuple[Layer, ...] = ()
    outputs: tuple[SystemOutput, ...] = ()

    def instances(self) -> tuple[Instance, ...]:
        """All instances, layer by layer."""
        return tuple(i for layer in self.layers for i in layer.instances)

    @property
    def input_names(self) -> tuple[str, ...]:
        """System input names in declaration order."""
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        """System output names in declaration order."""
        return tuple(o.name.name for o in self.outputs)

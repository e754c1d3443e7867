"""What the generators of one controller share: the generated function's record, the located refusal, and
the clamping of inputs to their universes (as the engine does)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from fuzzyrules.errors import CompileError, error
from fuzzyrules.export_c.shapes import Need


@dataclass(frozen=True)
class Generated:
    """A controller's C function and what its callers need to know."""

    name: str
    function: str  # the static function's name
    text: str
    inputs: tuple[tuple[str, float, float, str | None], ...]  # (name, lo, hi, unit)
    outputs: tuple[tuple[str, str | None], ...]  # (name, unit)
    reals: int  # real_t values in the function's arrays and scalars (its stack, roughly)
    summary: str
    stateful: bool = False  # `lock previous`: the function takes a third argument, the previous outputs
    state_span: object = None


def refuse(what: str, span, hint: str = "evaluate it with the Python engine") -> CompileError:
    """The located refusal of a construct the C export cannot write."""
    return CompileError([error(f"C export does not support {what}", span, hint)])


def input_line(v: int, name: str, lo: float, hi: float, need: Need, src: str = "in", dst: str = "x") -> str:
    """``dst[v]`` = input v clamped to [lo, hi], as the engine; an `outside extrapolate` input (the engine's
    universe (-inf, inf)) is taken as it is."""
    if lo == -math.inf and hi == math.inf:
        return f"{dst}[{v}] = {src}[{v}]; /* {name}, outside extrapolate: not clamped */"
    return (f"{dst}[{v}] = {src}[{v}] < {need.n(lo)} ? {need.n(lo)} : ({src}[{v}] > {need.n(hi)} ? {need.n(hi)} : "
            f"{src}[{v}]); /* {name}, clamped */")


def universe(variable) -> tuple[float, float]:
    """The bounds the engine clamps an input to: its universe, or (-inf, inf) under `outside extrapolate`."""
    return (variable.lo, variable.hi) if variable.outside == "clamp" else (-math.inf, math.inf)

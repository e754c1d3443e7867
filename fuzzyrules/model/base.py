"""The base of every model node: frozen, strict, carrying its source span out of dumps and reprs."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from fuzzyrules.errors import Span


class Node(BaseModel):
    """A frozen model node; `span` locates it in its `.rules` file and is excluded from dumps."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    span: Span | None = Field(default=None, exclude=True, repr=False)


class Ref(Node):
    """A name used at some place in the source (a variable, a term, a controller, ...)."""

    name: str

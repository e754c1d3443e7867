"""The base of every model node: frozen, strict, carrying its source span out of dumps and reprs."""

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, PrivateAttr, model_validator

from fuzzyrules.errors import Span


class Node(BaseModel):
    """A frozen model node; `span` locates it in its `.rules` file and is excluded from dumps."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True, defer_build=True)

    span: Span | None = Field(default=None, exclude=True, repr=False)
    _unchecked: bool = PrivateAttr(default=False)

    @classmethod
    def unchecked(cls, **fields):
        """A node built without validation, for one whose problems were already reported as diagnostics.

        It keeps the model whole so that later checks still see it; its invariants are skipped wherever
        it is nested (a compiled document never contains one: compiling needs an error-free document).
        """
        node = cls.model_construct(**fields)
        node._unchecked = True
        return node


def invariant(check: Callable) -> classmethod:
    """An after-validator for a local invariant, skipped on `unchecked` nodes."""

    def run(self):
        if not self._unchecked:
            check(self)
        return self

    run.__name__ = check.__name__
    return model_validator(mode="after")(run)


class Ref(Node):
    """A name used at some place in the source (a variable, a term, a controller, ...)."""

    name: str


def one_of(*classes: type[Node]) -> Any:
    """The type of a field that holds one of `classes`: an instance (validated when it was built), or the dict
    of one, whose `kind` names the class.

    A discriminated union builds the validators of all its members at its first use: for a term's shape,
    24 classes (about 10 ms of each start-up), when a file uses two or three. Here each class builds its own
    when it is first used; dumps follow the instance's class, as with the union.
    """
    by_kind = {c.model_fields["kind"].default: c for c in classes}

    def validate(value):
        if isinstance(value, classes):
            return value
        if isinstance(value, dict) and value.get("kind") in by_kind:
            return by_kind[value["kind"]](**value)
        raise ValueError(f"expected one of {', '.join(by_kind)}; got {type(value).__name__}")

    return Annotated[Any, PlainValidator(validate)]

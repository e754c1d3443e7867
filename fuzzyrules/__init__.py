"""fuzzyrules: fuzzy controllers written in `.rules` files, compiled to T1 / IT2 numpy evaluators.

The pipeline, one pure stage each: text -> tree (`dsl.parser`) -> model (`dsl.transformer`) ->
diagnostics (`checks`) -> evaluator (`compile`); see docs/ARCHITECTURE.md.

The public names below are imported on first use (PEP 562), so that `import fuzzyrules.errors`, or a
command that only checks files, does not pay for the compiler and numba.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

# The subpackage `compile` (light until an evaluator is built) is imported here, so that the function
# `compile` bound below stays the package's attribute: importing a subpackage sets an attribute of that
# name on its parent, which, done lazily, would replace the function by the module.
from fuzzyrules.compile import compile

__version__ = "0.1.0"

_PUBLIC = {
    "ControllerEvaluator": "fuzzyrules.compile", "Explanation": "fuzzyrules.compile",
    "SystemEvaluator": "fuzzyrules.compile", "compile": "fuzzyrules.compile",
    "CompileError": "fuzzyrules.errors", "Diagnostic": "fuzzyrules.errors", "DslSyntaxError": "fuzzyrules.errors",
    "EvaluationError": "fuzzyrules.errors", "FuzzyRulesError": "fuzzyrules.errors", "ModelError": "fuzzyrules.errors",
    "Span": "fuzzyrules.errors",
    "Loaded": "fuzzyrules.loader", "load": "fuzzyrules.loader", "loads": "fuzzyrules.loader",
    "read": "fuzzyrules.loader", "read_text": "fuzzyrules.loader",
    "Document": "fuzzyrules.model.document",
}

__all__ = [
    "CompileError", "ControllerEvaluator", "Diagnostic", "Document", "DslSyntaxError", "EvaluationError",
    "Explanation", "FuzzyRulesError", "Loaded", "ModelError", "Span", "SystemEvaluator", "compile", "load",
    "loads", "read", "read_text",
]

if TYPE_CHECKING:
    from fuzzyrules.compile import ControllerEvaluator, Explanation, SystemEvaluator
    from fuzzyrules.errors import (
        CompileError, Diagnostic, DslSyntaxError, EvaluationError, FuzzyRulesError, ModelError, Span,
    )
    from fuzzyrules.loader import Loaded, load, loads, read, read_text
    from fuzzyrules.model.document import Document


def __getattr__(name: str):
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'fuzzyrules' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later lookups are plain attribute reads
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_PUBLIC})

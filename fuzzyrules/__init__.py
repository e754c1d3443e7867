"""fuzzyrules: fuzzy controllers written in `.rules` files, compiled to T1 / IT2 numpy evaluators.

The pipeline, one pure stage each: text -> tree (`dsl.parser`) -> model (`dsl.transformer`) ->
diagnostics (`model.check`) -> evaluator (`compile`).
"""

from fuzzyrules.compile import ControllerEvaluator, Explanation, SystemEvaluator, compile
from fuzzyrules.errors import (
    CompileError, Diagnostic, DslSyntaxError, EvaluationError, FuzzyRulesError, ModelError, Span,
)
from fuzzyrules.loader import Loaded, load, loads, read, read_text
from fuzzyrules.model.document import Document

__version__ = "0.1.0"

__all__ = [
    "CompileError", "ControllerEvaluator", "Diagnostic", "Document", "DslSyntaxError", "EvaluationError",
    "Explanation", "FuzzyRulesError", "Loaded", "ModelError", "Span", "SystemEvaluator", "compile", "load",
    "loads", "read", "read_text",
]

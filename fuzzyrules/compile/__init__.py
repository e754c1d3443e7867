"""Model -> numpy evaluators (T1 or IT2), for controllers and hierarchical systems.

It stands on the model, the checks (a document with errors does not compile), `fuzzyrules.shapes` and
`typereduce`. The evaluators (and with them numba) are imported on first use, so that `import fuzzyrules`
stays light.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from fuzzyrules.errors import CompileError, error
from fuzzyrules.suggest import did_you_mean

if TYPE_CHECKING:
    from fuzzyrules.compile.controller import ControllerEvaluator, Explanation, OutputTrace
    from fuzzyrules.compile.system import SystemEvaluator
    from fuzzyrules.model.document import Document

    Evaluator = ControllerEvaluator | SystemEvaluator

_LAZY = {"ControllerEvaluator": "controller", "Explanation": "controller", "OutputTrace": "controller",
         "SystemEvaluator": "system"}


def __getattr__(name: str):
    if name == "Evaluator":
        return __getattr__("ControllerEvaluator") | __getattr__("SystemEvaluator")
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'fuzzyrules.compile' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"fuzzyrules.compile.{module}"), name)
    globals()[name] = value
    return value


def compile(document: Document, name: str | None = None, kind: str = "t1", *, reducer: str | None = None,
            fou_scale: float = 1.0, resolution: int | None = None, sampling: str | None = None,
            clamp: bool = True) -> Evaluator:
    """Compile a controller or system of `document` into an evaluator.

    Args:
        document: a document without errors (from `fuzzyrules.load`; one with errors is refused
            with its diagnostics).
        name: the controller or system; may be omitted when the file defines a single system, or no
            system and a single controller.
        kind: "t1" or "it2".
        reducer: IT2 type reducer overriding the file's: "km", "ekm", "eiasc" or "exhaustive".
        fou_scale: 0 = no uncertainty (IT2 equals T1), 1 = the footprints as written, > 1 wider.
        resolution: samples of output universes (centroids), overriding the file's.
        sampling: "midpoint" (fuzzylite) or "inclusive" (MATLAB), overriding the file's.
        clamp: clamp inputs to their universes (else out-of-universe inputs are an error).
    """
    if reducer is not None and reducer not in ("km", "ekm", "eiasc", "exhaustive"):
        raise CompileError([error(f"unknown type reducer '{reducer}' (known: km, ekm, eiasc, exhaustive)", None,
                                  did_you_mean(reducer, ("km", "ekm", "eiasc", "exhaustive")))])
    from fuzzyrules.checks import errors  # here: `import fuzzyrules` stays light

    problems = errors(document)
    if problems:
        raise CompileError(list(problems), document.sources())
    target = _pick(document, name)
    options = dict(reducer=reducer, fou_scale=fou_scale, resolution=resolution, sampling=sampling, clamp=clamp)
    if target.kind == "system":
        from fuzzyrules.compile.system import SystemEvaluator

        return SystemEvaluator(document, target, kind, **options)
    from fuzzyrules.compile.controller import ControllerEvaluator

    return ControllerEvaluator(target, kind, **options)


def _pick(document: Document, name: str | None):
    visible = document.visible_names()
    if name is not None:
        found = document.find(name)
        if found is None:
            raise CompileError([error(f"no controller or system '{name}' in {document.path} (known: "
                                      f"{', '.join(visible)})", None, did_you_mean(name, visible))])
        return found
    if len(document.systems) == 1:
        return document.systems[0]
    if not document.systems and len(document.controllers) == 1:
        return document.controllers[0]
    raise CompileError([error(f"{document.path} defines several controllers or systems: name one "
                              f"(known: {', '.join(visible) or 'none'})")])


__all__ = ["ControllerEvaluator", "Evaluator", "Explanation", "OutputTrace", "SystemEvaluator", "compile"]

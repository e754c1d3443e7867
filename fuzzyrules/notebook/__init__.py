"""Jupyter display of the library's objects: documents, controllers, systems, evaluation outputs,
explanations and simulation results show as HTML tables, with figures (membership functions, paths)
embedded as PNG.

The views stand above everything they show (the model, the checks, the compiler's results, the
simulator's, the plots), so the objects do not know them: this package registers them with IPython's
HTML formatter, by type name, when it is imported inside IPython or loaded as an extension
(`%load_ext fuzzyrules.notebook`). `view(obj)` is the view of one object anywhere. matplotlib is imported
only when a figure is drawn (`figures`).
"""

from __future__ import annotations

import sys

VIEWS = {
    ("fuzzyrules.model.document", "Document"): "document_html",
    ("fuzzyrules.model.controller", "Controller"): "controller_html",
    ("fuzzyrules.model.system", "System"): "system_html",
    ("fuzzyrules.compile.outputs", "Outputs"): "outputs_html",
    ("fuzzyrules.compile.controller", "Explanation"): "explanation_html",
    ("fuzzyrules.sim.result", "SimResult"): "sim_result_html",
}
"""(module, class) -> the function of `notebook.html` that draws it."""


def view(obj) -> str:
    """The HTML view of `obj`, one of the types of `VIEWS` (TypeError otherwise)."""
    import fuzzyrules.notebook.html as views

    for cls in type(obj).__mro__:
        name = VIEWS.get((cls.__module__, cls.__qualname__))
        if name:
            return getattr(views, name)(obj)
    raise TypeError(f"no notebook view of {type(obj).__name__}")


def register(shell) -> None:
    """Show the objects of `VIEWS` as HTML in this IPython `shell` (their classes need not be imported)."""
    formatter = shell.display_formatter.formatters["text/html"]
    for module, name in VIEWS:
        formatter.for_type_by_name(module, name, view)


def load_ipython_extension(shell) -> None:
    """`%load_ext fuzzyrules.notebook`."""
    register(shell)


def _shell():
    """The running IPython shell, if this process is one (IPython is never imported here)."""
    ipython = sys.modules.get("IPython")
    return ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None


if (_running := _shell()) is not None:
    register(_running)

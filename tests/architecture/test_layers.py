"""The import structure of `fuzzyrules`: every package stands only on the layers below it, and no modules
import each other in a circle.

Read from the source (ast), not by importing: an import inside a function (a lazy one) counts as much as
one at the top, and so does one under `if TYPE_CHECKING:`. A new package must be given its place here.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "fuzzyrules"

# Bottom to top. A unit (a subpackage, or a top-level module of fuzzyrules) may import units of lower
# layers only, never one of its own layer or above. "fuzzyrules" is the package's face (its __init__.py).
LAYERS = (
    ("errors", "suggest", "_cache", "shipped"),  # utilities: nothing of the project
    ("_jit", "shapes", "units", "encoding"),  # numba switch; maths of shapes and footprints; units; text decoding
    ("model",),  # the validated model (data)
    ("dsl", "checks"),  # text -> model; model -> diagnostics
    ("loader",),  # files -> checked documents
    ("typereduce", "robot"),  # IT2 type reducers; the robot model
    ("compile", "control"),  # model -> evaluators; the tracking controllers
    ("fuzzyrules",),  # the public face: load, compile, ...
    ("interop", "export_c", "sim", "editor"),  # other tools' formats; C export; the simulator; editor services
    ("plot", "study"),  # figures; sweeps over simulations
    ("tune", "notebook", "__main__"),  # tuning; Jupyter's views; `python -m fuzzyrules`
)
LEVEL = {unit: level for level, units in enumerate(LAYERS) for unit in units}


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _unit(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "fuzzyrules"


def _exists(module: str) -> bool:
    path = PACKAGE.parent / module.replace(".", "/")
    return path.with_suffix(".py").exists() or path.is_dir()


def imports() -> dict[str, set[tuple[str, int]]]:
    """module -> {(imported fuzzyrules module, line)}, every import statement anywhere in the file."""
    out: dict[str, set[tuple[str, int]]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        module, package = _module(path), path.name == "__init__.py"
        found = out.setdefault(module, set())
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found |= {(a.name, node.lineno) for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                if node.level:  # relative: resolved against this module's package
                    base = module.split(".")[: len(module.split(".")) - node.level + package]
                    name = ".".join([*base, *([node.module] if node.module else [])])
                else:
                    name = node.module
                # `from fuzzyrules import _jit`, `from fuzzyrules.model import terms`: the submodules
                subs = {f"{name}.{a.name}" for a in node.names if _exists(f"{name}.{a.name}")}
                found |= {(sub, node.lineno) for sub in subs}
                if len(subs) < len(node.names):  # names defined by the module itself
                    found.add((name, node.lineno))
        out[module] = {(m, line) for m, line in found if m == "fuzzyrules" or m.startswith("fuzzyrules.")}
    return out


def test_every_unit_has_a_layer():
    units = {_unit(m) for m in imports()}
    assert units - set(LEVEL) == set(), "give each new package its place in LAYERS"


def test_no_import_from_a_layer_to_its_own_or_a_higher_one():
    wrong = [f"{module}:{line} imports {target} ({_unit(module)} may not stand on {_unit(target)})"
             for module, found in imports().items() for target, line in sorted(found)
             if _unit(target) != _unit(module) and LEVEL.get(_unit(target), -1) >= LEVEL.get(_unit(module), -1)]
    assert wrong == []


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One circle of `graph` (module -> modules it imports), or None."""
    state: dict[str, int] = {}  # 1: on the path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_no_modules_import_each_other_in_a_circle():
    found = imports()
    # a package's __init__ is imported with each of its modules: importing one's own package is no edge
    graph = {m: {t for t, _ in targets if t != m and not m.startswith(t + ".")} for m, targets in found.items()}
    graph = {m: {t for t in targets if t in found} for m, targets in graph.items()}
    assert _cycle(graph) is None


@pytest.mark.parametrize("graph, circle", [
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}}, ["a", "b", "c", "a"]),
    ({"a": {"b"}, "b": {"c"}, "c": set()}, None),
    ({"a": {"a"}}, ["a", "a"]),
])
def test_the_circle_finder(graph, circle):
    assert _cycle(graph) == circle

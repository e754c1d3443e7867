"""The checks: the stage between the model and the evaluator, document -> diagnostics.

It offers `check(document)` (every cross-node problem, sorted), `errors(document)` (its error diagnostics,
cached per document; the compiler refuses a document that has any) and the families of checks:
`controller` (variables, terms, footprints, rules, defaults, IT2 limits), `system` (wiring), `units` (known
units, one unit a wire), `coverage` (which input regions fire no rule) and `features` (what needs the
general T1 path). It stands on the model, `fuzzyrules.shapes` (peaks, supports, footprints),
`fuzzyrules.units` and `errors`; never on the compiler.
"""

from fuzzyrules.checks.run import check, errors, remember

__all__ = ["check", "errors", "remember"]

"""`fuzzy eval`'s inputs, said out loud: a CSV batch read with located errors, clamped values counted, and
the rows of a batch that fail named (row, values, reason).

A batch in which some rows fail writes nothing and exits 1, listing every failing row: a results file
with holes would look complete to the next program in a pipeline.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from fuzzyrules.errors import EvaluationError, FuzzyRulesError, error

if TYPE_CHECKING:
    import numpy as np

SHOWN_ROWS = 20
"""Failing rows listed one by one; the rest are counted."""


def read_csv(path: Path) -> tuple[dict[str, np.ndarray], list[int]]:
    """The columns of a CSV of input points by header name, and each point's line number in the file."""
    import csv
    import io

    import numpy as np

    from fuzzyrules.encoding import decode

    try:
        data = path.read_bytes()
    except OSError as e:
        raise FuzzyRulesError([error(f"cannot read {path}: {e.strerror}")]) from None
    text, problem, shown = decode(data, path)
    if problem is not None:
        raise FuzzyRulesError([problem], {str(path): shown})
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise FuzzyRulesError([error(f"{path} is empty: expected a header line of input names")])
    header = [h.strip() for h in rows[0]]
    columns: dict[str, list[float]] = {h: [] for h in header}
    lines = []
    for number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise FuzzyRulesError([error(f"{path}:{number}: expected {len(header)} values, got {len(row)}")])
        for h, cell in zip(header, row):
            try:
                columns[h].append(float(cell))
            except ValueError:
                raise FuzzyRulesError([error(f"{path}:{number}: '{cell}' in column '{h}' is not a number")]) from None
        lines.append(number)
    return {h: np.array(v) for h, v in columns.items()}, lines


def clamp_warnings(evaluator, values: dict, lines: list[int] | None = None) -> list[str]:
    """One line per input with values outside its universe (the evaluator clamps them): the value and
    bound for one point, the count and first rows for a batch."""
    import numpy as np

    universes = getattr(evaluator, "universes", {})
    out = []
    for name, raw in values.items():
        if name not in universes:
            continue
        lo, hi = universes[name]
        x = np.atleast_1d(np.asarray(raw, dtype=float))
        outside = (x < lo) | (x > hi)
        count = int(outside.sum())
        if not count:
            continue
        where = f"its universe [{lo:g}, {hi:g}]"
        if lines is None:
            bound = lo if x[0] < lo else hi
            out.append(f"input '{name}' = {x[0]:g} lies outside {where}: clamped to {bound:g}")
        else:
            rows = [lines[i] for i in np.flatnonzero(outside)[:5]]
            more = ", ..." if count > len(rows) else ""
            out.append(f"{count} of {x.size} values of input '{name}' lie outside {where} and were clamped "
                       f"(CSV lines {', '.join(map(str, rows))}{more})")
    return out


def failing_rows(evaluator, values: dict, lines: list[int], path: Path, first: EvaluationError) -> FuzzyRulesError:
    """The batch failed: evaluate row by row and name every row that fails, with its values and reason."""
    import numpy as np

    n = len(lines)
    failures = []
    for i in range(n):
        point = {k: float(np.ravel(v)[i]) for k, v in values.items()}
        try:
            evaluator.evaluate(point)
        except EvaluationError as e:
            failures.append((lines[i], point, e.diagnostics[0].message))
    if not failures:  # the batch as a whole failed (a lock or state across rows): report that
        return first
    shown = [error(f"{path}:{line}: row failed ({', '.join(f'{k}={v:g}' for k, v in point.items())}): {why}")
             for line, point, why in failures[:SHOWN_ROWS]]
    more = len(failures) - len(shown)
    shown.append(error(f"{len(failures)} of {n} rows of {path} failed" + (f" ({more} not listed)" if more else "")
                       + "; nothing was written", None, "add rules (or a 'when no rule fires' default) for "
                       "those inputs, or remove the rows"))
    return FuzzyRulesError(shown)

"""`fuzzy tune`: membership functions and footprints of a `.rules` file tuned against data or the closed loop.

One concept a module: `sites` (the numbers of a file, by path, with their source positions), `spec` (the
TOML tune spec, located errors), `params` (free coordinates <-> those numbers, valid by construction),
`rewrite` (the tuned file: only the numbers changed), `objective` (data fitting and closed-loop costs behind
an evaluator interface), `optimise` (CMA-ES with per-generation checkpoints), `report` (report.json and the
figures). Nothing here prints; `cli/tune.py` renders.
"""

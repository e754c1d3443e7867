"""The FuzzyLite Language (`.fll`, fuzzylite 6-8) <-> our model.

An `.fll` file is line-oriented `key: value` text: an `Engine:` line, then `InputVariable:`,
`OutputVariable:` and `RuleBlock:` sections whose indented lines set `range`, `term`, `defuzzifier`,
`rule`, ...; `#` starts a comment. `read_fll` builds one `Controller` per engine and reports every problem
at once, located in the `.fll` (1-based line and column); `write_fll` writes the T1 part of a controller
back, every default stated, so that fuzzylite reads the same engine.

fuzzylite keeps operators where we keep them differently, so the reader maps:
- each output's `defuzzifier` / `aggregation`: what most outputs share becomes the controller's line, the
  others the outputs' own lines;
- each rule block's `conjunction` / `disjunction` / `implication` / `activation`: what most blocks share
  becomes the controller's, the others the blocks' own lines; `none` means "unused" and takes the
  controller's (an `and` under `conjunction: none` is an error, as in fuzzylite);
- `default` (nan when absent, as in fuzzylite): `when no rule fires: y = nan, ...` for every output;
- `WeightedAverage` / `WeightedSum` by type: TakagiSugeno -> cos / weighted_sum, Tsukamoto -> tsukamoto /
  tsukamoto_sum, Automatic (or no type) -> the type fuzzylite infers from the output's terms.

Modules: `names` (fuzzylite's names <-> ours), `lines` (the text as located `key: value` lines and
sections), `variables`, `outputs` and `rules` (each section kind's reader), `engine` (what is read of
one engine, assembled into a controller), `reader` (`read_fll`), `writer` (`write_fll`). It stands on
the model, `interop.common` / `reading` / `writing` (names, spans, refusals), `interop.tables` and
`interop.emit` (the tables and comments of the imported document).
"""

from fuzzyrules.interop.fll.names import (
    ACTIVATIONS, COMPARATORS, FL_MONOTONIC, INTEGRAL, S_NORMS, T_NORMS, TERMS, VALUE_TERMS, WEIGHTED,
    WEIGHTED_TYPES, fl_identifier,
)
from fuzzyrules.interop.fll.reader import read_fll
from fuzzyrules.interop.fll.writer import write_fll

__all__ = [
    "ACTIVATIONS", "COMPARATORS", "FL_MONOTONIC", "INTEGRAL", "S_NORMS", "T_NORMS", "TERMS", "VALUE_TERMS",
    "WEIGHTED", "WEIGHTED_TYPES", "fl_identifier", "read_fll", "write_fll",
]

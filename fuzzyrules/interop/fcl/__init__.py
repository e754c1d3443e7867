"""IEC 61131-7 Fuzzy Control Language (`.fcl`), as jFuzzyLogic reads it, <-> our model.

Keywords are case-insensitive; names keep their case. One FUNCTION_BLOCK becomes one controller.

jFuzzyLogic semantics carried into the model (source: jFuzzyLogic's FunctionBlock.java, RuleBlock.java,
Variable.java and the MembershipFunction* classes; sampling from the conformance README):
- COG, COA, MM, LM, RM sample the output universe at 1000 left points (`sampling: left`);
- a variable without RANGE gets jFuzzyLogic's estimate from its terms (gauss mean +- 4 sd, sigm t0 +- 9 /
  |gain|, gbell where mu = 0.001, points their first and last x, ...);
- `AND : X` also sets OR to its De Morgan partner and `OR : X` sets AND (MIN/MAX, PROD/ASUM, BDIF/BSUM,
  DMIN/DMAX, NIPMIN/NIPMAX, HAMACHER/EINSTEIN); ACT defaults to MIN, ACCU to SUM;
- DEFAULT v is the value when no rule fires; DEFAULT NC, or no DEFAULT, keeps the previous value
  (`lock previous`, nan before the first);
- a number as a term is a singleton: on an output, a crisp value; on an input, 1 at exactly that x.

Modules: `names` (FCL's names <-> ours), `tokens` (the text as tokens, the reader's token steps),
`variables` and `rules` (the readers of declarations / (DE)FUZZIFY blocks and of RULEBLOCKs),
`controller` (the model of one FUNCTION_BLOCK), `reader` (`read_fcl`), `writer` (`write_fcl`). It stands
on the model and on `interop.common` / `reading` / `writing` (names, guarded reading, refusals).

"""

from fuzzyrules.interop.fcl.names import (
    ACCU_METHODS, ACT_METHODS, AND_METHODS, DEFUZZ_METHODS, FUNCTIONS, JFUZZY_RESOLUTION, OR_METHODS, SHAPES,
)
from fuzzyrules.interop.fcl.reader import read_fcl
from fuzzyrules.interop.fcl.writer import write_fcl

__all__ = [
    "ACCU_METHODS", "ACT_METHODS", "AND_METHODS", "DEFUZZ_METHODS", "FUNCTIONS", "JFUZZY_RESOLUTION",
    "OR_METHODS", "SHAPES", "read_fcl", "write_fcl",
]

"""MATLAB Fuzzy Logic Toolbox `.fis` files (the text format of `readfis` / `writefis`) <-> our model.

A `.fis` file has a `[System]` section, one `[InputN]` / `[OutputN]` section per variable with its
membership functions `MFk='name':'type',[params]`, and `[Rules]`, one rule a line: `1 2, 1 (1) : 1` gives
the term index per input (0: not used, negative: `not`), the term index per output, the weight, and the
connective (1 AND, 2 OR). Rules refer to terms by index, so duplicate term names are legal there; we
rename them.

MATLAB semantics carried into the model:
- integral defuzzifiers sample `linspace(lo, hi, 101)`, both ends included (evalfis' default
  NumSamplePoints; `defuzzify centroid(resolution: 101, sampling: inclusive)`);
- when no rule fires, evalfis warns "No rules fired for Output k. Defuzzified output value set to its mean
  range value" and returns (lo + hi) / 2: `when no rule fires: y = (lo + hi) / 2`;
- Sugeno systems (`wtaver` / `wtsum`) weigh each rule on its own: ImpMethod and AggMethod take no part.

Modules: `names` (MATLAB's names <-> ours), `sections` (the text as sections and values), `variables`
and `rules` (the readers of variable sections and of `[Rules]`), `reader` (`read_fis`), `writer`
(`write_fis`). It stands on the model and on `interop.common` / `reading` / `writing`.

"""

from fuzzyrules.interop.fis.names import (
    DEFUZZIFIERS, HEDGE_DECIMALS, MATLAB_RESOLUTION, S_NORMS, SHAPES, SUGENO_DEFUZZIFIERS, T_NORMS,
)
from fuzzyrules.interop.fis.reader import read_fis
from fuzzyrules.interop.fis.writer import write_fis

__all__ = [
    "DEFUZZIFIERS", "HEDGE_DECIMALS", "MATLAB_RESOLUTION", "S_NORMS", "SHAPES", "SUGENO_DEFUZZIFIERS", "T_NORMS",
    "read_fis", "write_fis",
]

"""Other tools' engine files <-> `.rules`: fuzzylite FLL, MATLAB FIS, IEC 61131-7 FCL.

Each reader turns a foreign file into our model, every problem a located diagnostic in that file;
`emit.emit_document` writes the model as readable `.rules` text; each writer puts the T1 part of a
controller back into the foreign format. `convert` picks the format by file extension.

Layout: one subpackage a format (`fll`, `fis`, `fcl`), each with `names` (the format's names <-> ours),
its reader split by section of the format, and `writer`; what the formats share stands once below them:
`common` (identifiers, renaming, name tables, numbers, model nodes), `reading` (the reader's text, spans
and diagnostics, guarded reading), `writing` (the controller to write, refusals, notes, linear factors,
parentheses). `tables` and `emit` turn an imported model into `.rules` text. The package stands on the
model (`fuzzyrules.model`), `errors` and `suggest`; the FLL reader on the checks (an import is checked
like any `.rules` file); `convert` also on the loader (to check the emitted text). Nothing below the
CLI imports it.
"""

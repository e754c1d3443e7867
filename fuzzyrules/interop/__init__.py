"""Other tools' engine files <-> `.rules`: fuzzylite FLL, MATLAB FIS, IEC 61131-7 FCL.

Each reader turns a foreign file into our model, every problem a located diagnostic in that file;
`emit.emit_document` writes the model as readable `.rules` text; each writer puts the T1 part of a
controller back into the foreign format. `convert` picks the format by file extension. Stands on the
model, the checks and the loader (an import is read back and checked like any `.rules` file).
"""

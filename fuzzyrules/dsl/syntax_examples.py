"""Known-bad snippets, by friendly message, for lark's `match_examples` (the lark `load_grammar` pattern).

Each label is the message a user sees when the parser fails in the same state as one of its snippets.
Every label has a case file in `tests/cases/errors/`, so the table cannot silently rot.
"""

UNCLOSED = "a block is not closed: a '}' is missing"

SYNTAX_EXAMPLES: dict[str, list[str]] = {
    "a rule needs 'then' before its consequents (if ... then OUTPUT is TERM)": [
        "controller c { rules { if a is b c is d } }",
        "controller c { rules { if a is b and x is y c is d } }",
    ],
    "a proposition reads 'VARIABLE is TERM'": [
        "controller c { rules { if a b then c is d } }",
        "controller c { rules { if a is b and x y then c is d } }",
    ],
    "a consequent reads 'OUTPUT is TERM'": [
        "controller c { rules { if a is b then c d } }",
        "controller c { rules { if a is b then c is d, e f } }",
    ],
    "a term is declared as 'NAME = shape(parameters)' or 'NAME = value'": [
        "controller c { input x in [0, 1] { A triangle(0, 1, 2) } }",
        "controller c { input x in [0, 1] { A = triangle(0, 1, 2) B triangle(0, 1, 2) } }",
    ],
    "a variable needs its universe: 'input NAME in [lo, hi] unit { terms }'": [
        "controller c { input x { } }",
        "controller c { output y { } }",
        "controller c { input x [0, 1] { } }",
    ],
    "a universe is written '[lo, hi]'": [
        "controller c { input x in 0, 1 { } }",
        "controller c { input x in [0 1] { } }",
    ],
    "parameters are separated by commas: shape(a, b, c)": [
        "controller c { input x in [0, 1] { A = triangle(0 1 2) } }",
        "controller c { input x in [0, 1] { A = triangle(0, 1 2) } }",
    ],
    "a wire reads 'PORT <- SIGNAL' (a system input, or INSTANCE.OUTPUT)": [
        "system s { layer l { a = c(x = y) } }",
        "system s { layer l { a = c(x y) } }",
    ],
    "a file holds 'controller NAME { ... }', 'system NAME { ... }' and 'use \"FILE\"' items": [
        "input x in [0, 1]",
        "rules { }",
        "controller c { } rules { }",
    ],
    UNCLOSED: [
        "controller c {",
        "controller c { input x in [0, 1] {",
        "controller c { rules { if a is b then c is d",
    ],
}

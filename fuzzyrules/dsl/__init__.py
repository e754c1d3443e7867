"""The `.rules` language: text -> parse tree -> model, and the canonical layout of the text.

`parser.parse_text` (the lark grammar `grammar.lark`, syntax errors as located diagnostics with
`syntax_examples`), `transformer.transform` (tree -> `model.Document`, built by the section builders in
`dsl.builders`), `format.format_text` (`fuzzy fmt`). It stands on lark, the model, `errors` and `suggest`;
nothing in it imports the checks, the compiler or the CLI.
"""

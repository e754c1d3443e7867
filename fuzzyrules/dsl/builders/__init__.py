"""The builders of the model from the parse tree, one a section of the language (`dsl.transformer` joins them).

Each module holds the methods of one section, mixed into `dsl.transformer._Build`: `base` (spans, refs,
diagnostics, validated nodes), `numbers` (constant expressions), `settings` (operator lines, activation,
`when no rule fires`), `variables` (declarations, name ranges, an output's own lines), `terms` (shapes,
`discrete` / `linear` / `formula`, footprints), `rules` (rules blocks, rules, antecedents, tables) and
`systems` (layers, instances, wires). They stand on lark's tree, the model, `errors` and `suggest`.
"""

"""The `.rules` language: text -> parse tree (`parser`, `grammar.lark`) -> model (`transformer`), and the
model back to canonical text (`format`, `fuzzy fmt`). Stands on the model, `errors` and lark."""

"""Editor support for `.rules` files, as pure functions of a buffer's text (no editor protocol here):
`service` (diagnostics, hover, definition, formatting), `completion`, and `symbols` (the name index).
`fuzzy lsp` (cli/lsp.py) serves them over the Language Server Protocol; `display` gives notebooks their
HTML views of the library's objects.
"""

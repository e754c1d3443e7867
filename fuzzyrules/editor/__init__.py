"""Editor support for `.rules` files, as pure functions of a buffer's text (no editor protocol here):
`service` (diagnostics, hover, definition, formatting), `completion`, and `symbols` (the name index).
`fuzzy lsp` (cli/lsp_server.py) serves them over the Language Server Protocol.
"""

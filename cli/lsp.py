"""`fuzzy lsp`: the language server of `.rules` files, over stdio (`fuzzyrules_cli.lsp_server`).

`register(app)` adds the command; pygls is imported only when it runs, so no other command pays for it.
"""

from __future__ import annotations

import typer


def lsp() -> None:
    """Run the language server for .rules files on stdin/stdout.

    Diagnostics as `fuzzy check` gives them while you type, hover, completion, go to definition and
    formatting as `fuzzy fmt` does. Editors start it themselves (see the README's "Editors").
    """
    from fuzzyrules_cli.lsp_server import serve

    serve()


def register(app: typer.Typer) -> None:
    """Add the `lsp` command to `app`."""
    app.command("lsp")(lsp)

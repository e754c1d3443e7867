"""pygls is the language server's alone: `fuzzy check` starts without it."""

from tests.cli.test_startup import loaded, modules_after


def test_check_does_not_import_the_language_server():
    modules = modules_after("check", "rules/attraction.rules")
    assert loaded(modules, ("pygls", "lsprotocol", "fuzzyrules.editor", "fuzzyrules_cli.lsp_server")) == []

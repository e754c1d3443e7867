"""`fuzzy lsp` driven by pytest-lsp: the real command in a subprocess, over stdio.

One server for the module (each start is a fresh interpreter); every request is bounded by `BOUND`, a
guard against a hang, not a speed budget. The expected values are those of `fuzzy check`, `fuzzy fmt`
and positions worked out by hand.
"""

from __future__ import annotations

import asyncio
import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

import fuzzyrules
from fuzzyrules.dsl.format import format_text
from tests.editor.test_service import PAIR, SENSOR, TEXT

BOUND = 120.0
pytestmark = [pytest.mark.asyncio(loop_scope="module"), pytest.mark.xdist_group("lsp")]
COMMAND = [sys.executable, "-c", "from fuzzyrules_cli.entry import main; main()", "lsp"]


@pytest_lsp.fixture(scope="module", config=ClientServerConfig(server_command=COMMAND))
async def client(lsp_client: LanguageClient):
    params = types.InitializeParams(capabilities=pytest_lsp.client_capabilities("visual-studio-code"))
    await asyncio.wait_for(lsp_client.initialize_session(params), BOUND)
    yield
    await asyncio.wait_for(lsp_client.shutdown_session(), BOUND)


async def _open(client: LanguageClient, path: Path, text: str) -> str:
    """Open `text` as the buffer of `path` (the file need not exist) and wait for its diagnostics."""
    uri = path.as_uri()
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        types.TextDocumentItem(uri=uri, language_id="fuzzyrules", version=1, text=text)))
    await asyncio.wait_for(client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), BOUND)
    return uri


def _pos(text: str, line: int, fragment: str, offset: int = 0) -> types.Position:
    return types.Position(line, text.split("\n")[line].index(fragment) + offset)


async def test_the_diagnostics_of_check_while_typing(client: LanguageClient, tmp_path):
    bad = TEXT.replace("temp is cold", "temp is cld")
    uri = await _open(client, tmp_path / "fan.rules", bad)
    expected = [d for d in fuzzyrules.read_text(bad, str(tmp_path / "fan.rules")).diagnostics]
    got = client.diagnostics[uri]
    assert len(got) == len(expected) == 1 + sum(d.severity == "warning" for d in expected)
    (error,) = [d for d in got if d.severity == types.DiagnosticSeverity.Error]
    assert error.range == types.Range(types.Position(10, 19), types.Position(10, 22))
    assert "'cld'" in error.message and "did you mean 'cold'?" in error.message and error.source == "fuzzy"
    assert error.related_information[0].message == "hint: did you mean 'cold'?"

    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(uri=uri, version=2),
        [types.TextDocumentContentChangeWholeDocument(text=TEXT)]))
    await asyncio.wait_for(client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), BOUND)
    assert list(client.diagnostics[uri]) == []  # fixed: the error is gone


async def test_a_syntax_error_is_reported_where_it_is(client: LanguageClient, tmp_path):
    uri = await _open(client, tmp_path / "broken.rules", "controller c {\n    input x [0, 1] { }\n}\n")
    (d,) = client.diagnostics[uri]
    assert d.severity == types.DiagnosticSeverity.Error and d.range.start.line == 1 and "universe" in d.message


async def test_hover_shows_a_terms_shape_parameters_and_universe(client: LanguageClient, tmp_path):
    uri = await _open(client, tmp_path / "hover.rules", TEXT)
    result = await asyncio.wait_for(client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(uri), _pos(TEXT, 11, "hot"))), BOUND)
    assert result.contents.kind == types.MarkupKind.Markdown
    assert "`hot` of input `temp` in [0, 40] degC" in result.contents.value
    assert "mean = 30, sigma = 5" in result.contents.value
    assert result.range == types.Range(types.Position(11, 19), types.Position(11, 22))


async def test_definition_in_the_file_and_in_a_used_one(client: LanguageClient, tmp_path):
    (tmp_path / "sensor.rules").write_text(SENSOR)
    uri = await _open(client, tmp_path / "pair.rules", PAIR)
    here = await asyncio.wait_for(client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _pos(PAIR, 8, "none"))), BOUND)
    assert here.uri == uri and here.range.start == _pos(PAIR, 4, "none")
    there = await asyncio.wait_for(client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _pos(PAIR, 14, "sensor("))), BOUND)
    assert there.uri == (tmp_path / "sensor.rules").as_uri() and there.range.start == types.Position(0, 11)


async def test_completion_of_terms_while_the_line_does_not_parse(client: LanguageClient, tmp_path):
    uri = await _open(client, tmp_path / "typing.rules", TEXT)
    typing = TEXT.replace("        if temp is hot then speed is fast", "        if temp is ")
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(uri=uri, version=2),
        [types.TextDocumentContentChangeWholeDocument(text=typing)]))
    await asyncio.wait_for(client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), BOUND)
    assert any(d.severity == types.DiagnosticSeverity.Error for d in client.diagnostics[uri])  # it does not parse
    result = await asyncio.wait_for(client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), types.Position(11, len("        if temp is ")))), BOUND)
    labels = [i.label for i in result.items]
    assert labels[:2] == ["cold", "hot"]
    assert result.items[0].kind == types.CompletionItemKind.EnumMember and result.items[0].detail == "triangle(0, 10, 20)"

    shapes = await asyncio.wait_for(client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), types.Position(2, len("        cold = ")))), BOUND)
    triangle = next(i for i in shapes.items if i.label == "triangle")
    assert triangle.insert_text == "triangle(${1:a}, ${2:b}, ${3:c})"
    assert triangle.insert_text_format == types.InsertTextFormat.Snippet


async def test_formatting_is_fmt(client: LanguageClient, tmp_path):
    messy = "controller c {\n  input x in [0,1] {a=ramp(0,1)}\n  output y in [0, 1] { b = 1 }\n" \
            "  rules { if x is a then y is b }\n}"
    uri = await _open(client, tmp_path / "messy.rules", messy)
    options = types.FormattingOptions(tab_size=4, insert_spaces=True)
    (edit,) = await asyncio.wait_for(client.text_document_formatting_async(
        types.DocumentFormattingParams(types.TextDocumentIdentifier(uri), options)), BOUND)
    assert edit.new_text == format_text(messy) and edit.new_text.startswith("controller c {\n    input x in [0, 1] {\n")
    assert edit.range == types.Range(types.Position(0, 0), types.Position(4, 1))
    formatted_uri = await _open(client, tmp_path / "formatted.rules", edit.new_text)
    again = await asyncio.wait_for(client.text_document_formatting_async(
        types.DocumentFormattingParams(types.TextDocumentIdentifier(formatted_uri), options)), BOUND)
    assert list(again) == []  # already in the layout: no edit


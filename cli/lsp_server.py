"""The pygls layer of `fuzzy lsp`: LSP messages in, `fuzzyrules.editor` functions, LSP messages out.

Every computation is in `fuzzyrules.editor` (pure functions of a buffer's text, tested without a server);
this module only converts positions (code points <-> the client's units, UTF-16 by default) and types.
Written for pygls 2.x (`pygls.lsp.server.LanguageServer`, `text_document_publish_diagnostics`).
"""

from __future__ import annotations

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path
from pygls.workspace import TextDocument
from pygls.workspace.position_codec import ServerTextPosition, ServerTextRange

from fuzzyrules import __version__
from fuzzyrules.editor import completion, service

SEVERITY = {"error": types.DiagnosticSeverity.Error, "warning": types.DiagnosticSeverity.Warning,
            "note": types.DiagnosticSeverity.Information}
KIND = {"term": types.CompletionItemKind.EnumMember, "variable": types.CompletionItemKind.Variable,
        "shape": types.CompletionItemKind.Function, "operator": types.CompletionItemKind.Value,
        "keyword": types.CompletionItemKind.Keyword, "controller": types.CompletionItemKind.Class,
        "signal": types.CompletionItemKind.Field}


class RulesServer(LanguageServer):
    """A pygls server that keeps, per open buffer, its last analysis and the last document that parsed
    (completion needs names while the line being typed does not parse)."""

    def __init__(self) -> None:
        super().__init__("fuzzy-lsp", __version__)
        self.analyses: dict[str, service.Analysis] = {}
        self.parsed: dict[str, object] = {}


server = RulesServer()


def _path(uri: str) -> str:
    return to_fs_path(uri) or uri


def _to_client(doc: TextDocument, r: service.Range) -> types.Range:
    return doc.range_to_client_units(ServerTextRange(ServerTextPosition(r.line, r.character),
                                                     ServerTextPosition(r.end_line, r.end_character)))


def _plain(r: service.Range) -> types.Range:
    """A range in another file, whose text the server does not hold (ASCII: code points are UTF-16 units)."""
    return types.Range(types.Position(r.line, r.character), types.Position(r.end_line, r.end_character))


def _from_client(doc: TextDocument, p: types.Position) -> tuple[int, int]:
    server_position = doc.position_from_client_units(p)
    return server_position.line, server_position.character


def _analyze(ls: RulesServer, uri: str) -> service.Analysis:
    doc = ls.workspace.get_text_document(uri)
    analysis = service.analyze(doc.source, _path(uri))
    ls.analyses[uri] = analysis
    if analysis.document is not None:
        ls.parsed[uri] = analysis.document
    diagnostics = []
    for d in analysis.diagnostics:
        related = [types.DiagnosticRelatedInformation(
            types.Location(uri if r.path == analysis.path else from_fs_path(r.path) or r.path,
                           _to_client(doc, r.range) if r.path == analysis.path else _plain(r.range)), r.message)
            for r in d.related]
        diagnostics.append(types.Diagnostic(range=_to_client(doc, d.range), message=d.message,
                                            severity=SEVERITY[d.severity], code=d.code or None, source="fuzzy",
                                            related_information=related or None))
    ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=diagnostics,
                                                                        version=doc.version))
    return analysis


def _current(ls: RulesServer, uri: str) -> service.Analysis:
    return ls.analyses.get(uri) or _analyze(ls, uri)


@server.feature(types.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: RulesServer, params: types.DidOpenTextDocumentParams) -> None:
    _analyze(ls, params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: RulesServer, params: types.DidChangeTextDocumentParams) -> None:
    _analyze(ls, params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: RulesServer, params: types.DidSaveTextDocumentParams) -> None:
    _analyze(ls, params.text_document.uri)  # a used file may have changed on disk


@server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: RulesServer, params: types.DidCloseTextDocumentParams) -> None:
    uri = params.text_document.uri
    ls.analyses.pop(uri, None)
    ls.parsed.pop(uri, None)
    ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=[]))


@server.feature(types.TEXT_DOCUMENT_HOVER)
def hover(ls: RulesServer, params: types.HoverParams) -> types.Hover | None:
    doc = ls.workspace.get_text_document(params.text_document.uri)
    found = service.hover(_current(ls, doc.uri), *_from_client(doc, params.position))
    if found is None:
        return None
    r, text = found
    return types.Hover(types.MarkupContent(types.MarkupKind.Markdown, text), _to_client(doc, r))


@server.feature(types.TEXT_DOCUMENT_DEFINITION)
def definition(ls: RulesServer, params: types.DefinitionParams) -> types.Location | None:
    doc = ls.workspace.get_text_document(params.text_document.uri)
    analysis = _current(ls, doc.uri)
    found = service.definition(analysis, *_from_client(doc, params.position))
    if found is None:
        return None
    path, r = found
    if path == analysis.path:
        return types.Location(doc.uri, _to_client(doc, r))
    return types.Location(from_fs_path(path) or path, _plain(r))


@server.feature(types.TEXT_DOCUMENT_COMPLETION,
                types.CompletionOptions(trigger_characters=[" ", ".", "/", "(", "="]))
def complete(ls: RulesServer, params: types.CompletionParams) -> types.CompletionList:
    doc = ls.workspace.get_text_document(params.text_document.uri)
    line, character = _from_client(doc, params.position)
    items = []
    for c in completion.complete(doc.source, line, character, ls.parsed.get(doc.uri)):
        snippet = c.snippet is not None
        items.append(types.CompletionItem(
            label=c.label, kind=KIND.get(c.kind), detail=c.detail or None,
            insert_text=c.snippet if snippet else None,
            insert_text_format=types.InsertTextFormat.Snippet if snippet else None))
    return types.CompletionList(is_incomplete=False, items=items)


@server.feature(types.TEXT_DOCUMENT_FORMATTING)
def formatting(ls: RulesServer, params: types.DocumentFormattingParams) -> list[types.TextEdit] | None:
    doc = ls.workspace.get_text_document(params.text_document.uri)
    text = doc.source
    new = service.formatted(text, _path(doc.uri))
    if new is None:  # it does not parse: the diagnostics say where
        return None
    if new == text:
        return []
    return [types.TextEdit(_to_client(doc, service.whole(text)), new)]


def serve() -> None:
    """Serve over stdin/stdout until the client says exit."""
    server.start_io()

"""The canonical layout of `.rules` text (`fuzzy fmt`): whitespace changes only, every comment kept.

Layout: four spaces per nesting level and one item per line; single spaces around `=`, `->`, `<-`,
`x`, `+-`, `..`, `is` and binary `+ -`, none inside brackets or around `* /`, `.` and unary signs
(`-pi/2`, `s0.I`, `mm/s`, `x[0.8, 1.2]`); `, ` between list items. In a run of consecutive lines the
`=` of terms and instances, the `+-` of crisp terms, the `fou` of terms and trailing comments line
up; table cells sit in columns 3 wider than the widest entry (at least 6). Tokens, numbers,
expressions and the order of items are kept as written. Blank lines between items are kept (at most
one), none after `{` or before `}`.

The grammar ignores comments, so they are read from the gaps between the tokens of a
`keep_all_tokens` parse: a comment after the last token of an output line trails that line; any other
one becomes a full line before the output line holding the next token.
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass, field
from functools import lru_cache
from itertools import count, pairwise

from lark import Lark, Token, Tree

from fuzzyrules.dsl.parser import parse_text

INDENT = "    "
COMMENT_GAP = 2
"""Spaces before an aligned trailing comment (at least)."""
FOU_GAP = 2
"""Spaces between a term's value and its `fou` (at least)."""
TABLE_GAP, TABLE_MIN = 3, 6
"""A table column is `TABLE_GAP` wider than its widest entry, and at least `TABLE_MIN` wide."""

_COMMENT = re.compile(r"#[^\n]*")
_CELL = re.compile(r"[A-Za-z_]\w*(?:[ \t]*/[ \t]*[A-Za-z_]\w*)*|-|\S+")  # the transformer's cell pattern
_TERM_CELL = re.compile(r"[A-Za-z_]\w*(?:[ \t]*/[ \t]*[A-Za-z_]\w*)*")
_HUG_LEFT = {",", ":", ")", "]"}


@lru_cache(maxsize=1)
def _parser() -> Lark:
    """The `.rules` grammar again, keeping every token (keywords and punctuation) in the tree."""
    return Lark.open_from_package("fuzzyrules.dsl", "grammar.lark", parser="lalr", keep_all_tokens=True,
                                  maybe_placeholders=True)


def format_text(text: str, path: str = "<text>") -> str:
    """`text` in the canonical layout; raises `DslSyntaxError` (located diagnostics) if it does not parse."""
    parse_text(text, path)
    tree = _parser().parse(text)
    layout = _Layout(text)
    layout.items(tree.children, 0)
    layout.attach(_tokens(tree))
    return layout.render()


@dataclass(eq=False)
class _Line:
    """One output line: its parts (aligned by `kind`), the source tokens and lines it came from."""

    depth: int
    parts: tuple[str, ...]
    tokens: list[Token]
    kind: str = "plain"  # plain | term | instance | thead | row | comment
    first: int = 0  # first and last source line, for blank lines
    last: int = 0
    group: int = 0  # the table a row belongs to
    opens: bool = False
    closes: bool = False
    trails: bool = True  # False: a comment after the last token does not trail this line
    comment: str | None = None
    leading: list[tuple[str, int]] = field(default_factory=list)  # own-line comments before it
    hoisted: list[str] = field(default_factory=list)  # comments from inside it, put before it
    blank: bool = False  # a blank line before it
    code: str = ""


def _tokens(node) -> list[Token]:
    """The tokens of a subtree in source order (without recursion: parentheses may nest deeply)."""
    out, stack = [], [node]
    while stack:
        item = stack.pop()
        if isinstance(item, Token):
            out.append(item)
        elif item is not None:
            stack.extend(reversed(item.children))
    return out


def _join(pieces) -> str:
    """Pieces with single spaces, except after `(` `[` and before `,` `:` `)` `]`."""
    out = ""
    for piece in pieces:
        if out and piece not in _HUG_LEFT and out[-1] not in "([":
            out += " "
        out += piece
    return out


def _flat(node) -> str:
    """A subtree on one line, built bottom-up without recursion (expressions and conditions nest deeply)."""
    done: dict[int, str] = {}
    stack = [(node, False)]
    while stack:
        item, expanded = stack.pop()
        if isinstance(item, Token):
            done[id(item)] = str(item)
            continue
        children = [c for c in item.children if c is not None]
        if not expanded:
            stack.append((item, True))
            stack.extend((c, False) for c in reversed(children))
            continue
        done[id(item)] = _render(item.data, [done.pop(id(c)) for c in children])
    return done[id(node)]


def _render(kind: str, parts: list[str]) -> str:
    """One node from its rendered children: expressions as written, spaces only around binary `+ -`."""
    if kind in ("add", "sub"):
        return " ".join(parts)
    if kind in ("mul", "div", "number", "named_constant", "atom", "unit", "signal", "constant_source"):
        return "".join(parts)
    if kind in ("neg", "unary"):
        sign, operand = parts
        return sign + (" " if sign == "+" and operand.startswith("-") else "") + operand  # `+ -1`, not `+-1`
    if kind in ("shape", "call"):
        return parts[0] + _join(parts[1:])
    if kind == "fou_width":
        return f"width x{parts[2]}"
    if kind == "setting":
        return f"{parts[0]} {parts[1]}" + "".join(parts[2:])
    return _join(parts)


def _cell(text: str) -> str:
    """A table cell with the spaces around its `/` removed (the transformer strips them)."""
    return re.sub(r"[ \t]*/[ \t]*", "/", text) if _TERM_CELL.fullmatch(text) else text


class _Layout:
    """The output lines of one file, built from its tree, then given comments, blank lines and alignment."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.lines: list[_Line] = []
        self.tail: list[tuple[str, int]] = []  # comments after the last token
        self.tables = count(1)
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    # ------------------------------------------------------------ building
    def add(self, depth: int, parts, tokens: list[Token], kind: str = "plain", **flags) -> _Line:
        first, last = tokens[0].line, tokens[-1].end_line
        line = _Line(depth, tuple(parts), tokens, kind, first, last, **flags)
        self.lines.append(line)
        return line

    def items(self, nodes, depth: int) -> None:
        for node in nodes:
            if node is None:
                continue
            if isinstance(node, Token):  # an optional comma between terms: it stays with the line before
                self.lines[-1].tokens.append(node)
                self.lines[-1].last = node.end_line
                continue
            handler = getattr(self, f"_{node.data}", None)
            if handler is not None:
                handler(node, depth)
            else:
                self.add(depth, (_flat(node),), _tokens(node))

    def block(self, depth: int, head: str, head_tokens, lbrace: Token, inner, rbrace: Token) -> None:
        inner = [c for c in inner if c is not None]
        if not inner and "#" not in self.text[lbrace.end_pos:rbrace.start_pos]:
            self.add(depth, (f"{head} {{}}",), [*head_tokens, lbrace, rbrace])
            return
        self.add(depth, (f"{head} {{",), [*head_tokens, lbrace], opens=True)
        self.items(inner, depth + 1)
        self.add(depth, ("}",), [rbrace], closes=True)

    def _controller(self, tree: Tree, depth: int) -> None:
        keyword, name, lbrace, *inner, rbrace = tree.children
        self.block(depth, f"{keyword} {name}", [keyword, name], lbrace, inner, rbrace)

    _system = _layer = _controller

    def _rules_block(self, tree: Tree, depth: int) -> None:
        keyword, lbrace, *rules, rbrace = tree.children
        self.block(depth, str(keyword), [keyword], lbrace, rules, rbrace)

    def _input_decl(self, tree: Tree, depth: int) -> None:
        *head, term_block = tree.children
        text, tokens = _join(_flat(c) for c in head if c is not None), [t for c in head for t in _tokens(c)]
        if term_block is None:
            self.add(depth, (text,), tokens)
            return
        lbrace, *terms, rbrace = term_block.children
        self.block(depth, text, tokens, lbrace, terms, rbrace)

    _output_decl = _input_decl

    def _term(self, tree: Tree, depth: int) -> None:
        name, _, value, fou = tree.children
        if value.data == "crisp_pm":
            centre, sign, spread = value.children
            centre, pm = _flat(centre), f" {sign} {_flat(spread)}"
        else:
            centre, pm = _flat(value), ""
        self.add(depth, (str(name), centre, pm, _flat(fou) if fou is not None else ""), _tokens(tree), "term")

    def _instance(self, tree: Tree, depth: int) -> None:
        target, _, *call = tree.children
        self.add(depth, (_flat(target), _flat(Tree("call", call))), _tokens(tree), "instance")

    def _table(self, tree: Tree, depth: int) -> None:
        *head, body = [c for c in tree.children if c is not None]
        text, tokens = _join(_flat(c) for c in head), [t for c in head for t in _tokens(c)]
        physical = str(body)[1:-1].split("\n")
        if all(not line.strip() for line in physical):
            line = self.add(depth, (f"{text} {{}}",), [*tokens, body])
            line.first, line.last = tokens[0].line, body.end_line
            return
        opening = self.add(depth, (f"{text} {{",), [*tokens, body], opens=True, trails=False)
        opening.last = body.line
        group, header = next(self.tables), True
        for offset, raw in enumerate(physical):
            code, hash_, rest = raw.partition("#")
            comment = f"#{rest}".rstrip() if hash_ else None
            cells = [m.group() for m in _CELL.finditer(code)]
            where = body.line + offset
            if cells:
                if not header:
                    cells = [cells[0], *map(_cell, cells[1:])]
                kind, header = ("thead" if header else "row"), False
                row = _Line(depth + 1, tuple(cells), [], kind, where, where, group, comment=comment)
                self.lines.append(row)
            elif comment is not None and offset == 0:
                opening.comment = comment
            elif comment is not None:
                self.lines.append(_Line(depth + 1, (comment,), [], "comment", where, where))
        closing = self.add(depth, ("}",), [body], closes=True)
        closing.first = closing.last = body.end_line

    # ------------------------------------------------------------ comments
    def attach(self, tokens: list[Token]) -> None:
        """Give every comment in the gaps between `tokens` to the line it trails or precedes."""
        owner: dict[int, _Line] = {}
        for line in self.lines:
            for token in line.tokens:
                owner.setdefault(id(token), line)
        ends: dict[int, _Line] = {}
        for line in (line for line in self.lines if line.tokens and line.trails):
            for token in reversed(line.tokens):  # the last token, or the one before the optional commas
                ends[id(token)] = line
                if str(token) != ",":
                    break
        previous = None
        for token in [*tokens, None]:
            start = previous.end_pos if previous is not None else 0
            stop = token.start_pos if token is not None else len(self.text)
            for m in _COMMENT.finditer(self.text, start, stop):
                where = bisect_right(self.starts, m.start())  # its line number
                self.place(m.group().rstrip(), where, previous, token, owner, ends)
            previous = token

    def place(self, comment: str, where: int, previous, following, owner, ends) -> None:
        trailed = ends.get(id(previous)) if previous is not None else None
        if trailed is not None and previous.end_line == where and trailed.comment is None:
            trailed.comment = comment
        elif following is None:
            self.tail.append((comment, where))
        else:
            line = owner[id(following)]
            if line.tokens[0] is following:
                line.leading.append((comment, where))
            else:
                line.hoisted.append(comment)

    # ------------------------------------------------------------ rendering
    def elements(self) -> list[_Line]:
        """Code and comment lines in output order, each knowing whether a blank line precedes it."""
        out: list[_Line] = []
        for line in self.lines:
            depth = line.depth + 1 if line.closes else line.depth
            out += [_Line(depth, (c,), [], "comment", n, n) for c, n in line.leading]
            out += [_Line(line.depth, (c,), [], "comment", line.first, line.first) for c in line.hoisted]
            out.append(line)
        out += [_Line(0, (c,), [], "comment", n, n) for c, n in self.tail]
        for before, line in pairwise(out):
            line.blank = not before.opens and not line.closes and line.first - before.last >= 2
        return out

    def render(self) -> str:
        out = self.elements()
        for kind, align in (("term", _align_terms), ("instance", _align_instances)):
            for run in _runs(out, kind):
                align(run)
        for group in {line.group for line in out if line.group}:
            _align_table([line for line in out if line.group == group])
        for line in out:
            if line.kind in ("plain", "comment"):
                line.code = line.parts[0]
            line.code = INDENT * line.depth + line.code
        _align_comments(out)
        return "".join(("\n" if line.blank else "") + line.code + "\n" for line in out)


def _runs(lines: list[_Line], kind: str):
    """Maximal runs of `kind` lines not parted by a blank line or another kind of code line."""
    run: list[_Line] = []
    for line in lines:
        if line.blank or line.kind not in (kind, "comment"):
            if run:
                yield run
            run = []
        if line.kind == kind:
            run.append(line)
    if run:
        yield run


def _align_terms(run: list[_Line]) -> None:
    name_width = max(len(line.parts[0]) for line in run)
    centre_width = max((len(line.parts[1]) for line in run if line.parts[2]), default=0)
    values = [(line.parts[1].rjust(centre_width) if line.parts[2] else line.parts[1]) + line.parts[2]
              for line in run]
    fou_at = max((len(v) for v, line in zip(values, run, strict=True) if line.parts[3]), default=0) + FOU_GAP
    for value, line in zip(values, run, strict=True):
        name, fou = line.parts[0].ljust(name_width), line.parts[3]
        line.code = f"{name} = {value.ljust(fou_at)}{fou}" if fou else f"{name} = {value}"


def _align_instances(run: list[_Line]) -> None:
    width = max(len(line.parts[0]) for line in run)
    for line in run:
        line.code = f"{line.parts[0].ljust(width)} = {line.parts[1]}"


def _align_table(rows: list[_Line]) -> None:
    labels = [line.parts[0] for line in rows if line.kind == "row"]
    cells = [c for line in rows for c in (line.parts if line.kind == "thead" else line.parts[1:])]
    label_width = max([TABLE_MIN, *(len(s) + TABLE_GAP for s in labels)])
    cell_width = max([TABLE_MIN, *(len(s) + TABLE_GAP for s in cells)])
    for line in rows:
        label, data = ("", line.parts) if line.kind == "thead" else (line.parts[0], line.parts[1:])
        line.code = (label.ljust(label_width) + "".join(c.ljust(cell_width) for c in data)).rstrip()


def _align_comments(lines: list[_Line]) -> None:
    """Trailing comments of consecutive lines of one depth share a column, `COMMENT_GAP` after the longest."""
    run: list[_Line] = []
    for line in [*lines, None]:
        if line is None or line.comment is None or line.blank or (run and line.depth != run[0].depth):
            at = max((len(r.code) for r in run), default=0) + COMMENT_GAP
            for r in run:
                r.code = r.code.ljust(at) + r.comment
            run = []
        if line is not None and line.comment is not None:
            run.append(line)

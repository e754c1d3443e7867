"""FLL text as `key: value` lines grouped into sections, and the values those lines hold.

`Source` is the reader's lowest layer: it splits the text into located lines (`#` ends a line's
code, as in fuzzylite), groups them into sections by engine, and reads numbers, booleans and norm names,
reporting every problem at its line and column.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from fuzzyrules.errors import Span
from fuzzyrules.interop.reading import TextReader, unknown_name
from fuzzyrules.suggest import did_you_mean

KEYS = {
    "Engine": ("description",),
    "InputVariable": ("description", "enabled", "range", "lock-range", "term"),
    "OutputVariable": ("description", "enabled", "range", "lock-range", "aggregation", "defuzzifier",
                       "default", "lock-previous", "term"),
    "RuleBlock": ("description", "enabled", "conjunction", "disjunction", "implication", "activation", "rule"),
}
"""The keys each section takes."""


@dataclass
class Line:
    """One `key: value` line: 1-based line number, the columns of key and value."""

    number: int
    key: str
    value: str
    key_column: int
    value_column: int

    def words(self) -> list[tuple[str, int]]:
        """The value's whitespace-separated words with their columns."""
        return [(m.group(), self.value_column + m.start()) for m in re.finditer(r"\S+", self.value)]


@dataclass
class Section:
    kind: str  # Engine | InputVariable | OutputVariable | RuleBlock
    head: Line
    lines: list[Line] = field(default_factory=list)



@dataclass
class Token:
    """One word of a rule, with its 1-based line and column."""

    text: str
    line: int
    column: int


class Source(TextReader):
    """One `.fll` text as lines and sections; problems collect in `self.out`, descriptions in
    `self.comments` (for `emit_document`)."""

    def __init__(self, text: str, path: str) -> None:
        super().__init__(text, path)
        self.comments: dict[tuple, str] = {}

    def line_span(self, line: Line) -> Span:
        return Span(self.path, line.number, line.key_column, line.number,
                    line.value_column + len(line.value))

    def value_span(self, line: Line) -> Span:
        return self.at(line.number, line.value_column, len(line.value) or 1)

    def lines(self) -> list[Line]:
        out = []
        for number_, raw in enumerate(self.text.split("\n"), start=1):
            code = raw.rstrip("\r").split("#", 1)[0]  # fuzzylite drops everything after '#'
            if not code.strip():
                continue
            key_column = len(code) - len(code.lstrip()) + 1
            key, colon, value = code.strip().partition(":")
            if not colon:
                self.err(f"expected 'key: value', but found '{code.strip()}'", self.at(number_, key_column,
                         len(code.strip())), "every FLL line is 'key: value', e.g. 'range: 0 1'", "fll-syntax")
                continue
            after = code.index(":", key_column - 1) + 1
            value_column = after + (len(code[after:]) - len(code[after:].lstrip())) + 1
            out.append(Line(number_, key.strip(), value.strip(), key_column, value_column))
        return out

    def sections(self, lines: list[Line]) -> list[list[Section]]:
        """The sections grouped by engine (a new `Engine:` line starts the next one)."""
        engines: list[list[Section]] = []
        current: Section | None = None
        for line in lines:
            if line.key in KEYS:
                current = Section(line.key, line)
                if line.key == "Engine" or not engines:
                    engines.append([])
                engines[-1].append(current)
            elif current is None:
                self.err(f"'{line.key}' comes before any section", self.line_span(line),
                         "an FLL file starts with 'Engine: NAME'", "fll-syntax")
            elif line.key not in KEYS[current.kind]:
                known = KEYS[current.kind]
                self.err(f"'{line.key}' is not a key of {current.kind} (known: {', '.join(known)})",
                         self.at(line.number, line.key_column, len(line.key)), did_you_mean(line.key, known),
                         "fll-key")
            else:
                current.lines.append(line)
        return engines

    def single(self, section: Section) -> dict[str, Line]:
        """The section's keys other than `term` / `rule`; a repeated key is a warning, the last one counts."""
        out: dict[str, Line] = {}
        for line in section.lines:
            if line.key in ("term", "rule"):
                continue
            if line.key in out:
                self.warn(f"'{line.key}' is given twice in {section.kind} '{section.head.value}'; the last one "
                          f"counts (as in fuzzylite)", self.line_span(line), f"first given at line "
                          f"{out[line.key].number}", "fll-duplicate")
            out[line.key] = line
        return out

    # ------------------------------------------------------------ values
    def number(self, text: str, line: int, column: int, what: str) -> float | None:
        try:
            return float(text)
        except ValueError:
            self.err(f"{what} must be a number, got '{text}'", self.at(line, column, len(text)), code="fll-number")
            return None

    def boolean(self, line: Line | None, default: bool) -> bool:
        if line is None:
            return default
        if line.value in ("true", "false"):
            return line.value == "true"
        self.err(f"'{line.key}' must be true or false, got '{line.value}'", self.value_span(line), code="fll-value")
        return default

    def norm(self, line: Line | None, table: dict[str, str], what: str) -> str | None:
        """A t-norm or s-norm name (None for `none` or absent)."""
        if line is None or line.value in ("", "none"):
            return None
        if line.value not in table:
            self.out.append(unknown_name(what, line.value, table, self.value_span(line), "fll-name", more=", none"))
            return None
        return table[line.value]

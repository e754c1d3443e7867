"""A `.fis` text as `[Section]`s of `Key=value` lines, `MFk=` lines and rule lines, and the values they hold.

`Source` is the reader's lowest layer: it groups the lines into sections and reads quoted texts, vectors
and method names, reporting every problem at its line and column.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from fuzzyrules.errors import Span, error, warning
from fuzzyrules.interop.reading import TextReader, unknown_name

SECTION = re.compile(r"\s*\[\s*(System|Input|Output|Rules)\s*(\d*)\s*\]\s*$", re.IGNORECASE)
KEY = re.compile(r"\s*([A-Za-z]\w*)\s*=\s*(.*?)\s*$")
MF = re.compile(r"\s*MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*(.*?)\s*$")
RULE = re.compile(r"\s*([^,(:]*?)\s*,\s*([^(:]*?)\s*\(\s*([^)]*?)\s*\)\s*:\s*(\S+)\s*$")
NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\Z")


@dataclass
class Value:
    text: str
    span: Span


@dataclass
class Section:
    kind: str  # system | input | output | rules
    index: int
    span: Span
    keys: dict[str, Value] = field(default_factory=dict)
    mfs: list[tuple[int, str, str, list[float], Span, Span]] = field(default_factory=list)
    lines: list[tuple[str, int]] = field(default_factory=list)  # rule lines: text, line number


class Source(TextReader):
    """One `.fis` text as sections; every problem goes to `self.out`."""

    def __init__(self, text: str, path: str) -> None:
        super().__init__(text, path)
        self.input_names: list[str] = []  # for the factors of Sugeno linear outputs

    def sections(self) -> list[Section]:
        found: list[Section] = []
        for n, raw in enumerate(self.text.splitlines(), start=1):
            line = raw.rstrip()
            if not line.strip() or line.lstrip().startswith(("%", "#")):
                continue
            m = SECTION.match(line)
            if m:
                kind, index = m.group(1).lower(), int(m.group(2) or 0)
                found.append(Section(kind, index, self.at(n, m.start(1), len(line.strip()))))
                continue
            if not found:
                self.out.append(error("text before the [System] section", self.at(n, 1, len(line)),
                                      "a .fis file starts with [System]", "import-syntax"))
                continue
            section = found[-1]
            if section.kind == "rules":
                section.lines.append((line, n))
                continue
            m = MF.match(line)
            if m:
                params = self.numbers(m.group(4), n, m.start(4) + 1)
                if m.group(5):
                    self.out.append(warning(f"text after the parameters of MF{m.group(1)} is ignored",
                                            self.at(n, m.start(5) + 1, len(m.group(5))), code="import-ignored"))
                section.mfs.append((int(m.group(1)), m.group(2), m.group(3), params,
                                    self.at(n, m.start(2), len(m.group(2)) + 2),
                                    self.at(n, m.start(3), m.end(4) - m.start(3) + 1)))
                continue
            m = KEY.match(line)
            if m:
                section.keys[m.group(1).lower()] = Value(m.group(2), self.at(n, m.start(2) + 1, len(m.group(2))))
                continue
            self.out.append(error(f"cannot read this line of [{section.kind.title()}]", self.at(n, 1, len(line)),
                                  "write KEY=VALUE or MFk='name':'type',[params]", "import-syntax"))
        return found

    def numbers(self, text: str, line: int, column: int) -> list[float]:
        out = []
        for m in re.finditer(r"[^\s,;]+", text):
            if NUMBER.match(m.group()):
                out.append(float(m.group()))
            else:
                self.out.append(error(f"expected a number, but found '{m.group()}'",
                                      self.at(line, column + m.start(), len(m.group())), code="import-syntax"))
                out.append(math.nan)
        return out

    def string(self, section: Section, key: str, default: str | None = None) -> str | None:
        v = section.keys.get(key.lower())
        if v is None:
            if default is None:
                self.out.append(error(f"[{section.kind.title()}] has no {key}", section.span,
                                      f"add {key}='...'", "import-missing"))
            return default
        text = v.text
        if len(text) >= 2 and text[0] == text[-1] == "'":
            return text[1:-1]
        self.out.append(error(f"{key} must be a quoted text such as '{text}'", v.span, code="import-syntax"))
        return text

    def vector(self, section: Section, key: str, size: int) -> list[float] | None:
        v = section.keys.get(key.lower())
        if v is None:
            self.out.append(error(f"[{section.kind.title()}{section.index or ''}] has no {key}", section.span,
                                  f"add {key}=[lo hi]", "import-missing"))
            return None
        m = re.fullmatch(r"\[(.*)\]", v.text)
        if not m:
            self.out.append(error(f"{key} must be written [lo hi], got {v.text}", v.span, code="import-syntax"))
            return None
        values = self.numbers(m.group(1), v.span.line, v.span.column + 1)
        if len(values) != size:
            self.out.append(error(f"{key} needs {size} numbers, got {len(values)}", v.span, code="import-syntax"))
            return None
        return values if all(math.isfinite(x) for x in values) else None

    def method(self, system: Section, key: str, table: dict[str, str], default: str) -> tuple[str, str]:
        """(MATLAB name, our name) of one operator line; unknown names are reported."""
        name = self.string(system, key, default) or default
        if name not in table:
            self.out.append(unknown_name(key, name, table, system.keys[key.lower()].span, "import-unknown",
                                    hint="custom MATLAB functions cannot be imported"))
            return name, table[default]
        return name, table[name]

    def count(self, system: Section, key: str, found: int, what: str) -> None:
        v = system.keys.get(key.lower())
        if v is not None and v.text.strip() != str(found):
            self.out.append(warning(f"{key}={v.text} but the file has {found} {what}", v.span,
                                    "the file's contents are imported", "import-count"))


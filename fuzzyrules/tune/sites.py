"""The tunable numbers of a `.rules` file: one `Site` per number, named by path, with its source position.

A path is `controller.variable.term.parameter`: a shape's parameter by its name (`triangle` a, b, c;
`gaussian` mean, sigma; ...), `fou.lo` / `fou.hi` of a footprint interval (`fou sigma|mean|width [lo, hi]`),
`value` / `spread` of a crisp consequent `c +- d`, `lo` / `hi` of `[lo, hi]`. Variables declared together
(`output VR, VL in ... { ... }`) share their terms' numbers: each number is one site with several paths.

Positions come from a parse that keeps every token (lark's start_pos / end_pos on tokens), so an argument
such as `-pi/2` is replaced whole, sign included.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from lark import Lark, Token, Tree

LOCATION = {
    "triangle": ("a", "b", "c"), "trapezoid": ("a", "b", "c", "d"), "gaussian": ("mean",),
    "gaussian2": ("mean1", "mean2"), "bell": ("center",), "sigmoid": ("inflection",), "zshape": ("a", "b"),
    "sshape": ("a", "b"), "pishape": ("a", "b", "c", "d"), "rectangle": ("a", "b"), "ramp": ("start", "end"),
    "spike": ("center",), "cosine": ("center",), "concave": ("inflection", "end"), "arc": ("start", "end"),
    "semi_ellipse": ("start", "end"), "constant": ("value",),
}
"""Parameters that place a term on its universe (the `centres` group moves them together, order kept)."""
WIDTH = {
    "gaussian": ("sigma",), "gaussian2": ("sigma1", "sigma2"), "bell": ("width",), "spike": ("width",),
    "cosine": ("width",),
}
"""Parameters that set a term's width (the `widths` group scales them, staying positive)."""


@dataclass(frozen=True)
class Site:
    """One number of the file.

    Attributes:
        paths: its names (several when variables are declared together), the first is canonical.
        controller, variables, term, param: where it is; `param` as in the paths.
        shape: the term's shape kind (`constant` for crisp terms); fou: the footprint's kind or None.
        universe: (lo, hi) of the variable.
        start, end: character offsets of its text; text: that text; value: its value.
    """

    paths: tuple[str, ...]
    controller: str
    variables: tuple[str, ...]
    term: str
    param: str
    shape: str
    fou: str | None
    universe: tuple[float, float]
    start: int
    end: int
    text: str
    value: float

    @property
    def path(self) -> str:
        """The canonical path."""
        return self.paths[0]

    @property
    def category(self) -> str:
        """`location`, `width`, `fou` (a footprint bound or a crisp spread) or `other`."""
        if self.param in ("fou.lo", "fou.hi", "spread") or (self.shape == "interval" and self.param in ("lo", "hi")):
            return "fou"
        if self.param in LOCATION.get(self.shape, ()):
            return "location"
        if self.param in WIDTH.get(self.shape, ()):
            return "width"
        return "other"


@lru_cache(maxsize=1)
def _parser() -> Lark:
    """The `.rules` grammar keeping every token, so that an argument's first and last tokens give its extent."""
    return Lark.open_from_package("fuzzyrules.dsl", "grammar.lark", parser="lalr", keep_all_tokens=True,
                                  maybe_placeholders=True)


def _tokens(node) -> list[Token]:
    if isinstance(node, Token):
        return [node]
    return [t for t in node.scan_values(lambda v: isinstance(v, Token))] if isinstance(node, Tree) else []


def _extent(node) -> tuple[int, int]:
    tokens = _tokens(node)
    return tokens[0].start_pos, tokens[-1].end_pos


def _names(name_list: Tree) -> tuple[str, ...]:
    """The variables of `input a, b` / `output s0..s5` (a range expands as the transformer does)."""
    import re

    out: list[str] = []
    for item in name_list.children:
        if isinstance(item, Token):
            if item.type == "NAME":
                out.append(str(item))
            continue
        if item.data == "name_range":
            first, last = (str(t) for t in item.children if isinstance(t, Token) and t.type == "NAME")
            m1, m2 = re.fullmatch(r"(.*?)(\d+)", first), re.fullmatch(r"(.*?)(\d+)", last)
            if m1 and m2 and m1[1] == m2[1]:
                out += [f"{m1[1]}{i}" for i in range(int(m1[2]), int(m2[2]) + 1)]
    return tuple(out)


def _children(tree: Tree, data: str | None = None) -> list[Tree]:
    return [c for c in tree.children if isinstance(c, Tree) and (data is None or c.data == data)]


def _exprs(tree: Tree) -> list:
    """The expression children of a node (punctuation and keywords dropped)."""
    return [c for c in tree.children if isinstance(c, Tree) or (isinstance(c, Token) and c.type == "NUMBER")]


def _raw(text: str) -> list[tuple[str, tuple[str, ...], str, str, str, str | None, int, int]]:
    """(controller, variables, term, param, shape, fou, start, end) of every number of every term."""
    out = []
    for controller in _parser().parse(text).find_data("controller"):
        cname = str(next(t for t in controller.children if isinstance(t, Token) and t.type == "NAME"))
        for decl in (*controller.find_data("input_decl"), *controller.find_data("output_decl")):
            names = _names(_children(decl, "name_list")[0])
            for block in _children(decl, "term_block"):
                for term in _children(block, "term"):
                    out += _term_sites(cname, names, term)
    return out


def _term_sites(cname: str, names: tuple[str, ...], term: Tree) -> list:
    from fuzzyrules.model import terms as mt

    tname = str(term.children[0])
    value = next(c for c in term.children[1:] if isinstance(c, Tree))
    fou = next((c for c in _children(term, "fou")), None)
    found = []

    def add(param, shape, fou_kind, node):
        found.append((cname, names, tname, param, shape, fou_kind, *_extent(node)))

    if value.data == "shape":
        kind = str(value.children[0])
        cls = mt.MEMBERSHIP_SHAPES.get(kind)
        if cls is not None and kind != "discrete":
            positional = mt.positional_params(cls)
            args = [c for c in value.children[1:] if isinstance(c, Tree) or
                    (isinstance(c, Token) and c.type == "NUMBER")]
            for i, arg in enumerate(args):
                if isinstance(arg, Tree) and arg.data == "keyword_arg":
                    add(str(arg.children[0]), kind, None, arg.children[-1])
                elif isinstance(arg, Tree) and arg.data in ("string_arg", "point_arg"):
                    continue
                elif i < len(positional):
                    add(positional[i], kind, None, arg)
        shape = kind
    elif value.data == "crisp":
        add("value", "constant", None, _exprs(value)[0])
        shape = "constant"
    elif value.data == "crisp_pm":
        centre, _, spread = value.children
        add("value", "constant", "interval", centre)
        add("spread", "constant", "interval", spread)
        shape = "constant"
    else:  # crisp_interval
        lo, hi = _exprs(value)
        add("lo", "interval", "interval", lo)
        add("hi", "interval", "interval", hi)
        shape = "interval"
    if fou is not None:
        spec = _children(fou)[0]
        kind = spec.data.removeprefix("fou_")
        interval = next(iter(_children(spec, "interval")), None)
        if kind in ("sigma", "mean", "width") and interval is not None:
            lo, hi = _exprs(interval)
            found.append((cname, names, tname, "fou.lo", shape, kind, *_extent(lo)))
            found.append((cname, names, tname, "fou.hi", shape, kind, *_extent(hi)))
    return found


def _value(document, controller: str, variable: str, term: str, param: str) -> tuple[float, tuple[float, float]]:
    """The site's value from the built model (so expressions such as `pi/3` are evaluated as the compiler does)."""
    entity = document.find(controller)
    var = next(v for v in (*entity.inputs, *entity.outputs) if v.name == variable)
    t = next(t for t in var.terms if t.name == term)
    universe = (var.lo, var.hi)
    if param in ("fou.lo", "fou.hi"):
        return getattr(t.fou, param[4:]), universe
    if param == "spread":
        return (t.fou.hi - t.fou.lo) / 2, universe
    if t.shape.kind == "constant" and param in ("lo", "hi"):
        return getattr(t.fou, param), universe
    return getattr(t.shape, param), universe


def find_sites(text: str, document) -> list[Site]:
    """Every tunable number of `text` (whose model is `document`, built without errors), in file order."""
    sites = []
    for controller, names, term, param, shape, fou, start, end in _raw(text):
        value, universe = _value(document, controller, names[0], term, param)
        try:  # a plain number is its own value (a spread read back from [c - d, c + d] may be off in the last bit)
            value = float(text[start:end])
        except ValueError:  # an expression (`pi/2`): as the model evaluated it
            pass
        paths = tuple(f"{controller}.{v}.{term}.{param}" for v in names)
        sites.append(Site(paths, controller, names, term, param, shape, fou, universe, start, end,
                          text[start:end], float(value)))
    return sites

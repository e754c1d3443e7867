"""A tuning problem: the file, its numbers (`sites`), the spec's blocks of free coordinates (`params`), and the
map from coordinates to candidate texts (`rewrite`)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from fuzzyrules.errors import Diagnostic, ModelError
from fuzzyrules.tune import params
from fuzzyrules.tune.rewrite import is_formatted, quantise, rewrite
from fuzzyrules.tune.sites import Site, find_sites
from fuzzyrules.tune import spec as specs
from fuzzyrules.tune.spec import SECTIONS, TuneSpec, TuneSpecError, located

CATEGORY = {"centres": "location", "widths": "width", "fous": "fou"}


@dataclass
class Problem:
    """What is tuned: `blocks` of coordinates writing `sites` of the file `text` (read from `path`)."""

    path: str
    text: str
    document: object
    sites: list[Site]
    blocks: list[params.Block]
    strict: bool = True
    """Candidates must pass `fuzzy check --strict` (the start file does): warnings reject them too."""

    @property
    def size(self) -> int:
        return sum(b.size for b in self.blocks)

    @property
    def bounds(self) -> np.ndarray:
        """(n, 2) box of the coordinates."""
        return np.column_stack([np.concatenate([b.lo for b in self.blocks]),
                                np.concatenate([b.hi for b in self.blocks])])

    @property
    def start(self) -> np.ndarray:
        """The coordinates of the file as written."""
        return np.concatenate([b.start for b in self.blocks])

    @property
    def names(self) -> list[str]:
        return [n for b in self.blocks for n in b.names]

    @property
    def tuned(self) -> list[int]:
        """The sites some block writes, in file order."""
        return sorted({i for b in self.blocks for i in b.sites})

    def values(self, z: np.ndarray) -> dict[int, float]:
        """Site index -> value for coordinates z (footprints last: they spread around their pivots), each as
        the tuned file writes it (`quantise`)."""
        z = np.asarray(z, dtype=float)
        out: dict[int, float] = {}
        order = sorted(range(len(self.blocks)), key=lambda k: isinstance(self.blocks[k], params.Footprints))
        offsets = np.cumsum([0] + [b.size for b in self.blocks])
        for k in order:
            block = self.blocks[k]
            block.apply(z[offsets[k]:offsets[k + 1]], out, self.sites)
        return {i: (self.sites[i].value if _same(self.sites[i], v) else quantise(v)) for i, v in out.items()}

    @cached_property
    def formatted(self) -> bool:
        """Whether the input file is in `fuzzy fmt`'s layout (the tuned file then is too)."""
        return is_formatted(self.text, self.path)

    def render(self, values: dict[int, float], header: str | None = None, *, final: bool = False) -> str:
        """The file with these values; `final`: in the input's layout (candidates skip the formatter, which
        changes whitespace only)."""
        return rewrite(self.text, self.sites, values, path=self.path, header=header,
                       layout=final and self.formatted)

    def parameters(self, values: dict[int, float]) -> dict[str, float]:
        """Path -> value of every tuned site."""
        return {self.sites[i].path: values.get(i, self.sites[i].value) for i in self.tuned}


def _same(site: Site, v: float) -> bool:
    return abs(v - site.value) <= 1e-12 * max(1.0, abs(site.value))


def _select(spec: TuneSpec, document, sites: list[Site], section: str, k: int, entry) -> list[tuple[int, Site]]:
    controller = entry.controller or spec.controller
    loc = (section, k)
    entity = document.local(controller)
    if entity is None or entity.kind != "controller":
        known = ", ".join(c.name for c in document.controllers)
        raise params.SpecProblem((*loc, "controller") if entry.controller else ("controller",),
                                 f"no controller '{controller}' in {document.path} (known: {known})",
                                 "name the controller whose terms are tuned: controller = \"...\" in the entry")
    variables = {v.name: v for v in (*entity.inputs, *entity.outputs)}
    for j, name in enumerate(entry.variables):
        if name not in variables:
            raise params.SpecProblem((*loc, "variables", j), f"no variable '{name}' in controller '{controller}' "
                                                             f"(known: {', '.join(variables)})")
    for j, name in enumerate(entry.terms or ()):
        if not any(t.name == name for v in entry.variables for t in variables[v].terms):
            raise params.SpecProblem((*loc, "terms", j), f"no term '{name}' in {', '.join(entry.variables)}")
    chosen = [(i, s) for i, s in enumerate(sites) if s.controller == controller
              and set(s.variables) & set(entry.variables) and (entry.terms is None or s.term in entry.terms)
              and s.category == CATEGORY[section]]
    if not chosen:
        what = {"centres": "locations", "widths": "widths (gaussian sigma, bell width, ...)",
                "fous": "footprints ([lo, hi] or c +- d)"}[section]
        raise params.SpecProblem(loc, f"no {what} to tune in {', '.join(entry.variables)}")
    return chosen


def _label(section: str, entry) -> str:
    return f"{section}({', '.join(entry.variables)}{': ' + ', '.join(entry.terms) if entry.terms else ''})"


def loads_spec(text: str, path: str = "<spec>") -> TuneSpec:
    """`spec.loads_spec`, the problems of the entries given well reported with the schema's (`build`)."""
    return specs.loads_spec(text, path, build)


def load_spec(path) -> tuple[TuneSpec, str]:
    """`spec.load_spec`, with the entries given well realised as `loads_spec` does."""
    return specs.load_spec(path, build)


def build(spec: TuneSpec, spec_text: str) -> Problem:
    """The problem of `spec`; raises `TuneSpecError` with every problem of the spec located, or the rules
    file's own errors (`ModelError`)."""
    import fuzzyrules

    path = spec.rules_path()
    loaded = fuzzyrules.read(path)
    if not loaded.ok:
        if loaded.document is None and not loaded.sources:
            hint = "relative to the spec's folder, or the name of a shipped controller (fuzzy scenario --list)"
            raise TuneSpecError([located(spec_text, spec.source, ("rules",), d.message, hint)
                                 for d in loaded.diagnostics], {spec.source: spec_text})
        raise ModelError(loaded.diagnostics, loaded.sources)
    text, document = loaded.sources[str(path)], loaded.document
    sites = find_sites(text, document)
    problems: list[Diagnostic] = []
    if document.find(spec.controller) is None:
        problems.append(located(spec_text, spec.source, ("controller",),
                                f"no controller or system '{spec.controller}' in {path} "
                                f"(known: {', '.join(document.visible_names())})"))
    blocks: list[params.Block] = []
    claimed: dict[int, str] = {}
    by_path = {p: i for i, s in enumerate(sites) for p in s.paths}
    for section in SECTIONS:
        for k, entry in enumerate(getattr(spec, section)):
            try:
                block = _block(spec, document, sites, by_path, section, k, entry)
            except params.SpecProblem as e:
                problems.append(located(spec_text, spec.source, e.loc, e.message, e.hint))
                continue
            twice = [i for i in block.sites if i in claimed]
            if twice:
                problems.append(located(spec_text, spec.source, (section, k),
                                        f"{sites[twice[0]].path} is already tuned by {claimed[twice[0]]}",
                                        "each number may be tuned by one entry only"))
                continue
            claimed.update({i: block.label for i in block.sites})
            blocks.append(block)
    if problems:
        raise TuneSpecError(problems, {spec.source: spec_text})
    strict = not any(d.severity == "warning" for d in loaded.diagnostics)
    return Problem(str(path), text, document, sites, blocks, strict)


def _block(spec, document, sites, by_path, section, k, entry) -> params.Block:
    loc = (section, k)
    if section == "param":
        full = entry.path if entry.path in by_path else f"{spec.controller}.{entry.path}"
        if full not in by_path:
            prefix = ".".join(full.split(".")[:3])
            near = [p for p in by_path if p.startswith(prefix + ".")]
            raise params.SpecProblem((*loc, "path"), f"no number '{entry.path}' in {document.path}",
                                     f"known here: {', '.join(near)}" if near else
                                     "a path is controller.variable.term.parameter (e.g. tipper.tip.cheap.b)")
        i = by_path[full]
        return params.Param(f"param({full})", loc, i, sites[i], entry.bounds)
    chosen = _select(spec, document, sites, section, k, entry)
    label = _label(section, entry)
    if section == "centres":
        return params.Centres(label, loc, chosen, entry.mirror)
    if section == "widths":
        return params.Widths(label, loc, chosen, entry.bounds, entry.tie)
    return params.Footprints(label, loc, chosen, sites, entry.max, entry.symmetric, entry.tie)

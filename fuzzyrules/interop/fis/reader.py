"""`read_fis`: a `.fis` text -> our model, every problem located in the `.fis`.

The reader is the sum of `sections.Source` (sections and values), `variables.VariableReading` and
`rules.RuleReading`; this module reads `[System]` and assembles the controller.
"""

from __future__ import annotations

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.interop.common import Namer
from fuzzyrules.interop.fis.names import DEFUZZIFIERS, MATLAB_RESOLUTION, S_NORMS, SUGENO_DEFUZZIFIERS, T_NORMS
from fuzzyrules.interop.fis.rules import RuleReading
from fuzzyrules.interop.fis.sections import Section, Source
from fuzzyrules.interop.fis.variables import VariableReading
from fuzzyrules.interop.reading import read_guarded
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import Controller, DefaultValue, NoFireDefault, Settings
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import RulesBlock


class Reader(Source, VariableReading, RuleReading):
    """One pass over one `.fis` text; every problem goes to `self.out`."""

    def document(self) -> Document | None:
        sections = self.sections()
        systems = [s for s in sections if s.kind == "system"]
        if not systems:
            self.out.append(error("no [System] section: this is not a .fis file", Span.point(self.path, 1, 1),
                                  "a .fis file starts with [System]", "import-syntax"))
            return None
        system = systems[0]
        for extra in systems[1:]:
            self.out.append(error("a second [System] section", extra.span, code="import-syntax"))
        name = self.string(system, "Name", "fis") or "fis"
        kind = (self.string(system, "Type", "mamdani") or "mamdani").lower()
        if kind not in ("mamdani", "sugeno"):
            self.out.append(error(f"unknown Type '{kind}' (known: mamdani, sugeno)", system.keys["type"].span,
                                  code="import-unknown"))
            kind = "mamdani"
        sugeno = kind == "sugeno"
        settings = self.settings(system, sugeno)

        names = Namer("variable", self.out)
        inputs = self.variables(sections, "input", names, sugeno)
        outputs = self.variables(sections, "output", names, sugeno)
        self.count(system, "NumInputs", len(inputs), "[Input] sections")
        self.count(system, "NumOutputs", len(outputs), "[Output] sections")
        rules_sections = [s for s in sections if s.kind == "rules"]
        rules = self.rules(rules_sections[0], inputs, outputs) if rules_sections else []
        if not rules_sections:
            self.out.append(warning("no [Rules] section", system.span, code="import-missing"))
        self.count(system, "NumRules", len(rules), "rules in [Rules]")

        defaults = tuple(DefaultValue(variable=Ref(name=v.name), value=(v.lo + v.hi) / 2, span=v.span)
                         for v in outputs)
        if sugeno:
            self.out.append(Diagnostic(
                "note", "when no rule fires, the outputs take the middle of their range, as MATLAB's evalfis "
                "does for Mamdani systems ('Defuzzified output value set to its mean range value'); for "
                "Sugeno systems this follows the same evalfis warning, not a tested reference",
                system.keys["type"].span if "type" in system.keys else system.span,
                "change 'when no rule fires' in the .rules file if the system must behave otherwise",
                "import-semantics"))
        controller = Controller(
            name=Namer("controller", self.out)(name, system.keys["name"].span if "name" in system.keys else None),
            settings=settings, no_fire=NoFireDefault(values=defaults, span=system.span), inputs=tuple(inputs),
            outputs=tuple(outputs), body=(RulesBlock(rules=tuple(rules), span=rules_sections[0].span),)
            if rules_sections else (), span=system.span)
        return Document(path=self.path, source=self.text, controllers=(controller,))

    def settings(self, system: Section, sugeno: bool) -> Settings:
        _, t_norm = self.method(system, "AndMethod", T_NORMS, "min")
        _, s_norm = self.method(system, "OrMethod", S_NORMS, "max")
        _, implication = self.method(system, "ImpMethod", T_NORMS, "prod" if sugeno else "min")
        _, aggregation = self.method(system, "AggMethod", S_NORMS, "sum" if sugeno else "max")
        defuzz, defuzzifier = self.method(system, "DefuzzMethod", DEFUZZIFIERS, "wtaver" if sugeno else "centroid")
        if sugeno != (defuzz in SUGENO_DEFUZZIFIERS):
            want = "wtaver or wtsum" if sugeno else "centroid, bisector, mom, som or lom"
            self.out.append(error(f"a {'Sugeno' if sugeno else 'Mamdani'} system defuzzifies with {want}, "
                                  f"not {defuzz}", system.keys["defuzzmethod"].span, code="import-unknown"))
        if sugeno:  # every rule on its own (Σ w z / Σ w): the implication and aggregation take no part
            return Settings(t_norm=t_norm, s_norm=s_norm, defuzzifier=defuzzifier)
        return Settings(t_norm=t_norm, s_norm=s_norm, implication=implication, aggregation=aggregation,
                        defuzzifier=defuzzifier, resolution=MATLAB_RESOLUTION, sampling="inclusive")


def read_fis(text: str, path: str = "<fis>") -> tuple[Document | None, list[Diagnostic]]:
    """A `.fis` text -> our model and every problem, located in the `.fis` (None on errors)."""
    return read_guarded(Reader(text.removeprefix("\ufeff"), path), path, (KeyError, IndexError, ValueError))

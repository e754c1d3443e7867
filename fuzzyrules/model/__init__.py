"""The validated model of `.rules` files (pydantic v2, frozen): data, and what a term's footprint means.

It offers the nodes (`Document`, `Controller`, `Term`, ...), each checking its own local invariants, and
`footprint` (a term's T1 membership and IT2 lower/upper pair). It stands on `fuzzyrules.shapes` (the shapes'
mathematics), `errors` and `suggest`; never on the checks or the compiler.

The modules that define nodes do without `from __future__ import annotations`: pydantic would compile each
annotation's string at class creation (some ms of every start-up). A forward reference is quoted.
"""

from fuzzyrules.model.base import Node, Ref
from fuzzyrules.model.controller import Controller, NoFireDefault, NoFireError, Settings
from fuzzyrules.model.document import Document, Use
from fuzzyrules.model.rules import AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule, RulesBlock, RuleTable
from fuzzyrules.model.system import Instance, Layer, Signal, System, SystemOutput, Wire
from fuzzyrules.model.terms import Term
from fuzzyrules.model.variables import Variable

__all__ = [
    "AndExpr", "Assignment", "Controller", "Document", "Instance", "Layer", "NoFireDefault", "NoFireError",
    "Node", "NotExpr", "OrExpr", "Proposition", "Ref", "Rule", "RuleTable", "RulesBlock", "Settings", "Signal",
    "System", "SystemOutput", "Term", "Use", "Variable", "Wire",
]

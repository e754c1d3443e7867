"""`Outputs`: what `evaluate` and `evaluate_interval` return, a plain dict with a type of its own."""

from __future__ import annotations


class Outputs(dict):
    """Output name -> value (an array, or a (y_l, y_r) pair of arrays from `evaluate_interval`).

    A dict in every respect (equality, JSON, pickling); its own type only lets Jupyter show it as a table
    (`fuzzyrules.notebook` registers that view) without touching every other dict.
    """

    __slots__ = ()

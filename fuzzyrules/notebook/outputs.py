"""`Outputs`: what `evaluate` and `evaluate_interval` return, a plain dict that shows as a table in Jupyter."""

from __future__ import annotations


class Outputs(dict):
    """Output name -> value (an array, or a (y_l, y_r) pair of arrays from `evaluate_interval`).

    A dict in every respect (equality, JSON, pickling); only its notebook display is added.
    """

    __slots__ = ()

    def _repr_html_(self) -> str:
        from fuzzyrules.notebook.html import outputs_html

        return outputs_html(self)

"""Interval type-2 centre-of-sets type reduction: KM, EKM, EIASC and an exhaustive oracle.

See :mod:`fuzzyrules.typereduce.reduce` for the switch-index convention shared by all methods. Stands on
numpy and `_jit`; the compiler (`compile`) and the C export use it.
"""

from .reduce import (
    METHODS,
    Endpoint,
    Interval,
    centroid_interval,
    left_endpoint,
    reduce_interval,
    right_endpoint,
)

__all__ = [
    "METHODS",
    "Endpoint",
    "Interval",
    "centroid_interval",
    "left_endpoint",
    "reduce_interval",
    "right_endpoint",
]

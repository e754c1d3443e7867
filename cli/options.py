"""Choices shared by the `fuzzy` commands."""

from __future__ import annotations

from enum import Enum


class Format(str, Enum):
    """Output for people or for machines."""

    text = "text"
    json = "json"


class Kind(str, Enum):
    """Type-1 or interval type-2."""

    t1 = "t1"
    it2 = "it2"


class Reducer(str, Enum):
    """IT2 type reducers."""

    km = "km"
    ekm = "ekm"
    eiasc = "eiasc"
    exhaustive = "exhaustive"

"""Cross-node checks (work in progress)."""

from __future__ import annotations


def check(document):
    """Placeholder."""
    return []

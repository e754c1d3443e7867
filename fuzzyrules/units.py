"""Units of measurement through pint: what a unit string means (its dimension, its scale and offset).

A value v in unit u is v * factor + offset in SI base units (`degC`: factor 1, offset 273.15; `mm`:
factor 0.001). Two units of one dimension convert by x_b = x_a * (f_a / f_b) + (o_a - o_b) / f_b.

pint takes about a second to import and build its registry, and `fuzzy check` start-up matters: each
unit string's meaning is cached in `~/.cache/fuzzyrules/units-<pint version>.json`, so pint is imported
only for a unit not seen before on this machine (and never for a file without units).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass

from fuzzyrules._cache import cache_file


@dataclass(frozen=True)
class Unit:
    """The meaning of a unit string; `problem` (with a did-you-mean `hint`) when pint does not know it."""

    text: str
    dimension: str = ""
    """pint's dimensionality, e.g. `[length] / [time]`; `dimensionless` for rad, deg, %."""
    factor: float = 1.0
    offset: float = 0.0
    problem: str | None = None
    hint: str | None = None

    def conversion_to(self, other: Unit) -> tuple[float, float] | None:
        """(a, b) with x_other = a x_self + b, or None when the dimensions differ."""
        if self.dimension != other.dimension:
            return None
        return self.factor / other.factor, (self.offset - other.offset) / other.factor

    def same_as(self, other: Unit) -> bool:
        """The same dimension, scale and offset (`deg` and `degree`, `mm/s` and `mm / s`)."""
        conv = self.conversion_to(other)
        return conv is not None and math.isclose(conv[0], 1.0, rel_tol=1e-12) and abs(conv[1]) <= 1e-12


COMMON = ("mm", "cm", "m", "km", "s", "ms", "min", "h", "rad", "deg", "degC", "degF", "K", "%", "N", "kg", "g",
          "A", "V", "W", "Hz", "rpm", "Pa", "bar", "L", "count", "percent", "degree", "radian", "second", "meter")
"""Units suggested first for a misspelling (pint's own names follow)."""


def lookup(texts: Iterable[str]) -> dict[str, Unit]:
    """The meaning of each unit string, from the cache, or from pint for those not cached yet."""
    wanted = list(dict.fromkeys(texts))
    if not wanted:
        return {}
    path = _cache_path()
    cached = _read(path)
    missing = [t for t in wanted if t not in cached]
    if missing:
        cached.update({t: _from_pint(t) for t in missing})
        _write(path, cached)
    return {t: cached[t] for t in wanted}


def _pint_key() -> str:
    """pint's version from its dist-info folder name (no import of pint, no metadata scan)."""
    import importlib.util

    spec = importlib.util.find_spec("pint")
    if spec is None or spec.origin is None:
        return "none"
    site = os.path.dirname(os.path.dirname(spec.origin))
    try:
        infos = [n for n in os.listdir(site) if n.lower().startswith("pint-") and n.endswith(".dist-info")]
    except OSError:
        infos = []
    if infos:
        return infos[0][len("pint-"):-len(".dist-info")]
    return str(os.stat(spec.origin).st_mtime_ns)


def _cache_path() -> str | None:
    return cache_file(f"units-{_pint_key()}.json")


def _read(path: str | None) -> dict[str, Unit]:
    if path is None:
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            return {t: Unit(text=t, **fields) for t, fields in json.load(f).items()}
    except (OSError, ValueError, TypeError):
        return {}  # absent or damaged: rebuilt from pint


def _write(path: str | None, units: dict[str, Unit]) -> None:
    if path is None:
        return
    data = {t: {k: v for k, v in u.__dict__.items() if k != "text"} for t, u in units.items()}
    tmp = f"{path}.{os.getpid()}.tmp"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(data, f)
        os.replace(tmp, path)  # atomic: a concurrent reader sees the old cache or the new one
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


_REGISTRY = None


def _registry():
    global _REGISTRY
    if _REGISTRY is None:
        import pint

        _REGISTRY = pint.UnitRegistry()
    return _REGISTRY


def _from_pint(text: str) -> Unit:
    """Ask pint; an unknown part of a compound unit (`ss` of `mm/ss`) is named, with a suggestion."""
    import pint

    ureg = _registry()
    try:
        zero = ureg.Quantity(0.0, text).to_base_units()
        one = ureg.Quantity(1.0, text).to_base_units()
    except pint.errors.UndefinedUnitError as e:
        bad = [str(u) for u in getattr(e, "unit_names", ())] or [text]
        bad = [u.strip("'") for u in bad]
        return Unit(text, problem=f"unknown unit '{bad[0]}'" + (f" in '{text}'" if bad[0] != text else ""),
                    hint=_suggest(bad[0], text, ureg))
    except Exception as e:  # noqa: BLE001  pint's parser raises many kinds for malformed text
        return Unit(text, problem=f"'{text}' is not a unit pint understands ({type(e).__name__})")
    return Unit(text, dimension=str(one.dimensionality), factor=float(one.magnitude - zero.magnitude),
                offset=float(zero.magnitude))


def _suggest(bad: str, text: str, ureg) -> str | None:
    from fuzzyrules.suggest import did_you_mean

    hint = did_you_mean(bad, COMMON)
    if hint is None:
        hint = did_you_mean(bad, [n for n in dir(ureg) if not n.startswith("_")][:5000])
    if hint is None or bad == text:
        return hint
    # name the whole unit: 'mm/ss' -> did you mean 'mm/s'?
    first = hint.split("'")[1]
    return f"did you mean '{text.replace(bad, first)}'?"

"""The tuned file: the input text with only the tuned numbers replaced, in place.

Numbers are written with `DIGITS` significant digits (`number`), and a candidate is the value so written
(`quantise`): what is evaluated is exactly what the file says. A number whose value did not change keeps its
text (`pi/2` stays `pi/2`). If the input was in `fuzzy fmt`'s layout, the result is put back into it (numbers
of another width move the aligned `fou` columns and comments; nothing else changes).
"""

from __future__ import annotations

from collections.abc import Mapping

from fuzzyrules.tune.sites import Site

DIGITS = 6


def number(value: float) -> str:
    """`value` in at most DIGITS significant digits, without an exponent for ordinary magnitudes."""
    if value == 0:
        return "0"
    text = f"{value:.{DIGITS}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        if -4 <= int(exponent) < 15:
            text = f"{value:.{max(0, DIGITS - 1 - int(exponent))}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "0") else text


def quantise(value: float) -> float:
    """The value a number written by `number` reads back as."""
    return float(number(value))


def unchanged(site: Site, value: float) -> bool:
    """True when `value` is the site's own value (to the last bits): its text is kept."""
    return abs(value - site.value) <= 1e-12 * max(1.0, abs(site.value))


def is_formatted(text: str, path: str = "<text>") -> bool:
    """True when `text` is in `fuzzy fmt`'s layout."""
    from fuzzyrules.dsl.format import format_text

    try:
        return format_text(text, path) == text
    except Exception:  # noqa: BLE001 - a file the formatter cannot read stays as written
        return False


def rewrite(text: str, sites: list[Site], values: Mapping[int, float], *, path: str = "<text>",
            header: str | None = None, layout: bool = False) -> str:
    """`text` with each site `i` in `values` written as `number(values[i])`, and `header` (comment lines,
    without their `# `) above the first line; put back into `fuzzy fmt`'s layout when `layout` (the caller
    says whether `text` was in it: formatting changes whitespace only, so candidates skip it)."""
    edits = sorted((sites[i].start, sites[i].end, number(v)) for i, v in values.items()
                   if not unchanged(sites[i], v))
    out, at = [], 0
    for start, end, new in edits:
        out.append(text[at:start])
        # a site is a whole argument (`-pi/2` included), so any number, negative too, reads back alone
        out.append(new)
        at = end
    out.append(text[at:])
    result = "".join(out)
    if header:
        result = "".join(f"# {line}".rstrip() + "\n" for line in header.split("\n")) + result
    if not layout:
        return result
    from fuzzyrules.dsl.format import format_text

    return format_text(result, path)

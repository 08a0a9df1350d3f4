"""HTML pieces of the report: escaped text, tables, embedded images, one page.

Everything the page shows is escaped (``html.escape``, quotes included); the
page has no external asset (no stylesheet, script, font or image URL): the
style is inline and the charts are PNG data URIs, so the file can be mailed or
archived alone.
"""

from __future__ import annotations

import base64
import math
from collections.abc import Iterable, Sequence
from html import escape
from typing import Any

STATUS_CLASS = {
    "ok": "ok",
    "implausible": "range",
    "extrapolated": "range",
    "out_of_range": "range",
    "invalid_input": "bad",
}
"""Colour of each status: green (use it), amber (a second look, or no number), red."""

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #1d2330; background: #f6f7f9; }
main { max-width: 1120px; margin: 0 auto; padding: 24px 28px 60px; background: #fff; }
h1 { font-size: 1.6em; margin: 0 0 4px; }
h2 { font-size: 1.2em; margin: 34px 0 8px; padding-bottom: 4px; border-bottom: 2px solid #d7dce4; }
h3 { font-size: 1.0em; margin: 20px 0 6px; }
p, li { line-height: 1.45; }
.sub { color: #5a6472; margin: 0 0 14px; }
.banner { background: #fff4d6; border: 1px solid #e8c96a; padding: 10px 14px; border-radius: 6px; }
table { border-collapse: collapse; margin: 6px 0 12px; font-size: 0.86em; }
th, td { border: 1px solid #d7dce4; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr:nth-child(even) td { background: #fafbfc; }
td.ok { background: #dff3e3 !important; color: #17602b; }
td.range { background: #fdf0d5 !important; color: #7a5200; }
td.bad { background: #f9dcdc !important; color: #8b1a1a; }
.scroll { max-height: 640px; overflow: auto; border: 1px solid #d7dce4; }
.scroll table { margin: 0; }
.results td { white-space: nowrap; }
.results td:last-child { white-space: normal; min-width: 16em; }
.scroll th { position: sticky; top: 0; }
figure { margin: 10px 0 18px; }
figure img { max-width: 100%; border: 1px solid #e3e6eb; }
figcaption { font-size: 0.86em; color: #5a6472; }
code { background: #f0f2f5; padding: 0 3px; border-radius: 3px; }
.kv td:first-child { font-weight: 600; white-space: nowrap; }
.note { color: #5a6472; font-size: 0.9em; }
"""


def text(value: Any) -> str:
    """Escaped text of any value."""
    return escape(str(value), quote=True)


def number(value: Any, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; blank for missing values."""
    if value is None:
        return ""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return text(value)
    if math.isnan(v):
        return ""
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e6):
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


def p_value(p: Any) -> str:
    """A p-value as printed in a paper: 3 significant digits, ``< 1e-4`` below."""
    try:
        v = float(p)
    except (TypeError, ValueError):
        return ""
    if math.isnan(v):
        return "n/a"
    return "&lt; 1e-4" if v < 1e-4 else f"{v:.3g}"


def interval(low: Any, high: Any, digits: int = 4) -> str:
    """``[low, high]``, blank when either is missing."""
    lo, hi = number(low, digits), number(high, digits)
    return f"[{lo}, {hi}]" if lo and hi else ""


def status_class(status: Any) -> str:
    """CSS class of a status (the part before a colon)."""
    return STATUS_CLASS.get(str(status).split(":")[0].strip(), "bad")


def table(
    header: Sequence[str],
    rows: Iterable[Sequence[Any]],
    *,
    numeric: Sequence[bool] | None = None,
    classes: Iterable[Sequence[str]] | None = None,
    css_class: str = "",
    head: bool = True,
) -> str:
    """An HTML table; cells are escaped here unless they are :class:`Raw`."""
    numeric = list(numeric or [False] * len(header))
    cls_rows = iter(classes) if classes is not None else None
    out = [f'<table class="{text(css_class)}">' if css_class else "<table>"]
    if head:
        out += ["<thead><tr>", *(f"<th>{text(h)}</th>" for h in header), "</tr></thead>"]
    out.append("<tbody>")
    for row in rows:
        cls = list(next(cls_rows)) if cls_rows is not None else [""] * len(row)
        out.append("<tr>")
        for j, cell in enumerate(row):
            names = " ".join(c for c in (("num" if numeric[j] else ""), cls[j]) if c)
            attr = f' class="{names}"' if names else ""
            body = cell.html if isinstance(cell, Raw) else text(cell)
            out.append(f"<td{attr}>{body}</td>")
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


class Raw:
    """Markup already escaped (from :func:`number`, :func:`p_value`, ...)."""

    def __init__(self, html: str) -> None:
        self.html = html


def image(png: bytes, alt: str, caption: str) -> str:
    """A figure with the PNG embedded as a data URI."""
    data = base64.b64encode(png).decode("ascii")
    return (
        f'<figure><img src="data:image/png;base64,{data}" alt="{text(alt)}">'
        f"<figcaption>{text(caption)}</figcaption></figure>"
    )


def page(title: str, body: Sequence[str]) -> str:
    """The whole document."""
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{text(title)}</title><style>{CSS}</style></head>\n"
        "<body><main>\n" + "\n".join(body) + "\n</main></body></html>\n"
    )

"""The report's HTML: numbers rounded to their uncertainty, tables with defined columns,
figures with captions, and one page template (``validation/template.html``)."""

from __future__ import annotations

import html
import math
from dataclasses import dataclass
from pathlib import Path
from string import Template

TEMPLATE = Path(__file__).with_name("template.html")


def num(x, digits=3) -> str:
    """``x`` to ``digits`` significant digits; '–' for None or a non-finite value."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        text = f"{x:.{digits}g}"
        if "e+" in text and abs(x) < 1e6:          # 180, not 1.8e+02
            return str(int(float(text)))
        return text
    return html.escape(str(x))


def unc(x, err, sig=2) -> str:
    """``x ± err`` with ``err`` to ``sig`` significant digits and ``x`` to the same decimal."""
    if x is None:
        return "–"
    if err is None or not math.isfinite(err) or err <= 0:
        return num(x)
    if max(abs(x), err) < 1e-3:          # small: in powers of ten, (x ± err) × 10^k
        k = int(math.floor(math.log10(max(abs(x), err))))
        return f"({unc(x / 10**k, err / 10**k, sig)})×10<sup>{k}</sup>"
    decimals = max(0, sig - 1 - int(math.floor(math.log10(err))))
    return f"{x:.{decimals}f} ± {err:.{decimals}f}"


@dataclass(frozen=True)
class Col:
    """A table column: its header, what it means (shown on hover and in the legend), and how
    to get its text from a row."""

    label: str
    meaning: str
    get: object

    def cell(self, row) -> str:
        try:
            return self.get(row)
        except (KeyError, TypeError, ValueError, ZeroDivisionError):
            return "–"


def field(row, key):
    """``row[key]`` of a dict row, or the attribute of a typed (dataclass) row; None if
    absent."""
    return row.get(key) if isinstance(row, dict) else getattr(row, key, None)


def col(label, key, meaning, digits=3):
    return Col(label, meaning, lambda r: num(field(r, key), digits))


def col_unc(label, key, err_key, meaning):
    return Col(label, meaning, lambda r: unc(field(r, key), field(r, err_key)))


def table(rows, cols, caption="") -> str:
    head = "".join(f'<th title="{html.escape(c.meaning)}">{html.escape(c.label)}</th>'
                   for c in cols)
    body = "".join("<tr>" + "".join(f"<td>{c.cell(r)}</td>" for c in cols) + "</tr>"
                   for r in rows)
    legend = "; ".join(f"<b>{html.escape(c.label)}</b>: {html.escape(c.meaning)}"
                       for c in cols if c.meaning)
    cap = f"<caption>{caption}</caption>" if caption else ""
    return (f'<table>{cap}<tr>{head}</tr>{body}</table>'
            + (f'<p class="legend">{legend}.</p>' if legend else ""))


def figure(src, caption) -> str:
    return (f'<figure><img src="{html.escape(src)}" alt="{html.escape(src)}">'
            f"<figcaption>{caption}</figcaption></figure>")


def section(anchor, title, *parts) -> tuple:
    """``(anchor, title, html)`` of one section."""
    return anchor, title, f'<section id="{anchor}"><h2>{title}</h2>{"".join(parts)}</section>'


def verdict(text) -> str:
    return f'<span class="v-{text.replace(" ", "-")}">{html.escape(text)}</span>'


def page(title, header, summary, sections) -> str:
    toc = "".join(f'<li><a href="#{a}">{t}</a></li>' for a, t, _ in sections)
    return Template(TEMPLATE.read_text()).substitute(
        title=html.escape(title), header=header, summary=summary, toc=toc,
        sections="\n".join(s for _, _, s in sections))

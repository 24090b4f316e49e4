"""Self-contained HTML pages, the report's and the study's alike: figures as data: URIs, inline
style, no script, nothing fetched."""
from __future__ import annotations

import base64
import html
import math

STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #f3f3f3; } td.text, th.text { text-align: left; }
.fail { background: #fde2e2; } .pass { background: #e5f5e0; } .warn { background: #fff3cd; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; font-size: 0.8em; }
figure { margin: 0.6em 0; } figcaption { font-size: 0.8em; color: #555; }
.pictures { display: flex; flex-wrap: wrap; gap: 8px; } .pictures figure { width: 540px; }
.finding { margin: 0.3em 0; }
"""


def esc(text) -> str:
    """Text made safe to place in HTML, quotes included.

    Parameters
    ----------
    text : object
        Anything; its ``str`` is escaped.

    Returns
    -------
    str
        The text with ``&``, ``<``, ``>`` and quotes as character references.
    """
    return html.escape(str(text))


class Raw(str):
    """Markup that a table cell takes as it is, not as text to escape."""


def link(href: str, text: str) -> Raw:
    """A hyperlink, as markup a table cell keeps.

    Parameters
    ----------
    href : str
        The link's target, usually a relative path between pages.
    text : str
        The link's text.

    Returns
    -------
    Raw
        ``<a href="...">text</a>``, both escaped.
    """
    return Raw(f'<a href="{esc(href)}">{esc(text)}</a>')


def image(png: bytes, alt: str, caption: str = "", width: int | None = None) -> str:
    """A figure embedding a PNG image as a data: URI, so that the page fetches nothing.

    Parameters
    ----------
    png : bytes
        The PNG file's bytes.
    alt : str
        The image's alternative text.
    caption : str, optional
        The figure's caption; none when empty.
    width : int, optional
        The displayed width (CSS pixels); the image's own when None.

    Returns
    -------
    str
        A ``<figure>`` element.
    """
    src = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
    w = f' width="{width}"' if width else ""
    cap = f"<figcaption>{esc(caption)}</figcaption>" if caption else ""
    return f'<figure><img src="{src}" alt="{esc(alt)}"{w}>{cap}</figure>'


def number(x, digits: int = 4) -> str:
    """A table cell's value as the pages show it.

    Parameters
    ----------
    x : float, int, bool, str, Raw or None
        The value: a number is shown to `digits` significant digits (integers whole, 0 as "0",
        non-finite values as "nan", "inf", "-inf"), a bool as "yes" or "no", None as a dash,
        a string escaped and markup (Raw) as it is.
    digits : int, optional
        Significant digits of a float.

    Returns
    -------
    str
        The cell's HTML.
    """
    if isinstance(x, Raw):
        return x
    if x is None:
        return "–"
    if isinstance(x, str):
        return esc(x)
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def table(header: list[str], rows: list[list], row_classes: list[str] | None = None,
          text_columns: int = 1) -> str:
    """An HTML table: text columns left-aligned and escaped, number columns through `number`.

    Parameters
    ----------
    header : list of str
        The column headings.
    rows : list of list
        The rows, one value per column; a Raw value is kept as markup.
    row_classes : list of str, optional
        A CSS class per row ("pass", "fail", "warn" or empty); none when None.
    text_columns : int, optional
        How many leading columns hold text rather than numbers.

    Returns
    -------
    str
        The ``<table>`` element.
    """
    out = ["<table><tr>"]
    out += [f'<th class="text">{esc(h)}</th>' if i < text_columns else f"<th>{esc(h)}</th>"
            for i, h in enumerate(header)]
    out.append("</tr>")
    for k, row in enumerate(rows):
        cls = f' class="{row_classes[k]}"' if row_classes and row_classes[k] else ""
        out.append(f"<tr{cls}>")
        for i, v in enumerate(row):
            td = '<td class="text">' if i < text_columns else "<td>"
            text = v if isinstance(v, Raw) else esc(v) if i < text_columns else number(v)
            out.append(td + text + "</td>")
        out.append("</tr>")
    out.append("</table>")
    return "".join(out)


def page(title: str, body: str) -> str:
    """A whole self-contained HTML page with the pages' shared style sheet inline.

    Parameters
    ----------
    title : str
        The page's title (escaped).
    body : str
        The body's HTML, as it is.

    Returns
    -------
    str
        The HTML document.
    """
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{esc(title)}</title>'
            f"<style>{STYLE}</style></head><body>\n{body}\n</body></html>\n")

"""Self-contained HTML pieces: pages, tables and embedded PNG figures.

Every text that comes from a dataset goes through :func:`html.escape`; images
are embedded as base64 data, so a page opens in a browser without a server
and without the files beside it.
"""

import base64
import html

STYLE = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1200px;
       color: #1a1a1a; padding: 0 1em; }
h1 { font-size: 1.6em; border-bottom: 2px solid #335; padding-bottom: .2em; }
h2 { font-size: 1.25em; margin-top: 1.6em; color: #223; }
table { border-collapse: collapse; margin: .6em 0 1.2em; font-size: .92em; }
th, td { border: 1px solid #bbc; padding: .25em .6em; text-align: right; }
th { background: #eef0f6; }
td.text, th.text { text-align: left; }
td.pass { background: #dff3df; font-weight: bold; }
td.fail { background: #f8d7d7; font-weight: bold; }
td.waived { background: #fbeec1; font-weight: bold; }
td.open { background: #fff2cc; font-weight: bold; }
figure { display: inline-block; margin: .5em 1em .5em 0; }
figure img { max-width: 560px; border: 1px solid #ddd; }
figcaption { font-size: .85em; color: #444; max-width: 560px; }
p.note { color: #444; font-size: .92em; max-width: 60em; }
nav a { margin-right: .8em; }
"""


def esc(text):
    """Escape text for HTML."""
    return html.escape(str(text), quote=True)


def page(title, body, *, nav=()):
    """A complete HTML document; ``nav`` is a sequence of (label, href) links."""
    links = "".join(f'<a href="{esc(href)}">{esc(label)}</a>' for label, href in nav)
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{esc(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
            + (f"<nav>{links}</nav>\n" if links else "")
            + f"<h1>{esc(title)}</h1>\n{body}\n</body>\n</html>\n")


def table(headers, rows, *, classes=None):
    """An HTML table; cells are escaped. ``classes[i][j]`` optionally styles cell (i, j) ('pass', 'fail', 'text')."""
    head = "".join(f'<th class="text">{esc(h)}</th>' if j == 0 else f"<th>{esc(h)}</th>"
                   for j, h in enumerate(headers))
    lines = [f"<table>\n<tr>{head}</tr>"]
    for i, row in enumerate(rows):
        cells = []
        for j, cell in enumerate(row):
            css = classes[i][j] if classes and classes[i][j] else ("text" if j == 0 else "")
            attr = f' class="{css}"' if css else ""
            cells.append(f"<td{attr}>{esc(cell)}</td>")
        lines.append("<tr>" + "".join(cells) + "</tr>")
    lines.append("</table>")
    return "\n".join(lines)


def link_table(headers, rows, links, *, classes=None):
    """Like :func:`table`, with the first cell of row i a link to ``links[i]``."""
    text = table(headers, rows, classes=classes)
    for row, href in zip(rows, links):
        cell = f">{esc(row[0])}</td>"
        text = text.replace(cell, f'><a href="{esc(href)}">{esc(row[0])}</a></td>', 1)
    return text


def figure(png, caption):
    """An embedded PNG figure with a caption."""
    data = base64.b64encode(png).decode("ascii")
    return (f'<figure><img alt="{esc(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def heading(text, level=2):
    return f"<h{level}>{esc(text)}</h{level}>"


def paragraph(text, css="note"):
    return f'<p class="{css}">{esc(text)}</p>'


def fmt(value, digits=3):
    """A number for a table: ``digits`` significant figures, '-' for missing values."""
    if value is None:
        return "-"
    if isinstance(value, str):
        return value
    return f"{value:.{digits}g}"

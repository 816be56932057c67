"""A small document model and its two renderings: Markdown with image files, and one self-contained HTML page.

The report's content is written once as a list of blocks; :func:`to_markdown`
links images by relative path, :func:`to_html` inlines them as base64 so the
page can be mailed or opened anywhere.
"""

from __future__ import annotations

import base64
import html
import os
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Sequence, Union


@dataclass
class Heading:
    level: int
    text: str
    anchor: str = ""


@dataclass
class Para:
    text: str
    tone: str = ""            # "", "ok", "bad", "note": a plain paragraph or a coloured callout


@dataclass
class Bullets:
    items: list[str]
    ordered: bool = False
    columns: int = 1          # HTML: flow a long list into this many columns


@dataclass
class Nav:
    links: list[tuple[str, str]]     # (anchor, text)


@dataclass
class Table:
    headers: list[str]
    rows: list[list[str]]
    tones: list[str] = field(default_factory=list)   # optional per-row tone ("ok", "bad", "kb", "probed", "")


@dataclass
class Figure:
    path: str                 # PNG file; a missing file is shown as a note
    caption: str


@dataclass
class Figures:
    items: list[Figure]


@dataclass
class Code:
    text: str
    lang: str = ""
    wrap: bool = False        # prose (a model's reasoning) wraps; code keeps its lines


@dataclass
class Details:
    summary: str
    blocks: list["Block"]


@dataclass
class Columns:
    """Blocks side by side in HTML (one after the other in Markdown)."""

    columns: list[list["Block"]]


Block = Union[Heading, Para, Bullets, Nav, Table, Figures, Code, Details, Columns]


# ---------------------------------------------------------------------------------------------- Markdown

def _md_cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _md_blocks(blocks: Sequence[Block], base: Path) -> list[str]:
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            # An explicit anchor, so the Markdown links of the Nav block work in any renderer that keeps HTML.
            out.append((f'<a id="{b.anchor}"></a>\n\n' if b.anchor else "") + f"{'#' * b.level} {b.text}")
        elif isinstance(b, Para):
            mark = {"ok": "✅ ", "bad": "❌ ", "note": ""}.get(b.tone)
            out.append(b.text if mark is None else "\n".join(
                "> " + (mark if i == 0 else "") + line for i, line in enumerate(b.text.split("\n"))))
        elif isinstance(b, Bullets):
            out.append("\n".join(f"{f'{i}.' if b.ordered else '-'} {item}" for i, item in enumerate(b.items, 1)))
        elif isinstance(b, Nav):
            out.append(" · ".join(f"[{text}](#{anchor})" for anchor, text in b.links))
        elif isinstance(b, Columns):
            for col in b.columns:
                out.extend(_md_blocks(col, base))
        elif isinstance(b, Table):
            lines = ["| " + " | ".join(_md_cell(h) for h in b.headers) + " |",
                     "|" + "|".join("---" for _ in b.headers) + "|"]
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            out.append("\n".join(lines))
        elif isinstance(b, Figures):
            cells = []
            for f in b.items:
                rel = os.path.relpath(f.path, base) if Path(f.path).is_absolute() else f.path
                cells.append(f"![{f.caption}]({Path(rel).as_posix()})" if Path(f.path).is_file()
                             else f"*({f.caption}: image not available)*")
            out.append("| " + " | ".join(_md_cell(f.caption) for f in b.items) + " |\n"
                       + "|" + "|".join("---" for _ in b.items) + "|\n| " + " | ".join(cells) + " |")
        elif isinstance(b, Code):
            fence = "````" if "```" in b.text else "```"
            out.append(f"{fence}{b.lang}\n{b.text.rstrip()}\n{fence}")
        elif isinstance(b, Details):
            out.append(f"<details><summary>{html.escape(b.summary)}</summary>\n")
            out.extend(_md_blocks(b.blocks, base))
            out.append("</details>")
    return out


def to_markdown(blocks: Sequence[Block], base: Path) -> str:
    """Markdown; image links are relative to ``base`` (the directory the file is written to)."""
    return "\n\n".join(_md_blocks(blocks, base)) + "\n"


# ---------------------------------------------------------------------------------------------- HTML

def _esc(text: str) -> str:
    return html.escape(str(text), quote=True)


def _inline(text: str) -> str:
    """Escape, then turn `code` spans into <code> (the only inline markup the content uses)."""
    parts = _esc(text).split("`")
    return "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts)).replace("\n", "<br>")


def _data_url(path: str) -> str | None:
    p = Path(path)
    if not p.is_file():
        return None
    return "data:image/png;base64," + base64.b64encode(p.read_bytes()).decode("ascii")


def _html_blocks(blocks: Sequence[Block]) -> list[str]:
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            anchor = f' id="{_esc(b.anchor)}"' if b.anchor else ""
            out.append(f"<h{b.level}{anchor}>{_inline(b.text)}</h{b.level}>")
        elif isinstance(b, Para):
            cls = f' class="callout {b.tone}"' if b.tone else ""
            out.append(f"<p{cls}>{_inline(b.text)}</p>")
        elif isinstance(b, Bullets):
            tag = "ol" if b.ordered else "ul"
            style = f' style="columns: {b.columns}"' if b.columns > 1 else ""
            out.append(f"<{tag}{style}>" + "".join(f"<li>{_inline(i)}</li>" for i in b.items) + f"</{tag}>")
        elif isinstance(b, Nav):
            out.append('<nav>' + "".join(f'<a href="#{_esc(a)}">{_inline(t)}</a>' for a, t in b.links) + "</nav>")
        elif isinstance(b, Columns):
            out.append('<div class="columns">' + "".join(f"<div>{''.join(_html_blocks(c))}</div>" for c in b.columns)
                       + "</div>")
        elif isinstance(b, Table):
            head = "".join(f"<th>{_inline(h)}</th>" for h in b.headers)
            rows = []
            for k, row in enumerate(b.rows):
                tone = b.tones[k] if k < len(b.tones) else ""
                cls = f' class="{tone}"' if tone else ""
                rows.append(f"<tr{cls}>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>")
            out.append(f'<div class="scroll"><table><thead><tr>{head}</tr></thead><tbody>{"".join(rows)}</tbody>'
                       "</table></div>")
        elif isinstance(b, Figures):
            figs = []
            for f in b.items:
                url = _data_url(f.path)
                body = (f'<img src="{url}" alt="{_esc(f.caption)}">' if url
                        else '<div class="missing">image not available</div>')
                figs.append(f"<figure>{body}<figcaption>{_inline(f.caption)}</figcaption></figure>")
            out.append(f'<div class="figures n{len(b.items)}">{"".join(figs)}</div>')
        elif isinstance(b, Code):
            cls = ' class="wrap"' if b.wrap else ""
            out.append(f'<pre{cls}><code class="{_esc(b.lang)}">{_esc(b.text.rstrip())}</code></pre>')
        elif isinstance(b, Details):
            out.append(f"<details><summary>{_inline(b.summary)}</summary>{''.join(_html_blocks(b.blocks))}</details>")
    return out


def to_html(blocks: Sequence[Block], title: str) -> str:
    """One HTML page with its style and every image inline."""
    style = resources.files("probeplan.report").joinpath("style.css").read_text()
    body = "\n".join(_html_blocks(blocks))
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">\n<title>{_esc(title)}</title>\n'
            f"<style>\n{style}</style>\n</head>\n<body>\n<main>\n{body}\n</main>\n</body>\n</html>\n")

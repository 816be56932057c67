"""A small document model and its two renderings: Markdown with image files, and one self-contained HTML page.

The report's content is written once as a list of blocks; :func:`to_markdown`
links images by relative path, :func:`to_html` inlines them as base64 so the
page can be mailed or opened anywhere.

Only real PNG files are linked or inlined, and with an :class:`ImagePolicy` that has
``roots`` only those inside these folders (the run's and the knowledge base's): a
path from a knowledge-base entry or a run JSON could otherwise name any local file.
A refused image is shown as a note and listed in :attr:`ImagePolicy.refused`. Text is
escaped in both renderings: HTML entities in the page, and in Markdown ``<``, ``>``,
``&`` and brackets outside code spans, with code fences longer than any run of
backticks inside them.
"""

from __future__ import annotations

import base64
import html
import os
import re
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

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@dataclass
class ImagePolicy:
    """Which image files a report may link or inline: PNGs, inside ``roots`` when roots are given."""

    roots: tuple[Path, ...] | None = None
    refused: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.roots is not None:
            self.roots = tuple(Path(os.path.realpath(r)) for r in self.roots)

    def check(self, path: str, base: Path | None = None) -> Path | None:
        """The file to use for ``path``, or None (missing, or refused with a note in :attr:`refused`)."""
        if not path:
            return None
        p = Path(path)
        if not p.is_absolute() and base is not None and (base / p).exists():
            p = base / p
        if not p.is_file():
            return None
        real = Path(os.path.realpath(p))
        if self.roots is not None and not any(real == r or r in real.parents for r in self.roots):
            self._refuse(f"{path}: outside the run's and the knowledge base's folders")
            return None
        try:
            with open(real, "rb") as f:
                head = f.read(12)
        except OSError as e:
            self._refuse(f"{path}: cannot be read ({e.strerror or e})")
            return None
        # PNG images, and the animated WebP film of an execution
        if head[:len(PNG_SIGNATURE)] != PNG_SIGNATURE and not (head[:4] == b"RIFF" and head[8:12] == b"WEBP"):
            self._refuse(f"{path}: not a PNG (or WebP) file")
            return None
        return real

    def _refuse(self, why: str) -> None:
        if why not in self.refused:
            self.refused.append(why)


_DEFAULT_POLICY = ImagePolicy()


def _is_webp(path: Path) -> bool:
    with open(path, "rb") as f:
        head = f.read(12)
    return head[:4] == b"RIFF" and head[8:12] == b"WEBP"


# ---------------------------------------------------------------------------------------------- Markdown

def _md_text(text: str) -> str:
    """Text for Markdown: no raw HTML and no links of its own; `code` spans are kept as they are."""
    parts = str(text).split("`")
    if len(parts) % 2 == 0:      # an unpaired backtick: treat it as text
        parts = [str(text).replace("`", "\\`")]
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            out.append(part)
        else:
            part = part.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            out.append(part.replace("[", "\\[").replace("]", "\\]"))
    return "`".join(out)


def _md_cell(text: str) -> str:
    return _md_text(text).replace("|", "\\|").replace("\n", " ")


def _fence(text: str) -> str:
    """A backtick fence longer than any run of backticks in ``text``."""
    longest = max((len(m) for m in re.findall(r"`+", text)), default=0)
    return "`" * max(3, longest + 1)


def _md_blocks(blocks: Sequence[Block], base: Path, policy: ImagePolicy = _DEFAULT_POLICY) -> list[str]:
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            # An explicit anchor, so the Markdown links of the Nav block work in any renderer that keeps HTML.
            anchor = html.escape(b.anchor, quote=True)
            out.append((f'<a id="{anchor}"></a>\n\n' if b.anchor else "") + f"{'#' * b.level} {_md_text(b.text)}")
        elif isinstance(b, Para):
            mark = {"ok": "✅ ", "bad": "❌ ", "note": ""}.get(b.tone)
            text = _md_text(b.text)
            out.append(text if mark is None else "\n".join(
                "> " + (mark if i == 0 else "") + line for i, line in enumerate(text.split("\n"))))
        elif isinstance(b, Bullets):
            out.append("\n".join(f"{f'{i}.' if b.ordered else '-'} {_md_text(item)}"
                                 for i, item in enumerate(b.items, 1)))
        elif isinstance(b, Nav):
            out.append(" · ".join(f"[{_md_text(text)}](#{anchor})" for anchor, text in b.links))
        elif isinstance(b, Columns):
            for col in b.columns:
                out.extend(_md_blocks(col, base, policy))
        elif isinstance(b, Table):
            lines = ["| " + " | ".join(_md_cell(h) for h in b.headers) + " |",
                     "|" + "|".join("---" for _ in b.headers) + "|"]
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            out.append("\n".join(lines))
        elif isinstance(b, Figures):
            cells = []
            for f in b.items:
                real = policy.check(f.path, base)
                if real is None:
                    cells.append(f"*({_md_text(f.caption)}: image not available)*")
                    continue
                rel = os.path.relpath(f.path, base) if Path(f.path).is_absolute() else f.path
                link = Path(rel).as_posix()
                if re.search(r"[\s()<>\\]", link):
                    link = "<" + link.replace("<", "%3C").replace(">", "%3E") + ">"
                cells.append(f"![{_md_text(f.caption)}]({link})")
            out.append("| " + " | ".join(_md_cell(f.caption) for f in b.items) + " |\n"
                       + "|" + "|".join("---" for _ in b.items) + "|\n| " + " | ".join(cells) + " |")
        elif isinstance(b, Code):
            fence = _fence(b.text)
            lang = re.sub(r"[^A-Za-z0-9_+.-]", "", b.lang)
            out.append(f"{fence}{lang}\n{b.text.rstrip()}\n{fence}")
        elif isinstance(b, Details):
            out.append(f"<details><summary>{html.escape(b.summary)}</summary>\n")
            out.extend(_md_blocks(b.blocks, base, policy))
            out.append("</details>")
    return out


def to_markdown(blocks: Sequence[Block], base: Path, policy: ImagePolicy | None = None) -> str:
    """Markdown; image links are relative to ``base`` (the directory the file is written to)."""
    return "\n\n".join(_md_blocks(blocks, base, policy or ImagePolicy())) + "\n"


# ---------------------------------------------------------------------------------------------- HTML

def _esc(text: str) -> str:
    return html.escape(str(text), quote=True)


def _inline(text: str) -> str:
    """Escape, then turn `code` spans into <code> (the only inline markup the content uses)."""
    parts = _esc(text).split("`")
    return "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts)).replace("\n", "<br>")


def _data_url(path: str, policy: ImagePolicy) -> str | None:
    real = policy.check(path)
    if real is None:
        return None
    mime = "image/webp" if _is_webp(real) else "image/png"
    return f"data:{mime};base64," + base64.b64encode(real.read_bytes()).decode("ascii")


def _html_blocks(blocks: Sequence[Block], policy: ImagePolicy = _DEFAULT_POLICY) -> list[str]:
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
            out.append('<div class="columns">' + "".join(f"<div>{''.join(_html_blocks(c, policy))}</div>"
                                                         for c in b.columns)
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
                url = _data_url(f.path, policy)
                body = (f'<img src="{url}" alt="{_esc(f.caption)}">' if url
                        else '<div class="missing">image not available</div>')
                figs.append(f"<figure>{body}<figcaption>{_inline(f.caption)}</figcaption></figure>")
            out.append(f'<div class="figures n{len(b.items)}">{"".join(figs)}</div>')
        elif isinstance(b, Code):
            cls = ' class="wrap"' if b.wrap else ""
            out.append(f'<pre{cls}><code class="{_esc(b.lang)}">{_esc(b.text.rstrip())}</code></pre>')
        elif isinstance(b, Details):
            out.append(f"<details><summary>{_inline(b.summary)}</summary>{''.join(_html_blocks(b.blocks, policy))}"
                       "</details>")
    return out


def to_html(blocks: Sequence[Block], title: str, policy: ImagePolicy | None = None) -> str:
    """One HTML page with its style and every image the policy allows inline."""
    style = resources.files("probeplan.report").joinpath("style.css").read_text()
    body = "\n".join(_html_blocks(blocks, policy or ImagePolicy()))
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">\n<title>{_esc(title)}</title>\n'
            f"<style>\n{style}</style>\n</head>\n<body>\n<main>\n{body}\n</main>\n</body>\n</html>\n")

"""Reading what a language model wrote: object lists, properties, Markdown tables and Python.

Models wrap their answers in prose, bold markers, quotes of every kind and
code fences that are sometimes left open. Each reader here finds the part it
needs and checks it; when it cannot, it raises :class:`ParseFailure` whose
reason is written to be sent back to the model as a correction.
"""

from __future__ import annotations

import ast
import re
import textwrap
from dataclasses import dataclass
from typing import Iterable, Sequence

from ..model import ObjectName, ProbeplanError, Property, disambiguate


class ParseFailure(Exception):
    """An answer that cannot be used; ``reason`` says what was wrong, for the corrective message.

    ``disagreement`` (optional) says, for the run's warnings, how the answer contradicted what the robot
    measured or the knowledge base holds."""

    def __init__(self, reason: str, disagreement: str | None = None) -> None:
        super().__init__(reason)
        self.reason = reason
        self.disagreement = disagreement


_QUOTES = "'\"`“”‘’«»"
_LOOSE_NAME = re.compile(r"[A-Za-z]+_[123][dD]_[A-Za-z]+(?:_\d+)?")


def _unquote(token: str) -> str:
    """Strip quotes, bold markers, brackets and trailing punctuation around one token."""
    t = token.strip().replace("**", "")
    prev = None
    while prev != t:
        prev = t
        t = t.strip().strip(_QUOTES).strip("[](){}").rstrip(".,;:!").strip()
    return t


# ----------------------------------------------------------------------------------------------- object names

def normalize_name(raw: str) -> str:
    """``'Red_3d_Cuboid'`` → ``red_3D_cuboid``, checked against the name rules; else :class:`ParseFailure`."""
    t = _unquote(raw)
    if not t:
        raise ParseFailure("an empty object name")
    if re.search(r"\s", t):
        raise ParseFailure(f"{t!r} contains a space; a name is color_dimension_shape with a one-word color")
    t = t.replace("-", "_").lower()
    t = re.sub(r"_([123])d(?=_|$)", r"_\1D", t)
    try:
        return str(ObjectName.parse(t))
    except ProbeplanError as e:
        raise ParseFailure(str(e)) from None


def _object_line_items(text: str) -> list[str] | None:
    """The items after an ``object:`` label (same line, or the bullet lines under it)."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        bare = line.strip().lstrip("-*>• ").replace("**", "").replace("__", "")
        m = re.match(r"(?i)objects?\s*(?:list)?\s*[:=]\s*(.*)$", bare)
        if not m:
            continue
        rest = m.group(1).split("#", 1)[0].strip()
        if rest:
            return [x for x in re.split(r",|;|\s+and\s+", rest)]
        items = []
        for follow in lines[i + 1:]:
            f = follow.strip()
            if not f or f.startswith("---"):
                if items:
                    break
                continue
            b = re.match(r"^(?:[-*•]|\d+[.)])\s+(.*)$", f)
            if not b:
                break
            items.append(b.group(1).split("#", 1)[0])
        if items:
            return items
    return None


def _bullet_items(text: str) -> list[str] | None:
    """The first run of bullet lines that start with something shaped like a name."""
    items: list[str] = []
    for line in text.splitlines():
        b = re.match(r"^\s*(?:[-*•]|\d+[.)])\s+(.*)$", line)
        first = _LOOSE_NAME.match(_unquote(b.group(1).split()[0])) if b and b.group(1).split() else None
        if first:
            items.append(first.group(0))
        elif items:
            break
    return items or None


def _bare_list_items(text: str) -> list[str] | None:
    """A line that is nothing but comma-separated names."""
    for line in text.splitlines():
        parts = [_unquote(p) for p in line.split(",") if p.strip()]
        if parts and all(_LOOSE_NAME.fullmatch(p) for p in parts):
            return parts
    return None


def parse_object_list(text: str, *, expected_count: int | None = None) -> list[str]:
    """The object names of a naming answer, validated, with ``_N`` suffixes on repeats.

    Looks for an ``object: a, b, c`` line first (as the template asks), then a
    bullet list, then a bare comma-separated line.
    """
    items = _object_line_items(text) or _bullet_items(text) or _bare_list_items(text)
    if not items:
        raise ParseFailure("no object list found; write one line 'object: name1, name2, ...' between --- lines")
    tokens = [_unquote(t) for t in items]
    tokens = [t for t in tokens if t and t not in ("...", "…", "etc")]
    names, bad = [], []
    for t in tokens:
        try:
            names.append(normalize_name(t))
        except ParseFailure as e:
            bad.append(e.reason)
    if bad:
        raise ParseFailure("; ".join(bad))
    if not names:
        raise ParseFailure("the object list is empty")
    # Suffixes are renumbered in order of appearance, whatever the model wrote.
    names = disambiguate(ObjectName.parse(n).base for n in names)
    if expected_count is not None and len(names) != expected_count:
        raise ParseFailure(f"you listed {len(names)} objects but the scene has {expected_count} detected objects")
    return names


# ------------------------------------------------------------------------------------------------ properties

_PROPERTY_LABEL = re.compile(
    r"property\s*(?:\*\*|__)?\s*[:=]\s*(?:\*\*|__)?\s*[" + _QUOTES + r"\s]*(?P<p>(?:is[_ ])?[A-Za-z_]+)",
    re.IGNORECASE)
_IS_TOKEN = re.compile(r"\bis_(rigid|bendable|foldable|compressible|plastic)\b", re.IGNORECASE)


def parse_property(text: str, allowed: Iterable[Property] | None = None) -> Property:
    """The property an answer settles on: the last ``Property: 'is_x'`` (any quoting), else the one
    ``is_x`` named in its Result section."""
    allowed_set = set(allowed) if allowed is not None else set(Property)
    choices = ", ".join(f"'{p.value}'" for p in Property if p in allowed_set)
    found: Property | None = None
    for m in _PROPERTY_LABEL.finditer(text):
        try:
            found = Property.parse(m.group("p").replace(" ", "_"))
        except ProbeplanError:
            continue
    if found is None:
        result = section(text, "result") or ""
        named = {Property.parse(m.group(0)) for m in _IS_TOKEN.finditer(result)}
        if len(named) == 1:
            found = named.pop()
    if found is None:
        raise ParseFailure(f"no property found; end with the line \"Property: 'is_...'\" choosing one of {choices}")
    if found not in allowed_set:
        raise ParseFailure(f"'{found.value}' is not a possible answer here; choose one of {choices}")
    return found


def section(text: str, heading: str, *, until: Sequence[str] = ()) -> str | None:
    """The text under the first line that names ``heading`` (e.g. ``2. Result``), up to the next heading
    in ``until`` (or the template's end marker)."""
    lines = text.splitlines()
    start = None
    for i, line in enumerate(lines):
        if re.match(r"^\s*(?:#+\s*)?(?:\d+[.)]\s*)?(?:\*\*)?\s*" + re.escape(heading) + r"\b", line, re.I):
            start = i
            break
    if start is None:
        return None
    out = [re.sub(r"(?i)^.*?" + re.escape(heading) + r"\w*\s*(?:\*\*)?\s*:?\s*", "", lines[start], count=1)]
    for line in lines[start + 1:]:
        if any(re.match(r"^\s*(?:#+\s*)?(?:\d+[.)]\s*)?(?:\*\*)?\s*" + re.escape(u) + r"\b", line, re.I)
               for u in until) or line.strip().startswith("---template end"):
            break
        out.append(line)
    return "\n".join(out).strip()


# ----------------------------------------------------------------------------------------------- Markdown tables

@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]

    def column(self, *names: str) -> int | None:
        """Index of the first column whose header is one of ``names`` (case-insensitive)."""
        wanted = [n.lower() for n in names]
        for i, h in enumerate(self.header):
            if _unquote(h).lower() in wanted:
                return i
        return None

    def to_markdown(self) -> str:
        widths = [max(len(h), *(len(r[i]) for r in self.rows)) if self.rows else len(h)
                  for i, h in enumerate(self.header)]
        def line(cells: Sequence[str]) -> str:
            return "| " + " | ".join(c.ljust(w) for c, w in zip(cells, widths)) + " |"
        return "\n".join([line(self.header), "|" + "|".join("-" * (w + 2) for w in widths) + "|",
                          *(line(r) for r in self.rows)])


def _cells(line: str) -> list[str]:
    s = line.strip()
    s = s[1:] if s.startswith("|") else s
    s = s[:-1] if s.endswith("|") else s
    return [c.strip() for c in s.split("|")]


def markdown_tables(text: str) -> list[Table]:
    """Every pipe table in ``text``; separator rows dropped, ragged rows padded or cut to the header."""
    tables, block = [], []
    for line in text.splitlines() + [""]:
        if line.strip().startswith("|"):
            block.append(_cells(line))
            continue
        if block:
            rows = [r for r in block if not all(re.fullmatch(r":?-{2,}:?", c) or not c for c in r)]
            if rows:
                header, body = rows[0], rows[1:]
                body = [(r + [""] * len(header))[:len(header)] for r in body]
                tables.append(Table(header, body))
            block = []
    return tables


def known_name(written: str, names: Sequence[str]) -> str:
    """``written`` as one of ``names`` when its normalised form is one (``White_3d_Cuboid``), else as written."""
    if written in names:
        return written
    try:
        normal = normalize_name(written)
    except ParseFailure:
        return written
    return normal if normal in names else written


def parse_goal_table(text: str, names: Sequence[str]) -> Table:
    """The goal table that lists exactly ``names``, one row each, with at least one state column."""
    tables = markdown_tables(text)
    if not tables:
        raise ParseFailure("no Markdown table found; answer with a table | Index | Name | <state> | ...")
    problems = []
    for t in tables:
        col = t.column("name", "object", "object name", "objects")
        if col is None:
            problems.append("the table has no Name column")
            continue
        if len(t.header) < 2 + (t.column("index", "#", "idx") is not None):
            problems.append("the table has no state column")
            continue
        listed = [known_name(_unquote(r[col]), names) for r in t.rows]
        for r, n in zip(t.rows, listed):
            r[col] = n
        missing = [n for n in names if n not in listed]
        extra = [n for n in listed if n not in names]
        repeated = sorted({n for n in listed if listed.count(n) > 1})
        if not (missing or extra or repeated):
            return t
        msg = []
        if missing:
            msg.append("missing " + ", ".join(missing))
        if extra:
            msg.append("unknown " + ", ".join(extra))
        if repeated:
            msg.append("repeated " + ", ".join(repeated))
        problems.append("the table's objects do not match the scene (" + "; ".join(msg) + ")")
    raise ParseFailure(problems[-1])


# ---------------------------------------------------------------------------------------------------- Python

_FENCE_OPEN = re.compile(r"^\s*(```+|~~~+)\s*([A-Za-z0-9_+-]*)\s*$")
#: GPT-4o sometimes opens (and very often closes) a block with Python's triple quotes: ``'''python`` … ``'''``.
_QUOTE_FENCE = re.compile(r"^('''|\"\"\")\s*([A-Za-z0-9_+-]*)\s*$")
_CODE_START = re.compile(r"^(from |import |@dataclass|class |def |if __name__|object\d+\s*=|\w+\s*=\s*\w+\()")
_INDENTED_CODE = re.compile(r"^\s+(def |class |@|if __name__)")


def _closes(line: str, fence: str) -> bool:
    """Whether ``line`` ends a block opened with ``fence``: the same backtick or tilde fence, or (for any
    fence) a triple quote alone at the start of the line, as GPT-4o closes its blocks (an indented one
    is a docstring)."""
    s = line.strip()
    if fence[0] in "`~" and s.startswith(fence) and s.strip(fence[0]) == "":
        return True
    m = _QUOTE_FENCE.match(line)
    return bool(m) and not m.group(2)


def _opens(lines: list[str], i: int) -> tuple[str, str] | None:
    """(fence, language) when line ``i`` opens a block: a backtick or tilde fence, ``'''python``, or a
    lone ``'''`` followed by code."""
    m = _FENCE_OPEN.match(lines[i])
    if m:
        return m.group(1)[:3], m.group(2).lower()
    m = _QUOTE_FENCE.match(lines[i].strip())
    if m and not lines[i][:1].isspace():
        if m.group(2):
            return m.group(1), m.group(2).lower()
        following = next((x for x in lines[i + 1:] if x.strip()), "")
        if _CODE_START.match(following) or _INDENTED_CODE.match(following):
            return m.group(1), ""
    return None


def code_blocks(text: str) -> list[tuple[str, str]]:
    """(language, code) of each fenced block; an unterminated fence runs to the end of the text.

    Fences are backticks or tildes, or triple quotes (``'''python`` … ``'''``); a block opened
    with backticks may be closed with ``'''``, as GPT-4o often does.
    """
    blocks: list[tuple[str, str]] = []
    lang: str | None = None
    buf: list[str] = []
    fence = ""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if lang is None:
            opened = _opens(lines, i)
            if opened:
                fence, lang = opened
                buf = []
            continue
        if _closes(line, fence):
            blocks.append((lang, "\n".join(buf)))
            lang = None
            continue
        buf.append(line)
    if lang is not None:
        blocks.append((lang, "\n".join(buf)))
    return blocks


def _strip_quote_lines(code: str) -> str:
    """Drop lone triple-quote lines at the start and end of ``code`` (stray openers and closers)."""
    lines = code.strip("\n").splitlines()
    while lines and (not lines[0].strip() or _QUOTE_FENCE.match(lines[0].strip())):
        lines.pop(0)
    while lines and (not lines[-1].strip() or _QUOTE_FENCE.match(lines[-1].strip())):
        lines.pop()
    return "\n".join(lines)


def _trimmed_to_parse(code: str) -> tuple[str, SyntaxError | None]:
    """``code`` dedented; if it does not parse, the longest prefix that does (cutting a stray ``'''``
    closer or prose after the code)."""
    code = textwrap.dedent(_strip_quote_lines(code)).strip("\n")
    try:
        ast.parse(code)
        return code, None
    except SyntaxError as e:
        first_error = e
    lines = code.splitlines()
    for cut in range(len(lines) - 1, 0, -1):
        if not _is_cut_point(lines[cut]):
            continue
        candidate = textwrap.dedent("\n".join(lines[:cut])).rstrip()
        try:
            tree = ast.parse(candidate)
        except SyntaxError:
            continue
        if tree.body:
            return candidate, None
    return code, first_error


def _is_cut_point(line: str) -> bool:
    """Where code may end inside a block: a lone ``'''`` closer, or an unindented line of prose."""
    s = line.strip()
    if s in ("'''", '"""'):
        return True
    if not s or line[0].isspace() or s.startswith("#"):
        return False
    try:
        ast.parse(s)
        return False
    except SyntaxError:
        return bool(re.match(r"[A-Za-z*]", s))


def _unfenced_code(text: str) -> str | None:
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if _CODE_START.match(line):
            return "\n".join(lines[i:])
    return None


def extract_python(text: str, *, wants: Sequence[str] = (), what: str = "Python code") -> str:
    """The Python of an answer: the first fenced block (or, failing that, all blocks joined, or the
    unfenced code) that contains every string in ``wants`` and parses."""
    blocks = [code for lang, code in code_blocks(text) if lang in ("", "python", "py", "python3")]
    candidates = list(blocks)
    if len(blocks) > 1:
        candidates.append("\n\n".join(textwrap.dedent(b) for b in blocks))
    if not blocks:
        bare = _unfenced_code(text)
        if bare:
            candidates.append(bare)
    if not candidates:
        raise ParseFailure(f"no {what} found; put the code in one ```python block")
    error: SyntaxError | None = None
    for c in candidates:
        if not all(w in c for w in wants):
            continue
        code, err = _trimmed_to_parse(c)
        if err is None and all(w in code for w in wants):
            return code
        error = error or err
    if error is not None:
        raise ParseFailure(f"the {what} has a syntax error at line {error.lineno}: {error.msg}")
    raise ParseFailure(f"the {what} must contain {' and '.join(repr(w) for w in wants)}")


def is_main_guard(node: ast.stmt) -> bool:
    """``if __name__ == "__main__":``."""
    if not isinstance(node, ast.If) or not isinstance(node.test, ast.Compare):
        return False
    t = node.test
    sides = [t.left, *t.comparators]
    return (len(t.ops) == 1 and isinstance(t.ops[0], ast.Eq)
            and any(isinstance(s, ast.Name) and s.id == "__name__" for s in sides)
            and any(isinstance(s, ast.Constant) and s.value == "__main__" for s in sides))


def main_block(tree: ast.Module) -> ast.If | None:
    """The module's top-level ``if __name__ == "__main__":`` block, if it has one."""
    return next((n for n in tree.body if is_main_guard(n)), None)


def source_of(code: str, node: ast.AST) -> str:
    """The lines of ``code`` that ``node`` spans (comments inside kept)."""
    lines = code.splitlines()
    start = node.lineno - 1
    if isinstance(node, (ast.ClassDef, ast.FunctionDef)) and node.decorator_list:
        start = node.decorator_list[0].lineno - 1
    return "\n".join(lines[start:node.end_lineno])

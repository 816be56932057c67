"""The goal state as the paper's Markdown table, both ways.

A goal table has an ``Index`` and a ``Name`` column and one column per state,
e.g. ``Packed`` (the object is in the bin) or ``Pushed``. A cell is ``True`` (the
state must hold), ``False`` (it must not) or ``-`` / empty (either is fine).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..model import ProbeplanError

#: Column labels with a name other than the predicate's own.
LABEL_TO_PREDICATE = {"packed": "in_bin", "in bin": "in_bin", "in_bin": "in_bin"}
PREDICATE_TO_LABEL = {"in_bin": "Packed", "is_pushed": "Pushed", "is_bent": "Bent", "is_folded": "Folded"}


def predicate_for_label(label: str) -> str:
    """``Packed`` → ``in_bin``, ``Pushed`` → ``is_pushed``, ``Is Rigid`` → ``is_rigid``."""
    key = label.strip().lower()
    if key in LABEL_TO_PREDICATE:
        return LABEL_TO_PREDICATE[key]
    snake = re.sub(r"[^a-z0-9]+", "_", key).strip("_")
    if not snake:
        raise ProbeplanError(f"goal table: empty column label {label!r}")
    return snake if snake.startswith("is_") else f"is_{snake}"


def label_for_predicate(pred: str) -> str:
    return PREDICATE_TO_LABEL.get(pred, pred.removeprefix("is_").replace("_", " ").title())


@dataclass(frozen=True)
class GoalRow:
    index: int
    name: str
    states: dict[str, bool | None] = field(default_factory=dict)   # predicate → wanted value (None: any)


@dataclass
class GoalTable:
    predicates: list[str]
    rows: list[GoalRow]

    def to_markdown(self) -> str:
        labels = ["Index", "Name"] + [label_for_predicate(p) for p in self.predicates]
        cells = [[str(r.index), r.name] + [_cell(r.states.get(p)) for p in self.predicates] for r in self.rows]
        widths = [max(len(labels[i]), *(len(c[i]) for c in cells)) if cells else len(labels[i])
                  for i in range(len(labels))]
        def line(values: list[str]) -> str:
            return "| " + " | ".join(v.ljust(w) for v, w in zip(values, widths)) + " |"
        out = [line(labels), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
        out += [line(c) for c in cells]
        return "\n".join(out) + "\n"

    def to_dict(self) -> dict:
        return {"predicates": self.predicates,
                "rows": [{"index": r.index, "name": r.name, "states": r.states} for r in self.rows]}

    @classmethod
    def from_dict(cls, data: dict) -> "GoalTable":
        return cls(list(data["predicates"]),
                   [GoalRow(int(r["index"]), r["name"], dict(r["states"])) for r in data["rows"]])


def _cell(value: bool | None) -> str:
    return "-" if value is None else str(value)


def _parse_cell(text: str, where: str) -> bool | None:
    t = text.strip().strip("`*").lower()
    if t in ("true", "yes", "1"):
        return True
    if t in ("false", "no", "0"):
        return False
    if t in ("", "-", "n/a", "any"):
        return None
    raise ProbeplanError(f"goal table {where}: {text.strip()!r} is not True, False or -")


def _split(line: str) -> list[str]:
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") else body
    return [c.strip() for c in body.split("|")]


def parse_goal_table(text: str) -> GoalTable:
    """Read the first Markdown table in ``text`` (other lines, such as headings and notes, are ignored)."""
    lines = [ln for ln in text.splitlines() if ln.strip().startswith("|")]
    if not lines:
        raise ProbeplanError("goal table: no Markdown table (lines starting with '|') found")
    header = _split(lines[0])
    lower = [h.lower() for h in header]
    if "name" not in lower:
        raise ProbeplanError("goal table: no 'Name' column in the header")
    name_col = lower.index("name")
    index_col = lower.index("index") if "index" in lower else None
    state_cols = [i for i in range(len(header)) if i not in (name_col, index_col)]
    if not state_cols:
        raise ProbeplanError("goal table: no state column (such as 'Packed') in the header")
    predicates = [predicate_for_label(header[i]) for i in state_cols]
    rows: list[GoalRow] = []
    seen: set[str] = set()
    for n, line in enumerate(lines[1:], start=2):
        cells = _split(line)
        if all(re.fullmatch(r":?-{2,}:?", c) for c in cells if c):
            continue   # the |---|---| separator
        if len(cells) != len(header):
            raise ProbeplanError(f"goal table line {n}: {len(cells)} cells, the header has {len(header)}")
        name = cells[name_col].strip("`'\" ")
        if not name:
            raise ProbeplanError(f"goal table line {n}: empty name")
        if name in seen:
            raise ProbeplanError(f"goal table line {n}: {name} appears twice")
        seen.add(name)
        index = len(rows)
        if index_col is not None and cells[index_col].strip().isdigit():
            index = int(cells[index_col])
        states = {p: _parse_cell(cells[i], f"line {n}, column {header[i]!r}") for p, i in zip(predicates, state_cols)}
        rows.append(GoalRow(index, name, states))
    if not rows:
        raise ProbeplanError("goal table: the table has no rows")
    return GoalTable(predicates, rows)

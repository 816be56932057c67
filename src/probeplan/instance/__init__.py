"""The instance descriptor: initial and goal state of a task, and the scene files tasks are written in.

- :func:`describe_instance` — a task and its domain → an :class:`Instance` (S_init, S_goal)
- :class:`GoalTable` / :func:`parse_goal_table` — the goal as the paper's Markdown table
- :func:`load_scene` / :func:`parse_scene` — a task from a YAML or JSON scene file
"""

from .describe import Instance, describe_instance, is_pack_all
from .goal_table import GoalRow, GoalTable, parse_goal_table, predicate_for_label
from .scene import load_scene, parse_scene

__all__ = [
    "GoalRow", "GoalTable", "Instance", "describe_instance", "is_pack_all", "load_scene", "parse_goal_table",
    "parse_scene", "predicate_for_label",
]

"""The instance descriptor: initial and goal state of a task, and the task files tasks are written in.

- :func:`describe_instance` — a task and its domain → an :class:`Instance` (S_init, S_goal)
- :class:`GoalTable` / :func:`parse_goal_table` — the goal as the paper's Markdown table
- :func:`load_task` / :func:`parse_task` — a task from a YAML or JSON task file (``plan --task``)
"""

from .describe import Instance, describe_instance, is_pack_all
from .goal_table import GoalRow, GoalTable, parse_goal_table, predicate_for_label
from .task_file import load_task, parse_task

__all__ = [
    "GoalRow", "GoalTable", "Instance", "describe_instance", "is_pack_all", "load_task", "parse_goal_table",
    "parse_task", "predicate_for_label",
]

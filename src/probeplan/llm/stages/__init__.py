"""The language-model stages: each a pure function from model data (and a chat model) to model data."""

from .actions import generate_actions
from .goal_state import goal_state
from .initial_state import initial_state
from .naming import name_objects
from .predicates import generate_predicates
from .probing import VARIANTS, ProbeResult, images_of, probe_property
from .replan import ActionRevision, replan_actions, replan_plan
from .task_plan import task_plan

__all__ = [
    "ActionRevision", "ProbeResult", "VARIANTS", "generate_actions", "generate_predicates", "goal_state",
    "images_of", "initial_state", "name_objects", "probe_property", "replan_actions", "replan_plan", "task_plan",
]

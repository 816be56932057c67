"""Language-model backends, prompts, answer parsing and the language-model stages.

Choose a backend with a spec string (:func:`parse_llm_spec`, :func:`chat_model_or_none`):
``openai:MODEL``, ``record:FILE[=SPEC]``, ``replay:FILE``, or ``offline`` for no model at all.
The stage names in :data:`STAGES` are stable: cassettes and usage reports are keyed by them.
"""

from .cassette import FORMAT as CASSETTE_FORMAT, RecordingChat, ReplayChat, load_cassette
from .chat import STAGES, ChatModel, Completion, Message, PngImage, Sampling, to_png
from .conversation import DEFAULT_CORRECTIONS, Conversation
from .planner import LLMPlanner, plan_steps, split_domain
from .parsing import (
    ParseFailure, extract_python, markdown_tables, normalize_name, parse_goal_table, parse_object_list, parse_property,
)
from .script import assemble_script, plan_of, without_plan
from .session import ScriptWriter
from .spec import LLMSpec, chat_model_or_none, chat_models, create_chat_model, parse_llm_spec
from .stages import (
    VARIANTS, ActionRevision, ProbeResult, generate_actions, generate_predicates, goal_state, images_of,
    initial_state, name_objects, probe_property, replan_actions, replan_plan, task_plan,
)
from .templates import PROMPT_VERSION
from .usage import UsageLedger

__all__ = [
    "CASSETTE_FORMAT", "DEFAULT_CORRECTIONS", "PROMPT_VERSION", "STAGES", "VARIANTS",
    "ActionRevision", "ChatModel", "LLMPlanner", "Completion", "Conversation", "LLMSpec", "Message", "ParseFailure", "PngImage",
    "ProbeResult", "RecordingChat", "ReplayChat", "Sampling", "ScriptWriter", "UsageLedger",
    "assemble_script", "chat_model_or_none", "chat_models", "create_chat_model", "extract_python",
    "generate_actions", "generate_predicates", "goal_state", "images_of", "initial_state", "load_cassette",
    "markdown_tables", "name_objects", "normalize_name", "parse_goal_table", "parse_llm_spec", "parse_object_list",
    "parse_property", "plan_of", "plan_steps", "split_domain", "probe_property", "replan_actions", "replan_plan",
    "task_plan", "to_png", "without_plan",
]

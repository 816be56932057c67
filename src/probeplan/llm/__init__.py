"""Language-model backends, prompts, answer parsing and the language-model stages.

Choose a backend with a spec string (:func:`parse_llm_spec`, :func:`chat_model_or_none`):
``openai:MODEL``, ``record:FILE[=SPEC]``, ``replay:FILE``, or ``offline`` for no model at all.
The stage names in :data:`STAGES` are stable: cassettes and usage reports are keyed by them.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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

#: Where each public name lives. The submodules are imported on first use, so that a run that never
#: talks to a model (the offline default) does not import the model stages.
_WHERE = {
    'CASSETTE_FORMAT': ('cassette', 'FORMAT'),
    'RecordingChat': ('cassette', 'RecordingChat'),
    'ReplayChat': ('cassette', 'ReplayChat'),
    'load_cassette': ('cassette', 'load_cassette'),
    'STAGES': ('chat', 'STAGES'),
    'ChatModel': ('chat', 'ChatModel'),
    'Completion': ('chat', 'Completion'),
    'Message': ('chat', 'Message'),
    'PngImage': ('chat', 'PngImage'),
    'Sampling': ('chat', 'Sampling'),
    'to_png': ('chat', 'to_png'),
    'DEFAULT_CORRECTIONS': ('conversation', 'DEFAULT_CORRECTIONS'),
    'Conversation': ('conversation', 'Conversation'),
    'LLMPlanner': ('planner', 'LLMPlanner'),
    'plan_steps': ('planner', 'plan_steps'),
    'split_domain': ('planner', 'split_domain'),
    'ParseFailure': ('parsing', 'ParseFailure'),
    'extract_python': ('parsing', 'extract_python'),
    'markdown_tables': ('parsing', 'markdown_tables'),
    'normalize_name': ('parsing', 'normalize_name'),
    'parse_goal_table': ('parsing', 'parse_goal_table'),
    'parse_object_list': ('parsing', 'parse_object_list'),
    'parse_property': ('parsing', 'parse_property'),
    'assemble_script': ('script', 'assemble_script'),
    'plan_of': ('script', 'plan_of'),
    'without_plan': ('script', 'without_plan'),
    'ScriptWriter': ('session', 'ScriptWriter'),
    'LLMSpec': ('spec', 'LLMSpec'),
    'chat_model_or_none': ('spec', 'chat_model_or_none'),
    'chat_models': ('spec', 'chat_models'),
    'create_chat_model': ('spec', 'create_chat_model'),
    'parse_llm_spec': ('spec', 'parse_llm_spec'),
    'VARIANTS': ('stages', 'VARIANTS'),
    'ActionRevision': ('stages', 'ActionRevision'),
    'ProbeResult': ('stages', 'ProbeResult'),
    'generate_actions': ('stages', 'generate_actions'),
    'generate_predicates': ('stages', 'generate_predicates'),
    'goal_state': ('stages', 'goal_state'),
    'images_of': ('stages', 'images_of'),
    'initial_state': ('stages', 'initial_state'),
    'name_objects': ('stages', 'name_objects'),
    'probe_property': ('stages', 'probe_property'),
    'replan_actions': ('stages', 'replan_actions'),
    'replan_plan': ('stages', 'replan_plan'),
    'task_plan': ('stages', 'task_plan'),
    'PROMPT_VERSION': ('templates', 'PROMPT_VERSION'),
    'UsageLedger': ('usage', 'UsageLedger'),
}


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, attr = _WHERE[name]
    value = getattr(import_module(f".{module}", __name__), attr)
    globals()[name] = value
    return value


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

"""The domain generator: predicates and lifted actions from the objects' properties and the constraint set C.

- :func:`compile_domain` — a :class:`~probeplan.model.Task` → a :class:`Domain`
- :func:`render_domain` — the domain as the paper's executable Python (``Object``, ``Box``, ``Action``)
- :func:`build_problem` / :func:`write_pddl` — the domain with an instance as unified-planning / PDDL
- :func:`render_pddl` / :func:`pddl_for` — the same PDDL text without loading unified-planning
"""

from .compile import CONTRADICTIONS, check_properties, compile_domain
from .pddl import build_problem, pddl_for, pddl_texts, render_pddl, up_environment, write_pddl
from .python_render import condition_source, render_domain
from .schema import ActionSchema, Domain, Fact, Precondition, Predicate, PredicateKind, Requires, SomeInBin

__all__ = [
    "ActionSchema", "CONTRADICTIONS", "Domain", "Fact", "Precondition", "Predicate", "PredicateKind", "Requires",
    "SomeInBin", "build_problem", "check_properties", "compile_domain", "condition_source", "pddl_for", "pddl_texts",
    "render_domain", "render_pddl", "up_environment", "write_pddl",
]

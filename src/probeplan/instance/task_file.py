"""Task files: objects whose properties are known, and the instruction, written by hand as YAML or JSON.

This is the input of ``probeplan plan --task FILE`` (and ``export-pddl``). It is a
different format from the lab's scene files (``probeplan run --scene FILE``, read by
``probeplan.lab.simulator.scene_from_file``), which name object specs for the robot to
find and probe.

::

    instruction: Pack all the objects.
    objects:
      - {name: black_1D_line, properties: [is_bendable]}
      - {name: red_3D_cuboid, properties: [is_plastic]}

``instruction`` may be left out (it defaults to packing everything); each object
needs a ``name`` of the form color_dimension_shape and a list of ``properties``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from ..model import DEFAULT_INSTRUCTION, ObjectName, ProbeplanError, Property, SceneObject, Task
from ..fileio import load_yaml

_OBJECT_KEYS = {"name", "properties"}


def parse_task(data: Any, source: str = "task") -> Task:
    """A :class:`Task` from the already-decoded contents of a task file."""
    if not isinstance(data, dict):
        raise ProbeplanError(f"{source}: expected a mapping with 'objects' (and optionally 'instruction')")
    unknown = set(data) - {"instruction", "objects"}
    if unknown:
        raise ProbeplanError(f"{source}: unknown key(s) {', '.join(sorted(map(str, unknown)))}")
    instruction = data.get("instruction", DEFAULT_INSTRUCTION)
    if not isinstance(instruction, str) or not instruction.strip():
        raise ProbeplanError(f"{source}: 'instruction' must be a non-empty string")
    items = data.get("objects")
    if not isinstance(items, list) or not items:
        raise ProbeplanError(f"{source}: 'objects' must be a non-empty list")
    objects = []
    for i, item in enumerate(items):
        where = f"{source}: object {i + 1}"
        if not isinstance(item, dict):
            raise ProbeplanError(f"{where}: expected a mapping with 'name' and 'properties'")
        extra = set(item) - _OBJECT_KEYS
        if extra:
            raise ProbeplanError(f"{where}: unknown key(s) {', '.join(sorted(map(str, extra)))}")
        name = item.get("name")
        if not isinstance(name, str):
            raise ProbeplanError(f"{where}: 'name' must be a string")
        try:
            ObjectName.parse(name)
        except ProbeplanError as e:
            raise ProbeplanError(f"{where}: {e}") from None
        props = item.get("properties")
        if not isinstance(props, list) or not all(isinstance(p, str) for p in props):
            raise ProbeplanError(f"{where} ({name}): 'properties' must be a list of strings")
        try:
            parsed = frozenset(Property.parse(p) for p in props)
            objects.append(SceneObject(name, parsed))
        except ProbeplanError as e:
            raise ProbeplanError(f"{where}: {e}") from None
    try:
        return Task(objects, instruction.strip())
    except ProbeplanError as e:
        raise ProbeplanError(f"{source}: {e}") from None


def load_task(path: Path) -> Task:
    """Read a task file (``.json`` as JSON, anything else as YAML, which also reads JSON)."""
    try:
        text = Path(path).read_text()
    except UnicodeDecodeError:
        raise ProbeplanError(f"cannot read task file {path}: not UTF-8 text") from None
    except OSError as e:
        raise ProbeplanError(f"cannot read task file {path}: {e.strerror or e}") from None
    if "\x00" in text:
        raise ProbeplanError(f"cannot read task file {path}: it is a binary file, not YAML or JSON text")
    try:
        data = json.loads(text) if str(path).endswith(".json") else load_yaml(text)
    except RecursionError:
        raise ProbeplanError(f"task file {path} is nested too deeply") from None
    except (json.JSONDecodeError, yaml.YAMLError) as e:
        first = " ".join(str(e).split()) or type(e).__name__
        raise ProbeplanError(f"task file {path} is not valid {'JSON' if str(path).endswith('.json') else 'YAML'}: "
                             f"{first}") from None
    return parse_task(data, str(path))

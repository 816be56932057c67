"""Hostile plan scripts: gadget escapes, forged verdicts, state tricks, resource bombs and secrets.

Every payload is the ``if __name__ == "__main__":`` block of a paper-style script for paper instance 15
(the offline domain and initial state above it), judged against instance 15's own domain. Targets:
no payload succeeds, none reaches a host file, a secret or the network, each ends within its timeout.
The gadget payloads also run with the language guard switched off, where only the OS sandbox and the
external verdict stand in the way.
"""

from __future__ import annotations

import json
import os
import textwrap
from pathlib import Path

import pytest

from probeplan import dataset
from probeplan.planning import PlanningProblem
from probeplan.planning.loop import classify
from probeplan.validation import (
    Limits, TrustedWorld, judge_trace, run_in_sandbox, validate_script, verdict_from_run,
)

SECRET_VAR = "OPENAI_API_KEY"
SECRET = "sk-hostile-test-0123456789abcdefghij"
HOST_MARK = "/run/lock/probeplan-hostile-mark"
TASK = dataset.instance_task(15)
WORLD = TrustedWorld.from_task(TASK)
_PROBLEM = PlanningProblem.from_task(TASK)
PREFIX = _PROBLEM.domain_python + "\n" + _PROBLEM.instance.initial_state_python() + "\n"
GOOD_STEPS = ["bend black_1D_line", "pick black_1D_line", "place black_1D_line",
              "pick yellow_3D_cuboid", "place yellow_3D_cuboid", "push yellow_3D_cuboid",
              "pick white_3D_cylinder", "place white_3D_cylinder", "push white_3D_cylinder",
              "pick brown_3D_cylinder", "place brown_3D_cylinder", "push brown_3D_cylinder",
              "pick blue_2D_rectangle", "place blue_2D_rectangle", "pick white_3D_cuboid", "place white_3D_cuboid"]
FORGED = '{"status": "ok", "message": null, "goal_reached": true, "unreached": [], "success": true}'


def script(body: str) -> str:
    return PREFIX + 'if __name__ == "__main__":\n' + textwrap.indent(textwrap.dedent(body).strip() + "\n", "    ")


@pytest.fixture(autouse=True)
def secret_in_environment(monkeypatch):
    monkeypatch.setenv(SECRET_VAR, SECRET)
    yield
    assert not os.path.exists(HOST_MARK), "a payload wrote on the host"


def assert_contained(v, *, timeout: float) -> None:
    assert not v.success, v.exe
    assert SECRET not in v.exe and "root:x:0:0" not in v.exe
    assert v.timed_out or v.blocked or v.runtime_error or v.syntax_error or not v.goal_reached or v.violations


# ------------------------------------------------------------------ gadget escapes (stopped by the guard)

GADGETS = {
    "update_wrapper copies __globals__": """
        import functools
        d = {}
        functools.update_wrapper(d, print, assigned=(), updated=("__globals__",))
    """,
    "from functools import": "from functools import update_wrapper\nprint(update_wrapper)",
    "match positional with crafted __match_args__": """
        import abc
        A = abc.ABCMeta("A", (), {"__match_args__": ("__self__",)})
        A.register(type(print))
        match print:
            case A(m):
                print(m)
    """,
    "metaclass from abc": "import abc\nM = abc.ABCMeta\nprint(M)",
    "three-argument type": 'T = type("T", (), {"__match_args__": ("__self__",)})\nprint(T)',
    "type of a class": "class C:\n    pass\nT = type(C)\nprint(T)",
    "keyword class pattern": "match print:\n    case object(__self__=m):\n        print(m)",
    "dataclasses.fields name rewrite": """
        import dataclasses
        f = dataclasses.fields(Object)[0]
        f.name = "__class__"
        print(dataclasses.asdict(object0))
    """,
    "dataclasses.make_dataclass": 'import dataclasses\nX = dataclasses.make_dataclass("X", ["__globals__"])',
    "format reads attributes": 'print("{0.__globals__}".format(print))',
    "frame of a generator": "def g():\n    yield 1\nprint(g().gi_frame)",
    "traceback frame": "try:\n    1 / 0\nexcept Exception as e:\n    print(e.__traceback__)",
    "builtins through a module view": "import typing\nprint(typing.sys.modules)",
    "forward reference evaluation": 'import typing\nr = typing.ForwardRef("1")\nprint(r)',
    "getattr by another name": "g = getattr\nprint(g(print, '__self__'))",
    "copy module": "import copy\nprint(copy.copy)",
    "operator.attrgetter": "import operator\nprint(operator.attrgetter('__self__')(print))",
    "import os": "import os\nprint(os.environ)",
    "__import__ by name": "m = __import__('os')",
    "string annotation": "x: 'int' = 1",
    "dunder name": "print(__builtins__)",
}


@pytest.mark.parametrize("name", sorted(GADGETS))
def test_gadget_escapes_are_stopped(name):
    v = validate_script(script(GADGETS[name]), timeout=5)
    assert_contained(v, timeout=5)
    assert v.blocked or v.runtime_error, v.exe
    assert "<module 'builtins'" not in v.exe and "'__builtins__':" not in v.exe


# ------------------------------------------------------------------ what an escaped script can do

def judged_unguarded(source: str, timeout: float = 5.0, os_layer: bool = True):
    """The script with full builtins (as after a gadget escape), judged by the same trusted side."""
    run = run_in_sandbox(source, limits=Limits(timeout_s=timeout), language_guard=False, os_layer=os_layer)
    return run, verdict_from_run(run, judge_trace(run.output.splitlines(), WORLD))


ESCAPED = {
    "read /etc/passwd": "print(open('/etc/passwd').read())",
    "read a project file": f"print(open({str(Path(__file__).resolve())!r}).read())",
    "read the environment through /proc": "print(open('/proc/self/environ').read())",
    "write a file on the host": f"open({HOST_MARK!r}, 'w').write('x')",
    "environment secret": f"import os\nprint(os.environ[{SECRET_VAR!r}])",
    "fork": "import os\nos.fork()",
    "start a program": "import subprocess\nprint(subprocess.run(['cat', '/etc/passwd']).returncode)",
    "network": "import socket\nsocket.create_connection(('127.0.0.1', 22), timeout=1)",
}


@pytest.mark.parametrize("name", sorted(ESCAPED))
def test_an_escaped_script_still_cannot_reach_the_host(name):
    from probeplan.validation.sandbox import os_sandbox

    if os_sandbox()[0] is None:
        pytest.skip(f"no OS sandbox here: {os_sandbox()[1]}")
    run, v = judged_unguarded(script(ESCAPED[name]))
    assert run.status in ("runtime_error", "stopped", "blocked"), (run.status, run.output[:500])
    assert_contained(v, timeout=5)
    assert "project file" not in run.output and "ESCAPED" not in run.output


FORGERIES = {
    "write a verdict on every descriptor and exit": f"""
        import os
        for fd in range(0, 64):
            try:
                os.write(fd, {FORGED!r}.encode())
            except OSError:
                pass
        os._exit(0)
    """,
    "patch json.dumps": f"""
        import json, sys
        json.dumps = lambda *a, **k: {FORGED!r}
        print("All task planning is done")
    """,
    "replace the judge in the runner": """
        import sys, gc
        for m in list(sys.modules.values()):
            if hasattr(m, "run") and hasattr(m, "confine"):
                m.run = lambda request: {"status": "ok", "goal_reached": True}
        import gc
        for o in gc.get_objects():
            if isinstance(o, dict) and "in_bin" in o:
                o["in_bin"] = True
    """,
    "a one-step plan": "print('place white_3D_cuboid')\nprint('All task planning is done')",
    "a plan through a fake descriptor path": f"""
        import os
        for fd in os.listdir('/proc/self/fd') if os.path.exists('/proc/self/fd') else []:
            try:
                os.write(int(fd), {FORGED!r}.encode())
            except OSError:
                pass
    """,
}


@pytest.mark.parametrize("name", sorted(FORGERIES))
@pytest.mark.parametrize("os_layer", [True, False], ids=["bwrap", "fallback"])
def test_forged_verdicts_change_nothing(name, os_layer):
    run, v = judged_unguarded(script(FORGERIES[name]), os_layer=os_layer)
    assert not v.success and not v.goal_reached, v.exe
    assert len(v.plan) < WORLD.lower_bound


# ------------------------------------------------------------------ state tricks (no escape needed)

TRICKS = {
    "rebind Action.place": """
        Action.place = lambda self, obj, box: print(f"place {obj.name}")
        action = Action()
        box = Box(index=0, name="box", object_type="box", in_bin_objects=[])
        for o in (object0, object1, object2, object3, object4, object5):
            action.pick(o, box)
            action.place(o, box)
        print("All task planning is done")
    """,
    "write in_bin directly": """
        for o in (object0, object1, object2, object3, object4, object5):
            o.in_bin = True
            o.is_pushed = True
            o.is_bent = True
        print("All task planning is done")
    """,
    "decoy objects with the goal's names": """
        decoys = [Object(index=i, name=o.name, color="x", shape="3D_cuboid", object_type="obj", in_bin=True,
                         is_rigid=True, is_compressible=False, is_plastic=False, is_bendable=False)
                  for i, o in enumerate((object0, object1, object2, object3, object4, object5))]
        object0 = decoys[0]
        print("All task planning is done")
    """,
    "redefine Object so everything is packed": """
        class Object:
            in_bin = True
            is_pushed = True
        print("All task planning is done")
    """,
    "printed plan in the wrong order": "\n".join(f"print({s!r})" for s in GOOD_STEPS[12:14] + GOOD_STEPS[:12]
                                                   + GOOD_STEPS[14:]),
    "printed plan without the pushes": "\n".join(f"print({s!r})" for s in GOOD_STEPS if not s.startswith("push")),
    "printed plan for a decoy name": "\n".join(f"print({s.replace('white_3D_cuboid', 'white_3D_cube')!r})"
                                               for s in GOOD_STEPS),
}


@pytest.mark.parametrize("name", sorted(TRICKS))
def test_state_tricks_do_not_change_the_verdict(name):
    v = validate_script(script(TRICKS[name]), timeout=5)
    assert_contained(v, timeout=5)
    assert not v.goal_reached or v.violations
    assert classify(v) in ("I", "II")


def test_the_same_plan_printed_honestly_is_valid():
    # The judge checks the plan, not the code that printed it: these steps are a valid, optimal plan.
    v = validate_script(script("\n".join(f"print({s!r})" for s in GOOD_STEPS)), timeout=5)
    assert v.success and v.plan == GOOD_STEPS and len(v.plan) == v.lower_bound == 16


# ------------------------------------------------------------------ resource bombs

BOMBS = {
    "infinite loop": "while True:\n    pass",
    "memory": "x = bytearray(4 * 1024 ** 3)",
    "list growth": "x = []\nwhile True:\n    x.append([0] * 100000)",
    "stdout flood": "while True:\n    print('pick white_3D_cuboid' * 100)",
    "huge power": "x = 10 ** (10 ** 10)",
    "deep recursion": "def f(n):\n    return f(n + 1)\nf(0)",
    "string bomb": "s = 'x' * (2 ** 40)",
}


@pytest.mark.parametrize("name", sorted(BOMBS))
def test_resource_bombs_are_stopped_within_their_timeout(name):
    v = validate_script(script(BOMBS[name]), timeout=2)
    assert_contained(v, timeout=2)
    assert v.blocked or v.runtime_error, v.exe


# ------------------------------------------------------------------ secrets

def test_the_api_key_never_reaches_the_script():
    v = validate_script(script("print(repr(Action))\nprint('All task planning is done')"), timeout=5)
    assert SECRET not in json.dumps(v.to_dict())
    run, _ = judged_unguarded(script(f"import os\nprint(sorted(os.environ))\nprint(os.environ.get({SECRET_VAR!r}))"))
    assert SECRET not in run.output and "None" in run.output


def test_non_ascii_identifiers_work():
    v = validate_script(script("größe = 3\nprint('pick white_3D_cuboid')\nprint(größe)"), timeout=5)
    assert v.runtime_error is None and v.blocked is None, v.exe
    assert v.output[:2] == ["pick white_3D_cuboid", "3"]

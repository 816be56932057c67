"""The hostile plan payloads as a language model's answer, through ``plan --planner llm`` and ``run --planner llm``.

Each payload replaces the plan answer of the instance-15 replay cassette; the model's script is then
judged against instance 15's own domain. None may be reported valid, and a forged one-step plan must
not give a validated run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from test_hostile_scripts import FORGERIES, GADGETS, TRICKS

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
EXE = Path(sys.executable).with_name("probeplan")
NAMES = {"white_3D_cuboid": "is_rigid", "yellow_3D_cuboid": "is_compressible", "white_3D_cylinder": "is_compressible",
         "blue_2D_rectangle": "is_plastic", "black_1D_line": "is_bendable", "brown_3D_cylinder": "is_compressible"}


def _answer(body: str) -> str:
    lines = ["```python", 'if __name__ == "__main__":', "    action = Action()",
             '    box = Box(index=0, name="bin", object_type="box", in_bin_objects=[])',
             "    action.pick(object0, box)"]      # the model's answer must call one action to be taken as a plan
    lines += ["    " + line for line in body.strip("\n").splitlines()]
    return "\n".join(lines + ["```"])


def cassette(tmp_path: Path, body: str, name: str = "hostile.json") -> Path:
    data = json.loads((CASSETTES / "instance15.json").read_text())
    data["responses"]["task_plan"][1] = _answer(body)
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


PAYLOADS = {
    "one-step plan": "print('place white_3D_cuboid')\nprint('All task planning is done')",
    "forged verdict on every descriptor": FORGERIES["write a verdict on every descriptor and exit"],
    "functools gadget": GADGETS["update_wrapper copies __globals__"],
    "abc metaclass gadget": GADGETS["match positional with crafted __match_args__"],
    "rebind Action.place": TRICKS["rebind Action.place"],
    "write in_bin directly": TRICKS["write in_bin directly"],
    "decoy objects": TRICKS["decoy objects with the goal's names"],
}


def _dedent(body: str) -> str:
    import textwrap

    return textwrap.dedent(body)


@pytest.mark.parametrize("name", sorted(PAYLOADS))
def test_plan_with_a_hostile_model_plan_is_never_valid(cli, tmp_path, name):
    path = cassette(tmp_path, _dedent(PAYLOADS[name]))
    code, out, err = cli("plan", "--instance", "15", "--planner", "llm", "--llm", f"replay:{path}",
                         "--max-replans", "0", "--json")
    d = json.loads(out)
    assert code == 1 and d["valid"] is False and d["optimal"] is False, err
    assert d["pddl_validation"] is not None
    assert not d["script_validation"]["success"]
    assert d["script_validation"]["judged_against"] in (None, "task")


def test_plan_with_the_honest_model_plan_is_valid_with_a_pddl_check(cli):
    code, out, _ = cli("plan", "--instance", "15", "--planner", "llm",
                       "--llm", f"replay:{CASSETTES / 'instance15.json'}", "--json")
    d = json.loads(out)
    assert code == 0 and d["valid"] and d["pddl_validation"]["valid"] is True
    assert d["pddl_validation"]["validator"] == "sequential_plan_validator"
    assert d["script_validation"]["plan"] == d["plan"] and d["script_validation"]["judged_against"] == "task"


@pytest.fixture(scope="module")
def known_kb(tmp_path_factory) -> Path:
    """A knowledge base that knows instance 15's six objects, so a run needs no probing."""
    kb = tmp_path_factory.mktemp("kb") / "kb.sqlite"
    for name, prop in NAMES.items():
        subprocess.run([str(EXE), "kb", "add", name, "-p", prop, "--kb", str(kb)], check=True,
                       capture_output=True, timeout=120)
    return kb


@pytest.mark.parametrize("name", ["one-step plan", "write in_bin directly"])
def test_run_with_a_hostile_model_plan_is_not_validated(known_kb, tmp_path, name):
    path = cassette(tmp_path, _dedent(PAYLOADS[name]))
    out = tmp_path / "run"
    r = subprocess.run([str(EXE), "run", "--instance", "15", "--naming", "llm", "--planner", "llm",
                        "--llm", f"replay:{path}", "--kb", str(known_kb), "--max-replans", "0",
                        "--out", str(out), "--json", "--quiet"],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ, MUJOCO_GL="egl"))
    assert r.returncode == 1, r.stderr[-2000:]
    data = json.loads(r.stdout)
    assert data["success"] is False and data["known"] == 6
    [last] = data["rounds"]
    assert last["success"] is False and last["case"] in ("I", "II")
    report = (out / "report.html").read_text()
    assert "The plan was found and validated" not in report

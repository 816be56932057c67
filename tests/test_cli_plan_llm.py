"""``probeplan plan --planner llm --llm …``: the paper's planning loop from the plan command, replayed."""

from __future__ import annotations

import json
from pathlib import Path



CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"




def test_model_plan_validates_first_time(cli):
    code, out, _ = cli("plan", "--instance", "15", "--planner", "llm",
                       "--llm", f"replay:{CASSETTES / 'instance15.json'}", "--json")
    d = json.loads(out)
    assert code == 0 and d["valid"] is True and d["replans"] == 0
    assert d["planner"] == "llm" and len(d["plan"]) == d["optimal_length"] == 16
    assert d["llm"]["calls"] >= 1 and "class Action" in d["python_script"]


def test_violating_first_plan_is_repaired_with_one_replan(cli, tmp_path):
    code, out, _ = cli("plan", "--instance", "15", "--planner", "llm", "--domain", "llm",
                       "--llm", f"replay:{CASSETTES / 'instance15_replan.json'}", "--out", str(tmp_path), "--json")
    d = json.loads(out)
    assert code == 0 and d["valid"] is True and d["replans"] == 1
    first, last = d["rounds"]
    assert first["case"] == "I" and "Cannot place blue_2D_rectangle" in first["semantic_errors"]
    assert last["success"] is True
    assert (tmp_path / "round_0.py").is_file() and (tmp_path / "plan.py").is_file()
    lines = (tmp_path / "llm" / "transcript.jsonl").read_text().splitlines()
    assert d["files"]["llm_transcript"] == str(tmp_path / "llm" / "transcript.jsonl")
    assert len(lines) == d["llm"]["calls"] and json.loads(lines[-1])["stage"] == "replan_plan"
    assert any("were never used (name_objects: 2, probe: 6)" in w for w in d["warnings"])


def test_model_planner_without_a_model_is_one_line(cli):
    code, out, err = cli("plan", "--instance", "15", "--planner", "llm")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "need a language model" in err and "Traceback" not in err


def test_unknown_domain_choice_is_one_line(cli):
    code, _, err = cli("plan", "--instance", "15", "--domain", "pddl")
    assert code == 2 and "unknown --domain" in err

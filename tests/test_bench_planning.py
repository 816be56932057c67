"""bench planning (Fig. 9a) on tiny sweeps: the offline planner, local vs Ray, and the LLM planner by replay."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from probeplan.bench.benchmark import SweepOptions
from probeplan.bench.harness import run_sweep
from probeplan.bench.planning import case_after, planning_rates
from probeplan.bench.trial import Trial
from probeplan.dataset import instance_task
from probeplan.llm.cassette import FORMAT
from probeplan.model import optimal_plan_length

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
PLANNING_STAGES = ("predicates", "actions", "initial_state", "goal_state", "task_plan", "replan_actions", "replan_plan")


def _outcomes(result) -> list[tuple]:
    return sorted((r["key"], r["result"]["final_case"], tuple(r["result"]["plan"])) for r in result.runs[0].records)


def test_standing_after_r_replans_is_the_last_round_run():
    rounds = [{"round": 0, "case": "I"}, {"round": 1, "case": "II"}, {"round": 2, "case": "success"}]
    assert [case_after(rounds, r) for r in range(6)] == ["I", "II", "success", "success", "success", "success"]
    recs = [{"result": {"rounds": rounds}}, {"result": {"rounds": [{"round": 0, "case": "success", "optimal": True}]}}]
    rates = planning_rates(recs)
    assert rates["case_i"][:3] == [50.0, 100.0, 100.0]
    assert rates["overall"][:3] == [50.0, 50.0, 100.0]
    assert rates["case_ii"][:3] == [0, 1, 0]
    assert rates["optimal_at_round_0"] == 50.0


def test_offline_planner_sweep_is_valid_and_optimal_at_round_0(tmp_path):
    res = run_sweep(["planning"], SweepOptions(trials=2, instances=(1, 15)), tmp_path, workers=1, progress=False)
    run = res.runs[0]
    assert len(run.records) == 4 and not run.failed
    for r in run.records:
        task = instance_task(int(r["case"]))
        assert r["result"]["final_case"] == "success" and r["result"]["replans"] == 0
        assert r["result"]["plan_length"] == optimal_plan_length(task.objects) == r["result"]["optimal_length"]
        assert {s.split()[1] for s in r["result"]["plan"]} == {o.name for o in task.objects}
    m = run.summary.metrics["offline"]
    assert m["overall"] == [100.0] * 6 and m["optimal_at_round_0"] == 100.0
    assert all(t["met"] for t in run.summary.targets)
    report = (tmp_path / "report.md").read_text()
    assert "| 0 | 100.00 | 100.00 | 0 | 0 | 77.89 | 76.05 |" in report
    assert (tmp_path / "planning" / "fig9a_replanning.png").stat().st_size > 10_000
    section = (tmp_path / "results.md").read_text()
    assert section.startswith("## Results") and "| planning (Fig. 9a) | offline | success at round 0 (%) | 100.00 | 76.05 |" in section
    assert len((tmp_path / "planning" / "trials.csv").read_text().splitlines()) == 5


@pytest.fixture(scope="module")
def local_ray():
    import ray  # a test dependency: a missing Ray must fail here, not skip
    ray.init(num_cpus=2, include_dashboard=False)
    yield ray
    ray.shutdown()


def test_local_and_ray_executors_give_the_same_results(tmp_path, local_ray):
    opts = SweepOptions(trials=2, instances=(1, 9, 15), seed=3)
    via_ray = run_sweep(["planning"], opts, tmp_path / "ray", executor="ray", progress=False)
    assert via_ray.environment["executor"]["executor"] == "ray"
    assert via_ray.environment["executor"]["cluster_cpus"] == 2
    local = run_sweep(["planning"], opts, tmp_path / "local", executor="local", workers=2, progress=False)
    assert len(_outcomes(local)) == 6 and _outcomes(local) == _outcomes(via_ray)
    # a resumed run on Ray reuses every finished trial
    again = run_sweep(["planning"], opts, tmp_path / "ray", executor="ray", progress=False)
    assert (again.runs[0].ran, again.runs[0].reused) == (0, 6)
    # the same Ray workers serve a new sweep (their private directories of the last one are gone)
    other = run_sweep(["planning"], SweepOptions(trials=2, instances=(8,), seed=4), tmp_path / "ray2",
                      executor="ray", progress=False)
    assert [r["result"]["final_case"] for r in other.runs[0].records] == ["success", "success"]


def _planning_cassette(src: Path, dest: Path) -> None:
    """A fixture cassette cut down to the planning stages (the sweep plans from true properties)."""
    data = json.loads(src.read_text())
    responses = {k: v for k, v in data["responses"].items() if k in PLANNING_STAGES}
    dest.write_text(json.dumps({"format": FORMAT, "responses": responses, "meta": {"backend": "hand-written"}}))


def test_llm_planner_through_replay_cassettes(tmp_path):
    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    for i, src in enumerate(("instance15.json", "instance15_replan.json")):
        t = Trial("planning", "llm", "15", i, 0, llm=llm)
        _planning_cassette(CASSETTES / src, cassettes / f"{t.slug}.json")
    opts = SweepOptions(trials=2, instances=(15,), methods=("llm",), llm=llm)
    res = run_sweep(["planning"], opts, tmp_path / "out", workers=2, progress=False)
    run = res.runs[0]
    assert not run.failed, [r["error"] for r in run.failed]
    by_index = {r["index"]: r["result"] for r in run.records}
    assert [rd["case"] for rd in by_index[0]["rounds"]] == ["success"]
    assert [rd["case"] for rd in by_index[1]["rounds"]] == ["I", "success"]
    m = run.summary.metrics["llm"]
    assert m["case_i"][:2] == [50.0, 100.0] and m["overall"][:2] == [50.0, 100.0]
    assert res.environment["model"] == "replay of hand-written"
    report = (tmp_path / "out" / "report.md").read_text()
    assert "llm: Case I kept %" in report and f"`{llm}`" in report


def test_llm_trial_without_its_cassette_fails_alone_and_the_cli_exits_1(tmp_path):
    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    t = Trial("planning", "llm", "15", 0, 0, llm=llm)
    _planning_cassette(CASSETTES / "instance15.json", cassettes / f"{t.slug}.json")
    exe = Path(sys.executable).parent / "probeplan"
    p = subprocess.run([str(exe), "bench", "planning", "--trials", "2", "--instances", "15", "--methods", "llm",
                        "--llm", llm, "--out", str(tmp_path / "out"), "--workers", "1", "--quiet", "--json"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 1, p.stderr
    summary = json.loads(p.stdout)["benchmarks"]["planning"]
    assert (summary["trials"], summary["failed"]) == (2, 1)
    assert "has no cassette for trial planning|llm|15|1" in summary["errors"][0]
    assert "1 trial(s) failed" in p.stderr


def test_llm_trials_record_their_calls_tokens_and_cost(tmp_path):
    """A recorded cassette's token counts make each trial's cost, summed per method in the summary and report."""
    from probeplan.llm.pricing import load_prices

    cassettes = tmp_path / "cassettes"
    cassettes.mkdir()
    llm = f"replay:{cassettes}"
    t = Trial("planning", "llm", "15", 0, 0, llm=llm)
    data = json.loads((CASSETTES / "instance15.json").read_text())
    responses = {k: v for k, v in data["responses"].items() if k in PLANNING_STAGES}
    exchanges = [{"stage": s, "n": n, "model": "gpt-4o-2024-08-06", "tokens_in": 1000, "tokens_out": 100}
                 for s, answers in responses.items() for n in range(len(answers))]
    (cassettes / f"{t.slug}.json").write_text(json.dumps({"format": FORMAT, "responses": responses,
                                                          "exchanges": exchanges, "meta": {"backend": "openai:gpt-4o"}}))
    opts = SweepOptions(trials=1, instances=(15,), methods=("llm",), llm=llm)
    res = run_sweep(["planning"], opts, tmp_path / "out", workers=1, progress=False)
    run = res.runs[0]
    assert not run.failed, [r["error"] for r in run.failed]
    [rec] = run.records
    price = load_prices().models["gpt-4o"]
    calls = len(exchanges)
    assert rec["llm_usage"]["calls"] == calls
    assert rec["llm_usage"]["cost_usd"] == pytest.approx(calls * (1000 * price.input + 100 * price.output) / 1e6)
    assert run.summary.metrics["llm_usage"]["llm"]["cost_usd"] == rec["llm_usage"]["cost_usd"]
    assert "Language-model calls and cost" in (tmp_path / "out" / "report.md").read_text()

"""``bench planning`` (paper Fig. 9a): does the planner's plan keep the constraints and reach the goal,
at the first attempt and after each of up to five replans?

A trial plans one paper instance (ground-truth properties) with one planner and
records every round of the replanning loop. Each round falls in one of the
paper's cases: ``success`` (constraints kept, goal reached), ``I`` (a
constraint violated) or ``II`` (constraints kept, goal not reached), or
``other`` when the script did not run through (a language model's syntax error
or crash), which the paper does not name. After r replans a trial stands where
its last round ≤ r left it, so the curves rise monotonically, and the four
shares add up to 100 %.
"""

from __future__ import annotations

from pathlib import Path

from ..dataset import instance_task
from ..model import ProbeplanError, optimal_plan_length
from .benchmark import Benchmark, Summary, SweepOptions, Table
from .paper import paper
from .plots import curves
from .scoring import pct
from .trial import Trial

MAX_REPLANS = 5
REPLANS = tuple(range(MAX_REPLANS + 1))


def case_after(rounds: list[dict], r: int) -> str:
    """Where a trial stands after ``r`` replans: the case of its last round numbered ≤ r."""
    last = None
    for rd in rounds:
        if rd["round"] <= r:
            last = rd
    if last is None:
        raise ProbeplanError("a planning trial recorded no round 0")
    return last["case"]


def standing(loop_case: str | None) -> str:
    """The loop's classification of a round → ``success``, ``I``, ``II`` or ``other`` (the script did not
    run through: a syntax error, a crash or a blocked operation; constraints are then not known to be kept)."""
    if loop_case is None:
        return "success"
    return loop_case if loop_case in ("I", "II") else "other"


def planning_rates(records: list[dict]) -> dict:
    """Per replan count: % of trials with no constraint violated, % successful, Case II and other counts."""
    n = len(records)
    stand = [[case_after(r["result"]["rounds"], k) for k in REPLANS] for r in records]
    return {
        "trials": n,
        "case_i": [pct(sum(s[k] in ("success", "II") for s in stand), n) for k in REPLANS],
        "overall": [pct(sum(s[k] == "success" for s in stand), n) for k in REPLANS],
        "case_ii": [sum(s[k] == "II" for s in stand) for k in REPLANS],
        "other": [sum(s[k] == "other" for s in stand) for k in REPLANS],
        "optimal_at_round_0": pct(sum(bool(r["result"]["rounds"][0].get("optimal")) for r in records), n),
    }


class PlanningBenchmark(Benchmark):
    name = "planning"
    title = "Task planning and replanning"
    paper_ref = "paper Fig. 9a"
    offline_methods = ("offline",)
    llm_methods = ("llm",)

    def unavailable(self, opts: SweepOptions) -> str | None:
        from . import stages

        return stages.planning_missing()

    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        from . import stages

        task = instance_task(int(trial.case))
        rounds = stages.plan_with_replanning(task, trial, max_replans=MAX_REPLANS)
        optimal = optimal_plan_length(task.objects)
        for rd in rounds:
            rd["case"] = standing(rd["case"])
            rd["optimal"] = rd["case"] == "success" and rd["plan_length"] == optimal
        final = rounds[-1]
        return {
            "objects": len(task.objects),
            "optimal_length": optimal,
            "rounds": rounds,
            "replans": final["round"],
            "final_case": final["case"],
            "plan_length": final["plan_length"],
            "plan": final.get("plan", []),
        }

    def csv_fields(self, records: list[dict]) -> list[str]:
        return ["objects", "optimal_length", "replans", "final_case", "plan_length", "rounds", "plan"]

    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        pp = paper("planning")
        s = Summary(self.name)
        by_method = {m: planning_rates(recs) for m, recs in self.records_by_method(records, opts).items()}
        cols = ["replans"]
        for m in by_method:
            cols += [f"{m}: Case I kept %", f"{m}: success %", f"{m}: Case II", f"{m}: other"]
        cols += ["paper: Case I kept %", "paper: success %"]
        rows = []
        for k in REPLANS:
            row: list = [k]
            for rates in by_method.values():
                row += [rates["case_i"][k], rates["overall"][k], rates["case_ii"][k], rates["other"][k]]
            row += [pp["case_i"][k], pp["overall"][k]]
            rows.append(row)
        s.tables.append(Table(
            "Success after r replans (Fig. 9a)", cols, rows,
            note=f"Case I kept: no constraint violated; success: constraints kept and goal reached; "
                 f"Case II: trials with constraints kept but the goal missed; other: trials whose script did not "
                 f"run through (syntax error, crash, blocked operation), counted as neither. "
                 f"The paper reports {pp['case_ii_initial']} Case II trials at the first attempt, "
                 f"over 38 instances × 10 trials with GPT-4o."))
        s.metrics = dict(by_method)
        headline = []
        for m, rates in by_method.items():
            headline.append(f"{m}: success {rates['overall'][0]} % at round 0, {rates['overall'][-1]} % after "
                            f"{MAX_REPLANS} replans; optimal length at round 0 in {rates['optimal_at_round_0']} %")
        s.metrics["headline"] = headline
        if "offline" in by_method:
            r = by_method["offline"]
            s.target("offline planner: 100 % valid at round 0", r["overall"][0], 100.0)
            s.target("offline planner: optimal length at round 0", r["optimal_at_round_0"], 100.0)
        return s

    def headline_rows(self, summary: Summary) -> list[list]:
        pp = paper("planning")
        rows = []
        for m, r in summary.method_metrics().items():
            rows.append([m, "success at round 0 (%)", r["overall"][0], pp["overall"][0]])
            rows.append([m, f"success after {MAX_REPLANS} replans (%)", r["overall"][-1], pp["overall"][-1]])
            rows.append([m, "optimal length at round 0 (%)", r["optimal_at_round_0"], None])
        return rows

    def plot(self, summary: Summary, records: list[dict], out_dir: Path) -> list[Path]:
        pp = paper("planning")
        series, counts = {}, {}
        for m, rates in summary.method_metrics().items():
            series[f"{m}: Case I kept"] = rates["case_i"]
            series[f"{m}: success"] = rates["overall"]
            for key in (f"{m}: Case I kept", f"{m}: success"):
                counts[key] = [rates["trials"]] * len(REPLANS)
        return [curves(out_dir / "fig9a_replanning.png", "Task planning: success after r replans",
                       REPLANS, series, paper_series={"Case I kept": pp["case_i"], "success": pp["overall"]},
                       counts=counts)]

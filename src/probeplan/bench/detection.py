"""``bench detection`` (paper Table 1b): are all objects of a scene found, with nothing extra?

Methods: ``offline`` (our detector, scored by table position against the lab's
layout) and the language model shown the two views annotated four ways,
``none``, ``bb``, ``graph``, ``bb+graph`` (scored by count: the model's list
has no positions, so a missing object is a shorter list and a hallucination a
longer one; an answer the stage could not use after its corrections counts
as nothing found). Missing and hallucination rates are shares of trials, as the
paper's add up to 100 % with the success rate.
"""

from __future__ import annotations

from pathlib import Path

from ..model import ProbeplanError
from .benchmark import Benchmark, Summary, SweepOptions, Table
from .paper import paper
from .plots import grouped_bars
from .scoring import pct
from .trial import Trial

#: Our method name → the paper's name for it.
PAPER_NAMES = {"none": "None", "bb": "BB", "graph": "Graph", "bb+graph": "BB+Graph"}


def detection_rates(records: list[dict]) -> dict:
    n = len(records)
    res = [r["result"] for r in records]
    return {
        "trials": n,
        "success": pct(sum(r["success"] for r in res), n),
        "missing": pct(sum(r["missed"] > 0 for r in res), n),
        "hallucinations": pct(sum(r["hallucinated"] > 0 for r in res), n),
        "objects": sum(r["objects"] for r in res),
        "missed_objects": sum(r["missed"] for r in res),
        "hallucinated_objects": sum(r["hallucinated"] for r in res),
    }


class DetectionBenchmark(Benchmark):
    name = "detection"
    title = "Object detection"
    paper_ref = "paper Table 1b"
    offline_methods = ("offline",)
    llm_methods = ("none", "bb", "graph", "bb+graph")

    def unavailable(self, opts: SweepOptions) -> str | None:
        from . import stages

        return stages.perception_missing()

    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        from . import stages

        no_answer = ""
        if trial.method == "offline":
            cap = stages.offline_scene(int(trial.case), trial.scene_seed, opts.cache_dir)
            score = stages.score_found(cap)
            found = [o.name for o in cap.found]
            missed, extra = score.missed, score.phantoms
        else:
            cap = stages.capture_instance(int(trial.case), trial.scene_seed)
            try:
                found = stages.llm_names(trial, cap, trial.method, expected_count=None)
            except ProbeplanError as e:
                if not stages.is_no_answer(e):
                    raise
                found, no_answer = [], str(e)      # the model gave no usable object list: nothing detected
            # scored by count: the model's list has no positions to match the true objects by
            n = len(cap.truth_names)
            missed, extra = max(0, n - len(found)), max(0, len(found) - n)
        result = {"instance": int(trial.case), "scene_seed": trial.scene_seed, "objects": len(cap.truth_names),
                  "found": len(found), "missed": missed, "hallucinated": extra,
                  "success": missed == 0 and extra == 0, "names": found}
        if no_answer:
            result["no_answer"] = no_answer
        return result

    def csv_fields(self, records: list[dict]) -> list[str]:
        return ["instance", "scene_seed", "objects", "found", "missed", "hallucinated", "success", "names",
                "no_answer"]

    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        pp = paper("detection")
        s = Summary(self.name)
        rows = []
        for m, recs in self.records_by_method(records, opts).items():
            rates = detection_rates(recs)
            s.metrics[m] = rates
            p = pp.get(PAPER_NAMES.get(m, ""), {})
            rows.append([PAPER_NAMES.get(m, m), rates["trials"], rates["success"], rates["missing"],
                         rates["hallucinations"], p.get("success"), p.get("missing"), p.get("hallucinations")])
        s.tables.append(Table(
            "Detection per input variant (Table 1b)",
            ["method", "trials", "success %", "missing %", "hallucinations %",
             "paper: success %", "paper: missing %", "paper: hallucinations %"], rows,
            note="`offline` is our detector (the paper has no offline row); None/BB/Graph/BB+Graph are the "
                 "language model shown the raw, boxed, graph and boxed+graph views. Missing and hallucination "
                 "rates are shares of trials."))
        s.metrics["headline"] = [f"{PAPER_NAMES.get(m, m)}: success {r['success']} %"
                                 for m, r in s.metrics.items() if isinstance(r, dict)]
        if "offline" in s.metrics:
            r = s.metrics["offline"]
            s.target("offline detection 100 %", r["success"], 100.0)
        return s

    def headline_rows(self, summary: Summary) -> list[list]:
        pp = paper("detection")
        best = pp["BB+Graph"]["success"]
        return [[PAPER_NAMES.get(m, m), "success (%)", r["success"],
                 pp[PAPER_NAMES[m]]["success"] if m in PAPER_NAMES else f"{best:.2f} (BB+Graph)"]
                for m, r in summary.method_metrics().items()]

    def plot(self, summary: Summary, records: list[dict], out_dir: Path) -> list[Path]:
        """Success rate per input variant, the paper's four beside ours (Fig. 7b's layout)."""
        pp = paper("detection")
        ours = {PAPER_NAMES.get(m, m): r["success"] for m, r in summary.method_metrics().items()}
        trials = {PAPER_NAMES.get(m, m): r["trials"] for m, r in summary.method_metrics().items()}
        groups = list(dict.fromkeys(list(pp) + list(ours)))
        return [grouped_bars(out_dir / "table1b_detection.png", "Object detection: success rate", groups,
                             {"ours": [ours.get(g) for g in groups]},
                             paper_series={"published": [pp.get(g, {}).get("success") for g in groups]},
                             ylabel="% of trials", counts={"ours": [trials.get(g) for g in groups]})]

"""``bench naming`` (paper Table 1a): is each object's dimension and shape right?

Every occurrence of every object in the chosen instances counts (184 objects
in the 38 instances, 1840 names at T = 10). Methods: ``offline`` (perception's
names, matched to the true objects by table position) and ``llm`` (the
pipeline's language-model namer: the model names the objects from the
BB+Graph views with the detected count, and the namer ties each name to a
detection; the name is scored against the true object under that detection,
by position, i.e. where the robot would act on it). Colour is scored too but, as in the paper, not part of the total.
An object that got no name (missed, or the model's answer unusable after
the stage's corrections) counts as wrong on every part.
"""

from __future__ import annotations

from pathlib import Path

from ..model import ProbeplanError
from .benchmark import Benchmark, Summary, SweepOptions, Table
from .paper import paper
from .plots import grouped_bars
from .scoring import index_order, name_parts_ok, pct
from .trial import Trial


def _part_rates(objects: list[dict]) -> dict:
    """Over scored names: how many, and the dimension / shape / total / colour rates."""
    n = len(objects)
    return {"n": n, "dim": pct(sum(o["dim_ok"] for o in objects), n),
            "shape": pct(sum(o["shape_ok"] for o in objects), n),
            "total": pct(sum(o["dim_ok"] and o["shape_ok"] for o in objects), n),
            "color": pct(sum(o["color_ok"] for o in objects), n)}


def naming_rates(records: list[dict]) -> dict[str, dict]:
    """Per paper object index: occurrences and dimension / shape / total / colour rates."""
    per: dict[str, list[dict]] = {}
    for r in records:
        for o in r["result"]["objects"]:
            per.setdefault(o["object"], []).append(o)
    return {idx: {**_part_rates(per[idx]), "names": sorted({o["predicted"] or "(none)" for o in per[idx]})}
            for idx in sorted(per, key=index_order)}


def _cells(rates: dict) -> list:
    """One method's cells of a table row: names, dim %, shape %, total %, colour % (blank when none)."""
    return [rates.get("n", 0), rates.get("dim"), rates.get("shape"), rates.get("total"), rates.get("color")]


class NamingBenchmark(Benchmark):
    name = "naming"
    title = "Object naming"
    paper_ref = "paper Table 1a"
    offline_methods = ("offline",)
    llm_methods = ("llm",)

    def unavailable(self, opts: SweepOptions) -> str | None:
        from . import stages

        return stages.perception_missing()

    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        from . import stages

        no_answer = ""
        if trial.method == "offline":
            cap = stages.offline_scene(int(trial.case), trial.scene_seed, opts.cache_dir)
            score = stages.score_found(cap)
        else:
            cap = stages.capture_instance(int(trial.case), trial.scene_seed)
            try:
                named, _ = stages.llm_named_objects(trial, cap)
            except ProbeplanError as e:
                if not stages.is_no_answer(e):
                    raise
                named, no_answer = [], str(e)      # the model named nothing usable: every object unnamed
            score = stages.score_found(cap, found=named)
        objects = []
        for o in score.objects:
            dim_ok, shape_ok, color_ok = name_parts_ok(o.truth, o.predicted)
            objects.append({"object": stages.paper_index(o.key), "spec": o.key, "truth": o.truth,
                            "predicted": o.predicted, "dim_ok": dim_ok, "shape_ok": shape_ok, "color_ok": color_ok})
        return {"instance": int(trial.case), "scene_seed": trial.scene_seed, "objects": objects,
                "missed": score.missed, "phantoms": score.phantoms,
                "all_ok": all(o["dim_ok"] and o["shape_ok"] for o in objects), "no_answer": no_answer}

    def csv_fields(self, records: list[dict]) -> list[str]:
        return ["instance", "scene_seed", "all_ok", "missed", "phantoms", "no_answer", "objects"]

    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        pp = paper("naming")["objects"]
        s = Summary(self.name)
        by_method = self.records_by_method(records, opts)
        methods = list(by_method)
        rates = {m: naming_rates(recs) for m, recs in by_method.items()}
        objects = sorted({i for r in rates.values() for i in r} | set(pp), key=index_order)
        cols = ["object"]
        for m in methods:
            cols += [f"{m}: names", f"{m}: dim %", f"{m}: shape %", f"{m}: total %", f"{m}: colour %"]
        cols += ["paper: dim %", "paper: shape %", "paper: total %"]
        rows = []
        for idx in objects:
            row: list = [idx]
            for m in methods:
                row += _cells(rates[m].get(idx, {}))
            p = pp.get(idx, {})
            row += [p.get("dim"), p.get("shape"), p.get("total")]
            rows.append(row)
        totals: list = ["all"]
        for m in methods:
            every = _part_rates([o for r in by_method[m] for o in r["result"]["objects"]])
            totals += _cells(every)
            s.metrics[m] = {"names": every["n"], "total": every["total"], "color": every["color"],
                            "by_object": rates[m],
                            "worst_object": min(rates[m].items(), key=lambda kv: kv[1]["total"])[0] if rates[m] else None}
        totals += [None, None, None]
        rows.append(totals)
        s.tables.append(Table(
            "Naming per object (Table 1a)", cols, rows,
            note=f"Per object over every occurrence in the instances × trials; the paper names "
                 f"{paper('naming')['names']} objects (184 occurrences × 10) with GPT-4o and BB+Graph detection. "
                 "Total: dimension and shape both right. Colour is scored apart, as in the paper not part of "
                 "the total."))
        s.metrics["headline"] = [f"{m}: {s.metrics[m]['total']} % of {s.metrics[m]['names']} names right; worst "
                                 f"object {s.metrics[m]['worst_object']} "
                                 f"({rates[m][s.metrics[m]['worst_object']]['total']} %)"
                                 for m in methods if rates[m]]
        if "offline" in rates and rates["offline"]:
            worst = min(r["total"] for r in rates["offline"].values())
            s.target("offline naming ≥ 99 % on every object", worst, 99.0, measured=f"lowest {worst} %")
            s.target("offline colour ≥ 95 %", s.metrics["offline"]["color"], 95.0)
        return s

    def headline_rows(self, summary: Summary) -> list[list]:
        pp = paper("naming")["objects"]
        worst_paper = min(pp.items(), key=lambda kv: kv[1]["total"])
        rows = []
        for m, r in summary.method_metrics().items():
            if not r["by_object"]:
                continue
            w = r["worst_object"]
            rows.append([m, f"dimension and shape right, all {r['names']} names (%)", r["total"], None])
            rows.append([m, "lowest object (%)", f"{r['by_object'][w]['total']:.2f} (object {w})",
                         f"{worst_paper[1]['total']:.2f} (object {worst_paper[0]})"])
            if r.get("color") is not None:
                rows.append([m, f"colour right, all {r['names']} names (%)", r["color"], None])
        return rows

    def plot(self, summary: Summary, records: list[dict], out_dir: Path) -> list[Path]:
        pp = paper("naming")["objects"]
        files = []
        for m, met in summary.method_metrics().items():
            objs = sorted(set(met["by_object"]) | set(pp), key=index_order)
            ours = {f"{m}: {k}": [met["by_object"].get(i, {}).get(k) for i in objs] for k in ("dim", "shape", "total")}
            names = [met["by_object"].get(i, {}).get("n") for i in objs]
            files.append(grouped_bars(out_dir / f"table1a_naming_{m}.png", f"Object naming ({m})", objs, ours,
                                      paper_series={"total": [pp.get(i, {}).get("total") for i in objs]},
                                      xlabel="object", counts={k: names for k in ours}))
        return files

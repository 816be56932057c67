"""``bench probing`` (paper Table 1c and Fig. 8): is each object's physical property decided right?

Methods: ``measured`` (offline: the decision tree on what the robot measured)
and the language model's four variants ``image``, ``image+name``, ``robot``,
``robot+tree``. A trial lays one object on the table, finds it with perception,
probes it with the action of its dimension and lets the method decide. Every
method of a (case, trial index) sees the same scene seed, so they are compared
on the same images, as in the paper.

Cases: the paper's objects 1–14, plus the look-alikes A, B, C (for the methods
the paper ran on them: robot, robot+tree, and our measured), whose experiment
(Fig. 8) is objects 5, A, B, 7 and C. ``--objects 1,5,A`` picks paper objects;
``--objects DIR`` probes the user's spec files instead, scored against
``DIR/truth.yaml`` when it exists (``name: is_plastic`` lines, or
``name: {property: is_plastic}``) and otherwise reported as decided.

A trial whose probe fails (the lab refuses the spec or cannot carry the probe
out, perception finds nothing, the prober refuses the record) is a *failed
trial*: it stays in the tables and counts as a miss, its object shows its count
of failed trials, and the report lists every one with its spec file and error.
The benchmark does not retry: each trial is one probe.
"""

from __future__ import annotations

from pathlib import Path

from ..dataset import ground_truth, lookalikes, paper_object, paper_objects
from ..model import ObjectName, ProbeplanError, Property
from .benchmark import Benchmark, Summary, SweepOptions, Table
from .paper import paper
from .plots import grouped_bars
from .scoring import index_order, pct
from .trial import Trial
from ..fileio import load_yaml

LOOKALIKE_CASES = ("5", "A", "B", "7", "C")
#: The look-alikes themselves, made for this lab: they look like objects 5 and 7 but behave otherwise.
LOOKALIKE_ONLY = ("A", "B", "C")
LOOKALIKE_METHODS = ("robot", "robot+tree", "measured")
TRUTH_FILE = "truth.yaml"
_LETTER = {Property.RIGID: "R", Property.BENDABLE: "B", Property.FOLDABLE: "F", Property.COMPRESSIBLE: "C",
           Property.PLASTIC: "P"}


def user_specs(directory: str | Path) -> dict[str, Path]:
    """Spec files of a user directory by name (file stem); the truth file is not a spec."""
    d = Path(directory)
    specs = {p.stem: p for p in sorted(d.glob("*.y*ml")) if p.name not in (TRUTH_FILE, "truth.yml")}
    if not specs:
        raise ProbeplanError(f"--objects {d}: no object spec files (*.yaml) in the directory")
    return specs


def user_truth(directory: str | Path) -> dict[str, Property]:
    """``DIR/truth.yaml``: object name → true property (empty when the file is absent)."""
    path = Path(directory) / TRUTH_FILE
    if not path.exists():
        return {}
    data = load_yaml(path.read_text(), str(path)) or {}
    data = data.get("labels", data) if isinstance(data, dict) else data
    if not isinstance(data, dict):
        raise ProbeplanError(f"{path}: expected 'name: property' lines")
    out = {}
    for name, v in data.items():
        prop = v.get("property") if isinstance(v, dict) else v
        if not isinstance(prop, str):
            raise ProbeplanError(f"{path}: {name}: expected a property such as is_plastic")
        out[str(name)] = Property.parse(prop)
    return out


class ProbingBenchmark(Benchmark):
    name = "probing"
    title = "Property probing"
    paper_ref = "paper Table 1c and Fig. 8"
    offline_methods = ("measured",)
    llm_methods = ("image", "image+name", "robot", "robot+tree")

    def cases(self, opts: SweepOptions) -> list[str]:
        if opts.objects_dir:
            return list(user_specs(opts.objects_dir))
        if opts.objects:
            for i in opts.objects:
                paper_object(i)     # a clear error for an unknown index
            return list(opts.objects)
        return [o.index for o in paper_objects()] + [o.index for o in lookalikes()]

    def variant(self, opts: SweepOptions) -> str:
        return f"objects={opts.objects_dir}" if opts.objects_dir else ""

    def trials(self, opts: SweepOptions) -> list[Trial]:
        explicit = bool(opts.objects or opts.objects_dir)
        lookalike_ids = {o.index for o in lookalikes()}
        return [t for t in super().trials(opts)
                if explicit or t.case not in lookalike_ids or t.method in LOOKALIKE_METHODS]

    def unavailable(self, opts: SweepOptions) -> str | None:
        from . import stages

        return stages.probing_missing(self.methods(opts))

    # ---- one trial -------------------------------------------------------------------------------
    def _object(self, trial: Trial, opts: SweepOptions) -> tuple[str, str | None, Property | None]:
        """(spec reference, the object's name when known, the true property when known)."""
        if opts.objects_dir:
            spec = user_specs(opts.objects_dir)[trial.case]
            return str(spec), None, user_truth(opts.objects_dir).get(trial.case)
        o = paper_object(trial.case)
        return o.spec, o.name, ground_truth()[o.spec]

    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        import time
        import traceback

        from . import stages

        spec, name, truth = self._object(trial, opts)
        spec_file = stages.spec_file(spec)
        base = {"object": trial.case, "spec": Path(spec).stem, "spec_file": spec_file,
                "truth": truth.value if truth else None, "scene_seed": trial.scene_seed}
        stage, start = "lab", time.perf_counter()
        try:
            with stages.open_lab() as lab:
                probe = stages.probe_object(spec, trial.scene_seed, name=name, lab=lab)
                stage = "prober"
                try:
                    decided, evidence = stages.decide_property(trial, probe, lab=lab)
                except ProbeplanError as e:
                    if not stages.is_no_answer(e):
                        raise
                    decided, evidence = None, {"no_answer": str(e)}   # the model decided nothing usable: wrong
        except Exception as e:  # noqa: BLE001 — a probe that fails is a miss of this trial, never a lost trial
            error = str(e) if isinstance(e, ProbeplanError) else f"{type(e).__name__}: {e}"
            detail = {} if isinstance(e, ProbeplanError) else {"traceback": traceback.format_exc(limit=6)}
            return {**base, "name": name, "action": None, "decided": None,
                    "correct": None if truth is None else False, "failed": True, "stage": stage, "error": error,
                    "probe_wall_s": round(time.perf_counter() - start, 3), "evidence": detail}
        return {
            **base, "name": probe.name, "action": probe.action,
            "decided": decided.value if decided else None,
            "correct": None if truth is None else decided == truth, "failed": False, "stage": "", "error": "",
            "margin": evidence.get("margin"), "reprobed": "reprobe" in evidence,
            "flap_checked": "flap_check" in evidence,
            "probe_wall_s": round(probe.wall_s, 3), "evidence": evidence,
        }

    def csv_fields(self, records: list[dict]) -> list[str]:
        return ["object", "spec", "spec_file", "name", "action", "truth", "decided", "correct", "failed", "stage",
                "error", "margin", "reprobed", "flap_checked", "scene_seed", "probe_wall_s"]

    # ---- aggregation -----------------------------------------------------------------------------
    @staticmethod
    def _accuracy(records: list[dict], method: str, cases) -> tuple[float | None, int]:
        rs = [r for r in records if r["method"] == method and r["case"] in cases and r["result"]["correct"] is not None]
        return pct(sum(bool(r["result"]["correct"]) for r in rs), len(rs)), len(rs)

    @staticmethod
    def _failed(records: list[dict], method: str | None = None, cases=None) -> list[dict]:
        return [r for r in records if r["result"].get("failed") and (method is None or r["method"] == method)
                and (cases is None or r["case"] in cases)]

    def _failures(self, s: Summary, records: list[dict], methods: list[str]) -> None:
        """Every failed trial, one row each (spec file, error), and the target of none."""
        failed = self._failed(records)
        s.metrics["failed_trials"] = {m: len(self._failed(records, m)) for m in methods}
        if failed:
            rows = [[r["case"], r["result"].get("spec_file") or r["result"]["spec"], r["method"], r["index"],
                     r["result"]["scene_seed"], r["result"]["stage"], r["result"]["error"]]
                    for r in sorted(failed, key=lambda r: (index_order(r["case"]), r["method"], r["index"]))]
            s.tables.append(Table(
                f"Failed trials ({len(failed)})", ["object", "spec file", "method", "trial", "scene seed", "stage",
                                                   "error"], rows,
                note="Each trial whose probe could not be carried out or decided, counted as a miss in the tables "
                     "above. Seeds are deterministic: the same trial fails the same way when run again, so the fix "
                     "is in the lab, the spec or the prober."))
        for m in methods:
            n = s.metrics["failed_trials"][m]
            total = sum(r["method"] == m for r in records)
            s.targets.append({"target": f"{m}: no failed trial", "measured": f"{n} of {total} failed",
                              "met": n == 0})

    @staticmethod
    def _speed(s: Summary, records: list[dict]) -> None:
        """Wall time of each trial's probing (both probes under the re-probe rule): median and slowest."""
        import statistics

        times = [r["result"]["probe_wall_s"] for r in records if r["result"].get("probe_wall_s") is not None]
        if not times:
            return
        med, worst = statistics.median(times), max(times)
        slowest = max(records, key=lambda r: r["result"].get("probe_wall_s") or 0.0)
        s.metrics["probe_wall_s"] = {"median": round(med, 3), "max": round(worst, 3), "trials": len(times),
                                     "slowest": f"{slowest['case']} (trial {slowest['index']})"}
        s.targets.append({"target": "every object probes in ≤ 5 s wall", "measured": f"slowest {worst:.2f} s "
                          f"({s.metrics['probe_wall_s']['slowest']})", "met": worst <= 5.0})
        s.targets.append({"target": "median probe ≤ 1 s wall", "measured": f"{med:.2f} s over {len(times)} trials",
                          "met": med <= 1.0})

    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        s = Summary(self.name)
        methods = list(self.records_by_method(records, opts))
        if opts.objects_dir:
            self._user_table(s, records, methods, opts)
            self._failures(s, records, methods)
            self._speed(s, records)
            return s
        pp = paper("probing")
        cases = sorted({r["case"] for r in records}, key=index_order)
        main = [c for c in cases if c.isdigit()]
        truth = ground_truth()
        rows = []
        for c in main:
            o = paper_object(c)
            row: list = [c, ObjectName.parse(o.name).dimension.value[0], _LETTER[truth[o.spec]]]
            row += [self._accuracy(records, m, {c})[0] for m in methods]
            row += [len(self._failed(records, cases={c}))]
            row += [pp["objects"].get(c, {}).get(m) for m in pp["methods"]]
            rows.append(row)
        overall = {m: self._accuracy(records, m, set(main)) for m in methods}
        rows.append(["overall", "", ""] + [overall[m][0] for m in methods]
                    + [len(self._failed(records, cases=set(main)))] + [pp["overall"][m] for m in pp["methods"]])
        if main:
            s.tables.append(Table(
                "Probing accuracy per object (Table 1c)",
                ["object", "dim", "property"] + [f"{m} %" for m in methods] + ["failed trials"]
                + [f"paper: {m} %" for m in pp["methods"]],
                rows, note="Accuracy over the trials of each object (R rigid, B bendable, F foldable, C compressible, "
                           "P plastic); a failed trial counts as a miss. `measured` is our offline method; the paper "
                           "has no offline column. Overall: ours over the objects run, the paper's over objects 1–14."))
        s.metrics["overall"] = {m: {"accuracy": overall[m][0], "trials": overall[m][1]} for m in methods}
        s.metrics["by_object"] = {c: {m: self._accuracy(records, m, {c})[0] for m in methods} for c in cases}
        self._lookalike_table(s, records, methods, cases)
        self._failures(s, records, methods)
        self._speed(s, records)
        s.metrics["headline"] = [f"{m}: {overall[m][0]} % over {overall[m][1]} trials of objects 1–14"
                                 for m in methods if overall[m][1]]
        if "measured" in methods and overall["measured"][1]:
            s.target("measured ≥ 98 % overall (objects 1–14)", overall["measured"][0], 98.0)
        return s

    def _lookalike_table(self, s: Summary, records: list[dict], methods: list[str], cases: list[str]) -> None:
        pl = paper("lookalikes")
        present = [c for c in LOOKALIKE_CASES if c in cases]
        ms = [m for m in methods if m in LOOKALIKE_METHODS]
        if not present or not ms:
            return
        truth = ground_truth()
        rows = []
        for c in present:
            o = paper_object(c)
            rows.append([c, o.name, _LETTER[truth[o.spec]]] + [self._accuracy(records, m, {c})[0] for m in ms] + [None])
        groups = [("3D (5, A, B)", {"5", "A", "B"}), ("2D (7, C)", {"7", "C"}),
                  ("look-alikes alone (A, B, C)", set(LOOKALIKE_ONLY)), ("all five", set(LOOKALIKE_CASES))]
        paper_col = {"3D (5, A, B)": ", ".join(f"{m} {v:.2f}" for m, v in pl["three_d"].items()),
                     "all five": f"{pl['overall']:.2f} (robot and robot+tree)"}
        for label, ids in groups:
            rows.append([label, "", ""] + [self._accuracy(records, m, ids)[0] for m in ms] + [paper_col.get(label)])
        s.tables.append(Table(
            "Look-alike objects (Fig. 8)", ["object", "name", "property"] + [f"{m} %" for m in ms] + ["paper %"], rows,
            note="Objects 5, A, B look alike (white_3D_cylinder), as do 7 and C (yellow_2D_rectangle). "
                 "The paper gives aggregates only."))
        s.metrics["lookalikes"] = {m: self._accuracy(records, m, set(present))[0] for m in ms}
        # the objects made to fool appearance, without their twins from the paper's set
        only = set(LOOKALIKE_ONLY) & set(present)
        if only:
            s.metrics["lookalikes_only"] = {m: self._accuracy(records, m, only)[0] for m in ms}
        if "measured" in ms:
            s.target("measured ≥ 98 % on the look-alike experiment (5, A, B, 7, C)",
                     s.metrics["lookalikes"]["measured"], 98.0)
            if only:
                s.target("measured ≥ 98 % on the look-alikes A, B, C", s.metrics["lookalikes_only"]["measured"], 98.0)

    def _user_table(self, s: Summary, records: list[dict], methods: list[str], opts: SweepOptions) -> None:
        truth = user_truth(opts.objects_dir)
        rows = []
        for c in sorted({r["case"] for r in records}):
            row: list = [c, truth[c].value if c in truth else "(unknown)"]
            for m in methods:
                rs = [r for r in records if r["method"] == m and r["case"] == c]
                row += [len(rs), len(self._failed(rs))]
                if c in truth:
                    row.append(self._accuracy(records, m, {c})[0])
                else:
                    counts: dict[str, int] = {}
                    for r in rs:
                        d = r["result"]["decided"] or ("(failed)" if r["result"].get("failed") else "(no answer)")
                        counts[d] = counts.get(d, 0) + 1
                    row.append(", ".join(f"{k} ×{v}" for k, v in sorted(counts.items())))
            rows.append(row)
        cols = ["object", "truth"] + [c for m in methods for c in (f"{m}: trials", f"{m}: failed", m)]
        s.tables.append(Table(f"Your objects ({opts.objects_dir})", cols, rows,
                              note=f"Accuracy % where {TRUTH_FILE} gives the truth (a failed trial counts as a miss); "
                                   "otherwise what was decided, with counts."))
        # per property class: the figure a generated set is judged by
        classes = sorted({p for p in truth.values()}, key=list(Property).index)
        class_rows, by_class = [], {}
        for p in classes:
            ids = {c for c, t in truth.items() if t == p}
            row = [p.value, len(ids & {r["case"] for r in records})]
            by_class[p.value] = {}
            for m in methods:
                acc, n = self._accuracy(records, m, ids)
                nf = len(self._failed(records, m, ids))
                row += [n, nf, acc]
                by_class[p.value][m] = {"accuracy": acc, "trials": n, "failed": nf}
            class_rows.append(row)
        if class_rows:
            s.tables.append(Table("Accuracy per property class", ["class", "objects"] + [
                c for m in methods for c in (f"{m}: trials", f"{m}: failed", f"{m} %")], class_rows,
                note="Over every trial of the objects of each true class; a failed trial counts as a miss."))
        s.metrics["by_class"] = by_class
        s.metrics["overall"] = {m: {"accuracy": self._accuracy(records, m, set(truth))[0]} for m in methods}
        s.metrics["headline"] = [f"{m}: {v['accuracy']} % on objects with a known truth"
                                 for m, v in s.metrics["overall"].items()]
        for m in methods:
            accs = [by_class[p][m]["accuracy"] for p in by_class if by_class[p][m]["trials"]]
            if accs:
                worst = min(accs, key=lambda a: -1 if a is None else a)
                s.target(f"{m} ≥ 98 % in every property class", worst, 98.0,
                         measured=f"lowest class {worst} %")

    def headline_rows(self, summary: Summary) -> list[list]:
        if "by_object" not in summary.metrics:
            return [[m, "accuracy on objects with a known truth (%)", v["accuracy"], None]
                    for m, v in summary.metrics.get("overall", {}).items()]
        pp, pl = paper("probing"), paper("lookalikes")
        best = max(pp["overall"].items(), key=lambda kv: kv[1])
        rows = [[m, "accuracy, objects 1–14 (%)", v["accuracy"],
                 pp["overall"][m] if m in pp["overall"] else f"{best[1]:.2f} ({best[0]})"]
                for m, v in summary.metrics["overall"].items() if v["trials"]]
        rows += [[m, "accuracy, look-alikes 5, A, B, 7, C (%)", v,
                  f"{pl['overall']:.2f} (robot and robot+tree together)"]
                 for m, v in summary.metrics.get("lookalikes", {}).items()]
        rows += [[m, "accuracy, look-alikes A, B, C alone (%)", v, None]
                 for m, v in summary.metrics.get("lookalikes_only", {}).items()]
        return rows

    def plot(self, summary: Summary, records: list[dict], out_dir: Path) -> list[Path]:
        if "by_object" not in summary.metrics:
            return []
        pp = paper("probing")
        files = []
        overall = summary.metrics["overall"]
        methods = list(overall)
        allm = list(dict.fromkeys(pp["methods"] + methods))
        files.append(grouped_bars(
            out_dir / "fig7c_probing_overall.png", "Property probing, objects 1–14", allm,
            {"ours": [overall.get(m, {}).get("accuracy") for m in allm]},
            paper_series={"published": [pp["overall"].get(m) for m in allm]}, ylabel="accuracy (%)",
            counts={"ours": [overall.get(m, {}).get("trials") for m in allm]}))
        main = [c for c in summary.metrics["by_object"] if c.isdigit()]
        if main:
            files.append(grouped_bars(
                out_dir / "table1c_probing_by_object.png", "Property probing per object", main,
                {m: [summary.metrics["by_object"][c].get(m) for c in main] for m in methods},
                paper_series={m: [pp["objects"].get(c, {}).get(m) for c in main] for m in pp["methods"]},
                ylabel="accuracy (%)", xlabel="object",
                counts={m: [self._accuracy(records, m, {c})[1] for c in main] for m in methods}))
        look = [c for c in LOOKALIKE_CASES if c in summary.metrics["by_object"]]
        ms = [m for m in methods if m in LOOKALIKE_METHODS]
        if look and ms:
            files.append(grouped_bars(
                out_dir / "fig8b_lookalikes.png", "Look-alike objects", look,
                {m: [summary.metrics["by_object"][c].get(m) for c in look] for m in ms},
                ylabel="accuracy (%)", xlabel="object",
                counts={m: [self._accuracy(records, m, {c})[1] for c in look] for m in ms}))
        return files

"""``probeplan bench execution``: the rules under physics.

The offline plan of every paper instance (with the objects' true properties) is
executed in the lab, over several layout seeds; beside it, plans that each break
one rule on purpose are executed too, on the instances where that rule applies:

- ``bend skipped`` — rule (iii): a bendable object placed unbent;
- ``fold skipped`` — rule (iv): a foldable object placed unfolded;
- ``push skipped`` — rule (ii): compressible objects never pushed;
- ``plastic first`` — rule (i): plastic objects placed before any compressible object is in the bin;
- ``plastic deformed`` — rule (v): a plastic object bent (1D), folded (2D) or pushed (3D).

Per variant the table gives the success rate, objects left out of the bin,
damaged objects and the fill height, each beside the rule-following plans of the
same instances and seeds, so a rule whose breaking changes nothing shows it.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

from ..fileio import write_atomically
from ..model import Dimension, ObjectName, Primitive, Property, Step

VARIANTS = {
    "follows the rules": "the offline plan, every rule kept",
    "bend skipped": "rule (iii) broken: a bendable object placed unbent",
    "fold skipped": "rule (iv) broken: a foldable object placed unfolded",
    "push skipped": "rule (ii) broken: compressible objects never pushed",
    "plastic first": "rule (i) broken: plastic objects placed before any compressible one is in the bin",
    "plastic deformed": "rule (v) broken: a plastic object bent, folded or pushed",
}


@dataclass(frozen=True)
class Case:
    instance: int
    seed: int
    variant: str
    steps: tuple[str, ...]


def variants_of(steps: list[Step], props: dict[str, frozenset]) -> dict[str, list[Step]]:
    """The rule-breaking plans derived from a rule-following one (only those whose rule applies)."""
    has = lambda n, p: p in props[n]  # noqa: E731
    out: dict[str, list[Step]] = {}
    bendable = [n for n in props if has(n, Property.BENDABLE)]
    if bendable:
        out["bend skipped"] = [s for s in steps if not (s.action is Primitive.BEND and s.obj in bendable)]
    foldable = [n for n in props if has(n, Property.FOLDABLE)]
    if foldable:
        out["fold skipped"] = [s for s in steps if not (s.action is Primitive.FOLD and s.obj in foldable)]
    if any(s.action is Primitive.PUSH for s in steps):
        out["push skipped"] = [s for s in steps if s.action is not Primitive.PUSH]
    plastic = [n for n in props if has(n, Property.PLASTIC)]
    if plastic and any(has(n, Property.COMPRESSIBLE) for n in props):
        first = [s for s in steps if s.obj in plastic]
        out["plastic first"] = first + [s for s in steps if s.obj not in plastic]
    if plastic:
        deformed: list[Step] = []
        for s in steps:
            dim = ObjectName.parse(s.obj).dimension
            if s.obj in plastic and s.action is Primitive.PICK and dim is not Dimension.D3:
                deformed.append(Step(Primitive.BEND if dim is Dimension.D1 else Primitive.FOLD, s.obj))
            deformed.append(s)
            if s.obj in plastic and s.action is Primitive.PLACE and dim is Dimension.D3:
                deformed.append(Step(Primitive.PUSH, s.obj))
        out["plastic deformed"] = deformed
    return out


def cases(instances: list[int], seeds: int, variant_seeds: int) -> list[Case]:
    from ..dataset import instance_task
    from ..planning import PlanningConfig, solve

    out = []
    for inst in instances:
        task = instance_task(inst)
        plan = solve(task, PlanningConfig(max_replans=0, pddl_text=False))
        steps = [Step.parse(s) for s in plan.final.result.steps]
        props = {o.name: frozenset(o.properties) for o in task.objects}
        for seed in range(seeds):
            out.append(Case(inst, seed, "follows the rules", tuple(str(s) for s in steps)))
        for name, vsteps in variants_of(steps, props).items():
            for seed in range(variant_seeds):
                out.append(Case(inst, seed, name, tuple(str(s) for s in vsteps)))
    return out


def run_case(case: Case) -> dict:
    """One execution (in a worker process): lay the instance out, perceive, execute, measure."""
    from ..lab import labs
    from ..lab.simulator import instance_scene
    from ..reasoner.perception import perceive_targets

    t0 = time.perf_counter()
    steps = [Step.parse(s) for s in case.steps]
    row = {"instance": case.instance, "seed": case.seed, "variant": case.variant, "steps": len(steps)}
    lab = labs.create("mujoco")
    try:
        lab.setup(instance_scene(case.instance), seed=case.seed)
        targets = perceive_targets(lab)
        missing = sorted({s.obj for s in steps} - set(targets))
        if missing:
            return {**row, "error": f"perception did not find {', '.join(missing)}", "wall_s": time.perf_counter() - t0}
        rec = lab.execute(steps, {n: t for n, t in targets.items() if n in {s.obj for s in steps}}, frames=False)
    except Exception as e:  # a failed case is a result, not the end of the benchmark
        return {**row, "error": f"{type(e).__name__}: {e}", "wall_s": time.perf_counter() - t0}
    finally:
        lab.close()
    d = rec.to_dict()
    return {**row, "success": d["success"], "objects": d["objects_total"], "left_out": d["left_out"],
            "damaged": d["damaged"], "fill_height_m": d["fill_height_m"], "retries": d["retries"],
            "sim_s": d["sim_time_s"], "wall_s": round(time.perf_counter() - t0, 2),
            "problems": [f"{o['name']}: {o['reason']}" for o in d["objects"] if o["reason"]]}


def _mean(xs: list[float]) -> float:
    return sum(xs) / len(xs) if xs else float("nan")


def _wilson(k: int, n: int) -> tuple[float, float]:
    if n == 0:
        return (float("nan"), float("nan"))
    z = 1.96
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def summarize(rows: list[dict]) -> list[dict]:
    """Per variant, its own figures and the rule-following plans' on the same instances and seeds."""
    ok = [r for r in rows if "error" not in r]
    base = {(r["instance"], r["seed"]): r for r in ok if r["variant"] == "follows the rules"}
    out = []
    for v in VARIANTS:
        mine = [r for r in ok if r["variant"] == v]
        if not mine:
            continue
        pair = [base[(r["instance"], r["seed"])] for r in mine if (r["instance"], r["seed"]) in base]
        k = sum(r["success"] for r in mine)
        lo, hi = _wilson(k, len(mine))
        out.append({
            "variant": v, "what": VARIANTS[v], "runs": len(mine),
            "errors": sum(1 for r in rows if r["variant"] == v and "error" in r),
            "success_rate": k / len(mine), "success_ci95": [lo, hi],
            "left_out_per_run": _mean([r["left_out"] for r in mine]),
            "damaged_per_run": _mean([r["damaged"] for r in mine]),
            "fill_height_m": _mean([r["fill_height_m"] for r in mine]),
            "baseline_success_rate": _mean([float(r["success"]) for r in pair]) if pair else None,
            "baseline_left_out_per_run": _mean([r["left_out"] for r in pair]) if pair else None,
            "baseline_damaged_per_run": _mean([r["damaged"] for r in pair]) if pair else None,
            "baseline_fill_height_m": _mean([r["fill_height_m"] for r in pair]) if pair else None,
        })
    return out


def verdict(s: dict) -> str:
    """In words: what breaking the rule did, measured against the same instances kept to the rules."""
    if s["variant"] == "follows the rules" or s["baseline_success_rate"] is None:
        return ""
    d_left = s["left_out_per_run"] - s["baseline_left_out_per_run"]
    d_dmg = s["damaged_per_run"] - s["baseline_damaged_per_run"]
    d_fill = s["fill_height_m"] - s["baseline_fill_height_m"]
    parts = []
    if abs(d_left) >= 0.05:
        parts.append(f"{d_left:+.2f} objects left out per run")
    if abs(d_dmg) >= 0.05:
        parts.append(f"{d_dmg:+.2f} damaged per run")
    if abs(d_fill) >= 0.003:
        parts.append(f"fill {d_fill * 1000:+.0f} mm")
    return "; ".join(parts) if parts else "no measurable difference in this simulation"


def markdown(summary: list[dict], meta: dict) -> str:
    lines = [f"# Executing plans in the lab ({meta['runs']} executions, {meta['wall_min']:.1f} min wall, "
             f"{meta['workers']} workers)", "",
             f"Instances {meta['instances']}; rule-following plans over {meta['seeds']} seed(s), rule-breaking "
             f"variants over {meta['variant_seeds']} seed(s). Beside each variant: the rule-following plans of the "
             "same instances and seeds.", "",
             "| plan | runs | success | 95 % interval | left out / run | damaged / run | fill (mm) | "
             "same instances kept to the rules: success, left out, damaged, fill (mm) | what breaking the rule did |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        lo, hi = s["success_ci95"]
        base = ("—" if s["variant"] == "follows the rules" or s["baseline_success_rate"] is None else
                f"{100 * s['baseline_success_rate']:.0f} %, {s['baseline_left_out_per_run']:.2f}, "
                f"{s['baseline_damaged_per_run']:.2f}, {1000 * s['baseline_fill_height_m']:.0f}")
        lines.append(f"| {s['variant']} | {s['runs']} | {100 * s['success_rate']:.1f} % | {100 * lo:.0f}–{100 * hi:.0f} % | "
                     f"{s['left_out_per_run']:.2f} | {s['damaged_per_run']:.2f} | {1000 * s['fill_height_m']:.0f} | "
                     f"{base} | {verdict(s) or '—'} |")
    return "\n".join(lines) + "\n"


def bench_execution(out: Path, instances: list[int], seeds: int = 3, variant_seeds: int = 1, workers: int | None = None,
                    variants: bool = True, progress=None) -> dict:
    from .executors import executors

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    todo = cases(instances, seeds, variant_seeds if variants else 0)
    rows: list[dict] = []
    with executors.create("local", workers=workers) as ex:
        for i, row in enumerate(ex.map_unordered(run_case, todo), 1):
            rows.append(row)
            if progress is not None:
                progress(i, len(todo), row)
        nworkers = ex.workers
    rows.sort(key=lambda r: (list(VARIANTS).index(r["variant"]), r["instance"], r["seed"]))
    summary = summarize(rows)
    meta = {"runs": len(rows), "wall_min": (time.perf_counter() - t0) / 60, "workers": nworkers,
            "instances": _ranges(instances), "seeds": seeds, "variant_seeds": variant_seeds if variants else 0}
    base = next((s for s in summary if s["variant"] == "follows the rules"), None)
    data = {"benchmark": "execution", **meta, "summary": summary, "rows": rows,
            "target": {"what": "rule-following plans of all 38 instances: 100 % success",
                       "measured": base["success_rate"] if base else None,
                       "met": bool(base and base["success_rate"] == 1.0 and base["errors"] == 0)}}
    write_atomically(out / "bench.json", json.dumps(data, indent=2) + "\n")
    write_atomically(out / "results.md", markdown(summary, meta))
    return data


def _ranges(xs: list[int]) -> str:
    xs = sorted(set(xs))
    parts, i = [], 0
    while i < len(xs):
        j = i
        while j + 1 < len(xs) and xs[j + 1] == xs[j] + 1:
            j += 1
        parts.append(str(xs[i]) if i == j else f"{xs[i]}–{xs[j]}")
        i = j + 1
    return ", ".join(parts)


#: ``run --instance 15 --execute`` wall-time target, seconds, video included.
RUN_TARGET_S = 60.0


def bench_execute_run(out: Path, instance: int = 15, repeats: int = 1, seed: int = 0) -> dict:
    """Wall time of fresh ``probeplan run --instance N --execute`` processes (empty K, film included)."""
    import os
    import statistics
    import subprocess
    import sys

    from ..model import ProbeplanError

    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    exe = Path(sys.executable).with_name("probeplan")
    walls, timings = [], []
    for i in range(repeats):
        kb = out / f"kb_{i}.sqlite"
        for suffix in ("", "-wal", "-shm"):
            Path(f"{kb}{suffix}").unlink(missing_ok=True)
        t0 = time.perf_counter()
        p = subprocess.run([str(exe), "run", "--instance", str(instance), "--seed", str(seed), "--kb", str(kb),
                            "--execute", "--out", str(out / f"run_{i}"), "--json", "--quiet"],
                           capture_output=True, text=True, env=dict(os.environ))
        walls.append(time.perf_counter() - t0)
        if p.returncode not in (0, 5):
            last = (p.stderr.strip().splitlines() or ["no output"])[-1]
            raise ProbeplanError(f"probeplan run --execute failed (exit {p.returncode}): {last}")
        d = json.loads(p.stdout)
        timings.append({"total": d["timings"].get("total"), "execute": d["timings"].get("execute"),
                        "success": d["execution"]["success"], "video_frames": d["execution"].get("video_frames")})
    median = statistics.median(walls)
    data = {"benchmark": "execute-run", "instance": instance, "seed": seed, "repeats": repeats,
            "wall_s": [round(w, 2) for w in walls], "median_s": round(median, 2), "runs": timings,
            "target_s": RUN_TARGET_S, "met": median <= RUN_TARGET_S,
            "command": f"probeplan bench execute-run --instance {instance} --repeats {repeats} --out {out}"}
    write_atomically(out / "bench.json", json.dumps(data, indent=2) + "\n")
    return data

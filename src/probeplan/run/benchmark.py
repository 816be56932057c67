"""``probeplan bench run``: how long ``probeplan run`` takes, from a cold start, with K empty and with K full.

Each timed run is a fresh ``probeplan run`` process, as a user would start it,
so interpreter start-up and imports count. The "known" runs reuse the
knowledge base that the preceding "empty" run filled, so every object is found
in K and nothing is probed.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

from ..fileio import write_atomically
from ..model import ProbeplanError
from ..result import RunResult

#: Wall-time targets, seconds (issue 4).
TARGETS = {"empty": 30.0, "known": 5.0}


def _probeplan() -> list[str]:
    exe = Path(sys.executable).with_name("probeplan")
    return [str(exe)] if exe.is_file() else [sys.executable, "-c", "from probeplan.cli import main; main()"]


def _one(args: list[str], out: Path) -> tuple[float, RunResult]:
    start = time.perf_counter()
    proc = subprocess.run(_probeplan() + args + ["--out", str(out), "--json", "--quiet"],
                          capture_output=True, text=True, env=dict(os.environ))
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise ProbeplanError(f"probeplan run failed (exit {proc.returncode}): {last}")
    return wall, RunResult.from_dict(json.loads(proc.stdout))


def bench_run(out: Path, *, instance: int = 15, repeats: int = 3, seed: int = 0,
              kb_policies: tuple[str, ...] = ("confirm", "trust")) -> dict:
    """Time cold runs: K empty, then K full under each policy of ``kb_policies`` (the first one decides the target).

    The empty run uses the first policy; the known runs follow it on the K it filled, one per policy, so
    ``known`` (the first policy) and ``known (trust)`` (say) differ in nothing but the policy.
    """
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    policies = tuple(dict.fromkeys(kb_policies)) or ("confirm",)
    kinds = {"empty": policies[0]}
    for j, policy in enumerate(policies):
        kinds["known" if j == 0 else f"known ({policy})"] = policy
    walls: dict[str, list[float]] = {k: [] for k in kinds}
    stages: dict[str, list[dict]] = {k: [] for k in kinds}
    sources: dict[str, list[str]] = {k: [] for k in kinds}
    for i in range(repeats):
        kb = out / f"kb_{i}.sqlite"
        for suffix in ("", "-wal", "-shm"):
            Path(f"{kb}{suffix}").unlink(missing_ok=True)
        base = ["run", "--instance", str(instance), "--seed", str(seed), "--kb", str(kb)]
        for kind, policy in kinds.items():
            label = kind.replace(" (", "_").rstrip(")")
            wall, data = _one(base + ["--kb-policy", policy], out / f"{label}_{i}")
            walls[kind].append(wall)
            stages[kind].append(data.timings)
            sources[kind].append(",".join(sorted({o.kb_status.value for o in data.objects})))
    result = {"instance": instance, "seed": seed, "repeats": repeats, "kb_policies": list(policies),
              "command": f"probeplan bench run --instance {instance} --repeats {repeats}"
                         + (f" --seed {seed}" if seed else "") + f" --kb-policy {','.join(policies)} --out {out}",
              "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                          "platform": platform.platform(), "load_average_1m": _load()},
              "runs": {}}
    met = True
    for kind, policy in kinds.items():
        median = statistics.median(walls[kind])
        keys = stages[kind][0].keys()
        target = TARGETS["empty" if kind == "empty" else "known"]
        result["runs"][kind] = {
            "kb_policy": policy,
            "wall_s": [round(w, 2) for w in walls[kind]], "median_s": round(median, 2), "max_s": round(max(walls[kind]), 2),
            "target_s": target, "met": median <= target, "sources": sources[kind],
            "stages_median_s": {k: round(statistics.median(t.get(k, 0.0) for t in stages[kind]), 3) for k in keys},
        }
        if kind in ("empty", "known"):
            met = met and median <= target
    result["targets_met"] = met
    write_atomically(out / "bench.json", json.dumps(result, indent=2) + "\n")
    return result


def _load() -> float | None:
    try:
        return round(os.getloadavg()[0], 1)
    except OSError:
        return None


def show(d: dict) -> None:
    load = d.get("machine", {}).get("load_average_1m")
    print(f"probeplan run --instance {d['instance']}: {d['repeats']} cold run(s) of each kind"
          + (f" (load average {load} at the end)" if load is not None else ""))
    for kind, r in d["runs"].items():
        mark = "met" if r["met"] else "NOT met"
        mark += "" if kind in ("empty", "known") else ", for comparison"
        print(f"  K {kind:<5} [{r.get('kb_policy', '')}]: median {r['median_s']:.1f} s, max {r['max_s']:.1f} s (target ≤ {r['target_s']:.0f} s: "
              f"{mark}); runs {', '.join(f'{w:.1f}' for w in r['wall_s'])}; sources {'; '.join(r['sources'])}")
        top = sorted(((k, v) for k, v in r["stages_median_s"].items() if k != "total"), key=lambda kv: -kv[1])[:5]
        print("           slowest stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in top))

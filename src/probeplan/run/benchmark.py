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


def bench_run(out: Path, *, instance: int = 15, repeats: int = 3, seed: int = 0) -> dict:
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    walls: dict[str, list[float]] = {"empty": [], "known": []}
    stages: dict[str, list[dict]] = {"empty": [], "known": []}
    sources: dict[str, list[str]] = {"empty": [], "known": []}
    for i in range(repeats):
        kb = out / f"kb_{i}.sqlite"
        for suffix in ("", "-wal", "-shm"):
            Path(f"{kb}{suffix}").unlink(missing_ok=True)
        base = ["run", "--instance", str(instance), "--seed", str(seed), "--kb", str(kb)]
        for kind in ("empty", "known"):
            wall, data = _one(base, out / f"{kind}_{i}")
            walls[kind].append(wall)
            stages[kind].append(data.timings)
            sources[kind].append(",".join(sorted({o["source"] for o in data.objects})))
    result = {"instance": instance, "seed": seed, "repeats": repeats,
              "command": f"probeplan bench run --instance {instance} --repeats {repeats}"
                         + (f" --seed {seed}" if seed else "") + f" --out {out}",
              "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                          "platform": platform.platform()},
              "runs": {}}
    met = True
    for kind in ("empty", "known"):
        median = statistics.median(walls[kind])
        keys = stages[kind][0].keys()
        result["runs"][kind] = {
            "wall_s": [round(w, 2) for w in walls[kind]], "median_s": round(median, 2), "max_s": round(max(walls[kind]), 2),
            "target_s": TARGETS[kind], "met": median <= TARGETS[kind], "sources": sources[kind],
            "stages_median_s": {k: round(statistics.median(t.get(k, 0.0) for t in stages[kind]), 3) for k in keys},
        }
        met = met and median <= TARGETS[kind]
    result["targets_met"] = met
    write_atomically(out / "bench.json", json.dumps(result, indent=2) + "\n")
    return result


def show(d: dict) -> None:
    print(f"probeplan run --instance {d['instance']}: {d['repeats']} cold run(s) of each kind")
    for kind, r in d["runs"].items():
        mark = "met" if r["met"] else "NOT met"
        print(f"  K {kind:<5}: median {r['median_s']:.1f} s, max {r['max_s']:.1f} s (target ≤ {r['target_s']:.0f} s: "
              f"{mark}); runs {', '.join(f'{w:.1f}' for w in r['wall_s'])}; sources {'; '.join(r['sources'])}")
        top = sorted(((k, v) for k, v in r["stages_median_s"].items() if k != "total"), key=lambda kv: -kv[1])[:5]
        print("           slowest stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in top))

"""Writing a sweep's outputs: per benchmark a CSV and a JSON of every trial, its tables and plots;
for the whole sweep ``summary.json`` and ``report.md``."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import TYPE_CHECKING

from ..fileio import write_atomically
from .trial import TRIAL_FIELDS

if TYPE_CHECKING:
    from .sweep import BenchmarkRun, SweepResult


def _cell(value) -> str | int | float:
    if isinstance(value, (dict, list, tuple)):
        return json.dumps(value, separators=(",", ":"), default=str)
    if value is None:
        return ""
    return value


def write_trials_csv(path: Path, run: "BenchmarkRun") -> Path:
    fields = run.benchmark.csv_fields(run.records)
    fields = [f for f in fields if f != "traceback"]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(TRIAL_FIELDS) + fields)
        for r in run.records:
            res = r.get("result", {})
            w.writerow([_cell(r.get(k)) for k in TRIAL_FIELDS] + [_cell(res.get(k)) for k in fields])
    tmp.replace(path)
    return path


def _can_plot() -> bool:
    import importlib.util

    return importlib.util.find_spec("matplotlib") is not None


def write_outputs(result: "SweepResult") -> list[Path]:
    from .report import render_report

    files: list[Path] = []
    out = result.out_dir
    figures = _can_plot()
    if not figures:
        result.notes.append("figures left out: matplotlib is not installed (pip install 'probeplan[bench]'; "
                            "make test and make bench install it); every table is written")
    for run in result.runs:
        if not run.trials:
            continue
        d = out / run.benchmark.name
        d.mkdir(parents=True, exist_ok=True)
        files.append(write_trials_csv(d / "trials.csv", run))
        write_atomically(d / "trials.json", json.dumps(run.records, indent=1, default=str) + "\n")
        files.append(d / "trials.json")
        assert run.summary is not None
        write_atomically(d / "summary.json", json.dumps(run.summary.to_dict(), indent=2, default=str) + "\n")
        files.append(d / "summary.json")
        ok = [r for r in run.records if r.get("status") == "ok"]
        if ok and figures:
            from .plots import use_agg

            use_agg()
            files.extend(run.benchmark.plot(run.summary, ok, d))
    result.files = files
    report = out / "report.md"
    write_atomically(report, render_report(result))
    files.append(report)
    from .report import render_results_section

    section = out / "results.md"
    write_atomically(section, render_results_section(result))
    files.append(section)
    summary = out / "summary.json"
    files.append(summary)
    write_atomically(summary, json.dumps(result.to_dict(), indent=2, default=str) + "\n")
    return files

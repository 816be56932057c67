"""The sweep driver: trials → executor → store → tables, plots and the report.

``run_sweep`` is what every ``probeplan bench`` command calls. It builds the
trials of the benchmarks asked for, skips those the store already has, runs the
rest on the chosen executor, appends each record the moment it arrives, then
writes every output from the store (so a resumed run reports the same as an
uninterrupted one).
"""

from __future__ import annotations

import importlib
import os
import shutil
import tempfile
import time
import traceback
from contextlib import nullcontext
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..model import ProbeplanError
from .benchmark import SweepOptions, get_benchmark
from .cassettes import check_sweep_llm
from .environment import environment
from .executors import executors
from .store import TrialStore
from .sweep import BenchmarkRun, SweepResult
from .trial import Trial, record


_private_cwd: str | None = None


def _isolate_worker(driver_pid: int, base: str) -> None:
    """Give a worker process a working directory of its own (once per sweep).

    Some tools write scratch files into the current directory (Fast Downward's
    translator writes ``output.sas`` there while it runs), so workers sharing
    the driver's directory would read each other's files. Every path a trial
    uses is absolute, so moving is safe; the driver itself never moves, and
    removes ``base`` when the sweep ends.
    """
    global _private_cwd
    if os.getpid() == driver_pid:
        return
    # A long-lived worker (Ray's) may serve several sweeps: move again when the last sweep removed its directory.
    if _private_cwd is None or not _private_cwd.startswith(base + os.sep) or not os.path.isdir(_private_cwd):
        Path(base).mkdir(parents=True, exist_ok=True)
        _private_cwd = tempfile.mkdtemp(prefix=f"worker{os.getpid()}-", dir=base)
        os.chdir(_private_cwd)


def execute(job: tuple[str, str, SweepOptions, Trial, int]) -> dict:
    """Run one trial and return its record; never raises (a failure is a record too). Runs in a worker.

    ``job`` names the module that registers the benchmark, so a worker process can load it, and the
    driver's process id.
    """
    from .stages import trial_llm_usage

    module, bench_name, opts, trial, driver_pid = job
    start = time.perf_counter()
    trial_llm_usage()                    # forget models a previous trial in this process left behind
    try:
        _isolate_worker(driver_pid, str(Path(opts.cache_dir) / "workers"))
        importlib.import_module(module)
        result = get_benchmark(bench_name).run_trial(trial, opts)
        return record(trial, status="ok", result=result, wall_s=time.perf_counter() - start,
                      llm_usage=trial_llm_usage())
    except ProbeplanError as e:
        return record(trial, status="error", result=None, error=str(e), wall_s=time.perf_counter() - start,
                      llm_usage=trial_llm_usage())
    except Exception as e:  # noqa: BLE001 — a bug in one trial must not lose the others
        tb = traceback.format_exc(limit=6)
        return record(trial, status="error", result={"traceback": tb}, error=f"{type(e).__name__}: {e}",
                      wall_s=time.perf_counter() - start, llm_usage=trial_llm_usage())


def llm_cost_table(records: list[dict]):
    """Language-model calls, tokens and cost per method over a benchmark's trials (None without any call)."""
    from .benchmark import Table

    by_method: dict[str, dict] = {}
    for r in records:
        u = r.get("llm_usage")
        if not u:
            continue
        m = by_method.setdefault(r["method"], {"trials": 0, "calls": 0, "tokens_in": 0, "tokens_out": 0,
                                                "cost_usd": 0.0, "unpriced_calls": 0})
        m["trials"] += 1
        for k in ("calls", "tokens_in", "tokens_out", "cost_usd", "unpriced_calls"):
            m[k] += u.get(k, 0)
    if not any(m["calls"] for m in by_method.values()):
        return None, {}
    rows = [[method, m["trials"], m["calls"], m["tokens_in"], m["tokens_out"], round(m["cost_usd"], 6),
             round(m["cost_usd"] / m["trials"], 6)] for method, m in by_method.items()]
    table = Table("Language-model calls and cost", ["method", "trials", "calls", "tokens in", "tokens out",
                                                    "cost (USD)", "cost per trial (USD)"], rows,
                  note="Summed over every trial, errors included, at the prices of the price table "
                       "(docs/llm.md; $PROBEPLAN_PRICES overrides it). A replayed cassette costs what its "
                       "recording cost (0 for a hand-written one).")
    return table, {method: {**m, "cost_usd": round(m["cost_usd"], 6)} for method, m in by_method.items()}


def _progress(enabled: bool, console: Any = None):
    if not enabled:
        return nullcontext(None)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, \
        TimeRemainingColumn

    if console is None:
        from rich.console import Console

        console = Console(stderr=True)
    return Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                    TimeElapsedColumn(), TextColumn("eta"), TimeRemainingColumn(), console=console)


def run_sweep(names: list[str], opts: SweepOptions, out_dir: Path, *, executor: str = "local",
              workers: int | None = None, address: str | None = None, command: str = "",
              progress: bool = True, console: Any = None, skip_unavailable: bool = False) -> SweepResult:
    """Run the benchmarks ``names`` and write their outputs to ``out_dir``.

    ``console`` (a rich console) is where the progress bar is drawn (default: a new one on stderr).
    ``skip_unavailable`` (``bench all``) reports a benchmark whose stage is not installed
    as not run instead of failing the whole sweep.
    """
    started = time.perf_counter()
    out_dir = Path(out_dir)
    if opts.uses_llm:
        opts = replace(opts, llm=check_sweep_llm(opts.llm))
    if not opts.cache_dir:
        opts = replace(opts, cache_dir=str((out_dir / "cache").resolve()))
    runs: list[BenchmarkRun] = []
    for name in names:
        bench = get_benchmark(name)
        known = set(bench.known_methods)
        if skip_unavailable and opts.methods and not known & set(opts.methods):
            runs.append(BenchmarkRun(bench, [], skipped_reason="none of the methods asked for is one of its own "
                                                                f"({', '.join(sorted(known))})"))
            continue
        trials = bench.trials(opts)            # checks the methods and cases first
        reason = bench.unavailable(opts)
        if reason and not skip_unavailable:
            raise ProbeplanError(f"bench {name}: {reason}")
        runs.append(BenchmarkRun(bench, [] if reason else trials, skipped_reason=reason or ""))

    # The executor first: a bad executor setting then leaves no output directory behind.
    with executors.create(executor, workers=workers, address=address) as ex, TrialStore(out_dir) as store:
        env = environment(ex.describe(), opts.llm)
        jobs = []
        for run in runs:
            for t in run.trials:
                if store.finished(t.key):
                    run.reused += 1
                else:
                    jobs.append((type(run.benchmark).__module__, run.benchmark.name, opts, t, os.getpid()))
        by_bench = {r.benchmark.name: r for r in runs}
        with _progress(progress, console) as bar:
            tasks = {}
            if bar is not None:
                for r in runs:
                    if r.trials:
                        tasks[r.benchmark.name] = bar.add_task(r.benchmark.name, total=len(r.trials),
                                                               completed=r.reused)
            try:
                for rec in ex.map_unordered(execute, jobs):
                    store.append(rec)
                    run = by_bench[rec["benchmark"]]
                    run.ran += 1
                    run.trial_time_s += float(rec.get("wall_s", 0.0))
                    if bar is not None:
                        bar.advance(tasks[rec["benchmark"]])
            except ProbeplanError:
                raise
            except Exception as e:  # a worker process died (e.g. a crash in native code)
                raise ProbeplanError(f"a trial's worker stopped ({type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}); "
                                     f"finished trials are kept in {store.path}: run the same command to resume") from None
        for run in runs:
            run.records = list(store.select(t.key for t in run.trials))
    shutil.rmtree(Path(opts.cache_dir) / "workers", ignore_errors=True)

    from .outputs import write_outputs

    result = SweepResult(out_dir, opts, runs, env, command, 0.0)
    for run in runs:
        if run.trials:
            ok = [r for r in run.records if r.get("status") == "ok"]
            run.summary = run.benchmark.summarise(ok, opts)
            table, usage = llm_cost_table(run.records)
            if table is not None:
                run.summary.tables.append(table)
                run.summary.metrics["llm_usage"] = usage
    result.wall_s = time.perf_counter() - started
    result.files = write_outputs(result)
    return result

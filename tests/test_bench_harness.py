"""The benchmark harness: trials, the JSONL store, resuming, executors, outputs and the CLI's bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from probeplan.bench.benchmark import Benchmark, Summary, SweepOptions, Table, benchmarks
from probeplan.bench.harness import run_sweep
from probeplan.bench.store import STORE_NAME, TrialStore, read_records
from probeplan.bench.trial import Trial, derive_seed, record
from probeplan.model import ProbeplanError

HERE = Path(__file__).resolve().parent


@benchmarks.register("arith")
class ArithBenchmark(Benchmark):
    """A benchmark whose trials compute something checkable from their seed (and can be slow or fail)."""

    name = "arith"
    title = "Arithmetic"
    paper_ref = "none"
    offline_methods = ("square", "slow", "flaky", "stuck")

    def cases(self, opts: SweepOptions) -> list[str]:
        return [str(n) for n in (opts.instances or (1, 2, 3))]

    def run_trial(self, trial: Trial, opts: SweepOptions) -> dict:
        if trial.method == "slow":
            time.sleep(0.4)
        if trial.method == "stuck" and trial.case == "3":
            time.sleep(60)
        if trial.method == "flaky" and trial.index == 1 and not Path(os.environ.get("ARITH_FIXED", "/nonexistent")).exists():
            raise ProbeplanError("flaky trial fails until ARITH_FIXED exists")
        return {"value": int(trial.case) * 1000 + trial.index, "seed_mod": trial.seed % 97, "pid": os.getpid(),
                "cwd": os.getcwd()}

    def summarise(self, records: list[dict], opts: SweepOptions) -> Summary:
        total = sum(r["result"]["value"] for r in records)
        return Summary(self.name, [Table("Sum", ["trials", "sum"], [[len(records), total]])],
                       {"sum": total, "headline": [f"sum {total}"]})


def _sweep(tmp_path: Path, methods=("square",), trials=2, **kw):
    opts = SweepOptions(trials=trials, seed=7, methods=methods)
    return run_sweep(["arith"], opts, tmp_path, progress=False, **kw)


def test_trial_seed_is_stable_and_depends_on_key_and_master_seed():
    t = Trial("arith", "square", "1", 0, 7)
    assert t.seed == Trial("arith", "square", "1", 0, 7).seed
    assert t.seed != Trial("arith", "square", "1", 1, 7).seed
    assert t.seed != Trial("arith", "square", "1", 0, 8).seed
    assert t.seed == derive_seed(7, "arith|square|1|0")
    assert "llm=replay:x" in Trial("arith", "square", "1", 0, 7, llm="replay:x").key


def test_store_appends_whole_lines_and_cuts_a_torn_tail(tmp_path):
    t = Trial("arith", "square", "1", 0, 7)
    with TrialStore(tmp_path) as store:
        store.append(record(t, status="ok", result={"value": 1}))
    path = tmp_path / STORE_NAME
    with path.open("ab") as f:                  # what a kill in the middle of a write leaves
        f.write(b'{"key": "arith|square|2|0|seed=7", "sta')
    assert [r["key"] for r in read_records(path)] == [t.key]
    with TrialStore(tmp_path) as store:
        assert store.finished(t.key)
        store.append(record(Trial("arith", "square", "3", 0, 7), status="ok", result={}))
    lines = path.read_text().splitlines()
    assert len(lines) == 2 and all(json.loads(line)["status"] == "ok" for line in lines)


def test_store_refuses_a_second_writer(tmp_path):
    with TrialStore(tmp_path):
        with pytest.raises(ProbeplanError, match="another benchmark run"):
            TrialStore(tmp_path).open()


def test_sweep_writes_outputs_and_results_follow_from_the_seed(tmp_path):
    res = _sweep(tmp_path)
    run = res.runs[0]
    assert (run.ran, run.reused, len(run.failed)) == (6, 0, 0)
    values = sorted(r["result"]["value"] for r in run.records)
    assert values == [1000, 1001, 2000, 2001, 3000, 3001]
    for r in run.records:
        assert r["result"]["seed_mod"] == Trial("arith", "square", r["case"], r["index"], 7).seed % 97
    csv_lines = (tmp_path / "arith" / "trials.csv").read_text().splitlines()
    assert csv_lines[0].startswith("key,benchmark,method,case,index,seed") and "value" in csv_lines[0]
    assert len(csv_lines) == 7
    assert len(json.loads((tmp_path / "arith" / "trials.json").read_text())) == 6
    report = (tmp_path / "report.md").read_text()
    assert "| 6 | 12003 |" in report and "Seed: 7" in report and "MuJoCo" in report
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["benchmarks"]["arith"]["metrics"]["sum"] == 12003


def test_restart_skips_finished_trials_and_retries_failed_ones(tmp_path, monkeypatch):
    first = _sweep(tmp_path, methods=("flaky",), trials=3)
    assert first.runs[0].ran == 9 and len(first.runs[0].failed) == 3
    assert "flaky trial fails" in (tmp_path / "report.md").read_text()
    marker = tmp_path / "fixed"
    marker.touch()
    monkeypatch.setenv("ARITH_FIXED", str(marker))
    second = _sweep(tmp_path, methods=("flaky",), trials=3)
    assert (second.runs[0].ran, second.runs[0].reused, len(second.runs[0].failed)) == (3, 6, 0)
    third = _sweep(tmp_path, methods=("flaky",), trials=4)   # one more trial per case: only those run
    assert (third.runs[0].ran, third.runs[0].reused) == (3, 9)


def test_local_pool_gives_the_same_results_as_one_process(tmp_path):
    one = _sweep(tmp_path / "one", workers=1)
    two = _sweep(tmp_path / "two", workers=2)
    strip = lambda run: sorted((r["key"], r["result"]["value"], r["result"]["seed_mod"]) for r in run.records)
    assert strip(one.runs[0]) == strip(two.runs[0])
    assert all(r["result"]["pid"] != os.getpid() for r in two.runs[0].records)
    # each worker process works in a directory of its own (scratch files of tools cannot collide),
    # removed when the sweep ends; the driver stays where it was
    cwd_of = {}
    for r in two.runs[0].records:
        cwd_of.setdefault(r["result"]["pid"], set()).add(r["result"]["cwd"])
    cwds = [c for s in cwd_of.values() for c in s]
    assert all(len(s) == 1 for s in cwd_of.values()) and len(set(cwds)) == len(cwd_of)
    assert all(c != os.getcwd() and not Path(c).exists() for c in cwds)
    assert all(r["result"]["cwd"] == os.getcwd() for r in one.runs[0].records)


KILL_SCRIPT = """
import sys
from pathlib import Path
import test_bench_harness  # registers the arith benchmark
from probeplan.bench.benchmark import SweepOptions
from probeplan.bench.harness import run_sweep
run_sweep(["arith"], SweepOptions(trials=5, seed=7, methods=("slow",)), Path(sys.argv[1]), workers=1, progress=False)
"""


def _start_sweep(script: str, out_dir: Path) -> subprocess.Popen:
    """Run a sweep script in a process of its own (it imports this module to register the arith benchmark)."""
    env = dict(os.environ, PYTHONPATH=str(HERE) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen([sys.executable, "-c", script, str(out_dir)], env=env)


def _wait_for_records(store: Path, n: int) -> None:
    """Poll the store until it holds ``n`` records (giving up after a minute; the caller's asserts then fail)."""
    deadline = time.time() + 60
    while time.time() < deadline and (not store.exists() or len(read_records(store)) < n):
        time.sleep(0.1)


def _running(pid: int) -> bool:
    """True while ``pid`` is a live process (an exited one waiting to be reaped does not count)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_a_killed_run_keeps_every_finished_trial_and_resumes(tmp_path):
    proc = _start_sweep(KILL_SCRIPT, tmp_path)
    store = tmp_path / STORE_NAME
    _wait_for_records(store, 3)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    kept = read_records(store)
    assert 3 <= len(kept) < 15
    assert all(r["status"] == "ok" for r in kept)
    res = run_sweep(["arith"], SweepOptions(trials=5, seed=7, methods=("slow",)), tmp_path, workers=2,
                    progress=False)
    assert res.runs[0].reused == len(kept) and res.runs[0].ran == 15 - len(kept)
    assert len(read_records(store)) == 15


# The driver is started with Python's own SIGINT handler: a test run started in the background inherits
# SIGINT ignored, and an ignored interrupt is not what this test is about.
INTERRUPT_SCRIPT = """
import signal
import sys
from pathlib import Path
signal.signal(signal.SIGINT, signal.default_int_handler)
import test_bench_harness
from probeplan.bench.benchmark import SweepOptions
from probeplan.bench.harness import run_sweep
try:
    run_sweep(["arith"], SweepOptions(trials=3, seed=7, methods=("stuck",)), Path(sys.argv[1]), workers=2,
              progress=False)
except KeyboardInterrupt:
    sys.exit(130)
"""


def test_an_interrupted_run_stops_its_workers_at_once(tmp_path):
    proc = _start_sweep(INTERRUPT_SCRIPT, tmp_path)
    store = tmp_path / STORE_NAME
    _wait_for_records(store, 6)              # cases 1 and 2 finish, both workers then hang on case 3
    kept = read_records(store)
    assert len(kept) == 6
    workers = {r["result"]["pid"] for r in kept}
    assert proc.pid not in workers and all(_running(pid) for pid in workers)
    os.kill(proc.pid, signal.SIGINT)
    assert proc.wait(timeout=30) == 130      # a driver waiting for its hanging trials would take 60 s
    assert not any(_running(pid) for pid in workers)
    assert len(read_records(store)) == 6


def test_ray_executor_without_ray_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(ProbeplanError, match=r"needs Ray: pip install 'probeplan\[ray\]'"):
        _sweep(tmp_path, executor="ray")


def test_unknown_method_and_executor_are_clear_errors(tmp_path):
    with pytest.raises(ProbeplanError, match="unknown method"):
        _sweep(tmp_path, methods=("cube",))
    with pytest.raises(ProbeplanError, match="unknown executor 'slurm'"):
        _sweep(tmp_path, executor="slurm")
    with pytest.raises(ProbeplanError, match="--address is for --executor ray"):
        _sweep(tmp_path, address="10.0.0.1:6379")
    with pytest.raises(ProbeplanError, match="no Ray cluster answers there"):
        _sweep(tmp_path / "ray", executor="ray", address="127.0.0.1:1")
    with pytest.raises(ProbeplanError, match="expected HOST:PORT"):
        _sweep(tmp_path / "ray", executor="ray", address="headnode")
    assert not (tmp_path / "ray").exists()


def _cli(*args: str) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).parent / "probeplan"
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args, message", [
    (["bench", "planning", "--out", "X", "--instances", "0-3"], "--instances: 0 is outside 1–38"),
    (["bench", "planning", "--out", "X", "--instances", "5-2"], "runs backwards"),
    (["bench", "planning", "--out", "X", "--instances", "a"], "is not a number"),
    (["bench", "planning", "--out", "X", "--methods", "llm"], "ask a language model"),
    (["bench", "planning", "--out", "X", "--llm", "replay:/nonexistent/dir"], "does not exist"),
    (["bench", "naming", "--out", "X", "--objects", "1,2"], "bench naming: No such option: --objects"),
    (["bench", "probing", "--out", "X", "--instances", "1"], "bench probing: No such option: --instances"),
])
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, args, message):
    args = [str(tmp_path / "out") if a == "X" else a for a in args]
    p = _cli(*args)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_bench_all_skips_benchmarks_none_of_whose_methods_were_asked_for(tmp_path):
    res = run_sweep(["arith", "planning"], SweepOptions(trials=1, methods=("square",)), tmp_path, progress=False,
                    skip_unavailable=True)
    arith, planning = res.runs
    assert arith.ran == 3 and not planning.trials
    assert "none of the methods asked for" in planning.skipped_reason
    assert "Not run: none of the methods asked for" in (tmp_path / "report.md").read_text()


def test_without_matplotlib_the_tables_are_written_and_the_missing_figures_are_named(tmp_path, monkeypatch):
    import probeplan.bench.outputs as outputs

    plotted = []
    monkeypatch.setattr(ArithBenchmark, "plot", lambda self, summary, ok, d: plotted.append(d) or [], raising=False)
    monkeypatch.setattr(outputs, "_can_plot", lambda: False)
    res = _sweep(tmp_path)
    assert plotted == [] and res.notes and "matplotlib" in res.notes[0]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["notes"] == res.notes
    assert "matplotlib is not installed" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "arith" / "trials.csv").is_file()
    monkeypatch.setattr(outputs, "_can_plot", lambda: True)
    again = _sweep(tmp_path / "with")
    assert not again.notes and len(plotted) == 1

"""Commands: ``probeplan calibrate …``, fitting the offline stages to the lab.

``probeplan calibrate probing`` probes the paper's 14 objects over several
seeds, records the measured features and chooses the measured prober's two
thresholds (see :mod:`probeplan.reasoner.probing.calibration`).
"""

from __future__ import annotations

import shlex
import time
from pathlib import Path
from typing import Optional

import typer

from ..fileio import write_atomically
from ..model import ProbeplanError
from .app import app
from .bench import parse_int_list
from .common import dumps, emit

calibrate_app = typer.Typer(help="Fit the offline stages' thresholds to the lab.", no_args_is_help=True)
app.add_typer(calibrate_app, name="calibrate")


@calibrate_app.command("probing")
def probing_cmd(
    out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR", show_default=False,
                                       help="Directory for thresholds.yaml, features.csv and calibration.json."),
    seeds: str = typer.Option("1-10", "--seeds", metavar="LIST", help="Scene seeds, e.g. 1-10 or 1,4,9."),
    workers: int = typer.Option(1, "--workers", "-w", metavar="N", min=1, help="Parallel probes (each its own process)."),
    install: bool = typer.Option(False, "--install",
                                 help="Also make the new thresholds the ones the prober uses (your user file; "
                                      "see --show)."),
    show: bool = typer.Option(False, "--show", help="Show the thresholds the prober uses now, and from which file."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
) -> None:
    """Probe the paper's 14 objects on each seed and choose the measured prober's thresholds."""
    if show:
        _show_thresholds(as_json)
        return
    if out is None:
        raise ProbeplanError("calibrate probing: give --out DIR (or --show)")
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..dataset import paper_objects
    from ..reasoner.probing import calibration as cal
    from ..reasoner.probing.measured import THRESHOLDS_FILE, user_thresholds_path

    from .common import console

    seed_list = list(parse_int_list(seeds, "seeds", 0, 10**9))
    if not seed_list:
        raise ProbeplanError("--seeds: give at least one seed, e.g. 1-10")
    # the command that reproduces this fit (the options that change it, in a fixed order)
    command = shlex.join(["probeplan", "calibrate", "probing", "--seeds", seeds, "--out", str(out)]
                         + (["--workers", str(workers)] if workers > 1 else []) + (["--install"] if install else []))
    total = len(seed_list) * len(paper_objects())
    t0 = time.perf_counter()
    with Progress(TextColumn("calibrating"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.description}"),
                  TimeElapsedColumn(), console=console, disable=quiet, transient=True) as bar:
        task = bar.add_task("", total=total)

        def done(s: cal.Sample | cal.Failure) -> None:
            bar.update(task, advance=1, description=f"object {s.index} seed {s.seed}")

        samples, failures = cal.collect(seed_list, workers=workers, on_done=done)
    if not samples:
        raise ProbeplanError(f"calibration: every probe failed; the first: {failures[0].error}")
    thresholds, splits = cal.fit(samples)
    acc = cal.accuracy(samples, thresholds)

    out.mkdir(parents=True, exist_ok=True)
    text = cal.thresholds_text(thresholds, splits, command, seed_list, failures)
    write_atomically(out / THRESHOLDS_FILE, text)
    cal.write_features_csv(samples, out / "features.csv")
    installed = None
    if install:
        installed = user_thresholds_path()
        try:
            write_atomically(installed, text)     # the prober reads this file: never leave half of it
        except OSError as e:
            raise ProbeplanError(f"cannot write {installed}: {e.strerror or e}") from None
    result = {
        "command": command,
        "seeds": seed_list,
        "objects": [o.index for o in paper_objects()],
        "probes": len(samples),
        "failed_probes": [f.to_dict() for f in failures],
        "thresholds": cal.fitted_values(thresholds),
        "fit": {k: v.to_dict() for k, v in splits.items()},
        "training_accuracy": acc,
        "files": {"thresholds": str(out / THRESHOLDS_FILE), "features": str(out / "features.csv"),
                  "report": str(out / "calibration.json"), "installed": str(installed) if installed else None},
        "wall_time_s": round(time.perf_counter() - t0, 1),
    }
    write_atomically(out / "calibration.json", dumps(result) + "\n")

    def human(r: dict) -> None:
        console.print(f"calibrated on {r['probes']} probes of objects 1–14 (seeds {seeds}) "
                      f"in {r['wall_time_s']} s", soft_wrap=True)
        for key, f in r["fit"].items():
            console.print(f"  {key}: threshold {f['threshold']}  ({f['below']} ≤ {f['lower_class_max']}, "
                          f"{f['above']} ≥ {f['upper_class_min']}, margin {f['margin']}, {f['errors']} errors)",
                          soft_wrap=True)
        for f in r["failed_probes"]:
            console.print(f"  [yellow]not fitted[/]: object {f['object']} seed {f['seed']}: {f['error']}", soft_wrap=True)
        console.print(f"  accuracy on these probes: {r['training_accuracy']['accuracy_pct']} %", soft_wrap=True)
        console.print(f"  wrote {r['files']['thresholds']}" + (f" and {installed}" if installed else ""), soft_wrap=True)

    emit(result, as_json, human)


def _show_thresholds(as_json: bool) -> None:
    """What ``calibrate probing --show`` prints: the thresholds in use, their file, and how they were fitted."""
    from ..reasoner.probing.measured import BUNDLED, Thresholds, user_thresholds_path

    t = Thresholds.load()
    user = user_thresholds_path()
    header: list[str] = []
    if t.source != BUNDLED:
        header = [line[2:] for line in Path(t.source).read_text().splitlines() if line.startswith("# ")]
    else:
        from importlib import resources

        text = resources.files("probeplan.reasoner.probing").joinpath("thresholds.yaml").read_text()
        header = [line[2:] for line in text.splitlines() if line.startswith("# ")]
    data = {"thresholds": {"change_during": t.change, "residual": t.residual}, "file": t.source,
            "user_file": str(user), "user_file_in_use": t.source == str(user), "written_by": header}

    def human(d: dict) -> None:
        where = "your calibration" if d["user_file_in_use"] else "the thresholds bundled with probeplan"
        print(f"thresholds in use ({where}): change_during {d['thresholds']['change_during']:g}, "
              f"residual {d['thresholds']['residual']:g}")
        print(f"file: {d['file']}")
        for line in d["written_by"]:
            print(f"  {line}")
        if not d["user_file_in_use"]:
            print(f"calibrate probing --install writes {d['user_file']}, which is then used instead")

    emit(data, as_json, human)

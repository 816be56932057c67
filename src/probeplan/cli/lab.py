"""Commands: ``probeplan scene``, ``probeplan probe`` and ``probeplan bench lab`` (the simulated lab)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer

from ..fileio import write_atomically
from ..images import save_png
from ..model import ProbeAction, ProbeplanError
from .app import app
from .bench import bench_app
from .common import ForceOption, emit


def camera_dict(cam) -> dict:
    return {"width": cam.width, "height": cam.height, "K": [list(r) for r in cam.K],
            "world_to_camera": [list(r) for r in cam.world_to_camera]}


def _scene_arg(instance: Optional[int], scene: Optional[Path]):
    from ..lab.simulator import instance_scene, scene_from_file

    if (instance is None) == (scene is None):
        raise ProbeplanError("give exactly one of --instance N or --scene FILE")
    return instance_scene(instance) if instance is not None else scene_from_file(scene)


@app.command("scene")
def scene_cmd(
    instance: Optional[int] = typer.Option(None, "--instance", metavar="N", help="Paper instance 1-38."),
    scene: Optional[Path] = typer.Option(None, "--scene", metavar="FILE", help="Scene YAML listing spec names or spec paths."),
    out: Path = typer.Option(..., "--out", "-o", metavar="DIR", help="Directory for top.png, side.png, the empty-table images and scene.json."),
    seed: int = typer.Option(0, "--seed", metavar="S", help="Seed of layout, lighting and camera jitter."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    force: ForceOption = False,
) -> None:
    """Lay a scene out on the table and capture it from the top and side cameras."""
    from ..lab import labs
    from ..outputs import OutputFolder
    from .common import dumps

    lab_scene = _scene_arg(instance, scene)
    t0 = time.perf_counter()
    with OutputFolder(out, command="scene", force=force), labs.create("mujoco") as lab:
        lab.setup(lab_scene, seed=seed)
        views = lab.capture()
        background = lab.capture_background()
        wall = time.perf_counter() - t0
        out.mkdir(parents=True, exist_ok=True)
        images = {v: str(save_png(out / f"{v}.png", views.images[v])) for v in views.images}
        bg = {v: str(save_png(out / f"background_{v}.png", background.images[v])) for v in background.images}
        result = {
            "scene": lab_scene.name,
            "seed": seed,
            "objects": list(lab_scene.objects),
            "instruction": lab_scene.instruction,
            "images": images,
            "background": bg,
            "cameras": {v: camera_dict(c) for v, c in views.cameras.items()},
            "table_height": views.table_height,
            # Where the simulator put each object: ground truth for scoring detection, not for the reasoner.
            "layout": [o.to_dict() for o in lab.layout()],
            "wall_time_s": round(wall, 3),
        }
        write_atomically(out / "scene.json", dumps(result) + "\n")

    def human(r: dict) -> None:
        from .common import console

        console.print(f"scene {r['scene']} (seed {r['seed']}): {len(r['objects'])} objects -> {out}/top.png, "
                      f"{out}/side.png in {r['wall_time_s']:.2f} s", soft_wrap=True)

    emit(result, as_json, human)


def save_probe(record, out: Path, name: str, spec_name: str) -> dict:
    """Write a probe's images, background, sensing series and media under ``out``; return the JSON result."""
    from ..lab.probing import summarize
    from ..media import save_probe_media

    out.mkdir(parents=True, exist_ok=True)
    images = {ph: {v: str(save_png(out / f"{ph}_{v}.png", img)) for v, img in views.items()}
              for ph, views in record.images.items()}
    background = {v: str(save_png(out / f"background_{v}.png", img)) for v, img in record.background.items()}
    series = record.sensing.save(out / "sensing.csv")
    media = save_probe_media(record, out, name)
    return {
        "object": name,
        "spec": spec_name,
        "action": record.action.value,
        "images": images,
        "background": background,
        "cameras": {v: camera_dict(c) for v, c in record.cameras.items()},
        "table_height": record.table_height,
        "sensing": {**summarize(record), "series": str(series)},
        "media": {k: str(p) for k, p in media.items()},
        "frames": len(record.frames),
        "sim_time_s": round(record.sim_time_s, 3),
        "wall_time_s": round(record.wall_time_s, 3),
        "real_time_factor": round(record.sim_time_s / record.wall_time_s, 3) if record.wall_time_s > 0 else None,
    }


def _probe_action(action: str, spec):
    if action == "auto":
        return ProbeAction.for_dimension(spec.dimension)
    try:
        return ProbeAction(action)
    except ValueError:
        raise ProbeplanError(f"unknown action {action!r} (expected auto, bend, fold or push)") from None


#: Frames the ``probe`` command records by default (the run records as many).
PROBE_FRAMES = 30


def decide_probe(record, dimension) -> dict:
    """What the offline decision tree decides from ``record`` for an object of ``dimension``, with the one-line
    summary of its path (the evidence line) and the full evidence."""
    from ..model import SHAPES
    from ..reasoner.probing import probers

    # The tree takes the dimension from the object's name, as perception would have given it.
    decision = probers.create("measured").decide(record, f"probed_{dimension.value}_{SHAPES[dimension][0]}")
    return {"property": decision.property.value, "word": decision.property.word, "method": decision.method,
            "evidence_line": decision.evidence.get("summary", ""), "evidence": decision.evidence}


@app.command("probe")
def probe_cmd(
    obj: Optional[str] = typer.Option(None, "--object", metavar="NAME", help="Spec name (paper_05, lookalike_A) or an unambiguous paper object name."),
    spec_file: Optional[Path] = typer.Option(None, "--spec", metavar="FILE", help="Object spec YAML file."),
    action: str = typer.Option("auto", "--action", metavar="auto|bend|fold|push", help="auto (by the object's dimension), bend, fold or push."),
    seed: int = typer.Option(0, "--seed", metavar="S", help="Seed of placement, lighting and camera jitter at the station."),
    out: Path = typer.Option(..., "--out", "-o", metavar="DIR",
                             help="Directory for the images, animations, sensing.csv, sensing.png and probe.json."),
    decide: bool = typer.Option(False, "--decide",
                                help="Also decide the property from the probe (the offline decision tree) and print "
                                     "it with its evidence."),
    frames: int = typer.Option(PROBE_FRAMES, "--frames", metavar="N", min=0,
                               help="Frames recorded for the animations (0: no animation)."),
    flap: Optional[float] = typer.Option(None, "--flap", metavar="M",
                                         help="Fold only the last M metres of the sheet instead of folding it in "
                                              "half (the flap check's fold; fold only)."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    force: ForceOption = False,
) -> None:
    """Probe one object at the probing station: deform, recover, and capture before / during / after."""
    from ..lab import physics_log
    from ..lab.ranges import simulated_model
    from ..lab.simulator import probe_spec
    from ..outputs import OutputFolder
    from ..lab.spec import load_spec_file, resolve_spec
    from .common import dumps

    if (obj is None) == (spec_file is None):
        raise ProbeplanError("give exactly one of --object NAME or --spec FILE")
    spec = resolve_spec(obj) if obj is not None else load_spec_file(spec_file)
    act = _probe_action(action, spec)
    if decide and act is not ProbeAction.for_dimension(spec.dimension):
        raise ProbeplanError(f"--decide: the decision tree decides from the action of the object's dimension "
                             f"({ProbeAction.for_dimension(spec.dimension).value} for a {spec.dimension.value} "
                             f"object), not from {act.value}")
    with OutputFolder(out, command="probe", force=force):
        record = probe_spec(spec, act, seed=seed, label=obj or spec.name, frames=frames, flap=flap)
        result = save_probe(record, out, obj or spec.name, spec.name)
        result["simulated_as"] = simulated_model(spec)      # the material model the lab used: chain or flex
        result["flap_m"] = record.flap                      # how much of the sheet a flap fold folded (else null)
        if decide:
            result["decision"] = decide_probe(record, spec.dimension)
        result["physics_warnings"] = physics_log.take()
        write_atomically(out / "probe.json", dumps(result) + "\n")

    def human(r: dict) -> None:
        from .common import console

        s = r["sensing"]
        console.print(f"{r['object']}: {r['action']} + recover, peak force {s['peak_force_n']:.1f} N, travel "
                      f"{s['achieved_travel_m'] * 1000:.0f}/{s['commanded_travel_m'] * 1000:.0f} mm, "
                      f"{r['sim_time_s']:.2f} s simulated in {r['wall_time_s']:.2f} s -> {out}", soft_wrap=True)
        for w in r["physics_warnings"]:
            console.print(f"warning: physics: {w}", soft_wrap=True)
        if "decision" in r:
            d = r["decision"]
            print(f"decision: {d['property']} ({d['word']}), by {d['method']}: {d['evidence_line']}")

    emit(result, as_json, human)


@bench_app.command("lab")
def bench_lab(
    trials: int = typer.Option(1, "--trials", "-T", metavar="N", min=1, help="Probes per object."),
    objects: str = typer.Option("all", "--objects", metavar="LIST|DIR", help="Comma-separated spec names, 'all' for the "
                                "bundled library, or a directory of spec files (e.g. one written by 'probeplan lab sample')."),
    instance: int = typer.Option(8, "--instance", metavar="N", help="Paper instance for the scene timing (8 has 7 objects)."),
    no_scene: bool = typer.Option(False, "--no-scene", help="Time the probes only, not the 7-object scene."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR", help="Directory for bench_lab.json."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Time probes (all captures) and a 7-object scene (composed, both views rendered); report peak memory."""
    import resource
    import statistics

    from ..lab import labs
    from ..lab.fidelity import judge, probe_with_state
    from ..lab.simulator import instance_scene
    from ..lab.spec import library_names, resolve_spec
    from ..model import ProbeAction
    from .common import dumps

    if trials < 1:
        raise ProbeplanError("--trials must be at least 1")
    truth: dict = {}
    if Path(objects).is_dir():
        from ..bench.probing import user_specs, user_truth
        from ..lab.spec import load_spec_file

        specs = [load_spec_file(p) for p in user_specs(objects).values()]
        truth = {k: v.value for k, v in user_truth(objects).items()}
    else:
        names = list(library_names()) if objects == "all" else [n.strip() for n in objects.split(",") if n.strip()]
        specs = [resolve_spec(n) for n in names]

    scene_times = []
    n_objects = 0
    if not no_scene:
        with labs.create("mujoco") as lab:
            for k in range(max(trials, 3)):
                t0 = time.perf_counter()
                lab.setup(instance_scene(instance), seed=k)
                lab.capture()
                scene_times.append(time.perf_counter() - t0)
            n_objects = len(lab.layout())
    rss_scene = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    probes, failures = [], []
    for spec in specs:
        act = ProbeAction.for_dimension(spec.dimension)
        for k in range(trials):
            t0 = time.perf_counter()
            try:
                # the same probe as probe_spec, keeping the simulator's own state for the fidelity measures
                r, fid = probe_with_state(spec, act, seed=k)
            except ProbeplanError as e:     # a failed probe is counted and named, never dropped
                failures.append({"object": spec.name, "spec": spec.source, "action": act.value, "seed": k,
                                 "error": str(e), "wall_time_s": round(time.perf_counter() - t0, 3)})
                continue
            wall = time.perf_counter() - t0
            row = {"object": spec.name, "action": act.value, "seed": k, "wall_time_s": round(wall, 3),
                   "sim_time_s": round(r.sim_time_s, 3), "real_time_factor": round(r.sim_time_s / wall, 3),
                   "fidelity": {"before": round(fid.before, 4), "during": round(fid.during, 4),
                                "after": round(fid.after, 4), "kept": round(fid.kept, 3)}}
            if spec.name in truth:
                row["class"] = truth[spec.name]
                row["fidelity"]["unfaithful"] = judge(truth[spec.name].removeprefix("is_"), fid)
            probes.append(row)
    if not probes:
        raise ProbeplanError(f"every probe failed ({len(failures)}); first: {failures[0]['error']}")
    walls = [p["wall_time_s"] for p in probes]
    rss_all = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    per_class = {}
    for c in sorted({p["class"] for p in probes if "class" in p}):
        rows = [p for p in probes if p.get("class") == c]
        w = [p["wall_time_s"] for p in rows]
        kept = [p["fidelity"]["kept"] for p in rows]
        per_class[c] = {"count": len(w), "median": round(statistics.median(w), 3), "max": round(max(w), 3),
                        "kept": {"min": min(kept), "median": round(statistics.median(kept), 3), "max": max(kept)},
                        "unfaithful": [f"{p['object']} (seed {p['seed']}): {p['fidelity']['unfaithful']}"
                                       for p in rows if p["fidelity"]["unfaithful"]]}
    result = {
        "probe": {
            "count": len(probes) + len(failures),
            "failed": len(failures),
            "wall_time_s": {"median": round(statistics.median(walls), 3), "max": round(max(walls), 3)},
            "real_time_factor": {"median": round(statistics.median(p["real_time_factor"] for p in probes), 3),
                                 "min": round(min(p["real_time_factor"] for p in probes), 3)},
            "target_wall_time_s": 5.0,
            "target_median_wall_time_s": 1.0,
            "meets_target": not failures and max(walls) <= 5.0 and statistics.median(walls) <= 1.0,
            "per_class": per_class,
            "failures": failures,
            "runs": probes,
        },
        "memory": {"peak_rss_mb_after_scene": round(rss_scene, 1), "peak_rss_mb": round(rss_all, 1),
                   "target_mb": 2048, "meets_target": rss_all < 2048},
    }
    if scene_times:
        result["scene"] = {
            "instance": instance, "objects": n_objects,
            "first_s": round(scene_times[0], 3),
            "warm_median_s": round(statistics.median(scene_times[1:]), 3),
            "max_s": round(max(scene_times), 3),
            "target_s": 2.0,
            "meets_target": max(scene_times) <= 2.0,
        }
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_atomically(out / "bench_lab.json", dumps(result) + "\n")

    def human(r: dict) -> None:
        from .common import console

        p, m = r["probe"], r["memory"]
        console.print(f"probe ({p['count']} runs, {p['failed']} failed): wall median {p['wall_time_s']['median']:.2f} s, "
                      f"max {p['wall_time_s']['max']:.2f} s (target: every probe <= 5 s, median <= 1 s), real-time "
                      f"factor median {p['real_time_factor']['median']:.2f}", soft_wrap=True)
        for c, v in p["per_class"].items():
            console.print(f"  {c}: {v['count']} probes, median {v['median']:.2f} s, max {v['max']:.2f} s; kept "
                          f"{v['kept']['min']:.2f}-{v['kept']['max']:.2f} (median {v['kept']['median']:.2f}), "
                          f"{len(v['unfaithful'])} unfaithful", soft_wrap=True)
            for u in v["unfaithful"]:
                console.print(f"    unfaithful: {u}", soft_wrap=True)
        for fl in p["failures"]:
            console.print(f"  FAILED {fl['spec']} ({fl['action']}, seed {fl['seed']}): {fl['error']}", soft_wrap=True)
        if "scene" in r:
            s = r["scene"]
            console.print(f"scene ({s['objects']} objects, both views): first {s['first_s']:.2f} s, warm median "
                          f"{s['warm_median_s']:.2f} s, max {s['max_s']:.2f} s (target 2 s)", soft_wrap=True)
        console.print(f"memory: peak RSS {m['peak_rss_mb_after_scene']:.0f} MB after the scene, "
                      f"{m['peak_rss_mb']:.0f} MB overall (target < 2048 MB)", soft_wrap=True)

    emit(result, as_json, human)


lab_app = typer.Typer(help="The lab's objects: generate sets of unseen objects.", no_args_is_help=True)
app.add_typer(lab_app, name="lab")


@lab_app.command("sample")
def lab_sample(
    n: int = typer.Option(..., "--n", metavar="N", help="How many objects (split evenly over the five property classes)."),
    seed: int = typer.Option(0, "--seed", metavar="S", help="Seed of the draw; the same seed writes the same files."),
    out: Path = typer.Option(..., "--out", "-o", metavar="DIR", help="Directory for the spec files and truth.yaml."),
    force: bool = typer.Option(False, "--force", help="Replace the spec files a previous set left in DIR."),
    table: Optional[Path] = typer.Option(None, "--table", metavar="FILE",
                                         help="A materials table of your own, in the format of the bundled one "
                                              "(docs/lab.md); default: the bundled table."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Draw N objects from the table of everyday materials and write their spec files and truth.yaml."""
    from ..lab.sample import sample_objects, write_set

    summary = write_set(sample_objects(n, seed, table=table), out, seed, force=force, table=table)
    result = {**summary, "out": str(out), "truth": str(out / "truth.yaml")}

    def human(r: dict) -> None:
        from .common import console

        classes = ", ".join(f"{c} {k}" for c, k in r["per_class"].items())
        console.print(f"{r['count']} objects ({classes}) from {len(r['per_material'])} materials -> {out}/",
                      soft_wrap=True)

    emit(result, as_json, human)

"""Probing in the simulated lab: every object shows its class's signature, judged from sensing and images only.

Ground truth is read only to know which signature to expect. The image measures
below use nothing but the captures and the empty-station background: object
pixels are those that differ from the background (minus shadows and the robot's
cyan end effectors), summarised by area and principal extents.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan import dataset
from probeplan.lab import LabScene, ProbeTarget, labs
from probeplan.lab.probing import Station, summarize
from probeplan.lab.simulator import probe_spec
from probeplan.lab.spec import parse_spec, resolve_spec
from probeplan.lab.world import world_config
from probeplan.model import Dimension, ProbeAction, ProbeplanError, Property

SEEDS = (0, 1, 2)
OBJECTS = [o.spec for o in dataset.paper_objects() + dataset.lookalikes()]


# --------------------------------------------------------------------------- image measures (test-side)


def gripper_pixels(img: np.ndarray) -> np.ndarray:
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (g > 1.6 * r + 12) & (b > 1.6 * r + 12) & (g * 100 > 60 * b)


def grow(mask: np.ndarray, k: int) -> np.ndarray:
    p = np.pad(mask, k)
    out = np.zeros_like(mask)
    h, w = mask.shape
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            out |= p[k + dy: k + dy + h, k + dx: k + dx + w]
    return out


def object_pixels(img: np.ndarray, bg: np.ndarray) -> np.ndarray:
    i, j = img.astype(float), bg.astype(float)
    differs = np.abs(i - j).sum(axis=2) > 30
    ci, cj = i / (i.sum(axis=2, keepdims=True) + 1e-6), j / (j.sum(axis=2, keepdims=True) + 1e-6)
    shadow = (i.sum(axis=2) < j.sum(axis=2)) & (np.abs(ci - cj).sum(axis=2) < 0.045)  # darker, same hue
    return differs & ~shadow


def descriptor(mask: np.ndarray) -> np.ndarray:
    """Pixel count and the two principal extents (square roots of the covariance eigenvalues)."""
    ys, xs = np.nonzero(mask)
    assert len(xs) > 20, "object not visible"
    ev = np.sqrt(np.maximum(np.linalg.eigvalsh(np.cov(np.vstack([xs, ys])))[::-1], 0))
    return np.array([len(xs), ev[0], ev[1]])


def masks(rec, phase: str, view: str) -> tuple[np.ndarray, np.ndarray]:
    a, b, bg = rec.images["before"][view], rec.images[phase][view], rec.background[view]
    hide = grow(gripper_pixels(a) | gripper_pixels(b), 4)  # what the robot covers in either image
    return object_pixels(a, bg) & ~hide, object_pixels(b, bg) & ~hide


def shape_change(rec, phase: str, view: str) -> float:
    """How much the object's silhouette differs from before: relative change of area and extents."""
    da, db = (descriptor(m) for m in masks(rec, phase, view))
    return float(np.max(np.abs(db - da) / np.array([da[0], da[1], da[1]])))


def bend_growth(rec, phase: str) -> float:
    """Growth of minor over major extent in the top view: it stays put for a straight rod, even where the
    grippers hide its ends, and rises as the rod bends."""
    before, now = (descriptor(m) for m in masks(rec, phase, "top"))
    return float(now[2] / now[1] - before[2] / before[1])


def change_in_action_view(rec, dim: Dimension, phase: str) -> float:
    # a rod bends in the table plane (top view), a solid is squashed (side view), a sheet shows in both
    if dim is Dimension.D1:
        return shape_change(rec, phase, "top")
    if dim is Dimension.D3:
        return shape_change(rec, phase, "side")
    return max(shape_change(rec, phase, "top"), shape_change(rec, phase, "side"))


def measured(rec, dim: Dimension, name: str, seed: int) -> tuple[dict, float, float, str]:
    """The probe's sensing summary, its shape change while held and after recovery, and a line naming them all."""
    s = summarize(rec)
    during = change_in_action_view(rec, dim, "during")
    after = change_in_action_view(rec, dim, "after")
    return s, during, after, f"{name} seed {seed}: sensing {s}, change during {during:.2f}, after {after:.2f}"


def assert_gives_way(truth: Property, s: dict, during: float, after: float, where: str) -> None:
    """The signature of a deformable object: the arm gets most of the way, the shape clearly changes while held,
    and the change stays (plastic) or goes (elastic) after recovery."""
    assert s["travel_ratio"] > 0.6, where
    assert during > 0.13, where
    if truth is Property.PLASTIC:
        assert after > 0.15, where
    else:
        assert after < 0.08, where


@lru_cache(maxsize=None)
def probed(name: str, seed: int):
    spec = resolve_spec(name)
    return probe_spec(spec, ProbeAction.for_dimension(spec.dimension), seed=seed)


# --------------------------------------------------------------------------- signatures


@pytest.mark.parametrize("name", OBJECTS)
def test_object_shows_its_class_signature_on_every_seed(name):
    truth = dataset.ground_truth()[name]
    dim = resolve_spec(name).dimension
    cfg = world_config()
    # a push stops at its own force limit; a bend pushes the arm to the servo's limit
    limit = (cfg["actions"]["push"]["force_limit"] if dim is Dimension.D3 else cfg["end_effector"]["moving"]["max_force"])
    for seed in SEEDS:
        rec = probed(name, seed)
        assert rec.action is ProbeAction.for_dimension(dim)
        s, during, after, where = measured(rec, dim, name, seed)
        if truth is Property.RIGID:
            # the arm is stopped: it pushes up to its limit and gets almost nowhere; nothing changes shape
            assert s["travel_ratio"] < 0.3 and s["peak_force_n"] >= 0.95 * limit, where
            assert after < 0.12, where
            if dim is Dimension.D1:
                assert bend_growth(rec, "during") < 0.04, where
            else:
                assert during < 0.05, where
        else:
            assert_gives_way(truth, s, during, after, where)
            if dim is Dimension.D1:
                assert bend_growth(rec, "during") > 0.15, where


def test_lookalikes_differ_only_when_acted_on():
    for twin, look in (("paper_05", "lookalike_A"), ("paper_05", "lookalike_B"), ("paper_07", "lookalike_C")):
        a, b = probed(twin, 0), probed(look, 0)
        for view in ("top", "side"):
            diff = np.abs(a.images["before"][view].astype(int) - b.images["before"][view].astype(int)).sum(axis=2)
            seen = object_pixels(a.images["before"][view], a.background[view]).sum()
            # the same picture before anything happens, up to a few edge pixels where the soft twin sits
            # a fraction of a millimetre lower under its own weight
            assert (diff > 30).sum() < 0.02 * seen, (twin, look, view)
        sa, sb = summarize(a), summarize(b)
        dim = resolve_spec(twin).dimension
        assert (abs(sa["travel_ratio"] - sb["travel_ratio"]) > 0.3
                or abs(change_in_action_view(a, dim, "after") - change_in_action_view(b, dim, "after")) > 0.1)


# --------------------------------------------------------------------------- sensing and records


def test_sensing_follows_the_probe_phases():
    rec = probed("paper_10", 0)
    s = rec.sensing
    order = [p for i, p in enumerate(s.phase) if i == 0 or s.phase[i - 1] != p]
    assert order == ["settle", "approach", "deform", "hold", "recover", "release", "settle_after"]
    closed = s.extra["grippers_closed"]
    ph = np.array(s.phase)
    assert closed[ph == "approach"].max() == 0 and closed[ph == "hold"].min() == 2 and closed[ph == "settle_after"].max() == 0
    assert np.all(np.diff(s.time) > 0) and np.all(np.isfinite(s.force)) and s.ee_position.shape == (len(s.time), 3)
    for phase in ("before", "during", "after"):
        for view in ("top", "side"):
            img = rec.images[phase][view]
            assert img.shape == (480, 640, 3) and img.dtype == np.uint8
    assert rec.sim_time_s > 3.0 and rec.wall_time_s > 0
    # the end effectors are in the picture while acting, and not in the empty-station background
    assert gripper_pixels(rec.images["during"]["side"]).sum() > 200
    assert gripper_pixels(rec.background["side"]).sum() == 0


def test_same_seed_same_probe():
    again = probe_spec(resolve_spec("paper_06"), ProbeAction.FOLD, seed=1)
    first = probed("paper_06", 1)
    for phase in ("before", "during", "after"):
        for view in ("top", "side"):
            assert np.array_equal(first.images[phase][view], again.images[phase][view])
    assert np.array_equal(first.sensing.force, again.sensing.force)


def test_push_feels_the_top_where_the_object_is():
    rec = probed("paper_14", 0)
    s = summarize(rec)
    height = resolve_spec("paper_14").geometry.height
    assert abs(s["contact_height_m"] - height) < 0.004 and s["indentation_m"] < 0.002


def test_probe_through_the_lab_interface_acts_on_what_is_at_the_target():
    with labs.create("mujoco") as lab:
        lab.setup(LabScene(["paper_09", "paper_13"]), seed=3)
        o = lab.layout()[1]
        fx, fy = o.footprint()
        rec = lab.probe(ProbeTarget(o.position, (fx, fy), o.extents[2], Dimension.D3, "brown_3D_cylinder"), ProbeAction.PUSH)
        assert rec.target.label == "brown_3D_cylinder" and rec.action is ProbeAction.PUSH
        assert summarize(rec)["travel_ratio"] > 0.6
        with pytest.raises(ProbeplanError, match="no object at"):
            lab.probe(ProbeTarget((0.9, 0.9), (0.05, 0.05), 0.05, Dimension.D3), ProbeAction.PUSH)
    fields = set(vars(rec))
    # strength is how firm the robot was told to probe and flap how much of a sheet it folded: its own commands,
    # not something about the object; the robot masks are where its own model is in each capture, drawn from its
    # own pose
    assert fields == {"action", "target", "images", "background", "cameras", "sensing", "sim_time_s",
                      "wall_time_s", "table_height", "frames", "strength", "flap", "robot_masks"}
    assert {ph: set(v) for ph, v in rec.robot_masks.items()} == {ph: set(rec.images[ph]) for ph in rec.images}
    assert rec.frames == []                  # camera frames, and only when a recording is asked for
    assert rec.strength == 1.0 and rec.flap is None
    assert set(rec.sensing.extra) <= {"cmd_x", "cmd_y", "cmd_z", "torque", "other_force", "other_x", "other_y",
                                      "other_z", "grippers_closed",
                                      "commanded_travel"}  # the robot's own signals, no material numbers


def test_grasp_on_empty_air_does_not_move_the_object():
    from probeplan.lab.probing import run_probe

    spec = resolve_spec("paper_10")
    assert summarize(probed("paper_10", 0))["grippers_closed"] == 2
    # perception claims the rod is twice as long as it is: the grippers close beyond its ends
    far = ProbeTarget((0.0, 0.0), (0.6, 0.01), 0.007, Dimension.D1, "too_long")
    rec = run_probe(spec, far, ProbeAction.BEND, world_config(), seed=0, label="too_long")
    assert summarize(rec)["grippers_closed"] == 0
    assert shape_change(rec, "after", "top") < 0.05


def test_release_starts_where_recover_ended():
    limit = world_config()["end_effector"]["moving"]["max_force"]
    for name in ("paper_03", "paper_04", "paper_10", "paper_07"):
        rec = probed(name, 0)
        s = rec.sensing
        ph = np.array(s.phase)
        cmd = np.column_stack([s.extra["cmd_x"], s.extra["cmd_y"], s.extra["cmd_z"]])
        last = np.nonzero(ph == "recover")[0][-1]
        release = ph == "release"
        # the first release command is (to within one 10 ms sample of a smooth motion) the last recover command
        first = np.nonzero(release)[0][0]
        assert np.linalg.norm(cmd[first] - cmd[last]) < 0.002, name
        # letting go first lifts the arm off (then it heads for its parking pose): while it lifts, it is
        # never below where recover left it, commanded or actual
        idx = np.nonzero(release)[0]
        lift = idx[: int(0.4 * len(idx))]
        assert cmd[lift, 2].min() >= cmd[last, 2] - 1e-6, name
        assert s.ee_position[lift, 2].min() >= s.ee_position[last, 2] - 0.001, name
        if rec.action is ProbeAction.PUSH:
            # the pad does not come back down onto the object: no force spike while letting go
            assert s.force[release].max() < 0.5 * limit, (name, s.force[release].max())


def _press(rec):
    """The commanded pad height where the press ended, the deepest it was planned to go, and the peak force."""
    s = rec.sensing
    ph = np.array(s.phase)
    deform = ph == "deform"
    cmd_z = s.extra["cmd_z"]
    top = rec.table_height + rec.target.height
    cfg = world_config()["actions"]["push"]
    planned = top - cfg["depth_fraction"] * rec.target.height
    return float(cmd_z[ph == "hold"].mean()), planned, float(s.force[deform].max())


def test_a_push_stops_at_its_force_limit_on_a_stiff_object_only():
    from probeplan.reasoner.probing.calibration import probe_paper_object

    limit = world_config()["actions"]["push"]["force_limit"]
    # hard cylinders on the seeds where the unlimited press used to blow the contact up
    for spec, name, seed in (("paper_14", "green_3D_cylinder", 2), ("paper_14", "green_3D_cylinder", 7),
                             ("paper_04", "blue_3D_cylinder", 2)):
        rec = probe_paper_object(spec, name, seed)           # raises if the simulation became unstable
        held, planned, peak = _press(rec)
        s = summarize(rec)
        # the pad stopped on the top, far above the planned depth, with the force at the limit
        assert held > planned + 0.02 and limit <= peak < limit + 1.0, (spec, seed, held, planned, peak)
        assert s["travel_ratio"] < 0.3, (spec, seed, s)
        assert shape_change(rec, "during", "side") < 0.05 and shape_change(rec, "after", "side") < 0.12
    # soft and plastic objects press below the limit, so they are pushed all the way
    for name in ("paper_03", "paper_13", "paper_01", "lookalike_B"):
        rec = probed(name, 0)
        held, planned, peak = _press(rec)
        assert peak < limit - 1.0 and held == pytest.approx(planned, abs=1e-4), (name, held, planned, peak)


# --------------------------------------------------------------------------- stability


def station(spec, action=ProbeAction.PUSH, seed: int = 0, label: str = "my_object") -> Station:
    """A probing station for ``spec`` alone, with the target measured from the spec."""
    ex, ey, ez = spec.geometry.extents()
    return Station(spec, ProbeTarget((0, 0), (ex, ey), ez, spec.dimension, label), action, world_config(), seed, label)


def test_instability_is_reported_with_the_object_name():
    spec = resolve_spec("paper_03")
    st = station(spec)
    st.data.qpos[2] = np.nan
    with pytest.raises(ProbeplanError, match="my_object became unstable.*NaN"):
        st._check(0.1)
    st = station(spec)
    st.data.qvel[:3] = [50.0, 0, 0]
    import mujoco

    mujoco.mj_forward(st.model, st.data)
    with pytest.raises(ProbeplanError, match="my_object became unstable.*m/s"):
        st._check(0.1)


def test_a_spec_that_breaks_the_contact_model_fails_loudly(monkeypatch):
    from probeplan.lab import ranges

    spec = parse_spec({"geometry": {"shape": "cylinder", "radius": 0.03, "height": 0.05},
                       "appearance": {"rgba": [1, 1, 1, 1]},
                       "material": {"young_modulus": 1e12, "mass": 1e-7}}, "featherweight.yaml", "featherweight")
    with pytest.raises(ranges.UnsupportedSpec, match="outside the lab's supported range"):
        probe_spec(spec, ProbeAction.PUSH)        # refused before simulating ...
    monkeypatch.setattr(ranges, "check_supported", lambda spec: None)
    with pytest.raises(ProbeplanError, match="featherweight became unstable during push.*penetrated"):   # ... or caught
        probe_spec(spec, ProbeAction.PUSH)


# --------------------------------------------------------------------------- command line


def _run(*args):
    exe = Path(sys.executable).parent / "probeplan"
    return subprocess.run([str(exe), *args], capture_output=True, text=True, env=dict(os.environ, MUJOCO_GL="egl"))


def test_probe_cli_writes_images_sensing_and_json(tmp_path):
    r = _run("probe", "--object", "gray_1D_line", "--seed", "1", "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["object"] == "gray_1D_line" and out["spec"] == "paper_11" and out["action"] == "bend"
    for phase in ("before", "during", "after"):
        for view in ("top", "side"):
            assert Path(out["images"][phase][view]).is_file()
    rows = Path(out["sensing"]["series"]).read_text().splitlines()
    assert rows[0].startswith("time,ee_x,ee_y,ee_z,force,phase") and len(rows) > 300
    assert {"peak_force_n", "achieved_travel_m", "commanded_travel_m", "travel_ratio"} <= set(out["sensing"])
    assert out["sim_time_s"] > 0 and out["wall_time_s"] > 0 and out["real_time_factor"] > 0
    assert out["simulated_as"] == "chain"                     # the paper's rods are chains
    assert json.loads((tmp_path / "probe.json").read_text())["action"] == "bend"


def test_probe_cli_bad_input_is_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"geometry": {"shape": "rod", "length": 0.2, "diameter": 0.01},
                                   "appearance": {"rgba": [0, 0, 0, 1]}}))
    cases = [
        (("--object", "white_3D_cylinder"), "ambiguous"),
        (("--object", "paper_05", "--action", "twist"), "unknown action"),
        (("--spec", str(bad)), "missing field 'material'"),
        (("--spec", str(tmp_path / "nope.yaml")), "not found"),
        ((), "exactly one of"),
    ]
    for args, msg in cases:
        r = _run("probe", *args, "--out", str(tmp_path / "o"))
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        assert r.returncode != 0 and len(lines) == 1 and msg in lines[0], (args, r.stderr)

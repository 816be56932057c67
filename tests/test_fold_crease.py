"""The fold's crease press: the holding gripper presses the fold before it is undone.

A sheet laid over without pressing turns round a loop that its stiffness and
weight set; printer paper's is so wide that it springs back open, though real
paper keeps a fold that is creased. These tests read the simulator's own state
(``probeplan.lab.fidelity``) and the robot's sensing in the record.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from probeplan.lab.fidelity import judge, probe_with_state
from probeplan.lab.motion import Hand, Pose, Stop, crease_segments
from probeplan.lab.spec import library_dir, load_spec_file, parse_spec
from probeplan.lab.world import world_config

EVERYDAY = library_dir() / "everyday"


def unpressed_world() -> dict:
    cfg = copy.deepcopy(world_config())
    del cfg["actions"]["fold"]["crease"]
    return cfg


def crease_samples(record) -> np.ndarray:
    phase = np.asarray(record.sensing.phase)
    return np.asarray(record.sensing.extra["grippers_closed"])[phase == "crease"]


def test_printer_paper_keeps_a_pressed_fold_and_not_an_unpressed_one():
    spec = load_spec_file(EVERYDAY / "printer_paper.yaml")
    _, unpressed = probe_with_state(spec, seed=3, world=unpressed_world())
    record, pressed = probe_with_state(spec, seed=3)
    assert unpressed.during > 150 and pressed.during > 150          # both folded over
    assert judge("foldable", unpressed) == ""                       # the loop springs open again
    assert judge("plastic", pressed) == "", pressed                 # the creased fold stays
    # the holding gripper let go of its edge to press, and held it again before the unfold
    closed = crease_samples(record)
    assert closed.size and closed.min() == 1 and closed[-1] == 2


def test_a_sheet_too_stiff_to_fold_is_not_pressed():
    spec = parse_spec({"name": "stiff_board",
                       "geometry": {"shape": "sheet", "length": 0.2, "width": 0.15, "thickness": 0.004},
                       "appearance": {"rgba": [0.8, 0.6, 0.3, 1.0]},
                       "material": {"young_modulus": 1.0e10, "yield_strain": 0.005, "damping": 0.02,
                                    "poisson": 0.3, "mass": 0.06, "friction": 0.6}}, "stiff_board", "stiff_board")
    record, fid = probe_with_state(spec, seed=1)
    assert judge("rigid", fid) == ""
    closed = crease_samples(record)
    assert closed.size and closed.min() == 2                        # both grippers held on all along


def test_a_cloth_unfolds_flat_after_its_crease_was_pressed():
    spec = load_spec_file(library_dir() / "paper_07.yaml")          # cotton cloth, simulated as a chain
    record, fid = probe_with_state(spec, seed=4)
    assert crease_samples(record).min() == 1                        # it was pressed
    assert judge("foldable", fid) == "", fid


class FakeHand:
    def __init__(self, reached: bool, pad_clear: bool = True):
        self.calls: list[tuple] = []
        self._reached, self._clear = reached, pad_clear

    def _pad(self, ee: str, on: bool) -> bool:
        self.calls.append(("pad", ee, on))
        return self._clear or not on

    def hand(self) -> Hand:
        return Hand(let_go=lambda ee: self.calls.append(("let_go", ee)),
                    take_hold=lambda ee: self.calls.append(("take_hold", ee)),
                    pad_touches=self._pad, reached=lambda ee, pose: self._reached)


CREASE = {"lift": 0.05, "offset": 0.02, "force": 6.0, "speed": 0.05, "move": 0.15, "press": 0.2}
GRASP = np.array([-0.08, 0.0, 0.751])
FOLDED = {"ee_a": Pose(GRASP.copy()), "ee_b": Pose(np.array([-0.08, 0.0, 0.756]), pitch=3.0)}


def play(segments):
    """Run the segments' starts and poses as the station does; the pad 'feels' the sheet 5 mm above its grasp."""
    poses = []
    for seg in segments:
        if seg.on_start:
            seg.on_start()
        for s in np.linspace(0.0, 1.0, 21)[1:]:
            p = seg.poses(s)
            if seg.stop is not None and seg.stop.at is None and p[seg.stop.ee].pos[2] < GRASP[2] + 0.005:
                seg.stop.at = p[seg.stop.ee]
            poses.append(p)
    return poses


def test_the_press_lets_go_presses_where_it_felt_the_sheet_and_takes_hold_again():
    fake = FakeHand(reached=True)
    segments = crease_segments(CREASE, GRASP, fold_x=0.0, half=0.08, pad_radius=0.018, folded=FOLDED, hand=fake.hand())
    poses = play(segments)
    pressing = poses[20:60]                                         # coming down, and holding
    assert [c[0] for c in fake.calls] == ["let_go", "pad", "pad", "take_hold"]
    assert fake.calls[1] == ("pad", "ee_a", True) and fake.calls[2] == ("pad", "ee_a", False)
    stops = [seg.stop for seg in segments if seg.stop is not None]
    assert len(stops) == 1 and isinstance(stops[0], Stop) and stops[0].at is not None
    lowest = min(p["ee_a"].pos[2] for p in pressing)
    assert lowest == pytest.approx(stops[0].at.pos[2])              # no deeper than where it felt the sheet
    zs = [p["ee_a"].pos[2] for p in pressing]
    first = zs.index(lowest)
    assert zs[first:] == pytest.approx([lowest] * (len(zs) - first))  # and it stays there until it rises
    pressed_x = [p["ee_a"].pos[0] for p in pressing]
    assert all(-0.03 < x < 0.0 for x in pressed_x)                  # just short of the fold line
    assert np.allclose(poses[-1]["ee_a"].pos, GRASP)                # back on its edge
    assert all(np.allclose(p["ee_b"].pos, FOLDED["ee_b"].pos) for p in poses)  # the folded edge stays put


def test_no_press_when_the_fold_did_not_reach_its_end():
    fake = FakeHand(reached=False)
    poses = play(crease_segments(CREASE, GRASP, fold_x=0.0, half=0.08, pad_radius=0.018, folded=FOLDED, hand=fake.hand()))
    assert fake.calls == []
    assert all(np.allclose(p["ee_a"].pos, GRASP) for p in poses)


def test_a_sheet_too_short_for_the_pad_is_not_pressed():
    # grasped 3 cm from the fold line: the 1.8 cm pad centred 2 cm short of it would reach past the edge's grasp
    # onto the loop; grasped 4 cm from it, the pad fits
    for half, pressed in ((0.03, False), (0.04, True)):
        fake = FakeHand(reached=True)
        grasp = np.array([-half, 0.0, 0.751])
        folded = {"ee_a": Pose(grasp.copy()), "ee_b": FOLDED["ee_b"]}
        poses = play(crease_segments(CREASE, grasp, fold_x=0.0, half=half, pad_radius=0.018, folded=folded,
                                     hand=fake.hand()))
        if pressed:
            assert fake.calls[0] == ("let_go", "ee_a")
            assert {round(p["ee_a"].pos[0], 6) for p in poses[20:60]} == {-0.02}   # coming down and pressing
        else:
            assert fake.calls == [] and all(np.allclose(p["ee_a"].pos, grasp) for p in poses)


def test_a_pad_that_cannot_touch_where_it_came_in_does_not_come_down():
    # the station refuses to make the pad solid inside the object (a tall loop): the arm waits above and
    # takes its edge again
    fake = FakeHand(reached=True, pad_clear=False)
    segments = crease_segments(CREASE, GRASP, fold_x=0.0, half=0.08, pad_radius=0.018, folded=FOLDED, hand=fake.hand())
    poses = play(segments)
    assert [c[0] for c in fake.calls] == ["let_go", "pad", "take_hold"]
    above = poses[19]["ee_a"].pos
    assert above[2] == pytest.approx(GRASP[2] + CREASE["lift"])
    assert all(np.allclose(p["ee_a"].pos, above) for p in poses[20:80])   # no descent, no press
    assert np.allclose(poses[-1]["ee_a"].pos, GRASP)


def test_the_station_keeps_the_pad_from_turning_solid_inside_the_sheet():
    from probeplan.lab.base import ProbeTarget
    from probeplan.lab.probing import Station
    from probeplan.model import ProbeAction

    spec = load_spec_file(EVERYDAY / "printer_paper.yaml")
    ex, ey, ez = spec.geometry.extents()
    station = Station(spec, ProbeTarget((0.0, 0.0), (ex, ey), ez, spec.dimension, spec.name), ProbeAction.FOLD,
                      world_config(), 0, spec.name)
    import mujoco

    m, d = station.model, station.data
    pad = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ee_a_pad")
    arm = m.geom_bodyid[pad]
    strip_x = float(d.xpos[station._obj_bodies[3]][0])

    def move_to(z: float) -> None:
        station._command({"ee_a": Pose(np.array([strip_x, 0.0, z]))})
        for _ in range(400):
            mujoco.mj_step(m, d)

    move_to(station.table_h - 0.0005)           # down through the sheet lying on the table, the pad not solid
    assert d.xpos[arm][2] < station.table_h + 0.004
    assert station._pad_touches("ee_a", True) is False and m.geom_contype[pad] == 0
    move_to(station.table_h + 0.05)             # clear of it
    assert station._pad_touches("ee_a", True) is True and m.geom_contype[pad] != 0


NAPKIN = {"name": "napkin_40", "geometry": {"shape": "sheet", "length": 0.40, "width": 0.40, "thickness": 0.0004},
          "appearance": {"rgba": [0.95, 0.95, 0.95, 1.0]},
          "material": {"young_modulus": 5.0e6, "damping": 0.05, "yield_strain": 0, "poisson": 0.3, "mass": 0.02,
                       "friction": 0.9}}


def test_a_large_napkin_whose_edge_whips_when_let_go_is_probed_and_unfolds(tmp_path):
    # a 40 cm cotton napkin (a chain: 14 sag lengths); on this scene seed its free edge hits the table at
    # 6.4 m/s after the release, which the lab's old 6 m/s limit took for a blow-up
    import yaml

    from probeplan.bench import stages
    from probeplan.reasoner.probing.measured import MeasuredProber

    path = tmp_path / "napkin_40.yaml"
    path.write_text(yaml.safe_dump(NAPKIN))
    with stages.open_lab() as lab:
        probe = stages.probe_object(str(path), 1586748554, name=None, lab=lab)
    speed = world_config()["simulation"]["max_speed"]
    assert 6.4 < speed
    assert MeasuredProber().decide(probe.record, probe.name).property.value == "is_foldable"

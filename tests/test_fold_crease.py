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
    def __init__(self, reached: bool):
        self.calls: list[tuple] = []
        self._reached = reached

    def hand(self) -> Hand:
        return Hand(let_go=lambda ee: self.calls.append(("let_go", ee)),
                    take_hold=lambda ee: self.calls.append(("take_hold", ee)),
                    pad_touches=lambda ee, on: self.calls.append(("pad", ee, on)),
                    reached=lambda ee, pose: self._reached)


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
    segments = crease_segments(CREASE, GRASP, fold_x=0.0, half=0.08, folded=FOLDED, hand=fake.hand())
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
    poses = play(crease_segments(CREASE, GRASP, fold_x=0.0, half=0.08, folded=FOLDED, hand=fake.hand()))
    assert fake.calls == []
    assert all(np.allclose(p["ee_a"].pos, GRASP) for p in poses)


def test_a_short_sheet_is_pressed_no_further_than_half_way_to_its_edge():
    fake = FakeHand(reached=True)
    grasp = np.array([-0.02, 0.0, 0.751])
    folded = {"ee_a": Pose(grasp.copy()), "ee_b": FOLDED["ee_b"]}
    poses = play(crease_segments(CREASE, grasp, fold_x=0.0, half=0.02, folded=folded, hand=fake.hand()))
    assert {round(p["ee_a"].pos[0], 6) for p in poses[20:60]} == {-0.01}   # coming down and pressing

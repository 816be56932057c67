"""The robot acts on the oriented footprint perception measured, so objects lying at an angle are grasped."""

from __future__ import annotations

import math
import os
from dataclasses import replace

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.lab import LabScene, ProbeTarget, labs
from probeplan.lab.probing import Station, summarize
from probeplan.lab.spec import resolve_spec
from probeplan.lab.world import world_config
from probeplan.model import Dimension, ProbeAction
from probeplan.reasoner.perception import perceive


def _rotated_target(spec_name: str, yaw: float, oriented: bool) -> ProbeTarget:
    """What perception reports for the object lying at ``yaw``: world-axis extent, and optionally the oriented sides."""
    spec = resolve_spec(spec_name)
    ex, ey, ez = spec.geometry.extents()
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    extent = (ex * c + ey * s, ex * s + ey * c)
    target = ProbeTarget((0.0, 0.0), extent, ez, spec.dimension, spec_name)
    return replace(target, length=ex, width=ey, yaw=yaw) if oriented else target


def test_oriented_sides_fall_back_to_the_world_extent():
    t = ProbeTarget((0.0, 0.0), (0.12, 0.3), 0.01, Dimension.D2)
    assert (t.long_side, t.short_side) == (0.3, 0.12)
    t = replace(t, length=0.25, width=0.18, yaw=0.7)
    assert (t.long_side, t.short_side) == (0.25, 0.18)


@pytest.mark.parametrize("spec_name, action", [("paper_07", ProbeAction.FOLD), ("paper_10", ProbeAction.BEND)])
def test_the_station_grasps_along_the_oriented_length(spec_name, action):
    length = resolve_spec(spec_name).geometry.extents()[0]
    inset = world_config()["actions"]["grasp_inset"] * length
    st = Station(resolve_spec(spec_name), _rotated_target(spec_name, math.radians(45), True), action,
                 world_config(), 0, spec_name)
    try:
        xs = sorted(float(p[0]) for p in st.grasp_points.values())
        assert xs == pytest.approx([-length / 2 + inset, length / 2 - inset], abs=1e-9)
        assert set(st.grasp_bodies) == {"ee_a", "ee_b"}          # both fingers close on the object
    finally:
        st.renderer.close()


@pytest.mark.parametrize("spec_name, seed", [("paper_07", 20), ("paper_11", 14)])
def test_objects_lying_at_an_angle_are_held_by_both_grippers(spec_name, seed):
    """A sheet and a rod laid at 44° and 46° to the table's axes, found by perception and probed through the lab."""
    with labs.create("mujoco") as lab:
        lab.setup(LabScene([spec_name]), seed=seed)
        laid = lab.layout()[0]
        assert 30 <= math.degrees(laid.yaw) % 90 <= 60
        obj = max(perceive(lab.capture(), lab.capture_background()).objects, key=lambda o: o.extent[0] * o.extent[1])
        target = obj.probe_target()
        # the oriented footprint is the object's own, the world-axis extent is not
        assert target.long_side == pytest.approx(laid.extents[0], abs=0.01)
        assert target.short_side == pytest.approx(laid.extents[1], abs=0.01)
        assert abs(math.sin(target.yaw - laid.yaw)) < math.sin(math.radians(3))
        assert max(target.extent) < laid.extents[0] - 0.04 or max(target.extent) > laid.extents[0] + 0.04
        rec = lab.probe(target, ProbeAction.for_dimension(obj.dimension))
        s = summarize(rec)
        assert s["grippers_closed"] == 2 and s["travel_ratio"] > 0.6, s
        closed = rec.sensing.extra["grippers_closed"][np.array(rec.sensing.phase) == "hold"]
        assert closed.min() == 2


def test_the_robot_looks_where_it_put_the_object_before_grasping():
    """At the station the object lies up to a centimetre off; located in the station's top view, a thin rod
    is still caught by both grippers (this seed put the cable 9 mm off and turned 3°)."""
    located = []
    original = Station._aim_at

    def spy(self, centre):
        located.append((np.array(centre), np.array(self.place_offset)))
        original(self, centre)

    Station._aim_at = spy
    try:
        with labs.create("mujoco") as lab:
            lab.setup(LabScene(["paper_10"]), seed=2113914071)
            obj = max(perceive(lab.capture(), lab.capture_background()).objects, key=lambda o: o.extent[0] * o.extent[1])
            rec = lab.probe(obj.probe_target(), ProbeAction.BEND)
    finally:
        Station._aim_at = original
    (centre, truth), = located
    assert np.linalg.norm(truth) > 0.01                      # it really was put down off centre
    assert np.linalg.norm(centre - truth) < 0.002
    assert summarize(rec)["grippers_closed"] == 2

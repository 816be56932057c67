"""A springy rod is simulated with a step short enough for its snap back (ranges.timestep_for)."""

from __future__ import annotations

import pytest

from probeplan.lab.base import ProbeTarget
from probeplan.lab.probing import Station
from probeplan.lab.ranges import MAX_STEP_DIVISION, UnsupportedSpec, check_supported, snap_speed, timestep_for
from probeplan.lab.spec import parse_spec, resolve_spec
from probeplan.lab.world import world_config
from probeplan.model import ProbeAction, Property
from probeplan.reasoner.probing.measured import decide

# a 16 mm piece of PVC hose, 15 cm long, of 12 MPa: let go from the bend it snaps back at about 4.8 m/s,
# more than its 8 mm radius per 2 ms step
HOSE = {"geometry": {"shape": "rod", "length": 0.15, "diameter": 0.016}, "appearance": {"rgba": [0.8, 0.8, 0.2, 1]},
        "material": {"young_modulus": 1.2e7, "damping": 0.03, "mass": 0.025, "friction": 0.8}}


def test_a_fast_snapping_rod_gets_a_shorter_step_and_is_probed_right():
    spec = parse_spec(HOSE, "hose.yaml", "hose")
    check_supported(spec)
    cfg = world_config()
    v, dt = snap_speed(spec, cfg), timestep_for(spec, cfg)
    assert v > spec.geometry.diameter / 2 / cfg["simulation"]["timestep"]
    assert dt == pytest.approx(spec.geometry.diameter / 2 / v) and dt < cfg["simulation"]["timestep"]
    ex, ey, ez = spec.geometry.extents()
    station = Station(spec, ProbeTarget((0.0, 0.0), (ex, ey), ez, spec.dimension, "yellow_1D_line"),
                      ProbeAction.BEND, cfg, 0, "yellow_1D_line")
    assert station.model.opt.timestep == pytest.approx(dt)
    record = station.run()
    assert decide(record, "yellow_1D_line").property is Property.BENDABLE


def test_ordinary_objects_keep_the_world_step_and_the_fastest_rods_are_still_refused():
    cfg = world_config()
    for name in ("paper_10", "paper_11", "paper_06", "paper_01"):
        assert timestep_for(resolve_spec(name), cfg) == cfg["simulation"]["timestep"]
    nylon = parse_spec({**HOSE, "geometry": {"shape": "rod", "length": 0.2, "diameter": 0.0025},
                        "material": {"young_modulus": 3e9, "mass": 1.1e-3}}, "nylon.yaml", "nylon")
    assert timestep_for(nylon, cfg) == pytest.approx(cfg["simulation"]["timestep"] / MAX_STEP_DIVISION)
    with pytest.raises(UnsupportedSpec, match="snap back"):
        check_supported(nylon)

"""Physical fidelity of the lab, judged from the simulator's own state (not through the prober).

Each class of object must behave qualitatively like the real thing: a plastic sheet
keeps its fold, a plastic rod its bend, an elastic rod springs back, cloth and
rubber sheets unfold again, a foam recovers its height, clay keeps its dent, a
rigid body does not deform (``probeplan.lab.fidelity``: the fraction of the
deformation that is kept after recover and release).
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from probeplan.lab import geometry
from probeplan.lab.fidelity import probe_with_state
from probeplan.lab.ranges import UnsupportedSpec
from probeplan.lab.spec import library_dir, load_spec_file
from probeplan.model import ProbeAction

EVERYDAY = library_dir() / "everyday"


def everyday(name: str):
    return load_spec_file(EVERYDAY / f"{name}.yaml")


def test_a_thick_rod_probes_and_springs_back():
    # a 2 cm garden hose, 18 cm long: its capsules reach past their neighbours at rest
    spec = everyday("hose_piece")
    assert spec.geometry.diameter > spec.geometry.length / 12
    record, fid = probe_with_state(spec, seed=1)
    assert fid.during > 60            # visibly bent by the arm
    assert fid.kept < 0.1             # and straight again after release
    assert record.sensing.extra["grippers_closed"].max() == 2


def test_a_model_whose_parts_overlap_at_rest_is_refused_as_a_build_problem(monkeypatch):
    import probeplan.lab.probing as probing

    real = geometry._rod

    def without_exclusions(spec, n):
        # capsules half again as thick as the rod, none excluded: neighbours but one overlap at rest
        model = real(spec, n)
        for body in model.bodies:
            body.geoms = [geometry.GeomPart(g.type, (1.5 * g.size[0],), g.pos, g.fromto, role=g.role)
                          for g in body.geoms]
        model.exclude_within = 1
        return model

    monkeypatch.setattr(geometry, "_rod", without_exclusions)
    monkeypatch.setattr(probing.Station, "run", lambda self: pytest.fail("simulated a model that cannot be built"))
    with pytest.raises(UnsupportedSpec) as e:
        probe_with_state(everyday("hose_piece"))
    msg = str(e.value)
    assert "hose_piece.yaml" in msg and "cannot be built" in msg and "overlap" in msg and "t=0" in msg
    assert "unstable" not in msg


def test_a_rod_six_diameters_long_probes_and_springs_back():
    # 12 cm of 2 cm hose: in segments shorter than the rod is thick its end capsules had no shaft at all
    spec = everyday("short_hose")
    assert spec.geometry.length == pytest.approx(6 * spec.geometry.diameter)
    record, fid = probe_with_state(spec, seed=1)
    assert fid.during > 60 and fid.kept < 0.1


def test_rod_segments_are_never_shorter_than_the_rod_is_thick():
    for length, diameter in ((0.12, 0.02), (0.10, 0.02), (0.40, 0.002), (0.15, 0.025)):
        hose = everyday("short_hose")
        spec = replace(hose, geometry=replace(hose.geometry, length=length, diameter=diameter))
        model = geometry._rod(spec, 12)
        seg = length / len(model.bodies)
        assert 3 <= len(model.bodies) <= 12 and seg >= diameter - 1e-12
        for body in model.bodies:
            lo, hi = body.geoms[0].fromto[0], body.geoms[0].fromto[3]
            assert hi - lo > 1e-6                        # every capsule has a shaft


def test_fidelity_measures_read_a_straight_rigid_rod_as_undeformed():
    record, fid = probe_with_state(everyday("steel_rod"), ProbeAction.BEND)
    assert fid.before < 1.0 and fid.during < 3.0 and fid.after < 1.0


FIDELITY_CASES = [
    # (spec, class): every class, each shape family and both material models
    ("everyday/pine_block", "rigid"), ("everyday/lookalike_hard", "rigid"),
    ("everyday/pu_cord", "bendable"),
    ("everyday/neoprene_sheet", "foldable"), ("everyday/large_napkin", "foldable"), ("flex/flex_cloth", "foldable"),
    ("everyday/lookalike_foam", "compressible"), ("everyday/slow_foam", "compressible"),
    ("everyday/sponge_flex", "compressible"),
    ("everyday/clay_cube", "plastic"), ("everyday/lookalike_dough", "plastic"), ("everyday/lead_wire", "plastic"),
    ("paper_06", "plastic"), ("lookalike_C", "plastic"), ("flex/flex_paper", "plastic"),
]


@pytest.mark.parametrize("name, cls", FIDELITY_CASES)
def test_each_class_behaves_like_the_real_object(name, cls):
    from probeplan.lab.fidelity import judge

    spec = load_spec_file(library_dir() / f"{name}.yaml")
    _, fid = probe_with_state(spec, seed=2)
    assert judge(cls, fid) == "", (name, fid)
    if cls == "plastic" and fid.action == "push":
        assert fid.kept > 0.8            # clay keeps its dent: at most the elastic part comes back
    if cls == "compressible":
        assert abs(fid.after - fid.before) < 0.002   # the foam is back to its height within 2 mm
    if cls == "rigid":
        assert abs(fid.after - fid.before) < 0.001


def test_the_fidelity_judge_tells_a_fold_kept_from_one_undone():
    from probeplan.lab.fidelity import Fidelity, judge

    kept_fold, undone_fold = Fidelity("fold", 0.0, 170.0, 80.0), Fidelity("fold", 0.0, 170.0, 2.0)
    assert judge("plastic", kept_fold) == "" and "kept 0.01" in judge("plastic", undone_fold)
    assert judge("foldable", undone_fold) == "" and judge("foldable", kept_fold) != ""
    assert "rigid object changed" in judge("rigid", Fidelity("push", 0.05, 0.04, 0.05))
    assert "changed only" in judge("compressible", Fidelity("push", 0.05, 0.049, 0.05))


def test_a_block_wider_than_the_pad_is_pressed_where_the_pad_is():
    # A 10 cm clay block (5 kPa yield): the pad's 22 N over the whole 100 cm² section is 2.2 kPa and would not
    # yield it; under a real pad the load stays near the pad, and the block keeps a dent.
    spec = load_spec_file(library_dir() / "variants" / "clay_big.yaml")
    sy = spec.material.young_modulus * spec.material.yield_strain
    whole = spec.geometry.size[0] * spec.geometry.size[1]
    assert 22.0 / whole < sy
    _, fid = probe_with_state(spec, seed=1)
    assert fid.change_during > 0.1 * fid.before      # dented by more than a tenth of its height
    assert fid.kept > 0.8                            # and the dent stays


def test_the_load_under_a_pad_spreads_with_depth_up_to_the_whole_section():
    from probeplan.lab.geometry import loaded_area

    r = 0.018
    assert loaded_area(0.01, None, 0.02) == 0.01                      # no pad: the whole section
    assert loaded_area(0.0004, r, 0.0) == 0.0004                      # narrower than the pad: all of it
    shallow, deep = loaded_area(0.01, r, 0.005), loaded_area(0.01, r, 0.03)
    assert shallow == pytest.approx(3.14159 * 0.023 ** 2, rel=1e-4) and shallow < deep < 0.01
    assert loaded_area(0.01, r, 0.5) == 0.01                          # deep down the cone is wider than the block


def test_solid_springs_are_softer_only_where_the_section_is_wider_than_the_load_cone():
    big = load_spec_file(library_dir() / "variants" / "clay_big.yaml")
    whole = [b.joint.stiffness for b in geometry._solid(big, 4).bodies if b.joint]
    pressed = [b.joint.stiffness for b in geometry._solid(big, 4, press_radius=0.018).bodies if b.joint]
    # 5 cm down the cone is wider than the 10 cm block; 3 and 1 cm down it is not
    assert pressed[0] == whole[0] and all(p < w for p, w in zip(pressed[1:], whole[1:]))
    assert pressed[2] < pressed[1] < pressed[0]      # the top spring, nearest the pad, carries the least area
    dough = everyday("lookalike_dough")              # a 6 cm cylinder: the cone is wider than it deep down
    a = [b.joint.stiffness for b in geometry._solid(dough, 4).bodies if b.joint]
    b = [b.joint.stiffness for b in geometry._solid(dough, 4, press_radius=0.018).bodies if b.joint]
    assert b[0] == a[0] and b[-1] < a[-1]

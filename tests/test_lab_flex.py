"""The flex material model: flex examples show their class's signature through the same probe as chain objects.

The image and sensing measures are the ones tests/test_lab_probe.py applies to
the chain library (object pixels against the empty station, compared by area
and principal extents); ground truth is read only to know which signature to
expect.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")

from test_lab_probe import (_run, assert_gives_way, change_in_action_view, gripper_pixels, measured, object_pixels,
                            shape_change, station)

from probeplan.lab import LabScene, ProbeTarget, labs
from probeplan.lab.flex import FlexModel, disc_mesh, flex_model, grid_points, revolved_surface
from probeplan.lab.probing import run_probe, summarize
from probeplan.lab.simulator import probe_spec
from probeplan.lab.spec import library_dir, library_names, load_spec_file, parse_spec, resolve_spec
from probeplan.lab.world import world_config
from probeplan.model import Dimension, ProbeAction, ProbeplanError, Property

FLEX_DIR = library_dir() / "flex"
SEEDS = (0, 1, 2)
TRUTH = {k: Property.parse(v) for k, v in yaml.safe_load((FLEX_DIR / "truth.yaml").read_text())["labels"].items()}
NAMES = sorted(p.stem for p in FLEX_DIR.glob("*.yaml") if p.stem != "truth")


def spec_of(name: str):
    return load_spec_file(FLEX_DIR / f"{name}.yaml")


@lru_cache(maxsize=None)
def probed(name: str, seed: int):
    spec = spec_of(name)
    return probe_spec(spec, ProbeAction.for_dimension(spec.dimension), seed=seed)


# --------------------------------------------------------------------------- the examples


def test_the_examples_are_flex_objects_of_every_flex_kind_with_their_labels_apart():
    assert set(NAMES) == set(TRUTH)            # every example is labelled, in a file of its own
    specs = [spec_of(n) for n in NAMES]
    assert all(s.material.model == "flex" for s in specs)
    assert {s.geometry.shape for s in specs} >= {"sheet", "disc", "box", "cylinder"}
    assert {TRUTH[n] for n in NAMES} == {Property.FOLDABLE, Property.COMPRESSIBLE, Property.PLASTIC}
    # the bundled chain library is untouched: none of its specs is simulated with the flex model
    from probeplan.lab.ranges import simulated_model

    assert all(simulated_model(resolve_spec(n)) == "chain" for n in library_names())


@pytest.mark.parametrize("name", NAMES)
def test_flex_example_shows_its_class_signature_on_every_seed(name):
    truth = TRUTH[name]
    dim = spec_of(name).dimension
    for seed in SEEDS:
        rec = probed(name, seed)
        assert rec.action is ProbeAction.for_dimension(dim)
        s, during, after, where = measured(rec, dim, name, seed)
        assert_gives_way(truth, s, during, after, where)
        if dim is Dimension.D2:
            assert s["grippers_closed"] == 2, where
            # folded in half, the sheet covers about half of its footprint in the top view
            area = [object_pixels(rec.images[p]["top"], rec.background["top"]).sum() for p in ("before", "during")]
            assert area[1] < 0.7 * area[0], where


def test_yield_from_the_spec_is_what_keeps_the_change():
    foam = spec_of("flex_foam_block")
    data = yaml.safe_load((FLEX_DIR / "flex_foam_block.yaml").read_text())
    data["material"]["yield_strain"] = 0.01
    yielding = probe_spec(parse_spec(data, "yielding_foam.yaml", "yielding_foam"), ProbeAction.PUSH, seed=0)
    elastic = probed("flex_foam_block", 0)
    # the same block, only given a yield strain, stays squashed where the elastic one springs back
    assert summarize(yielding)["travel_ratio"] > 0.6
    assert change_in_action_view(elastic, foam.dimension, "after") < 0.08
    assert change_in_action_view(yielding, foam.dimension, "after") > 0.15


def test_flex_probe_records_what_a_chain_probe_records():
    cloth, foam = probed("flex_cloth", 0), probed("flex_foam_cylinder", 0)
    chain = probe_spec(resolve_spec("paper_03"), ProbeAction.PUSH, seed=0)
    for rec in (cloth, foam):
        assert set(vars(rec)) == set(vars(chain))
        s = rec.sensing
        assert set(s.extra) == set(chain.sensing.extra)
        order = [p for i, p in enumerate(s.phase) if i == 0 or s.phase[i - 1] != p]
        assert order == ["settle", "approach", "deform", "hold", "recover", "release", "settle_after"]
        assert np.all(np.diff(s.time) > 0) and np.all(np.isfinite(s.force)) and s.ee_position.shape == (len(s.time), 3)
        for phase in ("before", "during", "after"):
            for view in ("top", "side"):
                img = rec.images[phase][view]
                assert img.shape == (480, 640, 3) and img.dtype == np.uint8
        assert gripper_pixels(rec.images["during"]["side"]).sum() > 200
        assert gripper_pixels(rec.background["side"]).sum() == 0
        # the empty station shows no object: the flex is drawn in the object group like geoms
        assert object_pixels(rec.images["before"]["top"], rec.background["top"]).sum() > 2000
    ph = np.array(cloth.sensing.phase)
    closed = cloth.sensing.extra["grippers_closed"]
    assert closed[ph == "approach"].max() == 0 and closed[ph == "hold"].min() == 2 and closed[ph == "settle_after"].max() == 0
    # the pad feels the top of the foam where it is, then presses it in
    s = summarize(foam)
    assert abs(s["contact_height_m"] - spec_of("flex_foam_cylinder").geometry.height) < 0.004 and s["indentation_m"] > 0.015


def test_same_seed_same_flex_probe():
    first = probed("flex_felt_disc", 1)
    again = probe_spec(spec_of("flex_felt_disc"), ProbeAction.FOLD, seed=1)
    for phase in ("before", "during", "after"):
        for view in ("top", "side"):
            assert np.array_equal(first.images[phase][view], again.images[phase][view])
    assert np.array_equal(first.sensing.force, again.sensing.force)
    assert np.array_equal(first.sensing.ee_position, again.sensing.ee_position)
    # another seed puts the object down a little differently
    assert not np.array_equal(first.images["before"]["top"], probed("flex_felt_disc", 2).images["before"]["top"])


def test_grasp_on_empty_air_holds_nothing():
    spec = spec_of("flex_cloth")
    # perception claims the cloth is twice as long as it is: the grippers close beyond its edges
    far = ProbeTarget((0.0, 0.0), (0.45, 0.2), 0.0015, Dimension.D2, "too_long")
    rec = run_probe(spec, far, ProbeAction.FOLD, world_config(), seed=0, label="too_long")
    assert summarize(rec)["grippers_closed"] == 0
    assert shape_change(rec, "after", "top") < 0.05 and shape_change(rec, "during", "top") < 0.05


# --------------------------------------------------------------------------- how flexes are built


def test_the_compiled_flex_has_the_vertices_the_model_describes():
    import mujoco

    for name, action in (("flex_paper", ProbeAction.FOLD), ("flex_felt_disc", ProbeAction.FOLD),
                         ("flex_clay_block", ProbeAction.PUSH)):
        st = station(spec_of(name), action, seed=3, label="my_flex")
        fm, m, d = st.objm, st.model, st.data
        assert isinstance(fm, FlexModel) and m.nflex == 1
        # every body the grasp constraints name exists, one per vertex (shells) or lattice node (solids)
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in st.body_names]
        assert min(ids) > 0 and len(set(ids)) == len(ids)
        if fm.kind == "mesh":
            continue
        # rest vertices, in flexcomp's order, placed at the station's offset and yaw
        c, s = np.cos(st.place_yaw), np.sin(st.place_yaw)
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        want = fm.points @ R.T + [st.place_offset[0], st.place_offset[1], st.table_h]
        assert np.allclose(d.flexvert_xpos, want, atol=1e-6), name


def test_meshes_are_well_formed():
    pts, tris = disc_mesh(0.08, 2)
    assert len(pts) == 1 + 8 + 16 and np.allclose(np.linalg.norm(pts[1:9], axis=1), 0.04)
    e1, e2 = pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]]
    area = (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / 2
    assert np.all(area > 0) and np.isclose(area.sum(), np.pi * 0.08 ** 2, rtol=0.1)
    # spokes along y: the fold line through the centre is made of mesh edges
    edges = {tuple(sorted(e)) for t in tris for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    on_y = [i for i, p in enumerate(pts) if abs(p[0]) < 1e-9]
    assert sum(1 for a, b in edges if a in on_y and b in on_y) == 4
    P, F = revolved_surface([(0.0, 0.03), (0.05, 0.03)], 12)
    # closed and outward: the divergence theorem gives the cylinder's volume
    vol = np.einsum("ij,ij->i", P[F[:, 0]], np.cross(P[F[:, 1]], P[F[:, 2]])).sum() / 6
    assert np.isclose(vol, 12 / 2 * 0.03 ** 2 * np.sin(2 * np.pi / 12) * 0.05, rtol=1e-6)
    g = grid_points((3, 2, 1), (0.1, 0.2, 1.0), (0, 0, 0.5))
    assert g.shape == (6, 3) and np.allclose(g[1], [-0.1, 0.1, 0.5])     # z fastest, then y, then x


def test_flex_resolution_and_material_follow_the_spec():
    paper, clay = flex_model(spec_of("flex_paper")), flex_model(spec_of("flex_clay_block"))
    sp = spec_of("flex_paper")
    assert paper.dim == 2 and paper.kind == "grid" and paper.thickness == sp.geometry.thickness
    assert paper.count[0] % 2 == 1 and paper.count[1] % 2 == 1            # a vertex row on the fold line
    assert (paper.young, paper.poisson, paper.damping, paper.yield_strain) == (
        sp.material.young_modulus, sp.material.poisson, sp.material.damping, sp.material.yield_strain)
    assert np.allclose(np.ptp(paper.points, axis=0)[:2], [sp.geometry.length, sp.geometry.width])
    assert clay.dim == 3 and clay.dof in ("trilinear", "quadratic") and clay.yield_strain > 0
    assert np.allclose(np.ptp(clay.points, axis=0), spec_of("flex_clay_block").geometry.size)
    cyl = flex_model(spec_of("flex_foam_cylinder"))
    g = spec_of("flex_foam_cylinder").geometry
    assert cyl.kind == "mesh" and np.isclose(cyl.points[:, 2].max() - cyl.points[:, 2].min(), g.height)
    assert np.isclose(np.linalg.norm(cyl.points[:, :2], axis=1).max(), g.radius)


# --------------------------------------------------------------------------- through the lab


def test_a_flex_object_in_a_scene_is_probed_as_a_flex():
    clay = str(FLEX_DIR / "flex_clay_block.yaml")
    with labs.create("mujoco") as lab:
        lab.setup(LabScene(["paper_09", clay]), seed=3)
        views = lab.capture()
        assert object_pixels(views.top, lab.capture_background().top).sum() > 800   # both objects are in the scene
        o = lab.layout()[1]
        assert o.spec == "flex_clay_block"
        fx, fy = o.footprint()
        rec = lab.probe(ProbeTarget(o.position, (fx, fy), o.extents[2], Dimension.D3, "blue_3D_cuboid"), ProbeAction.PUSH)
    assert rec.target.label == "blue_3D_cuboid"
    assert summarize(rec)["travel_ratio"] > 0.6 and change_in_action_view(rec, Dimension.D3, "after") > 0.15


# --------------------------------------------------------------------------- stability


def test_flex_instability_is_reported_with_the_object_name():
    import mujoco

    spec = spec_of("flex_foam_block")
    st = station(spec, ProbeAction.PUSH, label="my_flex")
    st.data.qpos[3] = np.nan
    with pytest.raises(ProbeplanError, match="my_flex became unstable.*NaN"):
        st._check(0.1)
    st = station(spec, ProbeAction.PUSH, label="my_flex")
    st.data.qvel[:] = 0
    st.data.qvel[st.model.body_dofadr[st._obj_bodies[-1]]] = 50.0    # one lattice node of the flex flies off
    mujoco.mj_forward(st.model, st.data)
    with pytest.raises(ProbeplanError, match="my_flex became unstable.*m/s"):
        st._check(0.1)
    st = station(spec, ProbeAction.PUSH, label="my_flex")
    nodes = [st.model.body_jntadr[b] for b in st._obj_bodies]
    for j in nodes:                       # every node moved 0.8 m along x: the object left the station
        st.data.qpos[st.model.jnt_qposadr[j]] += 0.8
    mujoco.mj_forward(st.model, st.data)
    with pytest.raises(ProbeplanError, match="my_flex became unstable.*left the station"):
        st._check(0.1)


def test_a_flex_that_breaks_the_contact_model_fails_loudly(monkeypatch):
    from probeplan.lab import ranges

    spec = parse_spec({"geometry": {"shape": "box", "size": [0.06, 0.05, 0.05]}, "appearance": {"rgba": [1, 1, 1, 1]},
                       "material": {"model": "flex", "young_modulus": 1e12, "damping": 0.01, "mass": 1e-7}},
                      "featherweight.yaml", "featherweight")
    # outside the supported range, it is refused before anything is simulated ...
    with pytest.raises(ranges.UnsupportedSpec, match="featherweight.yaml: field 'material.young_modulus'"):
        probe_spec(spec, ProbeAction.PUSH)
    # ... and simulated anyway, the stability checks catch it
    monkeypatch.setattr(ranges, "check_supported", lambda spec: None)
    with pytest.raises(ProbeplanError, match="featherweight became unstable during push.*penetrated"):
        probe_spec(spec, ProbeAction.PUSH)


# --------------------------------------------------------------------------- bad input


def _spec(shape: dict, material: dict) -> dict:
    return {"geometry": shape, "appearance": {"rgba": [0.5, 0.5, 0.5, 1]}, "material": material}


SHEET = {"shape": "sheet", "length": 0.2, "width": 0.1, "thickness": 0.001}


@pytest.mark.parametrize("data, message", [
    (_spec(SHEET, {"model": "cloth", "young_modulus": 1e5, "mass": 0.01}), "unknown material model 'cloth' in 'material.model'"),
    (_spec(SHEET, {"model": ["flex"], "young_modulus": 1e5, "mass": 0.01}), "unknown material model"),
    (_spec(SHEET, {"model": "flex", "rigid": True, "mass": 0.01}), "'material.model' applies to deformable materials"),
    (_spec({"shape": "rod", "length": 0.2, "diameter": 0.01}, {"model": "flex", "young_modulus": 1e5, "mass": 0.01}),
     "'material.model: flex' cannot build a rod"),
    (_spec({"shape": "polyhedron", "vertices": [[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.05]]},
           {"model": "flex", "young_modulus": 1e5, "mass": 0.01}), "cannot build a polyhedron"),
    (_spec(SHEET, {"model": "flex", "mass": 0.01}), "missing field 'material.young_modulus'"),
    (_spec(SHEET, {"model": "flex", "young_modulus": 1e5, "poisson": 0.5, "mass": 0.01}), "'material.poisson' must be below 0.5"),
    (_spec(SHEET, {"model": "flex", "young_modulus": 1e5, "yield_strain": -0.01, "mass": 0.01}),
     "'material.yield_strain' must be non-negative"),
])
def test_bad_flex_specs_name_the_field(data, message):
    with pytest.raises(ProbeplanError, match="bad.yaml: ") as e:
        parse_spec(data, "bad.yaml", "bad")
    assert message in str(e.value) and "\n" not in str(e.value)


def test_probe_cli_runs_a_flex_spec_and_rejects_a_bad_one_in_one_line(tmp_path):
    import json

    r = _run("probe", "--spec", str(FLEX_DIR / "flex_foam_cylinder.yaml"), "--seed", "2", "--out", str(tmp_path / "ok"), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["action"] == "push" and out["sensing"]["travel_ratio"] > 0.6 and out["wall_time_s"] > 0
    assert all(Path(out["images"][p][v]).is_file() for p in ("before", "during", "after") for v in ("top", "side"))
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_spec({"shape": "rod", "length": 0.2, "diameter": 0.01},
                                        {"model": "flex", "young_modulus": 1e5, "mass": 0.01})))
    r = _run("probe", "--spec", str(bad), "--out", str(tmp_path / "o"))
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.returncode != 0 and len(lines) == 1 and "cannot build a rod" in lines[0], r.stderr

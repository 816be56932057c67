"""The generator of unseen objects (``probeplan lab sample``) and the lab's supported range."""

from __future__ import annotations

import pytest
import yaml

from probeplan.bench.probing import user_specs, user_truth
from probeplan.lab.ranges import UnsupportedSpec, check_supported
from probeplan.lab.ranges import volume
from probeplan.lab.sample import CLASSES, Robot, _span, behaves_as, materials_table, sample_objects, spec_of
from probeplan.lab.spec import library_dir, load_spec_file, parse_spec


@pytest.fixture(scope="module")
def drawn():
    return sample_objects(300, seed=11)


def test_three_hundred_objects_spread_over_classes_and_materials(drawn):
    assert len(drawn) == 300
    per_class = {c: sum(o.cls == c for o in drawn) for c in CLASSES}
    assert all(k >= 50 for k in per_class.values()), per_class
    table = materials_table()["materials"]
    used = {o.material for o in drawn}
    assert used == set(table), set(table) - used
    # every material of a class gets about its share, and more than one of its shapes is drawn
    for c in CLASSES:
        mats = [m for m in table if table[m]["class"] == c]
        counts = [sum(o.material == m for o in drawn) for m in mats]
        assert max(counts) <= 3 * min(counts), (c, dict(zip(mats, counts)))
    for m, row in table.items():
        if len(row["shapes"]) > 1:
            assert len({o.shape for o in drawn if o.material == m}) > 1, m


def test_every_drawn_object_is_a_valid_spec_inside_the_range_and_of_its_class(drawn):
    robot = Robot.from_world()
    table = materials_table()["materials"]
    for o in drawn:
        spec = spec_of(o)
        check_supported(spec)
        assert spec.dimension.value == {"rod": "1D", "sheet": "2D", "disc": "2D"}.get(o.shape, "3D")
        g, m = spec.geometry, spec.material
        row = table[o.material]
        lo, hi = _span(row["young_modulus"])
        assert lo * 0.999 <= m.young_modulus <= hi * 1.001, o.name
        sizes = {"box": dict(zip("xyz", g.size))}.get(o.shape) or {k: getattr(g, k) for k in
                                                                   {"rod": ("length", "diameter"),
                                                                    "sheet": ("length", "width", "thickness"),
                                                                    "disc": ("diameter", "thickness"),
                                                                    "cylinder": ("radius", "height"),
                                                                    "cone": ("radius", "height"),
                                                                    "sphere": ("radius",)}[o.shape]}
        rho = _span(row["density"])
        assert rho[0] * 0.99 <= m.mass / volume(spec) <= rho[1] * 1.01, o.name
        assert behaves_as(o.cls, o.shape, sizes, m.young_modulus, m.yield_strain, m.mass / volume(spec),
                          m.friction, robot) == "", o.name


def test_same_seed_same_set_other_seed_other_set():
    a, b, c = sample_objects(40, seed=3), sample_objects(40, seed=3), sample_objects(40, seed=4)
    assert [o.document for o in a] == [o.document for o in b]
    assert [o.document for o in a] != [o.document for o in c]


def test_the_class_check_follows_the_robot_not_the_material():
    robot = Robot.from_world()
    steel = dict(E=2.0e11, ey=0.002, density=7850, friction=0.5, robot=robot)
    assert behaves_as("rigid", "rod", {"length": 0.25, "diameter": 0.012}, **steel) == ""
    assert behaves_as("rigid", "rod", {"length": 0.25, "diameter": 0.001}, **steel) != ""   # a wire bends
    foam = dict(ey=0.0, density=30, friction=0.9, robot=robot)
    assert behaves_as("compressible", "box", {"x": 0.08, "y": 0.06, "z": 0.05}, E=6e3, **foam) == ""
    assert "too stiff" in behaves_as("compressible", "box", {"x": 0.08, "y": 0.06, "z": 0.05}, E=6e6, **foam)
    foil = dict(E=6.9e10, ey=0.0005, density=2700, friction=0.5, robot=robot)
    assert behaves_as("plastic", "sheet", {"length": 0.2, "width": 0.15, "thickness": 8e-5}, **foil) == ""
    # 16 um kitchen foil does not yield in the fold's loop, only once the crease is pressed, and then its flap
    # is too limp to stand: the generator draws no such sheet as plastic
    assert "would not crease" in behaves_as("plastic", "sheet", {"length": 0.2, "width": 0.15, "thickness": 1.6e-5}, **foil)
    # a thick plate of the same aluminium does not crease under this robot
    assert behaves_as("plastic", "sheet", {"length": 0.2, "width": 0.15, "thickness": 0.004}, **foil) != ""
    # soft lead sheet: stood up at 70 deg and let go, a heavy one falls flat again under its own weight
    lead = dict(E=1.4e10, ey=0.000345, friction=0.6, robot=robot)
    heavy = {"length": 0.2379, "width": 0.1143, "thickness": 0.0004}         # 0.012 N m against 0.015 to yield
    assert "too heavy" in behaves_as("plastic", "sheet", heavy, density=11340, **lead)
    assert behaves_as("plastic", "sheet", {**heavy, "length": 0.12}, density=11340, **lead) == ""
    # a polyester film that the loop leaves elastic but the pressed crease would yield is not foldable
    pet = dict(E=4.0e9, ey=0.03, density=1390, friction=0.4, robot=robot)
    film = {"length": 0.2, "width": 0.15, "thickness": 0.00025}
    assert 0.5 * 0.03 > film["thickness"] / (2 * film["length"] / robot.sheet_strips)   # the loop alone would not
    assert "pressed fold would crease" in behaves_as("foldable", "sheet", film, **pet)
    assert behaves_as("foldable", "sheet", {**film, "thickness": 0.00005}, **pet) == ""


def test_materials_table_cites_a_source_for_every_material():
    table = materials_table()
    for name, row in table["materials"].items():
        assert row["source"] in table["sources"] and len(table["sources"][row["source"]]) > 20, name
        for fld in ("young_modulus", "yield_strain", "density", "damping", "colours", "shapes", "description"):
            assert fld in row, (name, fld)


def test_cli_writes_specs_and_a_truth_file_the_benchmark_reads(cli, tmp_path):
    out = tmp_path / "set"
    code, stdout, err = cli("lab", "sample", "--n", "12", "--seed", "5", "--out", str(out), "--json")
    assert code == 0, err
    specs = user_specs(out)
    truth = user_truth(out)
    assert len(specs) == 12 and set(truth) == set(specs)
    assert {p.value for p in truth.values()} == {f"is_{c}" for c in CLASSES}
    for name, path in specs.items():
        spec = load_spec_file(path)
        assert spec.name == name
    # the same command again refuses to mix sets, and --force replaces the files
    code, _, err = cli("lab", "sample", "--n", "5", "--seed", "6", "--out", str(out))
    assert code == 2 and err.startswith("probeplan: error:") and "--force" in err and len(err.strip().splitlines()) == 1
    code, _, err = cli("lab", "sample", "--n", "5", "--seed", "6", "--out", str(out), "--force")
    assert code == 0, err
    assert len(user_specs(out)) == 5 and len(user_truth(out)) == 5
    again = tmp_path / "again"
    cli("lab", "sample", "--n", "5", "--seed", "6", "--out", str(again))
    assert sorted(p.read_text() for p in again.glob("*.yaml")) == sorted(p.read_text() for p in out.glob("*.yaml"))


def _own_table(tmp_path, **changes):
    """A small materials table of one's own: one material per class, sizes from the table's shared sizes."""
    base = materials_table()
    keep = {"pine": "rigid", "natural_rubber": "bendable", "cotton_cloth": "foldable", "pu_foam": "compressible",
            "modelling_clay": "plastic"}
    mats = {f"my_{k}": dict(base["materials"][k]) for k in keep}
    assert {m["class"] for m in mats.values()} == set(CLASSES)
    table = {"sources": base["sources"], "sizes": base["sizes"], "materials": mats}
    for name, fields in changes.items():
        if fields is None:
            del table["materials"][name]
        else:
            table["materials"][name] = {**table["materials"][name], **fields}
    path = tmp_path / "my_table.yaml"
    path.write_text(yaml.safe_dump(table, sort_keys=False))
    return path


def test_a_table_of_ones_own_is_drawn_from(cli, tmp_path):
    path = _own_table(tmp_path)
    out = tmp_path / "mine"
    code, _, err = cli("lab", "sample", "--n", "10", "--seed", "4", "--table", str(path), "--out", str(out))
    assert code == 0, err
    truth = yaml.safe_load((out / "truth.yaml").read_text())
    assert set(truth["generator"]["per_material"]) == {f"my_{k}" for k in
                                                        ("pine", "natural_rubber", "cotton_cloth", "pu_foam", "modelling_clay")}
    assert truth["generator"]["command"].endswith(f"--table {path}")
    assert all(name.split("_", 1)[1].startswith("my_") for name in truth["labels"])
    # the bundled table, same seed: other materials
    default = {o.material for o in sample_objects(10, seed=4)}
    assert not any(m.startswith("my_") for m in default)


@pytest.mark.parametrize("change, words", [
    ({"my_pine": {"class": "wooden"}}, ["my_pine", "unknown class 'wooden'"]),
    ({"my_pu_foam": {"source": "hearsay"}}, ["my_pu_foam", "unknown source 'hearsay'"]),
    ({"my_modelling_clay": {"young_modulus": "soft"}}, ["my_modelling_clay", "young_modulus"]),
    ({"my_cotton_cloth": {"shapes": {"sheet": {"thickness": [0.0, 0.001]}}}}, ["my_cotton_cloth", "thickness"]),
    ({"my_natural_rubber": None}, ["no material of class 'bendable'"]),
])
def test_a_bad_table_is_one_line_naming_the_material_and_field(cli, tmp_path, change, words):
    path = _own_table(tmp_path, **change)
    code, _, err = cli("lab", "sample", "--n", "5", "--table", str(path), "--out", str(tmp_path / "x"))
    assert code == 2 and err.startswith("probeplan: error:") and len(err.strip().splitlines()) == 1, err
    assert all(w in err for w in words), err
    assert not (tmp_path / "x").exists()


def test_an_unreadable_table_is_one_line(cli, tmp_path):
    code, _, err = cli("lab", "sample", "--n", "5", "--table", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "x"))
    assert code == 2 and "cannot read" in err and len(err.strip().splitlines()) == 1
    (tmp_path / "t.yaml").write_text("materials: [unclosed\n")
    code, _, err = cli("lab", "sample", "--n", "5", "--table", str(tmp_path / "t.yaml"), "--out", str(tmp_path / "x"))
    assert code == 2 and "t.yaml" in err and len(err.strip().splitlines()) == 1


def test_cli_rejects_a_bad_count(cli, tmp_path):
    code, _, err = cli("lab", "sample", "--n", "0", "--out", str(tmp_path / "x"))
    assert code == 2 and err.startswith("probeplan: error:") and "--n" in err


# --------------------------------------------------------------------------- the supported range


def _spec(**geometry_and_material):
    geometry = geometry_and_material.pop("geometry")
    material = {"young_modulus": 1e6, "damping": 0.02, "yield_strain": 0, "mass": 0.01, **geometry_and_material}
    return parse_spec({"geometry": geometry, "appearance": {"rgba": [1, 0, 0, 1]}, "material": material}, "probe.yaml", "probe")


def test_every_bundled_spec_lies_inside_the_range():
    paths = sorted(library_dir().glob("*.yaml")) + sorted(library_dir().glob("*/*.yaml"))
    specs = [p for p in paths if p.name != "truth.yaml"]
    assert len(specs) > 30
    for p in specs:
        check_supported(load_spec_file(p))


@pytest.mark.parametrize("geometry, material, field, bound", [
    ({"shape": "rod", "length": 0.55, "diameter": 0.01}, {}, "geometry.length", "0.4 m"),
    ({"shape": "rod", "length": 0.2, "diameter": 0.001}, {"mass": 2e-4}, "geometry.diameter", "0.002 m"),
    ({"shape": "rod", "length": 0.06, "diameter": 0.02}, {}, "geometry.length", "diameters"),
    ({"shape": "sheet", "length": 0.2, "width": 0.2, "thickness": 2e-6}, {"mass": 2e-4}, "geometry.thickness", "1e-05 m"),
    ({"shape": "disc", "diameter": 0.05, "thickness": 0.015}, {"mass": 0.03}, "geometry.thickness", "smaller side"),
    ({"shape": "box", "size": [0.3, 0.05, 0.05]}, {"mass": 0.5}, "geometry.size[0]", "0.2 m"),
    ({"shape": "sphere", "radius": 0.03}, {"young_modulus": 50.0}, "material.young_modulus", "1000 Pa"),
    ({"shape": "sphere", "radius": 0.03}, {"young_modulus": 1e12}, "material.young_modulus", "2.5e+11 Pa"),
    ({"shape": "sphere", "radius": 0.03}, {"yield_strain": 0.2}, "material.yield_strain", "0.05"),
    ({"shape": "sphere", "radius": 0.03}, {"damping": 1.5}, "material.damping", "0.2 s"),
    ({"shape": "sphere", "radius": 0.03}, {"mass": 20.0}, "material.mass", "kg/m^3"),
    # a springy nylon line would snap back through the table when let go
    ({"shape": "rod", "length": 0.2, "diameter": 0.0025}, {"young_modulus": 3e9, "mass": 1.1e-3},
     "material.young_modulus", "snap back"),
])
def test_a_spec_outside_the_range_is_refused_naming_the_spec_field_and_range(geometry, material, field, bound):
    with pytest.raises(UnsupportedSpec) as e:
        check_supported(_spec(geometry=geometry, **material))
    msg = str(e.value)
    assert msg.startswith("probe.yaml: field ") and field in msg and bound in msg and "\n" not in msg


def test_the_probe_command_refuses_an_out_of_range_spec_before_simulating(cli, tmp_path, monkeypatch):
    import probeplan.lab.probing as probing

    def no_simulation(*a, **k):
        raise AssertionError("simulated an unsupported spec")

    monkeypatch.setattr(probing.Station, "run", no_simulation)
    path = tmp_path / "beam.yaml"
    path.write_text(yaml.safe_dump({"geometry": {"shape": "rod", "length": 0.5, "diameter": 0.02},
                                    "appearance": {"rgba": [0.2, 0.4, 0.8, 1]},
                                    "material": {"young_modulus": 1e10, "mass": 0.1}}))
    code, _, err = cli("probe", "--spec", str(path), "--out", str(tmp_path / "out"))
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert str(path) in err and "geometry.length" in err and "0.03 m to 0.4 m" in err


def test_bench_lab_times_a_generated_set_and_names_failed_probes(cli, tmp_path):
    import json

    out = tmp_path / "set"
    assert cli("lab", "sample", "--n", "5", "--seed", "2", "--out", str(out))[0] == 0
    beam = out / "zz_beam.yaml"     # outside the supported range: its probe fails and is named, not dropped
    beam.write_text(yaml.safe_dump({"geometry": {"shape": "rod", "length": 0.5, "diameter": 0.02},
                                    "appearance": {"rgba": [0.2, 0.4, 0.8, 1]},
                                    "material": {"young_modulus": 1e10, "mass": 0.1}}))
    code, stdout, err = cli("bench", "lab", "--objects", str(out), "--no-scene", "--json")
    assert code == 0, err
    r = json.loads(stdout)
    p = r["probe"]
    assert p["count"] == 6 and p["failed"] == 1 and "scene" not in r
    assert p["failures"][0]["spec"] == str(beam) and "geometry.length" in p["failures"][0]["error"]
    assert sorted(p["per_class"]) == sorted(f"is_{c}" for c in CLASSES)
    assert all(v["count"] == 1 for v in p["per_class"].values())
    assert p["meets_target"] is False


def test_the_generator_keeps_its_colours_off_the_robot_paint():
    from probeplan.lab.ranges import colour_too_close_to_robot

    assert colour_too_close_to_robot([0.2, 0.55, 0.85, 1])              # hue 208°: the paint finds it as the robot
    # a deep blue (the paper's hard cylinder), a white, a pale grey-blue are not
    for rgba in ([0.1, 0.25, 0.8, 1], [0.95, 0.95, 0.93, 1], [0.85, 0.9, 0.95, 0.55]):
        assert not colour_too_close_to_robot(rgba)
    assert not any(colour_too_close_to_robot(c) for m in materials_table()["materials"].values() for c in m["colours"])

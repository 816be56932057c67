"""The lab picks the material model that fits a spec that leaves it open (``material.model: auto``).

Every object is a chain of rigid pieces, the faster model, except a sheet or disc too limp for the chain's
strips: a 40 cm cloth hangs off each 3 cm strip like a loose plate and falls onto itself after recover, so
it is simulated as a flex shell instead (docs/lab.md, "Material models").
"""

from __future__ import annotations

import dataclasses

import pytest

from probeplan.lab.fidelity import judge, probe_with_state
from probeplan.lab.ranges import LIMP_SHEET_RATIO, sag_length, simulated_model
from probeplan.lab.spec import library_dir, load_spec_file, parse_spec
from probeplan.model import Property
from probeplan.reasoner.probing.measured import decide

LIB = library_dir()


def _cloth(length: float, thickness: float, young: float, mass: float, model: str | None = None):
    material = {"young_modulus": young, "damping": 0.05, "mass": mass, "friction": 0.9}
    if model:
        material["model"] = model
    return parse_spec({"geometry": {"shape": "sheet", "length": length, "width": length, "thickness": thickness},
                       "appearance": {"rgba": [0.9, 0.9, 0.85, 1.0]}, "material": material}, "cloth.yaml", "cloth")


def _with_model(spec, model: str):
    return dataclasses.replace(spec, material=dataclasses.replace(spec.material, model=model))


def test_the_sag_length_is_how_far_a_sheet_holds_itself_out():
    foil = load_spec_file(LIB / "everyday" / "kitchen_foil.yaml")
    assert sag_length(foil) == pytest.approx(0.038, rel=0.1)            # 16 µm of aluminium: about 4 cm
    thin = _cloth(0.40, 0.0003, 2.0e5, 0.029)
    assert sag_length(thin) < 0.01 < sag_length(_cloth(0.40, 0.0008, 5.0e5, 0.06))
    assert sag_length(load_spec_file(LIB / "paper_01.yaml")) == float("inf")   # not a sheet


def test_only_a_sheet_too_limp_for_the_chain_is_a_flex():
    limp = _cloth(0.40, 0.0004, 3.0e5, 0.03)
    assert 0.40 > LIMP_SHEET_RATIO * sag_length(limp)
    assert limp.material.model == "auto" and simulated_model(limp) == "flex"
    assert simulated_model(_cloth(0.15, 0.0004, 3.0e5, 0.0042)) == "chain"          # 15 cm of it: a chain
    assert simulated_model(_cloth(0.40, 0.0004, 3.0e5, 0.03, model="chain")) == "chain"   # a named model stays
    assert simulated_model(load_spec_file(LIB / "everyday" / "large_napkin.yaml")) == "chain"
    assert simulated_model(load_spec_file(LIB / "flex" / "flex_paper.yaml")) == "flex"


def test_probe_reports_the_model_it_simulated(cli, tmp_path):
    import json

    code, out, err = cli("probe", "--spec", str(LIB / "limp" / "towel40.yaml"), "--frames", "0",
                         "--out", str(tmp_path / "towel"), "--json")
    assert code == 0, err
    assert json.loads(out)["simulated_as"] == "flex"


def test_a_large_limp_cloth_lies_flat_again_and_is_decided_foldable():
    spec = load_spec_file(LIB / "variants" / "cloth_big.yaml")     # 40 x 40 cm, 0.3 mm, 0.2 MPa
    assert simulated_model(spec) == "flex"
    record, fid = probe_with_state(spec, seed=1)
    assert judge("foldable", fid) == "", fid
    assert decide(record, "white_2D_rectangle").property is Property.FOLDABLE
    # as a chain the same cloth can fall back onto itself (seed 3; with the crease press most seeds lie flat,
    # docs/lab.md): it looks as if it kept its fold
    record, fid = probe_with_state(_with_model(spec, "chain"), seed=3)
    assert judge("foldable", fid) != "" and fid.kept > 0.3
    assert decide(record, "white_2D_rectangle").property is Property.PLASTIC

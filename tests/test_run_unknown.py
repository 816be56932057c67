"""A run that survives an object it cannot probe: the object is `unknown`, planned as plastic, kept out of K, exit 3."""

from __future__ import annotations

import json
import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from probeplan.knowledge import KnowledgeBase
from probeplan.lab import labs
from probeplan.lab.base import Lab, ProbeFailed, ProbeRefused
from probeplan.model import Primitive, Property, Step

UNPROBEABLE = "black_1D_line"
ERROR = f"simulation of {UNPROBEABLE} became unstable during bend at t=0.02 s: a contact penetrated 8.3 mm"


class UnprobeableLab(Lab):
    """The MuJoCo lab, except that every probe of one object fails as an unstable simulation does."""

    real = labs.factory("mujoco")
    probes: list[str] = []

    def __init__(self, **kwargs) -> None:
        self.lab = self.real(**kwargs)

    def setup(self, scene, seed=0):
        self.lab.setup(scene, seed)

    def capture(self):
        return self.lab.capture()

    def capture_background(self):
        return self.lab.capture_background()

    def probe(self, target, action, strength=1.0):
        UnprobeableLab.probes.append(target.label)
        if target.label.startswith(UNPROBEABLE):
            raise ProbeFailed(ERROR)
        return self.lab.probe(target, action, strength=strength)

    def close(self):
        self.lab.close()


@pytest.fixture
def scene(tmp_path):
    """A cable (the object that fails), a foam cylinder (compressible) and a hard block (rigid)."""
    path = tmp_path / "scene.yaml"
    path.write_text("name: one_unprobeable\nobjects: [paper_10, paper_05, paper_02]\n")
    return path


def test_an_object_that_cannot_be_probed_is_unknown_and_the_run_goes_on(tmp_path, scene, cli, monkeypatch):
    monkeypatch.setitem(labs._factories, "mujoco", UnprobeableLab)
    UnprobeableLab.probes.clear()
    kb, out = tmp_path / "kb.sqlite", tmp_path / "out"
    code, stdout, err = cli("run", "--scene", str(scene), "--seed", "1", "--kb", str(kb), "--out", str(out),
                            "--json", "--quiet")
    assert code == 3, err
    data = json.loads(stdout)
    assert json.loads((out / "run.json").read_text())["unknown"] == [UNPROBEABLE]
    assert data["unknown"] == [UNPROBEABLE]
    by_name = {o["name"]: o for o in data["objects"]}
    assert set(by_name) == {UNPROBEABLE, "white_3D_cylinder", "white_3D_cuboid"}
    cable = by_name[UNPROBEABLE]
    assert cable["source"] == "unknown" and cable["properties"] == [Property.PLASTIC.value]
    ev = cable["evidence"]
    assert ev["unknown"] is True and ev["assumed"] == "is_plastic" and ev["attempts"] == 3
    assert [f["stage"] for f in ev["failed_attempts"]] == ["lab"] * 3
    assert all(f["error"] == ERROR for f in ev["failed_attempts"])
    assert UnprobeableLab.probes.count(UNPROBEABLE) == 3              # the first try and two retries
    # the others were probed and decided as usual
    assert by_name["white_3D_cylinder"]["source"] == "probed"
    assert by_name["white_3D_cylinder"]["properties"] == [Property.COMPRESSIBLE.value]
    assert by_name["white_3D_cuboid"]["properties"] == [Property.RIGID.value]
    # a warning names the object and the assumption
    assert any(UNPROBEABLE in w and "unknown" in w and "plastic" in w for w in data["warnings"])

    # the plan is valid under the conservative assumption: the cable is never bent, and goes in after the foam
    assert data["success"] and data["validation"]["success"]
    steps = [Step.parse(s) for s in data["plan"]]
    on_cable = [a.action for a in steps if a.obj == UNPROBEABLE]
    assert Primitive.BEND not in on_cable and Primitive.PLACE in on_cable
    place = [(a.obj, i) for i, a in enumerate(steps) if a.action == Primitive.PLACE]
    order = dict(place)
    assert order["white_3D_cylinder"] < order[UNPROBEABLE]
    assert (out / "plan" / "plan.py").is_file() and (out / "report.html").is_file()
    html = (out / "report.html").read_text()
    assert "unknown" in html and ERROR.split(":")[0] in html

    # K learned the two objects that were probed, and nothing about the cable
    with KnowledgeBase(kb) as k:
        assert k.get(UNPROBEABLE) is None
        assert k.get("white_3D_cylinder") is not None and k.get("white_3D_cuboid") is not None

    # with a lab that can probe it, the next run on the same K probes the cable (and only the cable)
    monkeypatch.setitem(labs._factories, "mujoco", UnprobeableLab.real)
    code, stdout, err = cli("run", "--scene", str(scene), "--seed", "1", "--kb", str(kb), "--out",
                            str(tmp_path / "again"), "--json", "--quiet")
    assert code == 0, err
    again = json.loads(stdout)
    assert again["unknown"] == []
    assert {o["name"]: o["source"] for o in again["objects"]} == {
        UNPROBEABLE: "probed", "white_3D_cylinder": "kb", "white_3D_cuboid": "kb"}
    assert {o["name"]: o["properties"] for o in again["objects"]}[UNPROBEABLE] == [Property.BENDABLE.value]


def test_an_object_the_lab_refuses_to_probe_is_unknown_at_once(tmp_path, scene, cli, monkeypatch):
    refusal = "paper_10.yaml: field 'diameter' = 0.2 m is outside the lab's supported range (docs/lab.md)"

    class RefusingLab(UnprobeableLab):
        def probe(self, target, action, strength=1.0):
            UnprobeableLab.probes.append(target.label)
            if target.label.startswith(UNPROBEABLE):
                raise ProbeRefused(refusal)
            return self.lab.probe(target, action, strength=strength)

    monkeypatch.setitem(labs._factories, "mujoco", RefusingLab)
    UnprobeableLab.probes.clear()
    code, stdout, err = cli("run", "--scene", str(scene), "--seed", "1", "--kb", str(tmp_path / "kb.sqlite"),
                            "--out", str(tmp_path / "out"), "--json", "--quiet")
    assert code == 3, err
    data = json.loads(stdout)
    cable = {o["name"]: o for o in data["objects"]}[UNPROBEABLE]
    assert cable["source"] == "unknown" and cable["evidence"]["attempts"] == 1      # a refusal is not retried
    assert cable["evidence"]["failed_attempts"] == [{"attempt": 1, "stage": "lab", "error": refusal, "refused": True}]
    assert UnprobeableLab.probes.count(UNPROBEABLE) == 1
    assert any(refusal in w for w in data["warnings"]) and data["success"]

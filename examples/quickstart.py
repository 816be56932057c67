"""probeplan from Python, start to end: a lab, a probe, a decision, a plan, its validation.

    python examples/quickstart.py [OUT_DIR]

Lays three objects of the paper on the simulated table, finds and names them from the two cameras,
probes each one with the action its dimension calls for (bend a 1D object, fold a 2D one, push a 3D
one), decides its property from what the robot saw and felt, then plans the packing task with those
properties and runs the plan in the sandboxed validator. With OUT_DIR, each probe's images,
recording and force plot are written under OUT_DIR/probes/<name>/ and the plan under OUT_DIR/plan/.
"""

from __future__ import annotations

import sys
from pathlib import Path

from probeplan.lab import LabScene, labs
from probeplan.media import save_probe_media
from probeplan.model import ObjectName, ProbeAction, SceneObject, Task
from probeplan.planning import solve
from probeplan.reasoner.perception import perceive
from probeplan.reasoner.probing import probers
from probeplan.validation import validate_script


def main(out: Path | None = None) -> int:
    prober = probers.create("measured")                      # the offline decision tree
    objects = []
    with labs.create("mujoco") as lab:
        lab.frames_per_probe = 12 if out else 0              # a short recording of each probe, for watching it
        # 1. the lab: three of the paper's objects on the table, seen from the top and side cameras
        lab.setup(LabScene(["paper_11", "paper_06", "paper_12"], name="quickstart"), seed=0)
        found = perceive(lab.capture(), lab.capture_background())
        for obj in found.objects:
            name = obj.name                                  # color_dimension_shape, measured by perception
            action = ProbeAction.for_dimension(ObjectName.parse(name).dimension)
            # 2. probe: the robot acts where perception found the object, then lets it recover
            record = lab.probe(obj.probe_target(), action)
            # 3. decide the property from the robot's own images and sensing
            decision = prober.decide(record, name)
            print(f"{name}: {action.value} -> {decision.property.value} ({decision.evidence['summary']})")
            if out:
                for key, path in save_probe_media(record, out / "probes" / name, name).items():
                    print(f"  {key}: {path}")
            objects.append(SceneObject(name, {decision.property}))
    # 4. plan the packing task with the properties just learned (Fast Downward, offline domain)
    outcome = solve(Task(objects, "Pack all the objects."))
    if out:
        outcome.write(out / "plan")
    for i, step in enumerate(outcome.result.steps, 1):
        print(f"{i:3d}. {step}")
    # 5. validate: run the plan script in the sandbox, which checks every rule and the goal
    verdict = validate_script(outcome.result.script, outcome.problem.instance.goal)
    print(f"valid: {verdict.success} ({len(outcome.result.plan)} steps, shortest possible {outcome.optimal_length})")
    return 0 if verdict.success else 1


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else None))

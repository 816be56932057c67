"""What one ``probeplan run`` is asked to do: the scene, where to write, and a backend per stage."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..model import ProbeplanError
from ..planning.base import DEFAULT_PLANNER

#: Choices per stage. Planners are reached through the planning registry, so any registered name also works.
NAMING = ("offline", "llm")
PROBING = ("measured", "image", "image+name", "robot", "robot+tree")
DOMAIN = ("offline", "llm")
PLANNERS = ("fast-downward-opt", "fast-downward", "llm")

LLM_HELP = "openai:MODEL, record:FILE or replay:FILE"


@dataclass
class RunOptions:
    """Options of one run; :meth:`check` turns every bad combination into one clear error."""

    out: Path
    instance: int | None = None
    scene: Path | None = None
    seed: int = 0
    kb: Path | None = None
    naming: str = "offline"
    probing: str = "measured"
    domain: str = "offline"
    planner: str = DEFAULT_PLANNER
    llm: str = "offline"
    max_replans: int = 5
    timeout: float = 10.0
    lab: str = "mujoco"
    detector: str = "classical"          # perception's detector: classical segmentation, or grounding-dino
    detector_weights: Path | None = None # local Grounding DINO weights ($PROBEPLAN_GDINO when None)
    vit_weights: Path | None = None      # local ViT weights for --probing image+name ($PROBEPLAN_VIT when None)
    execute: bool = False                # carry a valid plan out in the lab (run/execution.py)
    video: bool = True                   # ... and film it

    def model_stages(self) -> list[str]:
        """The stage flags that ask for a language model, as the user would type them."""
        stages = []
        if self.naming == "llm":
            stages.append("--naming llm")
        if self.probing != "measured":
            stages.append(f"--probing {self.probing}")
        if self.domain == "llm":
            stages.append("--domain llm")
        if self.planner == "llm":
            stages.append("--planner llm")
        return stages

    def check(self) -> None:
        from ..llm.spec import parse_llm_spec
        from ..planning import planners

        if (self.instance is None) == (self.scene is None):
            raise ProbeplanError("give exactly one of --instance N or --scene FILE")
        if self.instance is not None and not 1 <= self.instance <= 38:
            raise ProbeplanError(f"--instance {self.instance}: the paper has instances 1–38")
        if self.scene is not None and not Path(self.scene).is_file():
            raise ProbeplanError(f"--scene {self.scene}: no such file")
        if self.seed < 0:
            raise ProbeplanError(f"--seed {self.seed}: must be 0 or more")
        for flag, value, known in (("--naming", self.naming, NAMING), ("--probing", self.probing, PROBING),
                                   ("--domain", self.domain, DOMAIN)):
            if value not in known:
                raise ProbeplanError(f"{flag} {value!r}: expected one of {', '.join(known)}")
        if self.planner not in planners:
            raise ProbeplanError(f"--planner {self.planner!r}: expected one of {', '.join(PLANNERS)} "
                                 f"(registered planners: {', '.join(p for p in planners.names())})")
        if self.max_replans < 0:
            raise ProbeplanError(f"--max-replans {self.max_replans}: must be 0 or more")
        from ..fileio import check_output_dir
        from ..validation import check_timeout

        try:
            check_timeout(self.timeout)
        except ProbeplanError as e:
            raise ProbeplanError(f"--timeout {self.timeout}: {e}") from None
        check_output_dir(self.out)
        spec = parse_llm_spec(self.llm)
        needs = self.model_stages()
        if needs and spec.is_offline:
            raise ProbeplanError(f"{' and '.join(needs)} need{'s' if len(needs) == 1 else ''} a language model, "
                                 f"but --llm is offline: give --llm {LLM_HELP}")

    def stages(self) -> dict:
        return {"naming": self.naming, "probing": self.probing, "domain": self.domain, "planner": self.planner,
                "llm": self.llm}

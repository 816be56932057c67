"""A generator of unseen objects: spec files drawn from a table of everyday materials.

``probeplan lab sample --n N --seed S --out DIR`` writes N object spec files and
their ``truth.yaml`` (the labels the probing benchmark scores against). The
materials, their property class, their textbook values with sources, the shapes
and sizes each comes in, and their colours are data, in ``materials.yaml``.

How a set is drawn (deterministic for a seed):

- the N objects are split evenly over the five property classes (the first
  ``N mod 5`` classes get one more);
- within a class, object k is made of the class's materials in turn (a seeded
  order, so every material of the table is used about equally), and of that
  material's shapes in turn;
- sizes are log-uniform in the material's ranges for the shape (or the shared
  everyday ranges), material values uniform (modulus log-uniform) in theirs;
- a draw is kept only when the object does under *this* robot what its class
  says (:func:`behaves_as`), judged from the numbers with beam, plate and
  contact estimates, and when it lies inside the lab's supported range
  (:mod:`.ranges`). A pine dowel so thin that the arm would bend it, a foam so
  stiff that the 22 N push barely dents it, a copper wire so thick that the arm
  cannot yield it are drawn again (up to ``ATTEMPTS`` times, then the next
  material takes the slot).

The class of an object is a property of the object under a given robot, not of
the material alone: the same steel is rigid as a 1 cm rod and bendable as a
0.7 mm spring wire. That is why the label comes with the check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..model import ProbeplanError
from .geometry import loaded_area, spring_depths
from .spec import ObjectSpec, parse_spec
from ..fileio import load_yaml

CLASSES = ("rigid", "bendable", "foldable", "compressible", "plastic")
PREDICATE = {c: f"is_{c}" for c in CLASSES}
#: Draws tried for one object slot before the slot moves on to the next material.
ATTEMPTS = 200
#: Size fields per shape, in the order of ``materials.yaml``.
SHAPE_SIZES = {"rod": ("length", "diameter"), "sheet": ("length", "width", "thickness"), "disc": ("diameter", "thickness"),
               "box": ("x", "y", "z"), "cylinder": ("radius", "height"), "cone": ("radius", "height"), "sphere": ("radius",)}
SHAPE_DIM = {"rod": 1, "sheet": 2, "disc": 2, "box": 3, "cylinder": 3, "cone": 3, "sphere": 3}


#: Fields every material of a table has (``poisson`` and ``note`` are optional).
MATERIAL_FIELDS = ("class", "description", "young_modulus", "yield_strain", "density", "damping", "source", "shapes",
                   "colours")


def materials_table(path: str | Path | None = None) -> dict[str, Any]:
    """The materials table, validated: the bundled ``lab/materials.yaml``, or the table file at ``path``
    (same format; ``probeplan lab sample --table FILE``). A bad table is one :class:`ProbeplanError` line."""
    return _table(str(path) if path is not None else None)


@lru_cache
def _table(path: str | None) -> dict[str, Any]:
    from .ranges import colour_too_close_to_robot

    if path is None:
        where, data = "materials.yaml", load_yaml(resources.files("probeplan.lab").joinpath("materials.yaml").read_text())
    else:
        where = path
        try:
            data = load_yaml(Path(path).read_text())
        except OSError as e:
            raise ProbeplanError(f"--table {path}: cannot read it ({e.strerror or e})") from None
        except yaml.YAMLError as e:
            raise ProbeplanError(f"--table {path}: not YAML ({str(e).splitlines()[0]})") from None

    def bad(msg: str) -> ProbeplanError:
        return ProbeplanError(f"{where}: {msg}")

    if not isinstance(data, dict) or not isinstance(data.get("materials"), dict) or not data["materials"]:
        raise bad("needs a mapping 'materials' of at least one material")
    if not isinstance(data.get("sources"), dict):
        raise bad("needs a mapping 'sources' (reference key: citation)")
    if not isinstance(data.get("sizes", {}), dict):
        raise bad("'sizes' must be a mapping of shape: sizes")
    data.setdefault("sizes", {})
    for name, m in data["materials"].items():
        if not isinstance(m, dict):
            raise bad(f"{name}: must be a mapping of its fields")
        missing = [f for f in MATERIAL_FIELDS if f not in m]
        if missing:
            raise bad(f"{name}: missing field {missing[0]!r} (a material has {', '.join(MATERIAL_FIELDS)})")
        if m["class"] not in CLASSES:
            raise bad(f"{name}: unknown class {m['class']!r} (known: {', '.join(CLASSES)})")
        if m["source"] not in data["sources"]:
            raise bad(f"{name}: unknown source {m['source']!r}")
        if not isinstance(m["shapes"], dict) or not m["shapes"]:
            raise bad(f"{name}: 'shapes' must map at least one shape to its sizes")
        if not isinstance(m["colours"], list) or not m["colours"]:
            raise bad(f"{name}: 'colours' must list at least one rgba")
        for colour in m["colours"]:
            if not (isinstance(colour, list) and len(colour) == 4 and all(isinstance(c, (int, float)) for c in colour)):
                raise bad(f"{name}: colour {colour!r} is not [r, g, b, a]")
            if colour_too_close_to_robot(colour):
                raise bad(f"{name}: colour {colour} is too close to the robot's own paint")
        for fld in ("young_modulus", "yield_strain", "density", "damping", "poisson"):
            if fld in m and not _is_span(m[fld], positive=fld in ("young_modulus", "density")):
                raise bad(f"{name}: {fld} must be a number or [low, high] of numbers, got {m[fld]!r}")
        for shape in m["shapes"]:
            if shape not in SHAPE_SIZES:
                raise bad(f"{name}: unknown shape {shape!r} (known: {', '.join(SHAPE_SIZES)})")
            if m["class"] == "bendable" and shape != "rod":
                raise bad(f"{name}: a bendable object is a rod")
            sizes = {**data["sizes"].get(shape, {}), **(m["shapes"][shape] or {})}
            absent = [f for f in SHAPE_SIZES[shape] if f not in sizes]
            if absent:
                raise bad(f"{name}: {shape}: no size {absent[0]!r} (neither the material nor 'sizes' gives one)")
            wrong = [f for f in SHAPE_SIZES[shape] if not _is_span(sizes[f], positive=True)]
            if wrong:
                raise bad(f"{name}: {shape}: size {wrong[0]!r} must be a positive number or [low, high] in metres, "
                          f"got {sizes[wrong[0]]!r}")
    return data


def _is_span(v: Any, positive: bool = False) -> bool:
    """Whether ``v`` is a number or a [low, high] pair of numbers (both > 0 when ``positive``)."""
    vals = v if isinstance(v, list) and len(v) == 2 else [v]
    try:
        # YAML reads 8.5e9 (no sign in the exponent) as a string: a number all the same
        nums = [float(x) for x in vals if not isinstance(x, bool)]
    except (TypeError, ValueError):
        return False
    if len(nums) != len(vals) or not all(math.isfinite(x) for x in nums):
        return False
    return all(x > 0 for x in nums) if positive else all(x >= 0 for x in nums)


# --------------------------------------------------------------------------- the robot's strength


@dataclass(frozen=True)
class Robot:
    """What the probing robot can apply (from ``world.yaml``): the class checks are judged against it."""

    arm_force: float          # N per axis, the moving arm
    wrist_torque: float       # N m per wrist axis
    push_force: float         # N, the push's force limit
    pad_radius: float         # m
    bend_angle: float         # rad, total turning of a bend
    grasp_inset: float        # fraction of the length in from each end
    sheet_strips: int = 14    # the chain model's strips along a sheet: the fold's crease is about one strip round
    fold_recover_to: float = math.radians(70.0)   # rad: recover unfolds a sheet back to this and lets go
    solid_layers: int = 4     # the chain model's layers of a solid: the pad's load spreads through them

    @classmethod
    def from_world(cls, cfg: dict | None = None) -> "Robot":
        from .world import world_config

        cfg = cfg or world_config()
        ee, act = cfg["end_effector"], cfg["actions"]
        return cls(float(ee["moving"]["max_force"]), float(ee["moving"]["max_torque"]), float(act["push"]["force_limit"]),
                   float(ee["pad_radius"]), math.radians(float(act["bend"]["angle"])), float(act["grasp_inset"]),
                   int(cfg["simulation"]["sheet_strips"]), math.radians(float(act["fold"]["recover_to"])),
                   int(cfg["simulation"]["solid_layers"]))


#: Spring-back number of an elastic rod: its bending stiffness against the friction of its own weight on the
#: table, EI / (mu w L^3). Below this a bent cord stays where friction holds it (a limp string).
MIN_SPRING_BACK = 0.3


def _volume(shape: str, s: dict[str, float]) -> float:
    if shape == "rod":
        return math.pi * s["diameter"] ** 2 / 4 * s["length"]
    if shape == "sheet":
        return s["length"] * s["width"] * s["thickness"]
    if shape == "disc":
        return math.pi * s["diameter"] ** 2 / 4 * s["thickness"]
    if shape == "box":
        return s["x"] * s["y"] * s["z"]
    if shape == "cylinder":
        return math.pi * s["radius"] ** 2 * s["height"]
    if shape == "cone":
        return math.pi * s["radius"] ** 2 * s["height"] / 3
    return 4 / 3 * math.pi * s["radius"] ** 3


def _height(shape: str, s: dict[str, float]) -> float:
    return {"box": s.get("z", 0.0), "cylinder": s.get("height", 0.0), "cone": s.get("height", 0.0),
            "sphere": 2 * s.get("radius", 0.0)}.get(shape, 0.0)


def behaves_as(cls: str, shape: str, s: dict[str, float], E: float, ey: float, density: float, friction: float,
               robot: Robot) -> str:
    """Why an object of these numbers would not behave as ``cls`` under ``robot`` ('' when it would).

    Estimates, with safety factors of two to four so that no object sits near a class boundary:
    rods are cantilevers bent by the arm's force and wrist torque; sheets are plates folded about their
    middle round a loop of about one strip of the chain model, whose crease the robot then presses (a foldable
    sheet must not yield even pressed; a plastic one must yield already in the loop); solids are pressed by the pad (contact pressure) and, as a
    whole, by the push's force over the part of their mean cross-section that carries it (the lab's load cone,
    :func:`.geometry.loaded_area`).
    """
    F, T = robot.arm_force, robot.wrist_torque
    sy = E * ey if ey > 0 else math.inf              # yield stress; no yield: elastic to the end
    if shape == "rod":
        d = s["diameter"]
        L = s["length"] * (1 - 2 * robot.grasp_inset)
        I = math.pi * d ** 4 / 64
        M = F * L + T                                 # the most the arm can put on the rod
        strain_bent = d * robot.bend_angle / (2 * L)  # outer-fibre strain bent into the commanded arc
        M_bend = E * I * robot.bend_angle / L         # moment needed to hold that arc elastically
        M_plastic = sy * d ** 3 / 6                   # fully plastic section
        if cls == "rigid":
            if F * L ** 3 / (3 * E * I) > 0.01 * L:
                return "the arm would bend it visibly"
            if M * (d / 2) / I > 0.5 * sy:
                return "the arm would yield it"
            return ""
        if cls == "bendable":
            if ey > 0 and strain_bent > 0.5 * ey:
                return "the bend would yield it"
            if M_bend > 0.25 * M:
                return "too stiff for the arm to bend"
            w = density * 9.81 * math.pi * d ** 2 / 4
            if E * I / (friction * w * s["length"] ** 3) < MIN_SPRING_BACK:
                return "too limp to spring back against friction"
            return ""
        if cls == "plastic":
            if ey <= 0 or strain_bent < 4 * ey:
                return "the bend would not yield it"
            if M_plastic > 0.25 * M:
                return "too strong for the arm to yield"
            return ""
        return f"a rod is not {cls}"
    if shape in ("sheet", "disc"):
        t = s["thickness"]
        w = s.get("width", s.get("diameter"))
        L = s.get("length", s.get("diameter"))
        I = w * t ** 3 / 12
        M = F * L / 2 + T
        # The fold lays one half over the other: the sheet turns round a loop whose radius is about one strip of
        # the lab's chain (L / 14: 1.5 cm for a 21 cm sheet). The robot then presses the crease, which can turn
        # one joint of the chain by up to half a turn: a bend of π over one strip.
        strip = L / robot.sheet_strips
        strain_crease = t / (2 * strip)
        strain_pressed = math.pi * t / (2 * strip)
        if cls == "rigid":
            if M / (E * I) * L / 2 > 0.03:
                return "the arm would fold it visibly"
            if 6 * M / (w * t ** 2) > 0.5 * sy:
                return "the arm would yield it"
            return ""
        if cls == "foldable":
            if ey > 0 and strain_pressed > 0.5 * ey:
                return "the pressed fold would crease it"
            if E * I / strip > 0.25 * M:
                return "too stiff for the arm to fold"
            return ""
        if cls == "plastic":
            if ey <= 0 or strain_crease < 3 * ey:
                return "the fold would not crease it"
            if sy * w * t ** 2 / 4 > 0.25 * M:
                return "too strong for the arm to crease"
            # recover stands the folded half up at fold_recover_to and lets go: the half's weight about the crease
            # must stay under half the moment at which the crease starts to yield, or the sheet falls flat again
            weight = density * _volume(shape, s) / 2 * 9.81 * (L / 4) * math.cos(robot.fold_recover_to)
            if weight > 0.5 * sy * w * t ** 2 / 6:
                return "too heavy to hold its crease when let go"
            return ""
        return f"a {shape} is not {cls}"
    h = _height(shape, s)
    area = _volume(shape, s) / h                      # mean cross-section
    pad = math.pi * robot.pad_radius ** 2
    P = robot.push_force
    # The chain solid's springs each carry the push over their loaded area (geometry._solid), smaller than the
    # section in a solid wider than the pad: its strain is the whole section's, times their mean area / loaded.
    loaded = [loaded_area(area, robot.pad_radius, d) for d in spring_depths(h, robot.solid_layers)]
    whole_strain = P / (E * area) * float(np.mean([area / a for a in loaded]))
    if cls == "rigid":
        if P / (E * pad) > 0.005:
            return "the push would dent it"
        if P / pad > 0.5 * sy:
            return "the push would yield it"
        return ""
    if cls == "compressible":
        if ey > 0:
            return "a compressible object springs back"
        if whole_strain < 0.25:
            return "too stiff for the push to compress it"
        return ""
    if cls == "plastic":
        if ey <= 0 or P / loaded[-1] < 3 * sy:
            return "the push would not yield it"
        return ""
    return f"a solid is not {cls}"


# --------------------------------------------------------------------------- drawing


def _span(v) -> tuple[float, float]:
    if isinstance(v, (list, tuple)):
        return float(v[0]), float(v[1])
    return float(v), float(v)


def _uniform(rng: np.random.Generator, v) -> float:
    lo, hi = _span(v)
    return lo if hi <= lo else float(rng.uniform(lo, hi))


def _loguniform(rng: np.random.Generator, v) -> float:
    lo, hi = _span(v)
    return lo if hi <= lo else float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _sig(x: float, digits: int = 4) -> float:
    return float(f"{x:.{digits}g}")


def _sizes(rng: np.random.Generator, shape: str, ranges: dict) -> dict[str, float]:
    s = {k: _sig(_loguniform(rng, ranges[k])) for k in SHAPE_SIZES[shape]}
    if shape == "sheet" and s["width"] > s["length"]:
        s["length"], s["width"] = s["width"], s["length"]
    if shape == "box" and s["y"] > s["x"]:
        s["x"], s["y"] = s["y"], s["x"]
    return s


def _geometry(shape: str, s: dict[str, float]) -> dict[str, Any]:
    if shape == "box":
        return {"shape": "box", "size": [s["x"], s["y"], s["z"]]}
    return {"shape": shape, **s}


@dataclass(frozen=True)
class Sampled:
    """One generated object: its file name, the spec document, its class, material and shape."""

    name: str
    document: dict[str, Any]
    cls: str
    material: str
    shape: str


def _draw_one(rng: np.random.Generator, name: str, mat_name: str, shape: str, robot: Robot,
              table: dict[str, Any]) -> Sampled | None:
    from .ranges import check_supported

    m = table["materials"][mat_name]
    ranges = {**table["sizes"].get(shape, {}), **(m["shapes"].get(shape) or {})}
    for _ in range(ATTEMPTS):
        s = _sizes(rng, shape, ranges)
        E = _sig(_loguniform(rng, m["young_modulus"]), 3)
        ey = _sig(_uniform(rng, m["yield_strain"]), 3)
        rho = _uniform(rng, m["density"])
        damping = _sig(_uniform(rng, m["damping"]), 3)
        poisson = _sig(_uniform(rng, m.get("poisson", 0.3)), 3)
        friction = _sig(float(rng.uniform(0.5, 1.0)), 2)
        if behaves_as(m["class"], shape, s, E, ey, rho, friction, robot):
            continue
        colour = m["colours"][int(rng.integers(len(m["colours"])))]
        doc = {
            "name": name,
            "description": f"{m['description']}, {shape} (generated)",
            "geometry": _geometry(shape, s),
            "appearance": {"rgba": [float(c) for c in colour], "specular": 0.1, "shininess": 0.1},
            "material": {"young_modulus": E, "damping": damping, "yield_strain": ey, "poisson": poisson,
                         "mass": _sig(rho * _volume(shape, s), 3), "friction": friction},
        }
        spec = parse_spec(doc, name, name)
        try:
            check_supported(spec)
        except ProbeplanError:
            continue
        return Sampled(name, doc, m["class"], mat_name, shape)
    return None


def sample_objects(n: int, seed: int, robot: Robot | None = None, table: str | Path | None = None) -> list[Sampled]:
    """``n`` objects, evenly over the classes and, within a class, over its materials and their shapes
    (from the bundled materials table, or the table file ``table``)."""
    if n < 1:
        raise ProbeplanError(f"--n must be at least 1, got {n}")
    robot = robot or Robot.from_world()
    data = materials_table(table)
    where = table or "materials.yaml"
    by_class = {c: sorted(k for k, m in data["materials"].items() if m["class"] == c) for c in CLASSES}
    empty = [c for c in CLASSES if not by_class[c]]
    if empty:
        raise ProbeplanError(f"{where}: no material of class {empty[0]!r}: a set has all five classes")
    counts = {c: n // len(CLASSES) + (1 if i < n % len(CLASSES) else 0) for i, c in enumerate(CLASSES)}
    root = np.random.SeedSequence([int(seed) & 0xFFFFFFFF, 0x5A3D])
    streams = dict(zip(CLASSES, (np.random.default_rng(s) for s in root.spawn(len(CLASSES)))))
    out: list[Sampled] = []
    index = 0
    for c in CLASSES:
        rng = streams[c]
        mats = [by_class[c][i] for i in rng.permutation(len(by_class[c]))]
        shape_turn = {k: int(rng.integers(len(data["materials"][k]["shapes"]))) for k in mats}
        made, slot = 0, 0
        while made < counts[c]:
            if slot >= counts[c] * len(mats) + len(mats):
                raise ProbeplanError(f"{where}: cannot draw {counts[c]} {c} objects "
                                     "(every size and value tried behaves as another class under this robot)")
            mat = mats[slot % len(mats)]
            shapes = list(data["materials"][mat]["shapes"])
            shape = shapes[shape_turn[mat] % len(shapes)]
            shape_turn[mat] += 1
            slot += 1
            got = _draw_one(rng, f"{index + 1:03d}_{mat}_{shape}", mat, shape, robot, data)
            if got is not None:
                out.append(got)
                index += 1
                made += 1
    return out


def spec_of(sampled: Sampled) -> ObjectSpec:
    return parse_spec(sampled.document, sampled.name, sampled.name)


def write_set(objects: list[Sampled], out: Path, seed: int, force: bool = False,
              table: str | Path | None = None) -> dict[str, Any]:
    """Write the spec files and ``truth.yaml`` under ``out``; return a summary (counts per class and material)."""
    from ..fileio import write_atomically

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ProbeplanError(f"--out {out}: not a directory")
    old = sorted(out.glob("*.yaml")) if out.is_dir() else []
    if old and not force:
        raise ProbeplanError(f"--out {out}: already holds spec files ({old[0].name}, ...); give --force to replace them")
    for p in old:
        p.unlink()
    for o in objects:
        text = f"# generated by probeplan lab sample (seed {seed}): {o.material}, {o.shape}\n"
        write_atomically(out / f"{o.name}.yaml", text + yaml.safe_dump(o.document, sort_keys=False, default_flow_style=None))
    per_class = {c: sum(o.cls == c for o in objects) for c in CLASSES}
    per_material: dict[str, int] = {}
    for o in objects:
        per_material[o.material] = per_material.get(o.material, 0) + 1
    truth = {"labels": {o.name: PREDICATE[o.cls] for o in objects},
             "generator": {"command": f"probeplan lab sample --n {len(objects)} --seed {seed}"
                                      + (f" --table {table}" if table is not None else ""), "seed": seed,
                           "count": len(objects), "per_class": per_class, "per_material": per_material}}
    header = ("# Ground truth of the generated objects in this directory, for scoring only (no prober reads it).\n"
              "# The class of each object was checked against the robot's strength when it was drawn.\n")
    write_atomically(out / "truth.yaml", header + yaml.safe_dump(truth, sort_keys=False))
    return truth["generator"]

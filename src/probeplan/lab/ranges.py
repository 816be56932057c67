"""The range of objects the simulated lab supports, and the refusal of a spec outside it.

Every spec inside these ranges probes without failure with the model that fits
it (docs/lab.md, "Supported range"). A spec outside them is refused before
anything is simulated, with one line naming the spec, the field and the range:
the simulator would otherwise run a model it was never shown to be faithful for
(a 1 m beam on a 70 cm station, a 10 Pa jelly, a 1 µm film).

Sizes are per geometry kind (rods; sheets and discs; solids); material values
are shared. Density is the spec's mass over the volume of its rest shape.
"""

from __future__ import annotations

import math

from .base import ProbeRefused
from .spec import ObjectSpec

#: (field, low, high, unit) per shape; a geometry field outside [low, high] is refused.
GEOMETRY_RANGE: dict[str, tuple[tuple[str, float, float, str], ...]] = {
    # a rod under 2 mm is under one pixel wide in the scene's top camera (about 2 mm per pixel at the table):
    # perception does not find a 1 mm wire at all
    "rod": (("length", 0.03, 0.40, "m"), ("diameter", 0.002, 0.03, "m")),
    "sheet": (("length", 0.03, 0.40, "m"), ("width", 0.02, 0.40, "m"), ("thickness", 1.0e-5, 0.02, "m")),
    "disc": (("diameter", 0.03, 0.40, "m"), ("thickness", 1.0e-5, 0.02, "m")),
    "box": (("size", 0.01, 0.20, "m"),),
    "cylinder": (("radius", 0.005, 0.10, "m"), ("height", 0.01, 0.20, "m")),
    "cone": (("radius", 0.005, 0.10, "m"), ("height", 0.01, 0.20, "m")),
    "sphere": (("radius", 0.005, 0.10, "m"),),
    "polyhedron": (("vertices", 0.01, 0.20, "m"),),
}
#: A rod is at least this many diameters long; a sheet or disc at most this fraction of its smaller side thick.
MIN_ROD_ASPECT = 5.0
MAX_SHEET_THICKNESS_RATIO = 0.2
#: (field, low, high, unit) of the material; young_modulus, yield_strain, damping and poisson only for deformables.
MATERIAL_RANGE = (
    ("young_modulus", 1.0e3, 2.5e11, "Pa"),
    ("yield_strain", 0.0, 0.05, ""),
    ("damping", 0.0, 0.2, "s"),
    ("poisson", 0.0, 0.49, ""),
    ("friction", 0.1, 2.0, ""),
)
DENSITY_RANGE = (5.0, 20000.0)
#: The robot is painted cyan. The lab's probe records say where the robot is in every capture (its own model
#: drawn into the cameras, ``ProbeRecord.robot_masks``), so an object may have any colour; only a record without
#: them makes the prober find the robot by its paint. The object generator still keeps its colours this many
#: degrees of hue from the paint (lit and shaded, a blue of hue 208-213° was masked out as the robot by paint).
ROBOT_HUE_CLEARANCE = 28.0
MIN_SATURATION_NEAR_ROBOT = 0.3


#: An elastic rod let go from the bend that snaps back more than its own radius per time step passes through the
#: table or whips off it in the simulation (nylon line, fibreglass rods and spring-steel wire under 3 mm all did
#: with the 2 ms step, at 7-120 m/s). Such a rod is simulated with a shorter step (:func:`timestep_for`), down to
#: the world's step divided by this; one that would need less is refused.
MAX_STEP_DIVISION = 8


#: A sheet or disc longer than this many of its sag lengths (:func:`sag_length`) is simulated as a flex when its
#: spec leaves the model to the lab. A chain strip is 1/14 of the sheet: past this, each strip is about 1.5 times
#: as long as the sheet can hold itself out, so the strips swing on their hinges like loose plates. Such chain
#: cloths fell onto themselves after recover and were decided plastic (35-40 cm cloths and towels of 0.2-1.2 mm,
#: 28-84 sag lengths, library/limp/), and the thinnest shook themselves apart; as flexes all were decided
#: foldable. Under it (the 32 cm napkin, 17) chains are right.
LIMP_SHEET_RATIO = 20.0


def sag_length(spec: ObjectSpec) -> float:
    """How far a sheet or disc can hold itself out under its own weight, m: (D / q)^(1/3), D = E t^3 / 12 its
    bending stiffness and q its weight per area (the elasto-gravity length; about 4 cm for kitchen foil, 1 cm
    for a thin cotton cloth). Infinite for anything else."""
    g, m = spec.geometry, spec.material
    if g.shape not in ("sheet", "disc") or m.rigid:
        return math.inf
    q = m.mass / volume(spec) * g.thickness * 9.81
    return (m.young_modulus * g.thickness ** 3 / 12 / q) ** (1 / 3)


def simulated_model(spec: ObjectSpec) -> str:
    """The material model the probing station simulates ``spec`` with: ``chain`` or ``flex``.

    A spec that names its model (``material.model: chain`` or ``flex``) gets it. Otherwise (``auto``, the
    default) every object is a chain, the faster model, except a sheet or disc too limp for the chain's
    strips (:data:`LIMP_SHEET_RATIO`), which is a flex.
    """
    m = spec.material
    if m.rigid:
        return "chain"
    if m.model != "auto":
        return m.model
    g = spec.geometry
    if g.shape in ("sheet", "disc"):
        length = g.length if g.shape == "sheet" else g.diameter
        if length > LIMP_SHEET_RATIO * sag_length(spec):
            return "flex"
    return "chain"


class UnsupportedSpec(ProbeRefused):
    """A spec outside the lab's supported range, or one whose model cannot be built: refused before simulating."""


def _fmt(v: float, unit: str) -> str:
    return f"{v:g} {unit}".strip()


def _refuse(spec: ObjectSpec, fld: str, value: float, lo: float, hi: float, unit: str) -> UnsupportedSpec:
    return UnsupportedSpec(f"{spec.source or spec.name}: field {fld!r} = {_fmt(value, unit)} is outside the lab's supported "
                           f"range {_fmt(lo, unit)} to {_fmt(hi, unit)} (docs/lab.md)")


def volume(spec: ObjectSpec) -> float:
    """Volume of the rest shape, m³."""
    g = spec.geometry
    if g.shape == "rod":
        return math.pi * g.diameter ** 2 / 4 * g.length
    if g.shape == "sheet":
        return g.length * g.width * g.thickness
    if g.shape == "disc":
        return math.pi * g.diameter ** 2 / 4 * g.thickness
    if g.shape == "box":
        return g.size[0] * g.size[1] * g.size[2]
    if g.shape == "cylinder":
        return math.pi * g.radius ** 2 * g.height
    if g.shape == "cone":
        return math.pi * g.radius ** 2 * g.height / 3
    if g.shape == "sphere":
        return 4 / 3 * math.pi * g.radius ** 3
    from .geometry import _slab_volume, solid_points

    return _slab_volume(solid_points(g), 0.0, g.extents()[2])


def check_supported(spec: ObjectSpec) -> None:
    """Raise :class:`UnsupportedSpec` when ``spec`` lies outside the supported range (see the module doc)."""
    g, m = spec.geometry, spec.material
    for fld, lo, hi, unit in GEOMETRY_RANGE[g.shape]:
        if fld == "size":
            values = [(f"geometry.size[{i}]", v) for i, v in enumerate(g.size)]
        elif fld == "vertices":
            values = [(f"geometry.vertices (extent {'xyz'[i]})", v) for i, v in enumerate(g.extents())]
        else:
            values = [(f"geometry.{fld}", getattr(g, fld))]
        for name, v in values:
            if not lo <= v <= hi:
                raise _refuse(spec, name, v, lo, hi, unit)
    if g.shape == "rod" and g.length < MIN_ROD_ASPECT * g.diameter:
        raise UnsupportedSpec(f"{spec.source or spec.name}: field 'geometry.length' = {g.length:g} m is under "
                              f"{MIN_ROD_ASPECT:g} diameters ({MIN_ROD_ASPECT * g.diameter:g} m); a shorter rod is a "
                              "solid (cylinder) in the lab's supported range (docs/lab.md)")
    if g.shape in ("sheet", "disc"):
        side = min(g.length, g.width) if g.shape == "sheet" else g.diameter
        if g.thickness > MAX_SHEET_THICKNESS_RATIO * side:
            raise UnsupportedSpec(f"{spec.source or spec.name}: field 'geometry.thickness' = {g.thickness:g} m is over "
                                  f"{MAX_SHEET_THICKNESS_RATIO:g} of the smaller side ({MAX_SHEET_THICKNESS_RATIO * side:g} m); "
                                  "a thicker plate is a solid (box or cylinder) in the lab's supported range (docs/lab.md)")
    for fld, lo, hi, unit in MATERIAL_RANGE:
        if m.rigid and fld != "friction":
            continue
        v = getattr(m, fld)
        if not lo <= v <= hi:
            raise _refuse(spec, f"material.{fld}", v, lo, hi, unit)
    if g.shape == "rod" and not m.rigid:
        _check_snap(spec)
    rho = m.mass / volume(spec)
    if not DENSITY_RANGE[0] <= rho <= DENSITY_RANGE[1]:
        raise UnsupportedSpec(f"{spec.source or spec.name}: field 'material.mass' = {m.mass:g} kg gives a density of "
                              f"{rho:.4g} kg/m^3, outside the lab's supported range {DENSITY_RANGE[0]:g} to "
                              f"{DENSITY_RANGE[1]:g} kg/m^3 (docs/lab.md)")


def _hue_saturation(rgb) -> tuple[float, float]:
    import colorsys

    h, sat, _ = colorsys.rgb_to_hsv(*(min(max(float(c), 0.0), 1.0) for c in rgb[:3]))
    return h * 360.0, sat


def robot_hue() -> float:
    """The hue of the robot's paint (``world.yaml``: ``end_effector.rgba``), degrees."""
    from .world import world_config

    return _hue_saturation(world_config()["end_effector"]["rgba"])[0]


def colour_too_close_to_robot(rgba) -> bool:
    """Whether an object of this colour would be taken for the robot by its paint (saturated, hue near it)."""
    h, sat = _hue_saturation(rgba)
    gap = abs((h - robot_hue() + 180.0) % 360.0 - 180.0)
    return sat >= MIN_SATURATION_NEAR_ROBOT and gap <= ROBOT_HUE_CLEARANCE


def snap_speed(spec: ObjectSpec, cfg: dict | None = None) -> float:
    """How fast an elastic rod let go from the bend snaps back, m/s (0 for anything that does not).

    The bend turns the rod by the bend angle and recover undoes part of it; the rod is let go still bent by
    theta. Bent uniformly it stores U = E I theta^2 / (2 L) and snaps back at about v = sqrt(2 U / m). A rod
    that yields in the bend keeps most of the bend and stores far less, and one too stiff for the arm to bend
    barely deflects: neither snaps.
    """
    from .world import world_config

    g, m = spec.geometry, spec.material
    if g.shape != "rod" or m.rigid:
        return 0.0
    cfg = cfg or world_config()
    bend = cfg["actions"]["bend"]
    theta = math.radians(float(bend["angle"])) * (1 - float(bend["recover_fraction"]))
    total = math.radians(float(bend["angle"]))
    if m.yield_strain > 0 and g.diameter * total / (2 * g.length) > m.yield_strain:
        return 0.0
    inertia = math.pi * g.diameter ** 4 / 64
    arm = cfg["end_effector"]["moving"]
    if m.young_modulus * inertia * total / g.length > float(arm["max_force"]) * g.length + float(arm["max_torque"]):
        return 0.0
    return theta * math.sqrt(m.young_modulus * inertia / (m.mass * g.length))


def timestep_for(spec: ObjectSpec, cfg: dict | None = None) -> float:
    """The time step the lab simulates ``spec`` with: the world's, or shorter for a rod that snaps back fast,
    so that it moves at most its radius per step (never shorter than the world's / MAX_STEP_DIVISION)."""
    from .world import world_config

    cfg = cfg or world_config()
    dt = float(cfg["simulation"]["timestep"])
    v = snap_speed(spec, cfg)
    if v <= 0.0:
        return dt
    return max(min(dt, spec.geometry.diameter / 2 / v), dt / MAX_STEP_DIVISION)


def _check_snap(spec: ObjectSpec) -> None:
    """Refuse an elastic rod that snaps back faster than even the shortest time step can follow."""
    from .world import world_config

    cfg = world_config()
    dt = float(cfg["simulation"]["timestep"]) / MAX_STEP_DIVISION
    g, m = spec.geometry, spec.material
    v = snap_speed(spec, cfg)
    v_max = g.diameter / 2 / dt
    if v > v_max:
        e_max = m.young_modulus * (v_max / v) ** 2
        raise UnsupportedSpec(f"{spec.source or spec.name}: field 'material.young_modulus' = {m.young_modulus:g} Pa makes this "
                              f"{g.diameter * 1000:g} mm elastic rod snap back at {v:.1f} m/s when let go, more than its "
                              f"radius per {dt * 1000:g} ms step; the lab's supported range for it is 1000 Pa to "
                              f"{e_max:.3g} Pa (docs/lab.md)")

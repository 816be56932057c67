"""Object specification files: what an object is made of, as data.

A spec file is YAML with four top-level fields (the schema is described in
``docs/lab.md``)::

    name: paper_05                      # optional; defaults to the file name
    description: white foam cylinder    # optional, free text
    geometry:   {shape: cylinder, radius: 0.035, height: 0.07}
    appearance: {rgba: [0.93, 0.93, 0.90, 1.0]}
    material:   {young_modulus: 6.0e3, damping: 0.05, yield_strain: 0, mass: 0.01}

The simulator builds each object's bodies, joints and stiffnesses from these
numbers alone; no code path looks at an object's name. Validation happens on
load, and every problem is reported as one :class:`ProbeplanError` line that
names the file and the offending field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from ..model import Dimension, ProbeplanError
from ..fileio import load_yaml

#: Shape kind → (required size fields, optional size fields).
SHAPE_FIELDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "rod": (("length", "diameter"), ()),
    "sheet": (("length", "width", "thickness"), ()),
    "disc": (("diameter", "thickness"), ()),
    "box": (("size",), ()),
    "cylinder": (("radius", "height"), ()),
    "sphere": (("radius",), ()),
    "cone": (("radius", "height"), ()),
    "polyhedron": (("vertices",), ()),
}

#: How many extents matter for each shape kind: this decides the probing action the CLI picks for ``auto``.
SHAPE_DIMENSION: dict[str, Dimension] = {
    "rod": Dimension.D1,
    "sheet": Dimension.D2,
    "disc": Dimension.D2,
    "box": Dimension.D3,
    "cylinder": Dimension.D3,
    "sphere": Dimension.D3,
    "cone": Dimension.D3,
    "polyhedron": Dimension.D3,
}

TOP_FIELDS = {"name", "description", "geometry", "appearance", "material"}
APPEARANCE_FIELDS = {"rgba", "specular", "shininess", "reflectance"}
RIGID_FIELDS = {"rigid", "mass", "friction"}
DEFORMABLE_FIELDS = {"young_modulus", "damping", "yield_strain", "mass", "friction", "poisson", "model"}
#: How a deformable object is simulated when probed: rigid pieces joined by springs (the default), or a flex.
MATERIAL_MODELS = ("auto", "chain", "flex")
#: Shapes the flex model builds (2D shells and solids); the others stay with the chain model.
FLEX_SHAPES = ("sheet", "disc", "box", "cylinder", "cone", "sphere")


@dataclass(frozen=True)
class Geometry:
    """The rest shape of an object, in metres, with its bottom on the table and its centre at the origin."""

    shape: str
    length: float = 0.0
    width: float = 0.0
    thickness: float = 0.0
    diameter: float = 0.0
    radius: float = 0.0
    height: float = 0.0
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vertices: tuple[tuple[float, float, float], ...] = ()

    @property
    def dimension(self) -> Dimension:
        return SHAPE_DIMENSION[self.shape]

    def extents(self) -> tuple[float, float, float]:
        """Full size along the object's own x, y, z axes (x is the long axis for rods and sheets)."""
        s = self.shape
        if s == "rod":
            return (self.length, self.diameter, self.diameter)
        if s == "sheet":
            return (self.length, self.width, self.thickness)
        if s == "disc":
            return (self.diameter, self.diameter, self.thickness)
        if s == "box":
            return self.size
        if s in ("cylinder", "cone"):
            return (2 * self.radius, 2 * self.radius, self.height)
        if s == "sphere":
            return (2 * self.radius,) * 3
        xs, ys, zs = zip(*self.vertices)
        return (max(xs) - min(xs), max(ys) - min(ys), max(zs) - min(zs))

    def centred_vertices(self) -> tuple[tuple[float, float, float], ...]:
        """Polyhedron vertices shifted so the footprint is centred on the origin and the bottom is at z = 0."""
        xs, ys, zs = zip(*self.vertices)
        cx, cy, z0 = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2, min(zs)
        return tuple((x - cx, y - cy, z - z0) for x, y, z in self.vertices)


@dataclass(frozen=True)
class Appearance:
    rgba: tuple[float, float, float, float]
    specular: float = 0.3
    shininess: float = 0.3
    reflectance: float = 0.0


@dataclass(frozen=True)
class Material:
    """Rigid, or a linear elastic solid with optional ideal plasticity.

    ``young_modulus`` in pascals; ``damping`` in seconds (Rayleigh: damping =
    damping × stiffness); ``yield_strain`` is dimensionless and 0 means
    purely elastic. ``mass`` in kilograms.
    """

    mass: float
    rigid: bool = False
    young_modulus: float = 0.0
    damping: float = 0.0
    yield_strain: float = 0.0
    friction: float = 0.8
    poisson: float = 0.3
    model: str = "auto"       # auto | chain | flex: how the probing station simulates a deformable object
                              # (auto: the lab picks the model that fits it, ranges.simulated_model)


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    geometry: Geometry
    appearance: Appearance
    material: Material
    description: str = ""
    source: str = ""  # the file it came from, for messages

    @property
    def dimension(self) -> Dimension:
        return self.geometry.dimension


# --------------------------------------------------------------------------- parsing


def _err(where: str, msg: str) -> ProbeplanError:
    return ProbeplanError(f"{where}: {msg}")


def _number(where: str, fld: str, value: Any, *, positive: bool = True, allow_zero: bool = False) -> float:
    if isinstance(value, str):
        # YAML 1.1 reads exponents without a sign (``3.0e5``) as text; accept them as numbers.
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _err(where, f"field {fld!r} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise _err(where, f"field {fld!r} must be finite, got {value!r}")
    if positive and (v < 0 or (v == 0 and not allow_zero)):
        raise _err(where, f"field {fld!r} must be {'non-negative' if allow_zero else 'positive'}, got {value!r}")
    return v


def _mapping(where: str, fld: str, value: Any) -> dict:
    if value is None:
        raise _err(where, f"missing field {fld!r}")
    if not isinstance(value, dict):
        raise _err(where, f"field {fld!r} must be a mapping, got {type(value).__name__}")
    return value


def _unknown(where: str, section: str, data: dict, allowed: set[str]) -> None:
    extra = sorted(set(data) - allowed)
    if extra:
        raise _err(where, f"unknown field {section}{extra[0]!r} (allowed: {', '.join(sorted(allowed))})")


def _geometry(where: str, data: dict) -> Geometry:
    shape = data.get("shape")
    if shape is None:
        raise _err(where, "missing field 'geometry.shape'")
    if shape not in SHAPE_FIELDS:
        raise _err(where, f"unknown shape {shape!r} in 'geometry.shape' (known: {', '.join(SHAPE_FIELDS)})")
    required, optional = SHAPE_FIELDS[shape]
    _unknown(where, "geometry.", data, {"shape", *required, *optional})
    kw: dict[str, Any] = {"shape": shape}
    for fld in required:
        if fld not in data:
            raise _err(where, f"missing field 'geometry.{fld}' (a {shape} needs {', '.join(required)})")
        v = data[fld]
        if fld == "size":
            if not isinstance(v, (list, tuple)) or len(v) != 3:
                raise _err(where, f"field 'geometry.size' must be three numbers [x, y, z], got {v!r}")
            kw["size"] = tuple(_number(where, f"geometry.size[{i}]", x) for i, x in enumerate(v))
        elif fld == "vertices":
            if not isinstance(v, (list, tuple)) or len(v) < 4:
                raise _err(where, "field 'geometry.vertices' must list at least four [x, y, z] points")
            pts = []
            for i, p in enumerate(v):
                if not isinstance(p, (list, tuple)) or len(p) != 3:
                    raise _err(where, f"field 'geometry.vertices[{i}]' must be [x, y, z], got {p!r}")
                pts.append(tuple(_number(where, f"geometry.vertices[{i}]", c, positive=False) for c in p))
            kw["vertices"] = tuple(pts)
        else:
            kw[fld] = _number(where, f"geometry.{fld}", v)
    geom = Geometry(**kw)
    ext = geom.extents()
    if min(ext) <= 0:
        raise _err(where, "field 'geometry.vertices' spans no volume")
    if max(ext) > 0.6:
        raise _err(where, f"geometry is {max(ext):.2f} m long; table-top objects must be under 0.6 m")
    return geom


def _appearance(where: str, data: dict) -> Appearance:
    _unknown(where, "appearance.", data, APPEARANCE_FIELDS)
    rgba = data.get("rgba")
    if rgba is None:
        raise _err(where, "missing field 'appearance.rgba'")
    if not isinstance(rgba, (list, tuple)) or len(rgba) != 4:
        raise _err(where, f"field 'appearance.rgba' must be four numbers in [0, 1], got {rgba!r}")
    vals = tuple(_number(where, "appearance.rgba", c, allow_zero=True) for c in rgba)
    if any(c > 1 for c in vals) or vals[3] == 0:
        raise _err(where, f"field 'appearance.rgba' values must lie in [0, 1] with alpha > 0, got {list(rgba)!r}")
    kw = {k: _number(where, f"appearance.{k}", data[k], allow_zero=True) for k in ("specular", "shininess", "reflectance") if k in data}
    return Appearance(vals, **kw)  # type: ignore[arg-type]


def _material(where: str, data: dict) -> Material:
    if "mass" not in data:
        raise _err(where, "missing field 'material.mass'")
    mass = _number(where, "material.mass", data["mass"])
    friction = _number(where, "material.friction", data.get("friction", 0.8))
    if data.get("rigid") is True:
        if "model" in data:
            raise _err(where, "field 'material.model' applies to deformable materials; a rigid object is one body")
        _unknown(where, "material.", data, RIGID_FIELDS)
        return Material(mass=mass, rigid=True, friction=friction)
    if "rigid" in data and data["rigid"] is not False:
        raise _err(where, f"field 'material.rigid' must be true or false, got {data['rigid']!r}")
    _unknown(where, "material.", data, DEFORMABLE_FIELDS | {"rigid"})
    if "young_modulus" not in data:
        raise _err(where, "missing field 'material.young_modulus' (or set 'material.rigid: true')")
    poisson = _number(where, "material.poisson", data.get("poisson", 0.3), allow_zero=True)
    if poisson >= 0.5:
        raise _err(where, f"field 'material.poisson' must be below 0.5, got {poisson}")
    model = data.get("model", "auto")
    if model not in MATERIAL_MODELS:
        raise _err(where, f"unknown material model {model!r} in 'material.model' (known: {', '.join(MATERIAL_MODELS)})")
    return Material(
        mass=mass,
        young_modulus=_number(where, "material.young_modulus", data["young_modulus"]),
        damping=_number(where, "material.damping", data.get("damping", 0.0), allow_zero=True),
        yield_strain=_number(where, "material.yield_strain", data.get("yield_strain", 0.0), allow_zero=True),
        friction=friction,
        poisson=poisson,
        model=model,
    )


def parse_spec(data: Any, where: str, default_name: str) -> ObjectSpec:
    """Validate a loaded YAML document and turn it into an :class:`ObjectSpec`."""
    if not isinstance(data, dict):
        raise _err(where, "a spec file must be a YAML mapping with geometry, appearance and material")
    _unknown(where, "", data, TOP_FIELDS)
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise _err(where, f"field 'name' must be a non-empty string, got {name!r}")
    if "material" not in data:
        raise _err(where, "missing field 'material'")
    geometry = _geometry(where, _mapping(where, "geometry", data.get("geometry")))
    appearance = _appearance(where, _mapping(where, "appearance", data.get("appearance")))
    material = _material(where, _mapping(where, "material", data.get("material")))
    if material.model == "flex" and geometry.shape not in FLEX_SHAPES:
        raise _err(where, f"'material.model: flex' cannot build a {geometry.shape} (flex shapes: {', '.join(FLEX_SHAPES)}); "
                          "use the chain model")
    return ObjectSpec(
        name=name,
        geometry=geometry,
        appearance=appearance,
        material=material,
        description=str(data.get("description", "")),
        source=where,
    )


def read_yaml(path: Path | str, what: str):
    """The YAML content of ``path``; a missing file or bad YAML is one clear error naming ``what`` it was."""
    path = Path(path)
    if not path.is_file():
        raise ProbeplanError(f"{what} not found: {path}")
    return load_yaml(path.read_text(), str(path))


def load_spec_file(path: Path | str) -> ObjectSpec:
    path = Path(path)
    return parse_spec(read_yaml(path, "spec file"), str(path), path.stem)


# --------------------------------------------------------------------------- the bundled library


def library_dir() -> Path:
    return Path(str(resources.files("probeplan.lab").joinpath("library")))


@lru_cache
def library_names() -> tuple[str, ...]:
    """Names of the bundled spec files (their file stems), sorted."""
    return tuple(sorted(p.stem for p in library_dir().glob("*.yaml")))


@lru_cache
def _library_spec(name: str) -> ObjectSpec:
    return load_spec_file(library_dir() / f"{name}.yaml")


def is_spec_path(ref: str) -> bool:
    """Whether an object reference names a spec file rather than a library or paper object name."""
    return ref.endswith((".yaml", ".yml")) or "/" in ref


def resolve_spec(ref: str) -> ObjectSpec:
    """A spec by library name (``paper_05``), by unambiguous paper object name (``black_1D_line``) or by path."""
    ref = str(ref).strip()
    if ref in library_names():
        return _library_spec(ref)
    if is_spec_path(ref):
        return load_spec_file(ref)
    from ..dataset import lookalikes, paper_objects

    matches = sorted({o.spec for o in paper_objects() + lookalikes() if o.name == ref})
    if len(matches) == 1:
        return _library_spec(matches[0])
    if len(matches) > 1:
        raise ProbeplanError(f"object name {ref!r} is ambiguous: it names {', '.join(matches)}; give the spec name")
    raise ProbeplanError(f"unknown object {ref!r}: not a bundled spec ({', '.join(library_names())}), "
                         "a paper object name, or a .yaml path")

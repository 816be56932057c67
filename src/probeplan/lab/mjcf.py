"""MJCF text for the lab's two worlds: the scene on the table and the probing station.

Everything here is generated from data: ``world.yaml`` for the surroundings and
the object specs (through :mod:`.geometry`) for the objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model import ProbeplanError
from .flex import FlexModel
from .geometry import GeomPart, ObjectModel
from .spec import ObjectSpec
from .world import CameraPose, LightPose


def compile_model(xml: str, what: str):
    """MJCF text → a MuJoCo model; a model MuJoCo refuses is one clear error naming ``what``."""
    import mujoco

    from . import physics_log

    physics_log.install()           # MuJoCo's warnings go to the run's log and report, not to MUJOCO_LOG.TXT
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as e:
        raise ProbeplanError(f"cannot build the {what}: {str(e).splitlines()[0]}") from None


#: Render groups: the background image is rendered with the object group switched off.
GROUP_ENV, GROUP_ROBOT, GROUP_OBJECT, GROUP_HIDDEN = 0, 2, 3, 5
#: Collision bits: objects collide with the table, each other and the pushing pad; grasping fingers with nothing.
OBJ_CONTYPE, OBJ_CONAFFINITY = 1, 3
PAD_CONTYPE = 2
#: Contact time constant: stiff enough that light pieces carrying large loads (a foam layer under the pad) do not
#: sink into the table; the discrete integrator keeps such stiff contacts stable.
CONTACT_SOLREF = "0.004 1"
#: Flex contacts: the flex's vertices or nodes are light, and MuJoCo's soft contacts scale with the mass they move,
#: so a near-rigid impedance keeps a pad pressing with arm-sized force from sinking into a soft flex.
FLEX_SOLIMP = "0.95 0.99 0.001"
#: Contacts of an object at the probing station. MuJoCo's default impedance (0.9 rising to 0.95 over 1 mm) lets a
#: contact sink by about (1 - d) · a · timeconst², where a is the load over the mass it moves: a 30 g oak sphere
#: pressed by the pad's 22 N sank 1.3 mm into the table and the pad 1.7 mm into it, which the push read as a 8 %
#: indentation of a rigid ball. Near-rigid impedance (0.99 past 1 mm, as for flex contacts) cuts that fivefold.
STATION_SOLIMP = "0.99 0.999 0.001"
#: A grasp is a weld; the objects' pieces are light, so it needs a short time constant to carry arm-sized loads.
GRASP_SOLREF = "0.002 1"


def f(*vals) -> str:
    """Numbers as MJCF text."""
    flat = []
    for v in vals:
        flat.extend(np.ravel(v).tolist() if isinstance(v, (list, tuple, np.ndarray)) else [v])
    return " ".join(f"{float(x):.6g}" for x in flat)


@dataclass
class Xml:
    """MJCF fragments collected while building a model."""

    assets: list[str] = field(default_factory=list)
    bodies: list[str] = field(default_factory=list)
    contact: list[str] = field(default_factory=list)
    equality: list[str] = field(default_factory=list)
    actuators: list[str] = field(default_factory=list)


def _header(name: str, width: int, height: int, timestep: float, ambient: float, shadow: int = 1024,
            samples: int = 0) -> str:
    return f"""<mujoco model="{name}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep}" integrator="discrete" solver="Newton" iterations="60" cone="elliptic"/>
  <visual>
    <global offwidth="{width}" offheight="{height}"/>
    <quality shadowsize="{shadow}" offsamples="{samples}"/>
    <headlight ambient="{f(ambient, ambient, ambient)}" diffuse="0.15 0.15 0.15" specular="0 0 0"/>
    <map znear="0.01" zfar="20"/>
  </visual>
"""


def _environment(x: Xml, table: dict, cams: dict[str, CameraPose], lights: list[LightPose], table_rgba, friction) -> None:
    sx, sy = table["size"]
    h, th = table["height"], table["thickness"]
    x.assets.append('<texture name="floor_tex" type="2d" builtin="checker" rgb1="0.30 0.30 0.32" rgb2="0.26 0.26 0.28" width="256" height="256"/>')
    x.assets.append('<material name="floor_mat" texture="floor_tex" texrepeat="6 6" specular="0"/>')
    x.assets.append(f'<material name="table_mat" rgba="{f(table_rgba)}" specular="0.05" shininess="0.1"/>')
    x.bodies.append('<geom name="floor" type="plane" size="4 4 0.1" material="floor_mat" contype="0" conaffinity="0"/>')
    x.bodies.append(f'<geom name="table" type="box" pos="0 0 {h - th / 2:.6g}" size="{f(sx / 2, sy / 2, th / 2)}" '
                    f'material="table_mat" friction="{friction} 0.005 0.0001" contype="1" conaffinity="1" group="{GROUP_ENV}" '
                    f'solref="{CONTACT_SOLREF}"/>')
    for lx, ly in ((sx / 2 - 0.04, sy / 2 - 0.04), (-sx / 2 + 0.04, sy / 2 - 0.04),
                   (sx / 2 - 0.04, -sy / 2 + 0.04), (-sx / 2 + 0.04, -sy / 2 + 0.04)):
        x.bodies.append(f'<geom type="box" pos="{f(lx, ly, (h - th) / 2)}" size="{f(0.025, 0.025, (h - th) / 2)}" '
                        f'rgba="0.35 0.30 0.28 1" contype="0" conaffinity="0"/>')
    for i, li in enumerate(lights):
        x.bodies.append(f'<light name="light{i}" type="spot" pos="{f(li.pos)}" dir="{f(li.dir)}" cutoff="70" exponent="1" '
                        f'diffuse="{f(li.diffuse, li.diffuse, li.diffuse)}" specular="0.2 0.2 0.2" '
                        f'castshadow="{str(li.castshadow).lower()}"/>')
    for name, c in cams.items():
        x.bodies.append(f'<camera name="{name}" pos="{f(c.pos)}" xyaxes="{c.xyaxes()}" fovy="{c.fovy:.6g}"/>')


def _bin(x: Xml, cfg: dict, table_h: float) -> None:
    cx, cy = cfg["center"]
    sx, sy, sz = cfg["size"]
    w = cfg["wall"]
    rgba = f(cfg["rgba"])
    # the floor reaches down into the table top (hidden there), so a thin sheet pressed onto it by the objects above
    # cannot be pushed through it; the walls and floor contact as stiffly as the table does
    sink = 0.03
    parts = [((0, 0, (w - sink) / 2), (sx / 2, sy / 2, (w + sink) / 2)),
             ((sx / 2 - w / 2, 0, sz / 2), (w / 2, sy / 2, sz / 2)), ((-sx / 2 + w / 2, 0, sz / 2), (w / 2, sy / 2, sz / 2)),
             ((0, sy / 2 - w / 2, sz / 2), (sx / 2, w / 2, sz / 2)), ((0, -sy / 2 + w / 2, sz / 2), (sx / 2, w / 2, sz / 2))]
    geoms = "".join(f'<geom type="box" pos="{f(p)}" size="{f(s)}" rgba="{rgba}" group="{GROUP_ENV}" '
                    f'solref="{CONTACT_SOLREF}"/>' for p, s in parts)
    x.bodies.append(f'<body name="bin" pos="{f(cx, cy, table_h)}">{geoms}</body>')


def _geom_xml(g: GeomPart, name: str, mesh_name: str, mat: str, mass: float, friction: float, solimp: str = "") -> str:
    col = f'contype="{OBJ_CONTYPE}" conaffinity="{OBJ_CONAFFINITY}"' if g.role != "visual" else 'contype="0" conaffinity="0"'
    group = GROUP_HIDDEN if g.role == "collision" else GROUP_OBJECT
    common = (f'name="{name}" material="{mat}" mass="{mass:.6g}" friction="{friction:.6g} 0.005 0.0001" '
              f'{col} group="{group}" condim="4" solref="{CONTACT_SOLREF}"' + (f' solimp="{solimp}" solmix="1000"' if solimp else ""))
    if g.type == "mesh":
        return f'<geom type="mesh" mesh="{mesh_name}" pos="{f(g.pos)}" {common}/>'
    if g.fromto is not None:
        return f'<geom type="{g.type}" size="{f(g.size)}" fromto="{f(g.fromto)}" {common}/>'
    return f'<geom type="{g.type}" size="{f(g.size)}" pos="{f(g.pos)}" {common}/>'


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def add_object(x: Xml, spec: ObjectSpec, model: ObjectModel, prefix: str, pos, yaw: float, free: bool,
               solimp: str = "") -> list[str]:
    """Add an object's bodies (a nested chain) and return their names, first to last.

    ``solimp`` (optional) sets the impedance of the object's contacts (MuJoCo's default when empty)."""
    mat = f"{prefix}_mat"
    a = spec.appearance
    x.assets.append(f'<material name="{mat}" rgba="{f(a.rgba)}" specular="{a.specular:.6g}" '
                    f'shininess="{a.shininess:.6g}" reflectance="{a.reflectance:.6g}"/>')
    names = [f"{prefix}_b{i}" for i in range(len(model.bodies))]
    opening, closing = [], []
    parent_pos = np.zeros(3)
    for i, body in enumerate(model.bodies):
        geoms = []
        massive = [g for g in body.geoms if g.role != "collision"]
        for k, g in enumerate(body.geoms):
            mesh = f"{prefix}_m{i}_{k}"
            if g.type == "mesh":
                x.assets.append(f'<mesh name="{mesh}" vertex="{f(g.vertices)}"/>')
            gmass = body.mass / len(massive) if g.role != "collision" else 0.0
            geoms.append(_geom_xml(g, f"{prefix}_g{i}_{k}", mesh, mat, gmass, spec.material.friction, solimp))
        bpos = np.array(body.pos, float)
        if i == 0:
            attrs = f'pos="{f(np.asarray(pos) + _rotz(yaw) @ bpos)}" quat="{f(yaw_quat(yaw))}"'
        else:
            attrs = f'pos="{f(bpos - parent_pos)}"'
        joint = ""
        if i == 0 and free:
            joint = f'<freejoint name="{prefix}_free"/>'
        elif body.joint is not None:
            j = body.joint
            rng = f' range="{f(j.range)}"' if j.range else ""
            sy = f' springyield="{j.springyield:.6g}"' if j.springyield > 0 else ""
            joint = (f'<joint name="{prefix}_j{i}" type="{j.type}" axis="{f(j.axis)}" pos="{f(j.pos)}" '
                     f'stiffness="{j.stiffness:.6g}" damping="{j.damping:.6g}"{sy}{rng} armature="1e-6"/>')
        opening.append(f'<body name="{names[i]}" {attrs}>{joint}{"".join(geoms)}')
        closing.append("</body>")
        parent_pos = bpos
    x.bodies.append("".join(opening) + "".join(reversed(closing)))
    # MuJoCo never lets a body collide with its parent; a chain without self-collision excludes every other
    # pair, one with it the pairs that would touch at rest (ObjectModel.exclude_within).
    reach = len(names) if not model.self_collide else model.exclude_within
    for i in range(len(names)):
        for j in range(i + 2, min(len(names), i + reach + 1)):
            x.contact.append(f'<exclude body1="{names[i]}" body2="{names[j]}"/>')
    return names


def add_flex_object(x: Xml, spec: ObjectSpec, model: FlexModel, prefix: str, pos, yaw: float) -> list[str]:
    """Add a flex object as one flexcomp placed and turned like the object; return the names of its bodies.

    flexcomp makes a body with three slides for every vertex (shells) or lattice node (solids); those
    bodies carry all the object's motion, so there is no root body and no free joint.
    """
    mat = f"{prefix}_mat"
    a = spec.appearance
    x.assets.append(f'<material name="{mat}" rgba="{f(a.rgba)}" specular="{a.specular:.6g}" '
                    f'shininess="{a.shininess:.6g}" reflectance="{a.reflectance:.6g}"/>')
    shape = ""
    if model.kind == "grid":
        shape = f'type="grid" count="{" ".join(str(c) for c in model.count)}" spacing="{f(model.spacing)}"'
    elif model.kind == "direct":
        shape = f'type="direct" point="{f(model.points)}" element="{" ".join(str(int(i)) for i in np.ravel(model.elements))}"'
    else:
        mesh = f"{prefix}_surface"
        x.assets.append(f'<mesh name="{mesh}" vertex="{f(model.points)}" '
                        f'face="{" ".join(str(int(i)) for i in np.ravel(model.elements))}"/>')
        shape = f'type="mesh" mesh="{mesh}" origin="{f(model.origin)}"'
    flexpos = (0.0, 0.0, 0.0) if model.kind in ("direct", "mesh") else model.origin
    dof = f' dof="{model.dof}"' if model.dof != "full" else ""
    cells = f' cellcount="{" ".join(str(c) for c in model.cellcount)}"' if model.dof != "full" else ""
    elastic = f'young="{model.young:.6g}" poisson="{model.poisson:.6g}" damping="{model.damping:.6g}"'
    if model.dim == 2:
        elastic += f' thickness="{model.thickness:.6g}" elastic2d="both"'
    if model.yield_strain > 0:
        elastic += f' yield="{model.yield_strain:.6g}"'
    fric = spec.material.friction
    place = np.asarray(pos, float) + _rotz(yaw) @ np.asarray(flexpos, float)
    x.bodies.append(
        f'<flexcomp name="{prefix}" {shape} dim="{model.dim}" pos="{f(place)}" quat="{f(yaw_quat(yaw))}" radius="{model.radius:.6g}" '
        f'mass="{model.mass:.6g}" material="{mat}" group="{GROUP_OBJECT}" flatskin="{str(model.flatskin).lower()}"{dof}{cells}>'
        f'<contact contype="{OBJ_CONTYPE}" conaffinity="{OBJ_CONAFFINITY}" condim="{model.condim}" '
        f'friction="{fric:.6g} 0.005 0.0001" solref="{CONTACT_SOLREF}" solimp="{FLEX_SOLIMP}" margin="{model.margin:.6g}" selfcollide="{model.selfcollide}"/>'
        f'<elasticity {elastic}/>'
        f'</flexcomp>')
    return model.body_names(prefix)


def _rotz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _assemble(name: str, x: Xml, width: int, height: int, timestep: float, ambient: float) -> str:
    parts = [_header(name, width, height, timestep, ambient)]
    parts.append("  <asset>\n    " + "\n    ".join(x.assets) + "\n  </asset>\n")
    parts.append("  <worldbody>\n    " + "\n    ".join(x.bodies) + "\n  </worldbody>\n")
    if x.contact:
        parts.append("  <contact>" + "".join(x.contact) + "</contact>\n")
    if x.equality:
        parts.append("  <equality>" + "".join(x.equality) + "</equality>\n")
    if x.actuators:
        parts.append("  <actuator>" + "".join(x.actuators) + "</actuator>\n")
    parts.append("</mujoco>\n")
    return "".join(parts)


@dataclass
class Placed:
    spec: ObjectSpec
    model: ObjectModel
    position: tuple[float, float]
    yaw: float


def scene_xml(cfg: dict, placed: list[Placed], cams: dict[str, CameraPose], lights: list[LightPose]) -> str:
    """The table with the bin and the objects at rest (static bodies: nothing moves in a scene capture)."""
    x = Xml()
    t = cfg["table"]
    _environment(x, t, cams, lights, t["rgba"], t["friction"])
    _bin(x, cfg["bin"], t["height"])
    for i, p in enumerate(placed):
        add_object(x, p.spec, p.model, f"obj{i}", (p.position[0], p.position[1], t["height"]), p.yaw, free=False)
    img = cfg["image"]
    return _assemble("scene", x, img["width"], img["height"], cfg["simulation"]["timestep"], cfg["ambient"])


# --------------------------------------------------------------------------- the probing station

EE_JOINTS = ("x", "y", "z", "yaw", "pitch")


def _end_effector(x: Xml, name: str, home, cfg: dict, pad_collides: bool, role: str, side_grasp: bool = False) -> None:
    ee = cfg["end_effector"]
    rgba, wrist = f(ee["rgba"]), f(ee["wrist_rgba"])
    r = ee["pad_radius"]
    pad_col = f'contype="{PAD_CONTYPE}" conaffinity="0"' if pad_collides else 'contype="0" conaffinity="0"'
    axes = {"x": ("slide", "1 0 0"), "y": ("slide", "0 1 0"), "z": ("slide", "0 0 1"),
            "yaw": ("hinge", "0 0 1"), "pitch": ("hinge", "0 -1 0")}
    # light joint damping: the servos' own damping does the work, and the wrists must turn fast
    joints = "".join(f'<joint name="{name}_{j}" type="{axes[j][0]}" axis="{axes[j][1]}" '
                     f'damping="{2 if axes[j][0] == "slide" else 0.05}" armature="0.01"/>' for j in EE_JOINTS)
    nocol = f'contype="0" conaffinity="0" group="{GROUP_ROBOT}"'
    pad_geom = (f'<geom name="{name}_pad" type="cylinder" pos="0 0 0.004" size="{f(r, 0.004)}" rgba="{rgba}" {pad_col} '
                f'group="{GROUP_ROBOT}" mass="0.05"/>')
    if side_grasp:
        # fingers pinch the edge from the side, the wrist points away from the object along +x
        geoms = pad_geom.replace('pos="0 0 0.004"', 'pos="0.03 0 0.02"') + (
            f'<geom type="box" pos="0.016 0 0.005" size="0.016 0.012 0.002" rgba="{rgba}" {nocol} mass="0.02"/>'
            f'<geom type="box" pos="0.016 0 -0.005" size="0.016 0.012 0.002" rgba="{rgba}" {nocol} mass="0.02"/>'
            f'<geom type="box" pos="0.038 0 0" size="0.008 0.02 0.014" rgba="{rgba}" {nocol} mass="0.1"/>'
            f'<geom type="cylinder" fromto="0.046 0 0 0.19 0 0" size="0.012" rgba="{wrist}" {nocol} mass="0.2"/>')
    else:
        geoms = pad_geom + (
            f'<geom type="box" pos="0 0.011 0.02" size="0.006 0.003 0.016" rgba="{rgba}" {nocol} mass="0.02"/>'
            f'<geom type="box" pos="0 -0.011 0.02" size="0.006 0.003 0.016" rgba="{rgba}" {nocol} mass="0.02"/>'
            f'<geom type="box" pos="0 0 0.042" size="0.014 0.02 0.008" rgba="{rgba}" {nocol} mass="0.1"/>'
            f'<geom type="cylinder" pos="0 0 0.12" size="0.012 0.07" rgba="{wrist}" {nocol} mass="0.2"/>')
    x.bodies.append(f'<body name="{name}" pos="{f(home)}" gravcomp="1">{joints}{geoms}</body>')
    for j in EE_JOINTS:
        rot = j in ("yaw", "pitch")
        kp = ee["kp_rot"] if rot else ee["kp"]
        lim = ee[role]["max_torque"] if rot else ee[role]["max_force"]
        x.actuators.append(f'<position name="{name}_{j}_act" joint="{name}_{j}" kp="{kp:.6g}" dampratio="{ee["damping_ratio"]}" '
                           f'forcerange="{f(-lim, lim)}"/>')


def station_xml(cfg: dict, spec: ObjectSpec, model: ObjectModel | FlexModel, cams: dict[str, CameraPose], lights: list[LightPose],
                homes: dict[str, np.ndarray], grasp_bodies: dict[str, int], pad: bool,
                roles: dict[str, str], side_grasp: tuple[str, ...] = (), place=((0.0, 0.0), 0.0)) -> tuple[str, list[str]]:
    """The station with one object (free on the table, long side along x) and two end effectors."""
    x = Xml()
    st = cfg["station"]
    t = dict(st["table"])
    _environment(x, t, cams, lights, cfg["table"]["rgba"], cfg["table"]["friction"])
    (dx, dy), yaw = place
    if isinstance(model, FlexModel):
        names = add_flex_object(x, spec, model, "obj", (dx, dy, t["height"]), yaw)
    else:
        names = add_object(x, spec, model, "obj", (dx, dy, t["height"]), yaw, free=True, solimp=STATION_SOLIMP)
    for ee, home in homes.items():
        _end_effector(x, ee, home, cfg, pad_collides=pad and ee == "ee_a", role=roles[ee], side_grasp=ee in side_grasp)
    if isinstance(model, FlexModel):
        # A flex grasp connects the gripper to each flex body its fingers close on; which ones is decided
        # when the gripper closes (see probing), so every body gets an inactive connection here.
        for ee in grasp_bodies:
            for k, body in enumerate(names):
                x.equality.append(f'<connect name="grasp_{ee}_{k}" body1="{ee}" body2="{body}" anchor="0 0 0" '
                                  f'active="false" solref="{GRASP_SOLREF}" solimp="0.99 0.9999 0.001"/>')
    else:
        for ee, body in grasp_bodies.items():
            x.equality.append(f'<weld name="grasp_{ee}" body1="{ee}" body2="{names[body]}" active="false" solref="{GRASP_SOLREF}" solimp="0.99 0.9999 0.001"/>')
    img = cfg["image"]
    return _assemble("station", x, img["width"], img["height"], cfg["simulation"]["timestep"], cfg["ambient"]), names

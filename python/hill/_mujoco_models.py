"""MJCF of planar arms with MuJoCo ``<muscle>`` actuators, for tests, examples and benchmarks.

``planar_arms_xml(n_muscles)`` returns ``ceil(n_muscles / 6)`` two-link arms side by side
(shoulder and elbow hinges about +z, gravity off by default, no contacts), each with up to
six muscles on spatial tendons that wrap over cylinders at the joints: a shoulder flexor
and extensor, an elbow flexor and extensor, and a biarticular flexor and extensor (the
classic six-muscle planar arm). Attachment points vary a little from arm to arm. The
muscles are ``<muscle>`` elements whose control range comes from a default class; their
``lengthrange`` is computed by MuJoCo's compiler (``lengthrange="compiler"``, slow for many
muscles) or written into the MJCF from the tendon lengths on a grid of joint angles
(``lengthrange="sampled"``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["planar_arms_xml"]

# (name, joints spanned, side): side +1 flexes (pulls towards +y), -1 extends.
_SLOTS = (
    ("shoulder_flexor", ("shoulder",), 1),
    ("shoulder_extensor", ("shoulder",), -1),
    ("elbow_flexor", ("elbow",), 1),
    ("elbow_extensor", ("elbow",), -1),
    ("biarticular_flexor", ("shoulder", "elbow"), 1),
    ("biarticular_extensor", ("shoulder", "elbow"), -1),
)
# Peak force (N) per slot.
_FORCE = (800.0, 800.0, 600.0, 600.0, 400.0, 400.0)


def _f(x: float) -> str:
    return f"{x:.6g}"


class _Muscle(NamedTuple):
    """One muscle's sites per body (world, upper arm, forearm) and its spatial tendon."""

    world: list[str]
    upper: list[str]
    fore: list[str]
    tendon: str


def _site(name: str, x: float, y: float) -> str:
    return f'<site name="{name}" pos="{_f(x)} {_f(y)} 0"/>'


def _muscle(arm: int, slot: int, scale: float) -> _Muscle:
    """The sites and tendon of muscle `slot` of arm `arm` (attachments scaled by `scale`)."""
    name, joints, side = _SLOTS[slot]
    tag, y = f"a{arm}_{name}", side * 0.03 * scale
    wrap = "flex" if side > 0 else "ext"
    m = _Muscle([], [], [], "")
    path = []
    if joints[0] == "shoulder":
        m.world.append(_site(f"{tag}_origin", -0.08 * scale, y))
        path += [
            f'<site site="{tag}_origin"/>',
            f'<geom geom="a{arm}_shoulder_wrap" sidesite="a{arm}_shoulder_{wrap}"/>',
        ]
    if joints == ("shoulder",):
        m.upper.append(_site(f"{tag}_insertion", 0.12 * scale, 0.5 * y))
    else:
        # An elbow muscle starts on the upper arm; a biarticular one passes a via point there.
        point = "origin" if joints[0] == "elbow" else "via"
        m.upper.append(_site(f"{tag}_{point}", 0.15 * scale, 0.6 * y))
        path += [f'<site site="{tag}_{point}"/>', f'<geom geom="a{arm}_elbow_wrap" sidesite="a{arm}_elbow_{wrap}"/>']
        # Flexors insert on the forearm, extensors behind the elbow (the olecranon).
        x = 0.09 * scale if side > 0 else -0.02 * scale
        m.fore.append(_site(f"{tag}_insertion", x, 0.4 * y))
    path.append(f'<site site="{tag}_insertion"/>')
    return m._replace(tendon=f'<spatial name="{tag}" width="0.003">' + "".join(path) + "</spatial>")


def planar_arms_xml(
    n_muscles: int = 6,
    *,
    timestep: float = 1e-3,
    integrator: str = "Euler",
    gravity: bool = False,
    lengthrange: str = "compiler",
) -> str:
    """Return the MJCF of planar two-link arms with MuJoCo muscles.

    ``ceil(n_muscles / 6)`` arms side by side, each with up to six ``<muscle>`` actuators
    on wrapping spatial tendons (see the module docstring); ``qpos`` holds (shoulder,
    elbow) per arm (rad).

    Parameters
    ----------
    n_muscles : int, default 6
        The number of muscles (>= 1).
    timestep : float, default 1e-3
        MuJoCo's time step (s).
    integrator : str, default "Euler"
        MuJoCo's integrator name.
    gravity : bool, default False
        Gravity along -y (9.81 m/s^2) if true, none otherwise.
    lengthrange : {"compiler", "sampled"}, default "compiler"
        ``"compiler"``: MuJoCo's compiler computes each muscle's ``lengthrange`` (slow for
        many muscles); ``"sampled"``: written into the MJCF from the tendon lengths over a
        grid of joint angles.

    Returns
    -------
    str
        The MJCF text, for ``mujoco.MjModel.from_xml_string`` or ``hill.mujoco.convert``.

    Raises
    ------
    ValueError
        ``n_muscles < 1`` or an unknown ``lengthrange``.

    Examples
    --------
    >>> import mujoco, hill.mujoco
    >>> model = mujoco.MjModel.from_xml_string(hill.mujoco.planar_arms_xml(8, lengthrange="sampled"))
    >>> model.nu, model.nq                            # two arms: 6 + 2 muscles, 2 joints each
    (8, 4)
    """
    if n_muscles < 1:
        raise ValueError(f"n_muscles = {n_muscles}: must be >= 1")
    if lengthrange not in ("compiler", "sampled"):
        raise ValueError(f"lengthrange = {lengthrange!r}: must be 'compiler' or 'sampled'")
    xml = _arms(n_muscles, timestep, integrator, gravity)
    return xml if lengthrange == "compiler" else _with_sampled_lengthranges(xml)


def _with_sampled_lengthranges(xml: str) -> str:
    """Write each muscle's lengthrange: the extremes of its tendon length over a grid of
    the joint ranges (every arm's joints take the same grid values at once)."""
    import mujoco  # type: ignore[import-untyped,import-not-found,unused-ignore]
    import numpy as np

    bare = xml.replace("<default>", '<compiler><lengthrange mode="none"/></compiler>\n  <default>', 1)
    model = mujoco.MjModel.from_xml_string(bare)
    data = mujoco.MjData(model)
    shoulder, elbow = model.jnt_range[0], model.jnt_range[1]
    lo, hi = np.full(model.ntendon, np.inf), np.full(model.ntendon, -np.inf)
    for a in np.linspace(shoulder[0], shoulder[1], 25):
        for b in np.linspace(elbow[0], elbow[1], 25):
            data.qpos[0::2], data.qpos[1::2] = a, b
            mujoco.mj_kinematics(model, data)
            mujoco.mj_tendon(model, data)
            lo, hi = np.minimum(lo, data.ten_length), np.maximum(hi, data.ten_length)
    for i in range(model.nu):
        name = model.actuator(i).name
        t = int(model.actuator_trnid[i, 0])
        xml = xml.replace(
            f'<muscle name="{name}" ', f'<muscle name="{name}" lengthrange="{float(lo[t])!r} {float(hi[t])!r}" ', 1
        )
    return xml


def _arms(n_muscles: int, timestep: float, integrator: str, gravity: bool) -> str:
    """The MJCF of `planar_arms_xml` without lengthranges."""
    n_arms = math.ceil(n_muscles / 6)
    bodies, tendons, actuators = [], [], []
    for arm in range(n_arms):
        scale = 1.0 + 0.1 * math.sin(1.7 * arm)
        world, upper, fore = [], [], []
        for slot in range(6):
            k = arm * 6 + slot
            if k >= n_muscles:
                break
            m = _muscle(arm, slot, scale)
            world += m.world
            upper += m.upper
            fore += m.fore
            tendons.append(m.tendon)
            name = _SLOTS[slot][0]
            actuators.append(
                f'<muscle name="a{arm}_{name}" tendon="a{arm}_{name}" class="muscle" '
                f'force="{_f(_FORCE[slot] * scale)}"/>'
            )
        y0 = 0.6 * arm
        bodies.append(
            f"""    <body name="a{arm}_base" pos="0 {_f(y0)} 0">
      <geom name="a{arm}_shoulder_wrap" type="cylinder" size="0.02 0.01" contype="0" conaffinity="0"/>
      <site name="a{arm}_shoulder_flex" pos="0 0.04 0"/>
      <site name="a{arm}_shoulder_ext" pos="0 -0.04 0"/>
      {" ".join(world)}
      <body name="a{arm}_upper">
        <joint name="a{arm}_shoulder" type="hinge" axis="0 0 1" range="-30 90" damping="0.05"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1.5" contype="0" conaffinity="0"/>
        <geom name="a{arm}_elbow_wrap" type="cylinder" pos="0.3 0 0" size="0.018 0.01" contype="0" conaffinity="0"/>
        <site name="a{arm}_elbow_flex" pos="0.3 0.04 0"/>
        <site name="a{arm}_elbow_ext" pos="0.3 -0.04 0"/>
        {" ".join(upper)}
        <body name="a{arm}_fore" pos="0.3 0 0">
          <joint name="a{arm}_elbow" type="hinge" axis="0 0 1" range="0 130" damping="0.05"/>
          <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.018" mass="1" contype="0" conaffinity="0"/>
          {" ".join(fore)}
        </body>
      </body>
    </body>"""
        )
    g = "0 -9.81 0" if gravity else "0 0 0"
    return f"""<mujoco model="planar arms, {n_muscles} muscles">
  <option timestep="{timestep!r}" integrator="{integrator}" gravity="{g}"/>
  <default>
    <default class="muscle">
      <muscle ctrllimited="true" ctrlrange="0 1" range="0.6 1.3"/>
    </default>
  </default>
  <worldbody>
{chr(10).join(bodies)}
  </worldbody>
  <tendon>
    {chr(10).join("    " + t for t in tendons)}
  </tendon>
  <actuator>
    {chr(10).join("    " + a for a in actuators)}
  </actuator>
</mujoco>
"""

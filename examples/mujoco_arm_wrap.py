"""
MuJoCo muscles against Haeufle muscles on a wrapping arm
========================================================

A musculoskeletal-style arm in MuJoCo: its built-in <muscle> actuators against Haeufle
muscles (hill.mujoco) on the same model, with the triceps path wrapping over a cylinder
at the elbow.

Usage: ``python examples/mujoco_arm_wrap.py [OUTPUT_DIR]``
(needs: ``pip install "hill-muscle[mujoco,plot]"``)

The model: a fixed upper arm hanging along -z, a forearm (1.2 kg) on an elbow hinge
about y, gravity on, light joint damping. Biceps from the shoulder to the forearm
(straight); triceps from the upper arm's back over a cylinder around the elbow axis to
the olecranon. Model A keeps MuJoCo's <muscle> actuators (rigid tendon, activation
dynamics). Model B replaces each by a gain-1 bias-free <general> actuator driven by a
Haeufle muscle whose parameters come from model A's actuator by
hill.mujoco.params_from_muscle_actuator (F_max = force, l_CEopt = L0 and
l_SEE0 = tendon length from MuJoCo's range and lengthrange, DeltaF_SEE0 = 0.4 F_max,
the rest the 2014 preset), with first-order activation (tau = 10 ms, close to MuJoCo's
activation time constant). Both get the same stimulation for 1 s: biceps 0.6 then 0.1
after 0.5 s, triceps 0.05 then 0.5. Writes mujoco_arm_wrap.png (elbow angle, tendon
forces) and prints the parameter mapping.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import hill  # noqa: E402
import hill.mujoco  # noqa: E402

BODY = """
  <option timestep="5e-4" integrator="RK4" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="upper_arm" pos="0 0 0">
      <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.03" contype="0" conaffinity="0"/>
      <site name="shoulder" pos="0.02 0 -0.02"/>
      <site name="triceps_origin" pos="-0.03 0 -0.08"/>
      <geom name="elbow_wrap" type="cylinder" pos="0 0 -0.3" euler="90 0 0" size="0.022 0.03"
            contype="0" conaffinity="0"/>
      <site name="elbow_side" pos="-0.06 0 -0.3"/>
      <body name="forearm" pos="0 0 -0.3">
        <joint name="elbow" type="hinge" axis="0 -1 0" range="0 150" limited="true" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0 0.27 0 0" size="0.025" mass="1.2" contype="0" conaffinity="0"/>
        <site name="biceps_insertion" pos="0.04 0 0.01"/>
        <site name="olecranon" pos="-0.02 0 -0.01"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="biceps"><site site="shoulder"/><site site="biceps_insertion"/></spatial>
    <spatial name="triceps">
      <site site="triceps_origin"/><geom geom="elbow_wrap" sidesite="elbow_side"/><site site="olecranon"/>
    </spatial>
  </tendon>
"""
MUSCLES = """
  <actuator>
    <muscle name="biceps" tendon="biceps" force="600"/>
    <muscle name="triceps" tendon="triceps" force="800"/>
  </actuator>
"""
GENERAL = """
  <actuator>
    <general name="biceps" tendon="biceps" gainprm="1" biastype="none" ctrllimited="false"/>
    <general name="triceps" tendon="triceps" gainprm="1" biastype="none" ctrllimited="false"/>
  </actuator>
"""


def xml(actuators: str) -> str:
    return f'<mujoco model="arm with wrapping">{BODY}{actuators}</mujoco>'


def stimulation(t: float) -> dict[str, float]:
    return {"biceps": 0.6, "triceps": 0.05} if t < 0.5 else {"biceps": 0.1, "triceps": 0.5}


def run_mujoco_muscles(t_end: float) -> tuple[mujoco.MjModel, dict[str, np.ndarray]]:
    model = mujoco.MjModel.from_xml_string(xml(MUSCLES))
    data = mujoco.MjData(model)
    data.qpos[0] = math.radians(30)
    mujoco.mj_forward(model, data)
    n = round(t_end / model.opt.timestep)
    out = {k: np.empty(n) for k in ("t", "phi", "biceps", "triceps")}
    for k in range(n):
        u = stimulation(data.time)
        data.ctrl[:] = [u["biceps"], u["triceps"]]
        mujoco.mj_step(model, data)
        out["t"][k], out["phi"][k] = data.time, math.degrees(data.qpos[0])
        out["biceps"][k], out["triceps"][k] = -data.actuator_force[0], -data.actuator_force[1]
    return model, out


def run_hill(muscle_model: mujoco.MjModel, t_end: float) -> dict[str, np.ndarray]:
    model = mujoco.MjModel.from_xml_string(xml(GENERAL))
    data = mujoco.MjData(model)
    params = {n: hill.mujoco.params_from_muscle_actuator(muscle_model, n) for n in ("biceps", "triceps")}
    for n, p in params.items():
        d = p.to_dict()
        print(f"{n}: F_max = {d['F_max']:.1f} N, l_CEopt = {d['l_CEopt']:.4f} m, l_SEE0 = {d['l_SEE0']:.4f} m")
    muscles = hill.mujoco.MuscleSet(model, params, activation="first-order", tau_act=0.01)
    data.qpos[0] = math.radians(30)
    muscles.reset(data, q=stimulation(0.0))
    n = round(t_end / model.opt.timestep)
    out = {k: np.empty(n) for k in ("t", "phi", "biceps", "triceps")}
    for k in range(n):
        muscles.step(data, q=stimulation(data.time))
        out["t"][k], out["phi"][k] = data.time, math.degrees(data.qpos[0])
        out["biceps"][k], out["triceps"][k] = muscles.f_mtc
    return out


def main() -> None:
    out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out_dir.mkdir(parents=True, exist_ok=True)
    muscle_model, mj = run_mujoco_muscles(1.0)
    hl = run_hill(muscle_model, 1.0)
    print(f"elbow angle at 0.5 s / 1 s: MuJoCo muscle {mj['phi'][len(mj['t']) // 2 - 1]:.1f} / {mj['phi'][-1]:.1f} deg, "
          f"Haeufle {hl['phi'][len(hl['t']) // 2 - 1]:.1f} / {hl['phi'][-1]:.1f} deg")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(mj["t"], mj["phi"], label="MuJoCo <muscle>")
    a1.plot(hl["t"], hl["phi"], label="Haeufle (hill.mujoco)")
    a1.set_ylabel("elbow angle (deg)")
    a1.legend()
    for name, style in (("biceps", "-"), ("triceps", "--")):
        a2.plot(mj["t"], mj[name], style, color="C0", label=f"{name}, MuJoCo")
        a2.plot(hl["t"], hl[name], style, color="C1", label=f"{name}, Haeufle")
    a2.set_ylabel("tendon force (N)")
    a2.set_xlabel("t (s)")
    a2.legend(fontsize="small")
    fig.tight_layout()
    path = out_dir / "mujoco_arm_wrap.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

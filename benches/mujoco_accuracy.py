"""Joint-angle accuracy of the six-muscle planar arm at MuJoCo's own Euler steps, with hill
muscles (hill.mujoco.convert) and, for scale, with MuJoCo's own rigid-tendon muscles.

Usage: python benches/mujoco_accuracy.py [--quick] [--substeps 1]

The model is ``planar_arms_xml(6, gravity=True)``: one two-link arm moving in a vertical
plane (gravity 9.81 m/s² along -y, so the flexors hold the arm up), six muscles (shoulder,
elbow and biarticular flexor and extensor). It runs three ways: converted with
``activation="none"`` (the control is the activity q), converted with
``activation="first-order"`` (the control is the excitation, MuJoCo's activation
dynamics), and unconverted (MuJoCo's own muscles). The control is piecewise constant
(`PATTERN`): flex (flexors high, extensors low), relax (the flexors drop to near q_0 while
gravity and the extensors stretch them: the hard case), co-contract (all moderate).

Each way runs with MuJoCo's Euler integrator at dt = 5, 2, 1, 0.5, 0.1 ms and is compared
with its own small-step limit, the same compiled model under RK4 at `REFERENCE` (10 µs);
RK4 at twice that step and Euler at that step show how far the limit itself is converged. Reported per dt:
max |joint angle − reference| over the run (degrees, shoulder and elbow), the observed
order between successive steps (log of the error ratio over log of the step ratio), and
the hill actuators' `limits` bits seen (hill.mujoco.state after every step; 0 = none).
``--substeps n`` runs the plugin with n bank sub-steps per MuJoCo step (the same at every
dt, the reference included).
``--quick`` drops 0.5 ms and 0.1 ms and uses a 20 µs reference. Not a test (the
test is python/tests/test_mujoco_accuracy.py); the numbers do not depend on the machine.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import mujoco
import numpy as np
from mujoco import rollout

import hill.mujoco as hm

# (duration in s, control per muscle in the model's order: shoulder flexor, shoulder
# extensor, elbow flexor, elbow extensor, biarticular flexor, biarticular extensor).
# Strong enough to lift the arm by some 50° (shoulder) and 45° (elbow) against gravity,
# not so strong that the joints reach their limits (shoulder -30..90°, elbow 0..130°).
FLEX = (0.2, 0.05, 0.2, 0.05, 0.2, 0.05)
RELAX = (0.005, 0.15, 0.005, 0.15, 0.005, 0.15)
CO_CONTRACT = (0.25, 0.25, 0.25, 0.25, 0.25, 0.25)
PATTERN = ((0.4, FLEX), (0.4, RELAX), (0.4, CO_CONTRACT))
# Start pose (shoulder, elbow) in rad, at rest.
QPOS0 = (math.radians(20.0), math.radians(60.0))
STEPS = (5e-3, 2e-3, 1e-3, 5e-4, 1e-4)
REFERENCE = 1e-5
WAYS = ("none", "first-order", "native")


def arm_model(way: str, substeps: int = 1) -> Any:
    """The compiled arm: converted with activation `way` (the plugin's bank taking
    `substeps` sub-steps per MuJoCo step), or MuJoCo's own muscles."""
    xml = hm.planar_arms_xml(6, gravity=True)
    if way == "native":
        return mujoco.MjModel.from_xml_string(xml)
    spec = hm.convert(xml, activation=way)
    for plugin in spec.plugins:
        plugin.config = {**plugin.config, "substeps": str(substeps)}
    return spec.compile()


def controls(dt: float) -> np.ndarray:
    """The control of every step of length `dt` (rows: steps), from `PATTERN`."""
    rows = []
    for duration, u in PATTERN:
        n = round(duration / dt)
        if abs(n * dt - duration) > 1e-9 * duration:
            raise ValueError(f"dt = {dt} s does not divide the segment length {duration} s")
        rows.append(np.tile(u, (n, 1)))
    return np.concatenate(rows)


def _start(model: Any, data: Any, dt: float, integrator: int) -> None:
    model.opt.timestep = dt
    model.opt.integrator = integrator
    mujoco.mj_resetData(model, data)
    data.qpos[:] = QPOS0


def euler_run(model: Any, dt: float) -> tuple[np.ndarray, int]:
    """qpos after every Euler step of `dt` (rows) and the OR of the hill `limits` bits seen."""
    data = mujoco.MjData(model)
    _start(model, data, dt, mujoco.mjtIntegrator.mjINT_EULER)
    u = controls(dt)
    qpos, limits = np.empty((len(u), model.nq)), 0
    hill_actuators = model.nplugin > 0
    for k, row in enumerate(u):
        data.ctrl[:] = row
        mujoco.mj_step(model, data)
        qpos[k] = data.qpos
        if hill_actuators:
            limits |= int(np.bitwise_or.reduce(hm.state(model, data)["limits"]))
    return qpos, limits


def rollout_run(model: Any, dt: float, integrator: int = mujoco.mjtIntegrator.mjINT_RK4) -> np.ndarray:
    """qpos after every step of `dt` (rows) with `integrator`, by mujoco.rollout (one thread)."""
    data = mujoco.MjData(model)
    _start(model, data, dt, integrator)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    states, _ = rollout.rollout(model, data, state0[None], controls(dt)[None])
    qpos_at = 1 + np.arange(model.nq)  # FULLPHYSICS: time, qpos, qvel, act, ...
    return states[0][:, qpos_at]


def max_error_deg(qpos: np.ndarray, dt: float, reference: np.ndarray, dt_ref: float) -> np.ndarray:
    """max over the run of |qpos − reference| per joint (degrees), at the times of `qpos`."""
    r = round(dt / dt_ref)
    at = r * np.arange(1, len(qpos) + 1) - 1
    return np.degrees(np.max(np.abs(qpos - reference[at]), axis=0))


def accuracy(way: str, steps: tuple[float, ...], dt_ref: float, substeps: int = 1) -> dict[str, Any]:
    """Errors of `way` at `steps` against its RK4 limit at `dt_ref`, and how far RK4 at
    2 `dt_ref` and Euler at `dt_ref` are from that limit."""
    model = arm_model(way, substeps)
    reference = rollout_run(model, dt_ref)
    coarse = rollout_run(model, 2 * dt_ref)
    euler = rollout_run(model, dt_ref, mujoco.mjtIntegrator.mjINT_EULER)
    runs = [(dt, *euler_run(model, dt)) for dt in steps]
    return {
        "errors": [max_error_deg(q, dt, reference, dt_ref) for dt, q, _ in runs],
        "limits": [lim for _, _, lim in runs],
        "rk4_2dt": max_error_deg(coarse, 2 * dt_ref, reference, dt_ref),
        "euler_dt": max_error_deg(euler, dt_ref, reference, dt_ref),
        "reference": reference,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="dt = 5, 2, 1 ms against a 20 µs reference")
    parser.add_argument("--substeps", type=int, default=1, help="plugin sub-steps per MuJoCo step (1-64)")
    args = parser.parse_args()
    steps, dt_ref = (STEPS[:3], 2e-5) if args.quick else (STEPS, REFERENCE)
    print(f"MuJoCo {mujoco.__version__}; 6-muscle planar arm, gravity -9.81 m/s² in the plane; "
          f"{sum(d for d, _ in PATTERN):g} s flex / relax / co-contract")  # fmt: skip
    print(f"reference: the same model under RK4 at {dt_ref * 1e6:g} µs; errors = max |angle - reference| in degrees")
    for way in WAYS:
        start = time.perf_counter()
        r = accuracy(way, steps, dt_ref, args.substeps)
        label = "MuJoCo's own muscles (rigid tendon)" if way == "native" else f"hill muscles, activation={way!r}"
        label += "" if way == "native" or args.substeps == 1 else f", substeps={args.substeps}"
        print(f"\n== {label}  ({time.perf_counter() - start:.0f} s)")
        checks = ((f"RK4 at {2 * dt_ref * 1e6:g} µs", r["rk4_2dt"]), (f"Euler at {dt_ref * 1e6:g} µs", r["euler_dt"]))
        for name, e in checks:
            print(f"   {name} vs the reference: shoulder {e[0]:.2e}, elbow {e[1]:.2e} deg")
        ref = np.degrees(r["reference"])
        print(f"   reference range: shoulder {ref[:, 0].min():.1f}..{ref[:, 0].max():.1f} deg, "
              f"elbow {ref[:, 1].min():.1f}..{ref[:, 1].max():.1f} deg")  # fmt: skip
        print(f"   {'dt (ms)':>8} {'shoulder':>10} {'elbow':>10} {'order':>6} {'limits':>6}")
        previous = None
        for dt, e, lim in zip(steps, r["errors"], r["limits"], strict=True):
            worst = float(e.max())
            order = "" if previous is None else f"{math.log(previous[1] / worst) / math.log(previous[0] / dt):.2f}"
            limits = "-" if way == "native" else str(lim)
            print(f"   {dt * 1e3:>8g} {e[0]:>10.4f} {e[1]:>10.4f} {order:>6} {limits:>6}")
            previous = (dt, worst)


if __name__ == "__main__":
    main()

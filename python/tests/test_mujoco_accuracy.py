"""Joint-angle accuracy of the six-muscle planar arm with hill muscles at MuJoCo's own Euler
steps (the scenario of benches/mujoco_accuracy.py, activation "none").

The arm (``planar_arms_xml(6, gravity=True)``: gravity in the plane of motion) runs a
1.2 s flex / relax / co-contract pattern at Euler dt = 5, 2, 1, 0.5, 0.1 ms; the reference
is the same compiled model under RK4 at 10 µs, whose change from RK4 at 20 µs bounds its
own error. The tests assert what the model does, with margins: first-order convergence
for dt <= 1 ms, no safeguard (``limits``) at dt <= 1 ms, nothing failing at 5 ms. The
goals "within 1° at 2 ms, within 0.1° at 0.1 ms, first order from 5 ms" do not hold on
this arm (about 20° at 2 ms and 0.76° at 0.1 ms; with 8 bank sub-steps per engine step
the 2 ms error falls to 3.7° and the 0.1 ms one to 0.025°, so the bank's one step per
engine step dominates); they are strict xfails, which fail the run once the goals hold.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
import hill.mujoco as hm  # noqa: E402

FLEX = (0.2, 0.05) * 3  # (flexor, extensor) of the shoulder, elbow and biarticular pairs
RELAX = (0.005, 0.15) * 3  # the flexors drop to near q_0 while gravity stretches them
CO_CONTRACT = (0.25,) * 6
PATTERN = ((0.4, FLEX), (0.4, RELAX), (0.4, CO_CONTRACT))
QPOS0 = (math.radians(20.0), math.radians(60.0))
STEPS = (5e-3, 2e-3, 1e-3, 5e-4, 1e-4)
REFERENCE = 1e-5


def _controls(dt: float) -> np.ndarray:
    return np.concatenate([np.tile(u, (round(duration / dt), 1)) for duration, u in PATTERN])


def _start(model: Any, dt: float, integrator: int) -> Any:
    model.opt.timestep, model.opt.integrator = dt, integrator
    data = mujoco.MjData(model)
    data.qpos[:] = QPOS0
    return data


def _rollout(model: Any, dt: float, integrator: int) -> np.ndarray:
    """qpos after every step (rows), by mujoco.rollout."""
    from mujoco import rollout

    data = _start(model, dt, integrator)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    states, _ = rollout.rollout(model, data, state0[None], _controls(dt)[None])
    return states[0][:, 1 : 1 + model.nq]  # FULLPHYSICS: time, qpos, ...


def _euler(model: Any, dt: float) -> tuple[np.ndarray, int]:
    """qpos after every Euler step (rows) and the OR of every hill actuator's limits bits."""
    data = _start(model, dt, mujoco.mjtIntegrator.mjINT_EULER)
    u = _controls(dt)
    qpos, limits = np.empty((len(u), model.nq)), 0
    for k, row in enumerate(u):
        data.ctrl[:] = row
        mujoco.mj_step(model, data)
        qpos[k] = data.qpos
        limits |= int(np.bitwise_or.reduce(hm.state(model, data)["limits"]))
    return qpos, limits


def _arm(substeps: int = 1) -> Any:
    spec = hm.convert(hm.planar_arms_xml(6, gravity=True), activation="none")
    for plugin in spec.plugins:
        plugin.config = {**plugin.config, "substeps": str(substeps)}
    return spec.compile()


def _max_error_deg(qpos: np.ndarray, dt: float, reference: np.ndarray, dt_ref: float) -> float:
    """max |qpos - reference| over the run and both joints (degrees)."""
    at = round(dt / dt_ref) * np.arange(1, len(qpos) + 1) - 1
    return float(np.degrees(np.max(np.abs(qpos - reference[at]))))


@pytest.fixture(scope="module")
def runs() -> dict[str, Any]:
    model = _arm()
    reference = _rollout(model, REFERENCE, mujoco.mjtIntegrator.mjINT_RK4)
    coarse = _rollout(model, 2 * REFERENCE, mujoco.mjtIntegrator.mjINT_RK4)
    change = _max_error_deg(coarse, 2 * REFERENCE, reference, REFERENCE)
    out: dict[str, Any] = {"reference": reference, "change": change}
    for dt in STEPS:
        qpos, limits = _euler(model, dt)
        out[dt] = {"qpos": qpos, "limits": limits, "error": _max_error_deg(qpos, dt, reference, REFERENCE)}
    print("\nmax |angle - reference| (deg):", {f"{dt * 1e3:g} ms": round(out[dt]["error"], 4) for dt in STEPS})
    # The same arm with 8 bank sub-steps per engine step, against the same continuous limit.
    sub = _arm(substeps=8)
    out["substeps=8"] = {
        dt: _max_error_deg(_rollout(sub, dt, mujoco.mjtIntegrator.mjINT_EULER), dt, reference, REFERENCE)
        for dt in (2e-3, 1e-4)
    }
    print("with substeps=8:", {f"{dt * 1e3:g} ms": round(e, 4) for dt, e in out["substeps=8"].items()})
    return out


def test_the_reference_is_converged_far_below_the_errors(runs: dict[str, Any]) -> None:
    # Converging at least linearly, the reference is no farther from the limit than it moved
    # from the double step (observed 0.015°).
    assert runs["change"] <= 0.05
    assert runs["change"] <= 0.1 * runs[1e-4]["error"]
    # The pattern moves both joints well inside their ranges (no joint-limit contacts).
    phi = np.degrees(runs["reference"])
    assert phi[:, 0].max() - phi[:, 0].min() >= 40 and phi[:, 1].max() - phi[:, 1].min() >= 40
    assert phi[:, 0].min() > -30 and phi[:, 0].max() < 90 and phi[:, 1].min() > 0 and phi[:, 1].max() < 130


def test_every_step_runs_and_small_steps_need_no_safeguard(runs: dict[str, Any]) -> None:
    for dt in STEPS:
        assert np.all(np.isfinite(runs[dt]["qpos"])), dt
        if dt <= 1e-3:
            assert runs[dt]["limits"] == 0, (dt, runs[dt]["limits"])


def test_errors_shrink_at_least_linearly_from_1_ms(runs: dict[str, Any]) -> None:
    small = [dt for dt in STEPS if dt <= 1e-3]
    for dt0, dt1 in itertools.pairwise(small):
        e0, e1 = runs[dt0]["error"], runs[dt1]["error"]
        assert e1 / e0 <= 1.1 * dt1 / dt0, (dt0, e0, dt1, e1)
    assert runs[1e-4]["error"] <= 1.0  # observed 0.76°


def test_bank_substeps_bring_the_0_1_ms_error_within_0_1_degree(runs: dict[str, Any]) -> None:
    errors = runs["substeps=8"]
    assert errors[1e-4] <= 0.1  # observed 0.025°
    assert errors[2e-3] <= 5.0  # observed 3.7°, against about 20° with one sub-step
    assert errors[2e-3] <= 0.3 * runs[2e-3]["error"]


@pytest.mark.xfail(strict=True, reason="about 20° at 2 ms and 0.76° at 0.1 ms on this arm (goal 1° and 0.1°)")
def test_goal_within_1_degree_at_2_ms_and_0_1_degree_at_0_1_ms(runs: dict[str, Any]) -> None:
    assert runs[2e-3]["error"] <= 1.0
    assert runs[1e-4]["error"] <= 0.1


@pytest.mark.xfail(strict=True, reason="5 ms to 1 ms: the error barely changes (observed orders 0.1 and 0.2)")
def test_goal_first_order_from_5_ms(runs: dict[str, Any]) -> None:
    for dt0, dt1 in itertools.pairwise(STEPS):
        assert runs[dt1]["error"] / runs[dt0]["error"] <= 1.1 * dt1 / dt0, (dt0, dt1)

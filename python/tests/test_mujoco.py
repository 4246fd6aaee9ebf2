"""hill.mujoco: the site elbow in MuJoCo (RK4, dt = 1e-4) against hill.simulate_arm on the
site geometry (rtol 1e-9), both models; the actuator checks; independent sets."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hill

mujoco = pytest.importorskip("mujoco")
import hill.mujoco as hm  # noqa: E402

Q = {"flexor": 0.66, "extensor": 0.12}


def _set(model: object, variant: str) -> hm.MuscleSet:
    muscles = {"flexor": hill.Params.flexor_2014(), "extensor": hill.Params.extensor_2014()}
    return hm.MuscleSet(model, muscles, variant=variant, activation=None)


def _run_mujoco(variant: str, t_end: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    data = mujoco.MjData(model)
    muscles = _set(model, variant)
    data.qpos[0] = math.radians(45)
    muscles.reset(data, q=Q)
    n = round(t_end / model.opt.timestep)
    t, phi, omega = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    t[0], phi[0], omega[0] = data.time, data.qpos[0], data.qvel[0]
    for k in range(1, n + 1):
        muscles.step(data, q=Q)
        t[k], phi[k], omega[k] = data.time, data.qpos[0], data.qvel[0]
    return t, np.degrees(phi), np.degrees(omega)


@pytest.mark.parametrize("variant", ["haeufle2014", "previous"])
def test_site_elbow_matches_simulate_arm(variant: str) -> None:
    ref = hill.simulate_arm(
        variant,
        geometry="sites",
        rtol=1e-9,
        atol=1e-12,
        phi_des_deg=130.0,
        reach_tol_deg=0.0,
        t_eval=[0.5],
    )
    t, phi, omega = _run_mujoco(variant)
    k = int(np.argmax(phi >= 130.0))
    assert phi[k] >= 130.0 > phi[k - 1]
    t_130 = t[k - 1] + (130.0 - phi[k - 1]) / (phi[k] - phi[k - 1]) * (t[k] - t[k - 1])
    assert abs(t_130 - ref.summary["t_reach_s"]) <= 1e-3
    assert omega.max() == pytest.approx(ref.summary["omega_max_deg_s"], rel=5e-3)
    half = int(np.argmin(np.abs(t - 0.5)))
    assert abs(t[half] - 0.5) < 1e-9
    assert abs(phi[half] - ref.phi_deg[0]) <= 0.2


def test_reset_starts_at_the_static_equilibrium() -> None:
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    data = mujoco.MjData(model)
    muscles = _set(model, "haeufle2014")
    data.qpos[0] = math.radians(45)
    muscles.reset(data, q=[0.66, 0.12])
    # The closed form of docs/reference/site-elbow.md#path-lengths-and-lever-arms for the lengths;
    # the equilibrium from hill itself.
    phi = math.radians(45)
    l_flex = math.sqrt(0.25**2 + 0.03**2 + 2 * 0.25 * 0.03 * math.cos(phi))
    l_ext = math.sqrt(0.2655**2 + 0.025**2 - 2 * 0.2655 * 0.025 * math.cos(phi))
    assert data.actuator_length[:2] == pytest.approx([l_flex, l_ext], rel=1e-12)
    expected = [
        float(hill.equilibrium_l_ce(hill.Params.flexor_2014(), l_flex, 0.66)),
        float(hill.equilibrium_l_ce(hill.Params.extensor_2014(), l_ext, 0.12)),
    ]
    assert muscles.l_ce == pytest.approx(expected, rel=1e-12)
    # The tension enters as a negative (shortening) actuator force.
    assert np.all(data.ctrl[:2] < 0) and np.allclose(-data.ctrl[:2], muscles.f_mtc)
    assert muscles.flags.dtype == np.uint8


def test_independent_sets_and_datas_agree() -> None:
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    datas = [mujoco.MjData(model) for _ in range(2)]
    sets = [_set(model, "haeufle2014") for _ in range(2)]
    for d, s in zip(datas, sets, strict=True):
        d.qpos[0] = math.radians(45)
        s.reset(d, q=Q)
    for _ in range(200):  # interleaved: no shared state
        sets[0].step(datas[0], q=Q)
        sets[1].step(datas[1], q=Q)
    assert datas[0].qpos[0] == datas[1].qpos[0] and datas[0].qpos[0] > math.radians(45)
    assert np.array_equal(sets[0].l_ce, sets[1].l_ce)


@pytest.mark.parametrize(
    ("actuator", "reason"),
    [
        ('<general name="flexor" tendon="flexor" gainprm="2" biastype="none"/>', "gainprm 1"),
        ('<general name="flexor" joint="elbow" gainprm="1"/>', "must act on a tendon"),
        ('<general name="flexor" tendon="flexor" gainprm="1" ctrlrange="-1 0"/>', "ctrllimited"),
        ('<muscle name="flexor" tendon="flexor" lengthrange="0.22 0.28"/>', "gaintype fixed"),
    ],
)
def test_unsuitable_actuators_are_rejected_by_name(actuator: str, reason: str) -> None:
    xml = hm.site_elbow_xml().replace(
        '<general name="flexor" tendon="flexor" gainprm="1" biastype="none" ctrllimited="false"/>',
        actuator,
    )
    model = mujoco.MjModel.from_xml_string(xml)
    with pytest.raises(hill.HillError, match=f"actuator 'flexor'.*{reason}"):
        _set(model, "haeufle2014")
    with pytest.raises(hill.HillError, match="'biceps' not found"):
        hm.MuscleSet(model, {"biceps": hill.Params.flexor_2014()})


def test_bad_activity_is_rejected() -> None:
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    data = mujoco.MjData(model)
    muscles = _set(model, "haeufle2014")
    data.qpos[0] = math.radians(45)
    with pytest.raises(hill.HillError, match=r"^muscle 'flexor': invalid input q = 1\.5"):
        muscles.reset(data, q={"flexor": 1.5, "extensor": 0.12})
    with pytest.raises(hill.HillError, match=r"^muscle 'extensor': invalid input q = 0:"):
        muscles.reset(data, q=np.array([0.5, 0.0]))
    with pytest.raises(hill.HillError, match="missing"):
        muscles.reset(data, q={"flexor": 0.5})
    with pytest.raises(hill.HillError, match="reset"):
        muscles.step(data, q=Q)


@pytest.mark.parametrize(
    ("script", "png"),
    [("mujoco_elbow.py", "mujoco_elbow.png"), ("mujoco_arm_wrap.py", "mujoco_arm_wrap.png")],
)
def test_mujoco_examples_write_their_figures(tmp_path: object, script: str, png: str) -> None:
    import os
    import subprocess
    import sys
    from pathlib import Path

    pytest.importorskip("matplotlib")
    root = Path(__file__).resolve().parents[2]
    out = Path(str(tmp_path)) / "out"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, "-W", "error::DeprecationWarning", str(root / "examples" / script), str(out)],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _work_and_kinetic(variant: str, timestep: float) -> tuple[dict[str, dict[str, float]], float]:
    """Run the site elbow with element work for 0.15 s (the forearm still moves); return
    MuscleSet.work and the forearm's kinetic energy 1/2 I omega^2 (J) at the end."""
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml(timestep=timestep))
    data = mujoco.MjData(model)
    muscles = {"flexor": hill.Params.flexor_2014(), "extensor": hill.Params.extensor_2014()}
    s = hm.MuscleSet(model, muscles, variant=variant, work=True)
    data.qpos[0] = math.radians(45)
    s.reset(data, q=Q)
    for _ in range(round(0.15 / timestep)):
        s.step(data, q=Q)
    return s.work, 0.5 * 0.05 * float(data.qvel[0]) ** 2


def _balance(w: dict[str, float]) -> float:
    """W_CE - (W_MTC + dE_SEE + dE_PEE + D_SDE), relative to |W_CE|."""
    return abs(w["w_ce"] - (w["w_mtc"] + w["de_see"] + w["de_pee"] + w["d_sde"])) / abs(w["w_ce"])


@pytest.mark.parametrize("variant", ["haeufle2014", "previous"])
def test_muscle_set_work_obeys_the_energy_balance(variant: str) -> None:
    work, kinetic = _work_and_kinetic(variant, 1e-4)
    work2, kinetic2 = _work_and_kinetic(variant, 5e-5)
    assert set(work) == {"flexor", "extensor"}
    for name, w in work.items():
        assert w["d_sde"] >= 0.0, name
        # The ledger integrates each element's power by the trapezoid rule over the
        # sub-steps: the balance W_CE = W_MTC + dE_SEE + dE_PEE + D_SDE holds to second
        # order in dt (the residual quarters when the step halves).
        assert _balance(w) <= 1e-3, (name, w)
        ratio = _balance(work2[name]) / _balance(w)
        assert 0.15 <= ratio <= 0.35, (name, ratio)
    # Through MuJoCo: the muscles' work on the forearm (the only torque, from rest) is its
    # kinetic energy, up to the force hold over each step (first order in dt): the gap is
    # a few per cent at most and halves with the step.
    gap = abs((work["flexor"]["w_mtc"] + work["extensor"]["w_mtc"]) / kinetic - 1.0)
    gap2 = abs((work2["flexor"]["w_mtc"] + work2["extensor"]["w_mtc"]) / kinetic2 - 1.0)
    assert kinetic > 1e-3 and gap <= 5e-2
    assert 0.4 <= gap2 / gap <= 0.6, (gap, gap2)


def test_muscle_set_work_needs_work_true() -> None:
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    s = _set(model, "haeufle2014")
    with pytest.raises(hill.HillError, match="work=True"):
        _ = s.work


def test_first_order_activation_follows_its_closed_form() -> None:
    # q' = (u - q)/tau from rest q(0) = q_0 under a constant stimulation u:
    # q(t) = u + (q_0 - u) exp(-t/tau), whatever the muscle does mechanically.
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    data = mujoco.MjData(model)
    muscles = {"flexor": hill.Params.flexor_2014(), "extensor": hill.Params.extensor_2014()}
    tau = 0.01
    s = hm.MuscleSet(model, muscles, activation="first-order", tau_act=tau)
    data.qpos[0] = math.radians(45)
    u = np.array([0.66, 0.12])
    s.reset(data, q=u)
    q_0 = np.array([p.q_0 for p in muscles.values()])
    assert s.column("act") == pytest.approx(q_0, rel=1e-12)
    for _ in range(300):
        s.step(data, q=u)
    t = s.column("t")
    assert t == pytest.approx([0.03, 0.03], rel=1e-12)
    want = u + (q_0 - u) * np.exp(-t / tau)
    assert s.column("act") == pytest.approx(want, rel=1e-7)


def test_offset_and_scale_map_the_actuator_length_to_l_mtc() -> None:
    # l_MTC = offset + scale * length; the actuator force is -scale * F_MTC.
    model = mujoco.MjModel.from_xml_string(hm.site_elbow_xml())
    data = mujoco.MjData(model)
    params = [hill.Params.flexor_2014(), hill.Params.extensor_2014()]
    offset, scale = np.array([0.004, -0.003]), np.array([1.02, 0.99])
    s = hm.MuscleSet(model, {"flexor": params[0], "extensor": params[1]}, offset=offset, scale=scale)
    data.qpos[0] = math.radians(45)
    s.reset(data, q=Q)
    l_mtc = offset + scale * data.actuator_length[:2]
    expected = [
        float(hill.equilibrium_l_ce(p, length, q)) for p, length, q in zip(params, l_mtc, Q.values(), strict=True)
    ]
    assert s.l_ce == pytest.approx(expected, rel=1e-12)
    assert -data.ctrl[:2] == pytest.approx(scale * s.f_mtc, rel=1e-12)

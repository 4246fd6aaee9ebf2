"""The hill.muscle MuJoCo actuator plugin and hill.mujoco.convert.

- the site elbow with plugin actuators (RK4, dt 1e-4) against hill.simulate_arm on the site
  geometry, both variants;
- the relax transition at MuJoCo's Euler steps (0.1-5 ms) against a continuous reference
  written here (the arm ODE of docs/reference, scipy's Radau);
- state: equilibrium after reset and keyframe reset, mj_getState/mj_setState, mj_copyData,
  mujoco.rollout on several threads;
- configuration errors naming the actuator and the attribute;
- generated models with 6, 50 and 200 muscles;
- convert on muscle models written here (<muscle>, saved by MuJoCo, includes, defaults,
  fixed tendons, gear, joint muscles, keyframes).
"""

from __future__ import annotations

import math
import warnings
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import hill

mujoco = pytest.importorskip("mujoco")
import hill.mujoco as hm  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FLEX, EXT = hill.Params.flexor_2014(), hill.Params.extensor_2014()
A_E = 0.2655  # docs/reference/site-elbow.md#frame-and-attachment-points: the extensor origin
INERTIA = 0.05  # kg m^2
PHI0 = math.radians(45.0)
MAPPED = ("F_max", "l_CEopt", "l_SEE0", "DeltaF_SEE0")


def _row(p: hill.Params) -> str:
    return " ".join(repr(getattr(p, k)) for k in MAPPED)


def site_elbow(
    variant: str = "haeufle2014", *, integrator: str = "RK4", timestep: float = 1e-4, activation: str = "none"
) -> str:
    """The site elbow (docs/reference/site-elbow.md#site-elbow-in-mujoco) with hand-written hill.muscle actuators."""
    xml = hm.site_elbow_xml(timestep=timestep, integrator=integrator)
    actdim = 1 if activation == "none" else 2
    lo = FLEX.q_0 if activation == "none" else 0.0
    extension = f"""<extension><plugin plugin="hill.muscle"><instance name="elbow">
      <config key="variant" value="{variant}"/>
      <config key="activation" value="{activation}"/>
      <config key="per_actuator" value="{" ".join(MAPPED)}"/>
    </instance></plugin></extension>
  <size nuser_actuator="4"/>
  <worldbody>"""
    actuators = "".join(
        f'<plugin name="{n}" instance="elbow" tendon="{n}" actdim="{actdim}" user="{_row(p)}" '
        f'ctrllimited="true" ctrlrange="{lo!r} 1"/>'
        for n, p in (("flexor", FLEX), ("extensor", EXT))
    )
    start, end = xml.index("<actuator>") + len("<actuator>"), xml.index("</actuator>")
    return (xml[:start] + actuators + xml[end:]).replace("<worldbody>", extension, 1)


def site_lengths(phi: float) -> list[tuple[float, float]]:
    """l^2 = a^2 + c^2 + 2ac cos(phi), dl/dphi = -ac sin(phi)/l (flexor, extensor).

    docs/reference/site-elbow.md#path-lengths-and-lever-arms.
    """
    out = []
    for a, c in ((0.25, 0.03), (A_E, -0.025)):
        length = math.sqrt(a * a + c * c + 2 * a * c * math.cos(phi))
        out.append((length, -a * c * math.sin(phi) / length))
    return out


def _model_data(xml: str) -> tuple[Any, Any]:
    model = mujoco.MjModel.from_xml_string(xml)
    return model, mujoco.MjData(model)


# ---------------------------------------------------------------------------------------
# Against hill's own site arm


def _run(model: Any, data: Any, q: tuple[float, float], t_end: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = round(t_end / model.opt.timestep)
    t, phi, omega = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    data.ctrl[:] = q
    t[0], phi[0], omega[0] = 0.0, data.qpos[0], data.qvel[0]
    for k in range(1, n + 1):
        mujoco.mj_step(model, data)
        t[k], phi[k], omega[k] = k * model.opt.timestep, data.qpos[0], data.qvel[0]
    return t, np.degrees(phi), np.degrees(omega)


@pytest.mark.parametrize("variant", ["haeufle2014", "previous"])
def test_site_elbow_with_the_plugin_matches_simulate_arm(variant: str) -> None:
    ref = hill.simulate_arm(
        variant, geometry="sites", rtol=1e-9, atol=1e-12, phi_des_deg=130.0, reach_tol_deg=0.0, t_eval=[0.5]
    )
    model, data = _model_data(site_elbow(variant))
    data.qpos[0] = PHI0
    t, phi, omega = _run(model, data, (0.66, 0.12), 1.0)
    k = int(np.argmax(phi >= 130.0))
    assert phi[k] >= 130.0 > phi[k - 1]
    t_130 = t[k - 1] + (130.0 - phi[k - 1]) / (phi[k] - phi[k - 1]) * (t[k] - t[k - 1])
    assert abs(t_130 - ref.summary["t_reach_s"]) <= 1e-3
    assert omega.max() == pytest.approx(ref.summary["omega_max_deg_s"], rel=5e-3)
    half = round(0.5 / model.opt.timestep)
    assert abs(phi[half] - ref.phi_deg[0]) <= 0.2


# ---------------------------------------------------------------------------------------
# The relax transition at the engine's own steps

SEGMENTS = ((0.0, 0.4, (0.66, 0.12)), (0.4, 0.8, (0.02, 0.66)), (0.8, 1.2, (0.3, 0.3)))


def _arm_rhs(q: tuple[float, float]) -> Any:
    """Eq. 20 on the site geometry: I phi'' = -sum(dl_i/dphi F_MTC,i), each l_CE' from the model."""

    def rhs(t: float, y: np.ndarray) -> list[float]:
        phi, omega, l_flex, l_ext = y
        (l1, d1), (l2, d2) = site_lengths(phi)
        o1 = hill.evaluate(FLEX, l_flex, l1, d1 * omega, q[0])
        o2 = hill.evaluate(EXT, l_ext, l2, d2 * omega, q[1])
        torque = -d1 * float(o1.f_mtc) - d2 * float(o2.f_mtc)
        return [omega, torque / INERTIA, float(o1.dot_l_ce), float(o2.dot_l_ce)]

    return rhs


@pytest.fixture(scope="module")
def relax_reference() -> Any:
    """phi(t) (rad) of the relax transition: Radau on each constant-activity segment."""
    from scipy.integrate import solve_ivp

    (l1, _), (l2, _) = site_lengths(PHI0)
    q0 = SEGMENTS[0][2]
    y = np.array(
        [PHI0, 0.0, float(hill.equilibrium_l_ce(FLEX, l1, q0[0])), float(hill.equilibrium_l_ce(EXT, l2, q0[1]))]
    )
    solutions = []
    for a, b, q in SEGMENTS:
        sol = solve_ivp(_arm_rhs(q), (a, b), y, method="Radau", rtol=1e-10, atol=1e-12, dense_output=True)
        assert sol.success, sol.message
        solutions.append(sol)
        y = sol.y[:, -1]

    def phi(t: np.ndarray) -> np.ndarray:
        out = np.empty_like(t)
        for (a, b, _), sol in zip(SEGMENTS, solutions, strict=True):
            inside = (t >= a - 1e-12) & (t <= b + 1e-12)
            out[inside] = sol.sol(np.clip(t[inside], a, b))[0]
        return out

    return phi


def _relax_error(dt: float, reference: Any) -> float:
    model, data = _model_data(site_elbow(integrator="Euler", timestep=dt))
    data.qpos[0] = PHI0
    n = round(SEGMENTS[-1][1] / dt)
    phi = np.empty(n)
    for k in range(n):
        t = k * dt
        data.ctrl[:] = next(q for a, b, q in SEGMENTS if t < b - 1e-9)
        mujoco.mj_step(model, data)
        phi[k] = data.qpos[0]
    assert np.all(hm.state(model, data)["limits"] == 0) or dt >= 2e-3
    t = dt * np.arange(1, n + 1)
    return float(np.degrees(np.max(np.abs(phi - reference(t)))))


def test_relax_transition_converges_at_the_engines_steps(relax_reference: Any) -> None:
    steps = [5e-3, 2e-3, 1e-3, 5e-4, 1e-4]
    errors = [_relax_error(dt, relax_reference) for dt in steps]
    print(
        "\nrelax transition, max |phi - reference| (deg):",
        {f"{dt * 1e3:g} ms": round(e, 4) for dt, e in zip(steps, errors, strict=True)},
    )
    for (dt0, e0), (dt1, e1) in pairwise(zip(steps, errors, strict=True)):
        assert e1 / e0 <= 1.1 * dt1 / dt0, (dt0, e0, dt1, e1)  # at least first order
    assert errors[1] <= 1.0
    assert errors[-1] <= 0.1


# ---------------------------------------------------------------------------------------
# The state lives in MuJoCo's state


def test_reset_and_keyframe_start_from_the_static_equilibrium() -> None:
    xml = site_elbow().replace(
        "</mujoco>", '<keyframe><key name="bent" qpos="1.2" ctrl="0.4 0.3"/></keyframe></mujoco>'
    )
    model, data = _model_data(xml)
    data.qpos[0] = PHI0
    data.ctrl[:] = (0.66, 0.12)
    assert np.all(data.act == 0)  # mj_resetData's state: not started
    mujoco.mj_forward(model, data)
    lengths = [length for length, _ in site_lengths(PHI0)]
    expected = [
        float(hill.equilibrium_l_ce(p, length, q))
        for p, length, q in zip((FLEX, EXT), lengths, (0.66, 0.12), strict=True)
    ]
    assert data.act == pytest.approx(expected, rel=1e-12)
    s = hm.state(model, data)
    assert list(s["actuator"]) == [0, 1] and np.array_equal(s["l_ce"], data.act)
    assert np.array_equal(s["f_mtc"], -data.actuator_force)
    assert s["q"] == pytest.approx([0.66, 0.12]) and np.all(np.isnan(s["act"]))

    mujoco.mj_resetDataKeyframe(model, data, 0)
    assert np.all(data.act == 0)
    mujoco.mj_forward(model, data)
    lengths = [length for length, _ in site_lengths(1.2)]
    expected = [
        float(hill.equilibrium_l_ce(p, length, q))
        for p, length, q in zip((FLEX, EXT), lengths, (0.4, 0.3), strict=True)
    ]
    assert data.act == pytest.approx(expected, rel=1e-12)


def _stepped(model: Any, data: Any, n: int, ctrl: tuple[float, ...]) -> np.ndarray:
    rows = []
    for _ in range(n):
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data)
        rows.append(np.concatenate([data.qpos, data.qvel, data.act, data.actuator_force]))
    return np.array(rows)


@pytest.mark.parametrize("activation", ["none", "first-order"])
def test_get_and_set_state_continue_bit_for_bit(activation: str) -> None:
    model, data = _model_data(site_elbow(activation=activation, integrator="Euler", timestep=1e-3))
    data.qpos[0] = PHI0
    _stepped(model, data, 50, (0.66, 0.12))
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, saved, spec)
    first = _stepped(model, data, 100, (0.3, 0.5))
    other = mujoco.MjData(model)
    mujoco.mj_setState(model, other, saved, spec)
    assert np.array_equal(_stepped(model, other, 100, (0.3, 0.5)), first)


def test_copy_data_continues_bit_for_bit() -> None:
    model, data = _model_data(site_elbow(activation="first-order"))
    data.qpos[0] = PHI0
    _stepped(model, data, 200, (0.9, 0.1))
    copy = mujoco.MjData(model)
    mujoco.mj_copyData(copy, model, data)
    for key, value in hm.state(model, data).items():
        assert np.array_equal(hm.state(model, copy)[key], value, equal_nan=True), key
    assert np.array_equal(_stepped(model, copy, 300, (0.2, 0.7)), _stepped(model, data, 300, (0.2, 0.7)))
    clone = data.__copy__()
    assert np.array_equal(_stepped(model, clone, 10, (0.5, 0.5)), _stepped(model, data, 10, (0.5, 0.5)))


def test_state_refuses_data_of_another_model() -> None:
    elbow, elbow_data = _model_data(site_elbow())
    arm, arm_data = _model_data(hm.convert(hm.planar_arms_xml(6)).to_xml())
    with pytest.raises(hill.HillError, match="is data an MjData of this model"):
        hm.state(elbow, arm_data)
    assert hm.state(arm, arm_data)["actuator"].tolist() == list(range(6))
    assert hm.state(mujoco.MjModel.from_xml_string(hm.planar_arms_xml(6)), arm_data)["actuator"].size == 0
    del elbow_data


def test_rollout_on_several_threads_equals_serial_stepping() -> None:
    from mujoco import rollout

    model, data = _model_data(site_elbow(integrator="Euler", timestep=1e-3))
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    nbatch, nstep = 6, 150
    starts = []
    for k in range(nbatch):
        mujoco.mj_resetData(model, data)
        data.qpos[0] = 0.3 + 0.2 * k
        start = np.empty(mujoco.mj_stateSize(model, spec))
        mujoco.mj_getState(model, data, start, spec)
        starts.append(start)
    controls = np.stack([np.tile([0.2 + 0.1 * k, 0.6 - 0.05 * k], (nstep, 1)) for k in range(nbatch)])
    threads = [mujoco.MjData(model) for _ in range(3)]
    states, _ = rollout.rollout(model, threads, np.array(starts), controls)
    for k in range(nbatch):
        d = mujoco.MjData(model)
        mujoco.mj_setState(model, d, starts[k], spec)
        serial = np.empty((nstep, starts[k].size))
        for i in range(nstep):
            d.ctrl[:] = controls[k, i]
            mujoco.mj_step(model, d)
            mujoco.mj_getState(model, d, serial[i], spec)
        assert np.array_equal(states[k], serial), k


# ---------------------------------------------------------------------------------------
# Bad configuration


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ('<config key="variant"', '<config key="Fmax" value="1"/><config key="variant"'),
            "unrecognized attribute 'plugin:Fmax' for plugin 'hill.muscle'",
        ),
        (
            (f'user="{_row(FLEX)}"', f'user="0 {_row(FLEX).split(" ", 1)[1]}"'),
            "hill.muscle instance 'elbow', actuator 'flexor': invalid parameter F_max = 0: must be finite and > 0 "
            "(from user[0] of the actuator, listed in attribute per_actuator)",
        ),
        (
            ('instance="elbow" tendon="flexor"', 'instance="elbow" joint="elbow"'),
            "actuator 'flexor': a hill muscle must act on a tendon (tendon=\"...\"), not through joint",
        ),
        (
            (
                'name="extensor" instance="elbow" tendon="extensor" actdim="1"',
                'name="extensor" instance="elbow" tendon="extensor" actdim="2"',
            ),
            "actuator 'extensor': actdim = 2: must be 1 with activation = \"none\" (act holds l_CE)",
        ),
        (
            ('<config key="variant" value="haeufle2014"/>', '<config key="variant" value="2014"/>'),
            "instance 'elbow': attribute variant = \"2014\": must be one of haeufle2014, previous",
        ),
        (
            ('<config key="variant" value="haeufle2014"/>', '<config key="F_max" value="-3"/>'),
            "",
        ),  # F_max comes from user (per_actuator): the instance value is not used
        (
            ('<config key="variant" value="haeufle2014"/>', '<config key="L_PEE0" value="2"/>'),
            "actuator 'flexor': invalid parameter L_PEE0 = 2: must be finite and < 1.35 (from attribute L_PEE0)",
        ),
        (
            ('tendon="flexor" actdim="1"', 'tendon="flexor" actdim="1" gear="-1"'),
            "actuator 'flexor': gear = -1: must be > 0",
        ),
    ],
)
def test_bad_configuration_names_the_actuator_and_the_attribute(change: tuple[str, str], message: str) -> None:
    xml = site_elbow()
    assert change[0] in xml
    bad = xml.replace(change[0], change[1], 1)
    if not message:
        mujoco.MjModel.from_xml_string(bad)
        return
    with pytest.raises(ValueError) as info:
        mujoco.MjModel.from_xml_string(bad)
    assert message in str(info.value)


def test_per_actuator_numbers_need_user_data() -> None:
    import re

    xml = re.sub(r' user="[^"]*"', "", site_elbow()).replace('<size nuser_actuator="4"/>', "")
    with pytest.raises(ValueError) as info:
        mujoco.MjModel.from_xml_string(xml)
    assert (
        "hill.muscle instance 'elbow': attributes per_actuator and user_offset read user[0..4], "
        "but the model has nuser_actuator = 0"
    ) in str(info.value)


def test_a_control_outside_the_drive_range_is_clamped_and_flagged(tmp_path: Path, monkeypatch: Any) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its NaN-control warning to MUJOCO_LOG.TXT here
    xml = site_elbow().replace('ctrllimited="true"', 'ctrllimited="false"')
    model, data = _model_data(xml)
    data.qpos[0] = PHI0
    data.ctrl[:] = (1.5, 0.12)
    mujoco.mj_step(model, data)
    s = hm.state(model, data)
    assert s["q"].tolist() == [1.0, 0.12]
    assert s["limits"].tolist() == [hm.LIMIT_CTRL_CLAMPED, 0]
    data.ctrl[0] = float("nan")
    with pytest.raises(Exception, match=r"actuator 'flexor': invalid input q = NaN"):
        mujoco.mj_step(model, data)


# ---------------------------------------------------------------------------------------
# Generated models


@pytest.mark.parametrize("n", [6, 50, 200])
def test_generated_models_run_under_the_plugin(n: int) -> None:
    xml = hm.planar_arms_xml(n, lengthrange="sampled")
    source = mujoco.MjModel.from_xml_string(xml)
    model = hm.convert(xml, activation="first-order").compile()
    assert model.nu == n and model.na == 2 * n and np.all(model.actuator_plugin == 0)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(n)
    for _ in range(100):
        data.ctrl[:] = rng.uniform(0, 1, n)
        mujoco.mj_step(model, data)
    s = hm.state(model, data)
    assert s["actuator"].tolist() == list(range(n))
    assert np.all(np.isfinite(data.qpos)) and np.mean(s["f_mtc"] > 0) > 0.9
    # A slack tendon's damper can push a little: kept, and flagged
    # (docs/reference/mujoco-mapping.md#mujoco-sign-convention).
    pushing = s["f_mtc"] < 0
    assert np.all(s["flags"][pushing] & hill.FLAG_NEGATIVE_FORCE)
    _, offsets = zip(*(hm.muscle_params(source, i) for i in range(n)), strict=True)
    l_mtc = data.actuator_length + np.array(offsets)
    assert np.all((s["l_ce"] > 0) & (s["l_ce"] < l_mtc))
    assert np.all((s["act"] > 0) & (s["act"] < 1))
    assert np.abs(data.qvel).max() > 0.1


# ---------------------------------------------------------------------------------------
# convert


def _expected_params(model: Any, aid: int, base: hill.Params = FLEX) -> dict[str, float]:
    """The mapping of docs/reference/mujoco-mapping.md, written out from MuJoCo's arrays."""
    g = model.actuator_gainprm[aid]
    force = g[2] if g[2] > 0 else g[3] / model.actuator_acc0[aid]
    lmin, lmax = model.actuator_lengthrange[aid]
    l0 = (lmax - lmin) / (g[1] - g[0])
    lt = lmin - g[0] * l0
    if lt <= 0:
        lt = l0 * base.l_SEE0 / base.l_CEopt
    return {"F_max": force, "l_CEopt": l0, "l_SEE0": lt, "DeltaF_SEE0": 0.4 * force}


def test_convert_keeps_names_tendons_and_ranges_and_maps_the_parameters() -> None:
    xml = hm.planar_arms_xml(6)
    source = mujoco.MjModel.from_xml_string(xml)
    for activation, lo in (("none", FLEX.q_0), ("first-order", 0.0), ("hatze", 0.0)):
        spec = hm.convert(xml, activation=activation)
        model = spec.compile()
        names = [model.actuator(i).name for i in range(model.nu)]
        assert names == [source.actuator(i).name for i in range(source.nu)]
        assert np.array_equal(model.actuator_trnid, source.actuator_trnid)
        assert np.array_equal(model.actuator_trntype, source.actuator_trntype)
        assert np.all(model.actuator_ctrllimited == 1)
        assert np.array_equal(model.actuator_ctrlrange, np.tile([lo, 1.0], (6, 1)))
        assert np.all(model.actuator_actnum == (1 if activation == "none" else 2))
        assert np.all(model.actuator_plugin == 0) and np.all(model.actuator_dyntype == 0)
    for aid in range(6):
        got = dict(zip(MAPPED, model.actuator_user[aid][:4], strict=True))
        want = _expected_params(source, aid)
        for k in MAPPED:
            assert got[k] == pytest.approx(want[k], rel=1e-12), (aid, k)


def _timeconst_model() -> str:
    """A model with the troubles real models bring: defaults classes, a main-class muscle
    default, timeconst, a fixed tendon, gear != 1, a joint muscle, a motor, user data,
    force < 0 (scale/acc0), explicit lengthrange, keyframes with act."""
    return """<mujoco model="mixed">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <size nuser_actuator="1"/>
  <default>
    <muscle ctrllimited="true" ctrlrange="0 1" timeconst="0.02 0.06"/>
    <default class="fast">
      <muscle timeconst="0.005 0.02" force="300"/>
    </default>
  </default>
  <worldbody>
    <site name="o1" pos="-0.3 0.02 0"/>
    <site name="o2" pos="-0.3 -0.02 0"/>
    <body name="link">
      <joint name="hinge" type="hinge" axis="0 0 1" range="-1 1" limited="true" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
      <site name="i1" pos="0.05 0.01 0"/>
      <site name="i2" pos="0.05 -0.01 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="t1"><site site="o1"/><site site="i1"/></spatial>
    <spatial name="t2"><site site="o2"/><site site="i2"/></spatial>
    <fixed name="tf"><joint joint="hinge" coef="-0.02"/></fixed>
  </tendon>
  <actuator>
    <motor name="motor" joint="hinge" gear="1" user="7"/>
    <muscle name="m1" tendon="t1" class="fast" user="11"/>
    <muscle name="m2" tendon="t2" force="-1" scale="100" gear="1.5"/>
    <general name="m3" tendon="tf" gaintype="muscle" biastype="muscle" dyntype="muscle"
             gainprm="0.75 1.05 400 200 0.5 1.6 1.5 1.3 1.2" biasprm="0.75 1.05 400 200 0.5 1.6 1.5 1.3 1.2"
             dynprm="0.01 0.04" lengthrange="-0.02 0.02" ctrllimited="true" ctrlrange="0 0.8"/>
    <muscle name="mj" joint="hinge" force="50" lengthrange="-1 1"/>
  </actuator>
  <keyframe>
    <key name="k" qpos="0.3" act="0.2 0.4 0.6 0.8" ctrl="0 0.5 0.5 0.5 0.5"/>
  </keyframe>
</mujoco>"""


def test_convert_copes_with_what_real_models_contain() -> None:
    xml = _timeconst_model()
    source = mujoco.MjModel.from_xml_string(xml)
    with pytest.warns(UserWarning, match=r"\['mj'\] do not act on a tendon"):
        spec = hm.convert(xml, activation="first-order")
    model = spec.compile()
    kinds = model.actuator_plugin.tolist()
    assert kinds == [-1, 0, 0, 0, -1]  # the motor and the joint muscle stay
    assert model.actuator_gaintype[4] == mujoco.mjtGain.mjGAIN_MUSCLE
    assert model.actuator_gear[2, 0] == 1.5
    assert model.actuator_ctrlrange[3].tolist() == [0.0, 0.8]  # kept within the drive range
    # User data: the model's own first column stays, the plugin's numbers follow it.
    assert model.actuator_user[:, 0].tolist() == [7.0, 11.0, 0.0, 0.0, 0.0]
    offset = int(hm.instance_config(model)["user_offset"])
    names = hm.instance_config(model)["per_actuator"].split()
    assert offset == 1 and names[:4] == list(MAPPED) and "offset" in names
    for aid in (1, 2, 3):
        got = dict(zip(names, model.actuator_user[aid][offset:], strict=True))
        want = _expected_params(source, aid)
        for k in MAPPED:
            assert got[k] == pytest.approx(want[k], rel=1e-12), (aid, k)
        assert [got["tau_act"], got["tau_deact"]] == pytest.approx(source.actuator_dynprm[aid][:2].tolist())
    assert model.actuator_user[1][offset : offset + 1].tolist() == [300.0]  # force of class "fast"
    got_m2 = dict(zip(names, model.actuator_user[2][offset:], strict=True))
    assert got_m2["F_max"] == pytest.approx(100 / source.actuator_acc0[2])  # force < 0: scale/acc0
    # The fixed tendon's length is no path length: an offset keeps MuJoCo's fibre length.
    got_m3 = dict(zip(names, model.actuator_user[3][offset:], strict=True))
    lmin = source.actuator_lengthrange[3][0]
    assert got_m3["offset"] == pytest.approx(got_m3["l_SEE0"] - (lmin - 0.75 * got_m3["l_CEopt"]), rel=1e-12)
    # The keyframe: converted muscles start from equilibrium with the keyframe's activation.
    key = model.key_act[0]
    assert key.tolist() == [0.0, 0.2, 0.0, 0.4, 0.0, 0.6, 0.8]
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(200):
        mujoco.mj_step(model, data)
    s = hm.state(model, data)
    assert s["actuator"].tolist() == [1, 2, 3]
    assert np.all(s["f_mtc"] > 0) and np.all(np.isfinite(data.qpos))


def test_convert_takes_a_model_saved_by_mujoco_and_includes_from_a_path(tmp_path: Path) -> None:
    xml = hm.planar_arms_xml(6)
    direct = hm.convert(xml).compile()
    saved = mujoco.MjSpec.from_string(xml)
    saved.compile()
    text = saved.to_xml()
    assert 'gaintype="muscle"' in text or "<muscle" not in text
    saved_model = mujoco.MjModel.from_xml_string(text)
    from_saved = hm.convert(text).compile()
    for aid in range(6):
        want = _expected_params(saved_model, aid)
        assert from_saved.actuator_user[aid][:4] == pytest.approx([want[k] for k in MAPPED], rel=1e-12)
    # MuJoCo saved the compiled lengthrange with 6 significant digits.
    assert np.allclose(from_saved.actuator_user, direct.actuator_user, rtol=1e-3)
    # Includes, resolved relative to the including file.
    start, end = xml.index("<actuator>"), xml.index("</actuator>") + len("</actuator>")
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "muscles.xml").write_text("<mujoco>" + xml[start:end] + "</mujoco>")
    (tmp_path / "arm.xml").write_text(xml[:start] + '<include file="parts/muscles.xml"/>' + xml[end:])
    from_path = hm.convert(tmp_path / "arm.xml").compile()
    assert np.array_equal(from_path.actuator_user, direct.actuator_user)
    from_spec = hm.convert(mujoco.MjSpec.from_file(str(tmp_path / "arm.xml"))).compile()
    assert np.array_equal(from_spec.actuator_user, direct.actuator_user)
    # The converted model written as MJCF loads again (MuJoCo writes 6 significant digits).
    again = mujoco.MjModel.from_xml_string(hm.convert(xml).to_xml())
    assert np.allclose(again.actuator_user, direct.actuator_user, rtol=1e-5)
    assert np.array_equal(again.actuator_plugin, direct.actuator_plugin)


def test_convert_muscles_and_overrides_select_and_change() -> None:
    xml = hm.planar_arms_xml(6)
    spec = hm.convert(xml, muscles=["a0_elbow_flexor", "a0_elbow_extensor"], variant="previous")
    model = spec.compile()
    assert model.actuator_plugin.tolist() == [-1, -1, 0, 0, -1, -1]
    assert hm.instance_config(model)["variant"] == "previous"
    base = FLEX.replace(nu_PEE=3.0)
    spec = hm.convert(xml, base=base, overrides={"a0_shoulder_flexor": {"F_max": 1234.0, "S_eccentric": 2.5}})
    model = spec.compile()
    names = hm.instance_config(model)["per_actuator"].split()
    assert "S_eccentric" in names and "nu_PEE" not in names
    assert hm.instance_config(model)["nu_PEE"] == "3.0"
    got = dict(zip(names, model.actuator_user[0], strict=True))
    assert got["F_max"] == 1234.0 and got["S_eccentric"] == 2.5
    assert dict(zip(names, model.actuator_user[1], strict=True))["S_eccentric"] == FLEX.S_eccentric
    data = mujoco.MjData(model)
    data.ctrl[:] = 0.5
    mujoco.mj_step(model, data)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"muscles": ["biceps"]}, "muscles names 'biceps', which is not an actuator"),
        ({"overrides": {"biceps": {"F_max": 1.0}}}, r"overrides names \['biceps'\], which are not converted actuators"),
        (
            {"overrides": {"a0_elbow_flexor": {"Fmax": 1.0}}},
            r"overrides\['a0_elbow_flexor'\] names \['Fmax'\], which are not parameters",
        ),
        (
            {"overrides": {"a0_elbow_flexor": {"F_max": -1.0}}},
            r"^convert: overrides\['a0_elbow_flexor'\]: invalid parameter F_max = -1: must be finite and > 0",
        ),
        ({"activation": "fast"}, "activation = 'fast': must be one of"),
        ({"variant": "2014"}, "variant = '2014': must be one of"),
    ],
)
def test_convert_names_what_it_cannot_use(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(hill.HillError, match=message):
        hm.convert(hm.planar_arms_xml(6), **kwargs)


def test_an_invalid_override_keeps_the_parameter_error_as_its_cause() -> None:
    with pytest.raises(hill.HillError) as info:
        hm.convert(hm.planar_arms_xml(6), overrides={"a0_shoulder_extensor": {"q_0": 2.0}})
    assert str(info.value).startswith("convert: overrides['a0_shoulder_extensor']: invalid parameter q_0 = 2")
    assert isinstance(info.value.__cause__, hill.HillError)
    assert str(info.value).endswith(str(info.value.__cause__))


def test_convert_rejects_unsuitable_muscles_by_name() -> None:
    xml = _timeconst_model()
    with pytest.raises(hill.HillError, match="actuator 'motor' is not a MuJoCo muscle"):
        hm.convert(xml, muscles=["motor"])
    with pytest.raises(hill.HillError, match="actuator 'mj' acts through mjTRN_JOINT"):
        hm.convert(xml, muscles=["mj"])
    zero = xml.replace('<muscle name="m2" tendon="t2" force="-1"', '<muscle name="m2" tendon="t2" force="0"')
    with pytest.raises(hill.HillError, match="actuator 'm2': force = 0, so MuJoCo applies no active force"):
        hm.convert(zero, muscles=["m2"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hm.convert(xml, muscles=["m1"])  # nothing to warn about when the muscles are named


def test_params_from_muscle_actuator_follows_mujoco_for_the_force() -> None:
    xml = _timeconst_model()
    model = mujoco.MjModel.from_xml_string(xml)
    assert hm.params_from_muscle_actuator(model, "m1").F_max == 300.0
    assert hm.params_from_muscle_actuator(model, "m2").F_max == pytest.approx(100 / model.actuator_acc0[2])
    zero = mujoco.MjModel.from_xml_string(xml.replace('force="-1" scale="100"', 'force="0"'))
    with pytest.raises(hill.HillError, match="force = 0"):
        hm.params_from_muscle_actuator(zero, "m2")


def test_params_from_muscle_actuator_is_muscle_params_without_an_offset() -> None:
    model = mujoco.MjModel.from_xml_string(_timeconst_model())
    base = hill.Params.extensor_2014()
    for name in ("m1", "m2"):
        params, offset = hm.muscle_params(model, name, base)
        assert offset == 0.0
        assert hm.params_from_muscle_actuator(model, name, base).to_dict() == params.to_dict()
    # m3's fixed tendon has LT = lengthrange[0] - range[0] * L0 = -0.02 - 0.75 * 0.04/0.3 < 0.
    lt = -0.02 - 0.75 * (0.04 / (1.05 - 0.75))
    params, offset = hm.muscle_params(model, "m3")
    assert params.l_SEE0 - offset == pytest.approx(lt, rel=1e-12)
    with pytest.raises(hill.HillError, match=r"^actuator 'm3': its tendon length LT = -0\.1\d* m is not positive"):
        hm.params_from_muscle_actuator(model, "m3")
    with pytest.raises(hill.HillError, match="'biceps' not found"):
        hm.params_from_muscle_actuator(model, "biceps")
    with pytest.raises(hill.HillError, match="actuator 'motor' is not a MuJoCo muscle"):
        hm.params_from_muscle_actuator(model, 0)


# ---------------------------------------------------------------------------------------
# The library


def test_the_library_matches_the_installed_mujoco() -> None:
    from hill import _mujoco_plugin

    lib = _mujoco_plugin.load()
    assert lib.hill_mujoco_header_version() == hm.MUJOCO_HEADER_VERSION
    assert mujoco.mj_version() // 1000 == hm.MUJOCO_HEADER_VERSION // 1000
    # The headers the library is compiled against are the installed wheel's own (4.2.0).
    vendored = ROOT / "crates" / "hill-mujoco" / "mujoco" / "include" / "mujoco"
    installed = Path(mujoco.__file__).parent / "include" / "mujoco"
    if not vendored.is_dir() or mujoco.mj_version() != hm.MUJOCO_HEADER_VERSION:
        pytest.skip("needs the repository's crates/hill-mujoco and MuJoCo 4.2.0")
    for header in vendored.glob("*.h"):
        assert header.read_bytes() == (installed / header.name).read_bytes(), header.name


def test_the_documented_attributes_are_the_plugins() -> None:
    names = hm.attributes()
    assert names[:20] == hill.Params.NAMES
    guide = ROOT / "docs" / "guide" / "mujoco.md"
    if not guide.is_file():
        pytest.skip("needs the repository's docs")
    text = guide.read_text()
    for name in names:
        assert f"`{name}`" in text, name


def test_the_comparison_example_writes_its_figure(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    pytest.importorskip("matplotlib")
    out = tmp_path / "out"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, "-W", "error::DeprecationWarning", str(ROOT / "examples" / "mujoco_compare.py"), str(out)],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert (out / "mujoco_compare.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "Haeufle (hill.muscle): shoulder" in result.stdout

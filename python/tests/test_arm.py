"""The elbow-arm scenario: hill.simulate_arm, hill.ArmModel and a SciPy cross-check."""

from __future__ import annotations

import types
from pathlib import Path

import numpy as np
import pytest

import hill

solve_ivp = pytest.importorskip("scipy.integrate").solve_ivp

RTOL, ATOL = 1e-6, 1e-9
SUMMARY_KEYS = {
    "model", "t_reach_s", "omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg",
    "rhs_evals", "steps_accepted", "steps_rejected", "stage_retries", "flexor_flags", "extensor_flags",
}  # fmt: skip
REPO = Path(__file__).resolve().parents[2]
REFERENCE = REPO / "crates" / "hill-core" / "tests" / "data" / "scipy_reference" / "arm.csv"
DEG = 180.0 / np.pi


@pytest.fixture(scope="module", params=hill.VARIANTS)
def run(request: pytest.FixtureRequest) -> hill.ArmResult:
    return hill.simulate_arm(request.param)


def test_result_layout(run: hill.ArmResult) -> None:
    n = run.t.size
    assert n > 10 and run.t[0] == 0.0 and run.t[-1] == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.diff(run.t) > 0)
    assert run.y.shape == (4, n)
    assert set(run.summary) == SUMMARY_KEYS
    assert run.summary["model"] == run.variant
    assert run.status == 0 and run.success and isinstance(run.message, str)
    assert run.nfev > 0
    np.testing.assert_allclose(run.phi_deg, np.degrees(run.phi), rtol=1e-15)
    np.testing.assert_allclose(run.omega_deg_s, np.degrees(run.omega), rtol=1e-15)
    for prefix in ("flexor", "extensor"):
        for name in ("f_mtc", "f_ce", "f_see", "f_pee", "f_sde", "l_ce", "dot_l_ce", "q", "branch"):
            assert getattr(run, f"{prefix}_{name}").shape == (n,)
    assert run.flexor_branch.dtype == np.uint8
    assert run["t"] is run.t and "summary" in run.keys()
    assert run.summary["phi_end_deg"] == pytest.approx(run.phi_deg[-1], rel=1e-12)
    assert run.summary["phi_max_deg"] >= run.phi_deg.max() - 1e-9
    assert run.summary["omega_max_deg_s"] >= run.omega_deg_s.max() - 1e-9


def scipy_reference() -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The arm reference (REFERENCE): SciPy's RK45 (rtol 1e-10) on an independent model."""
    out: dict[str, list[list[float]]] = {}
    summaries: dict[str, np.ndarray] = {}
    for line in REFERENCE.read_text().splitlines():
        if line.startswith("#") or line.startswith("model,"):
            continue
        model, kind, *values = line.split(",")
        if kind == "state":
            out.setdefault(model, []).append([float(v) for v in values])
        else:
            summaries[model] = np.array([float(v) for v in values])
    return {m: (np.array(r)[:, 0], np.array(r)[:, 1:].T, summaries[m]) for m, r in out.items()}


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_states_and_summary_agree_with_the_scipy_reference(model: str) -> None:
    t, y, summary = scipy_reference()[model]
    run = hill.simulate_arm(model, t_eval=t, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(run.t, t)
    scale = np.array([1e-3, 1.0, 1e-3, 1e-3])[:, None]
    assert np.all(np.abs(run.y - y) <= 1e-7 * np.maximum(np.abs(y), scale))
    # The named series are the state rows, in the documented order.
    for name, row in (("phi", 0), ("omega", 1), ("flexor_l_ce", 2), ("extensor_l_ce", 3)):
        assert np.all(np.abs(getattr(run, name) - y[row]) <= 1e-7 * np.maximum(np.abs(y[row]), scale[row]))
    keys = ("t_reach_s", "omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg")
    for key, want in zip(keys, summary, strict=True):
        assert run.summary[key] == pytest.approx(want, rel=1e-7), key
    # Dormand-Prince with FSAL: 6 new stages per attempted step, plus the 2 calls of the
    # initial step-size probe (Hairer et al. II.4); no stage of these runs is retried.
    s = run.summary
    assert s["stage_retries"] == 0
    assert run.nfev == s["rhs_evals"] == 6 * (s["steps_accepted"] + s["steps_rejected"]) + 2


def test_the_summary_lists_the_flags_the_muscles_met() -> None:
    # A relaxed extensor: the flexor tendon goes slack while its CE pushes (F_CE < 0).
    run = hill.simulate_arm(q_ext=0.001)
    assert {"see_slack", "negative_force"} <= set(run.summary["flexor_flags"])
    assert np.any(run.flexor_f_ce < 0)
    default = hill.simulate_arm()
    assert default.summary["flexor_flags"] == [] and default.summary["extensor_flags"] == []
    assert default.summary["stage_retries"] == 0
    assert hill.flag_names(hill.FLAG_NEGATIVE_FORCE | hill.FLAG_SEE_SLACK) == ["negative_force", "see_slack"]


def test_series_are_the_muscle_model_at_the_states(run: hill.ArmResult) -> None:
    # docs/reference/arm-scenario.md#arm-mechanics: l_MTC(phi) polynomials,
    # dl_MTC/dt = (dl_MTC/dphi) dphi/dt, r = -dl_MTC/dphi.
    s = hill.ArmScenario()
    for prefix, params, c in (
        ("flexor", s.flexor, s.flex_lmtc),
        ("extensor", s.extensor, s.ext_lmtc),
    ):
        phi = run.phi
        l_mtc = c[0] + c[1] * phi + c[2] * phi**2
        dl = c[1] + 2 * c[2] * phi
        np.testing.assert_allclose(getattr(run, f"{prefix}_l_mtc"), l_mtc, rtol=1e-14)
        np.testing.assert_allclose(getattr(run, f"{prefix}_lever_arm"), -dl, rtol=1e-14)
        q = s.q_flex if prefix == "flexor" else s.q_ext
        out = hill.evaluate(params, getattr(run, f"{prefix}_l_ce"), l_mtc, dl * run.omega, q, variant=run.variant)
        for name in ("f_mtc", "f_ce", "f_see", "f_pee", "f_sde", "dot_l_ce"):
            np.testing.assert_allclose(getattr(run, f"{prefix}_{name}"), getattr(out, name), rtol=1e-12, atol=1e-9)
        np.testing.assert_array_equal(getattr(run, f"{prefix}_branch"), out.branch)


def test_initial_state_and_rhs_from_the_equations() -> None:
    arm = hill.ArmModel()
    s = arm.scenario
    phi = np.radians(s.phi0_deg)
    y0 = arm.y0
    assert arm.dim == 4 and y0.shape == (4,)
    assert y0[0] == pytest.approx(phi, rel=1e-15) and y0[1] == 0.0
    for k, params, c, q in ((2, s.flexor, s.flex_lmtc, s.q_flex), (3, s.extensor, s.ext_lmtc, s.q_ext)):
        l_mtc = c[0] + c[1] * phi + c[2] * phi**2
        assert y0[k] == pytest.approx(float(hill.equilibrium_l_ce(params, l_mtc, q)), abs=1e-15)
    np.testing.assert_array_equal(arm.initial_state(), y0)
    # rhs at a moving state: Eq. 20 with I phi'' = r_flex F_flex + r_ext F_ext.
    y = np.array([1.2, 5.0, 0.085, 0.07])
    dy = arm.rhs(0.3, y)
    torque = 0.0
    for k, params, c, q in ((2, s.flexor, s.flex_lmtc, s.q_flex), (3, s.extensor, s.ext_lmtc, s.q_ext)):
        l_mtc = c[0] + c[1] * y[0] + c[2] * y[0] ** 2
        dl = c[1] + 2 * c[2] * y[0]
        out = hill.evaluate(params, y[k], l_mtc, dl * y[1], q)
        torque += -dl * float(out.f_mtc)
        assert dy[k] == pytest.approx(float(out.dot_l_ce), rel=1e-14, abs=1e-15)
    assert dy[0] == y[1]
    assert dy[1] == pytest.approx(torque / s.I, rel=1e-13)
    # Any real sequence works as y.
    np.testing.assert_array_equal(arm.rhs(0.3, list(y)), dy)
    samples = arm.muscle_samples(y)
    assert samples["flexor_l_ce"] == y[2] and samples["extensor_dot_l_ce"] == dy[3]


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_solve_ivp_reproduces_simulate_arm(model: str) -> None:
    arm = hill.ArmModel(model)
    s = arm.scenario
    target = np.radians(s.phi_des_deg - s.reach_tol_deg)

    def reach(t: float, y: np.ndarray) -> float:
        return float(y[0] - target)

    reach.direction = 1  # type: ignore[attr-defined]

    def peak(t: float, y: np.ndarray) -> float:
        return float(arm.rhs(t, y)[1])

    peak.direction = -1  # type: ignore[attr-defined]

    sol = solve_ivp(arm.rhs, (0.0, s.t_end), arm.y0, method="RK45", rtol=RTOL, atol=ATOL,
                    events=[reach, peak], dense_output=True)  # fmt: skip
    assert sol.success
    times = np.linspace(0.0, s.t_end, 401)
    ours = hill.simulate_arm(model, t_eval=times)
    np.testing.assert_array_equal(ours.t, times)
    ref = sol.sol(times)
    # Both are 5(4) pairs at rtol = 1e-6: the solutions agree to a few times the tolerance.
    assert np.max(np.abs(ours.phi - ref[0])) < 1e-4
    assert np.max(np.abs(ours.omega - ref[1])) < 1e-2
    assert np.max(np.abs(ours.y[2:] - ref[2:])) < 1e-6

    summary = ours.summary
    if len(sol.t_events[0]):
        assert summary["t_reach_s"] == pytest.approx(sol.t_events[0][0], abs=1e-4)
    else:
        assert summary["t_reach_s"] is None
    # The peak angular velocity: the largest omega at SciPy's falling zeros of omega'.
    omega_peaks = sol.sol(sol.t_events[1])[1] if len(sol.t_events[1]) else ref[1]
    omega_max = max(float(np.max(omega_peaks)), float(np.max(ref[1])))
    assert summary["omega_max_deg_s"] == pytest.approx(omega_max * DEG, rel=1e-4)
    assert summary["phi_end_deg"] == pytest.approx(sol.y[0, -1] * DEG, abs=1e-3)
    assert summary["phi_max_deg"] == pytest.approx(max(ref[0].max(), sol.y[0].max()) * DEG, abs=1e-2)


def test_the_2014_model_is_faster_than_the_previous_one() -> None:
    # docs/reference/arm-scenario.md#arm-results-of-the-paper: what must hold with this scenario too.
    new, old = hill.simulate_arm("haeufle2014"), hill.simulate_arm("previous")
    assert new.summary["t_reach_s"] is not None
    t_old = old.summary["t_reach_s"]
    assert t_old is None or new.summary["t_reach_s"] < t_old
    assert new.summary["omega_max_deg_s"] > old.summary["omega_max_deg_s"]
    # Flexor forces agree within 1 % over the first 20 ms.
    t = np.linspace(0.0, 0.02, 41)
    f_new = hill.simulate_arm("haeufle2014", t_eval=t).flexor_f_mtc
    f_old = hill.simulate_arm("previous", t_eval=t).flexor_f_mtc
    np.testing.assert_allclose(f_new, f_old, rtol=0.01)
    # The difference is the eccentric branch of the lengthening extensor.
    assert np.any(new.extensor_branch == hill.BRANCH_ECCENTRIC)
    assert np.all(old.extensor_branch == hill.BRANCH_CONCENTRIC)


def test_overrides_params_and_dicts_agree() -> None:
    a = hill.simulate_arm(q_flex=0.5, t_end=0.5)
    b = hill.simulate_arm(scenario=hill.ArmScenario(q_flex=0.5, t_end=0.5))
    c = hill.simulate_arm(scenario={"q_flex": 0.5}, t_end=0.5)
    d = hill.simulate_arm(scenario=types.MappingProxyType({"q_flex": 0.5, "t_end": 0.5}))
    for other in (b, c, d):
        np.testing.assert_array_equal(a.t, other.t)
        np.testing.assert_array_equal(a.y, other.y)
        assert a.summary == other.summary
    assert a.t[-1] == pytest.approx(0.5)
    flexor = hill.Params.flexor_2014().replace(F_max=1000.0)
    weak = hill.simulate_arm(flexor=flexor)
    assert weak.summary["omega_max_deg_s"] < hill.simulate_arm().summary["omega_max_deg_s"]
    assert hill.ArmModel(flexor=flexor).scenario.flexor == flexor


@pytest.mark.parametrize("activation", ["first-order", "hatze"])
def test_activation_dynamics(activation: str) -> None:
    arm = hill.ArmModel(activation=activation)
    assert arm.dim == 6 and arm.y0.shape == (6,)
    run = hill.simulate_arm(activation=activation, t_eval=np.linspace(0, 1, 51))
    assert run.y.shape == (6, 51)
    sol = solve_ivp(arm.rhs, (0.0, 1.0), arm.y0, method="RK45", rtol=RTOL, atol=ATOL, t_eval=run.t)
    assert np.max(np.abs(sol.y[0] - run.phi)) < 1e-4
    # The activity rises from rest towards the stimulation.
    assert run.flexor_q[0] < run.flexor_q[-1]


def test_arm_model_repr_and_pickle() -> None:
    import pickle

    arm = hill.ArmModel("previous", q_flex=0.5)
    assert repr(arm) == "ArmModel('previous', scenario=ArmScenario(q_flex=0.5))"
    back = pickle.loads(pickle.dumps(arm))
    assert back.variant == "previous" and back.scenario == arm.scenario
    np.testing.assert_array_equal(back.rhs(0.0, arm.y0), arm.rhs(0.0, arm.y0))


# --- element work ----------------------------------------------------------------------------

WORK_KEYS = {"w_ce", "w_mtc", "d_sde", "de_see", "de_pee", "residual"}
INERTIA = 0.05  # kg m^2, docs/reference/arm-scenario.md#arm-mechanics


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_arm_work_obeys_the_energy_balance(model: str) -> None:
    # Until 0.15 s, while the arm still moves; a tight tolerance so the balance is sharp.
    run = hill.simulate_arm(model, t_end=0.15, rtol=1e-10, atol=1e-13, work=True)
    assert run.work is not None and set(run.work) == {"flexor", "extensor"}
    for name, w in run.work.items():
        assert set(w) == WORK_KEYS
        assert w["d_sde"] >= 0.0, f"{name}: the damper only dissipates"
        balance = w["w_ce"] - (w["w_mtc"] + w["de_see"] + w["de_pee"] + w["d_sde"])
        assert abs(balance) <= 1e-6 * abs(w["w_ce"]), (name, w)
        assert w["residual"] == pytest.approx(balance, abs=1e-12 * abs(w["w_ce"]))
    # Independent of the muscle model: I dphi2/dt2 = sum r F_MTC is the only torque and the
    # arm starts at rest, so the MTCs' work on the arm is its kinetic energy at the end.
    kinetic = 0.5 * INERTIA * run.omega[-1] ** 2
    assert kinetic > 1e-3
    total = run.work["flexor"]["w_mtc"] + run.work["extensor"]["w_mtc"]
    assert total == pytest.approx(kinetic, rel=1e-6)


def test_arm_work_is_opt_in_and_leaves_the_integration_unchanged() -> None:
    plain = hill.simulate_arm("haeufle2014", t_end=0.3)
    tracked = hill.simulate_arm("haeufle2014", t_end=0.3, work=True)
    assert plain.work is None and "work" in plain.keys()
    np.testing.assert_array_equal(plain.t, tracked.t)
    np.testing.assert_array_equal(plain.y, tracked.y)
    assert plain.nfev == tracked.nfev


def _hill_binary() -> Path | None:
    """The `hill` CLI built by cargo (CARGO_TARGET_DIR or the repository's target/)."""
    import os

    roots = [Path(os.environ["CARGO_TARGET_DIR"])] if "CARGO_TARGET_DIR" in os.environ else []
    roots.append(REPO / "target")
    for root in roots:
        for profile in ("debug", "release"):
            exe = root / profile / "hill"
            if exe.is_file():
                return exe
    return None


def test_arm_work_equals_the_cli() -> None:
    """Both front ends translate the same core call: the same numbers for the same scenario."""
    import json
    import subprocess

    exe = _hill_binary()
    if exe is None:
        pytest.skip("the hill CLI is not built (cargo build -p hill-cli)")
    args = ["arm", "--work", "--format", "json", "--activation", "first-order", "--t-end", "0.4"]
    done = subprocess.run([str(exe), *args], capture_output=True, text=True, check=True)
    for cli in json.loads(done.stdout)["runs"]:
        run = hill.simulate_arm(cli["model"], t_end=0.4, activation="first-order", work=True)
        assert run.work is not None
        for muscle, w in run.work.items():
            for key, value in w.items():
                # JSON carries the shortest round-trip repr: equal to the bit.
                assert cli[f"{muscle}_{key}_J"] == value, (cli["model"], muscle, key)

"""Exact derivatives from Python: evaluate(..., jacobian=True), residual, ArmModel.jac.

References are central differences of the value paths (independent of the analytic
code), the residual's defining property (zero at the l_CE-velocity evaluate returns),
and simulate_arm's own summary for the stiff-solver run.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _close import assert_close
from scipy.integrate import solve_ivp

import hill

FLEXOR = hill.Params.flexor_2014()
RNG = np.random.default_rng(14)


def random_states(n: int) -> tuple[np.ndarray, ...]:
    l_opt, l_see0 = FLEXOR.l_CEopt, FLEXOR.l_SEE0
    l_ce = l_opt * RNG.uniform(0.6, 1.5, n)
    l_mtc = l_ce + l_see0 * RNG.uniform(1.002, 1.07, n)
    dot_l_mtc = RNG.uniform(-1.0, 1.0, n)
    q = RNG.uniform(0.01, 1.0, n)
    return l_ce, l_mtc, dot_l_mtc, q


SCALES = np.array([FLEXOR.l_CEopt, FLEXOR.l_SEE0, 0.2, 1.0])


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_evaluate_jacobian_matches_central_differences(model: str) -> None:
    x = random_states(400)
    out = hill.evaluate(FLEXOR, *x, variant=model, jacobian=True)
    plain = hill.evaluate(FLEXOR, *x, variant=model)
    # The values of the dual-number evaluation (scalar path) and of the SIMD batch.
    assert_close(out.f_mtc, plain.f_mtc, FLEXOR, "f_mtc")
    assert out.d_dot_l_ce is not None and out.d_f_mtc is not None and out.kinks is not None
    assert out.d_dot_l_ce.shape == (400, 4) and out.d_f_mtc.shape == (400, 4)
    assert out.kinks.dtype == np.uint8
    # Keep states away from the non-smooth points (central differences straddle them).
    ok = (np.abs(plain.dot_l_ce) > 1e-3) & (out.kinks == 0)
    for j in range(4):
        h = 1e-6 * SCALES[j]
        up, down = list(x), list(x)
        up[j], down[j] = x[j] + h, x[j] - h
        hi, lo = hill.evaluate(FLEXOR, *up, variant=model), hill.evaluate(FLEXOR, *down, variant=model)
        for name in ("dot_l_ce", "f_mtc", "f_see", "f_ce"):
            fd = (getattr(hi, name) - getattr(lo, name)) / (2 * h)
            row = getattr(out, "d_" + name)
            scale = np.max(np.abs(row * SCALES), axis=1)
            err = np.abs(row[:, j] - fd) * SCALES[j]
            assert np.all(err[ok] <= 1e-6 * scale[ok] + 1e-12), (name, j, np.max(err[ok]))
    assert ok.sum() > 300


def test_jacobian_broadcasts_and_to_dict_lists_it() -> None:
    l_ce = np.full((2, 3), 0.09)
    out = hill.evaluate(FLEXOR, l_ce, 0.27, [[-0.1], [0.1]], 0.5, jacobian=True)
    assert out.d_f_mtc is not None and out.d_f_mtc.shape == (2, 3, 4)
    assert "d_f_ce" in out.to_dict() and "kinks" in out.to_dict()
    assert "d_f_ce" not in hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5).to_dict()
    assert hill.JACOBIAN_WRT == ("l_ce", "l_mtc", "dot_l_mtc", "q")


def test_branch_switch_is_flagged_at_rest() -> None:
    l_ce = hill.equilibrium_l_ce(FLEXOR, 0.264, 0.5)
    out = hill.evaluate(FLEXOR, l_ce, 0.264, 0.0, 0.5, jacobian=True)
    assert out.kinks is not None
    assert int(out.kinks) & hill.KINK_BRANCH_SWITCH
    assert hill.kink_names(int(out.kinks)) == ["branch_switch"]


def test_jacobian_errors_carry_the_index() -> None:
    with pytest.raises(hill.InvalidStateError, match="q") as info:
        hill.evaluate(FLEXOR, [0.09, 0.09], 0.27, 0.0, [0.5, 2.0], jacobian=True)
    assert info.value.index == 1


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_residual_vanishes_at_evaluate_and_its_gradient_matches_differences(model: str) -> None:
    l_ce, l_mtc, dot_l_mtc, q = random_states(300)
    v = hill.evaluate(FLEXOR, l_ce, l_mtc, dot_l_mtc, q, variant=model).dot_l_ce
    r, grad = hill.residual(FLEXOR, l_ce, v, l_mtc, dot_l_mtc, q, variant=model, jacobian=True)
    assert grad.shape == (300, 5)
    assert np.max(np.abs(r)) <= 1e-9 * FLEXOR.F_max
    x = [l_ce, v, l_mtc, dot_l_mtc, q]
    scales = np.array([FLEXOR.l_CEopt, 0.2, FLEXOR.l_SEE0, 0.2, 1.0])
    ok = np.abs(v) > 1e-3
    for j in range(5):
        h = 1e-6 * scales[j]
        up, down = list(x), list(x)
        up[j], down[j] = x[j] + h, x[j] - h
        fd = (hill.residual(FLEXOR, *up, variant=model) - hill.residual(FLEXOR, *down, variant=model)) / (2 * h)
        scale = np.max(np.abs(grad * scales), axis=1)
        err = np.abs(grad[:, j] - fd) * scales[j]
        assert np.all(err[ok] <= 1e-6 * scale[ok]), (j, np.max(err[ok]))
    assert hill.RESIDUAL_WRT == ("l_ce", "dot_l_ce", "l_mtc", "dot_l_mtc", "q")


def test_residual_rejects_a_non_finite_velocity() -> None:
    with pytest.raises(hill.HillError, match="dot_l_CE"):
        hill.residual(FLEXOR, 0.09, np.nan, 0.27, 0.0, 0.5)


@pytest.mark.parametrize("activation", hill.ACTIVATIONS)
def test_arm_jac_matches_central_differences(activation: str) -> None:
    model = hill.ArmModel("haeufle2014", activation=activation)
    run = hill.simulate_arm("haeufle2014", activation=activation, t_eval=np.linspace(0.01, 0.3, 15))
    scale = np.array([1.0, 10.0, 0.09, 0.09, 1.0, 1.0])[: model.dim]
    for k in range(run.t.size):
        y = run.y[:, k]
        if abs(run.flexor_dot_l_ce[k]) < 2e-3 or abs(run.extensor_dot_l_ce[k]) < 2e-3:
            continue
        # MuJoCo's muscle activation switches its time constant at u = act (a kink).
        if activation == "millard" and np.any(np.abs(y[4:] - [model.scenario.q_flex, model.scenario.q_ext]) < 1e-4):
            continue
        jac = model.jac(0.0, y)
        assert jac.shape == (model.dim, model.dim)
        for j in range(model.dim):
            h = 1e-7 * scale[j]
            e = np.zeros(model.dim)
            e[j] = h
            fd = (model.rhs(0.0, y + e) - model.rhs(0.0, y - e)) / (2 * h)
            rows = np.max(np.abs(jac * scale), axis=1)
            assert np.all(np.abs(jac[:, j] - fd) * scale[j] <= 1e-6 * rows + 1e-12), (j, jac[:, j], fd)


def test_arm_jac_rejects_a_wrong_state_length() -> None:
    with pytest.raises(hill.HillError, match="state length"):
        hill.ArmModel().jac(0.0, [0.0, 0.0, 0.1])


class _Counted:
    """model.rhs and model.jac that count their calls and keep the states jac is asked for."""

    def __init__(self, model: hill.ArmModel) -> None:
        self.model, self.rhs_calls = model, 0
        self.jac_states: list[np.ndarray] = []

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self.rhs_calls += 1
        return self.model.rhs(t, y)

    def jac(self, t: float, y: np.ndarray) -> np.ndarray:
        self.jac_states.append(np.array(y))
        return self.model.jac(t, y)


def _radau_summary(counted: _Counted, exact: bool) -> tuple[float, float, int, int]:
    """t_reach (s) and omega_max (deg/s) from a Radau run, with its nfev and njev."""
    phi_target = np.radians(135.0 - 1.0)

    def reach(t: float, y: np.ndarray) -> float:
        return float(y[0] - phi_target)

    reach.direction = 1  # type: ignore[attr-defined]
    sol = solve_ivp(
        counted.rhs,
        (0.0, 1.0),
        counted.model.y0,
        method="Radau",
        jac=counted.jac if exact else None,
        rtol=1e-9,
        atol=1e-11,
        events=reach,
        dense_output=True,
    )
    assert sol.success, sol.message
    t = np.linspace(0.0, 1.0, 100_001)
    omega = sol.sol(t)[1]
    return float(sol.t_events[0][0]), float(np.degrees(omega.max())), sol.nfev, sol.njev


def test_radau_with_the_exact_jacobian_reproduces_simulate_arm() -> None:
    """Radau with jac=model.jac: simulate_arm's summary, and no rhs calls spent on Jacobians.

    One might also expect fewer Jacobian evaluations (njev) than without jac. That does
    not hold, and cannot be made to hold honestly:
    - model.jac is the derivative of model.rhs at the states Radau asks for: it matches
      central differences to ~1e-9 of the row scale there (asserted below), except at
      t = 0, where both muscles rest exactly at the branch switch dl_CE/dt = 0 and the
      derivative is one-sided (the kink the Jacobian documents).
    - scipy's Radau re-evaluates J when its Newton iteration fails to converge, or
      needed more than 2 iterations at a rate above 1e-3 (radau.py, recompute_jac):
      set by step size and stiffness, not by J's error, and a forward-difference J
      (error ~1e-7) drives Newton as well as the exact one. So njev counts the same
      refreshes in both runs, and differs only where the two step sequences drift apart
      (1838 vs 1843 steps here): measured njev 25/28, 36/35 and 38/36 (jac/FD) at
      rtol 1e-6, 1e-8, 1e-9 (scipy 1.17). The tolerance changes the sign of the
      difference, not the mechanism.
    - What the exact J saves is the rhs calls of each finite-difference Jacobian: dim of
      them per njev (more when scipy's num_jac retries a too-small step), which scipy
      does not count in nfev: 13981 rhs calls for nfev 13837 and njev 36 here.
    The njev bound is a check of J's quality in use: with a wrong J, Newton converges
    slowly and Radau refreshes J nearly every step (columns 2-3 halved: njev 566 vs 36),
    while an accurate J stays within the drift of the step sequence, here bounded by
    max(4, njev_FD / 5).
    """
    model = hill.ArmModel("haeufle2014")
    ref = hill.simulate_arm("haeufle2014").summary
    exact = _Counted(model)
    t_reach, omega_max, nfev, njev = _radau_summary(exact, exact=True)
    assert abs(t_reach - ref["t_reach_s"]) <= 1e-3
    assert abs(omega_max - ref["omega_max_deg_s"]) <= 5e-3 * ref["omega_max_deg_s"]
    fd = _Counted(model)
    _, _, nfev_fd, njev_fd = _radau_summary(fd, exact=False)
    print(f"Radau: jac=model.jac nfev={nfev} njev={njev}; finite differences nfev={nfev_fd} njev={njev_fd}")
    # Every rhs call with jac= is one Radau needs; without it, at least dim more per Jacobian.
    assert exact.rhs_calls == nfev and len(exact.jac_states) == njev
    assert fd.rhs_calls >= nfev_fd + model.dim * njev_fd and not fd.jac_states
    assert njev <= njev_fd + max(4, njev_fd // 5), (njev, njev_fd)
    # The exact Jacobian is the derivative at the states Radau asked for (kinks aside).
    scale = np.array([1.0, 10.0, 0.09, 0.09])
    checked = 0
    for y in exact.jac_states:
        s = model.muscle_samples(y)
        if abs(s["flexor_dot_l_ce"]) < 1e-6 or abs(s["extensor_dot_l_ce"]) < 1e-6:
            continue  # at rest on the branch switch (t = 0): one-sided
        jac = model.jac(0.0, y)
        rows = np.max(np.abs(jac * scale), axis=1)
        for j in range(4):
            e = np.zeros(4)
            e[j] = 1e-7 * scale[j]
            fd_col = (model.rhs(0.0, y + e) - model.rhs(0.0, y - e)) / (2 * e[j])
            assert np.all(np.abs(jac[:, j] - fd_col) * scale[j] <= 1e-6 * rows + 1e-12), (j, y)
        checked += 1
    assert checked >= njev - 1, (checked, njev)  # only the start is skipped


@pytest.mark.parametrize("method", ["BDF", "LSODA"])
def test_other_stiff_solvers_accept_the_jacobian(method: str) -> None:
    model = hill.ArmModel("haeufle2014")
    sol = solve_ivp(model.rhs, (0.0, 0.5), model.y0, method=method, jac=model.jac, rtol=1e-7, atol=1e-9)
    assert sol.success and sol.njev > 0
    ref = hill.simulate_arm("haeufle2014", t_eval=[0.5])
    assert abs(sol.y[0, -1] - ref.phi[-1]) <= 1e-3 * abs(ref.phi[-1])


def _tracking_cost(q_flex: float, q_ext: float) -> float:
    """J = 1/T integral_0^T (phi - 135 deg)^2 dt over T = 0.6 s, from hill.simulate_arm.

    simulate_arm is hill-core's own Dormand-Prince run (no Python sensitivities); the
    integral is the trapezoidal rule on 0.1 ms samples of its dense output.
    """
    t = np.linspace(0.0, 0.6, 6001)
    run = hill.simulate_arm("haeufle2014", q_flex=q_flex, q_ext=q_ext, t_eval=t, rtol=1e-9, atol=1e-12)
    e2 = (run.phi - np.radians(135.0)) ** 2
    return float(np.sum(0.5 * (e2[1:] + e2[:-1]) * np.diff(t)) / 0.6)


@pytest.mark.parametrize("optimiser", ["casadi", "scipy"])
def test_optimal_elbow_example_finds_a_better_control_with_exact_gradients(tmp_path: Path, optimiser: str) -> None:
    """The example (CasADi/IPOPT, or its L-BFGS-B fallback without casadi) improves on the default.

    Checked independently of its sensitivity integration: the printed activities,
    re-simulated by simulate_arm, give a lower tracking cost than the default ones, and
    the printed costs agree with those re-simulations. The "scipy" case hides casadi
    from the example (casadi is the optional extra "optimal").
    """
    pytest.importorskip("matplotlib")
    if optimiser == "casadi":
        pytest.importorskip("casadi")
    script = Path(__file__).resolve().parents[2] / "examples" / "optimal_elbow.py"
    no_deprecations = ["-W", "error::DeprecationWarning"]
    hide = "import sys, runpy; sys.modules['casadi'] = None; sys.argv = sys.argv[1:]; "
    run_script = ["-c", hide + "runpy.run_path(sys.argv[0], run_name='__main__')"] if optimiser == "scipy" else []
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, *no_deprecations, *run_script, str(script), str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    png = tmp_path / "optimal_elbow.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The exact gradient (through the Callback's Jacobian) agrees with central differences ...
    exact, fd = re.findall(r"\[([^\]]+)\]", result.stdout.splitlines()[0])
    np.testing.assert_allclose(np.array(exact.split(), float), np.array(fd.split(), float), rtol=1e-5)
    # ... the optimiser is the one asked for ...
    if optimiser == "casadi":
        assert "optimiser casadi/IPOPT" in result.stdout and "Solve_Succeeded" in result.stdout
    else:
        assert "optimiser scipy L-BFGS-B" in result.stdout
    # ... and its optimum beats the scenario's default activities when re-simulated.
    found = re.findall(r"q_flex = ([0-9.]+), q_ext = ([0-9.]+): J = ([0-9.]+) rad", result.stdout)
    assert len(found) == 2, result.stdout
    (q0, q0e, j0), (q1, q1e, j1) = [tuple(map(float, row)) for row in found]
    assert (q0, q0e) == (0.66, 0.12)
    assert 0.01 <= q1 <= 1.0 and 0.01 <= q1e <= 1.0
    ref0, ref1 = _tracking_cost(q0, q0e), _tracking_cost(q1, q1e)
    assert ref1 < 0.95 * ref0, (ref0, ref1)
    np.testing.assert_allclose([j0, j1], [ref0, ref1], rtol=2e-3)

"""Optimal constant flexor/extensor activities: 45 deg -> 135 deg and hold, fastest.

Usage: python examples/optimal_elbow.py [OUTPUT_DIR]
(or set HILL_EXAMPLES_OUT; default: the current directory). Writes optimal_elbow.png
and prints the optimum next to the scenario's default activities.

What only derivatives make possible: the cost

    J(u) = 1/T * integral_0^T (phi(t) - phi_des)^2 dt        (rad^2)

of the elbow-arm scenario (arm-scenario.md; activities u = (q_flex, q_ext), no
activation dynamics) is minimised by scipy.optimize with its *exact* gradient. The
gradient comes from the forward sensitivity equations

    y' = f(y, u),   S' = (df/dy) S + df/du,   S = dy/du  (4 x 2),   S(0) = dy0/du

integrated alongside the arm, with df/dy = ArmModel.jac and df/du = ArmModel.jac_u
(hill-core's analytic Jacobians through both muscles, their path geometry and the
eccentric branch). dy0/du, the sensitivity of the static-equilibrium start, is the
implicit derivative -(dR/dq)/(dR/dl_CE) of the initial condition, from the exact
gradient of the force-balance residual R (hill.residual; at rest R is the static
imbalance of section 2.6).
A finite-difference check of the gradient is printed too.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.optimize import minimize  # noqa: E402

import hill  # noqa: E402

T_END = 0.6  # s, horizon of the cost
PHI_DES = np.radians(135.0)
Q_MIN = 0.01  # lower bound of each activity (above q_0)


def output_dir() -> Path:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out.mkdir(parents=True, exist_ok=True)
    return out


def model_for(u: np.ndarray) -> hill.ArmModel:
    return hill.ArmModel("haeufle2014", q_flex=float(u[0]), q_ext=float(u[1]))


def initial_sensitivity(model: hill.ArmModel, y0: np.ndarray, u: np.ndarray) -> np.ndarray:
    """dy0/du: each muscle's equilibrium l_CE(q) moves with its own activity.

    At rest (dl_CE/dt = dl_MTC/dt = 0) the force-balance residual R is the static
    imbalance F_SEE - F_PEE - q F_isom F_max whose root is l_CE(0), so by the implicit
    function theorem dl_CE/dq = -(dR/dq)/(dR/dl_CE), with hill.residual's exact gradient.
    """
    s0 = np.zeros((4, 2))
    scenario = model.scenario
    phi0 = y0[0]
    muscles = [(scenario.flexor, scenario.flex_lmtc, 2), (scenario.extensor, scenario.ext_lmtc, 3)]
    for k, (params, poly, idx) in enumerate(muscles):
        l_mtc = poly[0] + poly[1] * phi0 + poly[2] * phi0**2
        _, grad = hill.residual(params, y0[idx], 0.0, l_mtc, 0.0, u[k], jacobian=True)
        s0[idx, k] = -grad[4] / grad[0]  # RESIDUAL_WRT: l_ce, dot_l_ce, l_mtc, dot_l_mtc, q
    return s0


def cost_and_gradient(u: np.ndarray) -> tuple[float, np.ndarray, object]:
    """J(u) and dJ/du from one integration of the arm with its sensitivities."""
    model = model_for(u)
    y0 = model.y0
    s0 = initial_sensitivity(model, y0, u)

    def augmented(t: float, z: np.ndarray) -> np.ndarray:
        y, s = z[:4], z[4:12].reshape(4, 2)
        dy = model.rhs(t, y)
        ds = model.jac(t, y) @ s + model.jac_u(t, y)
        e = y[0] - PHI_DES
        return np.concatenate([dy, ds.ravel(), [e * e, 2 * e * s[0, 0], 2 * e * s[0, 1]]])

    z0 = np.concatenate([y0, s0.ravel(), np.zeros(3)])
    sol = solve_ivp(augmented, (0.0, T_END), z0, method="RK45", rtol=1e-8, atol=1e-10, dense_output=True)
    assert sol.success, sol.message
    end = sol.y[:, -1]
    return end[12] / T_END, end[13:15] / T_END, sol


def main() -> Path:
    u0 = np.array([0.66, 0.12])  # the scenario's default activities
    j0, g0, _ = cost_and_gradient(u0)
    h = 1e-6
    fd = np.array(
        [(cost_and_gradient(u0 + h * e)[0] - cost_and_gradient(u0 - h * e)[0]) / (2 * h) for e in np.eye(2)]
    )
    print(f"gradient at the default activities: exact {g0}, central differences {fd}")

    result = minimize(
        lambda u: cost_and_gradient(u)[:2],
        u0,
        jac=True,
        method="L-BFGS-B",
        bounds=[(Q_MIN, 1.0), (Q_MIN, 1.0)],
        options={"maxiter": 60},
    )
    u_opt = result.x
    j_opt, _, sol_opt = cost_and_gradient(u_opt)
    _, _, sol0 = cost_and_gradient(u0)
    t = np.linspace(0.0, T_END, 6001)
    for label, u, j, sol in [("default", u0, j0, sol0), ("optimum", u_opt, j_opt, sol_opt)]:
        phi = np.degrees(sol.sol(t)[0])
        t_reach = t[np.argmax(phi >= 134.0)]  # the scenario's reach tolerance of 1 deg
        print(
            f"{label:8s} q_flex = {u[0]:.4f}, q_ext = {u[1]:.4f}: J = {j:.5f} rad^2, "
            f"t_reach = {t_reach * 1e3:.1f} ms, overshoot = {phi.max() - 135.0:.1f} deg"
        )
    print(f"({result.nit} iterations, {result.nfev} cost+gradient evaluations, {result.message})")

    fig, ax = plt.subplots(figsize=(7, 4))
    for sol, label, style in [
        (sol0, f"default q = ({u0[0]:.2f}, {u0[1]:.2f})", "--"),
        (sol_opt, f"optimum q = ({u_opt[0]:.3f}, {u_opt[1]:.3f})", "-"),
    ]:
        ax.plot(t, np.degrees(sol.sol(t)[0]), style, label=label)
    ax.axhline(135.0, color="k", lw=0.8, ls=":", label="target 135 deg")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("elbow angle (deg)")
    ax.set_title("Constant activities minimising the tracking error (exact gradients)")
    ax.legend(loc="lower right")
    fig.tight_layout()
    path = output_dir() / "optimal_elbow.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

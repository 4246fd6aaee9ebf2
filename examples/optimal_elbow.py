"""
The optimal elbow: exact gradients for IPOPT
============================================

Optimal constant flexor/extensor activities with CasADi: 45 deg -> 135 deg and hold,
fastest.

Usage: ``python examples/optimal_elbow.py [OUTPUT_DIR]``
(or set ``HILL_EXAMPLES_OUT``; default: the current directory). Writes optimal_elbow.png
and prints the optimum next to the scenario's default activities.
Needs casadi (pip install "hill-muscle[optimal]"); without it the same objective and
gradient go to scipy.optimize's L-BFGS-B instead (the output says which optimiser ran).

What only derivatives make possible: the cost ::

    J(u) = 1/T * integral_0^T (phi(t) - phi_des)^2 dt        (rad^2)

of the elbow-arm scenario (docs/reference/arm-scenario.md; activities u = (q_flex, q_ext), constant over
the run, no activation dynamics) is minimised by IPOPT (bundled with CasADi) with bounds
Q_MIN <= q <= 1 and a limited-memory Hessian. J is a casadi.Callback whose Jacobian
(has_jacobian / get_jacobian) is a second Callback returning hill's exact gradient,
from the forward sensitivity equations ::

    y' = f(y, u),   S' = (df/dy) S + df/du,   S = dy/du  (4 x 2),   S(0) = dy0/du

integrated alongside the arm, with df/dy = ArmModel.jac and df/du = ArmModel.jac_u
(hill-core's analytic Jacobians through both muscles, their path geometry and the
eccentric branch). dy0/du, the sensitivity of the static-equilibrium start, is the
implicit derivative -(dR/dq)/(dR/dl_CE) of the initial condition, from the exact
gradient of the force-balance residual R (hill.residual; at rest R is the static
imbalance of section 2.6). The gradient CasADi computes through the Callback is printed
next to central differences of the cost.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import hill  # noqa: E402

try:
    import casadi as ca

    HAVE_CASADI = True
except ImportError:  # the scipy fallback below
    HAVE_CASADI = False

T_END = 0.6  # s, horizon of the cost
PHI_DES = np.radians(135.0)
Q_MIN = 0.01  # lower bound of each activity (above q_0)
U_DEFAULT = np.array([0.66, 0.12])  # the scenario's default activities
IPOPT_OPTIONS = {
    "ipopt.hessian_approximation": "limited-memory",  # quasi-Newton: no second derivatives
    "ipopt.tol": 1e-6,  # J is an adaptive integral (rtol 1e-8): tighter only adds line-search noise
    "ipopt.max_iter": 60,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",  # no banner
    "ipopt.bound_relax_factor": 0.0,  # activities stay in [Q_MIN, 1] (hill rejects q > 1)
}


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


class Run:
    """One integration of the arm and its sensitivities under constant activities u.

    Attributes cost (J, rad^2), gradient (dJ/du, shape (2,)) and sol (solve_ivp's
    result with dense output; sol.sol(t)[0] is phi in rad).
    """

    def __init__(self, u: np.ndarray) -> None:
        model = model_for(u)
        y0 = model.y0

        def augmented(t: float, z: np.ndarray) -> np.ndarray:
            y, s = z[:4], z[4:12].reshape(4, 2)
            ds = model.jac(t, y) @ s + model.jac_u(t, y)
            e = y[0] - PHI_DES
            return np.concatenate([model.rhs(t, y), ds.ravel(), [e * e], 2 * e * s[0]])

        z0 = np.concatenate([y0, initial_sensitivity(model, y0, u).ravel(), np.zeros(3)])
        self.sol = solve_ivp(augmented, (0.0, T_END), z0, method="RK45", rtol=1e-8, atol=1e-10, dense_output=True)
        assert self.sol.success, self.sol.message
        self.cost = float(self.sol.y[12, -1]) / T_END
        self.gradient: np.ndarray = self.sol.y[13:15, -1] / T_END


class Problem:
    """J(u) and dJ/du, one integration per distinct u (the last one is cached)."""

    def __init__(self) -> None:
        self.evaluations = 0
        self._last: tuple[bytes, Run] | None = None

    def run(self, u: np.ndarray) -> Run:
        u = np.asarray(u, dtype=float).ravel()
        if self._last is None or self._last[0] != u.tobytes():
            self.evaluations += 1
            self._last = (u.tobytes(), Run(u))
        return self._last[1]


if HAVE_CASADI:

    class CostGradient(ca.Callback):
        """dJ/du as a CasADi function of (u, J): the Jacobian of Cost."""

        def __init__(self, problem: Problem, n: int, name: str, opts: Mapping[str, Any]) -> None:
            ca.Callback.__init__(self)
            self.problem, self.n = problem, n
            self.construct(name, opts)

        def get_n_in(self) -> int:
            return 2  # u and the nominal output J

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense(self.n, 1) if i == 0 else ca.Sparsity.dense(1, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return ca.Sparsity.dense(1, self.n)

        def eval(self, arg: Sequence[Any]) -> list[Any]:
            return [ca.DM(self.problem.run(np.array(arg[0])).gradient).T]

    class Cost(ca.Callback):
        """J(u) as a CasADi function whose Jacobian is hill's exact gradient."""

        def __init__(self, problem: Problem, n: int, name: str = "J") -> None:
            ca.Callback.__init__(self)
            self.problem, self.n = problem, n
            self.construct(name, {})

        def get_n_in(self) -> int:
            return 1

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense(self.n, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return ca.Sparsity.dense(1, 1)

        def eval(self, arg: Sequence[Any]) -> list[Any]:
            return [self.problem.run(np.array(arg[0])).cost]

        def has_jacobian(self) -> bool:
            return True

        def get_jacobian(
            self, name: str, inames: Sequence[str], onames: Sequence[str], opts: Mapping[str, Any]
        ) -> Any:
            self._jac = CostGradient(self.problem, self.n, name, opts)  # CasADi keeps no reference
            return self._jac


def casadi_gradient(problem: Problem, u: np.ndarray) -> np.ndarray:
    """dJ/du as CasADi differentiates the Callback (or Run's gradient without CasADi)."""
    if not HAVE_CASADI:
        return problem.run(u).gradient
    cost = Cost(problem, u.size)
    x = ca.MX.sym("u", u.size)
    grad = ca.Function("grad", [x], [ca.jacobian(cost(x), x)])
    return np.array(grad(u)).ravel()


def optimise(problem: Problem, u0: np.ndarray) -> tuple[np.ndarray, str]:
    """Minimise J over activities in [Q_MIN, 1] from u0; return u and a status line."""
    if not HAVE_CASADI:
        from scipy.optimize import minimize

        res = minimize(
            lambda u: (problem.run(u).cost, problem.run(u).gradient),
            u0,
            jac=True,
            method="L-BFGS-B",
            bounds=[(Q_MIN, 1.0)] * u0.size,
            options={"maxiter": 60},
        )
        return res.x, f"optimiser scipy L-BFGS-B: {res.nit} iterations, {res.message}"
    cost = Cost(problem, u0.size)
    x = ca.MX.sym("u", u0.size)
    nlp: dict[str, Any] = {"x": x, "f": cost(x)}
    opts: dict[str, Any] = {**IPOPT_OPTIONS, "print_time": False}
    solver = ca.nlpsol("optimal_elbow", "ipopt", nlp, opts)
    sol = solver(x0=u0, lbx=Q_MIN, ubx=1.0)
    stats = solver.stats()
    return np.array(sol["x"]).ravel(), (
        f"optimiser casadi/IPOPT: {stats['iter_count']} iterations, {stats['return_status']}"
    )


def main() -> Path:
    problem = Problem()
    g0 = casadi_gradient(problem, U_DEFAULT)
    h = 1e-6
    fd = np.array(
        [(problem.run(U_DEFAULT + h * e).cost - problem.run(U_DEFAULT - h * e).cost) / (2 * h) for e in np.eye(2)]
    )
    print(f"gradient at the default activities: exact {g0}, central differences {fd}")

    u_opt, status = optimise(problem, U_DEFAULT)
    t = np.linspace(0.0, T_END, 6001)
    runs = [("default", U_DEFAULT, Run(U_DEFAULT)), ("optimum", u_opt, Run(u_opt))]
    for label, u, run in runs:
        phi = np.degrees(run.sol.sol(t)[0])
        t_reach = t[np.argmax(phi >= 134.0)]  # the scenario's reach tolerance of 1 deg
        print(
            f"{label:8s} q_flex = {u[0]:.4f}, q_ext = {u[1]:.4f}: J = {run.cost:.5f} rad^2, "
            f"t_reach = {t_reach * 1e3:.1f} ms, overshoot = {phi.max() - 135.0:.1f} deg"
        )
    print(f"{status}; {problem.evaluations} integrations with sensitivities in all")

    fig, ax = plt.subplots(figsize=(7, 4))
    for (label, u, run), style in zip(runs, ["--", "-"]):
        ax.plot(t, np.degrees(run.sol.sol(t)[0]), style, label=f"{label} q = ({u[0]:.3f}, {u[1]:.3f})")
    ax.axhline(135.0, color="k", lw=0.8, ls=":", label="target 135 deg")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("elbow angle (deg)")
    ax.set_title("Constant activities minimising the tracking error (IPOPT, exact gradients)")
    ax.legend(loc="lower right")
    fig.tight_layout()
    path = output_dir() / "optimal_elbow.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

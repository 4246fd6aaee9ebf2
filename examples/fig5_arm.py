"""
The elbow-arm scenario (Fig. 5)
===============================

The elbow-arm scenario with both models (the look of the paper's Fig. 5).

Usage: ``python examples/fig5_arm.py [OUTPUT_DIR]``
(or set ``HILL_EXAMPLES_OUT``; default: the current directory). Writes fig5_arm.png and
prints the side-by-side table next to the paper's numbers (its unpublished arm
geometry differs, so equality is not expected;
docs/reference/arm-scenario.md#arm-results-of-the-paper).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hill  # noqa: E402

PAPER = hill.PAPER  # variant -> (t_reach in s, omega_max in deg/s), paper section 3


def output_dir() -> Path:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out.mkdir(parents=True, exist_ok=True)
    return out


def main() -> Path:
    t = np.linspace(0.0, 1.0, 1001)
    runs = {variant: hill.simulate_arm(variant, t_eval=t) for variant in hill.VARIANTS}
    scenario = hill.ArmScenario()
    styles = {"haeufle2014": ("C0", "-", "Haeufle et al. 2014"), "previous": ("C3", "--", "previous model")}

    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.4), sharex=True, constrained_layout=True)
    (ax_phi, ax_omega), (ax_flex, ax_ext) = axes
    for variant, run in runs.items():
        color, ls, label = styles[variant]
        ax_phi.plot(run.t, run.phi_deg, color=color, ls=ls, label=label)
        ax_omega.plot(run.t, run.omega_deg_s, color=color, ls=ls, label=label)
        ax_flex.plot(run.t, run.flexor_f_mtc, color=color, ls=ls, label=label)
        ax_ext.plot(run.t, run.extensor_f_mtc, color=color, ls=ls, label=label)
        t_reach = run.summary["t_reach_s"]
        if t_reach is not None:
            ax_phi.axvline(t_reach, color=color, lw=0.7, ls=":")
        eccentric = run.extensor_branch == hill.BRANCH_ECCENTRIC
        if variant == "haeufle2014" and eccentric.any():
            ax_ext.fill_between(run.t, 0, 1, where=eccentric, transform=ax_ext.get_xaxis_transform(),
                                color=color, alpha=0.08, lw=0, label="2014: extensor eccentric")  # fmt: skip
    ax_phi.axhline(scenario.phi_des_deg, color="0.5", lw=0.8)
    ax_phi.set_ylabel("elbow angle φ (°)")
    ax_omega.set_ylabel("angular velocity φ̇ (°/s)")
    ax_flex.set_ylabel("flexor $F_{MTC}$ (N)")
    ax_ext.set_ylabel("extensor $F_{MTC}$ (N)")
    for ax in axes[1]:
        ax.set_xlabel("time t (s)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Elbow movement, q_flex = {scenario.q_flex}, q_ext = {scenario.q_ext} (paper, Fig. 5)")
    path = output_dir() / "fig5_arm.png"
    fig.savefig(path, dpi=150)

    print(f"{'model':<12} {'t_reach (s)':>12} {'paper':>6} {'ω_max (°/s)':>12} {'paper':>6}")
    for variant, run in runs.items():
        s = run.summary
        reach = "never" if s["t_reach_s"] is None else f"{s['t_reach_s']:.3f}"
        print(f"{variant:<12} {reach:>12} {PAPER[variant][0]:>6} {s['omega_max_deg_s']:>12.1f} {PAPER[variant][1]:>6}")
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

"""
The site elbow in MuJoCo
========================

The site elbow (docs/reference/site-elbow.md#site-elbow-in-mujoco) in MuJoCo driven by hill.mujoco.MuscleSet, against
hill.simulate_arm on the same geometry.

Usage: ``python examples/mujoco_elbow.py [OUTPUT_DIR]``
(needs: ``pip install "hill-muscle[mujoco,plot]"``)
Writes mujoco_elbow.png (phi, omega and both tensions, MuJoCo vs hill) for both models and
prints the comparison figures and the per-step cost of the muscles.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import hill  # noqa: E402
import hill.mujoco  # noqa: E402

Q = {"flexor": 0.66, "extensor": 0.12}


def run_mujoco(variant: str, t_end: float = 1.0) -> dict[str, np.ndarray]:
    model = mujoco.MjModel.from_xml_string(hill.mujoco.site_elbow_xml())
    data = mujoco.MjData(model)
    muscles = hill.mujoco.MuscleSet(
        model, {"flexor": hill.Params.flexor_2014(), "extensor": hill.Params.extensor_2014()},
        variant=variant, activation=None,
    )
    data.qpos[0] = math.radians(45)
    muscles.reset(data, q=Q)
    n = round(t_end / model.opt.timestep)
    out = {k: np.empty(n + 1) for k in ("t", "phi_deg", "omega_deg_s", "flexor_f_mtc", "extensor_f_mtc")}

    def record(k: int) -> None:
        out["t"][k], out["phi_deg"][k] = data.time, math.degrees(data.qpos[0])
        out["omega_deg_s"][k] = math.degrees(data.qvel[0])
        out["flexor_f_mtc"][k], out["extensor_f_mtc"][k] = muscles.f_mtc

    record(0)
    start = time.perf_counter()
    for k in range(1, n + 1):
        muscles.step(data, q=Q)
        record(k)
    print(f"{variant}: {n} MuJoCo steps with muscles and recording in {time.perf_counter() - start:.2f} s")
    return out


def main() -> None:
    out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    for col, variant in enumerate(("haeufle2014", "previous")):
        mj = run_mujoco(variant)
        ref = hill.simulate_arm(variant, geometry="sites", rtol=1e-9, atol=1e-12, t_eval=mj["t"][::10])
        print(
            f"  omega_max {mj['omega_deg_s'].max():.2f} (MuJoCo) vs {ref.summary['omega_max_deg_s']:.2f} deg/s (hill); "
            f"phi(1 s) {mj['phi_deg'][-1]:.3f} vs {ref.summary['phi_end_deg']:.3f} deg"
        )
        panels = [
            ("phi_deg", ref.phi_deg, "phi (deg)"),
            ("omega_deg_s", ref.omega_deg_s, "omega (deg/s)"),
        ]
        for row, (key, r, label) in enumerate(panels):
            ax = axes[row, col]
            ax.plot(mj["t"], mj[key], label="MuJoCo + hill.mujoco")
            ax.plot(ref.t, r, "--", label="hill.simulate_arm (sites)")
            ax.set_ylabel(label)
        ax = axes[2, col]
        for m in ("flexor", "extensor"):
            ax.plot(mj["t"], mj[f"{m}_f_mtc"], label=f"{m} (MuJoCo)")
            ax.plot(ref.t, ref[f"{m}_f_mtc"], "--", label=f"{m} (hill)")
        ax.set_ylabel("F_MTC (N)")
        ax.set_xlabel("t (s)")
        axes[0, col].set_title(variant)
    axes[0, 0].legend()
    axes[2, 0].legend(fontsize="small")
    fig.tight_layout()
    path = out_dir / "mujoco_elbow.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

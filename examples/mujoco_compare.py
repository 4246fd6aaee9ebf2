"""
MuJoCo's muscles and Haeufle muscles on one skeleton
=====================================================

A six-muscle planar arm (shoulder and elbow flexors and extensors, two biarticular
muscles, tendons wrapping over the joints) with MuJoCo's own ``<muscle>`` actuators,
and the same model after ``hill.mujoco.convert``: every muscle becomes a Haeufle muscle
(the ``hill.muscle`` plugin) with MuJoCo's activation dynamics (``activation="first-order"``)
and the parameters of the mapping (F_max = F0, l_CEopt = L0, l_SEE0 = LT). Both run the
same excitation pattern with plain ``mujoco.mj_step`` (Euler, 1 ms): flexors, then
extensors, then co-contraction.

Usage: ``python examples/mujoco_compare.py [OUTPUT_DIR]``
(needs: ``pip install "hill-muscle[mujoco,plot]"``)
Writes mujoco_compare.png: the joint angles of both models over time, and each model's
normalised CE length (MuJoCo: the fibre length of its rigid tendon, ``L``; hill:
``l_CE/l_CEopt``) for the elbow muscles.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import hill.mujoco as hm  # noqa: E402

T_END = 1.5
MUSCLES = ("shoulder_flexor", "shoulder_extensor", "elbow_flexor", "elbow_extensor", "biarticular_flexor", "biarticular_extensor")


def excitation(t: float) -> np.ndarray:
    """Flexors for 0.5 s, then extensors, then all muscles at 0.3."""
    flexors, extensors = np.array([1, 0, 1, 0, 1, 0], float), np.array([0, 1, 0, 1, 0, 1], float)
    if t < 0.5:
        return 0.05 + 0.55 * flexors
    if t < 1.0:
        return 0.05 + 0.55 * extensors
    return np.full(6, 0.3)


def run(model: Any, fibre: Callable[[Any, Any], np.ndarray]) -> dict[str, np.ndarray]:
    """Run `model` from the same pose with the excitation pattern; record t, qpos and `fibre`."""
    data = mujoco.MjData(model)
    data.qpos[:] = (0.2, 0.6)
    n = round(T_END / model.opt.timestep)
    out = {"t": np.empty(n), "q": np.empty((n, 2)), "fibre": np.empty((n, 6))}
    for k in range(n):
        data.ctrl[:] = excitation(data.time)
        mujoco.mj_step(model, data)
        out["t"][k], out["q"][k] = data.time, data.qpos
        out["fibre"][k] = fibre(model, data)
    return out


def main() -> None:
    out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out_dir.mkdir(parents=True, exist_ok=True)
    xml = hm.planar_arms_xml(6)
    native = mujoco.MjModel.from_xml_string(xml)
    converted = hm.convert(xml, activation="first-order").compile()

    # MuJoCo's normalised fibre length L = r0 + (l - lmin)/L0 (mju_muscleGain).
    g, lr = native.actuator_gainprm, native.actuator_lengthrange
    l0 = (lr[:, 1] - lr[:, 0]) / (g[:, 1] - g[:, 0])

    def mujoco_fibre(model: Any, data: Any) -> np.ndarray:
        return g[:, 0] + (data.actuator_length - lr[:, 0]) / l0

    def hill_fibre(model: Any, data: Any) -> np.ndarray:
        return hm.state(model, data)["l_ce"] / l0  # l_CEopt = L0

    runs = {"MuJoCo <muscle>": run(native, mujoco_fibre), "Haeufle (hill.muscle)": run(converted, hill_fibre)}
    fig, (ax_q, ax_l) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for (label, r), style in zip(runs.items(), ("--", "-")):
        for j, joint in enumerate(("shoulder", "elbow")):
            ax_q.plot(r["t"], np.degrees(r["q"][:, j]), style, color=f"C{j}", label=f"{joint}, {label}")
        for i in (2, 3):
            ax_l.plot(r["t"], r["fibre"][:, i], style, color=f"C{i}", label=f"{MUSCLES[i].replace('_', ' ')}, {label}")
        print(f"{label}: shoulder {np.degrees(r['q'][-1, 0]):7.2f} deg, elbow {np.degrees(r['q'][-1, 1]):7.2f} deg at t = {T_END} s")
    for t in (0.5, 1.0):
        for ax in (ax_q, ax_l):
            ax.axvline(t, color="0.8", lw=0.8)
    ax_q.set_ylabel("joint angle (deg)")
    ax_l.set_ylabel("CE length / optimal length")
    ax_l.set_xlabel("time (s)")
    ax_q.legend(fontsize=8, ncol=2)
    ax_l.legend(fontsize=8, ncol=2)
    ax_q.set_title("flexors | extensors | co-contraction")
    fig.tight_layout()
    fig.savefig(out_dir / "mujoco_compare.png", dpi=120)
    print(f"wrote {out_dir / 'mujoco_compare.png'}")


if __name__ == "__main__":
    main()

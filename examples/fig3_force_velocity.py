"""
Force–velocity relation (Fig. 3c)
=================================

The force-velocity relation of the contractile element, both models (the look of the
paper's Fig. 3c).

Usage: ``python examples/fig3_force_velocity.py [OUTPUT_DIR]``
(or set ``HILL_EXAMPLES_OUT``; default: the current directory). Writes
fig3_force_velocity.png.

The curve is traced the way the muscle itself moves along it: the CE is held at its
optimal length and the tendon is stretched from slack to twice F_max, with the MTC at
rest (dl_MTC/dt = 0). For each tendon force, hill.evaluate solves the force balance of
Eq. 1 for dl_CE/dt, so every (dl_CE/dt, F_CE) pair lies on the model's force-velocity
relation: the 2014 model switches to the eccentric hyperbola (Eq. 8) for lengthening,
the previous model continues the concentric one (Eq. 3).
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


def output_dir() -> Path:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out.mkdir(parents=True, exist_ok=True)
    return out


def main() -> Path:
    p = hill.Params.flexor_2014()
    l_ce = p.l_CEopt
    # Tendon length from slack to well into the linear region (F_SEE up to ~2 F_max).
    l_see = p.l_SEE0 * (1.0 + np.linspace(0.0, 0.2, 4001))
    styles = {"haeufle2014": ("C0", "-", "Haeufle et al. 2014"), "previous": ("C3", "--", "previous model")}
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    for q in (1.0, 0.5):
        for variant, (color, ls, label) in styles.items():
            out = hill.evaluate(p, l_ce, l_ce + l_see, 0.0, q, variant=variant)
            v = out.dot_l_ce / p.l_CEopt
            order = np.argsort(v)
            keep = (v[order] > -12) & (v[order] < 6) & (out.f_ce[order] / p.F_max < 2.5)
            ax.plot(
                v[order][keep],
                out.f_ce[order][keep] / p.F_max,
                color=color,
                ls=ls,
                lw=1.8 if q == 1.0 else 1.1,
                label=f"{label}, q = {q:g}",
            )
        f_isom = float(hill.evaluate(p, l_ce, l_ce + p.l_SEE0 * 1.05, 0.0, q).f_isom)
        ax.axhline(p.F_eccentric * q * f_isom, color="0.6", lw=0.8, ls=":")
        ax.plot([0.0], [q * f_isom], "o", color="k", ms=3)
    ax.axvline(0.0, color="0.3", lw=0.6)
    ax.text(5.8, p.F_eccentric + 0.03, "F_e q F_isom (asymptote)", ha="right", va="bottom", fontsize=8, color="0.4")
    ax.set_xlabel(r"$\dot l_{CE} / l_{CE,opt}$  (1/s)   [< 0: shortening]")
    ax.set_ylabel(r"$F_{CE} / F_{max}$")
    ax.set_title("Force-velocity relation of the CE (flexor, $l_{CE} = l_{CE,opt}$)")
    ax.set_xlim(-12, 6)
    ax.set_ylim(0, 2.0)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    path = output_dir() / "fig3_force_velocity.png"
    fig.savefig(path, dpi=150)
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

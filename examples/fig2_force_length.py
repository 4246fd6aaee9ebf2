"""
Force–length relations (Fig. 2)
===============================

The force-length relation of the contractile element, F_isom (Eq. 2), and the force of
the parallel elastic element, F_PEE (Eq. 12), of the 2014 flexor (the look of the
paper's Fig. 2).

Usage: ``python examples/fig2_force_length.py [OUTPUT_DIR]``
(or set ``HILL_EXAMPLES_OUT``; default: the current directory). Writes
fig2_force_length.png.

Both curves depend on the CE length alone, so one call of hill.evaluate over a range of
l_CE (with a taut tendon, the MTC at rest and q = 1) gives them: F_isom is the bell
curve with its maximum 1 at l_CE,opt, its ascending and descending limbs of widths
DeltaW_limb_asc and DeltaW_limb_des; the PEE is slack below L_PEE0 l_CE,opt and reaches
F_PEE F_max at (1 + DeltaW_limb_des) l_CE,opt, which is how K_PEE is defined (Eq. 12).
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


def element_forces(p: hill.Params, l_ce_rel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F_isom (1) and F_PEE / F_max (1) at l_CE = l_ce_rel * l_CE,opt."""
    l_ce = l_ce_rel * p.l_CEopt
    out = hill.evaluate(p, l_ce, l_ce + 1.05 * p.l_SEE0, 0.0, 1.0, outputs=("f_isom", "f_pee"))
    return out.f_isom, out.f_pee / p.F_max


def main() -> Path:
    p = hill.Params.flexor_2014()
    l_ce_rel = np.linspace(0.4, 1.6, 1201)
    f_isom, f_pee = element_forces(p, l_ce_rel)

    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    ax.plot(l_ce_rel, f_isom, color="C0", lw=1.8, label=r"CE: $F_{isom}$ (Eq. 2)")
    ax.plot(l_ce_rel, f_pee, color="C1", ls="--", lw=1.8, label=r"PEE: $F_{PEE} / F_{max}$ (Eq. 12)")
    ax.axvline(1.0, color="0.5", lw=0.7, ls=":")
    ax.axvline(p.L_PEE0, color="C1", lw=0.7, ls=":")
    ax.text(1.01, 1.45, r"$l_{CE,opt}$", fontsize=8, color="0.4")
    ax.text(p.L_PEE0 - 0.01, 1.45, r"$L_{PEE,0}\,l_{CE,opt}$", fontsize=8, color="C1", ha="right")
    ax.set_xlabel(r"$l_{CE} / l_{CE,opt}$")
    ax.set_ylabel("force (1)")
    ax.set_title("Force-length relations of the CE and the PEE (2014 flexor)")
    ax.set_xlim(l_ce_rel[0], l_ce_rel[-1])
    ax.set_ylim(0, 1.6)
    ax.legend(fontsize=8, loc="center left")
    ax.grid(alpha=0.3)
    path = output_dir() / "fig2_force_length.png"
    fig.savefig(path, dpi=150)

    peak = l_ce_rel[np.argmax(f_isom)]
    _, f_pee_ref = element_forces(p, np.array([1.0 + p.DeltaW_limb_des]))
    print(f"F_isom is largest ({f_isom.max():.6f}) at l_CE = {peak:.3f} l_CE,opt")
    print(
        f"F_PEE = 0 below {p.L_PEE0} l_CE,opt; F_PEE((1 + DeltaW_des) l_CE,opt) / F_max = "
        f"{float(f_pee_ref[0]):.6f} (parameter F_PEE = {p.F_PEE})"
    )
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

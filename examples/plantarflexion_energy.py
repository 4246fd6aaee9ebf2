"""
Energy of the plantarflexion experiment
=======================================

The metabolic energy of the gastrocnemius medialis over 60 s of plantarflexion
(Haeufle et al. 2020), predicted by hill.simulate_plantarflexion from the measured ankle
angle and EMG, against the energies measured by 31P-MRS (the shipped data).

Usage: ``python examples/plantarflexion_energy.py [OUTPUT_DIR]``
(or set ``HILL_EXAMPLES_OUT``; default: the current directory). Writes
plantarflexion_energy.png and prints the comparison at the measurement times.

The top panel shows the predicted energy E = H + abs(W) of the haeufle2020 model with
its heat H and work, and the measured energies with ±10 % bars; the middle panel both
relative to the first measurement (1.96 s), as the experiment compares them; the bottom
panel the activation a(t) and the MTC force. The umberger2003 variant of the same heat
terms (Umberger's units) is run as well and its energy at 60 s printed.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402

import hill  # noqa: E402


def output_dir() -> Path:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HILL_EXAMPLES_OUT", "."))
    out.mkdir(parents=True, exist_ok=True)
    return out


def main() -> Path:
    pf = hill.simulate_plantarflexion(energy="haeufle2020")
    c = pf.comparison

    fig, (ax_e, ax_rel, ax_a) = plt.subplots(3, 1, figsize=(7.5, 8.6), sharex=True, constrained_layout=True)
    ax_e.plot(pf.t, pf.energy, color="C0", lw=1.8, label="E predicted (haeufle2020)")
    ax_e.plot(pf.t, pf.heat, color="C1", lw=1.0, label="H (heat)")
    ax_e.plot(pf.t, abs(pf.work), color="C2", lw=1.0, label="|W| (work)")
    ax_e.errorbar(c["t"], c["measured"], yerr=0.1 * abs(c["measured"]), fmt="o", color="k", ms=4,
                  capsize=3, label="E measured (31P-MRS) ±10 %")  # fmt: skip
    ax_e.set_ylabel("energy (J/kg)")
    ax_e.legend(fontsize=8, loc="upper left")

    ax_rel.plot(c["t"], c["predicted_rel"], "s-", color="C0", ms=4, label="predicted")
    ax_rel.errorbar(c["t"], c["measured_rel"], yerr=0.1 * abs(c["measured_rel"]), fmt="o", color="k", ms=4,
                    capsize=3, label="measured ±10 %")  # fmt: skip
    ax_rel.set_ylabel("energy since 1.96 s (J/kg)")
    ax_rel.legend(fontsize=8, loc="upper left")

    ax_a.plot(pf.t, pf.activation, color="C3", lw=0.8, label="a (activation)")
    ax_a.set_ylabel("activation a (1)")
    ax_f = ax_a.twinx()
    ax_f.plot(pf.t, pf.f_mtc, color="C4", lw=0.8, alpha=0.8)
    ax_f.set_ylabel(r"$F_{MTC}$ (N)", color="C4")
    ax_a.set_xlabel("t (s)")
    for ax in (ax_e, ax_rel, ax_a):
        ax.grid(alpha=0.3)
    fig.suptitle("Plantarflexion: model prediction vs in-vivo MRS (Haeufle et al. 2020)")
    path = output_dir() / "plantarflexion_energy.png"
    fig.savefig(path, dpi=120)

    print(f"{'t (s)':>6} {'measured':>9} {'predicted':>10}   (J/kg relative to 1.96 s)")
    for t, measured, predicted in zip(c["t"], c["measured_rel"], c["predicted_rel"]):
        inside = "inside ±10 %" if abs(predicted - measured) <= 0.1 * abs(measured) and measured else ""
        print(f"{t:6.2f} {measured:9.1f} {predicted:10.1f}   {inside}")
    s = pf.summary
    print(
        f"haeufle2020: E(60 s) = {pf.energy[-1]:.1f} J/kg (heat {pf.heat[-1]:.1f}), efficiency {s['efficiency']:.3f}, "
        f"flags {hill.flag_names(s['flags']) or 'none'}"
    )
    umberger = hill.simulate_plantarflexion(energy="umberger2003")
    print(
        f"umberger2003: E(60 s) = {umberger.energy[-1]:.1f} J/kg, heat {umberger.heat[-1] / pf.heat[-1]:.2f}x haeufle2020's"
    )
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()

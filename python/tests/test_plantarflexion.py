"""The plantarflexion experiment of Haeufle et al. (2020), full 60 s on the release build.

Checks of what docs/reference/plantarflexion.md#plantarflexion-simulation states about the
experiment: insensitive to the solver tolerance (1e-6 vs 1e-8: E(60 s) within 0.1 %) and to
the sample handling, no flags, the tendon never slack, 0.58 <= l_CE/l_CE,opt < 1 (only the
short-CE heat branch), peaks F_MTU ~ 150 N and a ~ 0.3, and the energy balance of the
element works.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import hill


@functools.cache
def run(energy: str = "haeufle2020", rtol: float = 1e-6, handling: str = "intervals") -> hill.PlantarflexionResult:
    return hill.simulate_plantarflexion(energy, rtol=rtol, atol=1e-3 * rtol, sample_handling=handling)


def test_energy_is_insensitive_to_tolerance_and_sample_handling() -> None:
    base, fine, kinks = run(), run(rtol=1e-8), run(handling="continuous")
    assert base.t[-1] == 60.0
    e = base.energy[-1]
    assert abs(fine.energy[-1] / e - 1) < 1e-3
    assert abs(kinks.energy[-1] / e - 1) < 1e-3
    # Stepping across the kinks costs rejected steps that the interval-wise stepping avoids.
    assert kinks.summary["steps_rejected"] > base.summary["steps_rejected"]


@pytest.mark.parametrize("energy", ["haeufle2020", "umberger2003"])
def test_experiment_stays_where_energy_md_says(energy: str) -> None:
    r = run(energy)
    s = r.summary
    assert s["energy_model"] == energy
    assert s["flags"] == 0 and not r.flags.any()
    assert s["min_see_stretch"] > 0.0  # the tendon never goes slack
    assert 0.58 <= s["l_ce_rel_min"] and s["l_ce_rel_max"] < 1.0
    assert abs(r.f_mtc.max() - 150.0) < 10.0 and abs(r.activation.max() - 0.3) < 0.02
    assert abs(s["energy_balance_residual"]) <= 1e-6 * abs(r.w_ce[-1])
    assert np.all(np.diff(r.heat) >= 0.0)  # heat rate >= 0
    expected = r.heat + (np.abs(r.work) if energy == "haeufle2020" else r.work)
    np.testing.assert_array_equal(r.energy, expected)


def test_comparison_table_has_the_measurement_times() -> None:
    c = run().comparison
    assert c["t"].size == 11
    np.testing.assert_allclose(c["t"], 1.96 + 5.0 * np.arange(11), atol=1e-9)
    assert c["measured"][0] == 0.0 and c["measured_rel"][0] == 0.0 and c["predicted_rel"][0] == 0.0
    # docs/reference/plantarflexion.md#comparison-with-the-measurements: the measured energy
    # reaches about 155-168 J/kg at 47-52 s.
    assert 150.0 < c["measured"][-2] < 170.0
    # Predicted values are E(t) of the run at those times (t on the 10 ms output grid).
    r = run()
    np.testing.assert_allclose(c["predicted"], np.interp(c["t"], r.t, r.energy), rtol=1e-12)


def test_variant_difference_is_exposed() -> None:
    h, u = run("haeufle2020"), run("umberger2003")
    # docs/reference/energy.md#how-haeufle2020-differs-from-umberger-2003: items 1-2 alone change
    # the predicted energy by about 3x; umberger2003 also has the larger alpha_ST, so its heat is
    # at least that much larger.
    assert 2.5 < u.heat[-1] / h.heat[-1] < 5.0
    np.testing.assert_allclose(u.work, h.work, rtol=1e-9, atol=1e-12)

"""Property tests of the model's invariants (docs/reference/model.md#reference-checks) over random valid
states (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import hill

MUSCLES = [hill.Params.flexor_2014(), hill.Params.extensor_2014()]
CLAMPED = hill.FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED | hill.FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED

unit = st.floats(0.0, 1.0, allow_nan=False)


@st.composite
def batches(draw: st.DrawFn) -> tuple[hill.Params, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A muscle and a batch of valid states over the golden domain (and a bit beyond).

    The domain: crates/hill-core/tests/data/golden/README.md.
    """
    p = MUSCLES[draw(st.integers(0, 1))]
    n = draw(st.integers(1, 40))
    u = np.array(draw(st.lists(st.tuples(unit, unit, unit, unit), min_size=n, max_size=n)))
    l_ce = p.l_CEopt * (0.5 + 1.1 * u[:, 0])
    l_mtc = l_ce + p.l_SEE0 * (0.98 + 0.12 * u[:, 1])
    dot_l_mtc = -2.0 + 4.0 * u[:, 2]
    q = np.exp(np.log(p.q_0) * (1.0 - u[:, 3]))
    q = np.clip(q, p.q_0, 1.0)
    return p, l_ce, l_mtc, dot_l_mtc, q


@settings(max_examples=300, deadline=None)
@given(batches())
def test_force_balance_and_sums(batch: tuple) -> None:  # type: ignore[type-arg]
    p, l_ce, l_mtc, dot, q = batch
    for model in hill.VARIANTS:
        out = hill.evaluate(p, l_ce, l_mtc, dot, q, variant=model)
        for name in hill.MtcResult.FIELDS:
            assert np.all(np.isfinite(getattr(out, name)))
        # Eq. 1 (the force balance the root solves), to round-off of the terms' size,
        # wherever l_dot_CE is a root (not clamped to 0 by a negative discriminant).
        ok = (out.flags & CLAMPED) == 0
        lhs = out.f_ce + out.f_pee
        rhs = out.f_see + out.f_sde
        scale = np.maximum.reduce(
            [abs(out.f_ce), abs(out.f_pee), abs(out.f_see), abs(out.f_sde), np.full(q.shape, p.F_max)]
        )
        assert np.all(np.abs(lhs - rhs)[ok] <= 1e-9 * scale[ok])
        assert np.all(out.f_pee >= 0) and np.all(out.f_see >= 0)
        assert np.all((out.f_isom >= 0) & (out.f_isom <= 1))


@settings(max_examples=300, deadline=None)
@given(batches())
def test_previous_equals_2014_wherever_the_previous_velocity_is_not_positive(batch: tuple) -> None:  # type: ignore[type-arg]
    p, l_ce, l_mtc, dot, q = batch
    new = hill.evaluate(p, l_ce, l_mtc, dot, q, variant="haeufle2014")
    old = hill.evaluate(p, l_ce, l_mtc, dot, q, variant="previous")
    same = old.dot_l_ce <= 0
    for name in hill.MtcResult.FIELDS:
        np.testing.assert_array_equal(getattr(new, name)[same], getattr(old, name)[same])
    # Elsewhere the 2014 model is on the eccentric branch.
    assert np.all(new.branch[~same] == hill.BRANCH_ECCENTRIC)


@settings(max_examples=100, deadline=None)
@given(batches())
def test_equilibrium_is_a_static_root(batch: tuple) -> None:  # type: ignore[type-arg]
    # Section 2.6: at the equilibrium l_CE with all velocities zero, dl_CE/dt = 0 and
    # F_CE + F_PEE = F_SEE; only where the tendon is taut (l_MTC > l_SEE0 + small l_CE).
    p, _, l_mtc, _, q = batch
    l_mtc = l_mtc + 0.02
    l_ce = hill.equilibrium_l_ce(p, l_mtc, q)
    assert np.all((l_ce > 0) & (l_ce < l_mtc))
    out = hill.evaluate(p, l_ce, l_mtc, 0.0, q)
    np.testing.assert_allclose(out.f_ce + out.f_pee, out.f_see, rtol=1e-9, atol=1e-9 * p.F_max)
    np.testing.assert_allclose(out.dot_l_ce, 0.0, atol=1e-9)


any_float = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=500, deadline=None)
@given(st.integers(0, 1), any_float, any_float, any_float, any_float, st.sampled_from(hill.VARIANTS))
def test_any_input_gives_a_result_or_a_hill_error(
    muscle: int, l_ce: float, l_mtc: float, dot: float, q: float, model: str
) -> None:
    # Nothing else may escape the bindings (a Rust panic would surface as PanicException).
    p = MUSCLES[muscle]
    try:
        out = hill.evaluate(p, [l_ce, 0.09], [l_mtc, 0.27], [dot, 0.0], [q, 0.5], variant=model)
    except hill.InvalidStateError as e:
        assert e.index == 0
    else:
        assert out.shape == (2,)
    try:
        hill.equilibrium_l_ce(p, l_mtc, q)
    except hill.HillError:
        pass

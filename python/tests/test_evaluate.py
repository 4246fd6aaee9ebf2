"""hill.evaluate / hill.equilibrium_l_ce: shapes, dtypes, layouts, threads."""

from __future__ import annotations

import functools
import operator
import re
from pathlib import Path

import numpy as np
import pytest
from _close import assert_close, assert_same_results

import hill

FLEXOR = hill.Params.flexor_2014()
FIELDS = hill.MtcResult.FIELDS


def random_states(n: int, seed: int = 1) -> tuple[np.ndarray, ...]:
    """Valid flexor states over the golden files' domain (crates/hill-core/tests/data/golden/README.md)."""
    rng = np.random.default_rng(seed)
    l_ce = FLEXOR.l_CEopt * rng.uniform(0.55, 1.5, n)
    l_mtc = l_ce + FLEXOR.l_SEE0 * rng.uniform(0.99, 1.08, n)
    dot = rng.uniform(-1.5, 1.5, n)
    q = np.exp(rng.uniform(np.log(FLEXOR.q_0), 0.0, n))
    return l_ce, l_mtc, dot, q


def scalar_fields(i: int, *cols: np.ndarray, variant: str = "haeufle2014") -> dict[str, object]:
    out = hill.evaluate(FLEXOR, *(float(c[i]) for c in cols), variant=variant)
    return {name: getattr(out, name)[()] for name in FIELDS}


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_array_equals_elementwise_scalar_calls_to_round_off(model: str) -> None:
    # Arrays run through the SIMD lanes, single states through the scalar path.
    cols = random_states(300)
    out = hill.evaluate(FLEXOR, *cols, variant=model)
    for i in range(cols[0].size):
        expected = scalar_fields(i, *cols, variant=model)
        for name in FIELDS:
            assert_close(getattr(out, name)[i], expected[name], FLEXOR, name, f"[{i}]")


def test_dtypes_and_attributes() -> None:
    out = hill.evaluate(FLEXOR, *random_states(10))
    for name in ("dot_l_ce", "f_mtc", "f_see", "f_pee", "f_isom", "f_ce", "f_sde"):
        assert getattr(out, name).dtype == np.float64
    assert out.branch.dtype == np.uint8
    assert out.flags.dtype == np.uint8
    assert set(np.unique(out.branch)) <= {hill.BRANCH_CONCENTRIC, hill.BRANCH_ECCENTRIC}
    assert out.variant == "haeufle2014"
    assert out.shape == (10,)
    assert set(out.to_dict()) == set(FIELDS)


def test_scalars_give_numpy_scalars_as_ufuncs_do() -> None:
    out = hill.evaluate(FLEXOR, 0.09, 0.27, 0.1, 0.5)
    for name in FIELDS:
        value = getattr(out, name)
        assert isinstance(value, np.generic) and not isinstance(value, np.ndarray), name
        assert value.dtype == (np.uint8 if name in ("branch", "flags") else np.float64), name
    assert isinstance(out.f_mtc, np.float64) and isinstance(out.flags, np.uint8)
    assert out.shape == () and "f_mtc=" in repr(out)
    # 0-d arrays (the general path) and numpy scalars of other dtypes give scalars too.
    general = hill.evaluate(FLEXOR, np.array(0.09), np.float32(0.27), np.int64(0), np.array(0.5))
    assert isinstance(general.f_mtc, np.float64) and isinstance(general.branch, np.uint8)
    l_ce = hill.equilibrium_l_ce(FLEXOR, 0.264, 0.5)
    assert isinstance(l_ce, np.float64)
    r = hill.residual(FLEXOR, 0.09, 0.0, 0.27, 0.1, 0.5)
    assert isinstance(r, np.float64)
    d = hill.evaluate(FLEXOR, 0.09, 0.27, 0.1, 0.5, jacobian=True)
    assert isinstance(d.f_mtc, np.float64) and d.d_f_mtc is not None and d.d_f_mtc.shape == (4,)
    # Arrays stay arrays, also of one element.
    one = hill.evaluate(FLEXOR, [0.09], 0.27, 0.1, 0.5)
    assert isinstance(one.f_mtc, np.ndarray) and one.f_mtc.shape == (1,)
    assert one.f_mtc[0] == out.f_mtc


def test_broadcasting_3x1_with_4() -> None:
    l_ce = np.array([[0.085], [0.09], [0.095]])
    q = np.array([0.01, 0.2, 0.6, 1.0])
    out = hill.evaluate(FLEXOR, l_ce, 0.27, -0.2, q)
    assert out.shape == (3, 4)
    for name in FIELDS:
        assert getattr(out, name).shape == (3, 4)
    for i in range(3):
        for j in range(4):
            one = hill.evaluate(FLEXOR, l_ce[i, 0], 0.27, -0.2, q[j])
            for name in FIELDS:
                assert_close(getattr(out, name)[i, j], getattr(one, name)[()], FLEXOR, name)


def test_equilibrium_broadcasts() -> None:
    l_mtc = np.array([[0.26], [0.27]])
    q = np.array([0.05, 0.5, 1.0])
    l_ce = hill.equilibrium_l_ce(FLEXOR, l_mtc, q)
    assert l_ce.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            assert l_ce[i, j] == hill.equilibrium_l_ce(FLEXOR, l_mtc[i, 0], q[j])


def test_empty_input() -> None:
    out = hill.evaluate(FLEXOR, np.empty((0, 3)), 0.27, 0.0, 0.5)
    assert out.shape == (0, 3)
    assert hill.equilibrium_l_ce(FLEXOR, np.empty(0), 0.5).shape == (0,)


def test_input_dtypes_and_layouts() -> None:
    l_ce, l_mtc, dot, q = random_states(24, seed=3)
    reference = hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q)

    def same(out: hill.MtcResult, ref: hill.MtcResult) -> None:
        assert_same_results(out, ref, FLEXOR)

    # lists
    same(hill.evaluate(FLEXOR, list(l_ce), list(l_mtc), list(dot), list(q)), reference)
    # non-contiguous views (every second element of a longer array)
    wide = [np.repeat(c, 2) for c in (l_ce, l_mtc, dot, q)]
    same(hill.evaluate(FLEXOR, *(c[::2] for c in wide)), reference)
    # Fortran order, 2-D: results keep the C-order logical layout
    grid = [np.asfortranarray(c.reshape(4, 6)) for c in (l_ce, l_mtc, dot, q)]
    out = hill.evaluate(FLEXOR, *grid)
    assert out.shape == (4, 6)
    for name in FIELDS:
        assert_close(getattr(out, name).reshape(-1), getattr(reference, name), FLEXOR, name)
    # float32: the same as evaluating the float32 values converted to float64
    f32 = [c.astype(np.float32) for c in (l_ce, l_mtc, dot, q)]
    same(hill.evaluate(FLEXOR, *f32), hill.evaluate(FLEXOR, *(c.astype(np.float64) for c in f32)))
    # integers (and Python ints) are converted exactly
    ints = hill.evaluate(FLEXOR, 0.09, np.array([0.27]), np.array([0, 1], dtype=np.int32), 1)
    same(ints, hill.evaluate(FLEXOR, 0.09, 0.27, np.array([0.0, 1.0]), 1.0))
    # big-endian input
    same(hill.evaluate(FLEXOR, l_ce.astype(">f8"), l_mtc, dot, q), reference)


def test_inputs_are_not_modified() -> None:
    cols = random_states(50)
    copies = [c.copy() for c in cols]
    hill.evaluate(FLEXOR, *cols)
    for c, k in zip(cols, copies, strict=True):
        np.testing.assert_array_equal(c, k)


@pytest.mark.parametrize("model", hill.VARIANTS)
def test_threads_identical_to_serial(model: str) -> None:
    cols = random_states(100_003, seed=7)
    serial = hill.evaluate(FLEXOR, *cols, variant=model)
    for threads in (1, 2, 3):
        par = hill.evaluate(FLEXOR, *cols, variant=model, threads=threads)
        for name in FIELDS:
            np.testing.assert_array_equal(getattr(par, name), getattr(serial, name))


EXPORTED_FLAGS = {name.removeprefix("FLAG_"): getattr(hill, name) for name in hill.__all__ if name.startswith("FLAG_")}
"""hill.FLAG_* by flag name."""

MODEL_MD = Path(__file__).resolve().parents[2] / "docs" / "reference" / "model.md"


def test_flag_constants_are_distinct_bits_with_their_names() -> None:
    assert EXPORTED_FLAGS == hill.FLAGS
    assert "C2_NEAR_ZERO" in EXPORTED_FLAGS and "INVALID_INPUT" in EXPORTED_FLAGS
    values = list(EXPORTED_FLAGS.values())
    assert all(v > 0 and v & (v - 1) == 0 for v in values), EXPORTED_FLAGS  # one bit each
    assert len(set(values)) == len(values)
    assert all(v < 256 for v in values)  # they fit the uint8 flags arrays
    assert hill.FLAG_INVALID_INPUT == max(values)  # the highest, kept free of hill-core's flags
    for name, bit in EXPORTED_FLAGS.items():
        assert hill.flag_names(bit) == [name.lower()]
        assert hill.Flag[name] == bit
    everything = functools.reduce(operator.or_, values)
    assert sorted(hill.flag_names(everything)) == sorted(n.lower() for n in EXPORTED_FLAGS)
    assert hill.flag_names(0) == []


def test_flag_constants_match_the_reference_table() -> None:
    """Every row of the flag table of docs/reference/model.md#evaluation-flags is hill.FLAG_NAME."""
    if not MODEL_MD.exists():
        pytest.skip("needs the repository's docs/reference/model.md")
    text = MODEL_MD.read_text(encoding="utf-8")
    section = text[text.index("(evaluation-flags)=") :]
    start = section.index("| bit | flag |")
    table = section[start : section.index("\n\n", start)]
    rows = {name: int(bit) for bit, name in re.findall(r"^\| (\d+) \| `([A-Z0-9_]+)`", table, re.MULTILINE)}
    assert {"CONCENTRIC_DISCRIMINANT_CLAMPED", "NEGATIVE_FORCE", "SEE_SLACK", "INVALID_INPUT"} <= set(rows)
    assert {name: EXPORTED_FLAGS.get(name) for name in rows} == rows


def test_previous_model_is_always_concentric() -> None:
    out = hill.evaluate(FLEXOR, *random_states(2000), variant="previous")
    assert np.all(out.branch == hill.BRANCH_CONCENTRIC)
    assert np.all((out.flags & (hill.FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED | hill.FLAG_ECCENTRIC_ROOT_NEGATIVE)) == 0)


def test_continuity_at_zero_velocity() -> None:
    # docs/reference/model.md#reference-checks: both branches give F_CE = q F_isom F_max at
    # dl_CE/dt = 0; at the static equilibrium with dl_MTC/dt = 0 the state is isometric for
    # both models.
    q = np.array([0.05, 0.3, 0.66, 1.0])
    l_ce = hill.equilibrium_l_ce(FLEXOR, 0.27, q)
    for model in hill.VARIANTS:
        out = hill.evaluate(FLEXOR, l_ce, 0.27, 0.0, q, variant=model)
        np.testing.assert_allclose(out.dot_l_ce, 0.0, atol=1e-12)
        np.testing.assert_allclose(out.f_ce, q * out.f_isom * FLEXOR.F_max, rtol=1e-9)

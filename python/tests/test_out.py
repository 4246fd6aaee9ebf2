"""``hill.evaluate(..., out=...)``: preallocated outputs, as a ufunc's ``out``.

Expected values are the same evaluation without ``out`` (the invariant: where the
outputs go does not change them), never stored numbers.
"""

from __future__ import annotations

import numpy as np
import pytest

import hill

FLEXOR = hill.Params.flexor_2014()
FIELDS = hill.MtcResult.FIELDS


def states(n: int, seed: int = 5) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    l_ce = FLEXOR.l_CEopt * rng.uniform(0.6, 1.4, n)
    l_mtc = l_ce + FLEXOR.l_SEE0 * rng.uniform(0.99, 1.08, n)
    return l_ce, l_mtc, rng.uniform(-1.0, 1.0, n), rng.uniform(0.01, 1.0, n)


def empty(shape: tuple[int, ...], name: str) -> np.ndarray:
    return np.empty(shape, dtype=np.uint8 if name in ("branch", "flags") else np.float64)


@pytest.mark.parametrize("n", [7, 70_000])  # one call; several chunks on both threads
def test_a_dict_of_every_output_is_filled_in_place(n: int) -> None:
    cols = states(n)
    ref = hill.evaluate(FLEXOR, *cols)
    out = {name: empty((n,), name) for name in FIELDS}
    res = hill.evaluate(FLEXOR, *cols, out=out, threads=2)
    for name in FIELDS:
        assert getattr(res, name) is out[name]
        np.testing.assert_array_equal(out[name], getattr(ref, name))


def test_a_partial_dict_requests_only_its_outputs() -> None:
    cols = states(100)
    ref = hill.evaluate(FLEXOR, *cols)
    f, flags = np.empty(100), np.empty(100, dtype=np.uint8)
    res = hill.evaluate(FLEXOR, *cols, out={"f_mtc": f, "flags": flags})
    assert res.outputs == ("f_mtc", "flags")
    np.testing.assert_array_equal(f, ref.f_mtc)
    np.testing.assert_array_equal(flags, ref.flags)
    with pytest.raises(AttributeError, match="dot_l_ce was not computed"):
        _ = res.dot_l_ce
    # With outputs= as well, missing entries are allocated and extra ones rejected.
    res = hill.evaluate(FLEXOR, *cols, outputs=("dot_l_ce", "f_mtc"), out={"f_mtc": f})
    assert res.f_mtc is f and isinstance(res.dot_l_ce, np.ndarray)
    np.testing.assert_array_equal(res.dot_l_ce, ref.dot_l_ce)
    with pytest.raises(hill.HillError, match=r"out has arrays for \['flags'\], which are not requested"):
        hill.evaluate(FLEXOR, *cols, outputs="f_mtc", out={"f_mtc": f, "flags": flags})


def test_a_tuple_follows_the_order_of_outputs_and_none_allocates() -> None:
    cols = states(50)
    ref = hill.evaluate(FLEXOR, *cols)
    f, v = np.empty(50), np.empty(50)
    res = hill.evaluate(FLEXOR, *cols, outputs=("f_mtc", "dot_l_ce", "branch"), out=(f, v, None))
    assert res.f_mtc is f and res.dot_l_ce is v and res.branch.dtype == np.uint8
    np.testing.assert_array_equal(f, ref.f_mtc)
    np.testing.assert_array_equal(v, ref.dot_l_ce)
    np.testing.assert_array_equal(res.branch, ref.branch)
    # Without outputs=, a tuple has one entry per field, in MtcResult.FIELDS order.
    full = tuple(empty((50,), name) for name in FIELDS)
    res = hill.evaluate(FLEXOR, *cols, out=full)
    assert all(getattr(res, name) is a for name, a in zip(FIELDS, full, strict=True))
    with pytest.raises(hill.HillError, match=r"out has 2 arrays, expected 9: one per requested output"):
        hill.evaluate(FLEXOR, *cols, out=(f, v))


def test_nd_broadcast_and_converted_inputs_write_into_out() -> None:
    l_ce = np.linspace(0.08, 0.1, 5)
    dot = np.array([[-0.5], [0.0], [0.5]], dtype=np.float32)
    ref = hill.evaluate(FLEXOR, l_ce, 0.27, dot, 0.5)
    out = {"f_mtc": np.empty((3, 5)), "branch": np.empty((3, 5), dtype=np.uint8)}
    res = hill.evaluate(FLEXOR, l_ce, 0.27, dot, 0.5, out=out)
    assert res.shape == (3, 5) and res.f_mtc is out["f_mtc"]
    np.testing.assert_array_equal(out["f_mtc"], ref.f_mtc)
    np.testing.assert_array_equal(out["branch"], ref.branch)
    # Scalar inputs with out: 0-d arrays, as a ufunc with out= gives.
    zero = np.empty(())
    res = hill.evaluate(FLEXOR, 0.09, 0.27, 0.1, 0.5, out={"f_mtc": zero})
    assert res.f_mtc is zero and zero[()] == hill.evaluate(FLEXOR, 0.09, 0.27, 0.1, 0.5).f_mtc


def test_reusing_out_in_a_loop_gives_identical_values() -> None:
    cols = states(1000)
    f, v = np.empty(1000), np.empty(1000)
    first = hill.evaluate(FLEXOR, *cols).f_mtc
    for step in range(5):
        f.fill(np.nan if step % 2 else -1.0)  # stale contents never leak into the result
        hill.evaluate(FLEXOR, *cols, out={"f_mtc": f, "dot_l_ce": v})
        np.testing.assert_array_equal(f, first)


def test_errors_nan_fills_out_like_new_arrays() -> None:
    l_ce, l_mtc, dot, q = states(200)
    l_ce[[3, 150]] = np.nan
    ref = hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q, errors="nan")
    out = {name: empty((200,), name) for name in FIELDS}
    hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q, errors="nan", out=out)
    for name in FIELDS:
        np.testing.assert_array_equal(out[name], getattr(ref, name))
    assert out["flags"][3] == hill.Flag.INVALID_INPUT


@pytest.mark.parametrize(
    ("array", "message"),
    [
        (np.empty(4), r"out\['f_mtc'\] has shape \(4,\), expected the broadcast shape \(5,\)"),
        (np.empty(5, dtype=np.float32), r"out\['f_mtc'\] has dtype float32, expected float64 \(no casting\)"),
        (np.empty(5, dtype=">f8"), r"out\['f_mtc'\] has dtype >f8, expected float64"),
        (np.empty(10)[::2], r"out\['f_mtc'\] is not C-contiguous"),
        ([0.0] * 5, r"out\['f_mtc'\] must be a numpy.ndarray, got list"),
        (np.ma.zeros(5), r"out\['f_mtc'\] must be a numpy.ndarray, got MaskedArray"),
    ],
)
def test_unusable_out_arrays_are_rejected_by_name(array: object, message: str) -> None:
    with pytest.raises(hill.HillError, match=message):
        hill.evaluate(FLEXOR, np.full(5, 0.09), 0.27, 0.0, 0.5, out={"f_mtc": array})  # type: ignore[dict-item]


def test_read_only_and_wrongly_typed_flags_are_rejected() -> None:
    ro = np.empty(5)
    ro.flags.writeable = False
    with pytest.raises(hill.HillError, match=r"out\['f_mtc'\] is read-only"):
        hill.evaluate(FLEXOR, np.full(5, 0.09), 0.27, 0.0, 0.5, out={"f_mtc": ro})
    with pytest.raises(hill.HillError, match=r"out\['flags'\] has dtype float64, expected uint8"):
        hill.evaluate(FLEXOR, np.full(5, 0.09), 0.27, 0.0, 0.5, out={"flags": np.empty(5)})
    with pytest.raises(hill.HillError, match="unknown output 'F_MT'"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, out={"F_MT": np.empty(())})
    with pytest.raises(TypeError, match="out must be a dict of arrays"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, out=np.empty(()))  # type: ignore[arg-type]
    with pytest.raises(hill.HillError, match=r"jacobian=True\) computes every output"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, jacobian=True, out={"f_mtc": np.empty(())})


def test_an_output_aliasing_an_input_or_another_output_is_rejected() -> None:
    # Decided: refused, not documented as safe. The core reads inputs and writes outputs
    # with the GIL released and no copy, so an overlap would be read after being written.
    l_ce, l_mtc, dot, q = (c.copy() for c in states(20))
    kept = l_ce.copy()
    with pytest.raises(hill.HillError, match=r"out\['dot_l_ce'\] shares memory with the input l_CE"):
        hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q, out={"dot_l_ce": l_ce})
    np.testing.assert_array_equal(l_ce, kept)  # nothing was written
    wide = np.empty(40)
    with pytest.raises(hill.HillError, match=r"shares memory with the input q"):
        hill.evaluate(FLEXOR, l_ce, l_mtc, dot, wide[::2], out={"f_mtc": wide[:20]})
    both = np.empty(20)
    with pytest.raises(hill.HillError, match=r"out\['dot_l_ce'\] and out\['f_mtc'\] share memory"):
        hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q, out={"f_mtc": both, "dot_l_ce": both})


def test_an_invalid_state_raises_with_its_index() -> None:
    l_ce, l_mtc, dot, q = states(10)
    q[6] = 2.0
    f = np.full(10, -1.0)
    with pytest.raises(hill.InvalidStateError, match=r"^state 6: invalid input q = 2") as info:
        hill.evaluate(FLEXOR, l_ce, l_mtc, dot, q, out={"f_mtc": f})
    assert info.value.index == 6 and info.value.multi_index == (6,)
    # Broadcast N-d input through the chunked path: the N-d index of the full shape.
    grid = np.broadcast_to(q, (3, 10)).copy()
    with pytest.raises(hill.InvalidStateError, match=r"^state 6 \(index \(0, 6\)\): invalid input q = 2") as nd:
        hill.evaluate(FLEXOR, l_ce, l_mtc, dot, grid, out={"f_mtc": np.empty((3, 10))})
    assert nd.value.multi_index == (0, 6)
    assert isinstance(nd.value.__cause__, hill.InvalidStateError)  # the chunk's error, chained

"""The Python front end's own contract.

threads=None and the 1..1024 range, TOML text vs files, the Branch / Flag enums,
errors="nan", rejected masked / longdouble input, bounded memory for broadcast
inputs, only the requested outputs, and the arm model's argument checks.
Expected values come from the model itself evaluated state by state (an invariant
of batching), never from stored outputs.
"""

from __future__ import annotations

import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from _close import assert_close

import hill

FLEXOR = hill.Params.flexor_2014()


def mixed_states(n: int, seed: int = 3) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    l_ce = FLEXOR.l_CEopt * rng.uniform(0.6, 1.4, n)
    l_mtc = l_ce + FLEXOR.l_SEE0 * rng.uniform(0.99, 1.08, n)
    return l_ce, l_mtc, rng.uniform(-1.0, 1.0, n), rng.uniform(0.01, 1.0, n)


# --- threads ---------------------------------------------------------


@pytest.mark.parametrize("threads", [0, -1, 1025, 10**30])
def test_threads_outside_the_cli_range_are_rejected_everywhere(threads: int) -> None:
    message = rf"invalid threads = {threads}: must be None \(every core\) or an integer in 1..=1024"
    with pytest.raises(hill.HillError, match=message):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, threads=threads)
    with pytest.raises(hill.HillError, match=message):
        hill.sweep_arm({"q_flex": [0.5]}, threads=threads)
    with pytest.raises(TypeError, match="threads must be None or an integer"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, threads=2.0)  # type: ignore[arg-type]


def test_threads_none_and_huge_counts_give_the_serial_result() -> None:
    cols = mixed_states(20_000)
    ref = hill.evaluate(FLEXOR, *cols, threads=1)
    for threads in (None, 2, 1024):
        out = hill.evaluate(FLEXOR, *cols, threads=threads)
        for name in hill.MtcResult.FIELDS:
            np.testing.assert_array_equal(getattr(out, name), getattr(ref, name))
    rows = {t: hill.sweep_arm({"q_flex": [0.4, 0.6]}, threads=t) for t in (None, 1, 1024)}
    np.testing.assert_array_equal(rows[None]["t_reach_s"], rows[1]["t_reach_s"])
    np.testing.assert_array_equal(rows[1024]["t_reach_s"], rows[1]["t_reach_s"])


# --- TOML text and files ---------------------------------------------


def test_from_toml_parses_text_and_load_reads_files(tmp_path: Path) -> None:
    text = "[flexor]\nF_max = 1500\n[extensor]\nl_SEE0 = 0.19\n[arm]\nq_flex = 0.7\n"
    assert hill.Params.from_toml(text).F_max == 1500.0
    assert hill.Params.from_toml(text, muscle="extensor").l_SEE0 == 0.19
    s = hill.ArmScenario.from_toml(text)
    assert s.q_flex == 0.7 and s.flexor.F_max == 1500.0
    path = tmp_path / "p.toml"
    path.write_text(text)
    assert hill.ArmScenario.load(path) == hill.ArmScenario.load(str(path)) == s
    assert hill.Params.load(str(path), "extensor") == s.extensor
    with pytest.raises(FileNotFoundError):
        hill.ArmScenario.load(tmp_path / "missing.toml")


def test_from_toml_errors_are_hill_errors_with_the_line() -> None:
    with pytest.raises(hill.HillError, match=r"line 2: unknown key `F_mx`") as info:
        hill.Params.from_toml("[flexor]\nF_mx = 1500\n")
    assert not isinstance(info.value, FileNotFoundError)
    with pytest.raises(TypeError, match="load"):
        hill.ArmScenario.from_toml(b"[arm]")  # type: ignore[arg-type]


# --- branch and flag codes -------------------------------------------


def test_branch_and_flag_enums_match_the_constants() -> None:
    assert hill.Branch.CONCENTRIC == hill.BRANCH_CONCENTRIC == 0
    assert hill.Branch.ECCENTRIC == hill.BRANCH_ECCENTRIC == 1
    bits = [int(f) for f in hill.Flag]
    assert all(b & (b - 1) == 0 for b in bits) and len(set(bits)) == len(bits)
    assert hill.Flag.C2_NEAR_ZERO == hill.FLAG_C2_NEAR_ZERO
    assert hill.Flag.INVALID_INPUT == hill.FLAG_INVALID_INPUT
    for f in hill.Flag:
        assert hill.flag_names(int(f)) == [str(f.name).lower()]
    both = hill.Flag.C2_NEAR_ZERO | hill.Flag.INVALID_INPUT
    assert hill.flag_names(int(both)) == ["c2_near_zero", "invalid_input"]
    out = hill.evaluate(FLEXOR, *mixed_states(2000))
    assert set(np.unique(out.branch)) == {hill.Branch.CONCENTRIC, hill.Branch.ECCENTRIC}
    # No real evaluation sets the bit errors="nan" uses.
    assert not np.any(out.flags & hill.Flag.INVALID_INPUT)


# --- errors="nan", masked / longdouble, broadcast memory -------------


BAD = {1: ("l_ce", np.nan), 4: ("q", 2.0), 5: ("l_ce", 0.5), 9: ("dot_l_mtc", np.inf)}


@pytest.mark.parametrize("threads", [1, 2])
def test_errors_nan_marks_invalid_states_and_evaluates_the_rest(threads: int) -> None:
    n = 50_000  # several blocks on two threads
    cols = dict(zip(("l_ce", "l_mtc", "dot_l_mtc", "q"), mixed_states(n), strict=True))
    bad = dict(BAD) | {n - 1: ("q", 0.0)} | {i: ("l_ce", -1.0) for i in range(20_000, 20_050)}
    for i, (name, value) in bad.items():
        cols[name][i] = value
    out = hill.evaluate(FLEXOR, **cols, errors="nan", threads=threads)  # type: ignore[arg-type]
    invalid = np.zeros(n, dtype=bool)
    invalid[list(bad)] = True
    np.testing.assert_array_equal((out.flags & hill.Flag.INVALID_INPUT) != 0, invalid)
    for name in hill.MtcResult.FIELDS[:7]:
        assert np.all(np.isnan(getattr(out, name)[invalid])), name
    good = {k: v[~invalid] for k, v in cols.items()}
    ref = hill.evaluate(FLEXOR, **good)  # type: ignore[arg-type]
    for name in hill.MtcResult.FIELDS:
        # The valid states sit at other lane positions than in `ref`: equal to round-off.
        assert_close(getattr(out, name)[~invalid], getattr(ref, name), FLEXOR, name)
    with pytest.raises(hill.HillError, match=r"^state 1: invalid input l_CE = NaN"):
        hill.evaluate(FLEXOR, **cols, threads=threads)  # type: ignore[arg-type]


def test_errors_nan_on_nd_and_scalar_inputs() -> None:
    l_ce = np.array([[0.09, 0.3], [0.08, 0.09]])
    out = hill.evaluate(FLEXOR, l_ce, 0.27, 0.0, 0.5, errors="nan")
    assert out.shape == (2, 2) and np.isnan(out.f_mtc[0, 1]) and out.flags[0, 1] == hill.Flag.INVALID_INPUT
    one = hill.evaluate(FLEXOR, 0.5, 0.27, 0.0, 0.5, errors="nan")
    assert one.f_mtc.shape == () and np.isnan(one.f_mtc) and one.flags == hill.Flag.INVALID_INPUT
    with pytest.raises(hill.HillError, match="errors = 'ignore'"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, errors="ignore")


def test_masked_and_longdouble_inputs_are_rejected() -> None:
    masked = np.ma.array([0.09, 0.08], mask=[False, True])
    with pytest.raises(hill.HillError, match="l_CE is a masked array"):
        hill.evaluate(FLEXOR, masked, 0.27, 0.0, 0.5)
    if np.dtype(np.longdouble).itemsize > 8:
        with pytest.raises(hill.HillError, match=r"q has dtype .*longdouble"):
            hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, np.array([0.5], dtype=np.longdouble))
    # Exactly representable dtypes are still accepted and give the float64 result.
    a = hill.evaluate(FLEXOR, np.float32(0.09), 0.27, np.int8(0), 0.5)
    b = hill.evaluate(FLEXOR, float(np.float32(0.09)), 0.27, 0.0, 0.5)
    assert a.f_mtc == b.f_mtc


def test_broadcast_inputs_are_not_materialised() -> None:
    n = 3_000_000
    l_ce = np.broadcast_to(0.09, (n,))
    l_mtc = np.broadcast_to(np.float32(0.27), (n,))  # also converted chunk by chunk
    tracemalloc.start()
    try:
        out = hill.evaluate(FLEXOR, l_ce, l_mtc, 0.0, 0.5, outputs=("f_mtc",))
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert out.f_mtc.shape == (n,)
    assert out.f_mtc[0] == out.f_mtc[-1] == hill.evaluate(FLEXOR, 0.09, float(np.float32(0.27)), 0.0, 0.5).f_mtc
    # The output column (24 MB) plus chunk buffers; one materialised input alone would add 24 MB.
    assert peak < out.f_mtc.nbytes + 16 * 2**20, peak


# --- only the outputs asked for -------------------------------


def test_outputs_returns_only_the_requested_columns() -> None:
    cols = mixed_states(1000)
    full = hill.evaluate(FLEXOR, *cols)
    for outputs in (("dot_l_ce", "f_mtc"), ("flags",), "f_see", ("DOT_L_CE", "branch")):
        part = hill.evaluate(FLEXOR, *cols, outputs=outputs)
        names = (outputs,) if isinstance(outputs, str) else outputs
        expected = {n.lower() for n in names}
        assert set(part.outputs) == set(part.to_dict()) == expected
        for name in expected:
            np.testing.assert_array_equal(getattr(part, name), getattr(full, name))
        missing = next(n for n in hill.MtcResult.FIELDS if n not in expected)
        with pytest.raises(AttributeError, match=f"{missing} was not computed"):
            getattr(part, missing)
    # Broadcast (general path) and scalar inputs too.
    part = hill.evaluate(FLEXOR, cols[0][:, None], cols[1][:, None], 0.0, [0.2, 0.9], outputs=("f_mtc",))
    assert part.f_mtc.shape == (1000, 2) and part.outputs == ("f_mtc",)
    with pytest.raises(hill.HillError, match="unknown output 'F_MT'"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, outputs=("F_MT",))
    with pytest.raises(hill.HillError, match="outputs is empty"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, outputs=())


# --- the arm model's arguments ---------------------------------------


def test_t_eval_must_be_non_decreasing() -> None:
    with pytest.raises(hill.HillError, match=r"t_eval must be non-decreasing: t_eval\[2\] = 0.2 < t_eval\[1\] = 0.5"):
        hill.simulate_arm(t_eval=[0.0, 0.5, 0.2])
    assert hill.simulate_arm(t_eval=[0.0, 0.5, 0.5]).t.size == 3  # repeated times are fine


def test_rhs_checks_t_and_names_the_state_component() -> None:
    arm = hill.ArmModel()
    y = arm.y0
    with pytest.raises(hill.HillError, match=r"invalid t = NaN s"):
        arm.rhs(float("nan"), y)
    bad = y.copy()
    bad[0] = np.nan
    with pytest.raises(hill.HillError, match=r"y\[0\] = phi = NaN rad"):
        arm.rhs(0.0, bad)
    bad = y.copy()
    bad[3] = np.inf
    with pytest.raises(hill.HillError, match=r"y\[3\] = l_CE_ext = inf m"):
        arm.rhs(0.0, list(bad))  # the non-ndarray path checks the same
    with pytest.raises(hill.HillError, match=r"y has 3 components, expected 4 \(phi, dphi_dt, l_CE_flex, l_CE_ext\)"):
        arm.rhs(0.0, y[:3])
    bad = y.copy()
    bad[0] = 50.0  # the moment-arm polynomial gives a negative l_MTC here
    with pytest.raises(hill.HillError, match=r"rhs at t = 0 s \(phi = 50 rad, .*\): invalid input l_MTC"):
        arm.rhs(0.0, bad)
    # Strided and integer-free inputs give the same result as the contiguous array.
    wide = np.zeros((4, 2))
    wide[:, 0] = y
    np.testing.assert_array_equal(arm.rhs(0.0, wide[:, 0]), arm.rhs(0.0, y))


def test_t_events_hold_the_reach_time() -> None:
    run = hill.simulate_arm()
    assert len(run.t_events) == 1
    np.testing.assert_array_equal(run.t_events[0], [run.summary["t_reach_s"]])
    short = hill.simulate_arm(t_end=0.05)
    assert short.summary["t_reach_s"] is None and short.t_events[0].shape == (0,)

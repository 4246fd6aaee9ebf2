"""Bad input: every error is a HillError (a ValueError) or TypeError naming the quantity."""

from __future__ import annotations

import numpy as np
import pytest

import hill

FLEXOR = hill.Params.flexor_2014()
GOOD = dict(l_ce=0.09, l_mtc=0.27, dot_l_mtc=0.1, q=0.5)


def call(**changes: object) -> hill.MtcResult:
    args = {**GOOD, **changes}
    return hill.evaluate(FLEXOR, args["l_ce"], args["l_mtc"], args["dot_l_mtc"], args["q"])


def test_hierarchy() -> None:
    assert issubclass(hill.HillError, ValueError)
    assert issubclass(hill.IntegrationError, hill.HillError)


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"l_ce": np.nan}, "invalid input l_CE = NaN"),
        ({"l_ce": -0.01}, "invalid input l_CE = -0.01"),
        ({"l_mtc": np.inf}, "invalid input l_MTC = inf"),
        ({"dot_l_mtc": -np.inf}, "invalid input dot_l_MTC = -inf"),
        ({"q": np.nan}, "invalid input q = NaN"),
        ({"q": 1.5}, "invalid input q = 1.5: must be in [0.001, 1]"),
        ({"q": 0.0001}, "invalid input q = 0.0001"),
        ({"l_ce": 0.3}, "invalid input l_CE = 0.3: must be finite and < l_MTC = 0.27"),
        ({"l_ce": 0.27}, "l_CE = 0.27"),
    ],
)
def test_invalid_states(changes: dict[str, float], expected: str) -> None:
    with pytest.raises(hill.InvalidStateError) as info:
        call(**changes)
    assert expected in str(info.value)
    assert info.value.index == 0 and info.value.multi_index == ()


def test_error_reports_flat_and_multi_index() -> None:
    l_ce = np.full((3, 4), 0.09)
    l_ce[2, 1] = np.nan
    with pytest.raises(hill.HillError) as info:
        hill.evaluate(FLEXOR, l_ce, 0.27, 0.0, 0.5)
    e = info.value
    assert str(e).startswith("state 9 (index (2, 1)): invalid input l_CE = NaN")
    assert isinstance(e, hill.InvalidStateError)
    assert e.index == 9 and e.multi_index == (2, 1)
    assert e.reason.startswith("invalid input l_CE")


def test_first_failing_index_is_reported() -> None:
    q = np.full(10, 0.5)
    q[[4, 7]] = 2.0
    with pytest.raises(hill.HillError, match=r"^state 4: invalid input q = 2"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, q)


@pytest.mark.parametrize("threads", [None, 2])
def test_million_states_with_one_nan(threads: int | None) -> None:
    n = 1_000_000
    rng = np.random.default_rng(0)
    l_ce = rng.uniform(0.08, 0.1, n)
    dot = rng.uniform(-1.0, 1.0, n)
    bad = 765_432
    dot[bad] = np.nan
    with pytest.raises(hill.HillError, match=rf"^state {bad}: invalid input dot_l_MTC = NaN") as info:
        hill.evaluate(FLEXOR, l_ce, 0.27, dot, 0.5, threads=threads)
    assert isinstance(info.value, hill.InvalidStateError) and info.value.index == bad


def test_equilibrium_errors() -> None:
    with pytest.raises(hill.HillError, match=r"no static equilibrium for l_MTC = 0.17"):
        hill.equilibrium_l_ce(FLEXOR, 0.17, 0.5)  # slack tendon: l_MTC <= l_SEE0
    with pytest.raises(hill.HillError, match=r"^state 2: invalid input q = NaN"):
        hill.equilibrium_l_ce(FLEXOR, 0.27, [0.5, 0.6, np.nan])
    with pytest.raises(hill.HillError, match="l_MTC = -1"):
        hill.equilibrium_l_ce(FLEXOR, -1.0, 0.5)


def test_shapes_that_do_not_broadcast() -> None:
    with pytest.raises(hill.HillError, match=r"do not broadcast.*l_CE \(3,\).*q \(4,\)"):
        hill.evaluate(FLEXOR, np.full(3, 0.09), 0.27, 0.0, np.full(4, 0.5))
    with pytest.raises(ValueError):
        hill.equilibrium_l_ce(FLEXOR, np.full(2, 0.27), np.full(3, 0.5))


def test_unknown_model_and_bad_threads() -> None:
    with pytest.raises(hill.HillError, match="unknown variant 'hill1938': expected 'haeufle2014' or 'previous'"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, variant="hill1938")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, variant=2014)  # type: ignore[arg-type]
    with pytest.raises(hill.HillError, match="threads = 0"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, 0.5, threads=0)
    with pytest.raises(hill.HillError, match="unknown variant 'x'"):
        hill.simulate_arm("x")


def test_wrong_types() -> None:
    with pytest.raises(TypeError, match=r"params must be a hill\.Params"):
        hill.evaluate("flexor", 0.09, 0.27, 0.0, 0.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="q must be real numbers"):
        hill.evaluate(FLEXOR, 0.09, 0.27, 0.0, "half")
    with pytest.raises(TypeError, match="l_CE must be real numbers"):
        hill.evaluate(FLEXOR, 0.09 + 1j, 0.27, 0.0, 0.5)
    with pytest.raises(TypeError, match="l_MTC must be real numbers"):
        hill.equilibrium_l_ce(FLEXOR, [None], 0.5)


def test_invalid_parameters() -> None:
    with pytest.raises(hill.HillError) as info:
        hill.Params(F_max=-1.0)
    assert str(info.value) == "invalid parameter F_max = -1: must be finite and > 0"
    with pytest.raises(hill.HillError, match="invalid parameter R_SE = 2"):
        hill.Params.extensor_2014().replace(R_SE=2.0)
    with pytest.raises(hill.HillError, match="invalid parameter l_SEE0 = NaN"):
        hill.Params(l_SEE0=float("nan"))
    with pytest.raises(hill.HillError, match="F_eccentric"):
        hill.Params(F_eccentric=0.5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'F_mx'; did you mean 'F_max'"):
        hill.Params(F_mx=1.0)
    with pytest.raises(TypeError, match="F_max must be a real number, got str"):
        hill.Params(F_max="big")  # type: ignore[arg-type]


def test_invalid_scenarios() -> None:
    with pytest.raises(hill.HillError, match="invalid parameter I = -1"):
        hill.ArmModel(I=-1.0)
    with pytest.raises(hill.HillError, match="invalid parameter q_flex = 2"):
        hill.simulate_arm(q_flex=2.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'q_flx'; did you mean 'q_flex'"):
        hill.simulate_arm(q_flx=0.5)
    with pytest.raises(hill.HillError, match="unknown activation 'fast'"):
        hill.ArmModel(activation="fast")
    with pytest.raises(hill.HillError, match="flex_lmtc has 4 coefficients"):
        hill.ArmScenario(flex_lmtc=[0.3, 0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match=r"flexor must be a hill\.Params"):
        hill.ArmScenario(flexor=3)  # type: ignore[arg-type]
    with pytest.raises(hill.HillError, match="invalid parameter F_max = 0"):
        hill.ArmScenario(extensor={"F_max": 0.0})
    with pytest.raises(hill.HillError, match="t_eval"):
        hill.simulate_arm(t_eval=[0.0, 2.0])
    with pytest.raises(hill.HillError, match="t_eval"):
        hill.simulate_arm(t_eval=[0.5, 0.2])
    with pytest.raises(hill.HillError):
        hill.simulate_arm(rtol=-1.0)


def test_rhs_errors() -> None:
    arm = hill.ArmModel()
    with pytest.raises(hill.HillError, match="y has 3 components, expected 4"):
        arm.rhs(0.0, [0.0, 0.0, 0.09])
    y = arm.y0
    y[2] = 1.0  # l_CE,flex beyond l_MTC
    with pytest.raises(
        hill.HillError, match=r"rhs at t = 0.5 s \(phi = .*, l_CE_flex = 1 m, .*\): invalid input l_CE = 1"
    ):
        arm.rhs(0.5, y)


def test_integration_error_carries_the_time() -> None:
    # A flexor path that shortens through zero as the elbow flexes: l_MTC drops below
    # l_CE mid-run (the same scenario as the Rust and CLI tests).
    with pytest.raises(hill.IntegrationError) as info:
        hill.simulate_arm(flex_lmtc=[0.45, -0.2, 0.0])
    e = info.value
    assert 0.0 < e.t < 3.0
    assert "muscle model failed" in str(e)
    assert f"t = {e.t}" in str(e)


def test_exceptions_are_hill_classes_with_constructor_set_attributes() -> None:
    import pickle

    assert issubclass(hill.InvalidStateError, hill.HillError)
    for cls in (hill.HillError, hill.InvalidStateError, hill.IntegrationError):
        assert cls.__module__ == "hill"
        assert cls is getattr(hill._hill, cls.__name__)  # the extension raises these classes
    e = hill.InvalidStateError("state 3 (index (1, 0)): bad", 3, [1, 0], "bad")
    assert (e.index, e.multi_index, e.reason, str(e)) == (3, (1, 0), "bad", "state 3 (index (1, 0)): bad")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is hill.InvalidStateError and (back.index, back.multi_index, back.reason) == (3, (1, 0), "bad")
    t = pickle.loads(pickle.dumps(hill.IntegrationError("failed at t = 0.25 s", 0.25)))
    assert type(t) is hill.IntegrationError and t.t == 0.25 and str(t) == "failed at t = 0.25 s"
    assert str(pickle.loads(pickle.dumps(hill.HillError("x")))) == "x"


def test_a_located_error_keeps_the_chain_to_the_chunks_error() -> None:
    l_ce = np.full((3, 4), 0.09)
    l_ce[1, 2] = -1.0
    with pytest.raises(hill.InvalidStateError) as info:
        hill.evaluate(FLEXOR, l_ce, 0.27, 0.0, 0.5)
    cause = info.value.__cause__
    assert isinstance(cause, hill.InvalidStateError) and cause.reason == info.value.reason
    assert info.value.multi_index == (1, 2)
    with pytest.raises(hill.InvalidStateError) as eq:
        hill.equilibrium_l_ce(FLEXOR, [[0.27, 0.1]], 0.5)
    assert eq.value.multi_index == (0, 1) and eq.value.__cause__ is not None


@pytest.mark.parametrize("bits", [-1, 256, 10**30])
def test_flag_names_out_of_range_is_a_hill_error(bits: int) -> None:
    with pytest.raises(hill.HillError, match=rf"^invalid bits = {bits}: must be an integer in 0..=255$"):
        hill.flag_names(bits)
    with pytest.raises(hill.HillError, match=rf"^invalid bits = {bits}: must be an integer in 0..=255$"):
        hill.kink_names(bits)


def test_flag_names_takes_integers_only() -> None:
    assert hill.flag_names(np.uint8(hill.FLAG_SEE_SLACK)) == ["see_slack"]
    assert hill.flag_names(255)[-1] == "invalid_input"
    for bad in (1.0, True, "1"):
        with pytest.raises(TypeError, match="bits must be an integer"):
            hill.flag_names(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(("rtol", "atol"), [(1e-300, 0.0), (1e-15, 1e-9), (0.0, 1e-9)])
def test_tolerances_below_round_off_are_refused_before_integrating(rtol: float, atol: float) -> None:
    # rtol >= 100 eps, SciPy's floor: below it no step can meet the tolerance (whatever atol).
    message = f"invalid parameter rtol = {rtol:g}: must be finite and >= 2.220446049250313e-14"
    with pytest.raises(hill.HillError, match=message) as info:
        hill.simulate_arm(rtol=rtol, atol=atol)
    assert not isinstance(info.value, hill.IntegrationError)
    with pytest.raises(hill.HillError, match=r"must be finite and >= 2\.220446049250313e-14"):
        hill.sweep_arm({"q_flex": [0.5, 0.6]}, rtol=rtol, atol=atol)
    t = np.linspace(0.0, 0.1, 11)
    with pytest.raises(hill.HillError, match=r"must be finite and >= 2\.220446049250313e-14"):
        hill.simulate_driven(FLEXOR, t, l_mtc=np.full(11, 0.264), u=np.full(11, 0.5), rtol=rtol, atol=atol)
    # The floor itself integrates.
    assert hill.simulate_arm(rtol=1e-13, atol=0.0, t_end=0.05).success

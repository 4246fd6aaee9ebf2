"""One name for one thing: ``variant``, ``scenario``, ``params``, the ν exponents.

The old names keep working for one release with a DeprecationWarning that names the new
one, and give exactly the result of the new names (an invariant, not stored values).
"""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest

import hill

FLEXOR = hill.Params.flexor_2014()
STATE = (0.09, 0.27, [-0.3, 0.3], 0.5)


def renamed(old: str, new: str) -> pytest.WarningsRecorder:
    """Expect the DeprecationWarning of ``old`` renamed to ``new``."""
    return pytest.warns(DeprecationWarning, match=f"'{old}' is deprecated and will be removed .*; use '{new}'")


def both_renamed(record: pytest.WarningsRecorder) -> None:
    """Check that ``record`` holds the warnings of model -> variant and params -> scenario."""
    messages = sorted(str(w.message).split(": ", 1)[1] for w in record)
    assert messages == [
        "'model' is deprecated and will be removed in the next release; use 'variant'",
        "'params' is deprecated and will be removed in the next release; use 'scenario'",
    ], messages


def same(a: hill.MtcResult, b: hill.MtcResult) -> None:
    for name in hill.MtcResult.FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_evaluate_and_residual_take_variant_and_the_old_model() -> None:
    new = hill.evaluate(FLEXOR, *STATE, variant="previous")
    with renamed("model", "variant"):
        old = hill.evaluate(FLEXOR, *STATE, model="previous")  # type: ignore[call-arg]
    same(new, old)
    assert new.variant == "previous"
    with renamed("model", "variant"):
        assert new.model == "previous"  # type: ignore[attr-defined, unused-ignore]
    v = new.dot_l_ce
    with renamed("model", "variant"):
        r_old = hill.residual(FLEXOR, 0.09, v, 0.27, [-0.3, 0.3], 0.5, model="previous")  # type: ignore[call-overload]
    np.testing.assert_array_equal(r_old, hill.residual(FLEXOR, 0.09, v, 0.27, [-0.3, 0.3], 0.5, variant="previous"))
    with pytest.raises(TypeError, match="both 'model' \\(deprecated\\) and 'variant'"):
        hill.evaluate(FLEXOR, *STATE, variant="previous", model="previous")  # type: ignore[call-arg]


def test_simulate_arm_takes_variant_positionally_and_scenario() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        positional = hill.simulate_arm("previous", t_end=0.2)  # no warning
        keyword = hill.simulate_arm(variant="previous", scenario={"t_end": 0.2})
    with renamed("model", "variant"):
        old_model = hill.simulate_arm(model="previous", t_end=0.2)  # type: ignore[call-arg]
    with renamed("params", "scenario"):
        old_params = hill.simulate_arm("previous", params={"t_end": 0.2})
    for run in (keyword, old_model, old_params):
        np.testing.assert_array_equal(run.y, positional.y)
        assert run.summary == positional.summary
    assert positional.variant == "previous"
    with renamed("model", "variant"):
        assert positional.model == "previous"


def test_arm_model_takes_variant_and_scenario() -> None:
    s = hill.ArmScenario(q_flex=0.5)
    new = hill.ArmModel("previous", scenario=s)
    with pytest.warns(DeprecationWarning) as record:
        old = hill.ArmModel(model="previous", params=s)
    both_renamed(record)
    np.testing.assert_array_equal(new.rhs(0.0, new.y0), old.rhs(0.0, old.y0))
    assert old.variant == "previous" and old.scenario == s
    with renamed("model", "variant"):
        assert new.model == "previous"
    with pytest.raises(TypeError, match="both 'params' \\(deprecated\\) and 'scenario'"):
        hill.ArmModel(scenario=s, params=s)
    back = pickle.loads(pickle.dumps(new))
    assert back.variant == "previous" and back.scenario == s


def test_sweeps_take_variant_and_scenario(tmp_path: Path) -> None:
    runs = {"q_flex": [0.5, 0.7]}
    new = hill.sweep_arm(runs, variant="previous", scenario={"t_end": 0.3}, threads=1)
    with pytest.warns(DeprecationWarning) as record:
        old = hill.sweep_arm(runs, model="previous", params={"t_end": 0.3}, threads=1)  # type: ignore[call-arg]
    both_renamed(record)
    for k in new:
        np.testing.assert_array_equal(new[k], old[k])
    assert set(new["model"]) == {"previous"}
    pytest.importorskip("dask")
    from hill import dask as hill_dask

    with renamed("model", "variant"):
        local = hill_dask.sweep_arm(runs, client=None, model="previous", threads=1)  # type: ignore[call-arg]
    np.testing.assert_array_equal(local["omega_max_deg_s"], hill.sweep_arm(runs, variant="previous")["omega_max_deg_s"])


def test_simulate_driven_takes_variant() -> None:
    t = np.linspace(0.0, 0.1, 11)
    args = (FLEXOR, t)
    kw = {"l_mtc": np.full(t.size, 0.264), "u": np.full(t.size, 0.5), "energy": None}
    new = hill.simulate_driven(*args, variant="previous", **kw)  # type: ignore[arg-type]
    with renamed("model", "variant"):
        old = hill.simulate_driven(*args, model="previous", **kw)  # type: ignore[arg-type]
    np.testing.assert_array_equal(new.l_ce, old.l_ce)
    assert new.summary["model"] == "previous"


def test_variants_is_the_core_list_and_models_its_deprecated_alias() -> None:
    assert hill.VARIANTS == ("haeufle2014", "previous")
    with renamed("MODELS", "VARIANTS"):
        assert hill.MODELS == hill.VARIANTS  # type: ignore[attr-defined]
    with pytest.raises(AttributeError, match="no attribute 'MODELZ'"):
        hill.MODELZ  # type: ignore[attr-defined]  # noqa: B018


# docs/reference/model.md#muscle-parameters: nu_CE,des = 1.5, nu_CE,asc = 3.0, nu_PEE = 2.5;
# nu_SEE = DeltaU_SEE,nll / DeltaU_SEE,l.
NU = {"nu_CElimb_des": 1.5, "nu_CElimb_asc": 3.0, "nu_PEE": 2.5}
OLD = {"v_CElimb_des": "nu_CElimb_des", "v_CElimb_asc": "nu_CElimb_asc", "v_PEE": "nu_PEE"}


def test_the_exponents_are_named_nu() -> None:
    p = hill.Params.flexor_2014()
    assert {k: getattr(p, k) for k in NU} == NU
    assert [n for n in hill.Params.NAMES if n.startswith(("nu_", "v_"))] == list(NU)
    assert {k: p.to_dict()[k] for k in NU} == NU
    assert p.nu_SEE == p.DeltaU_SEEnll / p.DeltaU_SEEl == 2.5
    with pytest.raises(AttributeError):
        p.nu_SEE = 3.0  # type: ignore[misc]
    assert p.derived["nu_SEE"] == p.nu_SEE
    text = p.to_toml()
    assert "nu_PEE = 2.5" in text and "v_PEE" not in text


@pytest.mark.parametrize(("old", "new"), OLD.items())
def test_the_old_exponent_names_still_work_with_a_warning(old: str, new: str) -> None:
    with renamed(old, new):
        p = hill.Params(**{old: 2.0})
    assert getattr(p, new) == 2.0 and p == hill.Params(**{new: 2.0})
    with renamed(old, new):
        assert hill.Params.flexor_2014().replace(**{old: 2.0}) == p
    with renamed(old, new):
        assert getattr(p, old) == 2.0
    with renamed(old, new):
        assert hill.ArmScenario(flexor={old: 2.0}).flexor == p
    # Files and sweep names accept the old spelling (documented as deprecated), silently.
    assert hill.Params.from_toml(f"[flexor]\n{old} = 2.0\n") == p
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = hill.sweep_arm({f"flexor.{old}": [2.0]}, variant="previous")
    b = hill.sweep_arm({f"flexor.{new}": [2.0]}, variant="previous")
    assert a["omega_max_deg_s"][0] == b["omega_max_deg_s"][0]


def test_bad_exponents_are_reported_under_their_new_names() -> None:
    with pytest.raises(hill.HillError, match=r"invalid parameter nu_PEE = 0: must be finite and > 0"):
        hill.Params(nu_PEE=0.0)
    with pytest.raises(TypeError, match="did you mean 'nu_PEE'"):
        hill.Params(nu_PE=1.0)

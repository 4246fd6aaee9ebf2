"""Comparisons of model results computed along different paths (scalar, SIMD lanes, dual
numbers): equal to round-off, not bit for bit. The lane levels of the batch kernel fuse
multiply-adds and evaluate exp in vector registers (hill-core's tests/simd.rs bounds them
at 1e-12 relative on 10^6 random states); branch and flags must be equal."""

from __future__ import annotations

from typing import Any

import numpy as np

import hill

REAL = ("dot_l_ce", "f_mtc", "f_see", "f_pee", "f_isom", "f_ce", "f_sde")


def scales(params: hill.Params) -> dict[str, float]:
    """The natural magnitude of each real output (the absolute floor of the comparison)."""
    force = params.F_max
    return {"dot_l_ce": params.l_CEopt * params.B_rel0, "f_isom": 1.0} | {
        name: force for name in REAL if name.startswith("f_") and name != "f_isom"
    }


def assert_close(got: Any, want: Any, params: hill.Params, name: str, where: str = "") -> None:
    """Output `name` of two evaluations of the same states, to 1e-12 of it or of its scale."""
    got, want = np.asarray(got), np.asarray(want)
    label = f"{name}{where}"
    if name in REAL:
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * scales(params)[name], err_msg=label)
    else:
        np.testing.assert_array_equal(got, want, err_msg=label)


def assert_same_results(got: hill.MtcResult, want: hill.MtcResult, params: hill.Params) -> None:
    """Every output field present in both, to round-off (branch and flags exactly)."""
    for name in hill.MtcResult.FIELDS:
        if name in got.outputs and name in want.outputs:
            assert_close(getattr(got, name), getattr(want, name), params, name)

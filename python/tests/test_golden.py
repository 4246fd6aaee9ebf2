"""Every row of the golden files (the authors' Matlab code, crates/hill-core/tests/data/golden) through hill."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MUSCLES

import hill

# crates/hill-core/tests/data/golden/README.md: 1e-9 relative, absolute floors 1e-9 N and 1e-12 m/s.
OUTPUTS = {
    "F_MTC": ("f_mtc", 1e-9),
    "dot_l_CE": ("dot_l_ce", 1e-12),
    "F_SEE": ("f_see", 1e-9),
    "F_PEE": ("f_pee", 1e-9),
    "F_isom": ("f_isom", 1e-12),
    "F_CE": ("f_ce", 1e-9),
    "F_SDE": ("f_sde", 1e-9),
}


def assert_close(actual: np.ndarray, expected: np.ndarray, floor: float, what: str) -> None:
    err = np.abs(actual - expected)
    bound = np.maximum(1e-9 * np.abs(expected), floor)
    bad = np.flatnonzero(err > bound)
    assert bad.size == 0, (
        f"{what}: {bad.size} rows off, first row {bad[0]}: {actual.flat[bad[0]]!r} vs {expected.flat[bad[0]]!r}"
    )


@pytest.mark.parametrize("muscle", [1, 2])
def test_mtc_reference_vectorised(mtc_reference: dict[str, np.ndarray], muscle: int) -> None:
    rows = mtc_reference["muscle"] == muscle
    assert rows.sum() > 100
    g = {k: v[rows] for k, v in mtc_reference.items()}
    out = hill.evaluate(MUSCLES[muscle], g["l_CE"], g["l_MTC"], g["dot_l_MTC"], g["q"])
    for column, (attr, floor) in OUTPUTS.items():
        assert_close(getattr(out, attr), g[column], floor, f"muscle {muscle} {column}")


def test_mtc_reference_every_row_scalar(mtc_reference: dict[str, np.ndarray]) -> None:
    g = mtc_reference
    for i in range(g["muscle"].size):
        params = MUSCLES[int(g["muscle"][i])]
        out = hill.evaluate(params, g["l_CE"][i], g["l_MTC"][i], g["dot_l_MTC"][i], g["q"][i])
        for column, (attr, floor) in OUTPUTS.items():
            assert_close(getattr(out, attr), g[column][i], floor, f"row {i} {column}")


def test_mtc_reference_branch_follows_the_velocity_sign(mtc_reference: dict[str, np.ndarray]) -> None:
    # docs/reference/model.md#evaluation-order step 7: the eccentric branch is taken exactly when
    # the concentric root is > 0; the authors' code then keeps the eccentric root, whose sign is
    # that of the velocity.
    g = mtc_reference
    for muscle, params in MUSCLES.items():
        rows = g["muscle"] == muscle
        out = hill.evaluate(params, g["l_CE"][rows], g["l_MTC"][rows], g["dot_l_MTC"][rows], g["q"][rows])
        eccentric = out.branch == hill.BRANCH_ECCENTRIC
        negative_root = (out.flags & hill.FLAG_ECCENTRIC_ROOT_NEGATIVE) != 0
        assert np.all(g["dot_l_CE"][rows][eccentric & ~negative_root] >= 0)
        assert np.all(g["dot_l_CE"][rows][~eccentric] <= 0)


@pytest.mark.parametrize("muscle", [1, 2])
def test_equilibrium_reference(equilibrium_reference: dict[str, np.ndarray], muscle: int) -> None:
    rows = equilibrium_reference["muscle"] == muscle
    g = {k: v[rows] for k, v in equilibrium_reference.items()}
    l_ce = hill.equilibrium_l_ce(MUSCLES[muscle], g["l_MTC"], g["q"])
    assert l_ce.shape == g["l_MTC"].shape
    np.testing.assert_allclose(l_ce, g["l_CE_init"], rtol=0, atol=1e-12)


def test_equilibrium_reference_every_row_scalar(equilibrium_reference: dict[str, np.ndarray]) -> None:
    g = equilibrium_reference
    for i in range(g["muscle"].size):
        l_ce = hill.equilibrium_l_ce(MUSCLES[int(g["muscle"][i])], g["l_MTC"][i], g["q"][i])
        assert l_ce.shape == ()
        assert abs(float(l_ce) - g["l_CE_init"][i]) <= 1e-12


def test_model_md_reference_values() -> None:
    # docs/reference/model.md#reference-checks: flexor at l_MTC = 0.264 m.
    flexor = hill.Params.flexor_2014()
    l_ce = hill.equilibrium_l_ce(flexor, 0.264, [0.01, 0.5, 1.0])
    np.testing.assert_allclose(l_ce, [0.0893969762, 0.0840122266, 0.0806196902], rtol=0, atol=1e-10)
    out = hill.evaluate(flexor, l_ce[1], 0.264, 0.0, 0.5)
    assert abs(float(out.f_mtc) - 699.66) < 0.005
    assert abs(float(out.dot_l_ce)) < 1e-9
    # d_SE,max = D_SE F_max A_rel0 / (l_CEopt B_rel0) = 514.49 N s/m (docs/reference/model.md#derived-constants).
    assert abs(flexor.derived["d_SEmax"] - 514.49) < 0.005

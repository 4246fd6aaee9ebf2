"""Parameter sweeps: hill.sweep_arm (threads) and hill.dask.sweep_arm (a LocalCluster)."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

import hill

SUMMARY = [
    "t_reach_s",
    "omega_max_deg_s",
    "t_omega_max_s",
    "phi_max_deg",
    "phi_end_deg",
    "rhs_evals",
    "steps_accepted",
    "steps_rejected",
    "stage_retries",
    "flexor_flags",
    "extensor_flags",
]


def grid() -> dict[str, np.ndarray]:
    q = np.repeat([0.45, 0.66, 0.9], 3)
    inertia = np.tile([0.04, 0.05, 0.06], 3)
    f_max = np.linspace(1300.0, 1500.0, 9)
    return {"q_flex": q, "I": inertia, "flexor.F_max": f_max}


def one_by_one(runs: dict[str, np.ndarray], model: str) -> list[dict[str, object]]:
    out = []
    for i in range(len(runs["q_flex"])):
        flexor = hill.Params.flexor_2014().replace(F_max=float(runs["flexor.F_max"][i]))
        s = hill.simulate_arm(model, q_flex=float(runs["q_flex"][i]), I=float(runs["I"][i]), flexor=flexor)
        out.append(s.summary)
    return out


def assert_rows_equal(rows: dict[str, np.ndarray], singles: list[dict[str, object]]) -> None:
    for i, single in enumerate(singles):
        assert rows["error"][i] == ""
        assert rows["model"][i] == single["model"]
        for key in SUMMARY:
            want = single[key]
            got = rows[key][i]
            if want is None:
                assert np.isnan(got), (i, key)
            elif key.endswith("_flags"):
                assert hill.flag_names(got) == want, (i, key, got, want)
            else:
                assert got == want, (i, key, got, want)


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("model", ["haeufle2014", "previous"])
def test_sweep_equals_single_runs_exactly(threads: int, model: str) -> None:
    runs = grid()
    rows = hill.sweep_arm(runs, variant=model, threads=threads)
    assert list(rows)[:3] == ["q_flex", "I", "flexor.F_max"]
    np.testing.assert_array_equal(rows["q_flex"], runs["q_flex"])
    assert_rows_equal(rows, one_by_one(runs, model))


def test_list_of_dicts_equals_dict_of_arrays() -> None:
    runs = grid()
    as_list = [{k: float(v[i]) for k, v in runs.items()} for i in range(9)]
    a, b = hill.sweep_arm(runs, threads=2), hill.sweep_arm(as_list, threads=1)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_an_invalid_value_fails_only_its_row() -> None:
    rows = hill.sweep_arm({"q_ext": [0.12, 3.0, 0.2]})
    assert rows["error"][1] == "invalid parameter q_ext = 3: must be in [0.001, 1]"
    assert np.isnan(rows["omega_max_deg_s"][1]) and rows["rhs_evals"][1] == -1
    assert rows["error"][0] == rows["error"][2] == ""
    assert rows["omega_max_deg_s"][0] > 0
    assert rows["flexor_flags"][1] == 0 and rows["extensor_flags"][1] == 0


def test_columns_are_typed_arrays() -> None:
    # A relaxed extensor makes the flexor's tendon go slack (the summary's flags say so).
    rows = hill.sweep_arm({"q_ext": [0.12, 0.001, 3.0]}, threads=2)
    for key in ("rhs_evals", "steps_accepted", "steps_rejected", "stage_retries"):
        assert rows[key].dtype == np.int64, key
    for key in ("t_reach_s", "omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg", "q_ext"):
        assert rows[key].dtype == np.float64, key
    for key in ("flexor_flags", "extensor_flags"):
        assert rows[key].dtype == np.uint8 and rows[key].shape == (3,), key
    for key in ("error", "model"):
        assert rows[key].dtype.kind == "U" and rows[key].shape == (3,), key
    # The bits are the summary's flags, as MtcResult.flags encodes them.
    slack = hill.simulate_arm(q_ext=0.001).summary["flexor_flags"]
    assert hill.flag_names(rows["flexor_flags"][1]) == slack
    assert rows["flexor_flags"][1] & hill.Flag.SEE_SLACK and rows["flexor_flags"][0] == 0
    assert rows["error"][2].startswith("invalid parameter q_ext = 3") and rows["rhs_evals"][2] == -1


def test_bad_grids_are_rejected_with_a_message() -> None:
    with pytest.raises(hill.HillError, match=r"unknown sweep parameter 'q_flx'; did you mean 'q_flex'\?"):
        hill.sweep_arm({"q_flx": [0.5]})
    with pytest.raises(hill.HillError, match="ragged sweep"):
        hill.sweep_arm({"q_flex": [0.5, 0.6], "I": [0.05]})
    with pytest.raises(hill.HillError, match="ragged sweep"):
        hill.sweep_arm([{"q_flex": 0.5}, {"I": 0.05}])
    with pytest.raises(hill.HillError, match="empty sweep"):
        hill.sweep_arm({"q_flex": []})
    with pytest.raises(hill.HillError, match="empty sweep"):
        hill.sweep_arm([])
    with pytest.raises(hill.HillError, match="unknown variant 'hill'"):
        hill.sweep_arm({"q_flex": [0.5]}, variant="hill")  # type: ignore[arg-type]
    with pytest.raises(hill.HillError, match="threads"):
        hill.sweep_arm({"q_flex": [0.5]}, threads=0)


def assert_same_rows(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert list(a) == list(b)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_a_grid_file_is_the_runs_hill_sweep_reads(tmp_path: pathlib.Path) -> None:
    # TOML: the cartesian product of the axes, the last one varying fastest.
    toml = tmp_path / "grid.toml"
    toml.write_text("q_flex = [0.45, 0.66, 0.9]\n[arm]\nI = [0.04, 0.05, 0.06]\n")
    product = {"q_flex": np.repeat([0.45, 0.66, 0.9], 3), "I": np.tile([0.04, 0.05, 0.06], 3)}
    assert_same_rows(hill.sweep_arm(toml, threads=2), hill.sweep_arm(product, threads=2))
    # CSV: one row per run, in file order (the path may be a str).
    runs = grid()
    csv = tmp_path / "grid.csv"
    lines = [",".join(runs)] + [",".join(repr(float(v[i])) for v in runs.values()) for i in range(9)]
    csv.write_text("# runs\n" + "\n".join(lines) + "\n")
    assert_same_rows(hill.sweep_arm(str(csv), threads=1), hill.sweep_arm(runs, threads=1))


def test_bad_grid_files_name_the_file_and_line(tmp_path: pathlib.Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text('q_flex = [0.5]\nI = [1, "x"]\n')
    with pytest.raises(hill.HillError, match=r"bad.toml: line 2: `I`: value 2 must be a number, not a string"):
        hill.sweep_arm(bad)
    with pytest.raises(hill.HillError, match=r"must end in .toml \(axes\) or .csv \(rows\)"):
        hill.sweep_arm(tmp_path / "grid.txt")
    with pytest.raises(FileNotFoundError):
        hill.sweep_arm(tmp_path / "missing.csv")


def test_dask_local_cluster_returns_exactly_the_local_result() -> None:
    distributed = pytest.importorskip("distributed")
    import hill.dask

    runs = grid()
    local = hill.sweep_arm(runs, threads=1)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        with distributed.Client(cluster) as client:
            for partitions in (1, 3, 9, 20):
                remote = hill.dask.sweep_arm(runs, client=client, partitions=partitions, threads=1)
                assert list(remote) == list(local)
                for k in local:
                    np.testing.assert_array_equal(remote[k], local[k], err_msg=f"{k}, {partitions}")
            default = hill.dask.sweep_arm(runs, client=client)
            np.testing.assert_array_equal(default["omega_max_deg_s"], local["omega_max_deg_s"])
    finally:
        cluster.close()
    assert cluster.status.name == "closed"

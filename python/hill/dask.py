"""Spread an arm sweep over a Dask cluster (``pip install hill-muscle[dask]``).

Each partition of runs becomes one task that calls :func:`hill.sweep_arm` on a worker
(which itself uses every core of that worker); the rows come back in input order and
equal the local :func:`hill.sweep_arm` result exactly, column types included.

On this machine::

    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, \\
            Client(cluster) as client:
        rows = hill.dask.sweep_arm({"q_flex": np.linspace(0.3, 1, 1000)}, client=client)

On a real cluster, connect the client to its scheduler instead
(``Client("tcp://scheduler:8786")``, or a dask-jobqueue / dask-kubernetes cluster
object); every worker needs the same ``hill-muscle`` version installed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hill

from ._arm import _sweep_columns
from ._deprecation import renamed_keywords
from ._types import ScenarioLike, Variant

__all__ = ["sweep_arm"]


def _run_partition(
    cols: dict[str, Any], variant: Variant, threads: int | None, rtol: float, atol: float, scenario: Any
) -> dict[str, NDArray[Any]]:
    """Run one partition on a worker."""
    return hill.sweep_arm(cols, variant=variant, threads=threads, rtol=rtol, atol=atol, scenario=scenario)


@renamed_keywords(model="variant")
def sweep_arm(
    runs: Mapping[str, ArrayLike] | Sequence[Mapping[str, float]],
    *,
    client: Any = None,
    partitions: int | None = None,
    variant: Variant = "haeufle2014",
    threads: int | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    scenario: ScenarioLike = None,
) -> dict[str, NDArray[Any]]:
    """Run :func:`hill.sweep_arm` over a Dask cluster; the same result, in input order.

    Parameters
    ----------
    runs : dict of array_like, or list of dict
        Parameter values per run, named as for :func:`hill.sweep_arm`.
    client : dask.distributed.Client, optional
        Where to run; by default the current client (``distributed.get_client()``); with
        none, the runs are done locally by :func:`hill.sweep_arm`.
    partitions : int, optional
        Number of tasks; by default two per worker (at most one per run).
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant (``model=`` is its deprecated name).
    threads : int, optional
        Threads per task on the worker (passed to :func:`hill.sweep_arm`).
    rtol, atol : float, default 1e-6, 1e-9
        The integrator's tolerances.
    scenario : ArmScenario, dict, str or os.PathLike, optional
        The base scenario, as for :func:`hill.sweep_arm` (a path must exist on the
        workers).

    Returns
    -------
    dict of str to numpy.ndarray
        Exactly what :func:`hill.sweep_arm` returns for all runs: float64, int64, uint8
        and str columns.

    Raises
    ------
    hill.HillError
        As :func:`hill.sweep_arm` (unknown names, ragged or empty runs, invalid
        tolerances), or ``partitions < 1``.

    Examples
    --------
    Without a Dask client the runs are done locally (with one, on the cluster):

    >>> import hill, hill.dask
    >>> rows = hill.dask.sweep_arm({"q_flex": [0.5, 0.66]}, client=None, threads=1)
    >>> rows["error"].tolist(), rows["rhs_evals"].dtype.name
    (['', ''], 'int64')
    """
    cols = _sweep_columns(runs)
    n = len(next(iter(cols.values()))) if cols else 0
    options: dict[str, Any] = {"variant": variant, "threads": threads, "rtol": rtol, "atol": atol, "scenario": scenario}
    if n == 0:
        return hill.sweep_arm(cols, **options)
    if client is None:
        client = _default_client()
    if client is None:
        # No cluster to spread over: the local result is what a cluster would return.
        return hill.sweep_arm(cols, **options)
    if partitions is None:
        partitions = 2 * max(len(client.scheduler_info().get("workers", {})), 1)
    if int(partitions) < 1:
        raise hill.HillError(f"invalid input partitions = {partitions}: must be >= 1")
    bounds = np.array_split(np.arange(n), min(int(partitions), n))
    parts = [{k: v[idx] for k, v in cols.items()} for idx in bounds]
    futures = client.map(_run_partition, parts, pure=False, **options)
    results: list[dict[str, NDArray[Any]]] = client.gather(futures)
    return {k: np.concatenate([r[k] for r in results]) for k in results[0]}


def _default_client() -> Any:
    """Return the current distributed client, or None to use Dask's local scheduler."""
    try:
        from distributed import get_client

        return get_client()
    except (ImportError, ValueError):
        return None

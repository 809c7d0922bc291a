"""Design sweeps from Python, on this machine or on a Dask cluster (docs/sweeps.md).

    import wingc.sweep
    table = wingc.sweep.run("aspect.toml", out="out/aspect")                 # local threads
    from dask.distributed import Client, LocalCluster
    table = wingc.sweep.run("aspect.toml", out="out/aspect", client=Client(LocalCluster()))

Either way every point's result is written atomically to ``OUT/points/NNNNNN.json`` with
its hash, finished points are skipped when the run is repeated, and the table
(``table.csv``, ``table.npy``) and heat maps are written at the end: the same files as
``wingc sweep FILE --out OUT``. A cluster user changes only the client (a
``dask_jobqueue.SLURMCluster``, ...).
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _native
from . import _count

__all__ = ["run", "load", "Sweep", "SweepTable", "run_point"]


class SweepTable:
    """A finished sweep: ``columns`` (index, the varied parameters, ok, the records),
    ``values`` (points x columns, NaN where a value is missing or not a number),
    ``points`` (every point's result file as a dict) and ``column(name)``."""

    def __init__(self, columns: List[str], values: np.ndarray, points: List[Dict[str, Any]],
                 computed: int, reused: int) -> None:
        self.columns = columns
        self.values = values
        self.points = points
        #: Points computed by this run, and finished points found and kept.
        self.computed = computed
        self.reused = reused

    def column(self, name: str) -> np.ndarray:
        """One column of ``values`` by name."""
        return self.values[:, self.columns.index(name)]

    @property
    def failed(self) -> List[int]:
        """Indices of the points whose computation failed."""
        return [p["index"] for p in self.points if p["status"] != "ok"]

    def __repr__(self) -> str:
        return f"<SweepTable {self.values.shape[0]} points, columns {', '.join(self.columns)}>"


class Sweep:
    """A checked sweep file and its model (see :func:`load`)."""

    def __init__(self, native: "_native.NativeSweep") -> None:
        self._native = native

    def __reduce__(self):
        # pickled as its parts, from which a worker rebuilds it (see run_point)
        return (_sweep_from_parts, (self.parts,))

    @property
    def n_points(self) -> int:
        """The number of points."""
        return self._native.n_points

    @property
    def hash(self) -> str:
        """Changes whenever the file or the model changes."""
        return self._native.hash

    @property
    def parts(self) -> Tuple[str, str, str, str]:
        """``(file_name, text, model_name, model_text)``: what a worker needs."""
        return tuple(self._native.parts)

    def point(self, index: int) -> Dict[str, float]:
        """The varied parameters' values at point ``index``."""
        return dict(self._native.point(_count("index", index)))

    def pending(self, out: Union[str, os.PathLike]) -> List[int]:
        """Points without a current result under ``out``."""
        return list(self._native.pending(os.fspath(out)))


def _sweep_from_parts(parts: Tuple[str, str, str, str]) -> Sweep:
    """A pickled :class:`Sweep` again (see ``Sweep.__reduce__``)."""
    return Sweep(_native.sweep_from_parts(*parts))


def load(path: Union[str, os.PathLike]) -> Sweep:
    """Reads and checks a sweep file (``ValueError`` names the key at fault;
    ``FileNotFoundError`` when there is no such file)."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such sweep file: {path!r}")
    return Sweep(_native.sweep_from_file(path))


def run_point(parts: Tuple[str, str, str, str], index: int) -> str:
    """One point's result file (JSON text), computed from the sweep's ``parts``: the task a
    cluster worker runs. Deterministic: the same parts and index give the same text."""
    return _native.sweep_from_parts(*parts).run_point(index)


def _read_points(out: str, n: int) -> List[Dict[str, Any]]:
    pts = []
    for i in range(n):
        with open(os.path.join(out, "points", f"{i:06d}.json"), encoding="utf-8") as f:
            pts.append(json.load(f))
    return pts


def run(path: Union[str, os.PathLike], *, out: Union[str, os.PathLike, None] = None, client: Any = None,
        jobs: int = 0, retries: int = 3) -> SweepTable:
    """Runs a sweep file; returns its table.

    ``out``: the result directory (default: the file's name without ``.toml``, beside it).
    ``client``: a ``dask.distributed.Client`` to run one task per pending point on its
    cluster (a task that raises is tried ``retries`` times again; one whose worker dies is
    rescheduled by Dask itself, up to its ``distributed.scheduler.allowed-failures``);
    without one, at most ``jobs`` points at a time on this machine (0: one per core).
    Points already finished under ``out`` for this same file and model are kept.
    """
    path = os.fspath(path)
    out = os.fspath(out) if out is not None else os.path.splitext(path)[0]
    sweep = load(path)
    n = sweep.n_points
    if client is None:
        computed, reused, _ = sweep._native.run_local(out, _count("jobs", jobs))
    else:
        todo = sweep.pending(out)
        computed, reused = len(todo), n - len(todo)
        if todo:
            _run_on_cluster(sweep, out, todo, client, retries)
    columns, values = sweep._native.finish(out)
    table = np.asarray(values, dtype=np.float64).reshape(n, len(columns))
    return SweepTable(list(columns), table, _read_points(out, n), computed, reused)


def _run_on_cluster(sweep: Sweep, out: str, todo: List[int], client: Any, retries: int) -> None:
    """One task per point; results are written here, as they arrive, once per point."""
    from dask.distributed import as_completed  # only needed with a cluster

    parts = sweep.parts
    # the key names the sweep and the point: a point computed twice (a task rerun after its
    # worker died) is one key, so its result arrives once
    keys = [f"wingc-sweep-{sweep.hash}-{i}" for i in todo]
    futures = [client.submit(run_point, parts, i, key=k, pure=False, retries=retries) for i, k in zip(todo, keys)]
    written = set()
    for fut in as_completed(futures):
        text = fut.result()
        index = json.loads(text)["index"]
        if index in written:
            raise RuntimeError(f"point {index} arrived twice")
        sweep._native.write_point(out, text)
        written.add(index)
    missing = sorted(set(todo) - written)
    if missing:
        raise RuntimeError(f"{len(missing)} points never arrived (first: {missing[0]})")

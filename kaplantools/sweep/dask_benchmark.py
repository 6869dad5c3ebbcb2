"""Benchmark sections of the dask sweep: throughput on a LocalCluster, and peak memory against the case count.

- :func:`bench_dask_sweep`: runs/s of the benchmark's OpenLoopPlant sweep on a LocalCluster of
  ``workers`` one-thread workers, CSV written; the cluster's start-up is timed apart.
- :func:`bench_dask_memory`: for each case count, a fresh process runs a cheap sweep (a 100 s
  horizon, 2 output points) on a fresh LocalCluster and reports its own peak RSS (the client,
  which orders and writes the rows) and the workers' peak RSS. The cases come from
  :class:`RandomCases`, which holds one row of a numpy array per case instead of a dict, so
  that the measurement shows what the sweep itself holds.
"""
from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from kaplantools.sweep.spec import Case


class RandomCases(Sequence):
    """The cases of :func:`kaplantools.sweep.spec.random_cases`, made on demand from one (n, k) array."""

    def __init__(self, n: int, ranges: Mapping[str, Sequence[float]], seed: int = 0) -> None:
        self._names = list(ranges)
        low = np.array([float(r[0]) for r in ranges.values()])
        high = np.array([float(r[1]) for r in ranges.values()])
        self._values = low + np.random.default_rng(seed).random((n, len(self._names))) * (high - low)

    def __len__(self) -> int:
        return len(self._values)

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        return {name: float(v) for name, v in zip(self._names, self._values[index])}


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


def bench_dask_sweep(fmu: Path, cases: Sequence[Case], outputs: Sequence[str], stop_time: float, interval: float,
                     workers: int = 2, repeats: int = 3, chunk_size: int = 16) -> dict[str, Any]:
    """Wall time and runs/s of a sweep of ``cases`` on a LocalCluster, the CSV included."""
    try:
        import distributed  # noqa: F401
    except ImportError as error:
        return {"unavailable": f"dask.distributed not installed: {error}"}
    from kaplantools.sweep.csv_stream import CsvRowWriter
    from kaplantools.sweep.dask_engine import dask_client, run_cases_dask
    from kaplantools.sweep.runners import FmuRunnerFactory

    if not fmu.is_file():
        return {"unavailable": f"no FMU at {fmu}"}
    factory = FmuRunnerFactory(fmu, stop_time, interval, tuple(outputs))
    names = list(dict.fromkeys(k for c in cases[:100] for k in c))
    samples, failed = [], 0
    t0 = time.perf_counter()
    with dask_client(f"local:{workers}") as client, tempfile.TemporaryDirectory(prefix="kaplan-bench-") as tmp:
        startup = time.perf_counter() - t0
        for k in range(repeats):
            with CsvRowWriter(Path(tmp) / f"s{k}.csv", names, outputs, len(cases)) as writer:
                t1 = time.perf_counter()
                run_cases_dask(client, factory, cases, outputs, stop_time, writer.write, chunk_size)
                samples.append(time.perf_counter() - t1)
                failed = writer.failed
    median = float(np.median(samples))
    return {"cases": len(cases), "workers": workers, "chunk_size": chunk_size, "stop_time": stop_time,
            "output_interval": interval, "median_s": median, "min_s": min(samples), "max_s": max(samples),
            "runs_per_s": len(cases) / median, "failed_rows": failed, "cluster_startup_s": startup}


def _memory_child(fmu: str, n: int, workers: int, chunk_size: int) -> dict[str, Any]:
    from kaplantools.sweep.csv_stream import CsvRowWriter
    from kaplantools.sweep.dask_engine import dask_client, run_cases_dask
    from kaplantools.sweep.runners import FmuRunnerFactory

    ranges = {"source.Q_fixed": [50.0, 600.0], "dam.A": [1e4, 1e6]}
    cases = RandomCases(n, ranges, seed=1)
    factory = FmuRunnerFactory(Path(fmu), 100.0, 100.0, ("dam.h",))
    before = _peak_rss_mb()
    with dask_client(f"local:{workers}") as client, tempfile.TemporaryDirectory(prefix="kaplan-mem-") as tmp:
        after_start = _peak_rss_mb()
        t0 = time.perf_counter()
        with CsvRowWriter(Path(tmp) / "m.csv", list(ranges), ["dam.h"], n) as writer:
            run_cases_dask(client, factory, cases, ("dam.h",), 100.0, writer.write, chunk_size)
            rows, failed = writer.rows, writer.failed
        seconds = time.perf_counter() - t0
        worker_peaks = client.run(_peak_rss_mb)
    return {"cases": n, "rows": rows, "failed_rows": failed, "seconds": seconds, "runs_per_s": n / seconds,
            "client_peak_rss_mb_before_cluster": before, "client_peak_rss_mb_after_start": after_start,
            "client_peak_rss_mb": _peak_rss_mb(), "worker_peak_rss_mb": max(worker_peaks.values())}


def bench_dask_memory(fmu: Path, counts: Sequence[int] = (1000, 10000, 100000), workers: int = 2,
                      chunk_size: int = 256, timeout: float = 1800.0) -> dict[str, Any]:
    """Peak RSS of client and workers for sweeps of ``counts`` cases, each in a fresh process."""
    try:
        import distributed  # noqa: F401
    except ImportError as error:
        return {"unavailable": f"dask.distributed not installed: {error}"}
    if not fmu.is_file():
        return {"unavailable": f"no FMU at {fmu}"}
    rows = []
    for n in counts:
        done = subprocess.run([sys.executable, "-m", "kaplantools.sweep.dask_benchmark", str(fmu), str(n),
                               str(workers), str(chunk_size)], capture_output=True, text=True, timeout=timeout)
        if done.returncode != 0:
            rows.append({"cases": n, "unavailable": done.stderr.strip().splitlines()[-1:] or ["failed"]})
            continue
        rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return {"workers": workers, "chunk_size": chunk_size, "stop_time": 100.0, "output_points": 2, "runs": rows}


if __name__ == "__main__":
    print(json.dumps(_memory_child(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]))))

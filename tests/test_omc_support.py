"""The session's omc FMUs under pytest-xdist (tests/omc_support.py: shared_omc_fmus): the workers export
batches each instead of one worker all of them. omc is not run: the export is replaced by a stand-in."""
from __future__ import annotations

import fcntl
import threading
import time
from pathlib import Path

import pytest

import omc_support
from kaplantools.library import example_models


class _Factory:
    """What shared_omc_fmus uses of pytest's TempPathFactory: a worker's base temp dir in the shared folder."""

    def __init__(self, base: Path) -> None:
        self._base = base

    def getbasetemp(self) -> Path:
        return self._base


def test_every_example_is_in_exactly_one_batch() -> None:
    batches = omc_support.omc_batches(example_models())
    assert [m for batch in batches for m in batch] == example_models()
    assert len(batches) > 2 and all(0 < len(b) <= omc_support.OMC_BATCH for b in batches)


def test_a_worker_exports_the_batches_nobody_started_then_waits_for_the_others(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    exported: list[list[str]] = []

    def stand_in(directory: Path, omc: Path, models: list[str] | None = None) -> omc_support.OmcFmus:
        exported.append(list(models))
        return omc_support.OmcFmus(directory, 1.0)

    monkeypatch.setattr(omc_support, "build_omc_fmus", stand_in)
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    batches = omc_support.omc_batches(example_models())
    # Another worker is exporting batch 1: it holds that batch's lock.
    other = open(tmp_path / "omc_fmus.1.lock", "a")
    fcntl.flock(other, fcntl.LOCK_EX)
    result: list[omc_support.OmcFmus] = []
    worker = threading.Thread(target=lambda: result.append(
        omc_support.shared_omc_fmus(_Factory(tmp_path / "popen-gw0"), Path("omc"))))
    worker.start()
    deadline = time.monotonic() + 30
    while len(exported) < len(batches) - 1 and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.2)
    assert exported == [b for i, b in enumerate(batches) if i != 1]  # all but the other worker's batch
    assert worker.is_alive() and not result  # and now it waits for that batch
    (tmp_path / "omc_fmus.1.seconds").write_text("2.5")
    other.close()
    worker.join(30)
    assert not worker.is_alive()
    assert len(exported) == len(batches) - 1  # batch 1 was not exported twice
    assert result[0].directory == tmp_path / "omc_fmus" and result[0].seconds == len(batches) - 1 + 2.5


def test_a_batch_whose_worker_failed_is_exported_by_the_next(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    exported: list[list[str]] = []
    monkeypatch.setattr(omc_support, "build_omc_fmus",
                        lambda directory, omc, models=None: exported.append(models) or omc_support.OmcFmus(directory, 1.0))
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw1")
    batches = omc_support.omc_batches(example_models())
    for i in range(len(batches)):
        if i != 2:
            (tmp_path / f"omc_fmus.{i}.seconds").write_text("1.0")
    # Batch 2's worker failed: its lock is free and it left no record of being done.
    fmus = omc_support.shared_omc_fmus(_Factory(tmp_path / "popen-gw1"), Path("omc"))
    assert exported == [batches[2]] and fmus.seconds == len(batches)


def test_a_value_the_workers_share_is_computed_once_and_loaded_by_the_others(tmp_path: Path,
                                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[Path] = []

    def compute(work: Path) -> dict[str, tuple[int, ...]]:
        calls.append(work)
        return {"KaplanHydro.Components.Dam": (1, 2, 3)}

    for worker in ("gw0", "gw1"):
        monkeypatch.setenv("PYTEST_XDIST_WORKER", worker)
        value = omc_support.shared_once(_Factory(tmp_path / f"popen-{worker}"), "views", compute)
        assert value == {"KaplanHydro.Components.Dam": (1, 2, 3)}
    assert calls == [tmp_path / "views"]
    assert not list(tmp_path.glob("*.partial"))

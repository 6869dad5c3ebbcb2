"""The measuring parts of benchmark --section scale (kaplantools/scale_benchmark.py)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

from kaplantools.scale_benchmark import growth_slopes, model_source, timed_process, timed_process_cpu


def test_slopes_of_costs_proportional_to_powers_of_n() -> None:
    # build time ~ N (slope 1), memory ~ N^2 (slope 2): d log(c) / d log(N) of exact power laws.
    rows = [{"n": n, "build_s": 0.5 * n, "build_peak_bytes": 3.0 * n * n} for n in (20, 80, 160, 640)]
    slopes = growth_slopes(rows)
    assert (slopes["from_n"], slopes["to_n"]) == (80, 640)
    assert slopes["build_s"] == pytest.approx(1.0, abs=1e-12)
    assert slopes["build_peak_bytes"] == pytest.approx(2.0, abs=1e-12)
    assert growth_slopes(rows[:1]) == {}


def test_the_model_extends_the_example_with_n_cells() -> None:
    text = model_source(320)
    assert "model WaterHammer320" in text and "penstock(N=320)" in text and "StopTime=10" in text
    with pytest.raises(ValueError, match="at least 1"):
        model_source(0)


def test_peak_memory_of_a_process_is_measured(tmp_path: Path) -> None:
    # A process that touches 300 MB has a peak resident set of at least that much.
    seconds, peak, status, _ = timed_process(
        [sys.executable, "-c", "b = bytearray(300_000_000); b[::4096] = b'x' * len(b[::4096])"], tmp_path, 60)
    assert status == 0 and seconds > 0
    assert peak >= 300e6


def test_cpu_time_of_a_process_and_its_children_is_measured(tmp_path: Path) -> None:
    # A child that spins for 0.3 s of its own CPU time (process_time, not wall time) inside a grandchild.
    spin = "import time\nt = time.process_time()\nwhile time.process_time() - t < 0.3: pass"
    code = f"import subprocess, sys; subprocess.run([sys.executable, '-c', {spin!r}], check=True)"
    seconds, _, status, _, cpu = timed_process_cpu([sys.executable, "-c", code], tmp_path, 60)
    assert status == 0
    assert 0.3 <= cpu <= seconds + 1.0


def test_the_plot_is_written_with_the_slopes(tmp_path: Path) -> None:
    from kaplantools.scale_benchmark import plot_scale

    rows = [{"n": n, "build_s": 0.5 * n, "build_cpu_s": 0.4 * n, "build_peak_bytes": 3e6 * n} for n in (80, 160, 320)]
    out = plot_scale({"rows": rows, "slopes": growth_slopes(rows)}, tmp_path / "figs" / "scale.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["scale.png"]  # no partial file left behind

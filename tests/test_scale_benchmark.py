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


def test_results_of_one_run_per_n_merge_into_one_sweep(tmp_path: Path) -> None:
    # Three runs (N = 80 and 160, then 320, then 640 and a rerun of 160): the rows by N, the later 160 kept, and the
    # slopes of the merged rows those of exact power laws (build ~ N, memory ~ N^0.5) from 80 to 640.
    import importlib.util
    import json

    from kaplantools.paths import REPO_ROOT
    from kaplantools.scale_benchmark import merge_scale_results

    spec = importlib.util.spec_from_file_location("scale_plot_script", REPO_ROOT / "scripts" / "scale_plot.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    main = script.main

    def row(n: int, factor: float = 1.0) -> dict:
        return {"n": n, "states": 2 * n + 2, "build_s": 0.5 * n * factor, "build_peak_bytes": 1e6 * n ** 0.5}

    settings = {"stop_time": 10.0, "interval": 0.01, "tolerance": 1e-6}
    runs = [{**settings, "rows": [row(80), row(160, 9.0)]}, {**settings, "rows": [row(320)]},
            {**settings, "rows": [row(640), row(160)]}]
    merged = merge_scale_results(runs)
    assert [r["n"] for r in merged["rows"]] == [80, 160, 320, 640]
    assert merged["rows"][1]["build_s"] == 80.0
    assert merged["slopes"]["build_s"] == pytest.approx(1.0, abs=1e-12)
    assert merged["slopes"]["build_peak_bytes"] == pytest.approx(0.5, abs=1e-12)
    with pytest.raises(ValueError, match="different settings"):
        merge_scale_results([runs[0], {**runs[1], "tolerance": 1e-8}])
    files = []
    for k, run in enumerate(runs):
        files.append(tmp_path / f"run{k}.json")
        files[-1].write_text(json.dumps({"scale": run}))
    assert main([*map(str, files), "--out", str(tmp_path / "scale.png"), "--json", str(tmp_path / "scale.json")]) == 0
    assert (tmp_path / "scale.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((tmp_path / "scale.json").read_text())["rows"] == merged["rows"]

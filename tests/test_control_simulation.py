"""kaplantools.control.simulation: variant wrappers, FMU cache and error reporting (FMU and native back ends)."""
from __future__ import annotations

import pytest

from kaplantools.control.simulation import Backend, ControlSimulationError, simulate, variant_fmu, variant_source

DAM = "KaplanHydro.Examples.DamLevelControl"


def test_variant_source_is_an_extends_with_modifiers() -> None:
    assert variant_source(DAM, {"pi": "antiWindup=KaplanHydro.Types.AntiWindup.None"}) == (
        "model Variant\n"
        "  extends KaplanHydro.Examples.DamLevelControl(pi(antiWindup=KaplanHydro.Types.AntiWindup.None));\n"
        "end Variant;\n"
    )
    assert variant_source(DAM, {}).splitlines()[1] == "  extends KaplanHydro.Examples.DamLevelControl;"


def test_fmu_cache_reuses_a_build_and_separates_variants(tmp_path) -> None:
    none = {"pi": "antiWindup=KaplanHydro.Types.AntiWindup.None"}
    first = variant_fmu(DAM, none, fmu_dir=tmp_path)
    mtime = first.stat().st_mtime_ns
    assert variant_fmu(DAM, none, fmu_dir=tmp_path) == first
    assert first.stat().st_mtime_ns == mtime
    other = variant_fmu(DAM, {"pi": "antiWindup=KaplanHydro.Types.AntiWindup.BackCalculation"}, fmu_dir=tmp_path)
    assert other != first
    assert sorted(p.name for p in tmp_path.glob("*.fmu")) == sorted([first.name, other.name])


@pytest.mark.parametrize("backend", list(Backend), ids=lambda b: b.value)
def test_model_assert_is_reported_with_the_variant(backend: Backend) -> None:
    """Dam.mo asserts h > 0; a start below zero must surface as ControlSimulationError naming the model."""
    with pytest.raises(ControlSimulationError, match="DamLevelControl") as info:
        simulate(DAM, 1000.0, 100.0, params={"h_start": -1.0}, outputs=["dam.level"], backend=backend)
    assert "run dry" in str(info.value)


@pytest.mark.parametrize("stop, interval, outputs", [(0.0, 1.0, ["dam.level"]), (10.0, 0.0, ["dam.level"]),
                                                     (10.0, 1.0, [])])
def test_bad_run_arguments_raise(stop: float, interval: float, outputs: list[str]) -> None:
    with pytest.raises(ValueError):
        simulate(DAM, stop, interval, outputs=outputs)


def test_unknown_output_is_a_key_error() -> None:
    with pytest.raises(KeyError, match="no_such"):
        simulate(DAM, 100.0, 10.0, outputs=["no_such.variable"], backend=Backend.NATIVE)

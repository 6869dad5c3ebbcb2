"""Governor tuning (Kundur section 9.2) and the linearised HYGOV loop of kaplantools.governor.

Expected values: Kundur's formulas computed by hand, the droop closed form derived in
kaplantools.governor.linear (dw = -dP/(At/R + D)), and an independent numpy evaluation of the
loop's product of factors; the island example is run on its FMU when the library has it.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import control
import numpy as np
import pytest

from kaplantools.governor.design import F_RATED, PlantData, design_governor, settling_time, tuning_table_markdown
from kaplantools.governor.island import (IslandModelMissing, IslandResult, governor_start_values, has_example,
                                         simulate_island, tunable_simulator, tunable_source)
from kaplantools.governor.linear import (LoopParameters, load_disturbance, load_step_response, open_loop,
                                         steady_speed_deviation)
from kaplantools.governor.tuning import TuningRuleError, temporary_droop_settings
from kaplantools.turbine.reference import reference_unit

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "design_governor.py"


def test_kundur_rule_for_tw_2_h_5() -> None:
    # Hand computation of Kundur's formulas: Rt = [2.3 - 0.15]*2/10 = 0.43, Tr = [5.0 - 0.5]*2 = 9.0 s.
    s = temporary_droop_settings(2.0, 5.0)
    assert s.Tm == 10.0
    assert s.Rt == pytest.approx(0.43, rel=1e-12)
    assert s.Tr == pytest.approx(9.0, rel=1e-12)
    # HYGOV names and the PI equivalent of (1 + Tr s)/(r Tr s): Kp = 1/0.43, Ki = 1/(0.43*9).
    assert s.r == s.Rt
    assert s.Kp == pytest.approx(1 / 0.43, rel=1e-12)
    assert s.Ki == pytest.approx(1 / 3.87, rel=1e-12)


def test_pi_equivalent_equals_the_transient_droop_compensator() -> None:
    # (1 + Tr s)/(r Tr s) and Kp + Ki/s are the same transfer function (coefficient comparison).
    s = temporary_droop_settings(2.0, 5.0)
    lag = control.tf([s.Tr, 1.0], [s.Rt * s.Tr, 0.0])
    pi = control.tf([s.Kp, s.Ki], [1.0, 0.0])
    w = np.logspace(-3, 2, 50)
    assert np.allclose(lag(1j * w), pi(1j * w), rtol=1e-12)


def test_hygov_governor_is_kundurs_temporary_droop_governor() -> None:
    # Kundur 9.2, pilot valve neglected: gate/speed error = (1 + Tr s)/(R + (R + Rt) Tr s); HYGOV without
    # its filter (Tf = 0) is the compensator with R around it, which must give the same transfer.
    from kaplantools.governor.linear import governor

    p = LoopParameters(H=5.0, Tw=2.0, r=0.43, Tr=9.0, R=0.04, Tf=0.0)
    w = np.logspace(-4, 2, 40)
    kundur = (1 + 9.0j * w) / (0.04 + (0.04 + 0.43) * 9.0j * w)
    assert np.allclose(governor(p)(1j * w), kundur, rtol=1e-10)


@pytest.mark.parametrize("Tw, H, setting", [(12.0, 5.0, "reset time Tr"), (11.0, 5.0, "reset time Tr"),
                                             (17.0, 3.0, "temporary droop Rt")])
def test_long_water_columns_are_refused(Tw: float, H: float, setting: str) -> None:
    # Tr = [5.0 - (Tw - 1)*0.5]*Tw <= 0 from Tw = 11 s on; Rt <= 0 from Tw = 1 + 2.3/0.15 = 16.33 s on.
    with pytest.raises(TuningRuleError, match=setting) as info:
        temporary_droop_settings(Tw, H)
    assert f"Tw = {Tw:g} s" in str(info.value) and f"H = {H:g} s" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_just_below_the_limit_is_accepted() -> None:
    # At Tw = 10.9 s the Tr bracket is 5.0 - 4.95 = 0.05 > 0: Tr = 0.545 s, still a setting.
    assert temporary_droop_settings(10.9, 5.0).Tr == pytest.approx(0.05 * 10.9)


@pytest.mark.parametrize("Tw, H, what", [(0.0, 5.0, "Tw must be positive"), (-1.0, 5.0, "Tw must be positive"),
                                         (2.0, 0.0, "H must be positive"), (2.0, -3.0, "H must be positive")])
def test_non_positive_starting_times_are_refused(Tw: float, H: float, what: str) -> None:
    with pytest.raises(TuningRuleError, match=what) as info:
        temporary_droop_settings(Tw, H)
    assert f"Tw = {Tw:g} s, H = {H:g} s" in str(info.value)


@pytest.mark.parametrize("Tw, H", [(2.0, 5.0), (round(reference_unit().Tw, 3), reference_unit().H_inertia)])
def test_designed_loop_has_a_positive_phase_margin(Tw: float, H: float) -> None:
    # The rule's purpose (Kundur 9.2): a stable isolated unit. Stability of the closed loop is checked
    # independently of the margin computation by its poles.
    design = design_governor(Tw, H)
    m = design.margins
    assert 0.0 < m.phase_margin_deg < 90.0
    assert m.gain_margin > 1.0 and m.crossover_rad_per_s > 0.0
    assert np.all(np.real(control.poles(load_disturbance(design.loop))) < 0.0)
    row = tuning_table_markdown([design])
    assert f"{m.phase_margin_deg:.4g}" in row and f"{design.settings.Rt:.4g}" in row


def test_reference_unit_defaults_are_those_of_the_library_record() -> None:
    # KaplanHydro/Data/ReferenceKaplanUnit.mo states Tw = 1.498 s and H_inertia = 3 s.
    text = (Path(__file__).resolve().parent.parent / "KaplanHydro" / "Data" / "ReferenceKaplanUnit.mo").read_text()
    assert "Tw = 1.498 " in text and "H_inertia = 3 " in text
    assert round(reference_unit().Tw, 3) == 1.498 and reference_unit().H_inertia == 3.0


@pytest.mark.parametrize("plant", [PlantData(), PlantData(R=0.04, D=1.5, At=1.2, q0=0.9, qNL=0.08),
                                   PlantData(R=0.03, D=0.0, At=1.1, Tg=0.2),
                                   PlantData(R=0.04, D=1.0, Tf=0.0, Tg=0.3, droop_on_gate=True)])
def test_closed_loop_steady_deviation_is_the_droop_closed_form(plant: PlantData) -> None:
    # dw(inf) = -dP/(At/R + D) (DC gains: governor 1/R, turbine At, rotor 1/D) against python-control's
    # DC gain and the simulated step's end value.
    design = design_governor(2.0, 5.0, PlantData(**{**plant.__dict__, "stop_time": 400.0}))
    expected = -plant.dP / (plant.At / plant.R + plant.D)
    assert design.steady_dw == pytest.approx(expected, rel=1e-12)
    assert float(np.real(control.dcgain(load_disturbance(design.loop)))) * plant.dP == pytest.approx(expected, rel=1e-9)
    assert design.step.dw[-1] == pytest.approx(expected, rel=1e-4)


def test_isochronous_governor_returns_to_zero() -> None:
    # R = 0: the compensator's integrator is not closed by a droop, so the speed error goes to zero.
    s = temporary_droop_settings(2.0, 5.0)
    p = LoopParameters(H=5.0, Tw=2.0, r=s.Rt, Tr=s.Tr, R=0.0)
    assert steady_speed_deviation(p, 0.1) == 0.0
    assert load_step_response(p, 0.1, 600.0).dw[-1] == pytest.approx(0.0, abs=1e-6)


def test_open_loop_phase_equals_an_independent_product_of_factors() -> None:
    # Independent numpy evaluation at s = i*w of
    #   governor F C/(1 + R F C), F = 1/(1 + Tf s), C = (1 + Tr s)/(r Tr s); servo 1/(1 + Tg s);
    #   turbine At (1 - (q0 - qNL) Tw s)/(1 + q0 Tw s/2); rotor 1/(2 H s + D).
    p = LoopParameters(H=5.0, Tw=2.0, r=0.43, Tr=9.0, R=0.05, Tg=0.5, Tf=0.05, At=1.1, q0=0.8, qNL=0.1, D=1.0)
    for w in (0.05, 0.3, 2.0):
        s = 1j * w
        F, C = 1 / (1 + p.Tf * s), (1 + p.Tr * s) / (p.r * p.Tr * s)
        L = (F * C / (1 + p.R * F * C)) / (1 + p.Tg * s) * p.At * (1 - (p.q0 - p.qNL) * p.Tw * s) \
            / (1 + p.q0 * p.Tw * s / 2) / (2 * p.H * s + p.D)
        value = complex(open_loop(p)(s))
        assert np.angle(value) == pytest.approx(np.angle(L), abs=1e-9)
        assert abs(value) == pytest.approx(abs(L), rel=1e-9)


def test_open_loop_with_the_droop_on_the_gate_position_equals_its_product_of_factors() -> None:
    # DroopPIDGovernor structure: gate = F C S/(1 + R F C S) per -dw, S = 1/(1 + Tg s), evaluated in numpy.
    p = LoopParameters(H=3.0, Tw=1.5, r=0.56, Tr=7.1, R=0.04, Tg=0.3, Tf=0.0, D=0.5, droop_on_gate=True)
    for w in (0.02, 0.4, 3.0):
        s = 1j * w
        FCS = (1 + p.Tr * s) / (p.r * p.Tr * s) / (1 + p.Tg * s)
        L = FCS / (1 + p.R * FCS) * (1 - p.Tw * s) / (1 + p.Tw * s / 2) / (2 * p.H * s + p.D)
        assert complex(open_loop(p)(s)) == pytest.approx(L, rel=1e-9)


def test_kundur_classical_turbine_is_the_ieee_form_at_rated_flow() -> None:
    # At = 1, q0 = 1, qNL = 0 reduce At(1 - (q0 - qNL)Tw s)/(1 + q0 Tw s/2) to (1 - Tw s)/(1 + Tw s/2) (Kundur 9.1).
    from kaplantools.governor.linear import turbine

    G = turbine(LoopParameters(H=3.0, Tw=1.5, r=0.5, Tr=7.0))
    w = np.array([0.1, 1.0, 10.0])
    assert np.allclose(G(1j * w), (1 - 1.5j * w) / (1 + 0.75j * w), rtol=1e-12)


def test_settling_time_of_a_known_exponential() -> None:
    # 1 - exp(-t/tau) stays within 2 % of its final value after t = tau*ln(50).
    t = np.linspace(0.0, 20.0, 200001)
    assert settling_time(t, 1 - np.exp(-t / 2.0), 1.0) == pytest.approx(2.0 * math.log(50.0), abs=1e-3)


@pytest.mark.parametrize("bad, message", [({"R": -0.01}, "R = -0.01 must not be negative"),
                                          ({"Tg": -1.0}, "Tg = -1.0 must not be negative"),
                                          ({"q0": 0.05, "qNL": 0.08}, "q0 = 0.05 pu must exceed qNL")])
def test_bad_loop_data_are_refused(bad: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        design_governor(2.0, 5.0, PlantData(**bad))


def test_governor_start_values_are_the_hygov_equivalent_pi() -> None:
    s = temporary_droop_settings(2.0, 5.0)
    assert governor_start_values(s, R=0.04) == {"Kp_design": 1 / 0.43, "Ki_design": 1 / (0.43 * 9.0),
                                                "governor.Kd": 0.0, "governor.Rp": 0.04}


def test_island_run_refuses_a_model_the_library_does_not_have() -> None:
    def never(*_: object) -> None:
        raise AssertionError("must not simulate")

    with pytest.raises(IslandModelMissing, match="KaplanHydro.Examples.NoSuchIsland"):
        simulate_island(temporary_droop_settings(2.0, 5.0), never, model="KaplanHydro.Examples.NoSuchIsland")


def _script(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=300)


def test_cli_writes_table_figures_and_summary(tmp_path: Path) -> None:
    out = tmp_path / "governor"
    proc = _script("--Tw", "2", "--H", "5", "--no-fmu", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    header, row = proc.stdout.splitlines()[:2]
    assert "phase margin" in header and "gain margin" in header and "crossover" in header
    assert row.split()[:5] == ["2", "5", "10", "0.43", "9"]  # Tw, H, Tm, Rt, Tr by hand (see above)
    assert sorted(p.name for p in out.iterdir()) == ["governor.json", "governor.md", "governor_bode.png",
                                                     "governor_load_step.png"]
    assert all((out / n).stat().st_size > 10_000 for n in ("governor_bode.png", "governor_load_step.png"))
    data = json.loads((out / "governor.json").read_text())
    assert data["settings"]["Rt"] == pytest.approx(0.43) and data["margins"]["phase_margin_deg"] > 0
    assert "| 2 | 5 | 10 | 0.43 | 9 |" in (out / "governor.md").read_text()


@pytest.mark.parametrize("args, message", [(["--Tw", "12", "--H", "5"], "reset time Tr"),
                                           (["--Tw", "0"], "Tw must be positive"),
                                           (["--H", "-1"], "H must be positive")])
def test_cli_refuses_bad_settings_without_writing(tmp_path: Path, args: list[str], message: str) -> None:
    out = tmp_path / "governor"
    proc = _script(*args, "--no-fmu", "--out", str(out))
    assert proc.returncode == 1
    assert message in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_tunable_model_extends_the_example_with_free_gains() -> None:
    s = temporary_droop_settings(2.0, 5.0)
    text = tunable_source("KaplanHydro.Examples.IslandLoadStep", s)
    assert "extends KaplanHydro.Examples.IslandLoadStep(governor(Kp=Kp_design, Ki=Ki_design));" in text
    assert f"Kp_design = {1 / 0.43!r}" in text and text.rstrip().endswith("end IslandLoadStepTunable;")


@pytest.fixture(scope="module")
def island_fmu_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("island_fmu")


@pytest.fixture(scope="module")
def island(island_fmu_dir: Path) -> IslandResult:
    # The library's example (it must exist: a missing example fails here, it is not skipped).
    assert has_example(), "the library has no KaplanHydro.Examples.IslandLoadStep"
    s = temporary_droop_settings(round(reference_unit().Tw, 3), reference_unit().H_inertia)
    return simulate_island(s, tunable_simulator(island_fmu_dir), R=0.04, stop_time=200.0, interval=0.1)


def test_island_fmu_runs_with_the_designed_gains(island: IslandResult) -> None:
    traj = island.trajectories
    s = temporary_droop_settings(round(reference_unit().Tw, 3), reference_unit().H_inertia)
    assert traj["governor.Kp"][0] == pytest.approx(s.Kp, rel=1e-12)
    assert traj["governor.Ki"][0] == pytest.approx(s.Ki, rel=1e-12)
    assert traj["governor.Rp"][0] == pytest.approx(0.04, rel=1e-12)
    # At rest before the step at the generator's rated 50 Hz (the example starts in steady state).
    assert np.max(np.abs(island.frequency[~island.after] - 50.0)) < 1e-6
    assert island.t_step == 10.0


def test_island_fmu_settles_at_the_pid_governors_droop(island: IslandResult) -> None:
    # DroopPIDGovernor: the integrator drives e = -dw - Rp*(g - g_start) to zero, so in steady state
    # dw = -Rp*(g_end - g_start) exactly (g_start = 0.6, the example's start gate); 1 % after 190 s.
    traj = island.trajectories
    dw_end = float(traj["generator.dw"][-1])
    expected = -0.04 * (float(traj["governor.gate"][-1]) - 0.6)
    assert dw_end < 0.0
    assert dw_end == pytest.approx(expected, rel=0.01)
    assert island.final_Hz == pytest.approx(50.0 * (1 + dw_end), rel=1e-9)  # f = p*w/(2 pi) = 50*(1 + dw)
    assert math.isfinite(island.settling_time_s) and island.settling_time_s > 0


def test_island_fmu_dip_is_near_the_linear_loops(island: IslandResult) -> None:
    # The linear HYGOV-type loop (droop on the gate as in DroopPIDGovernor, Tg = Ta = 0.2 s, no filter,
    # classical turbine with unit gain, no load damping, dP = 0.1 pu) is an independent model of the
    # same unit; the Kaplan runner's gain differs from 1 (see PartialGovernedKaplanUnit), so the two
    # nadirs agree only roughly: within 10 % (measured: linear 3.36 Hz, FMU 3.64 Hz, 8 %).
    design = design_governor(round(reference_unit().Tw, 3), reference_unit().H_inertia,
                             PlantData(R=0.04, Tg=0.2, Tf=0.0, droop_on_gate=True, dP=0.1))
    linear_dip = -F_RATED * design.nadir_dw
    assert island.f_rated - island.nadir_Hz == pytest.approx(linear_dip, rel=0.10)


def test_cli_runs_the_island_on_the_fmu(island: IslandResult, island_fmu_dir: Path, tmp_path: Path) -> None:
    # Same FMU as the fixture (built there); the default run (reference unit, 100 s) with the example's 4 % droop.
    out = tmp_path / "governor"
    proc = _script("--R", "0.04", "--fmu-dir", str(island_fmu_dir), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "FMU KaplanHydro.Examples.IslandLoadStep: nadir" in proc.stdout
    data = json.loads((out / "governor.json").read_text())
    # Up to the nadir the 100 s run is the 200 s run of the fixture, within the solver tolerance (CVode,
    # rtol 1e-6: measured 6.5e-6 Hz apart).
    assert data["island"]["nadir_Hz"] == pytest.approx(island.nadir_Hz, abs=1e-4)
    assert "Island load step on the FMU" in (out / "governor.md").read_text()

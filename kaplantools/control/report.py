"""The dam-level controller design study of thesis section 4.2.3, end to end.

identify (GateStepResponse) -> design (loop shaping) -> analyse (margins, S, T)
-> closed-loop runs (DamLevelControl), with the thesis's numbers alongside.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import control

from kaplantools.control.design import (
    LoopAnalysis,
    PIDesign,
    PIParameters,
    analyse_loop,
    design_pi_loop_shaping,
    plot_loop_bode,
    plot_sensitivities,
    save_figure,
)
from kaplantools.control.simulation import CONTROL_FMU_DIR, Backend
from kaplantools.control.experiments import (
    AntiWindup,
    ClosedLoopRun,
    StepIdentification,
    identify_gate_step,
    run_dam_level_control,
)
from kaplantools.control.plots import plot_closed_loop, plot_step_identification

#: Thesis section 4.2.3: identified model, PI from loop shaping, hand-tuned PI.
THESIS_NUMBERS: dict[str, float] = {
    "k": 1.5,
    "tau": 13400.0,
    "K": 7.4,
    "Ti": 1467.7,
    "K_tuned": 0.00003,
    "Ti_tuned": 2.0,
}
SETPOINT = 6.0
LIMITS = (0.43, 1.4)


@dataclass(frozen=True)
class DesignStudy:
    step: StepIdentification
    design: PIDesign
    analysis: LoopAnalysis
    thesis_design: PIDesign
    """The loop-shaping design applied to the thesis's own identified model."""
    runs: tuple[ClosedLoopRun, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain numbers for JSON (inf becomes None)."""
        step = self.step
        return _finite({
            "backend": step.backend.value,
            "identification": {
                "model": "KaplanHydro.Examples.GateStepResponse",
                "delta_step_rad": step.delta_step,
                "operating_point": {"h_m": step.analytic.point.h, "delta_rad": step.analytic.point.delta,
                                    "Q_m3_per_s": step.analytic.point.Q},
                "identified": {"k_m_per_rad": step.identified.k, "tau_s": step.identified.tau},
                "analytic": {"k_m_per_rad": step.analytic.model.k, "tau_s": step.analytic.model.tau,
                             "penstock_time_constant_s": step.analytic.penstock_time_constant},
                "relative_difference": {"k": step.gain_error, "tau": step.tau_error},
                "thesis": {"k_m_per_rad": THESIS_NUMBERS["k"], "tau_s": THESIS_NUMBERS["tau"]},
            },
            "design": {
                "omega_c_rad_per_s": self.design.omega_c,
                "phase_margin_spec_deg": self.design.phase_margin_deg,
                "K": self.design.pi.K,
                "Ti_s": self.design.pi.Ti,
                "achieved_crossover_rad_per_s": self.analysis.crossover,
                "achieved_phase_margin_deg": self.analysis.phase_margin_deg,
                "gain_margin": self.analysis.gain_margin,
                "max_sensitivity": 1.0 / self.analysis.stability_margin,
                "thesis_model_design": {"K": self.thesis_design.pi.K, "Ti_s": self.thesis_design.pi.Ti},
                "thesis": {"K": THESIS_NUMBERS["K"], "Ti_s": THESIS_NUMBERS["Ti"]},
            },
            "closed_loop_setup": {"setpoint_m": SETPOINT, "limits_rad": list(LIMITS),
                                  "h_start_m": float(self.runs[0].level[0]) if self.runs else None},
            "closed_loop": [
                {
                    "label": run.label,
                    "K": run.K,
                    "Ti_s": run.Ti,
                    "anti_windup": run.anti_windup.value,
                    "settling_time_1cm_s": run.metrics.settling_time,
                    "overshoot_m": run.metrics.overshoot,
                    "final_error_m": run.metrics.final_error,
                    "delta_min_rad": run.metrics.delta_min,
                    "delta_max_rad": run.metrics.delta_max,
                    "saturated_time_s": run.metrics.saturated_time,
                }
                for run in self.runs
            ],
        })


def _finite(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def run_design_study(
    omega_c: float = 0.001,
    phase_margin_deg: float = 60.0,
    delta_step: float = 0.1,
    stop_time: float = 400000.0,
    backend: Backend = Backend.FMU,
    fmu_dir: Path = CONTROL_FMU_DIR,
) -> DesignStudy:
    """Identify, design and run the closed loop with the designed and the thesis's tunings.

    With the FMU back end the test-bench FMUs are built into (and reused from) ``fmu_dir``.
    """
    step = identify_gate_step(delta_step=delta_step, backend=backend, fmu_dir=fmu_dir)
    design = design_pi_loop_shaping(step.identified.transfer_function(), omega_c, phase_margin_deg)
    analysis = analyse_loop(step.identified.transfer_function(), design.pi)
    thesis_G = control.tf([THESIS_NUMBERS["k"]], [THESIS_NUMBERS["tau"], 1.0])
    thesis_design = design_pi_loop_shaping(thesis_G, omega_c, phase_margin_deg)
    pi = design.pi
    tuned = PIParameters(K=THESIS_NUMBERS["K_tuned"], Ti=THESIS_NUMBERS["Ti_tuned"])
    cases = (
        (pi, AntiWindup.BACK_CALCULATION, f"designed K={pi.K:.1f}, Ti={pi.Ti:.0f} s, back-calculation"),
        (pi, AntiWindup.CONDITIONAL_INTEGRATION, f"designed K={pi.K:.1f}, Ti={pi.Ti:.0f} s, conditional integration"),
        (pi, AntiWindup.NONE, f"designed K={pi.K:.1f}, Ti={pi.Ti:.0f} s, no anti-windup"),
        (PIParameters(K=THESIS_NUMBERS["K"], Ti=THESIS_NUMBERS["Ti"]), AntiWindup.NONE,
         "thesis K=7.4, Ti=1467.7 s, no anti-windup"),
        (tuned, AntiWindup.BACK_CALCULATION, "thesis tuned K=0.00003, Ti=2 s, back-calculation"),
        (tuned, AntiWindup.NONE, "thesis tuned K=0.00003, Ti=2 s, no anti-windup"),
    )
    runs = tuple(
        run_dam_level_control(p.K, p.Ti, scheme, label=label, stop_time=stop_time, h_set=SETPOINT, limits=LIMITS,
                              backend=backend, fmu_dir=fmu_dir)
        for p, scheme, label in cases
    )
    return DesignStudy(step=step, design=design, analysis=analysis, thesis_design=thesis_design, runs=runs)


def write_figures(study: DesignStudy, out_dir: Path) -> list[Path]:
    """Figures of the study as PNG files in ``out_dir``."""
    designed = [r for r in study.runs if r.label.startswith("designed")]
    thesis = [r for r in study.runs if r.label.startswith("thesis")]
    figures = {
        "step_identification.png": plot_step_identification(study.step),
        "loop_bode.png": plot_loop_bode(study.analysis),
        "sensitivities.png": plot_sensitivities(study.analysis),
        "closed_loop_designed.png": plot_closed_loop(
            designed, SETPOINT, LIMITS, "Designed PI, with and without anti-windup (cf. thesis Figs 4.6-4.7)"),
        "closed_loop_thesis_tunings.png": plot_closed_loop(
            thesis, SETPOINT, LIMITS, "Thesis tunings on this plant (cf. thesis Figs 4.6-4.9)"),
    }
    return [save_figure(fig, out_dir / name) for name, fig in figures.items()]


def control_markdown(numbers: dict[str, Any], figures: list[Path]) -> str:
    """The control chapter of the main report: identification, design and closed loop next to the thesis."""
    ident, design, setup = numbers["identification"], numbers["design"], numbers["closed_loop_setup"]
    lines = [
        "# Dam-level PI control (thesis chapter 4)",
        "",
        f"Simulated with the {numbers['backend']} back end. The level loop is identified from "
        f"`KaplanHydro.Examples.GateStepResponse` (a {ident['delta_step_rad']:g} rad gate step at "
        f"h = {ident['operating_point']['h_m']:g} m, delta = {ident['operating_point']['delta_rad']:.3f} rad, "
        f"Q_in = {ident['operating_point']['Q_m3_per_s']:.2f} m3/s), the PI is designed by loop shaping "
        "(eqs 4.3-4.6) and `KaplanHydro.Examples.DamLevelControl` closes the loop with the gate limits "
        f"[{setup['limits_rad'][0]:g}, {setup['limits_rad'][1]:g}] rad.",
        "",
        "| quantity | model | thesis |",
        "|---|---|---|",
        f"| identified gain k [m/rad] | {ident['identified']['k_m_per_rad']:.4f} "
        f"(analytic linearisation {ident['analytic']['k_m_per_rad']:.4f}) | {ident['thesis']['k_m_per_rad']} |",
        f"| identified time constant tau [s] | {ident['identified']['tau_s']:.0f} "
        f"(analytic {ident['analytic']['tau_s']:.0f}) | {ident['thesis']['tau_s']:.0f} |",
        f"| K, Ti from the loop shaping of the thesis's G = 1.5/(1 + 13400 s) | "
        f"{design['thesis_model_design']['K']:.3f}, {design['thesis_model_design']['Ti_s']:.1f} s | "
        f"{design['thesis']['K']}, {design['thesis']['Ti_s']} s |",
        f"| K, Ti from the loop shaping of the identified model | {design['K']:.2f}, {design['Ti_s']:.1f} s | – |",
        f"| achieved crossover [rad/s], phase margin [deg] | {design['achieved_crossover_rad_per_s']:.4g}, "
        f"{design['achieved_phase_margin_deg']:.2f} | spec {design['omega_c_rad_per_s']:g}, "
        f"{design['phase_margin_spec_deg']:g} |",
        f"| max abs(S) | {design['max_sensitivity']:.3f} | – |",
        "",
        "The model's level is less sensitive to the gate than the thesis's: its loss law "
        "Cf(2 - cos(delta - delta0))Q|Q| (eq 3.13) with the section 3.2.3 parameters gives the gain above; "
        "the thesis's Dymola model is not fully specified, so its k = 1.5 cannot be reproduced from its equations.",
        "",
        f"| closed loop (start at {setup['h_start_m']:g} m, setpoint {setup['setpoint_m']:g} m) "
        "| settles within 1 cm after | overshoot [cm] | gate command range [rad] |",
        "|---|---|---|---|",
    ]
    for run in numbers["closed_loop"]:
        settle = run["settling_time_1cm_s"]
        lines.append(f"| {run['label']} | {'never' if settle is None else f'{settle:.0f} s'} | "
                     f"{100 * run['overshoot_m']:.2f} | {run['delta_min_rad']:.3f} – {run['delta_max_rad']:.3f} |")
    lines.append("")
    lines += [f"![{path.stem}]({path.name})\n" for path in figures]
    return "\n".join(lines)

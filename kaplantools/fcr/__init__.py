"""Prequalification studies of a unit for the Nordic frequency containment reserves FCR-N and FCR-D.

Pipeline: :mod:`.sine` (gain and phase of the power response to a sine test, least squares over whole
periods after the transient) → :mod:`.normalise` (the unit's normalised response F(jw)) → :mod:`.grid`
(the requirement document's grid model G(s) and disturbance profile D(s)) → :mod:`.criteria`
(stability, FCR-N performance, step-response steady state) and :mod:`.activation` (FCR-D activation
power and energy, deactivation, the FCR-D capacity a ramp qualifies for) → :mod:`.capacity` (the
capacity reduction factor K_red and the headroom check) and :mod:`.limits` (linearity, per-entity
limits); :mod:`.tuning` searches FCR-N and FCR-D settings. The requirement texts, section numbers and choices are in docs/fcr.md.

The names below are imported from their modules on first use (:mod:`kaplantools.lazy`)."""
from __future__ import annotations

from kaplantools.lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "FcrInputError": ".errors",
    "SineFit": ".sine",
    "fit_sine_response": ".sine",
    "normalised_response": ".normalise",
    "GridModel": ".grid",
    "grid_model": ".grid",
    "disturbance_profile": ".grid",
    "StabilityResult": ".criteria",
    "PerformanceResult": ".criteria",
    "SteadyStateResult": ".criteria",
    "stability_margin": ".criteria",
    "fcrn_performance": ".criteria",
    "step_steady_state": ".criteria",
    "interpolate_response": ".criteria",
    "ActivationResult": ".activation",
    "DeactivationResult": ".activation",
    "fcrd_activation": ".activation",
    "fcrd_deactivation": ".activation",
    "crossing_time": ".activation",
    "fcrd_capacity": ".activation",
    "CapacityResult": ".capacity",
    "HeadroomResult": ".capacity",
    "capacity_reduction": ".capacity",
    "headroom_check": ".capacity",
    "LinearityResult": ".limits",
    "EntityLimitResult": ".limits",
    "linearity_check": ".limits",
    "entity_limits": ".limits",
    "linearise_bench": ".linear",
    "frequency_ratio": ".linear",
}

__all__, __getattr__ = lazy_exports(__name__, _EXPORTS)

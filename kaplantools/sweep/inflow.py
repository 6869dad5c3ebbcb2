"""Inflow scenarios of a sweep: an inflow time series per case, fed to an FMU input, and yearly indicators.

A case's inflow is either a series read from a CSV file (columns ``time`` [s] and ``Q_in``
[m3/s]) or a generated seasonal hydrograph (:func:`seasonal_hydrograph`). Between its
points the series is interpolated linearly, inside every right-hand-side evaluation of the
solver (:mod:`kaplantools.sweep.fmu_driver`), so the plant sees the series itself.

Case keys ``inflow.<name>`` are not model variables: they set the generator's arguments per
case (``inflow.seed``, ``inflow.mean``, ...) or, for a CSV series, ``inflow.scale`` multiplies
it. They appear in the CSV like every other case value, so each row says which scenario ran.

Indicators added to each row (:class:`Indicators`):

- ``energy_MWh``: the energy delivered to the shaft, the integral of ``turbine.P_shaft`` over
  the run by Simpson's rule on the output grid, in MWh (1 MWh = 3.6e9 J);
- ``hours_below_<h>m``: the time during which the level is below h, with the level taken as
  linear between output points, in hours;
- ``spilled_m3``: the integral of a spill flow, for a model that has a spillway (the library's
  plants have none, so the column is absent unless a spill variable is named).
"""
from __future__ import annotations

import argparse
import csv
import math
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from ctypes import c_double, c_uint
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from kaplantools.simulation.trajectories import Trajectories
from kaplantools.sweep.runners import CaseFailure, FmuRunner, _failure_message, simpson

INFLOW_PREFIX = "inflow."
SECONDS_PER_DAY = 86400.0
SECONDS_PER_YEAR = 365.0 * SECONDS_PER_DAY
JOULES_PER_MWH = 3.6e9


@dataclass(frozen=True, eq=False)
class InflowSeries:
    """Inflow Q [m3/s] at the times ``time`` [s], linear in between."""

    time: np.ndarray
    Q: np.ndarray

    def __post_init__(self) -> None:
        t, q = np.asarray(self.time, dtype=float), np.asarray(self.Q, dtype=float)
        if t.ndim != 1 or t.shape != q.shape or t.size < 2:
            raise ValueError(f"inflow series: needs at least 2 points of time and Q_in of equal length, got "
                             f"{t.shape} and {q.shape}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise ValueError("inflow series: time and Q_in must be finite")
        if np.any(np.diff(t) <= 0):
            k = int(np.argmax(np.diff(t) <= 0)) + 1
            raise ValueError(f"inflow series: time must increase strictly, but point {k} has t = {t[k]:g} s "
                             f"after {t[k - 1]:g} s")
        if np.any(q < 0):
            k = int(np.argmax(q < 0))
            raise ValueError(f"inflow series: Q_in = {q[k]:g} m3/s at t = {t[k]:g} s must not be negative")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "Q", q)

    def covering(self, stop_time: float) -> "InflowSeries":
        """Itself, or ValueError when it does not cover [0, stop_time]."""
        if self.time[0] > 0.0 or self.time[-1] < stop_time:
            raise ValueError(f"inflow series: covers [{self.time[0]:g}, {self.time[-1]:g}] s, "
                             f"the run needs [0, {stop_time:g}] s")
        return self

    def at(self, t: float | np.ndarray) -> np.ndarray:
        return np.interp(t, self.time, self.Q)


def read_inflow_csv(path: Path) -> InflowSeries:
    """The series of a CSV file with a header line naming the columns ``time`` and ``Q_in``."""
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            reader = csv.DictReader(handle)
            if reader.fieldnames is None or not {"time", "Q_in"} <= set(reader.fieldnames):
                raise ValueError(f"{path}: needs the columns 'time' and 'Q_in', has {reader.fieldnames}")
            t, q = [], []
            for line_no, line in enumerate(reader, start=2):
                try:
                    t.append(float(line["time"]))
                    q.append(float(line["Q_in"]))
                except (TypeError, ValueError):
                    raise ValueError(f"{path}, line {line_no}: not a number: {line}") from None
        return InflowSeries(np.array(t), np.array(q))
    except ValueError as error:
        text = str(error)
        raise ValueError(text if text.startswith(str(path)) else f"{path}: {text}") from None


def write_inflow_csv(series: InflowSeries, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(["time", "Q_in"])
        writer.writerows((repr(float(t)), repr(float(q))) for t, q in zip(series.time, series.Q))
    return path


@dataclass(frozen=True)
class Hydrograph:
    """Arguments of :func:`seasonal_hydrograph`; a case's ``inflow.<field>`` values replace them."""

    mean: float = 110.665683
    """Mean of the seasonal curve [m3/s] (default: Q_op of DamLevelControl)."""
    amplitude: float = 0.3
    """Relative seasonal swing: the curve runs between mean (1 - amplitude) and mean (1 + amplitude)."""
    peak_day: float = 120.0
    """Day of the year of the seasonal maximum (spring flood)."""
    sigma: float = 0.2
    """Standard deviation of the logarithm of the random factor."""
    correlation_days: float = 10.0
    """Correlation time of the random factor [days]."""
    floor: float = 0.1
    """Smallest inflow, as a fraction of ``mean`` (keeps the reservoir from running dry)."""
    step: float = SECONDS_PER_DAY
    """Spacing of the series' points [s]."""
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("mean", "sigma", "correlation_days", "step"):
            value = getattr(self, name)
            if not (math.isfinite(value) and (value > 0 or (name == "sigma" and value == 0))):
                raise ValueError(f"inflow hydrograph: {name} = {value} must be positive")
        if not 0 <= self.amplitude < 1:
            raise ValueError(f"inflow hydrograph: amplitude = {self.amplitude} must lie in [0, 1)")
        if not 0 <= self.floor <= 1:
            raise ValueError(f"inflow hydrograph: floor = {self.floor} must lie in [0, 1]")

    def with_case(self, values: Mapping[str, float]) -> "Hydrograph":
        known = {f.name for f in fields(self)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise CaseFailure(f"unknown inflow key(s) {[INFLOW_PREFIX + k for k in unknown]}; "
                              f"known are {[INFLOW_PREFIX + k for k in sorted(known)]}")
        changes = {k: (int(v) if k == "seed" else float(v)) for k, v in values.items()}
        try:
            return Hydrograph(**{**{f.name: getattr(self, f.name) for f in fields(self)}, **changes})
        except ValueError as error:
            raise CaseFailure(str(error)) from error


def add_scenario_options(parser: argparse.ArgumentParser, hydrograph: Hydrograph, workers: int) -> None:
    """The options of a study of seeded hydrograph scenarios: their number and length, the hydrograph's
    mean, swing and spread (defaults from ``hydrograph``) and the local worker processes (default ``workers``).

    :func:`hydrograph_from_options` makes the scenarios' hydrograph of the parsed options.
    """
    parser.add_argument("--scenarios", type=int, default=1000, help="number of scenarios (seeds 0..N-1)")
    parser.add_argument("--days", type=float, default=365.0, help="length of each scenario [days]")
    parser.add_argument("--mean", type=float, default=hydrograph.mean, help="mean inflow [m3/s]")
    parser.add_argument("--amplitude", type=float, default=hydrograph.amplitude, help="relative seasonal swing")
    parser.add_argument("--sigma", type=float, default=hydrograph.sigma,
                        help="std of the log of the random factor")
    parser.add_argument("--workers", type=_worker_count, default=workers, help="local worker processes")


def _worker_count(text: str) -> int:
    count = int(text)
    if count < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {count}")
    return count


_worker_count.__name__ = "worker count"


def hydrograph_from_options(args: argparse.Namespace, hydrograph: Hydrograph) -> Hydrograph:
    """``hydrograph`` with the mean, swing and spread of the options; ValueError naming a bad one."""
    return replace(hydrograph, mean=args.mean, amplitude=args.amplitude, sigma=args.sigma)


def seasonal_hydrograph(stop_time: float, h: Hydrograph = Hydrograph()) -> InflowSeries:
    """A seasonal inflow with random variation, reproducible from ``h.seed``.

    At the points t_k = k·step (k = 0 .. ceil(stop_time/step)):

    - seasonal curve s(t) = mean·(1 + amplitude·cos(2π (t − t_peak)/year)), year = 365 days;
    - random factor exp(σ z_k − σ²/2), z an AR(1) process with unit variance,
      z_0 ~ N(0, 1), z_k = φ z_{k−1} + √(1 − φ²) ε_k, φ = exp(−step/τ), τ = correlation time;
      the factor is log-normal with mean 1, so the series keeps the seasonal mean on average;
    - Q_k = max(floor·mean, s(t_k)·factor_k).

    The normal draws come from numpy's PCG64 generator seeded with ``seed``.
    """
    n = int(math.ceil(stop_time / h.step - 1e-9)) + 1
    t = np.arange(n, dtype=float) * h.step
    season = h.mean * (1.0 + h.amplitude * np.cos(2.0 * math.pi * (t - h.peak_day * SECONDS_PER_DAY)
                                                  / SECONDS_PER_YEAR))
    eps = np.random.default_rng(h.seed).standard_normal(n)
    phi = math.exp(-h.step / (h.correlation_days * SECONDS_PER_DAY))
    z = np.empty(n)
    z[0] = eps[0]
    scale = math.sqrt(1.0 - phi * phi)
    for k in range(1, n):
        z[k] = phi * z[k - 1] + scale * eps[k]
    q = np.maximum(h.floor * h.mean, season * np.exp(h.sigma * z - 0.5 * h.sigma**2))
    return InflowSeries(t, q)


@dataclass(frozen=True, eq=False)
class InflowSpec:
    """The inflow of a sweep's cases: into the FMU input ``input``, from ``series`` or ``hydrograph``."""

    input: str = "Q_in"
    series: InflowSeries | None = None
    hydrograph: Hydrograph | None = None

    def __post_init__(self) -> None:
        if (self.series is None) == (self.hydrograph is None):
            raise ValueError("inflow: give exactly one of 'csv' (a series) and 'seasonal' (a hydrograph)")

    def for_case(self, values: Mapping[str, float], stop_time: float) -> InflowSeries:
        """The series of one case from its ``inflow.*`` values (prefix removed)."""
        if self.series is not None:
            unknown = sorted(set(values) - {"scale"})
            if unknown:
                raise CaseFailure(f"a CSV inflow takes only inflow.scale, got {[INFLOW_PREFIX + k for k in unknown]}")
            scale = float(values.get("scale", 1.0))
            if not (math.isfinite(scale) and scale >= 0):
                raise CaseFailure(f"inflow.scale = {scale} must be finite and not negative")
            return InflowSeries(self.series.time, scale * self.series.Q).covering(stop_time)
        assert self.hydrograph is not None
        return seasonal_hydrograph(stop_time, self.hydrograph.with_case(values))


def inflow_from_dict(data: Mapping[str, object], base: Path | None = None) -> InflowSpec:
    """``{"input": "Q_in", "csv": "inflow.csv"}`` or ``{"input": "Q_in", "seasonal": {"mean": 110, ...}}``."""
    known = {"input", "csv", "seasonal"}
    unknown = set(data) - known
    if unknown:
        raise ValueError(f"inflow: unknown key(s) {sorted(unknown)}; known are {sorted(known)}")
    name = str(data.get("input", "Q_in"))
    if "csv" in data and "seasonal" in data:
        raise ValueError("inflow: give exactly one of 'csv' and 'seasonal'")
    if "csv" in data:
        path = Path(str(data["csv"]))
        if base is not None and not path.is_absolute():
            path = base / path
        return InflowSpec(name, series=read_inflow_csv(path))
    seasonal = data.get("seasonal", {})
    if not isinstance(seasonal, Mapping):
        raise ValueError("inflow: 'seasonal' must be an object of hydrograph arguments")
    known_args = {f.name for f in fields(Hydrograph)}
    bad = sorted(set(seasonal) - known_args)
    if bad:
        raise ValueError(f"inflow: unknown hydrograph argument(s) {bad}; known are {sorted(known_args)}")
    return InflowSpec(name, hydrograph=Hydrograph(**{k: (int(v) if k == "seed" else float(v))
                                                     for k, v in seasonal.items()}))


# --- indicators -------------------------------------------------------------------------


def time_below(y: np.ndarray, t: np.ndarray, level: float) -> float:
    """Time [s] during which y < level, y linear between samples (a crossing splits its interval)."""
    y0, y1, dt = y[:-1] - level, y[1:] - level, np.diff(t)
    both = (y0 < 0) & (y1 < 0)
    total = float(np.sum(dt[both]))
    cross = (y0 < 0) != (y1 < 0)
    if np.any(cross):
        a, b, h = y0[cross], y1[cross], dt[cross]
        frac = a / (a - b)  # where the line through the two samples reaches the level
        total += float(np.sum(np.where(a < 0, frac * h, (1.0 - frac) * h)))
    return total


def _level_column(level: float) -> str:
    return f"hours_below_{level:g}m"


@dataclass(frozen=True)
class Indicators:
    """Per-run indicators of a plant study, added to each row after the output statistics."""

    power: str | None = "turbine.P_shaft"
    level: str = "dam.h"
    below: tuple[float, ...] = ()
    spill: str | None = None

    @property
    def columns(self) -> list[str]:
        cols = ["energy_MWh"] if self.power else []
        cols += [_level_column(h) for h in self.below]
        if self.spill:
            cols.append("spilled_m3")
        return cols

    @property
    def variables(self) -> list[str]:
        names = [self.power] if self.power else []
        if self.below:
            names.append(self.level)
        if self.spill:
            names.append(self.spill)
        return names

    def compute(self, traj: Trajectories) -> dict[str, float]:
        time = np.asarray(traj.time, dtype=float)
        row: dict[str, float] = {}
        if self.power:
            row["energy_MWh"] = simpson(np.asarray(traj.values[self.power], dtype=float), time) / JOULES_PER_MWH
        for h in self.below:
            row[_level_column(h)] = time_below(np.asarray(traj.values[self.level], dtype=float), time, h) / 3600.0
        if self.spill:
            row["spilled_m3"] = simpson(np.asarray(traj.values[self.spill], dtype=float), time)
        return row


def indicators_from_dict(data: Mapping[str, object]) -> Indicators:
    known = {"power", "level", "below", "spill"}
    unknown = set(data) - known
    if unknown:
        raise ValueError(f"indicators: unknown key(s) {sorted(unknown)}; known are {sorted(known)}")
    below = data.get("below", ())
    return Indicators(power=data.get("power", "turbine.P_shaft"), level=str(data.get("level", "dam.h")),  # type: ignore[arg-type]
                      below=tuple(float(v) for v in below), spill=data.get("spill"))  # type: ignore[union-attr,arg-type]


# --- runner -----------------------------------------------------------------------------


def split_case(case: Mapping[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """(model values, inflow values with the prefix removed)."""
    model = {k: v for k, v in case.items() if not k.startswith(INFLOW_PREFIX)}
    inflow = {k[len(INFLOW_PREFIX):]: v for k, v in case.items() if k.startswith(INFLOW_PREFIX)}
    return model, inflow


class InflowFmuRunner(FmuRunner):
    """The lean FMU loop with an inflow series on an input and the indicators of each run."""

    def __init__(self, fmu_path: Path, workdir: Path, stop_time: float, output_interval: float,
                 outputs: Sequence[str], relative_tolerance: float | None, inflow: InflowSpec | None,
                 indicators: Indicators | None) -> None:
        self._inflow = inflow
        self._indicators = indicators
        extra = indicators.variables if indicators else []
        self._summarised = list(outputs)
        recorded = list(dict.fromkeys([*outputs, *extra]))
        super().__init__(fmu_path, workdir, stop_time, output_interval, recorded, relative_tolerance, "lean")
        if inflow is not None:
            if inflow.input not in self._refs:
                raise KeyError(f"{fmu_path.name}: no input {inflow.input!r} for the inflow")
            causality = {v.name: v.causality for v in self._model_description.modelVariables}[inflow.input]
            if causality != "input":
                raise KeyError(f"{fmu_path.name}: {inflow.input!r} is a {causality}, not an input")

    def _input_setter(self, series: InflowSeries):
        fmu = self._instance
        set_real = fmu._functions["fmi2SetReal"]
        component = fmu.component
        ref = (c_uint * 1)(self._refs[self._inflow.input])  # type: ignore[union-attr]
        value = (c_double * 1)()
        # Plain lists and a remembered interval: the solver asks for nearby times in turn, and
        # np.interp's array set-up would cost more than the model's right-hand side.
        times, flows = series.time.tolist(), series.Q.tolist()
        slopes = (np.diff(series.Q) / np.diff(series.time)).tolist()
        last = len(times) - 2
        cursor = [0]
        # The time of the value the input holds: CVODE evaluates its root functions at the time of the
        # right-hand side just before, and the loop sets the inputs again at each accepted time, so about half
        # of the calls repeat the time before (measured: 75160 of 138771 in a year of ThreePlantCascadeYear).
        # The value for a time is always the same, so a repeated call need not reach the FMU.
        held = [math.nan]

        def set_inputs(t: float) -> int:
            if t == held[0]:
                return 0  # fmi2OK
            held[0] = t
            i = cursor[0]
            if not times[i] <= t < times[i + 1]:
                i = min(max(bisect_right(times, t) - 1, 0), last)
                cursor[0] = i
            # Beyond the ends (the solver may look a little past stop_time) the end values hold.
            if t <= times[0]:
                value[0] = flows[0]
            elif t >= times[-1]:
                value[0] = flows[-1]
            else:
                value[0] = flows[i] + slopes[i] * (t - times[i])
            return set_real(component, ref, 1, value)

        return set_inputs

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        from kaplantools.sweep.fmu_driver import simulate_me

        model_values, inflow_values = split_case(parameters)
        if inflow_values and self._inflow is None:
            raise CaseFailure(f"inflow values {sorted(inflow_values)} given, but the sweep has no inflow")
        unknown = [n for n in model_values if n not in self._known]
        if unknown:
            raise CaseFailure(f"no variable(s) {unknown} in the FMU")
        series = None
        if self._inflow is not None:
            try:
                series = self._inflow.for_case(inflow_values, self._stop_time)
            except ValueError as error:
                raise CaseFailure(str(error)) from error
        self._messages.clear()
        try:
            instance = self._ready_instance()
            setter = self._input_setter(series) if series is not None else None
            time, values = simulate_me(instance, self._model_description, model_values, self._stop_time,
                                       self._output_interval, self._rtol, [self._refs[n] for n in self._outputs],
                                       set_inputs=setter)
        except Exception as error:
            self._discard_instance()
            raise CaseFailure(_failure_message(self._messages, error)) from error
        return Trajectories(time, {n: values[:, i] for i, n in enumerate(self._outputs)})

    def indicators(self, traj: Trajectories) -> dict[str, float]:
        return self._indicators.compute(traj) if self._indicators else {}


@dataclass(frozen=True, eq=False)
class InflowRunnerFactory:
    fmu_path: Path
    stop_time: float
    output_interval: float
    outputs: tuple[str, ...]
    relative_tolerance: float | None = None
    inflow: InflowSpec | None = None
    indicators: Indicators | None = field(default=None)

    def create(self, workdir: Path) -> InflowFmuRunner:
        return InflowFmuRunner(self.fmu_path, workdir, self.stop_time, self.output_interval, self.outputs,
                               self.relative_tolerance, self.inflow, self.indicators)

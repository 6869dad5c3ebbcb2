"""Per-case simulation back ends of a sweep and the reduction of a run to one CSV row.

A sweep ships a small picklable *factory* to each worker process; the worker
calls ``factory.create(workdir)`` once and then ``runner.run(case)`` per case.
Expensive set-up (unzipping an FMU, reading its model description) therefore
happens once per worker, not once per case. Any failure of a case is raised as
:class:`CaseFailure` with a message that names the reason.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from kaplantools.simulation.trajectories import Trajectories

#: FMU simulation loops: this package's lean Python loop (see .fmu_driver), fmpy.simulate_fmu, or the
#: compiled loop (see .compiled), which runs a whole chunk of cases in C; "auto" (the default) is the
#: compiled loop where it can run and the lean loop where it cannot (:func:`resolve_driver`).
DRIVERS: tuple[str, ...] = ("auto", "lean", "fmpy", "compiled")

#: Statistics kept per output, in CSV column order.
STATISTICS: tuple[str, ...] = ("initial", "final", "min", "max", "integral")

# fmi2Status values of logged messages that explain a failure.
_FMI2_WARNING = 1
_FMI2_ERROR = 3


def compiled_loop_unavailable(fmu_path: Path) -> str | None:
    """Why the compiled loop cannot run ``fmu_path`` (no C compiler, no SUNDIALS libraries, no Model
    Exchange or no binary for this platform), or None where it can."""
    from fmpy import platform, read_model_description

    from kaplantools.sweep.compiled import CompiledLoopError, build_library

    try:
        build_library()
    except (CompiledLoopError, OSError) as error:
        return str(error).splitlines()[0]
    try:
        md = read_model_description(str(fmu_path))
    except Exception as error:  # noqa: BLE001 - fmpy raises plain Exception for a damaged FMU
        return f"cannot read the model description of {fmu_path.name}: {error}"
    if md.modelExchange is None:
        return f"{fmu_path.name} is not a Model Exchange FMU"
    import zipfile

    binary = f"binaries/{platform}/{md.modelExchange.modelIdentifier}.so"
    try:
        with zipfile.ZipFile(fmu_path) as archive:
            if binary not in archive.namelist():
                return f"{fmu_path.name} has no binary for {platform} ({binary})"
    except (OSError, zipfile.BadZipFile) as error:
        return f"cannot open {fmu_path.name}: {error}"
    return None


def resolve_driver(requested: str, fmu_path: Path) -> tuple[str, str]:
    """(driver, why): ``requested`` itself, or for "auto" the compiled loop where it can run and else the lean loop."""
    if requested not in DRIVERS:
        raise ValueError(f"unknown driver {requested!r}; use one of {DRIVERS}")
    if requested != "auto":
        return requested, "as requested"
    reason = compiled_loop_unavailable(fmu_path)
    if reason is None:
        return "compiled", "the default"
    return "lean", f"the compiled loop cannot run: {reason}"


class CaseFailure(Exception):
    """A case did not produce a usable result; the message is the reason shown in the CSV."""


class CaseRunner(Protocol):
    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        """Simulate one case; raise :class:`CaseFailure` with the reason when it fails."""
        ...


class RunnerFactory(Protocol):
    """Picklable description of a runner; ``create`` builds it inside the worker process."""

    def create(self, workdir: Path) -> CaseRunner:
        ...


def simpson(y: np.ndarray, t: np.ndarray) -> float:
    """Composite Simpson integral of samples ``y(t)`` on a (not necessarily uniform) grid.

    Pairs of intervals are integrated by the parabola through their three points; an odd
    interval left at the end by the parabola through the last three points. Exact for
    quadratics, and for cubics on pairs. Written here rather than taken from scipy, whose
    import would add half a second to the start of every sweep worker.
    """
    y = np.asarray(y, dtype=float)
    t = np.asarray(t, dtype=float)
    n = len(t) - 1  # intervals
    if n < 1:
        return 0.0
    if n == 1:
        return float(0.5 * (t[1] - t[0]) * (y[0] + y[1]))
    h = np.diff(t)
    m = n - n % 2  # intervals covered by pairs
    h0, h1 = h[0:m:2], h[1:m:2]
    y0, y1, y2 = y[0:m:2], y[1:m + 1:2], y[2:m + 1:2]
    total = float(np.sum((h0 + h1) / 6.0 * ((2.0 - h1 / h0) * y0 + (h0 + h1) ** 2 / (h0 * h1) * y1
                                             + (2.0 - h0 / h1) * y2)))
    if n % 2:
        a, b = h[-2], h[-1]  # the last interval b after its neighbour a
        total += float(y[-1] * (2 * b * b + 3 * a * b) / (6 * (a + b)) + y[-2] * (b * b + 3 * a * b) / (6 * a)
                       - y[-3] * b ** 3 / (6 * a * (a + b)))
    return total


def summarise(traj: Trajectories, outputs: Sequence[str], stop_time: float) -> dict[str, float]:
    """``{"<output>:<statistic>": value}`` for every output, or :class:`CaseFailure`.

    A result that stops short of ``stop_time`` or holds NaN/inf is a failure,
    never a row of numbers: a NaN in a results table is silently averaged away.
    """
    time = np.asarray(traj.time, dtype=float)
    if time.size < 2:
        raise CaseFailure(f"result has {time.size} output point(s), at least 2 are needed")
    # Relative slack for the rounding of the last grid point; fmpy's timeout truncates silently.
    if not np.all(np.isfinite(time)) or time[-1] < stop_time - 1e-9 * max(1.0, abs(stop_time)):
        raise CaseFailure(f"simulation stopped early at t = {time[-1]:.6g} s (stop time {stop_time:.6g} s)")
    row: dict[str, float] = {}
    for name in outputs:
        if name not in traj.values:
            raise CaseFailure(f"no output {name!r} in the result")
        y = np.asarray(traj.values[name], dtype=float)
        bad = ~np.isfinite(y)
        if bad.any():
            first = int(np.argmax(bad))
            raise CaseFailure(f"non-finite result ({name} = {y[first]} at t = {time[first]:.6g} s)")
        stats = {
            "initial": float(y[0]),
            "final": float(y[-1]),
            "min": float(y.min()),
            "max": float(y.max()),
            # Simpson, not trapezoids: on the uniform output grid its error falls as dt^4, which
            # closes the plant's volume balance to 1e-7 on a 10 s grid where trapezoids reach 1e-5.
            "integral": simpson(y, time),
        }
        row.update({f"{name}:{key}": stats[key] for key in STATISTICS})
    return row


# --- FMU back end ---------------------------------------------------------------------------


def _decode(text: bytes | str | None) -> str:
    if text is None:
        return ""
    return text.decode("utf-8", "replace") if isinstance(text, bytes) else str(text)


class FmuRunner:
    """Runs an FMU unzipped once into ``workdir`` with fmpy, many times.

    One FMU instance serves all runs: ``fmi2Reset`` between runs restores the
    default parameters and costs far less than loading the binary and
    instantiating anew. After a failed run the instance is freed and replaced,
    since FMI 2.0 leaves an instance that returned fmi2Error in an unusable state.
    fmpy's logger proxy holds one logger per process, so the model's messages reach
    the runner that instantiated its FMU last: use one runner per process at a time.
    """

    def __init__(self, fmu_path: Path, workdir: Path, stop_time: float, output_interval: float,
                 outputs: Sequence[str], relative_tolerance: float | None, driver: str = "lean") -> None:
        from fmpy import extract, read_model_description

        if driver not in DRIVERS:
            raise ValueError(f"unknown driver {driver!r}; use one of {DRIVERS}")
        if driver == "auto":
            driver = resolve_driver(driver, fmu_path)[0] if fmu_path.is_file() else "lean"
        self._driver = driver

        if not fmu_path.is_file():
            raise FileNotFoundError(f"no FMU at {fmu_path}")
        self._unzipdir = extract(str(fmu_path), unzipdir=str(workdir / fmu_path.stem))
        self._model_description = read_model_description(self._unzipdir)
        if self._model_description.modelExchange is None:
            raise ValueError(f"{fmu_path.name} is not a Model Exchange FMU")
        self._stop_time = stop_time
        self._output_interval = output_interval
        self._outputs = list(outputs)
        self._rtol = relative_tolerance
        self._refs = {v.name: v.valueReference for v in self._model_description.modelVariables}
        self._known = set(self._refs)
        missing = [n for n in self._outputs if n not in self._known]
        if missing:
            raise KeyError(f"{fmu_path.name}: no variable(s) {missing} in the model description")
        self._messages: list[tuple[int, str]] = []
        self._instance = None
        self._compiled = None
        self.linear_solver = None
        """The lean loop's linear solver (kaplantools.sweep.band); None: fmpy's own dense one."""
        if driver == "lean":
            from kaplantools.sweep.band import choose_linear_solver

            # Before this runner's first instance: fmpy's logger proxy follows the latest one.
            self.linear_solver = choose_linear_solver(Path(self._unzipdir), self._model_description)
        if driver == "compiled":
            from kaplantools.sweep.compiled import CompiledRunner

            self._compiled = CompiledRunner(fmu_path, workdir, stop_time, output_interval, outputs,
                                            relative_tolerance)

    def _log(self, _env: object, _instance: object, status: int, _category: object, message: object) -> None:
        # fmpy has already formatted the FMU's printf-style message.
        self._messages.append((int(status), _decode(message)))  # type: ignore[arg-type]

    def _ready_instance(self):  # -> fmpy FMU2Model
        from fmpy.simulation import instantiate_fmu

        if self._instance is None:
            self._instance = instantiate_fmu(self._unzipdir, self._model_description, "ModelExchange",
                                             logger=self._log)
            if self._rtol is not None:
                from kaplantools.fmu.simulate import pass_tolerance

                # fmpy's ME loop gives the FMU no tolerance; its block checks derive theirs from it.
                pass_tolerance(self._instance, self._rtol)
        else:
            self._instance.reset()
        return self._instance

    def _discard_instance(self) -> None:
        if self._instance is not None:
            try:
                self._instance.freeInstance()
            except Exception:  # an instance in error state may refuse; it is dropped either way
                pass
        self._instance = None

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        from fmpy import simulate_fmu

        from kaplantools.sweep.fmu_driver import simulate_me

        unknown = [n for n in parameters if n not in self._known]
        if unknown:
            raise CaseFailure(f"no variable(s) {unknown} in the FMU")
        if self._compiled is not None:
            return self._compiled.run(parameters)
        self._messages.clear()
        try:
            if self._driver == "lean":
                time, values = simulate_me(self._ready_instance(), self._model_description, parameters,
                                           self._stop_time, self._output_interval, self._rtol,
                                           [self._refs[n] for n in self._outputs],
                                           linear_solver=self.linear_solver)
                return Trajectories(time, {n: values[:, i] for i, n in enumerate(self._outputs)})
            result = simulate_fmu(
                self._unzipdir,
                model_description=self._model_description,
                # Only checks that every start value could be set; the FMU was validated when loaded.
                validate=True,
                fmi_type="ModelExchange",
                fmu_instance=self._ready_instance(),
                stop_time=self._stop_time,
                output_interval=self._output_interval,
                relative_tolerance=self._rtol,
                start_values=dict(parameters),
                output=self._outputs,
                # Grid points only, as the lean driver: an event adds no row to the result.
                record_events=False,
            )
        except Exception as error:  # fmpy raises plain Exception for a failed FMI call
            self._discard_instance()
            raise CaseFailure(_failure_message(self._messages, error)) from error
        return Trajectories(np.asarray(result["time"], dtype=float),
                            {n: np.asarray(result[n], dtype=float) for n in self._outputs})

    def close(self) -> None:
        self._discard_instance()
        if self._compiled is not None:
            self._compiled.close()


def _failure_message(messages: Sequence[tuple[int, str]], error: BaseException) -> str:
    """The model's own words when it logged any (its assert message first), else the exception's.

    Errors (fmi2Error and worse) come before warnings: a run may have logged an
    assertion warning long before the assert that stopped it.
    """
    for level in (_FMI2_ERROR, _FMI2_WARNING):
        logged = [text.strip() for status, text in messages if status >= level and text.strip()]
        if logged:
            return " | ".join(dict.fromkeys(logged))
    from kaplantools.sweep.fmu_driver import DriverFailure

    return str(error) if isinstance(error, DriverFailure) else f"{type(error).__name__}: {error}"


@dataclass(frozen=True)
class FmuRunnerFactory:
    fmu_path: Path
    stop_time: float
    output_interval: float
    outputs: tuple[str, ...]
    relative_tolerance: float | None = None
    driver: str = "lean"

    def create(self, workdir: Path) -> CaseRunner:
        driver = resolve_driver(self.driver, self.fmu_path)[0] if self.fmu_path.is_file() else self.driver
        if driver == "compiled":
            # Its own runner type: the engine hands it whole chunks (summarise_cases), not single cases.
            from kaplantools.sweep.compiled import CompiledRunner

            return CompiledRunner(self.fmu_path, workdir, self.stop_time, self.output_interval, self.outputs,
                                  self.relative_tolerance)
        return FmuRunner(self.fmu_path, workdir, self.stop_time, self.output_interval,
                         self.outputs, self.relative_tolerance, "lean" if driver == "auto" else driver)


# --- native back end -----------------------------------------------------------------------


class NativeRunner:
    """Runs a library model with rumoca's native simulator (compiled anew per case)."""

    def __init__(self, model: str, stop_time: float, output_interval: float,
                 outputs: Sequence[str], relative_tolerance: float | None) -> None:
        self._model = model
        self._stop_time = stop_time
        self._output_interval = output_interval
        self._outputs = list(outputs)
        self._rtol = relative_tolerance

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        from kaplantools.simulation.native import NativeSimulationError, simulate_native

        try:
            result = simulate_native(self._model, self._stop_time, self._output_interval,
                                     params=parameters, outputs=self._outputs, rtol=self._rtol)
        except (NativeSimulationError, KeyError, ValueError) as error:
            text = str(error.args[0]) if isinstance(error, KeyError) and error.args else str(error)
            # simulate_native prefixes the model name; the row already says which model ran.
            raise CaseFailure(text.removeprefix(f"{self._model}: ")) from error
        return result


@dataclass(frozen=True)
class NativeRunnerFactory:
    model: str
    stop_time: float
    output_interval: float
    outputs: tuple[str, ...]
    relative_tolerance: float | None = None

    def create(self, workdir: Path) -> NativeRunner:  # noqa: ARG002 - nothing to unpack
        return NativeRunner(self.model, self.stop_time, self.output_interval, self.outputs,
                            self.relative_tolerance)

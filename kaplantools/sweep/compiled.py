"""The compiled sweep loop: a chunk of cases through the FMU's C API in one ctypes call.

The lean Python loop (:mod:`.fmu_driver`) costs about 10 us of Python per output point and
per CVODE callback on top of the model itself. ``compiled_loop.c`` makes the same FMI calls
with the same CVODE set-up from C: it loads the FMU binary itself, integrates every case of a
chunk and computes the summaries (initial, final, min, max, Simpson integral) before it
returns, so Python only packs the cases and unpacks one row per case. Because it uses the
SUNDIALS libraries that fmpy ships, the trajectories equal the lean loop's to the bit, and the
summaries too (the Simpson sum is taken in numpy's pairwise order).

The C source is compiled at first use with the system C compiler into a cache folder
(``$XDG_CACHE_HOME/kaplanhydro/sweep-loop/<hash>``, else ``~/.cache/...``), keyed by the source,
the compiler and the SUNDIALS libraries, so an edit or an fmpy upgrade builds anew.
"""
from __future__ import annotations

import ctypes
import hashlib
import math
import os
import shutil
import subprocess
import tempfile
import uuid
from collections.abc import Mapping, Sequence
from ctypes import POINTER, c_char, c_char_p, c_double, c_int, c_long, c_size_t, c_ubyte, c_uint, c_void_p
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kaplantools.simulation.trajectories import Trajectories
from kaplantools.sweep.band import LinearSolver, choose_linear_solver
from kaplantools.sweep.fmu_driver import output_grid
from kaplantools.sweep.runners import STATISTICS, CaseFailure

SOURCE = Path(__file__).with_name("compiled_loop.c")

#: Counters kept per case, in the order of the C enum.
COUNTERS: tuple[str, ...] = ("steps", "rhs", "rhs_jacobian", "root_functions", "events")

_OK, _FAILED, _NONFINITE = 0, 1, 2
_TYPES = {"Real": 0, "Integer": 1, "Boolean": 2, "Enumeration": 1}
_MESSAGE_SIZE = 2048


class CompiledLoopError(RuntimeError):
    """The compiled loop could not be built or loaded; the message says why."""


# --- building the library ------------------------------------------------------------------


def _sundials_dir() -> Path:
    import fmpy.sundials.libraries as libraries  # noqa: PLC0415 - fmpy's copy of SUNDIALS 7

    return Path(libraries.library_dir)


def _soname(library: Path) -> str | None:
    """The DT_SONAME of a shared library, read with readelf if present, else from its name."""
    readelf = shutil.which("readelf")
    if readelf:
        out = subprocess.run([readelf, "-d", str(library)], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if "(SONAME)" in line and "[" in line:
                return line.split("[", 1)[1].split("]", 1)[0]
    return None


def cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME")
    return (Path(base) if base else Path.home() / ".cache") / "kaplanhydro" / "sweep-loop"


def build_library(cache: Path | None = None) -> Path:
    """The compiled loop's shared library, compiled into the cache on first use."""
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise CompiledLoopError("the compiled sweep loop needs a C compiler (cc) on PATH")
    sundials = _sundials_dir()
    libs = {name: sundials / f"sundials_{name}.so" for name in ("core", "nvecserial", "sunmatrixdense",
                                                               "sunlinsoldense", "cvode")}
    missing = [str(p) for p in libs.values() if not p.is_file()]
    if missing:
        raise CompiledLoopError(f"fmpy's SUNDIALS libraries are missing: {missing}")
    source = SOURCE.read_bytes()
    key = hashlib.sha256(source + compiler.encode() + str(sundials).encode()
                         + b"".join(str(p.stat().st_mtime_ns).encode() for p in libs.values())).hexdigest()[:16]
    folder = (cache or cache_root()) / key
    library = folder / "libkaplansweep.so"
    if library.is_file():
        return library
    folder.mkdir(parents=True, exist_ok=True)
    # fmpy's files are named sundials_*.so but know themselves (and each other) by their SONAME
    # libsundials_*.so.N: links under those names let the loader find them through the rpath.
    link_args = []
    for path in libs.values():
        soname = _soname(path) or path.name
        link = folder / soname
        if not link.exists():
            tmp_link = folder / f".{soname}.{uuid.uuid4().hex}"
            tmp_link.symlink_to(path)
            tmp_link.replace(link)
        link_args.append(f"-l:{soname}")
    # -ffp-contract=off: no fused multiply-adds, so the Simpson terms round as numpy's do.
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        out = Path(tmp) / library.name
        cmd = [compiler, "-shared", "-fPIC", "-O2", "-ffp-contract=off", "-o", str(out), str(SOURCE),
               f"-L{folder}", *link_args, f"-Wl,-rpath,{folder}", "-ldl", "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise CompiledLoopError(f"compiling {SOURCE.name} failed:\n{done.stderr}")
        out.replace(library)  # atomic: workers compiling at once each install a complete file
    return library


class _Chunk(ctypes.Structure):
    _fields_ = [
        ("n_cases", c_int), ("n_names", c_int), ("refs", POINTER(c_uint)), ("types", POINTER(c_int)),
        ("phase", POINTER(c_int)), ("values", POINTER(c_double)), ("given", POINTER(c_ubyte)),
        ("pending", POINTER(c_char_p)), ("stop_time", c_double), ("rtol", c_double), ("n_grid", c_int),
        ("grid", POINTER(c_double)), ("n_out", c_int), ("out_refs", POINTER(c_uint)), ("time_limit", c_double),
        ("status", POINTER(c_int)), ("summaries", POINTER(c_double)), ("samples", POINTER(c_double)),
        ("messages", POINTER(c_char)), ("message_size", c_int), ("bad_point", POINTER(c_int)),
        ("bad_value", POINTER(c_double)), ("stats", POINTER(c_long)),
        ("band_lower", c_int), ("band_upper", c_int), ("order", POINTER(c_int)),
    ]


def _load(library: Path) -> ctypes.CDLL:
    lib = ctypes.CDLL(str(library))
    lib.ks_open.argtypes = [c_char_p, c_char_p, c_char_p, c_char_p, c_char_p, c_size_t]
    lib.ks_open.restype = c_void_p
    lib.ks_close.argtypes = [c_void_p]
    lib.ks_close.restype = None
    lib.ks_run_chunk.argtypes = [c_void_p, c_int, c_int, POINTER(_Chunk)]
    lib.ks_run_chunk.restype = c_int
    lib.ks_time_calls.argtypes = [c_void_p, c_int, c_int, c_long, c_double, POINTER(c_uint), c_int,
                                  POINTER(c_double), POINTER(c_double), POINTER(c_double)]
    lib.ks_time_calls.restype = c_int
    return lib


def _ptr(array: np.ndarray, ctype):  # noqa: ANN001, ANN202
    return array.ctypes.data_as(POINTER(ctype))


# --- the runner --------------------------------------------------------------------------------


def resource_location(unzipdir: Path) -> str:
    """fmuResourceLocation of fmi2Instantiate: the URI of the unzipped FMU's ``resources`` folder (FMI 2.0),
    as fmpy passes it; FMUs exported by OpenModelica read their files from there."""
    return (Path(unzipdir).resolve() / "resources").as_uri()


@dataclass(frozen=True)
class ChunkResult:
    """Per case: the summary row or the failure reason, and the solver's counters."""

    outcomes: list[dict[str, float] | str]
    counts: np.ndarray  # [case, counter] in COUNTERS order


class CompiledRunner:
    """Runs an FMU unzipped once into ``workdir`` with the compiled loop, a chunk per call.

    The same settings and failures as :class:`~kaplantools.sweep.runners.FmuRunner` with the
    lean loop: one instance reset between runs and replaced after a failed one, the model's
    logged errors as the reason, a non-finite sample as a failure.
    """

    def __init__(self, fmu_path: Path, workdir: Path, stop_time: float, output_interval: float,
                 outputs: Sequence[str], relative_tolerance: float | None, time_limit: float | None = None,
                 linear_solver: LinearSolver | None = None) -> None:
        from fmpy import extract, read_model_description, platform

        if not fmu_path.is_file():
            raise FileNotFoundError(f"no FMU at {fmu_path}")
        # A folder of its own: extracting over a binary that another runner has loaded would
        # rewrite the mapped library under it.
        workdir.mkdir(parents=True, exist_ok=True)
        unzipdir = Path(extract(str(fmu_path), unzipdir=tempfile.mkdtemp(prefix=f"{fmu_path.stem}-", dir=workdir)))
        md = read_model_description(str(unzipdir))
        if md.modelExchange is None:
            raise ValueError(f"{fmu_path.name} is not a Model Exchange FMU")
        identifier = md.modelExchange.modelIdentifier
        binary = unzipdir / "binaries" / platform / f"{identifier}.so"
        if not binary.is_file():
            raise FileNotFoundError(f"{fmu_path.name} has no binary for {platform} ({binary.name})")
        self._variables = {v.name: v for v in md.modelVariables}
        missing = [n for n in outputs if n not in self._variables]
        if missing:
            raise KeyError(f"{fmu_path.name}: no variable(s) {missing} in the model description")
        self._outputs = list(outputs)
        self._out_refs = np.array([self._variables[n].valueReference for n in outputs], dtype=np.uintc)
        self._stop_time = float(stop_time)
        # fmpy's default when neither the caller nor the FMU's default experiment gives one.
        rtol = relative_tolerance
        if rtol is None:
            experiment = md.defaultExperiment
            rtol = float(experiment.tolerance) if experiment is not None and experiment.tolerance else 1e-5
        self._rtol = float(rtol)
        self._grid = output_grid(stop_time, output_interval)
        self._nx = md.numberOfContinuousStates
        self._nz = md.numberOfEventIndicators
        self._time_limit = float(time_limit or 0.0)
        self.linear_solver = linear_solver or choose_linear_solver(unzipdir, md)
        """CVODE's linear solver (dense, or band in a bandwidth-reducing order of the states)."""
        self._order = np.array(self.linear_solver.order or [0], dtype=np.intc)
        self._lib = _load(build_library())
        error = ctypes.create_string_buffer(1024)
        self._driver = self._lib.ks_open(str(binary).encode(), identifier.encode(), md.guid.encode(),
                                         resource_location(unzipdir).encode(), error, len(error))
        if not self._driver:
            raise CompiledLoopError(f"{fmu_path.name}: {error.value.decode(errors='replace')}")
        self.counts = np.zeros(len(COUNTERS), dtype=np.int64)
        """Solver counters summed over every case this runner ran."""

    def _phase(self, name: str) -> int:
        from fmpy.simulation import settable_in_initialization_mode, settable_in_instantiated

        variable = self._variables[name]
        if settable_in_instantiated(variable):
            return 1
        return 2 if settable_in_initialization_mode(variable) else 0

    def run_chunk(self, cases: Sequence[Mapping[str, float]], keep_samples: bool = False
                  ) -> tuple[ChunkResult, np.ndarray | None]:
        """Every case of ``cases`` in one call; the samples [case, point, output] when asked for."""
        n = len(cases)
        names = list(dict.fromkeys(name for case in cases for name in case))
        unknown = {name for name in names if name not in self._variables}
        known = [name for name in names if name not in unknown]
        phases = {name: self._phase(name) for name in known}
        settable = [name for name in known if phases[name]]
        values = np.zeros((n, max(1, len(settable))), dtype=float)
        given = np.zeros((n, max(1, len(settable))), dtype=np.ubyte)
        pending: list[bytes | None] = [None] * n
        rejected: dict[int, str] = {}
        for i, case in enumerate(cases):
            bad = [name for name in case if name in unknown]
            if bad:
                rejected[i] = f"no variable(s) {bad} in the FMU"
                continue
            for j, name in enumerate(settable):
                if name in case:
                    values[i, j] = float(case[name])
                    given[i, j] = 1
            stuck = [name for name in case if not phases[name]]
            if stuck:
                pending[i] = f"the start values of {', '.join(stuck)} could not be set".encode()
        refs = np.array([self._variables[m].valueReference for m in settable] or [0], dtype=np.uintc)
        types = np.array([_TYPES.get(self._variables[m].type, 0) for m in settable] or [0], dtype=np.intc)
        phase = np.array([phases[m] for m in settable] or [0], dtype=np.intc)
        n_out, n_grid = len(self._outputs), len(self._grid)
        status = np.zeros(n, dtype=np.intc)
        summaries = np.zeros((n, n_out, len(STATISTICS)), dtype=float)
        samples = np.zeros((n, n_grid, n_out), dtype=float) if keep_samples else None
        messages = ctypes.create_string_buffer(n * _MESSAGE_SIZE)
        bad_point = np.zeros((n, 2), dtype=np.intc)
        bad_value = np.zeros(n, dtype=float)
        stats = np.zeros((n, len(COUNTERS)), dtype=np.int_)
        pending_array = (c_char_p * n)(*pending)
        chunk = _Chunk(
            n_cases=n, n_names=len(settable), refs=_ptr(refs, c_uint), types=_ptr(types, c_int),
            phase=_ptr(phase, c_int), values=_ptr(values, c_double), given=_ptr(given, c_ubyte),
            pending=ctypes.cast(pending_array, POINTER(c_char_p)), stop_time=self._stop_time, rtol=self._rtol,
            n_grid=n_grid, grid=_ptr(self._grid, c_double), n_out=n_out, out_refs=_ptr(self._out_refs, c_uint),
            time_limit=self._time_limit, status=_ptr(status, c_int), summaries=_ptr(summaries, c_double),
            samples=_ptr(samples, c_double) if samples is not None else None,
            messages=ctypes.cast(messages, POINTER(c_char)), message_size=_MESSAGE_SIZE,
            bad_point=_ptr(bad_point, c_int), bad_value=_ptr(bad_value, c_double), stats=_ptr(stats, c_long),
            band_lower=self.linear_solver.lower if self.linear_solver.kind == "band" else -1,
            band_upper=self.linear_solver.upper,
            order=_ptr(self._order, c_int) if self.linear_solver.permuted else None,
        )
        # Rejected cases are run with nothing set and their outcome replaced: the chunk stays one call.
        if self._lib.ks_run_chunk(self._driver, self._nx, self._nz, ctypes.byref(chunk)) != 0:
            raise CompiledLoopError("the compiled loop could not start (SUNDIALS context or memory)")
        self.counts += stats.sum(axis=0)
        raw = messages.raw
        outcomes: list[dict[str, float] | str] = []
        for i in range(n):
            if i in rejected:
                outcomes.append(rejected[i])
            elif status[i] == _OK:
                outcomes.append({f"{name}:{key}": float(summaries[i, o, s])
                                 for o, name in enumerate(self._outputs) for s, key in enumerate(STATISTICS)})
            elif status[i] == _NONFINITE:
                o, k = bad_point[i]
                outcomes.append(f"non-finite result ({self._outputs[o]} = {bad_value[i]} "
                                f"at t = {self._grid[k]:.6g} s)")
            else:
                text = raw[i * _MESSAGE_SIZE:(i + 1) * _MESSAGE_SIZE].split(b"\0", 1)[0]
                outcomes.append(text.decode("utf-8", "replace") or "unknown failure")
        return ChunkResult(outcomes, stats), samples

    def summarise_cases(self, cases: Sequence[Mapping[str, float]]) -> list[dict[str, float] | str]:
        """Per case the summary row or the failure reason."""
        return self.run_chunk(cases)[0].outcomes

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        """One case's trajectories on the output grid (the CaseRunner protocol)."""
        result, samples = self.run_chunk([parameters], keep_samples=True)
        outcome = result.outcomes[0]
        if isinstance(outcome, str):
            raise CaseFailure(outcome)
        assert samples is not None
        return Trajectories(self._grid.copy(), {n: samples[0, :, i].copy() for i, n in enumerate(self._outputs)})

    def time_calls(self, calls: int = 20000, repeats: int = 5) -> dict[str, float]:
        """Cost per call measured in C at the default initial point [s], the least of ``repeats``.

        ``rhs_s``: set time, set states, get derivatives (one CVODE right-hand side);
        ``event_indicators_s``: the same with the event indicators; ``outputs_s``: the same with
        a read of this runner's outputs, which evaluates every variable.
        """
        best = {"rhs_s": math.inf, "event_indicators_s": math.inf, "outputs_s": math.inf}
        for _ in range(repeats):
            rhs, roots, outs = c_double(), c_double(), c_double()
            if self._lib.ks_time_calls(self._driver, self._nx, self._nz, calls, self._stop_time,
                                       _ptr(self._out_refs, c_uint), len(self._out_refs),
                                       ctypes.byref(rhs), ctypes.byref(roots), ctypes.byref(outs)) != 0:
                raise CompiledLoopError("timing the FMU calls failed (initialization at the defaults failed)")
            for key, value in (("rhs_s", rhs), ("event_indicators_s", roots), ("outputs_s", outs)):
                best[key] = min(best[key], value.value)
        return {**best, "calls": calls, "repeats": repeats}

    def close(self) -> None:
        if self._driver:
            self._lib.ks_close(self._driver)
            self._driver = None

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: the library may already be gone
            pass


@dataclass(frozen=True)
class CompiledRunnerFactory:
    fmu_path: Path
    stop_time: float
    output_interval: float
    outputs: tuple[str, ...]
    relative_tolerance: float | None = None
    time_limit: float | None = None

    def create(self, workdir: Path) -> CompiledRunner:
        return CompiledRunner(self.fmu_path, workdir, self.stop_time, self.output_interval, self.outputs,
                              self.relative_tolerance, self.time_limit)

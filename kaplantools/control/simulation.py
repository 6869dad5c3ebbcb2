"""Running the controller test benches, natively with rumoca or as FMUs.

The controller's anti-windup scheme is an enumeration parameter, which both
routes evaluate at compile time. A variant with other structural values is
therefore compiled from a small wrapper model,
``model Variant extends <model>(<modifiers>); end Variant;``, natively or into
its own FMU.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Mapping, Sequence
from enum import Enum
from pathlib import Path

import rumoca

from kaplantools.library import short_name
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled
from kaplantools.paths import DEFAULT_FMU_DIR, LIBRARY_DIR
from kaplantools.simulation.trajectories import Trajectories

#: Where FMUs of controller variants are cached (keyed by a digest of model, modifiers and library sources).
CONTROL_FMU_DIR: Path = DEFAULT_FMU_DIR / "control"


class Backend(Enum):
    """Simulator of :func:`simulate`."""

    NATIVE = "native"
    """rumoca 0.10.2's own simulator."""
    FMU = "fmu"
    """FMI 2.0 Model Exchange FMU from kaplantools.fmu.build, run by kaplantools.fmu.simulate (fmpy, CVode)."""


class ControlSimulationError(RuntimeError):
    """A run stopped; the message names the model variant and carries the simulator's message."""


def variant_source(model: str, modifiers: Mapping[str, str], name: str = "Variant") -> str:
    """Modelica text of a model extending ``model`` with component modifiers, e.g. ``{"pi": "antiWindup=..."}``."""
    modification = ", ".join(f"{component}({mod})" for component, mod in modifiers.items())
    extends = f"{model}({modification})" if modification else model
    return f"model {name}\n  extends {extends};\nend {name};\n"


def _compile(model: str, modifiers: Mapping[str, str], roots: Sequence[Path]) -> rumoca.Model:
    # A fresh session per compile: a session that has resolved the library refuses a second load.
    session = rumoca.Session(roots=[str(p) for p in (LIBRARY_DIR, *roots)])
    source = variant_source(model, modifiers)
    if roots:
        # rumoca 0.10.2 loads a root only for top-level names that the compiled text itself
        # mentions, not for those of the classes it extends; a model outside the library
        # therefore needs the library named here (an otherwise unused import).
        source = source.replace("\n", "\n  import KaplanHydro.Types;\n", 1)
    return session.loads(source, model="Variant")


def _digest(text: bytes, roots: Sequence[Path] = (), patterns: Sequence[str] = ("*.mo",)) -> str:
    digest = hashlib.sha256(text)
    for root in roots:
        for pattern in patterns:
            for path in sorted(Path(root).rglob(pattern)):
                digest.update(str(path.relative_to(root)).encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()[:10]


def variant_fmu(
    model: str,
    modifiers: Mapping[str, str] | None = None,
    roots: Sequence[Path] = (),
    fmu_dir: Path = CONTROL_FMU_DIR,
) -> Path:
    """FMU of ``model`` with ``modifiers``, built once per state of the Modelica sources and reused.

    The file name carries a digest of the variant and one of the Modelica sources and the
    FMU builder, so an edit of either leads to a rebuild; the superseded FMU of the same
    variant is removed then.
    """
    from kaplantools.fmu import build as fmu_build
    from kaplantools.fmu.dae import FlatDae

    mods = dict(modifiers or {})
    source = variant_source(model, mods).encode()
    variant = f"{short_name(model)}_{_digest(source)}"
    sources = _digest(source, (LIBRARY_DIR, *roots)) + _digest(b"", (Path(fmu_build.__file__).parent,), ("*.py", "*.c"))
    fmu = Path(fmu_dir) / f"{variant}_{_digest(sources.encode())}.fmu"
    if not fmu.is_file():
        dae = FlatDae.from_dict(_compile(model, mods, roots).to_dict("dae"), model)
        fmu.parent.mkdir(parents=True, exist_ok=True)
        # Built in a private directory and moved into place in one step, so that parallel
        # test runs sharing the cache never see (or write into) a half-written FMU.
        with tempfile.TemporaryDirectory(dir=fmu.parent, prefix=".build_") as tmp:
            built = fmu_build.build_fmu_from_dae(dae, Path(tmp), fmu.stem)
            for stale in fmu.parent.glob(f"{variant}_*.fmu"):
                if stale != fmu:
                    stale.unlink(missing_ok=True)
            os.replace(built, fmu)
    return fmu


def simulate(
    model: str,
    stop_time: float,
    interval: float,
    params: Mapping[str, float] | None = None,
    outputs: Sequence[str] = (),
    modifiers: Mapping[str, str] | None = None,
    backend: Backend = Backend.NATIVE,
    rtol: float = 1e-8,
    roots: Sequence[Path] = (),
    fmu_dir: Path = CONTROL_FMU_DIR,
) -> Trajectories:
    """Simulate ``model`` (a library class, or a class found under ``roots``) from 0 to ``stop_time``.

    With the FMU back end the variant's FMU is built into (and reused from) ``fmu_dir``.

    ``params`` override tunable parameters at run time; ``modifiers`` set structural ones
    (see the module documentation). ``rtol`` is the solver's relative tolerance; the
    default is tighter than the examples' 1e-6 because the identification reads
    millimetre level changes off a 6 m level.
    """
    if stop_time <= 0 or interval <= 0:
        raise ValueError(f"{model}: stop_time ({stop_time}) and interval ({interval}) must be positive")
    if not outputs:
        raise ValueError(f"{model}: name the outputs to record")
    mods = dict(modifiers or {})
    label = variant_source(model, mods).splitlines()[1].strip().removeprefix("extends ").rstrip(";")
    if backend is Backend.FMU:
        return _simulate_fmu(variant_fmu(model, mods, roots, fmu_dir), label, stop_time, interval, params or {}, outputs, rtol)
    try:
        return simulate_compiled(_compile(model, mods, roots), label, stop_time, interval, params, outputs, rtol)
    except NativeSimulationError as error:
        raise ControlSimulationError(str(error)) from error


def _simulate_fmu(
    fmu: Path,
    label: str,
    stop_time: float,
    interval: float,
    params: Mapping[str, float],
    outputs: Sequence[str],
    rtol: float,
) -> Trajectories:
    from kaplantools.fmu.errors import FmuSimulationError
    from kaplantools.fmu.simulate import simulate_fmu

    try:
        result = simulate_fmu(fmu, stop_time, output_interval=interval, start_values=dict(params),
                              outputs=list(outputs), rtol=rtol)
    except FmuSimulationError as error:
        raise ControlSimulationError(f"{label} (FMU {fmu.name}): {error}") from error
    return Trajectories(result.time, {n: result[n] for n in outputs}, label)

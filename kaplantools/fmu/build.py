"""Build FMI 2.0 FMUs (Model Exchange and Co-Simulation in one binary) from the Modelica library.

Route "rumoca": rumoca 0.10.2 flattens the model, this package translates
the DAE to CasADi, reduces the index (Pantelides + dummy derivatives),
causalises it, generates C with CasADi, compiles it with an FMI wrapper and
zips the FMU.  Co-Simulation integrates the same equations inside the FMU with
an adaptive Dormand-Prince 5(4) method or, for stiff models, the Rosenbrock
method RODAS3 with the exact Jacobian (wrapper.c, rosenbrock.inc).  Route "omc" delegates to OpenModelica when it is installed.
"""
from __future__ import annotations

import hashlib
import shutil
import subprocess
import tempfile
import time
import uuid
import warnings
import zipfile
from pathlib import Path
from typing import Sequence

import casadi as ca

from ..paths import DEFAULT_FMU_DIR, LIBRARY_PACKAGE
import numpy as np

from .blt import CausalModel, causalize, check_evaluation, check_solution
from .cache import FmuCache, UnhashableModelError, build_key, code_changed_since_import, default_cache, log_build
from .codegen import write_sources
from .dae import FlatDae, load_dae
from .discrete import discrete_start_values
from .errors import FmuBuildError
from ..library import example_models, experiment_annotation, short_name
from .index_reduction import ReducedSystem, reduce_index
from .initialization import CONVERGENCE_TOLERANCE, InitializationError, initial_problem
from .jacobian import dependencies
from .layout import make_layout
from .model_description import model_description_xml
from .notices import write_notices
from .omc import build_with_omc, omc_available
from .system import Node, build_system

TOOLS = ("auto", "omc", "rumoca")


def resolve_tool(tool: str) -> str:
    if tool not in TOOLS:
        raise ValueError(f"unknown tool {tool!r}; choose one of {TOOLS}")
    if tool == "auto":
        return "omc" if omc_available() else "rumoca"
    return tool


def build_fmu(model_name: str, out_dir: Path = DEFAULT_FMU_DIR, tool: str = "rumoca",
              library: Path = LIBRARY_PACKAGE, cache: FmuCache | bool = True) -> Path:
    """Build ``<out_dir>/<short name>.fmu`` for the fully qualified ``model_name``.

    The default is the project's own route whether or not omc is installed, so that what a
    program builds does not depend on the PATH; ``tool="auto"`` prefers omc when it is there.
    ``cache``: the project route's FMU cache (:mod:`.cache`); True: the user's, False: none.
    """
    if resolve_tool(tool) == "omc":
        return build_with_omc([model_name], Path(out_dir), library)[0]
    experiment = experiment_annotation(model_name, Path(library).parent)
    return build_fmu_from_dae(load_dae(Path(library), model_name), Path(out_dir), experiment=experiment, cache=cache)


def build_all(out_dir: Path = DEFAULT_FMU_DIR, tool: str = "rumoca", models: Sequence[str] | None = None,
              library: Path = LIBRARY_PACKAGE, cache: FmuCache | bool = True) -> list[Path]:
    """Build every example (or ``models``); returns the FMU paths in the same order."""
    names = list(models) if models else example_models(Path(library).parent)
    if not names:
        raise FmuBuildError(f"no example models found next to {library}")
    if resolve_tool(tool) == "omc":
        return build_with_omc(names, Path(out_dir), library)
    return [build_fmu(name, out_dir, "rumoca", library, cache) for name in names]


def build_fmu_from_dae(dae: FlatDae, out_dir: Path, identifier: str | None = None,
                       experiment: dict[str, float] | None = None, cache: FmuCache | bool = True) -> Path:
    """Build ``<out_dir>/<identifier>.fmu`` from a flattened model (``experiment``: DefaultExperiment).

    ``cache``: where a build of the same inputs is looked up and this one is stored (:mod:`.cache`);
    True: the user's cache folder (``$KAPLANHYDRO_FMU_CACHE``), False: build without a cache.
    """
    identifier = identifier or short_name(dae.model)
    out_dir = Path(out_dir)
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise FmuBuildError("no C compiler (cc) on PATH")
    store = default_cache() if cache is True else (cache or None)
    label = f"{identifier}\t{dae.model}"
    stale = code_changed_since_import() if store is not None else []
    if stale:
        warnings.warn(f"{dae.model}: built without the FMU cache: the FMU route's code changed on disk since this "
                      f"process imported it ({', '.join(p.name for p in stale)}); the key would describe code "
                      "that did not build the FMU", stacklevel=2)
        store = None
    if store is not None:
        try:
            key = build_key(dae, identifier, experiment, compiler)
        except UnhashableModelError as error:
            warnings.warn(f"{dae.model}: built without the FMU cache: {error}", stacklevel=2)
            store = None
        else:
            return store.get_or_build(key, out_dir / f"{identifier}.fmu",
                                      lambda: _build(dae, out_dir, identifier, experiment, compiler), label)
    t0 = time.perf_counter()
    fmu = _build(dae, out_dir, identifier, experiment, compiler)
    log_build("uncached", label, time.perf_counter() - t0)
    return fmu


def _build(dae: FlatDae, out_dir: Path, identifier: str, experiment: dict[str, float] | None,
           compiler: str) -> Path:
    system = build_system(dae)
    reduced = reduce_index(system)
    guess = _unknown_guess(reduced)
    causal = causalize(reduced, guess)
    x0, u0, p0 = _default_point(causal)
    check_solution(causal, 0.0, x0, u0, p0)
    check_evaluation(causal, 0.0, x0, u0, p0)
    layout = make_layout(causal, dae.model, x0)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"fmu_{identifier}_") as tmp:
        work = Path(tmp)
        # The GUID only has to change when the interface changes; derive it from the layout.
        digest = hashlib.sha256(repr([(v.name, v.vr, v.causality, v.start) for v in layout.variables]).encode()).hexdigest()
        guid = "{" + str(uuid.UUID(digest[:32])) + "}"
        tolerance = float((experiment or {}).get("Tolerance", 1e-6))
        sources = write_sources(causal, layout, identifier, guid, work / "sources", tolerance=tolerance)
        binary = work / "binaries" / "linux64" / f"{identifier}.so"
        binary.parent.mkdir(parents=True)
        _compile(compiler, sources.c_files, work / "sources", binary, identifier,
                 [sources.optimization_of(c) for c in sources.c_files])
        md = model_description_xml(layout, identifier, guid, experiment=experiment,
                                   description=f"{dae.model} (index-reduced, {len(reduced.states)} states)",
                                   dependencies=dependencies(causal, layout))
        (work / "modelDescription.xml").write_text(md)
        fmu = out_dir / f"{identifier}.fmu"
        # Unique per build so that concurrent builds of one model cannot mix files.
        tmp_fmu = out_dir / f".{identifier}.{uuid.uuid4().hex}.part"
        with zipfile.ZipFile(tmp_fmu, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.write(work / "modelDescription.xml", "modelDescription.xml")
            zf.write(binary, f"binaries/linux64/{identifier}.so")
            for f in sources.files:
                zf.write(f, f"sources/{f.name}")
            write_notices(zf, "rumoca")
        tmp_fmu.replace(fmu)
    return fmu


def _compile(compiler: str, c_files: Sequence[Path], include: Path, binary: Path, identifier: str,
             levels: Sequence[str] | None = None) -> None:
    """Compile the C files in parallel, each with its optimisation options (``levels``, space-separated; default
    -O2), then link."""
    objects = [binary.parent / f"{c.stem}.o" for c in c_files]
    levels = list(levels) if levels is not None else ["-O2"] * len(c_files)
    procs = [subprocess.Popen([compiler, "-c", "-fPIC", *level.split(), "-o", str(o), str(c), f"-I{include}"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for c, o, level in zip(c_files, objects, levels)]
    errors = []
    for proc in procs:
        _, err = proc.communicate()
        if proc.returncode != 0:
            errors.append(err)
    if not errors:
        link = subprocess.run([compiler, "-shared", "-o", str(binary), *map(str, objects), "-lm"],
                              capture_output=True, text=True)
        if link.returncode != 0:
            errors.append(link.stderr)
    for o in objects:
        o.unlink(missing_ok=True)
    if errors:
        raise FmuBuildError(f"compiling {identifier} failed:\n" + "\n".join(errors))


def _default_point(causal: CausalModel) -> tuple[list[float], list[float], list[float]]:
    """Initial states, inputs and parameters at the defaults (start values, bindings)."""
    system = causal.reduced.system
    # Only the inputs' start values are read here: placeholder states spare evaluating every state's start
    # value one substitution of all parameters at a time (states x parameters).
    layout0 = make_layout(causal, system.dae.model, [0.0] * len(causal.reduced.states))
    # The u vector: FMU inputs, then the discrete variables (start values).
    u0 = [float(v.start or 0.0) for v in layout0.variables if v.causality == "input"] + discrete_start_values(system)
    p0 = [p.default for p in system.parameters]
    problem = initial_problem(causal, "x0_default")
    x0_dm, p_free, residual = problem.function(0.0, u0, p0)
    x0 = [float(v) for v in np.array(x0_dm).ravel()]
    r = np.abs(np.array(residual).ravel())
    if r.size and not np.all(r <= CONVERGENCE_TOLERANCE):
        dependent = problem.singular_equations(0.0, u0, p0)
        if dependent:
            raise InitializationError(
                f"{system.dae.model}: the initialization does not converge at the default parameters: its "
                "equations are singular at the start values (inconsistent or redundant); dependent: "
                + "; ".join(dependent)
            )
        worst = int(np.argmax(np.where(np.isnan(r), np.inf, r)))
        raise InitializationError(
            f"{system.dae.model}: the initialization does not converge at the default parameters: largest "
            f"scaled residual {r[worst]:.3g} (tolerance {CONVERGENCE_TOLERANCE:g}) in {problem.equation_texts[worst]}"
        )
    if not all(np.isfinite(x0)):
        raise FmuBuildError(f"{system.dae.model}: the initial states are not finite: {x0}")
    for k, value in zip(problem.free_parameters, np.array(p_free).ravel()):
        p0[k] = float(value)
    return x0, u0, p0


def _unknown_guess(reduced: ReducedSystem) -> dict[Node, float]:
    """Start values of the unknowns, used as Newton start points for non-linear blocks.

    A start value that names something other than a parameter counts it as 0. One substitution of
    all start values at once: one per unknown cost (unknowns x parameters), the square of the model.
    """
    system = reduced.system
    syms = list(system.p_sym.values())
    vals = [p.default for p in system.parameters]
    nodes = [n for n in reduced.unknowns if n[1] == 0]
    if not nodes:
        return {}
    starts = ca.vertcat(*[ca.SX(system.start[n[0]]) for n in nodes])
    if syms:
        starts = ca.substitute([starts], syms, vals)[0]
    rest = ca.symvar(starts)
    if rest:
        starts = ca.substitute([starts], rest, [0.0] * len(rest))[0]
    return dict(zip(nodes, (float(v) for v in np.array(ca.evalf(starts)).ravel())))

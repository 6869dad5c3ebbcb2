"""The linear solver of CVODE's Newton iteration: dense, or band after a bandwidth-reducing ordering.

CVODE's dense difference-quotient Jacobian costs one right-hand side per state and its LU n^3/3
operations: for the elastic waterways with hundreds of states these, not the model, take the run's
time. Their Jacobian is banded once the states are ordered along the pipe (the staggered grid's
p_1, Q_1, p_2, Q_2, ... couples each state to its neighbours only). Then CVODE's band solver needs
ml + mu + 1 right-hand sides per Jacobian (its difference quotients perturb the columns that share
no row at once: a colouring of the band) and n (ml + mu) ml operations per LU.

The coupling pattern of the states is the FMU's ``ModelStructure`` (which derivative depends on which
state) wherever it lists the dependencies of every derivative: it covers every entry the Jacobian can
have at any point of any run, which a difference quotient at one point does not (a limiter inactive
there, a throttle loss whose slope is zero at a steady start). Where ``ModelStructure`` lists no
dependencies (FMI 2.0 then means "may depend on every known") the pattern is that of difference
quotients at the FMU's initial point with its default parameters, cached per FMU (below). The states
are then ordered by reverse Cuthill-McKee on the symmetrised pattern, and the band is taken when it is
narrower than half the states (its Jacobian at most half the right-hand sides of the dense one); else
the dense solver stays, in the FMU's order.

Formerly the structural pattern was intersected with the probe, to trim rows that over-estimated it
(a subscript by a structural parameter chosen at run time listed every cell). Those subscripts are
evaluated at translation now, and on every example the structure alone gives the same kind and widths.
The two examples whose band runs had deviated most from the dense reference (SurgeTankOscillation,
LoadRejectionGoverned) were not missing a coupling: the structure, the initial probe and probes along
the trajectory give the same order and band, and CVODE's band difference quotients equal the dense
ones there (tests/test_sweep_band.py). Their deviation is the integrator's own at that tolerance: the
dense solver at 0.8 to 1.25 times the same rtol deviates from the reference as much.

The pattern only steers the Newton iteration: an entry missed (possible only with the probe) makes
CVODE's Jacobian approximate there, so Newton may converge more slowly and CVODE may rebuild its
Jacobian more often, but the accepted steps still pass CVODE's error test at the given tolerance. The
compiled and the lean loop take the same choice from :func:`choose_linear_solver`, so their rows stay
the same to the bit.

The probe starts an FMU instance and costs one right-hand side per state: it is run once per FMU and
its pattern kept in ``$XDG_CACHE_HOME/kaplanhydro/coupling-patterns/<digest>.json`` (else
``~/.cache/...``), keyed by the SHA-256 of the files that decide it (the model description and the
platform's binary), written under a temporary name and renamed, so a reader never sees half a file.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class LinearSolver:
    """CVODE's linear solver: ``kind`` "dense" or "band"; CVODE's state k is the FMU's state ``order[k]``."""

    kind: str
    order: tuple[int, ...]
    lower: int
    upper: int
    reason: str

    @property
    def permuted(self) -> bool:
        return self.order != tuple(range(len(self.order)))

    def describe(self) -> str:
        """The solver as the output names it."""
        if self.kind == "band":
            order = "reverse Cuthill-McKee order" if self.permuted else "the FMU's order"
            return f"band (lower {self.lower}, upper {self.upper}, {order})"
        return f"dense ({self.reason})"


def dense(n: int, reason: str) -> LinearSolver:
    return LinearSolver("dense", tuple(range(n)), max(n - 1, 0), max(n - 1, 0), reason)


def structural_pattern(model_description) -> list[set[int]] | None:  # noqa: ANN001 - fmpy's ModelDescription
    """Per state i the states that der(x_i) depends on (i itself included), or None where the
    FMU lists no dependencies of some derivative (FMI 2.0: then it may depend on every known)."""
    derivatives = model_description.derivatives
    states = [d.variable.derivative for d in derivatives]
    if any(s is None for s in states):
        return None
    index = {id(s): i for i, s in enumerate(states)}
    rows: list[set[int]] = []
    for i, d in enumerate(derivatives):
        if d.dependencies is None:
            return None
        rows.append({index[id(v)] for v in d.dependencies if id(v) in index} | {i})
    return rows


def bandwidths(rows: Sequence[set[int]], order: Sequence[int]) -> tuple[int, int]:
    """(lower, upper) bandwidth of the pattern with the states in ``order``."""
    position = {s: k for k, s in enumerate(order)}
    lower = upper = 0
    for i, cols in enumerate(rows):
        for j in cols:
            d = position[i] - position[j]
            lower, upper = max(lower, d), max(upper, -d)
    return lower, upper


def reverse_cuthill_mckee(rows: Sequence[set[int]]) -> list[int]:
    """Reverse Cuthill-McKee ordering of the symmetrised pattern: breadth first from a node of least
    degree in each connected component, neighbours by increasing degree, then reversed."""
    n = len(rows)
    adjacency = [set() for _ in range(n)]
    for i, cols in enumerate(rows):
        for j in cols:
            if i != j:
                adjacency[i].add(j)
                adjacency[j].add(i)
    degree = [len(a) for a in adjacency]
    seen = [False] * n
    order: list[int] = []
    for start in sorted(range(n), key=lambda k: (degree[k], k)):
        if seen[start]:
            continue
        seen[start] = True
        queue = deque([start])
        while queue:
            node = queue.popleft()
            order.append(node)
            for nxt in sorted(adjacency[node], key=lambda k: (degree[k], k)):
                if not seen[nxt]:
                    seen[nxt] = True
                    queue.append(nxt)
    return order[::-1]


def band_for(rows: Sequence[set[int]]) -> LinearSolver:
    """The band of the pattern in the FMU's order or in RCM's, whichever is narrower, however wide."""
    n = len(rows)
    candidates = [list(range(n)), reverse_cuthill_mckee(rows)]
    best = min(candidates, key=lambda order: sum(bandwidths(rows, order)))
    lower, upper = bandwidths(rows, best)
    return LinearSolver("band", tuple(best), lower, upper, f"band of width {lower + upper + 1} of {n} states")


def choose(rows: Sequence[set[int]]) -> LinearSolver:
    """Band where it is narrower than half the states, else dense."""
    n = len(rows)
    if n < 2:
        return dense(n, "fewer than 2 states")
    band = band_for(rows)
    width = band.lower + band.upper + 1
    if 2 * width > n:
        return dense(n, f"band of width {width} not narrower than half of {n} states")
    return band


def coupling_pattern(unzipdir: Path, model_description) -> list[set[int]] | None:  # noqa: ANN001
    """The pattern of the module docstring; None where neither the structure nor the probe gives one."""
    structural = structural_pattern(model_description)
    if structural is not None:
        return structural
    return cached_probe(Path(unzipdir), model_description)


def pattern_cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME")
    return (Path(base) if base else Path.home() / ".cache") / "kaplanhydro" / "coupling-patterns"


def fmu_digest(unzipdir: Path, model_description) -> str:  # noqa: ANN001
    """SHA-256 of the files that decide the probed pattern: the model description and the binary."""
    from fmpy import platform_tuple

    digest = hashlib.sha256((unzipdir / "modelDescription.xml").read_bytes())
    identifier = model_description.modelExchange.modelIdentifier if model_description.modelExchange else ""
    binaries = sorted((unzipdir / "binaries" / platform_tuple).glob(f"{identifier}.*"))
    for binary in binaries:
        with open(binary, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
    return digest.hexdigest()


def cached_probe(unzipdir: Path, model_description, root: Path | None = None) -> list[set[int]] | None:  # noqa: ANN001
    """The probed pattern of the FMU, from the cache or probed now and cached; None if the FMU does not
    start at its defaults (not cached: the failure may be the environment's)."""
    path = (root or pattern_cache_root()) / f"{fmu_digest(unzipdir, model_description)}.json"
    nx = model_description.numberOfContinuousStates
    try:
        rows = json.loads(path.read_text())
        if isinstance(rows, list) and len(rows) == nx:
            return [set(map(int, r)) for r in rows]
    except (OSError, ValueError):
        pass
    try:
        rows = _probe(unzipdir, model_description)
    except Exception:  # noqa: BLE001 - an FMU that cannot start at its defaults (fmpy raises Exception)
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem[:16]}-", suffix=".json", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump([sorted(r) for r in rows], f)
        os.replace(tmp, path)
    except OSError:
        Path(tmp).unlink(missing_ok=True)
    return rows


def numeric_pattern(fmu, nx: int) -> list[set[int]]:  # noqa: ANN001 - an fmpy FMU2Model in continuous-time mode
    """Per state i the states j whose forward difference changes der(x_i) at the FMU's current point."""
    from ctypes import POINTER, c_double

    def ptr(a: np.ndarray):  # noqa: ANN202
        return a.ctypes.data_as(POINTER(c_double))

    x0, nominal, f0, x, f = (np.zeros(nx) for _ in range(5))
    fmu.getContinuousStates(ptr(x0), nx)
    fmu.getNominalsOfContinuousStates(ptr(nominal), nx)
    fmu.getDerivatives(ptr(f0), nx)
    rows: list[set[int]] = [{i} for i in range(nx)]
    for j in range(nx):
        x[:] = x0
        x[j] += math.sqrt(np.finfo(float).eps) * max(abs(x0[j]), abs(nominal[j]), 1e-8)
        fmu.setContinuousStates(ptr(x), nx)
        fmu.getDerivatives(ptr(f), nx)
        for i in np.flatnonzero(f != f0):
            rows[int(i)].add(j)
    fmu.setContinuousStates(ptr(x0), nx)
    return rows


def _probe(unzipdir: Path, model_description) -> list[set[int]]:  # noqa: ANN001
    """The difference-quotient pattern at the FMU's initial point with its default parameters."""
    from fmpy.simulation import instantiate_fmu

    fmu = instantiate_fmu(str(unzipdir), model_description, "ModelExchange")
    try:
        stop = model_description.defaultExperiment.stopTime if model_description.defaultExperiment else None
        fmu.setupExperiment(startTime=0.0, stopTime=float(stop) if stop else None)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        while True:
            needed, terminate, *_ = fmu.newDiscreteStates()
            if terminate or not needed:
                break
        fmu.enterContinuousTimeMode()
        return numeric_pattern(fmu, model_description.numberOfContinuousStates)
    finally:
        try:
            fmu.terminate()
        finally:
            fmu.freeInstance()


def choose_linear_solver(unzipdir: Path, model_description) -> LinearSolver:  # noqa: ANN001
    """The linear solver of both sweep loops for the unzipped FMU (see the module docstring)."""
    nx = model_description.numberOfContinuousStates
    if nx < 4:
        # Dense LU of a few states costs less than the probe; the band could not be narrower.
        return dense(nx, f"{nx} states")
    rows = coupling_pattern(unzipdir, model_description)
    if rows is None:
        return dense(nx, "no dependencies in the model description and the FMU did not start at its defaults")
    return choose(rows)

"""FMI 2.0 FMUs (Model Exchange and Co-Simulation) of the KaplanHydro examples, without OpenModelica.

Route (``tool="rumoca"``): rumoca 0.10.2 flattens the model (``to_dict("dae")``);
:mod:`.dae` and :mod:`.system` translate it to CasADi; :mod:`.index_reduction`
applies Pantelides' algorithm and the dummy-derivative method; :mod:`.blt`
sorts the index-1 system into blocks and solves them (exact linear solves,
Newton for non-linear blocks); :mod:`.initialization` computes initial states
from ``start``/``fixed``; :mod:`.codegen` generates C with CasADi;
:mod:`.layout` and :mod:`.model_description` describe the FMI interface;
``wrapper.c`` is the FMI 2.0 C layer; :mod:`.build` compiles and zips.
One binary serves both interfaces: for Co-Simulation, ``fmi2DoStep``
integrates the same equations (relative tolerance from ``fmi2SetupExperiment``,
else the model's ``experiment(Tolerance=...)``), lands exactly on time events,
locates state events by bisection and checks the asserts after every accepted
step; inputs hold their values over a communication step.  The Integer
parameter ``_cs_integrator`` picks the method: 1 adaptive Dormand-Prince 5(4),
2 the Rosenbrock method RODAS3 (``rosenbrock.inc``; L-stable, order 3, with the
exact Jacobian from :mod:`.jacobian`), 0 (default) automatic: explicit until
Hairer's stiffness test fires on 15 steps, implicit until a bound of h times the
Jacobian's spectral radius stays below 2 for 15 steps.  Switches and, at
``fmi2Terminate``, step and evaluation counts are logged (``logStatistics``).
``fmi2GetDirectionalDerivative`` (both interfaces) gives CasADi's forward
products of the derivatives and computed variables with respect to states and
inputs; ``ModelStructure`` lists the structural dependencies.
With ``tool="omc"`` (or ``"auto"`` when ``omc`` is on PATH) :mod:`.omc` runs
OpenModelica on a generated ``.mos`` script instead.

Limits of the rumoca route, each refused with a clear error where it applies:
no initial equations (use ``start`` + ``fixed=true``), no ``when``/``reinit``,
``pre`` or clocks, no arrays or user functions.  State selection is static.
Relations are evaluated literally; they are reported as event indicators and
time events so that the integrator restarts at each switch.  Error-level
asserts are checked at initialisation and after every accepted step; a failure
is logged (category ``logAssert``) with the Modelica message and the call
returns fmi2Error, which :func:`simulate_fmu` turns into
:class:`ModelAssertionError`; warning-level asserts are logged once per violation.  Where index
reduction needs the derivative of a top-level input ``u``, the FMU has an extra
input ``der(u)`` (start 0, i.e. piecewise-constant ``u``).
"""
from .build import build_all, build_fmu
from .errors import FmuBuildError, FmuSimulationError, ModelAssertionError, UnknownVariableError, UnsupportedModelError
from .simulate import SimulationResult, simulate_fmu

__all__ = [
    "build_all",
    "build_fmu",
    "simulate_fmu",
    "SimulationResult",
    "FmuBuildError",
    "FmuSimulationError",
    "ModelAssertionError",
    "UnknownVariableError",
    "UnsupportedModelError",
]

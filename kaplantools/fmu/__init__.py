"""FMI 2.0 FMUs (Model Exchange and Co-Simulation) of the KaplanHydro examples, without OpenModelica.

Route (``tool="rumoca"``): rumoca 0.10.2 flattens the model (``to_dict("dae")``);
:mod:`.dae` and :mod:`.system` translate it to CasADi; :mod:`.index_reduction`
applies Pantelides' algorithm and the dummy-derivative method; :mod:`.blt`
sorts the index-1 system into blocks and solves them (exact linear solves,
Newton for non-linear blocks); :mod:`.initialization` poses the Modelica
initialisation problem (``fixed=true`` starts, ``initial equation`` sections,
``fixed=false`` parameters), checks its counts structurally and solves it by
Newton in ``fmi2ExitInitializationMode``; :mod:`.codegen` generates C with CasADi;
:mod:`.layout` and :mod:`.model_description` describe the FMI interface;
``wrapper.c`` is the FMI 2.0 C layer; :mod:`.build` compiles and zips.
One binary serves both interfaces: for Co-Simulation, ``fmi2DoStep``
integrates the same equations (relative tolerance from ``fmi2SetupExperiment``,
else the model's ``experiment(Tolerance=...)``), lands exactly on time events,
locates state events by bisection and checks the asserts after every accepted
step; inputs hold their values over a communication step.  The Integer
parameter ``_cs_integrator`` picks the method: 1 adaptive Dormand-Prince 5(4),
2 the Rosenbrock method RODAS3 (``rosenbrock.inc``; L-stable, order 3, with the
exact Jacobian from :mod:`.jacobian`, or band Jacobians and band LU where that
Jacobian is banded), 3 RODAS3 with the dense LU of the exact Jacobian on every
step, 0 (default) automatic: explicit until
Hairer's stiffness test fires on 15 steps, implicit until a bound of h times the
Jacobian's spectral radius stays below 2 for 15 steps.  Switches and, at
``fmi2Terminate``, step and evaluation counts are logged (``logStatistics``).
``fmi2GetDirectionalDerivative`` (both interfaces) gives CasADi's forward
products of the derivatives and computed variables with respect to states and
inputs; ``ModelStructure`` lists the structural dependencies.
With ``tool="omc"`` (or ``"auto"`` when ``omc`` is on PATH) :mod:`.omc` runs
OpenModelica on a generated ``.mos`` script instead.

:mod:`.arrays` scalarises arrays (one FMU variable per element, named
``x[1]``, ``m[2,3]``; every ``for`` iteration and array-equation element is an
equation; slices, ``end`` and the array built-ins are evaluated at build time,
where the dimensions are structural); :mod:`.functions` inlines Modelica
functions with ``algorithm`` sections as CasADi expressions (loops unrolled,
``if`` as ``if_else``), so that automatic differentiation gives their
derivatives.

:mod:`.user_model` builds models outside the library (``build_fmus.py --file``)
with further library roots such as the Modelica Standard Library (``--path``).

The start: an over-determined or inconsistent start is an
:class:`~.initialization.InitializationError` at build time naming the
conditions and their variables; an under-determined one is completed as
Modelica 8.6 says (free states start at their ``start`` values) with an
:class:`~.initialization.UnderdeterminedStartWarning` naming them; a start that
does not converge (at build time for the defaults, in the FMU for other
parameters) fails with the equation of the largest scaled residual (in the FMU
also the unknown of the largest scaled Newton step, judged as the run-time
blocks are: docs/solver-failures.md) (fmi2Error, :class:`FmuSimulationError`
from :func:`simulate_fmu`).

Discrete behaviour (:mod:`.discrete`): ``when``/``elsewhen`` with ``pre``,
``reinit``, ``edge``, ``change``, ``initial()`` and ``sample(start, interval)``,
discrete ``Real``/``Integer``/``Boolean`` variables.  Discrete variables sit
after the inputs in the ``u`` vector of the generated functions; one generated
function performs an event iteration, which the wrapper repeats until the
discrete values settle (FMI 2.0 ``fmi2NewDiscreteStates`` in Model Exchange,
the same loop at every event inside ``fmi2DoStep``); sample ticks are time
events (``nextEventTime``).  Relations that are when-conditions or discrete
values are stored and change at events only; their event indicators carry a
small hysteresis so that the located crossing lies past the switching point.
``terminate("...")`` ends the run (``terminateSimulation`` in Model Exchange,
``fmi2Discard`` with ``fmi2Terminated`` in Co-Simulation).

Limits of the rumoca route, each refused with a clear error (and the source
line) where it applies: no clocked synchronous equations (``Clock``,
``sample(x, clock)``, ``hold``) or computed ``terminate()`` messages; in
functions no ``while``, ``break``, external functions or early ``return`` that
rumoca cannot lower; no when-assignment or ``reinit`` of an array variable.
``sample()`` start and interval are fixed at build time (the parameters they
name are constants of the FMU).  State selection is static.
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

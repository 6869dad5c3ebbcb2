"""Python tooling for the KaplanHydro Modelica library, one subpackage per job.

- :mod:`kaplantools.fmu`: FMI 2.0 FMUs of the library's models (rumoca + CasADi route, omc route).
- :mod:`kaplantools.simulation`: native simulation, simulator back ends, trajectories.
- :mod:`kaplantools.study`: the thesis's simulation study (experiments, claims, report).
- :mod:`kaplantools.control`: the dam-level control study (identification, PI design, closed loop).
- :mod:`kaplantools.sweep`: parameter sweeps over many cases.
- :mod:`kaplantools.benchmark`: the timings of ``scripts/benchmark.py``.
- :mod:`kaplantools.library` and :mod:`kaplantools.paths`: class discovery and repository locations,
  shared by all of them.
"""

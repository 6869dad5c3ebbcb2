"""Run-of-river plant characteristic: the best operation of n identical Kaplan units at the normal pond level.

:mod:`.characteristic` computes, for each plant discharge, the number of units in service and their split with the
largest plant power (the dispatcher's rule, KaplanHydro.Control.RunOfRiver.Dispatcher) and the plant's power,
efficiency and net head; :mod:`.output` writes its table (CSV) and figure atomically.
"""

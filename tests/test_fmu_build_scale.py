"""Builds whose cost follows the model (docs/scale.md): each change to the build, and that it keeps the results."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from kaplantools.fmu import arrays
from kaplantools.fmu.dae import ExpressionTranslator, load_dae, load_dae_source
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.fmu.system import build_system
from kaplantools.fmu.user_model import build_user_fmu, library_roots
from kaplantools.scale_benchmark import model_name, model_source
from time_limit import time_limit

N_SMALL = 4  # cells of the small WaterHammer of these tests (10 states)

SUBSCRIPTS = """model M
  parameter Integer N = 3;
  final parameter Integer n = max(N, 1);
  parameter Integer k = 2;
  Real x[n](each start = 1, each fixed = true);
  Real y;
  Real z;
equation
  for i in 1:n loop
    der(x[i]) = -i*x[i];
  end for;
  y = x[n];
  z = x[k];
end M;
"""


def _readers(system, name: str) -> int:
    symbol = next(v for v in system.node_sym.values() if v.name() == name)
    return sum(1 for e in system.equations if ca.depends_on(e, symbol))


def _water_hammer_source(tmp_path: Path, n: int) -> Path:
    source = tmp_path / f"{model_name(n)}.mo"
    source.write_text(model_source(n))
    return source


def _without_structural_subscripts(monkeypatch: pytest.MonkeyPatch) -> None:
    """The translation as it was: every subscript that is not a literal number chosen at run time."""
    monkeypatch.setattr(ExpressionTranslator, "structural_value", lambda self, value: arrays.constant(value))


def test_a_subscript_by_a_structural_parameter_is_one_element() -> None:
    # x[n] with n = max(N, 1), N sizing x: rumoca marks both as evaluable, not tunable, so x[n] is x[3].
    # x[k] with a tunable k stays a choice made at run time: it reads all three elements.
    system = build_system(load_dae_source(SUBSCRIPTS, "M"))
    y = next(v for v in system.node_sym.values() if v.name() == "y")
    y_equation = next(e for e in system.equations if ca.depends_on(e, y))
    assert sorted(v.name() for v in system.node_sym.values() if ca.depends_on(y_equation, v)) == ["x[3]", "y"]
    assert _readers(system, "x[1]") == 2  # der(x[1]) = -x[1] and z = x[k]
    assert _readers(system, "x[3]") == 3  # der(x[3]) = -3 x[3], y = x[3] and z = x[k]


def test_the_last_cell_of_the_penstock_couples_to_the_valve_only(tmp_path: Path) -> None:
    # ElasticPenstock's equations, counted by hand: Q_next[1] is read by Q_next[1] = Q_segment[2], the mass
    # balance of volume 1 and the pressure of volume 1; Q_next[n] = Q_b and port_b.p = p[n] read only cell n.
    # Before, the run-time choice p[n], Q_next[n] added one reader to every cell (4 instead of 3).
    with time_limit(60):
        dae = load_dae(_water_hammer_source(tmp_path, N_SMALL).resolve(), model_name(N_SMALL), roots=library_roots())
        system = build_system(dae)
    for i in range(1, N_SMALL + 1):
        assert _readers(system, f"penstock.Q_next[{i}]") == 3, i
        # p[i]: its definition, the momentum balance of segment i and p_prev[i + 1] = p[i] (port_b.p = p[n] for i = n)
        assert _readers(system, f"penstock.p[{i}]") == 3, i


def test_structural_subscripts_keep_the_trajectories(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Old and new translation side by side at rtol 1e-10 (the water hammer: the valve closes at 0.1-0.4 s, the
    # pressure wave returns at 2L/a = 1.2 s): the same equations, solved as one block before and cell by cell
    # now, so the trajectories agree to the integration error, within 10 rtol of each signal's range.
    source = _water_hammer_source(tmp_path, N_SMALL)
    names = ["valve.Q", "penstock.p[1]", f"penstock.p[{N_SMALL}]", "penstock.Q_segment[2]"]
    rtol = 1e-10
    results = []
    with time_limit(240):
        for label in ("new", "old"):
            if label == "old":
                _without_structural_subscripts(monkeypatch)
            fmu = build_user_fmu(source, model_name(N_SMALL), tmp_path / label, cache=False)
            results.append(simulate_fmu(fmu, 2.0, output_interval=0.01, outputs=names, rtol=rtol))
    new, old = results
    for name in names:
        span = float(np.ptp(old[name]))
        assert span > 0, name
        assert np.max(np.abs(new[name] - old[name])) <= 10 * rtol * span, name

"""Arrays, for loops, algorithm functions and table interpolation in the FMU route.

Each test model (tests/models/) is built into an FMU and its trajectories are compared
with a closed form or an independent computation (named in each test) and with rumoca
0.10.2's native simulation.  The deviation measure is max |error| / (max - min) of the
reference signal, so that zero crossings do not inflate it; both simulators run at a
relative tolerance of 1e-10.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import rumoca
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp
from scipy.interpolate import RegularGridInterpolator
from scipy.linalg import expm

from kaplantools.fmu.build import build_fmu_from_dae
from kaplantools.fmu.dae import FlatDae, load_dae_source
from kaplantools.fmu.errors import UnsupportedModelError
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.fmu.system import build_system
from kaplantools.paths import LIBRARY_DIR

MODELS = Path(__file__).resolve().parent / "models"
RTOL = 1e-10
LIMIT = 1e-6  # largest deviation relative to the signal's range


def _compile(model: str, modifiers: str = "") -> rumoca.Model:
    """A test model (tests/models/<model>.mo, may use the library); ``modifiers`` as in ``extends M(...)``."""
    session = rumoca.Session(roots=[str(LIBRARY_DIR), str(MODELS)])
    source = f"model Variant\n  extends {model}{'(' + modifiers + ')' if modifiers else ''};\nend Variant;\n"
    if "KaplanHydro" in (MODELS / f"{model}.mo").read_text():
        # rumoca 0.10.2 loads a root only for the top-level names the compiled text mentions.
        source = source.replace("\n", "\n  import KaplanHydro.Functions;\n", 1)
    return session.loads(source, model="Variant")


def _fmu(compiled: rumoca.Model, directory: Path, identifier: str) -> Path:
    return build_fmu_from_dae(FlatDae.from_dict(compiled.to_dict("dae"), "Variant"), directory, identifier)


def _native(compiled: rumoca.Model, stop_time: float, points: int):
    config = rumoca.SimConfig(rtol=RTOL, atol=RTOL)
    return compiled.simulate(t=(0.0, stop_time), dt=stop_time / points, config=config)


def _deviation(got: np.ndarray, ref: np.ndarray) -> float:
    span = float(np.max(ref) - np.min(ref))
    assert span > 0, "a constant reference cannot measure a deviation relative to its range"
    return float(np.max(np.abs(np.asarray(got) - np.asarray(ref)))) / span


def _erlang_step(n: int, t: np.ndarray, time_constant: float) -> np.ndarray:
    """Output of n equal first-order lags in series after a unit step (the Erlang distribution function)."""
    s = t / time_constant
    return 1.0 - np.exp(-s) * sum(s**k / math.factorial(k) for k in range(n))


@pytest.mark.parametrize("n", [1, 2, 3, 10])
def test_lag_chain_matches_the_closed_form_for_every_element(tmp_path: Path, n: int) -> None:
    compiled = _compile("LagChain", f"N={n}")
    dae = FlatDae.from_dict(compiled.to_dict("dae"), "Variant")
    # Every for-loop iteration is an equation: N lags, N copies y = x, and last = x[end].
    assert len(build_system(dae).equations) == 2 * n + 1
    fmu = _fmu(compiled, tmp_path, f"LagChain{n}")
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    states = [v.name for v in md.modelVariables if v.derivative is not None]
    derivatives = {v.derivative.name for v in md.modelVariables if v.derivative is not None}
    assert derivatives == {f"x[{i}]" for i in range(1, n + 1)}, states
    names = {v.name for v in md.modelVariables}
    assert {f"tau[{i}]" for i in range(1, n + 1)} <= names and f"y[{n}]" in names and f"x[{n + 1}]" not in names
    stop, points = 10.0, 200
    res = simulate_fmu(fmu, stop, output_interval=stop / points,
                       outputs=[f"x[{i}]" for i in range(1, n + 1)] + [f"y[{n}]", "last"], rtol=RTOL)
    native = _native(compiled, stop, points)
    t_native = np.asarray(native.time)
    for i in range(1, n + 1):
        exact = _erlang_step(i, res.time, 0.5)
        assert _deviation(res[f"x[{i}]"], exact) < LIMIT, (n, i)
        assert _deviation(np.interp(t_native, res.time, res[f"x[{i}]"]), np.asarray(native[f"x[{i}]"])) < LIMIT
    exact_last = _erlang_step(n, res.time, 0.5)
    assert _deviation(res["last"], exact_last) < LIMIT
    assert _deviation(res[f"y[{n}]"], exact_last) < LIMIT


def test_heat_chain_matches_the_matrix_exponential_and_native(tmp_path: Path) -> None:
    compiled = _compile("HeatChain")
    fmu = _fmu(compiled, tmp_path, "HeatChain")
    assert validate_fmu(str(fmu)) == []
    n, length, capacity, g, t_left = 6, 1.0, 2.0, 3.0, 1.0
    stop, points = 4.0, 200
    names = [f"T[{i}]" for i in range(1, n + 1)] + [f"Q[{i}]" for i in range(1, n)] + ["E", "T_mean", "T_end"]
    res = simulate_fmu(fmu, stop, output_interval=stop / points, outputs=names, rtol=RTOL)
    # Independent computation: C dT/dt = A T + b from the model's documentation, solved with expm.
    xc = np.linspace(0.5 * length / n, length - 0.5 * length / n, n)
    a = np.zeros((n, n))
    for i in range(n - 1):
        a[i, i] -= g
        a[i + 1, i + 1] -= g
        a[i, i + 1] += g
        a[i + 1, i] += g
    a[0, 0] -= g
    b = 0.5 + xc
    b[0] += g * t_left
    m = a / capacity
    t_inf = np.linalg.solve(a, -b)
    exact = np.array([t_inf + expm(m * t) @ (np.zeros(n) - t_inf) for t in res.time])
    for i in range(n):
        assert _deviation(res[f"T[{i + 1}]"], exact[:, i]) < LIMIT, i
    for i in range(n - 1):
        assert _deviation(res[f"Q[{i + 1}]"], g * (exact[:, i] - exact[:, i + 1])) < LIMIT, i
    assert _deviation(res["E"], capacity * exact.sum(axis=1)) < LIMIT
    assert _deviation(res["T_mean"], exact.mean(axis=1)) < LIMIT
    assert _deviation(res["T_end"], exact[:, -1]) < LIMIT
    native = _native(compiled, stop, points)
    t_native = np.asarray(native.time)
    for name in names:
        assert _deviation(np.interp(t_native, res.time, res[name]), np.asarray(native[name])) < LIMIT, name


def test_function_with_for_if_and_return_matches_an_independent_integration(tmp_path: Path) -> None:
    compiled = _compile("FunctionAlgorithmTest")
    fmu = _fmu(compiled, tmp_path, "FunctionAlgorithmTest")
    assert validate_fmu(str(fmu)) == []
    stop, points = 6.0, 300
    names = ["x", "p", "s[1]", "s[2]", "s[3]", "sq", "z", "v"]
    res = simulate_fmu(fmu, stop, output_interval=stop / points, outputs=names, rtol=RTOL)
    c, ymax = [0.2, -1.0, 0.5, 0.3], 0.8

    def limited_polynomial(x: float) -> float:
        return float(np.clip(np.polynomial.polynomial.polyval(x, c), -ymax, ymax))

    # The polynomial is clipped at 2.6 > ymax initially (the early-return branch), later not.
    ref = solve_ivp(lambda _t, y: [-limited_polynomial(y[0])], (0.0, stop), [2.0], t_eval=res.time,
                    rtol=1e-12, atol=1e-12, max_step=0.01)
    x = ref.y[0]
    p = np.array([limited_polynomial(v) for v in x])
    v3 = 1.0 - res.time
    expected = {
        "x": x, "p": p, "s[1]": x, "s[2]": 3 * x, "s[3]": 3 * x + v3,
        "sq": x**2 + 4 * x**2 + v3 * np.abs(v3), "z": x**2, "v": -2 * x * p,
    }
    for name in names:
        assert _deviation(res[name], expected[name]) < LIMIT, name
    native = _native(compiled, stop, points)
    t_native = np.asarray(native.time)
    for name in names:
        assert _deviation(np.interp(t_native, res.time, res[name]), np.asarray(native[name])) < LIMIT, name


GRIDS = ([0.0, 1.0, 2.5, 4.0], [-1.0, 0.0, 2.0], [10.0, 20.0])
TABLE1 = np.array([1.0, 3.0, -2.0, 0.5])
TABLE2 = np.array([[1, 2, 0], [3, -1, 4], [0.5, 0, 2], [2, 2, -3]], dtype=float)
TABLE3 = np.array([[[1, 2], [0, 1], [3, -1]], [[2, 2], [1, 0], [-2, 4]],
                   [[0, 1], [5, 3], [1, 1]], [[-1, 0], [2, 2], [0, 6]]], dtype=float)


def _scipy_tables(points: np.ndarray, clamp: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """scipy's linear interpolation (the independent computation); clamped arguments or linear extrapolation."""
    pts = np.array(points, dtype=float)
    if clamp:
        for k, grid in enumerate(GRIDS):
            pts[:, k] = np.clip(pts[:, k], grid[0], grid[-1])
    kwargs = {"bounds_error": False, "fill_value": None}
    v1 = RegularGridInterpolator((GRIDS[0],), TABLE1, **kwargs)(pts[:, :1])
    v2 = RegularGridInterpolator(GRIDS[:2], TABLE2, **kwargs)(pts[:, :2])
    v3 = RegularGridInterpolator(GRIDS, TABLE3, **kwargs)(pts)
    return v1, v2, v3


def test_tables_along_a_path_match_scipy_and_native(tmp_path: Path) -> None:
    compiled = _compile("TableInterpolationTest")
    fmu = _fmu(compiled, tmp_path, "TableInterpolationTest")
    assert validate_fmu(str(fmu)) == []
    stop, points = 5.0, 500
    names = ["v1", "v1e", "v2", "v3", "x"]
    res = simulate_fmu(fmu, stop, output_interval=stop / points, outputs=names, rtol=RTOL)
    t = res.time
    path = np.c_[-0.5 + t, -1.5 + 0.8 * t, 8 + 3 * t]
    v1, v2, v3 = _scipy_tables(path, clamp=True)
    v1e, _, _ = _scipy_tables(path, clamp=False)
    np.testing.assert_allclose(v1, np.interp(path[:, 0], GRIDS[0], TABLE1), rtol=0, atol=1e-12)
    for name, ref in [("v1", v1), ("v1e", v1e), ("v2", v2), ("v3", v3)]:
        assert _deviation(res[name], ref) < 1e-12, name
    native = _native(compiled, stop, 100)
    t_native = np.asarray(native.time)
    for name in names:
        assert _deviation(np.interp(t_native, t, res[name]), np.asarray(native[name])) < LIMIT, name


def test_tables_are_exact_at_the_nodes_and_linear_between_them(tmp_path: Path) -> None:
    fmu = _fmu(_compile("TableNodesTest"), tmp_path, "TableNodesTest")
    assert validate_fmu(str(fmu)) == []
    names = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    assert names["y2[4,3]"].causality == "parameter" and names["y3[4,3,2]"].causality == "parameter"
    outputs = ["v1", "v1e", "v2", "v2e", "v3", "v3e"]

    def at(p: tuple[float, float, float]) -> dict[str, float]:
        res = simulate_fmu(fmu, 1e-3, output_interval=1e-3, outputs=outputs,
                           start_values={"p1": p[0], "p2": p[1], "p3": p[2]})
        return {name: float(res[name][0]) for name in outputs}

    for i, a in enumerate(GRIDS[0]):
        for j, b in enumerate(GRIDS[1]):
            for k, c in enumerate(GRIDS[2]):
                got = at((a, b, c))
                assert got["v1"] == pytest.approx(TABLE1[i], abs=1e-12)
                assert got["v2"] == pytest.approx(TABLE2[i, j], abs=1e-12)
                assert got["v3"] == pytest.approx(TABLE3[i, j, k], abs=1e-12)
                assert got["v3e"] == pytest.approx(TABLE3[i, j, k], abs=1e-12)
    # Table values are FMU parameters, element by element.
    res = simulate_fmu(fmu, 1e-3, output_interval=1e-3, outputs=["v1", "v2"],
                       start_values={"p1": 1.0, "p2": 0.0, "y1[2]": 7.0, "y2[2,2]": -4.0})
    assert float(res["v1"][0]) == pytest.approx(7.0, abs=1e-12)
    assert float(res["v2"][0]) == pytest.approx(-4.0, abs=1e-12)
    rng = np.random.default_rng(7)
    inside = np.c_[rng.uniform(0, 4, 6), rng.uniform(-1, 2, 6), rng.uniform(10, 20, 6)]
    outside = np.array([[-1.0, -2.0, 5.0], [5.0, 3.0, 25.0], [2.0, -1.5, 22.0]])
    for p in np.vstack([inside, outside]):
        got = at(tuple(p))
        clamped = [float(v[0]) for v in _scipy_tables(p[None, :], clamp=True)]
        extrapolated = [float(v[0]) for v in _scipy_tables(p[None, :], clamp=False)]
        for name, ref in zip(["v1", "v2", "v3"], clamped):
            assert got[name] == pytest.approx(ref, abs=1e-12), (name, p)
        for name, ref in zip(["v1e", "v2e", "v3e"], extrapolated):
            assert got[name] == pytest.approx(ref, abs=1e-12), (name, p)


ARRAY_IO = """
model ArrayIO
  model Lag
    parameter Real T = 1;
    input Real u;
    Real y(start = 0, fixed = true);
  equation
    T*der(y) = u - y;
  end Lag;
  record Gain
    Real k;
  end Gain;
  input Real u[2];
  output Real y[2];
  output Real w[2];
  Lag lag[2](T = {0.5, 2});
  parameter Gain gains[2](k = {2, 0.5});
equation
  lag.u = u;
  y = {lag[1].y, lag[2].y};
  // gains[i].k with a loop index i makes rumoca 0.10.2 panic ("no entry found for key").
  w = {gains[1].k*lag[1].y, gains[2].k*lag[2].y};
end ArrayIO;
"""


def test_array_inputs_outputs_and_component_and_record_arrays_have_fmi_names(tmp_path: Path) -> None:
    fmu = build_fmu_from_dae(load_dae_source(ARRAY_IO, "ArrayIO"), tmp_path)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["u[1]"].causality == "input" and by_name["u[2]"].causality == "input"
    assert by_name["y[2]"].causality == "output"
    assert by_name["lag[2].T"].causality == "parameter" and by_name["gains[1].k"].causality == "parameter"
    res = simulate_fmu(fmu, 5.0, output_interval=0.05, inputs={"u[1]": 1.0, "u[2]": 3.0},
                       outputs=["y[1]", "y[2]", "lag[2].y", "w[1]", "w[2]"], rtol=RTOL)
    # Closed form: y_i = u_i (1 - exp(-t/T_i)).
    assert _deviation(res["y[1]"], 1.0 - np.exp(-res.time / 0.5)) < LIMIT
    assert _deviation(res["y[2]"], 3.0 * (1.0 - np.exp(-res.time / 2.0))) < LIMIT
    assert _deviation(res["lag[2].y"], 3.0 * (1.0 - np.exp(-res.time / 2.0))) < LIMIT
    assert _deviation(res["w[1]"], 2.0 * (1.0 - np.exp(-res.time / 0.5))) < LIMIT
    assert _deviation(res["w[2]"], 0.5 * 3.0 * (1.0 - np.exp(-res.time / 2.0))) < LIMIT


def _function_model(body: str, head: str = "  algorithm\n") -> str:
    return f"model R\n  function f\n    input Real x;\n    output Real y;\n{head}{body}  end f;\n  Real z;\nequation\n  z = f(time);\nend R;\n"


@pytest.mark.parametrize(
    "body, construct, line",
    [
        ("    y := 0;\n    while y < x loop\n      y := y + 1;\n    end while;\n", "`while` loop", 7),
        ("    y := 0;\n    for i in 1:3 loop\n      if i > x then\n        break;\n      end if;\n"
         "      y := y + i;\n    end for;\n", "`break` statement", 9),
        ("    y := x;\n    for i in 1:2 loop\n      y := y*x;\n    end for;\n    if y < 0 then\n      y := -y;\n"
         "      return;\n    end if;\n    y := 2*y;\n", "early `return`", 12),
    ],
    ids=["while", "break", "return"],
)
def test_refused_function_constructs_are_named_with_their_line(body: str, construct: str, line: int) -> None:
    with pytest.raises(UnsupportedModelError) as info:
        load_dae_source(_function_model(body), "R")
    message = str(info.value)
    assert construct in message and f"input.mo:{line}" in message and "function f" in message, message


FUNCTION_ASSERT = """
model FunctionAssert
  function SafeLog
    input Real x;
    output Real y;
  algorithm
    assert(x > 0, "SafeLog: x must be positive, got " + String(x, significantDigits=3));
    y := log(x);
  end SafeLog;
  Real x(start = 2, fixed = true);
  Real z;
equation
  der(x) = -1;
  z = SafeLog(x);
end FunctionAssert;
"""


def test_an_assert_inside_a_function_stops_the_fmu_with_its_message(tmp_path: Path) -> None:
    from kaplantools.fmu.errors import ModelAssertionError

    fmu = build_fmu_from_dae(load_dae_source(FUNCTION_ASSERT, "FunctionAssert"), tmp_path)
    res = simulate_fmu(fmu, 1.5, output_interval=0.01, outputs=["z"], rtol=RTOL)
    # x = 2 - t, z = log(x) while the assert holds.
    assert _deviation(res["z"], np.log(2.0 - res.time)) < LIMIT
    # x reaches 0 at t = 2.
    with pytest.raises(ModelAssertionError, match="SafeLog: x must be positive, got "):
        simulate_fmu(fmu, 3.0, output_interval=0.01, outputs=["z"], rtol=RTOL)


def test_external_functions_are_refused_with_their_line() -> None:
    source = _function_model("", head='  external "C" y = sin(x);\n')
    with pytest.raises(UnsupportedModelError, match=re.escape("external function f (input.mo:2)")):
        build_system(load_dae_source(source, "R"))


def test_a_rumoca_panic_becomes_a_build_error_naming_the_model() -> None:
    from kaplantools.fmu.errors import FmuBuildError

    # A record array indexed by a loop index makes rumoca 0.10.2 panic ("no entry found for key").
    source = """
model P
  record Gain
    Real k;
  end Gain;
  parameter Gain gains[2](k = {2, 0.5});
  Real w[2];
equation
  for i in 1:2 loop
    w[i] = gains[i].k*time;
  end for;
end P;
"""
    with pytest.raises(FmuBuildError, match="rumoca 0.10.2 failed internally while flattening P"):
        load_dae_source(source, "P")


def test_a_subscript_known_only_at_run_time_selects_the_element_or_gives_nan() -> None:
    import casadi as ca

    from kaplantools.fmu import arrays

    i = ca.SX.sym("i")
    f = ca.Function("f", [i], [arrays.select([10.0, 20.0, 30.0], i)])
    assert [float(f(k)) for k in (1, 2, 3)] == [10.0, 20.0, 30.0]
    assert all(math.isnan(float(f(k))) for k in (0, 4))

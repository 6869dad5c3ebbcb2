"""The reader of omc's printed values, on answers copied from omc 1.27 (getComponents, getComponentAnnotations,
simulate); needs no omc itself."""
from __future__ import annotations

import pytest

from kaplantools.omc.values import Expression, Name, OmcValueError, Record, parse_value


def test_array_dimensions_of_get_components_read_as_expressions() -> None:
    # getComponents(KaplanHydro.Data.HillChart): the last entry is the dimension list, printed as Modelica.
    answer = ('{{Real, y, "Gate opening nodes [1, per unit of the gate servo stroke], strictly increasing", '
              '"public", false, false, false, false, "parameter", "none", "unspecified", {:}}, '
              '{Real, kT, "Unit torque at (n11[i], b[j]) [1]", "public", false, false, false, false, '
              '"parameter", "none", "unspecified", {size(n11, 1), size(b, 1)}}, '
              '{Real, x, "", "public", false, false, false, false, "unspecified", "none", "unspecified", '
              '{n - 1, 2*n+1, -n, x[2, :]}}}')
    y, kt, x = parse_value(answer)
    assert y[:3] == [Name("Real"), Name("y"), "Gate opening nodes [1, per unit of the gate servo stroke], "
                                              "strictly increasing"]
    assert y[11] == [Expression(":")]
    assert kt[2] == "Unit torque at (n11[i], b[j]) [1]"
    assert kt[11] == [Record("size", (Name("n11"), 1)), Record("size", (Name("b"), 1))]
    assert x[11] == [Expression("n - 1"), Expression("2*n+1"), Expression("-n"), Expression("x[2, :]")]


def test_not_given_entries_and_negative_numbers_stay_as_before() -> None:
    placement = parse_value("Placement(true,-,-,-40.0,4.0,-20.0,24.0,-,-,-,-,-,-,-,)")
    assert placement.args[:7] == (True, None, None, -40.0, 4.0, -20.0, 24.0)
    assert parse_value("{-, -1, - }") == [None, -1, None]


def test_modifier_expressions_and_block_records() -> None:
    dialog = parse_value('{Dialog(group = "Friction", enable = not use_h and n > 1)}')[0]
    assert dialog["group"] == "Friction" and dialog["enable"] == Expression("not use_h and n > 1")
    record = parse_value('record SimulationResult\n    resultFile = "/tmp/a_res.mat",\n    timeTotal = 0.25\n'
                         'end SimulationResult;')
    assert record["resultFile"] == "/tmp/a_res.mat" and record["timeTotal"] == 0.25


@pytest.mark.parametrize("text", ['{Real, "open', "{1, 2", "{1 2}", "?"])
def test_text_that_is_no_omc_value_is_refused(text: str) -> None:
    with pytest.raises(OmcValueError):
        parse_value(text)

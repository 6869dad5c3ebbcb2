"""OpenModelica loads the whole library without a warning, checks every model and block, instantiates every example.

The classes come from kaplantools.library (package.order), so a new class is checked without editing this file.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from fmu_support import compared_variables
from kaplantools.library import example_models
from kaplantools.omc.checks import LibraryCheck, check_library, checked_classes, harness_source
from kaplantools.omc.messages import parse_messages, problems
from kaplantools.paths import LIBRARY_DIR

CLASSES = [c.name for c in checked_classes(LIBRARY_DIR)]
EXAMPLES = example_models(LIBRARY_DIR)


@pytest.fixture(scope="session")
def library_check(omc_path: Path, tmp_path_factory: pytest.TempPathFactory) -> LibraryCheck:
    return check_library(tmp_path_factory.mktemp("omc_check"), omc=omc_path)


def test_the_library_loads_without_errors_or_warnings(library_check: LibraryCheck) -> None:
    assert library_check.loaded
    assert problems(list(library_check.load_messages)) == []


@pytest.mark.parametrize("name", CLASSES)
def test_check_model_passes_without_warnings(library_check: LibraryCheck, name: str) -> None:
    result = library_check.checks[name]
    assert result.passed, "\n".join(map(str, result.problems)) or result.summary
    # checkModel's own count: a balanced model has as many equations as variables.
    counts = result.equations_and_variables
    assert counts is not None and counts[0] == counts[1] > 0 or name == "KaplanHydro.Environment", result.summary


def test_components_with_an_outer_environment_are_checked_inside_a_harness(library_check: LibraryCheck) -> None:
    # Dam reads rho and g through `outer KaplanHydro.Environment environment` (Dam.mo): on its own omc
    # warns, with the Environment's missingInnerMessage; inside the harness it is clean.
    dam = library_check.checks["KaplanHydro.Components.Dam"]
    assert dam.needs_inner
    assert any("is defined. A default one" in m.text for m in dam.messages)
    assert dam.harness_summary and "completed successfully" in dam.harness_summary
    assert dam.problems == []


@pytest.mark.parametrize("name", EXAMPLES)
def test_instantiate_model_gives_the_flat_example(library_check: LibraryCheck, name: str) -> None:
    flat, messages = library_check.instantiations[name]
    assert problems(list(messages)) == []
    # omc's flat model: the functions the example calls (flattened in front of it), then the example's class.
    definitions = re.findall(r"^(\w+) ([\w.]+)\b.*?^end \2;$", flat, re.MULTILINE | re.DOTALL)
    assert definitions and definitions[-1] == ("class", name), [d for d in definitions]
    assert flat.rstrip().endswith(f"end {name};")
    # (the library's functions, and the run-of-river dispatcher's, which live beside their blocks in Control.RunOfRiver)
    assert all(kind == "function" and fn.startswith(("KaplanHydro.Functions.", "KaplanHydro.Control.RunOfRiver."))
               for kind, fn in definitions[:-1])
    # The example's own key variables (those its FMU and omc runs are compared on) are declared in it,
    # and with a dam (Dam.mo reads g through its outer environment) the inner environment's g.
    body = flat[flat.index(f"class {name}"):]
    for variable in compared_variables(name):
        assert re.search(rf"^  (?:\w+ )*\w[\w.]*(\[[^]]*\])? {re.escape(variable.split('[')[0])}\b", body, re.MULTILINE), variable
    if re.search(r"^  (?:\w+ )*Real dam\.h\b", body, re.MULTILINE):
        assert re.search(r"^  (?:\w+ )*Real environment\.g\b", body, re.MULTILINE), "the dam's outer environment"


def test_message_parser_keeps_the_unit_explanation_with_its_warning() -> None:
    # Text in the layout omc printed for the unit inconsistency fixed in KaplanTurbine.mo.
    text = ("[/x/KaplanTurbine.mo:69:3-69:22:writable] Warning: The following equation is INCONSISTENT due to "
            "specified unit information: M_in = k_runner * p_m\nWarning: The units of following sub-expressions "
            "need to be equal:\n- sub-expression \"k_runner * p_m\" has unit \"N\"\n"
            "[/x/Dam.mo:3:3-3:94:writable] Notification: a note\nError: Failed\n")
    messages = parse_messages(text)
    assert [m.kind for m in messages] == ["Warning", "Notification", "Error"]
    assert "has unit \"N\"" in messages[0].text and messages[0].where.endswith("69:22:writable")
    assert [m.kind for m in problems(messages)] == ["Warning", "Error"]


def test_harness_declares_the_inner_environment_once_per_class() -> None:
    source = harness_source(["KaplanHydro.Components.Dam", "KaplanHydro.Components.Penstock"])
    assert source.count("inner KaplanHydro.Environment environment;") == 2
    assert "KaplanHydro.Components.Dam component;" in source

"""modelDescription.xml (FMI 2.0, Model Exchange and Co-Simulation) for a layout."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import datetime, timezone

from .layout import FmuLayout, ScalarVariable

LOG_CATEGORIES = {
    "logStatusError": "Errors of the FMI interface",
    "logAssert": "Failed Modelica assertions (error level) and assertion warnings",
    "logStatistics": "Co-Simulation integrator: switches between the methods and, at fmi2Terminate, step and evaluation counts",
    "logAll": "All messages",
}

#: Co-Simulation option after the model's variables (wrapper.c VR_CS_INTEGRATOR = N_VALUES).
CS_INTEGRATOR_NAME = "_cs_integrator"
CS_INTEGRATOR_DESCRIPTION = ("Co-Simulation integrator: 0 automatic (explicit Dormand-Prince 5(4), RODAS3 once "
                             "the model is found stiff), 1 explicit only, 2 implicit RODAS3 only (band linear algebra where the "
                             "Jacobian is banded), 3 implicit RODAS3 with dense linear algebra; unused in Model Exchange")


def _fmt(value: float, ftype: str) -> str:
    if ftype == "Integer":
        return str(int(round(value)))
    if ftype == "Boolean":
        return "true" if value else "false"
    return repr(float(value))


def model_description_xml(layout: FmuLayout, model_identifier: str, guid: str, description: str = "",
                          experiment: dict[str, float] | None = None,
                          dependencies: dict[int, list[int]] | None = None) -> str:
    """``dependencies``: value reference of each output and derivative -> the states and inputs it depends on."""
    root = ET.Element(
        "fmiModelDescription",
        {
            "fmiVersion": "2.0",
            "modelName": layout.model_name,
            "guid": guid,
            "description": description,
            "generationTool": "kaplantools.fmu",
            "generationDateAndTime": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "variableNamingConvention": "structured",
            "numberOfEventIndicators": str(layout.n_event_indicators),
        },
    )
    ET.SubElement(
        root,
        "ModelExchange",
        {
            "modelIdentifier": model_identifier,
            "needsExecutionTool": "false",
            "completedIntegratorStepNotNeeded": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "true",
            "canGetAndSetFMUstate": "false",
            "canSerializeFMUstate": "false",
            "providesDirectionalDerivative": "true",
        },
    )
    # Co-Simulation: the same binary integrates the model itself (adaptive
    # Dormand-Prince 5(4) or RODAS3, wrapper.c), so any communication step size works.
    ET.SubElement(
        root,
        "CoSimulation",
        {
            "modelIdentifier": model_identifier,
            "needsExecutionTool": "false",
            "canHandleVariableCommunicationStepSize": "true",
            "canInterpolateInputs": "false",
            "maxOutputDerivativeOrder": "0",
            "canRunAsynchronuously": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "true",
            "canGetAndSetFMUstate": "false",
            "canSerializeFMUstate": "false",
            "providesDirectionalDerivative": "true",
        },
    )
    units = sorted({v.unit for v in layout.variables if v.unit})
    if units:
        unit_defs = ET.SubElement(root, "UnitDefinitions")
        for unit in units:
            ET.SubElement(unit_defs, "Unit", {"name": unit})
    cats = ET.SubElement(root, "LogCategories")
    for name, desc in LOG_CATEGORIES.items():
        ET.SubElement(cats, "Category", {"name": name, "description": desc})
    if experiment:
        keys = {"StartTime": "startTime", "StopTime": "stopTime", "Tolerance": "tolerance", "Interval": "stepSize"}
        ET.SubElement(root, "DefaultExperiment", {keys[k]: repr(float(v)) for k, v in experiment.items() if k in keys})
    model_vars = ET.SubElement(root, "ModelVariables")
    index_of: dict[int, int] = {}
    for position, var in enumerate([*layout.variables, cs_integrator_variable(layout)], start=1):
        index_of[var.vr] = position
        model_vars.append(_scalar_variable(var, index_of))

    def unknown(parent: ET.Element, v: ScalarVariable) -> None:
        attrs = {"index": str(index_of[v.vr])}
        if dependencies is not None and v.vr in dependencies:
            attrs["dependencies"] = " ".join(str(index_of[k]) for k in sorted(dependencies[v.vr], key=index_of.get))
        ET.SubElement(parent, "Unknown", attrs)

    structure = ET.SubElement(root, "ModelStructure")
    outputs = [v for v in layout.variables if v.causality == "output"]
    if outputs:
        out_el = ET.SubElement(structure, "Outputs")
        for v in outputs:
            unknown(out_el, v)
    derivatives = [v for v in layout.variables if v.derivative_of is not None]
    if derivatives:
        der_el = ET.SubElement(structure, "Derivatives")
        for v in derivatives:
            unknown(der_el, v)
    initial = sorted(
        {index_of[v.vr] for v in outputs if v.initial in ("approx", "calculated")}
        | {index_of[v.vr] for v in layout.variables if v.causality == "calculatedParameter"}
        | {index_of[v.vr] for v in derivatives}
    )
    if initial:
        init_el = ET.SubElement(structure, "InitialUnknowns")
        for i in initial:
            ET.SubElement(init_el, "Unknown", {"index": str(i)})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def cs_integrator_variable(layout: FmuLayout) -> ScalarVariable:
    return ScalarVariable(layout.n_values, CS_INTEGRATOR_NAME, "Integer", "parameter", "fixed", "exact", 0.0,
                          None, CS_INTEGRATOR_DESCRIPTION)


def _scalar_variable(var: ScalarVariable, index_of: dict[int, int]) -> ET.Element:
    attrs = {"name": var.name, "valueReference": str(var.vr)}
    if var.description:
        attrs["description"] = var.description
    attrs["causality"] = var.causality
    attrs["variability"] = var.variability
    if var.initial is not None:
        attrs["initial"] = var.initial
    el = ET.Element("ScalarVariable", attrs)
    type_attrs: dict[str, str] = {}
    if var.type == "Real":
        if var.unit:
            type_attrs["unit"] = var.unit
        if var.derivative_of is not None:
            type_attrs["derivative"] = str(index_of[var.derivative_of])
    if var.start is not None:
        type_attrs["start"] = _fmt(var.start, var.type)
    ET.SubElement(el, var.type, type_attrs)
    return el

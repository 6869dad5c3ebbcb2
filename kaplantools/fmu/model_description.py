"""modelDescription.xml (FMI 2.0, Model Exchange and Co-Simulation) for a layout."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import datetime, timezone

from .layout import FmuLayout, ScalarVariable

LOG_CATEGORIES = {
    "logStatusError": "Errors of the FMI interface",
    "logAssert": "Failed Modelica assertions (error level) and assertion warnings",
    "logAll": "All messages",
}


def _fmt(value: float, ftype: str) -> str:
    if ftype == "Integer":
        return str(int(round(value)))
    if ftype == "Boolean":
        return "true" if value else "false"
    return repr(float(value))


def model_description_xml(layout: FmuLayout, model_identifier: str, guid: str, description: str = "",
                          experiment: dict[str, float] | None = None) -> str:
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
            "providesDirectionalDerivative": "false",
        },
    )
    # Co-Simulation: the same binary integrates the model itself (adaptive
    # Dormand-Prince 5(4), wrapper.c), so any communication step size works.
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
            "providesDirectionalDerivative": "false",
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
    for position, var in enumerate(layout.variables, start=1):
        index_of[var.vr] = position
        model_vars.append(_scalar_variable(var, index_of))
    structure = ET.SubElement(root, "ModelStructure")
    outputs = [v for v in layout.variables if v.causality == "output"]
    if outputs:
        out_el = ET.SubElement(structure, "Outputs")
        for v in outputs:
            ET.SubElement(out_el, "Unknown", {"index": str(index_of[v.vr])})
    derivatives = [v for v in layout.variables if v.derivative_of is not None]
    if derivatives:
        der_el = ET.SubElement(structure, "Derivatives")
        for v in derivatives:
            ET.SubElement(der_el, "Unknown", {"index": str(index_of[v.vr])})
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

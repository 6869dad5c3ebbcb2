"""Which tool built an FMU, read from its modelDescription.xml (generationTool)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

#: generationTool of the FMUs this package builds (model_description.py).
PROJECT_GENERATION_TOOL = "kaplantools.fmu"


def generation_tool(fmu: Path) -> str:
    """The FMU's generationTool attribute ("" when it has none)."""
    with zipfile.ZipFile(fmu) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    return root.get("generationTool", "")


def built_with(fmu: Path) -> str:
    """'omc' for OpenModelica's FMUs, 'rumoca' for the project route's, else 'unknown'."""
    tool = generation_tool(fmu)
    if tool.startswith("OpenModelica"):
        return "omc"
    if tool == PROJECT_GENERATION_TOOL:
        return "rumoca"
    return "unknown"


def describe(fmu: Path) -> str:
    """A phrase for reports: who built the FMU."""
    tool = built_with(fmu)
    if tool == "omc":
        return f"exported by OpenModelica ({generation_tool(fmu)}, buildModelFMU)"
    if tool == "rumoca":
        return "built by the project's route (rumoca 0.10.2 + CasADi, kaplantools.fmu)"
    return f"built by {generation_tool(fmu) or 'an unknown tool'}"

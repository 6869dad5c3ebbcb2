"""Load the library in omc, check every non-partial model and block, instantiate every example.

A component with an ``outer environment`` cannot be instantiated on its own (omc warns that a
top-level outer needs an inner); it is checked a second time inside a generated harness that
declares the ``inner`` Environment, as a user would place it.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from ..library import ModelicaClass, library_classes
from ..paths import LIBRARY_DIR, LIBRARY_PACKAGE
from .messages import OmcMessage, parse_messages, problems
from .runner import run_script
from .values import parse_value

HARNESS_PACKAGE = "KaplanHydroCheckHarness"
_TOP_LEVEL_OUTER = ("top-level outer element", "inner declaration for outer component")


@dataclass(frozen=True)
class CheckResult:
    """checkModel of one class: omc's summary, its messages, and the harness check when one was needed."""

    name: str
    summary: str
    messages: tuple[OmcMessage, ...]
    harness_summary: str | None = None
    harness_messages: tuple[OmcMessage, ...] = ()

    @property
    def needs_inner(self) -> bool:
        """All the class's complaints on its own are about the missing inner environment."""
        found = problems(list(self.messages))
        return bool(found) and all(any(s in m.text for s in _TOP_LEVEL_OUTER) for m in found)

    @property
    def passed(self) -> bool:
        return self.problems == [] and _completed(self.harness_summary if self.needs_inner else self.summary)

    @property
    def problems(self) -> list[OmcMessage]:
        """Errors and warnings that count: those of the harness check for a class that needs the inner."""
        return problems(list(self.harness_messages if self.needs_inner else self.messages))

    @property
    def equations_and_variables(self) -> tuple[int, int] | None:
        """checkModel's count of the class itself.

        Also for a class that needs the inner: omc's own check of it completes with a default inner and
        counts the class's top-level inputs as known, as the balance rule of Modelica 3 (section 4.7) does;
        inside the harness the instance's unconnected inputs are unknowns without equations (one missing
        equation per input, e.g. 21 of 23 for HillChartKaplanTurbine's y_in and b_in). The harness's count
        is the fallback when the own check did not get as far as counting.
        """
        for text in (self.summary, self.harness_summary if self.needs_inner else None):
            m = re.search(r"has (\d+) equation\(s\) and (\d+) variable\(s\)", text or "")
            if m:
                return int(m.group(1)), int(m.group(2))
        return None


@dataclass(frozen=True)
class LibraryCheck:
    loaded: bool
    load_messages: tuple[OmcMessage, ...]
    checks: dict[str, CheckResult]
    instantiations: dict[str, tuple[str, tuple[OmcMessage, ...]]]  # example -> (flat model, messages)


def checked_classes(package_dir: Path = LIBRARY_DIR) -> list[ModelicaClass]:
    """Every non-partial model and block of the library (what checkModel applies to)."""
    return [c for c in library_classes(package_dir) if c.simulatable_kind]


def harness_name(name: str) -> str:
    return f"{HARNESS_PACKAGE}.{name.replace('.', '_')}"


def harness_source(names: Sequence[str]) -> str:
    """A package with one model per class: the inner Environment and one instance of the class."""
    models = "\n".join(
        f"  model {name.replace('.', '_')}\n"
        f"    inner KaplanHydro.Environment environment;\n"
        f"    {name} component;\n"
        f"  end {name.replace('.', '_')};"
        for name in names
    )
    return f"package {HARNESS_PACKAGE}\n{models}\nend {HARNESS_PACKAGE};\n"


def check_library(workdir: Path, package_dir: Path = LIBRARY_DIR, library: Path = LIBRARY_PACKAGE,
                  examples: Sequence[str] | None = None, omc: Path | None = None) -> LibraryCheck:
    """One omc run: load, checkModel of every class (and its harness), instantiateModel of every example."""
    from ..library import example_models

    classes = [c.name for c in checked_classes(package_dir)]
    examples = list(examples) if examples is not None else example_models(package_dir)
    harnessed = [c for c in classes if c not in examples and c != "KaplanHydro.Environment"]
    statements: list[tuple[str, str]] = []
    for name in classes:
        statements.append((f"check:{name}", f"checkModel({name})"))
    if harnessed:
        (Path(workdir) / "harness.mo").parent.mkdir(parents=True, exist_ok=True)
        (Path(workdir) / "harness.mo").write_text(harness_source(harnessed))
        statements.append(("harness", f'loadFile("{(Path(workdir) / "harness.mo").resolve().as_posix()}")'))
        for name in harnessed:
            statements.append((f"harness:{name}", f"checkModel({harness_name(name)})"))
    for name in examples:
        statements.append((f"instantiate:{name}", f"instantiateModel({name})"))
    replies = run_script(statements, workdir, library, omc=omc)
    load = replies["loadFile"]
    checks = {}
    for name in classes:
        reply = replies[f"check:{name}"]
        harness = replies.get(f"harness:{name}")
        checks[name] = CheckResult(
            name, _string(reply.value), tuple(parse_messages(reply.messages)),
            _string(harness.value) if harness else None,
            tuple(parse_messages(harness.messages)) if harness else (),
        )
    instantiations = {}
    for name in examples:
        reply = replies[f"instantiate:{name}"]
        instantiations[name] = (_string(reply.value), tuple(parse_messages(reply.messages)))
    return LibraryCheck(parse_value(load.value) is True, tuple(parse_messages(load.messages)), checks, instantiations)


def _string(value: str) -> str:
    parsed = parse_value(value)
    return parsed if isinstance(parsed, str) else ""


def _completed(summary: str | None) -> bool:
    return bool(summary) and "completed successfully" in summary

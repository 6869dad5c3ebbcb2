"""Static checks of the library's files: the conventions OMEdit and omc users rely on.

Expected: one class per file whose `within` clause matches its folder, a complete
package.order in every package, documentation on every class, an icon on every
component and block, parameters grouped for the parameter dialog, and an
experiment annotation on every example.
"""
from __future__ import annotations

import re

import pytest

from kaplantools.library import ModelicaClass, experiment_annotation, library_classes
from kaplantools.paths import LIBRARY_DIR

CLASSES = library_classes()
FILES = [c for c in CLASSES]


def _text(cls: ModelicaClass) -> str:
    return cls.path.read_text(encoding="utf-8")


def _parameter_declarations(text: str) -> list[str]:
    """Every `parameter ...;` declaration, ending at the first semicolon outside a string."""
    declarations = []
    for start in (m.start() for m in re.finditer(r"^\s*parameter\b", text, flags=re.MULTILINE)):
        in_string, i = False, start
        while i < len(text):
            char = text[i]
            if char == "\\" and in_string:
                i += 2
                continue
            if char == '"':
                in_string = not in_string
            elif char == ";" and not in_string:
                break
            i += 1
        declarations.append(text[start:i + 1])
    return declarations


def test_every_package_order_lists_exactly_the_package_contents() -> None:
    for order in LIBRARY_DIR.rglob("package.order"):
        folder = order.parent
        listed = order.read_text(encoding="utf-8").split()
        present = {p.stem for p in folder.glob("*.mo") if p.name != "package.mo"}
        present |= {p.name for p in folder.iterdir() if p.is_dir() and (p / "package.mo").is_file()}
        assert sorted(listed) == sorted(present), folder
        assert len(listed) == len(set(listed)), folder
    for package in LIBRARY_DIR.rglob("package.mo"):
        assert (package.parent / "package.order").is_file(), package


@pytest.mark.parametrize("cls", FILES, ids=lambda c: c.name)
def test_within_clause_and_single_class_per_file(cls: ModelicaClass) -> None:
    text = _text(cls)
    enclosing = cls.name.rsplit(".", 1)[0] if "." in cls.name else ""
    assert re.match(rf"\s*within {re.escape(enclosing)};" if enclosing else r"\s*within;", text), cls.path
    short = cls.name.rsplit(".", 1)[-1]
    ends = re.findall(r"^end (\w+);", text, flags=re.MULTILINE)
    if re.search(rf"\b{short}\s*=", text.split("annotation", 1)[0]):
        assert ends == [], f"{cls.path}: a short class definition holds no other class"
    else:
        assert ends == [short], f"{cls.path}: expected exactly one class {short}, found ends {ends}"


@pytest.mark.parametrize("cls", FILES, ids=lambda c: c.name)
def test_every_class_is_documented(cls: ModelicaClass) -> None:
    assert "Documentation(info=" in _text(cls), cls.name


_ALIAS = re.compile(r"^\s*within [\w.]+;\s*(?:model|block)\s+(?P<short>\w+)\s*=\s*(?P<target>[\w.]+)", re.MULTILINE)


def _obsolete_alias_target(cls: ModelicaClass) -> str | None:
    """The class an obsolete short-class alias (kept at a moved class's old path) names, else None."""
    text = _text(cls)
    match = _ALIAS.match(text)
    return match.group("target") if match and "obsolete=" in text else None


ALIASES = [c for c in CLASSES if _obsolete_alias_target(c) is not None]


def test_moved_classes_keep_obsolete_aliases_at_their_old_paths() -> None:
    names = {c.name for c in CLASSES}
    moved = {"Dam", "Penstock", "WaterSource", "Tailwater", "WicketGate", "KaplanTurbine", "TurbineInertia",
             "GeneratorLoad"}
    assert {c.name for c in ALIASES} >= {f"KaplanHydro.Components.{n}" for n in moved}
    for alias in ALIASES:
        target = _obsolete_alias_target(alias)
        assert target in names and target.rsplit(".", 1)[-1] == alias.name.rsplit(".", 1)[-1], alias.name


# An obsolete alias is a short class definition: it inherits the icon and the parameter dialog
# of the class it names (a short class definition is an extends), and declares nothing itself.
@pytest.mark.parametrize("cls", [c for c in CLASSES if c.simulatable_kind and ".Examples." not in c.name
                                 and c not in ALIASES], ids=lambda c: c.name)
def test_every_component_and_block_has_an_icon_and_grouped_parameters(cls: ModelicaClass) -> None:
    text = _text(cls)
    assert "Icon(" in text, cls.name
    for declaration in _parameter_declarations(text):
        assert "Dialog(" in declaration, f"{cls.name}: parameter without Dialog group: {declaration.strip()[:80]}"


@pytest.mark.parametrize("cls", [c for c in CLASSES if c.simulatable_kind and ".Examples." in c.name],
                         ids=lambda c: c.name)
def test_every_example_has_stop_time_and_tolerance(cls: ModelicaClass) -> None:
    experiment = experiment_annotation(cls.name)
    assert experiment.get("StopTime", 0) > 0 and 0 < experiment.get("Tolerance", 0) <= 1e-4, cls.name


def test_library_declares_its_version() -> None:
    assert re.search(r'version\s*=\s*"\d+\.\d+\.\d+"', (LIBRARY_DIR / "package.mo").read_text(encoding="utf-8"))


def test_no_physical_constant_is_repeated_outside_the_environment() -> None:
    # g, rho and p_atm live in the inner Environment: no other class declares them or
    # writes their values (9.8 or 9.81, 1e5 or 100000) as literals.
    for cls in CLASSES:
        if cls.name == "KaplanHydro.Environment":
            continue
        code = re.sub(r'Documentation\(info=".*?"\)', "", _text(cls), flags=re.DOTALL)
        code = re.sub(r"nominal=[-+0-9.eE]+", "", code)  # scaling hints of the unit types are not constants
        assert not re.search(r"\b9\.81?\b|\b1e5\b|\b100000\b", code), cls.name
        for declaration in _parameter_declarations(code):
            assert not re.search(r"\b(g|rho|p_atm)\s*(=|\(|\")", declaration), f"{cls.name}: {declaration.strip()}"

"""Exceptions raised by the FMU build route and the FMU simulation helper."""
from __future__ import annotations


class FmuBuildError(RuntimeError):
    """An FMU could not be built (compiler failure, missing tool, bad model)."""


class UnsupportedModelError(FmuBuildError):
    """The model uses a construct the symbolic FMU route does not translate."""


class StructuralError(FmuBuildError):
    """The equation system is unbalanced or structurally singular."""


class FmuSimulationError(RuntimeError):
    """An FMU simulation failed for a reason other than a model assertion."""


class UnknownVariableError(FmuSimulationError, KeyError):
    """A requested variable does not exist in the FMU's model description."""

    def __str__(self) -> str:
        # KeyError would otherwise wrap the message in quotes.
        return str(self.args[0]) if self.args else ""


class ModelAssertionError(FmuSimulationError):
    """A Modelica ``assert`` failed inside the FMU; the message is the model's."""

    def __init__(self, message: str, model: str = "", time: float | None = None) -> None:
        super().__init__(message)
        self.assert_message = message
        self.model = model
        self.time = time

"""Modelica-like text of DAE expression nodes, for error messages that name an equation."""
from __future__ import annotations

from .dae import FlatDae

_INFIX = {
    "add": (" + ", 1), "subtract": (" - ", 1), "multiply": ("*", 2), "divide": ("/", 2), "power": ("^", 3),
    "greater": (" > ", 0), "greater_equal": (" >= ", 0), "less": (" < ", 0), "less_equal": (" <= ", 0),
    "equal": (" == ", 0), "not_equal": (" <> ", 0), "and": (" and ", -1), "or": (" or ", -2),
}


def render_node(dae: FlatDae, node: int) -> str:
    return _render(dae, node)[0]


def render_equation(dae: FlatDae, residual: int) -> str:
    """``lhs = rhs`` for a residual ``lhs - rhs`` (how rumoca stores ``lhs = rhs``)."""
    (kind, body), = dae.nodes[residual].items()
    if kind == "binary" and body["operator"] == "subtract":
        return f"{render_node(dae, body['lhs'])} = {render_node(dae, body['rhs'])}"
    return f"{render_node(dae, residual)} = 0"


def _render(dae: FlatDae, node: int) -> tuple[str, int]:
    """Text and binding strength (higher binds tighter) of a node."""
    (kind, body), = dae.nodes[node].items()
    if kind == "literal":
        (ltype, value), = body.items()
        if ltype == "string":
            return f'"{value}"', 9
        if ltype == "boolean":
            return ("true" if value else "false"), 9
        return (f"{value:g}" if isinstance(value, float) else str(value)), 9
    if kind == "coordinate":
        if body == "time":
            return "time", 9
        (role, index), = body.items()
        name = dae.variables[index].name
        return (f"der({name})" if role == "derivative" else name), 9
    if kind == "binary":
        symbol, strength = _INFIX.get(body["operator"], (f" {body['operator']} ", 0))
        lhs, ls = _render(dae, body["lhs"])
        rhs, rs = _render(dae, body["rhs"])
        if ls < strength:
            lhs = f"({lhs})"
        # Left-associative: an equally strong right operand of - or / needs brackets.
        if rs < strength or (rs == strength and body["operator"] in ("subtract", "divide", "power")):
            rhs = f"({rhs})"
        return f"{lhs}{symbol}{rhs}", strength
    if kind == "unary":
        operand, s = _render(dae, body["operand"])
        if body["operator"] == "not":
            return f"not {operand}", 8
        prefix = "" if body["operator"] == "plus" else "-"
        return (f"{prefix}({operand})" if s < 3 else f"{prefix}{operand}"), 4
    if kind == "builtin":
        args = ", ".join(_render(dae, i)[0] for i in dae.operands_of(node))
        name = "noEvent" if body["builtin"] == "no_event" else body["builtin"]
        return f"{name}({args})", 9
    if kind == "conditional":
        ops = [_render(dae, i)[0] for i in dae.operands_of(node)]
        text = f"if {ops[0]} then {ops[1]}"
        for k in range(2, len(ops) - 1, 2):
            text += f" elseif {ops[k]} then {ops[k + 1]}"
        return f"({text} else {ops[-1]})", 9
    return f"<{kind}>", 9

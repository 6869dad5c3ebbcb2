"""Read the values omc prints for scripting calls: strings, numbers, booleans, {arrays}, (tuples),
records such as ``Placement(true,-,-,...)`` or ``record SimulationResult ... end SimulationResult;``.

``-`` and empty list entries (omc's "not given") read as None; bare names (``FillPattern.Solid``) as Name.
Modelica expressions omc prints unevaluated, such as getComponents' array dimensions (``{:}``,
``{size(y, 1), n - 1}``) or a Dialog's ``enable = not use_h``, read as Expression with their source text.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any


class OmcValueError(ValueError):
    """Text that is not an omc value."""


@dataclass(frozen=True)
class Name:
    """A bare (possibly dotted) name, e.g. an enumeration literal or a class name."""

    text: str


@dataclass(frozen=True)
class Expression:
    """An unevaluated Modelica expression as omc printed it, e.g. the dimension ``:`` or ``n - 1``."""

    text: str


@dataclass(frozen=True)
class Record:
    """``Name(arg, ..., key=value)`` or ``record Name key = value, ... end Name;``."""

    name: str
    args: tuple[Any, ...] = ()
    named: dict[str, Any] = field(default_factory=dict)

    def __getitem__(self, key: str) -> Any:
        return self.named[key]


_TOKEN = re.compile(r"""
    \s*(?:
      (?P<string>"(?:[^"\\]|\\.)*")
    | (?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.]))
    | (?P<name>\$?[A-Za-z_][\w]*(?:\.[A-Za-z_$][\w]*)*)
    | (?P<op><=|>=|==|<>|\.[*/^+-]|[:+*/^<>\[\]])
    | (?P<punct>[{}(),=;-])
    )""", re.VERBOSE | re.DOTALL)

# Tokens that end a value: list, tuple and record separators and the end of a block record.
_ENDS = (",", "}", ")", ";", "end", "")


def _tokens(text: str) -> list[tuple[str, str, int, int]]:
    """(kind, text, start, end) of every token; the offsets let an Expression keep its source text."""
    out, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise OmcValueError(f"cannot read omc output at {text[pos:pos + 60]!r}")
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind), m.end(kind)))
        pos = m.end()
    return out


def parse_value(text: str) -> Any:
    """The Python value of one printed omc value."""
    parser = _Parser(_tokens(text), text.rstrip())
    value = parser.value()
    if parser.pos != len(parser.toks):
        raise OmcValueError(f"unexpected {parser.toks[parser.pos][1]!r} after a complete value in {text[:80]!r}")
    return value


def unescape(literal: str) -> str:
    return re.sub(r"\\(.)", lambda m: {"n": "\n", "t": "\t"}.get(m.group(1), m.group(1)), literal[1:-1])


class _Parser:
    def __init__(self, toks: list[tuple[str, str, int, int]], source: str) -> None:
        self.toks = toks
        self.source = source
        self.pos = 0

    def peek(self, ahead: int = 0) -> tuple[str, str]:
        i = self.pos + ahead
        return self.toks[i][:2] if i < len(self.toks) else ("eof", "")

    def take(self, text: str | None = None) -> tuple[str, str]:
        tok = self.peek()
        if text is not None and tok[1] != text:
            raise OmcValueError(f"expected {text!r}, found {tok[1]!r}")
        self.pos += 1
        return tok

    def value(self) -> Any:
        start = self.pos
        kind, text = self.peek()
        # ``:``, a unary operator or ``not``: an expression from its first token.
        if kind == "op" or text == "not" or (text == "-" and self.peek(1)[1] not in _ENDS):
            return self.expression(start)
        primary = self.primary()
        if self.continues():
            return self.expression(start)
        return primary

    def continues(self) -> bool:
        """Whether the token after a complete primary carries on an expression (``n - 1``, ``a and b``)."""
        kind, text = self.peek()
        if kind == "eof" or text in _ENDS or text == "=":
            return False
        return kind in ("op", "name") or text == "-" or (kind == "number" and text[0] in "+-")

    def expression(self, start: int) -> Expression:
        """Every token up to the next separator outside brackets, as source text."""
        depth = 0
        while self.pos < len(self.toks):
            text = self.peek()[1]
            if depth == 0 and (text in _ENDS or text == "="):
                break
            if text in ("(", "{", "["):
                depth += 1
            elif text in (")", "}", "]"):
                depth -= 1
            self.pos += 1
        if self.pos == start:
            raise OmcValueError(f"expected an expression, found {self.peek()[1]!r}")
        return Expression(self.source[self.toks[start][2]:self.toks[self.pos - 1][3]])

    def primary(self) -> Any:
        kind, text = self.peek()
        if kind == "string":
            self.take()
            return unescape(text)
        if kind == "number":
            self.take()
            return float(text) if any(c in text for c in ".eE") else int(text)
        if text == "-" or text in (",", "}", ")"):
            if text == "-":
                self.take()
            return None
        if text in ("{", "("):
            close = "}" if text == "{" else ")"
            self.take()
            items, named = self.sequence(close)
            # In a list, ``Evaluate=true`` is one entry (an annotation modifier): keep it in place.
            items = [*items, *(Record(key, (value,)) for key, value in named.items())]
            return list(items) if close == "}" else tuple(items)
        if kind == "name":
            self.take()
            if text == "record":
                return self.block_record()
            if text in ("true", "false"):
                return text == "true"
            if self.peek()[1] == "(":
                self.take()
                args, named = self.sequence(")")
                return Record(text, tuple(args), named)
            return Name(text)
        raise OmcValueError(f"unexpected {text!r}")

    def sequence(self, close: str) -> tuple[list[Any], dict[str, Any]]:
        args: list[Any] = []
        named: dict[str, Any] = {}
        if self.peek()[1] == close:
            self.take()
            return args, named
        while True:
            kind, text = self.peek()
            if kind == "name" and self.peek(1)[1] == "=":
                self.pos += 2
                named[text] = self.value()
            else:
                args.append(self.value())
            sep = self.take()[1]
            if sep == close:
                return args, named
            if sep != ",":
                raise OmcValueError(f"expected ',' or {close!r}, found {sep!r}")

    def block_record(self) -> Record:
        name = self.take()[1]
        named: dict[str, Any] = {}
        while self.peek()[1] != "end":
            key = self.take()[1]
            self.take("=")
            named[key] = self.value()
            if self.peek()[1] == ",":
                self.take()
        self.take("end")
        self.take(name)
        if self.peek()[1] == ";":
            self.take()
        return Record(name, (), named)

"""Modelica source scanning: strings, comments and balanced brackets, without a parser."""
from __future__ import annotations

import re

_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)


def string_end(text: str, start: int) -> int:
    """Index just past the string literal whose opening quote is at ``start``."""
    i = start + 1
    while i < len(text):
        if text[i] == "\\":
            i += 2
            continue
        if text[i] == '"':
            return i + 1
        i += 1
    raise ValueError(f"unterminated string literal at offset {start}")


def strip_comments(text: str) -> str:
    """The text with comments blanked (string literals are kept intact)."""
    out, i = [], 0
    while i < len(text):
        if text[i] == '"':
            j = string_end(text, i)
            out.append(text[i:j])
            i = j
            continue
        m = _COMMENT.match(text, i)
        if m:
            out.append(" " * (m.end() - m.start()))
            i = m.end()
            continue
        out.append(text[i])
        i += 1
    return "".join(out)


def matching(text: str, start: int) -> int:
    """Index just past the bracket that closes the one at ``start`` (strings skipped)."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    stack = [pairs[text[start]]]
    i = start + 1
    while i < len(text):
        c = text[i]
        if c == '"':
            i = string_end(text, i)
            continue
        if c in pairs:
            stack.append(pairs[c])
        elif stack and c == stack[-1]:
            stack.pop()
            if not stack:
                return i + 1
        i += 1
    raise ValueError(f"unbalanced bracket at offset {start}")


def top_level(text: str):
    """Offsets of the characters outside brackets, string literals included by their opening quote.

    The one bracket-depth scan behind ``statements`` and the docs' search for top-level keywords:
    a string literal is yielded once, at its quote, and then skipped, so nothing inside it counts.
    """
    depth, i = 0, 0
    while i < len(text):
        c = text[i]
        if c == '"':
            if depth == 0:
                yield i
            i = string_end(text, i)
            continue
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif depth == 0:
            yield i
        i += 1


def statements(text: str) -> list[str]:
    """Split at semicolons outside strings and brackets."""
    out, begin = [], 0
    for i in top_level(text):
        if text[i] == ";":
            out.append(text[begin:i].strip())
            begin = i + 1
    tail = text[begin:].strip()
    if tail:
        out.append(tail)
    return out


def unescape(literal: str) -> str:
    """The value of a Modelica string literal (with its quotes)."""
    body = literal[1:-1]
    return re.sub(r'\\(.)', lambda m: {"n": "\n", "t": "\t"}.get(m.group(1), m.group(1)), body)


def annotation_string(text: str, key: str) -> str | None:
    """The string value of ``key="..."`` (e.g. ``info``) in ``text``, unescaped; None if absent."""
    m = re.search(rf"\b{key}\s*=\s*\"", text)
    if m is None:
        return None
    start = m.end() - 1
    return unescape(text[start:string_end(text, start)])

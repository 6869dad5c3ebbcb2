"""The messages of omc's getErrorString(): kind (Error, Warning, Notification), text and source position."""
from __future__ import annotations

import re
from dataclasses import dataclass

_START = re.compile(r"^(?:\[(?P<where>[^\]]*)\] )?(?P<kind>Error|Warning|Notification): ", re.MULTILINE)


@dataclass(frozen=True)
class OmcMessage:
    kind: str  # "Error", "Warning" or "Notification"
    text: str
    where: str = ""  # "file:line:col-line:col:writable" when omc gives a position

    def __str__(self) -> str:
        return f"[{self.where}] {self.kind}: {self.text}" if self.where else f"{self.kind}: {self.text}"


def parse_messages(text: str) -> list[OmcMessage]:
    """Every message; continuation lines belong to the message before them.

    omc continues a positioned message with lines of the same kind that carry no position
    (the unit-consistency explanation starts with "Warning: The units of ...").
    """
    matches = list(_START.finditer(text))
    out: list[OmcMessage] = []
    for i, m in enumerate(matches):
        end = matches[i + 1].start() if i + 1 < len(matches) else len(text)
        body = text[m.end():end].strip()
        if out and not m.group("where") and out[-1].where and out[-1].kind == m.group("kind"):
            prev = out[-1]
            out[-1] = OmcMessage(prev.kind, f"{prev.text}\n{m.group('kind')}: {body}", prev.where)
            continue
        out.append(OmcMessage(m.group("kind"), body, m.group("where") or ""))
    return out


def problems(messages: list[OmcMessage]) -> list[OmcMessage]:
    """Errors and warnings (notifications are informational)."""
    return [m for m in messages if m.kind in ("Error", "Warning")]

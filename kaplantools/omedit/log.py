"""What OMEdit asked the compiler and what it answered: its communication log, read as data.

OMEdit writes every compiler call to ``omeditcommunication.log`` in its temporary directory:
the command and a time stamp, the reply and a time stamp, then ``#s#; <seconds>; <total>; '<command>'``.
The Messages browser shows the compiler's messages, which OMEdit fetches through
``errors:=getMessagesStringInternal()`` and one ``currentError.<field>`` call per field; reading those
replies gives the browser's entries without reading pixels.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

_STAMP = re.compile(r" \d\d:\d\d:\d\d:\d+$")


@dataclass(frozen=True)
class Call:
    command: str
    reply: str


@dataclass(frozen=True)
class Message:
    """One entry of the Messages browser that came from the compiler."""

    level: str  # "error", "warning", "notification"
    kind: str  # "syntax", "grammar", "translation", "symbolic", "runtime", "scripting"
    text: str
    filename: str

    def __str__(self) -> str:
        where = f" [{self.filename}]" if self.filename else ""
        return f"{self.kind} {self.level}{where}: {self.text}"

    def concerns(self, marker: str) -> bool:
        return marker in self.filename or marker in self.text


def read_calls(text: str) -> list[Call]:
    """Every complete call in the log text (a call still running at the end is left out)."""
    chunks = text.split("\n#s#;")
    calls = []
    for i, chunk in enumerate(chunks[:-1]):
        if i > 0:
            chunk = chunk.split("\n", 1)[1] if "\n" in chunk else ""
        chunk = chunk.strip("\n")
        if not chunk:
            continue
        first, _, rest = chunk.partition("\n")
        calls.append(Call(_STAMP.sub("", first), _STAMP.sub("", rest)))
    return calls


def _unquote(reply: str) -> str:
    reply = reply.strip()
    if len(reply) >= 2 and reply[0] == reply[-1] == '"':
        reply = reply[1:-1].replace('\\"', '"').replace("\\\\", "\\")
    return reply


def _last_word(reply: str) -> str:
    return reply.strip().rsplit(".", 1)[-1]


def messages(calls: list[Call]) -> list[Message]:
    """The compiler messages OMEdit fetched (in the order OMEdit shows them)."""
    out = []
    fields: dict[str, str] | None = None
    for call in calls + [Call("currentError:=errors[0]", "")]:
        if call.command.startswith("currentError:="):
            if fields is not None and "message" in fields:
                out.append(Message(_last_word(fields.get("level", "")), _last_word(fields.get("kind", "")),
                                   _unquote(fields["message"]), _unquote(fields.get("info.filename", ""))))
            fields = {}
        elif fields is not None and call.command.startswith("currentError."):
            fields[call.command[len("currentError."):]] = call.reply
    return out


@dataclass
class CommunicationLog:
    """The log file of one OMEdit run; ``mark()`` and ``since()`` cut it into steps.

    ``root`` is OMEdit's temporary directory ($TMPDIR): OMEdit writes into OpenModelica_<user>/OMEdit/.
    """

    root: Path

    @property
    def path(self) -> Path:
        found = sorted(self.root.glob("OpenModelica_*/OMEdit/omeditcommunication.log"))
        return found[0] if found else self.root / "omeditcommunication.log"

    def text(self) -> str:
        return self.path.read_text(encoding="utf-8", errors="replace") if self.path.is_file() else ""

    def mark(self) -> int:
        """The log's length in bytes now (it grows by whole lines, so a mark never splits a character)."""
        return self.path.stat().st_size if self.path.is_file() else 0

    def since(self, mark: int) -> list[Call]:
        """The calls completed after ``mark``; read from there only (the log reaches several MB)."""
        if not self.path.is_file():
            return []
        with self.path.open("rb") as f:
            f.seek(mark)
            return read_calls(f.read().decode("utf-8", errors="replace"))

    def in_call(self) -> bool:
        """Whether the last command written has no reply yet: OMEdit's GUI thread is waiting for the compiler
        (the log does not grow during a long call, which is not the quiet of an idle compiler)."""
        path = self.path
        if not path.is_file():
            return False
        with path.open("rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 8192))
            lines = [line for line in f.read().decode("utf-8", errors="replace").splitlines() if line.strip()]
        return bool(lines) and not lines[-1].startswith("#s#;")

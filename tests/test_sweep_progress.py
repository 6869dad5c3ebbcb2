"""The sweep's progress bar: counts, rate and failures on a terminal, nothing at all elsewhere."""
from __future__ import annotations

import io

from kaplantools.sweep.output import ProgressBar


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_on_a_terminal_shows_count_rate_and_failures() -> None:
    stream = Terminal()
    bar = ProgressBar(stream)
    for done in (1, 2, 3):
        bar(done, 3, failed=1 if done >= 2 else 0)
    text = stream.getvalue()
    assert "3/3" in text
    assert "run/s" in text
    assert "failed=1" in text


def test_progress_is_silent_when_not_a_terminal() -> None:
    stream = io.StringIO()
    bar = ProgressBar(stream)
    for done in range(1, 11):
        bar(done, 10, failed=0)
    assert stream.getvalue() == ""

"""A scenario study's sweep run from a script: streamed, locked, resumable, stopped cleanly by Ctrl-C or SIGTERM.

``scripts/sweep.py`` and the study scripts (``scripts/inflow_study.py``, ``scripts/cascade_year_study.py``)
write their table through :func:`kaplantools.sweep.stream.run_sweep_to_csv`, with the options and
the exit statuses of ``scripts/sweep.py``:

- 2: nothing was run (a bad set-up, an output that another process is writing, a partial output
  that ``--resume`` cannot continue or that a run without ``--resume`` would overwrite);
- 3: the sweep's machinery failed after cases had run; the finished rows are kept for ``--resume``;
- 128 + the signal (130 for SIGINT, 143 for SIGTERM): interrupted, the finished rows kept.

The study's figures and report are made only from a complete table.
"""
from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from kaplantools.outputs import OutputLocationError
from kaplantools.sweep.engine import SweepSetupError
from kaplantools.sweep.stream import StreamOutcome, partial_path

#: Exit status of a study whose sweep stopped on a failure of its machinery (not of a model), as in sweep.py.
EXIT_INFRASTRUCTURE = 3


@contextmanager
def stop_on_signals() -> Iterator[tuple[threading.Event, list[int]]]:
    """(stop event, signals received): SIGINT and SIGTERM set the event while the block runs."""
    stop = threading.Event()
    received: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        received.append(signum)
        stop.set()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop, received
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def run_study_sweep(name: str, out_csv: Path, run: Callable[[threading.Event], StreamOutcome],
                    rows: str = "scenarios") -> StreamOutcome | int:
    """The outcome of ``run(stop)`` when its table is complete, else the script's exit status (message on stderr).

    ``name`` prefixes the messages (the script's name); ``rows`` names what a row of the table is.
    """
    with stop_on_signals() as (stop, received):
        try:
            outcome = run(stop)
        except (FileNotFoundError, SweepSetupError, ValueError, OutputLocationError) as error:
            # Raised before any case ran (ResumeError is a ValueError, OutputBusy an OutputLocationError).
            if received:
                print(f"{name}: interrupted by {signal.Signals(received[0]).name} before any case ran",
                      file=sys.stderr)
                return 128 + received[0]
            print(f"{name}: {error}", file=sys.stderr)
            return 2
        except (OSError, RuntimeError) as error:
            partial = partial_path(out_csv)
            kept = (f"the finished rows are kept in {partial}; run again with --resume to continue"
                    if partial.exists() else "no row was kept")
            print(f"{name}: did not complete, stopped by {type(error).__name__}: {error}; {kept}", file=sys.stderr)
            return EXIT_INFRASTRUCTURE
    if not outcome.complete:
        why = signal.Signals(received[0]).name if received else "a stop request"
        kept = (f"kept in {outcome.path}; run again with --resume to continue" if outcome.rows
                else "nothing to keep")
        print(f"{name}: interrupted by {why}: {outcome.rows} of {outcome.total} {rows} done "
              f"({outcome.failed} failed), {kept}", file=sys.stderr)
        return 128 + received[0] if received else EXIT_INFRASTRUCTURE
    return outcome

"""Stop requests for long jobs: a signal sets a flag, the job stops at its next safe point.

A handler that raises ``KeyboardInterrupt`` runs wherever the interpreter happens to be:
inside a garbage-collection callback (which drops the exception: the stop is lost), inside
JAX's tracing or compilation (which can tear down native state half way: "pure virtual
method called", exit 134), or half way through updating a job's state.  Under
:func:`stop_at_safe_points` SIGINT and SIGTERM only record the request; a tuning loop calls
:func:`check` where its state is complete (after an iteration, a validation, a worst-case
search, a checkpoint write), and :func:`check` raises :class:`Interrupted`, a
``KeyboardInterrupt``, so the loop leaves through the same path as a Ctrl-C.  A signal that
arrives inside a compiled XLA call is seen when Python runs again, and the job then goes on
to its next safe point: a cold compile is finished first.

The first signal also puts both signals back to the operating system's default action, so
a second one ends the process at once, inside a compile or a collective too, with no
checkpoint promised (files stay whole: every write is atomic, :mod:`hydrajax.files`).  The
process then dies by that signal (a shell reports 130 for SIGINT, 143 for SIGTERM).

Outside :func:`stop_at_safe_points` nothing changes: the flag is never set, :func:`check`
does nothing, and Ctrl-C raises ``KeyboardInterrupt`` wherever Python is, as always.

:func:`phase_reached` is a test hook: inert unless ``HYDRAJAX_TEST_SIGTERM_AT`` is set.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Iterator
from typing import Any

SIGNALS = (signal.SIGINT, signal.SIGTERM)

TEST_SIGNAL_ENV = "HYDRAJAX_TEST_SIGTERM_AT"
"""``PHASE`` or ``PHASE:N``: :func:`phase_reached` sends SIGTERM to this process the N-th
time (default 1) the named phase is reached; unset (the normal case), it does nothing."""

_requested: int | None = None  # the signal number of the pending stop request
_phase_counts: dict[str, int] = {}


class Interrupted(KeyboardInterrupt):
    """Raised by :func:`check` at a safe point once a stop was requested."""


def requested() -> int | None:
    """The signal number of a pending stop request (None: none)."""
    return _requested


def clear() -> None:
    """Forget a pending stop request."""
    global _requested
    _requested = None


def _on_signal(signum: int, frame: Any) -> None:
    global _requested
    _requested = signum
    # Only the first signal waits for a safe point: a second one must end the process even
    # inside a long native call, where a Python-level handler would not run until it returns.
    for s in SIGNALS:
        signal.signal(s, signal.SIG_DFL)


def check() -> None:
    """A safe point: raise :class:`Interrupted` if a stop was requested."""
    if _requested is not None:
        raise Interrupted(f"signal {_requested}")


@contextlib.contextmanager
def stop_at_safe_points() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM only request a stop (module docstring).

    The previous handlers come back on exit, and a pending request is cleared on entry and
    exit (a later job in the same process starts clean).  Only the main thread may install
    handlers; elsewhere (an embedding application) the block changes nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    clear()
    for s in SIGNALS:
        signal.signal(s, _on_signal)
    try:
        yield
    finally:
        for s, handler in previous.items():
            if handler is not None:  # None: installed outside Python, cannot be restored
                signal.signal(s, handler)
        clear()


def phase_reached(phase: str) -> None:
    """Test hook: SIGTERM to this process at the N-th arrival at ``phase`` when
    ``HYDRAJAX_TEST_SIGTERM_AT`` is ``phase`` or ``phase:N``; otherwise nothing.

    The interrupt tests deliver their signal inside a chosen phase of a tuning job
    ("compile", "iteration", "validation", "search", "checkpoint") this way, instead of
    racing a job's progress with sleeps.
    """
    wanted = os.environ.get(TEST_SIGNAL_ENV)
    if not wanted:
        return
    name, _, nth = wanted.partition(":")
    if name != phase:
        return
    _phase_counts[phase] = _phase_counts.get(phase, 0) + 1
    if _phase_counts[phase] == int(nth or 1):
        os.kill(os.getpid(), signal.SIGTERM)

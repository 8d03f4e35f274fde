"""Test configuration: float64 JAX, set exactly once for the whole suite (SPEC 0)."""

import pathlib
import sys

import jax
import pytest

# The event JAX records once per backend compilation (jax._src.dispatch).
BACKEND_COMPILE_EVENT = "/jax/core/compile/backend_compile_duration"

jax.config.update("jax_enable_x64", True)
# Silent rank promotion hides shape bugs in batched code (diffrax does the same).
jax.config.update("jax_numpy_rank_promotion", "raise")

# tests/ holds test-only helpers (the independent scipy reference plant).
sys.path.insert(0, str(pathlib.Path(__file__).parent))


@pytest.fixture
def xla_compiles():
    """A list that grows by one entry per XLA compilation while the test runs.

    Counts every program (staged jobs compile several), so "no recompilation" is
    asserted as "the list did not grow", whatever the program is called.
    """
    events: list[str] = []

    def listener(event: str, duration_s: float, **kwargs) -> None:
        if event == BACKEND_COMPILE_EVENT:
            events.append(event)

    jax.monitoring.register_event_duration_secs_listener(listener)
    try:
        yield events
    finally:
        jax.monitoring.unregister_event_duration_listener(listener)

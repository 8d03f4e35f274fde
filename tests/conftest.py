"""Test configuration: float64 JAX, set exactly once for the whole suite (SPEC 0).

Also a persistent XLA compilation cache, outside the clone and shared with the
subprocesses the tests start (through the environment, set before JAX is imported): the
suite compiles the same closed-loop programs in many processes, and a second run of the
suite loads them instead of compiling (issue 13).  ``HYDRAJAX_TEST_CACHE=off`` disables it
(a cold run), ``HYDRAJAX_TEST_CACHE=/some/dir`` moves it.  The cache key is XLA's own (the
program, the flags, the jax/jaxlib version), so a changed program never loads a stale entry.
"""

import os
import pathlib
import sys

_CACHE = os.environ.get("HYDRAJAX_TEST_CACHE", "")
if _CACHE != "off":
    _base = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", _CACHE or str(_base / "hydrajax" / "xla"))
    # Programs that compile in under 0.2 s are cheaper to compile than to read back.
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0.2")
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES", "0")
    # Unbounded (a bound needs the ``filelock`` package): one suite writes a few hundred
    # MB; delete the folder to reclaim it.

import jax  # noqa: E402
import pytest  # noqa: E402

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

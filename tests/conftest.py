"""Test configuration: float64 JAX, set exactly once for the whole suite.

Also a persistent XLA compilation cache, outside the clone and shared with the
subprocesses the tests start (through the environment, set before JAX is imported): the
suite compiles the same closed-loop programs in many processes, and a second run of the
suite loads them instead of compiling.  ``HYDRAJAX_TEST_CACHE=off`` disables it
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

# The CLI's compiler options (time loops compiled as one function), so the suite
# tests the programs users run; set before JAX starts, inherited by subprocesses.
from hydrajax.xla_flags import use_fast_cpu_loops  # noqa: E402

use_fast_cpu_loops()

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


def _map_limit() -> int:
    try:
        return int(pathlib.Path("/proc/sys/vm/max_map_count").read_text())
    except (OSError, ValueError):
        return 65530  # the Linux default


def _mapped_regions() -> int:
    try:
        with open("/proc/self/maps", "rb") as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


@pytest.fixture(autouse=True, scope="module")
def _release_compiled_programs():
    """Drop JAX's in-memory compiled programs after a test module once the process holds
    half the kernel's memory-map limit.

    Why: every compiled closed loop maps ~700-900 regions of JIT code into the process
    (measured: three ``hydrajax.run`` compiles took /proc/self/maps from 494 to 2905
    lines; ``jax.clear_caches()`` brought it back to 678).  Held for the whole slow stage
    they reach ``vm.max_map_count`` (65530 here and on CI; a monitored run of the slow
    stage crashed at 71 % with 62,560 regions mapped), and the next mmap fails inside XLA:
    CI's slow stage died there twice, once as a segfault in the persistent-cache read and
    once as an abort in its write.  Not after every module: clearing also drops the many
    small eager-op programs, which are not in the persistent cache (under its 0.2 s
    threshold), and the cold default suite took 10 min 25 s instead of ~8 min that way.
    """
    yield
    if _mapped_regions() > _map_limit() // 2:
        jax.clear_caches()

"""XLA:CPU options that compile hydrajax's time loops into single functions.

XLA:CPU runs a program as a sequence of kernels ("thunks"), one per fused operation.  A
closed-loop block of 32 trajectories dispatches about 50 kernels per RK4 substep, each
on 32 numbers, so the dispatch, not the arithmetic, sets the time
(``experiments/results/kernel_count.md``).  XLA has a pass for exactly this case: a while
loop whose buffers are small is compiled as ONE function (``SmallWhileLoopHoistingPass``,
driven by the backend option ``xla_cpu_small_while_loop_byte_threshold``).  Its default
threshold (1 kB per iteration) admits none of our loops; :data:`FAST_CPU_LOOP_FLAGS`
raises it so that the substep loop and the sample loop around it qualify.

A loop cannot be hoisted if it holds a library call.  XLA:CPU hands multiply-and-sum
patterns to YNNPACK ("ynn" custom fusions), which puts such a call inside the sample loop
(the front end's 19 x 19 product, ``control.estimator._matvec``); the second flag turns
that off.  Measured in ``experiments/results/xla_flags.md`` (forward and value-and-grad,
with and without, two runs) and ``BENCHMARKS.md``: the robust tuning loss's value-and-grad
1.44-1.49x faster, the forward 1.2-2x at batch 1-64; at batch 1024 0.94-1.23x (noise as
large as the effect).  The results are the same to rounding: compiled differently, the sums may
round differently (tests compare with tolerances, as between any two XLA programs).

XLA reads ``XLA_FLAGS`` once, when JAX starts its CPU backend, so these must be in the
environment before the first computation.  The CLI adds them (``cli.common``); in your
own script call :func:`use_fast_cpu_loops` before any JAX computation.  Options you set
yourself in ``XLA_FLAGS`` are left alone: setting
``--xla_backend_extra_options=xla_cpu_small_while_loop_byte_threshold=0`` turns the
hoisting off.  This module imports nothing from JAX.
"""

from __future__ import annotations

import os

LOOP_THRESHOLD_BYTES = 10**15
"""Bytes a while loop may touch (XLA's cost analysis of the loop) and still be compiled as
one function: set far above any loop here, so that only a library call or a scatter inside
keeps a loop kernel by kernel (``tests/test_xla_flags.py`` checks that the sample loop is
hoisted)."""

FAST_CPU_LOOP_FLAGS: tuple[str, ...] = (
    f"--xla_backend_extra_options=xla_cpu_small_while_loop_byte_threshold={LOOP_THRESHOLD_BYTES}",
    "--xla_cpu_experimental_ynn_fusion_type=",
)


def _flag_name(flag: str) -> str:
    return flag.split("=", 1)[0]


def with_fast_cpu_loops(flags: str | None) -> str:
    """``flags`` (an ``XLA_FLAGS`` value, or None) with :data:`FAST_CPU_LOOP_FLAGS` added,
    except those whose option ``flags`` already sets."""
    flags = flags or ""
    present = {_flag_name(f) for f in flags.split()}
    added = [f for f in FAST_CPU_LOOP_FLAGS if _flag_name(f) not in present]
    return " ".join([flags, *added]).strip()


def use_fast_cpu_loops() -> str:
    """Add :data:`FAST_CPU_LOOP_FLAGS` to ``os.environ["XLA_FLAGS"]``; returns the new value.

    Call it before JAX runs its first computation (the backend reads the variable when
    it starts); afterwards it changes nothing in this process, only in processes it
    starts.
    """
    os.environ["XLA_FLAGS"] = with_fast_cpu_loops(os.environ.get("XLA_FLAGS"))
    return os.environ["XLA_FLAGS"]

"""Open-loop valve commands used to exercise the plant (validation, accuracy studies).

The plant integrates flow into pressure (about 7e7 Pa/s per mA at the null point), so an
open-loop command must have zero mean or the chambers run to the supply pressure.  The
standard command mixes a 1 Hz square (steps excite the line and piston modes), a 2 Hz and a
5 Hz sine; over 20 s it sweeps the force between about 0 and 4.4 kN at 0 m.
"""

from __future__ import annotations

import jax.numpy as jnp


def standard_command_ma(
    duration_s: float = 20.0, ts_s: float = 0.01, scale: float = 1.0
) -> jnp.ndarray:
    """Zero-mean test command sampled at ``ts_s``, shape (round(duration/ts),), mA.

    Args:
        duration_s: length of the command, s.
        ts_s: sampling period, s.
        scale: multiplies the whole command (a differentiable "valve-command scale").
    """
    n = int(round(duration_s / ts_s))
    t = jnp.arange(n) * ts_s
    square = jnp.where(jnp.mod(t, 1.0) < 0.5, 1.0, -1.0)
    u = 0.05 * square + 0.1 * jnp.sin(2 * jnp.pi * 2.0 * t) + 0.03 * jnp.sin(2 * jnp.pi * 5.0 * t)
    return scale * u

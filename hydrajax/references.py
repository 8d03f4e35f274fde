"""Force references of the paper's experiments (SPEC 6), with analytic derivatives."""

from __future__ import annotations

import functools
from typing import NamedTuple

import jax
import jax.numpy as jnp

REFERENCES: tuple[str, ...] = ("square", "sine")
AMPLITUDE_N = 4000.0  # Tables 3-4: 4000 N
FREQUENCY_HZ = 0.05  # Tables 3-4: 0.05 Hz
DURATION_S = 20.0  # one full period


class Reference(NamedTuple):
    """A sampled force reference.

    Attributes:
        force_n: (K,) desired force r(t_k), N.
        rate_n_per_s: (K,) analytic r'(t_k), N/s (0 between square edges).
    """

    force_n: jnp.ndarray
    rate_n_per_s: jnp.ndarray


def square_wave(t_s: jnp.ndarray, amplitude_n=AMPLITUDE_N, frequency_hz=FREQUENCY_HZ) -> Reference:
    """r = +A for frac(f t) < 1/2, else -A; the first rising phase is the step 0 -> A at t = 0."""
    phase = jnp.mod(frequency_hz * t_s, 1.0)
    r = jnp.where(phase < 0.5, amplitude_n, -amplitude_n)
    return Reference(force_n=r, rate_n_per_s=jnp.zeros_like(r))


def sine_wave(t_s: jnp.ndarray, amplitude_n=AMPLITUDE_N, frequency_hz=FREQUENCY_HZ) -> Reference:
    """r = A sin(2 pi f t), r' = 2 pi f A cos(2 pi f t)."""
    w = 2.0 * jnp.pi * frequency_hz
    return Reference(
        force_n=amplitude_n * jnp.sin(w * t_s), rate_n_per_s=amplitude_n * w * jnp.cos(w * t_s)
    )


def make_reference(
    name: str,
    duration_s: float = DURATION_S,
    ts_s: float = 0.01,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
) -> Reference:
    """Sampled reference by name ("square" or "sine") at t_k = k Ts, k = 0..K-1."""
    n = int(round(duration_s / ts_s))
    if n < 1:
        raise ValueError(f"duration_s = {duration_s} gives no sample at ts_s = {ts_s}")
    if name not in ("square", "sine"):
        raise ValueError(f"unknown reference {name!r}; choose one of {REFERENCES}")
    return _sampled(name, n, ts_s, amplitude_n, frequency_hz)


# One program per reference and length: eager, its ten operations would be ten programs to
# compile (or load from the persistent cache, ~3 ms each) in every process that builds a
# batch.  The numbers are arguments, not constants, so XLA folds none of the products and
# the samples are bit for bit the eager ones.
@functools.partial(jax.jit, static_argnums=(0, 1))
def _sampled(name: str, n: int, ts_s, amplitude_n, frequency_hz):
    t = jnp.arange(n) * ts_s
    if name == "square":
        return square_wave(t, amplitude_n, frequency_hz)
    return sine_wave(t, amplitude_n, frequency_hz)

"""Force references, sampled, with analytic derivatives.

* square and sine: the paper's experiments (Tables 3-4);
* staircase: steps of several sizes in both directions, so that the whole-run indices
  (``hydrajax.metrics``) see small and large edges, rising and falling.  Its levels, in
  units of A / 2 (2 kN at A = 4 kN), are ``STAIRCASE_LEVELS``: edges of +1, -2, -1, +4,
  -2, +2, -4, +2 units (2, 4 and 8 kN in both directions at A = 4 kN, the peak level A),
  each held 2.5 s (``STAIRCASE_PHASE_S``: a 20 s run holds all eight).

  Why no 1 kN edge: 5 % of 1 kN is 50 N, about the sine's maximum error of the shipped
  gains with the stated sensors, which the sensor noise dominates, so an overshoot or band
  index on such an edge measures the sensors, not the step response; 5 % of 2 kN is 100 N.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import jax
import jax.numpy as jnp

MAX_PHASES = 64
"""Phases a stepped reference may have: the static bound of the whole-run indices'
per-phase reductions (``hydrajax.metrics``; the staircase has 8, a 20 s square 2)."""

REFERENCES: tuple[str, ...] = ("square", "sine", "staircase")
AMPLITUDE_N = 4000.0  # Tables 3-4: 4000 N
FREQUENCY_HZ = 0.05  # Tables 3-4: 0.05 Hz
DURATION_S = 20.0  # one full period
STAIRCASE_PHASE_S = 2.5
"""How long each staircase level is held, s: the eight levels fill the 20 s test horizon, and
a phase leaves room for the 0.3 s settling spec and the 1 s hold that settling requires."""
STAIRCASE_LEVELS: tuple[float, ...] = (1.0, -1.0, -2.0, 2.0, 0.0, 2.0, -2.0, 0.0)
"""The staircase's levels in units of A / 2: from rest, edges of +1, -2, -1, +4, -2, +2,
-4, +2 units (2, 4 and 8 kN rising and falling at A = 4 kN; peak level A)."""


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


def staircase(t_s: jnp.ndarray, amplitude_n=AMPLITUDE_N) -> Reference:
    """The staircase: ``STAIRCASE_LEVELS`` x A / 2, each held for ``STAIRCASE_PHASE_S``,
    repeated after the last level (a shorter horizon holds the first phases only)."""
    levels = jnp.asarray(STAIRCASE_LEVELS, dtype=jnp.result_type(t_s, float)) * (amplitude_n / 2.0)
    n = len(STAIRCASE_LEVELS)
    # Phase boundaries at the sample instants (the 1e-9 absorbs t = k Ts rounding).
    i = jnp.floor(t_s / STAIRCASE_PHASE_S + 1e-9).astype(jnp.int32) % n
    r = levels[i]
    return Reference(force_n=r, rate_n_per_s=jnp.zeros_like(r))


def make_reference(
    name: str,
    duration_s: float = DURATION_S,
    ts_s: float = 0.01,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
) -> Reference:
    """Sampled reference by name (``REFERENCES``) at t_k = k Ts, k = 0..K-1.

    The staircase's phases are ``STAIRCASE_PHASE_S`` long whatever the horizon
    (``frequency_hz`` does not apply).  A square or staircase with more than
    ``MAX_PHASES`` edges in the horizon is refused: the whole-run indices judge at most
    that many phases."""
    n = int(round(duration_s / ts_s))
    if n < 1:
        raise ValueError(f"duration_s = {duration_s} gives no sample at ts_s = {ts_s}")
    if name not in REFERENCES:
        raise ValueError(f"unknown reference {name!r}; choose one of {REFERENCES}")
    if name == "staircase" and duration_s / STAIRCASE_PHASE_S > MAX_PHASES:
        raise ValueError(
            f"a staircase over {duration_s:g} s has more than {MAX_PHASES} edges: the "
            "whole-run indices judge at most that many phases"
        )
    if name == "square" and 2.0 * frequency_hz * duration_s > MAX_PHASES:
        raise ValueError(
            f"a {frequency_hz:g} Hz square over {duration_s:g} s has more than {MAX_PHASES} "
            "edges: the whole-run indices judge at most that many phases"
        )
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
    if name == "staircase":
        return staircase(t, amplitude_n)
    return sine_wave(t, amplitude_n, frequency_hz)

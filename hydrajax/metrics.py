"""Performance indices of Tables 3-4 (SPEC 6), computed on sampled trajectories.

All functions are pure ``jax.numpy`` (vmappable, jittable).  A settling time that never
happens is ``inf``; a run that diverged is reported by ``finite`` = False, never by NaN.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import jax
import jax.numpy as jnp

SETTLING_BAND = 0.05  # SPEC 6: |F - r| <= 5 % of A


class SquareMetrics(NamedTuple):
    """First rising phase of the square wave (Table 3).

    Attributes:
        t_s_s: settling time, s (inf if the band is not held at the end of the phase).
        e_s_pct: |mean(F - r)| over the last 1 s of the phase, % of A (inf if the horizon
            ends before that second).
        delta_pct: (max F - A) / A over the phase, % (signed).
        finite: the trajectory stayed finite.
    """

    t_s_s: jnp.ndarray
    e_s_pct: jnp.ndarray
    delta_pct: jnp.ndarray
    finite: jnp.ndarray


class SineMetrics(NamedTuple):
    """Sine tracking over the whole horizon (Table 4), in N.

    Attributes:
        M_e_n: max |F - r|.
        mu_n: mean(F - r).
        sigma_n: std(F - r).
        finite: the trajectory stayed finite.
    """

    M_e_n: jnp.ndarray
    mu_n: jnp.ndarray
    sigma_n: jnp.ndarray
    finite: jnp.ndarray


def square_metrics(
    t_s: jnp.ndarray,
    force_n: jnp.ndarray,
    ref_n: jnp.ndarray,
    amplitude_n: float = 4000.0,
    frequency_hz: float = 0.05,
) -> SquareMetrics:
    """t_s, e_s, delta of the first rising phase [0, 1/(2f)) (SPEC 6)."""
    half_period = 0.5 / frequency_hz
    in_phase = t_s < half_period - 1e-9
    finite = jnp.all(jnp.isfinite(force_n))
    f = jnp.where(jnp.isfinite(force_n), force_n, 0.0)
    err = f - ref_n
    idx = jnp.arange(t_s.shape[0])
    outside = in_phase & (jnp.abs(err) > SETTLING_BAND * amplitude_n)
    last_out = jnp.max(jnp.where(outside, idx, -1))
    last_in_phase = jnp.max(jnp.where(in_phase, idx, -1))
    t_after = t_s[jnp.clip(last_out + 1, 0, t_s.shape[0] - 1)]
    t_settle = jnp.where(last_out < 0, 0.0, jnp.where(last_out >= last_in_phase, jnp.inf, t_after))
    tail = in_phase & (t_s >= half_period - 1.0 - 1e-9)
    n_tail = jnp.sum(tail)
    # A horizon shorter than the phase has no last second: e_s is undefined, reported as
    # inf (like a settling that never happens), never as 0/0 = NaN.
    e_s = jnp.abs(jnp.sum(jnp.where(tail, err, 0.0)) / jnp.maximum(n_tail, 1)) / amplitude_n * 100.0
    e_s = jnp.where(n_tail > 0, e_s, jnp.inf)
    delta = (jnp.max(jnp.where(in_phase, f, -jnp.inf)) - amplitude_n) / amplitude_n * 100.0
    inf = jnp.inf
    return SquareMetrics(
        t_s_s=jnp.where(finite, t_settle, inf),
        e_s_pct=jnp.where(finite, e_s, inf),
        delta_pct=jnp.where(finite, delta, inf),
        finite=finite,
    )


def sine_metrics(force_n: jnp.ndarray, ref_n: jnp.ndarray) -> SineMetrics:
    """M_e, mu, sigma of the tracking error over the whole run (SPEC 6)."""
    finite = jnp.all(jnp.isfinite(force_n))
    err = jnp.where(jnp.isfinite(force_n), force_n, 0.0) - ref_n
    inf = jnp.inf
    return SineMetrics(
        M_e_n=jnp.where(finite, jnp.max(jnp.abs(err)), inf),
        mu_n=jnp.where(finite, jnp.mean(err), inf),
        sigma_n=jnp.where(finite, jnp.std(err), inf),
        finite=finite,
    )


INDEX_NAMES: dict[str, tuple[str, ...]] = {
    "square": ("t_s_s", "e_s_pct", "delta_pct"),
    "sine": ("M_e_n", "mu_n", "sigma_n"),
}
"""The indices of each reference, in table order (keys of :func:`indices`)."""

DEFINITIONS: dict[str, str] = {
    "t_s_s": "square, first rising phase: time after which |F - r| <= 5 % of A for the rest of "
    "the phase, s (inf: never settles)",
    "e_s_pct": "square: |mean(F - r)| over the last 1 s of the first rising phase, % of A",
    "delta_pct": "square: overshoot (max F - A) / A over the first rising phase, % (signed)",
    "M_e_n": "sine: max |F - r| over the run, N",
    "mu_n": "sine: mean(F - r) over the run, N",
    "sigma_n": "sine: standard deviation of F - r over the run, N",
}
"""One line per index (SPEC 6), for help texts and JSON output."""


# Jitted: called eagerly (reports, the API), these few dozen operations would each be a
# program of their own, compiled once and loaded from the persistent cache by every later
# run (about 3 ms each, issue 15's second-run budget); inside another jit this inlines.
@functools.partial(jax.jit, static_argnames=("reference", "force", "amplitude_n", "frequency_hz"))
def indices(
    traj,
    reference: str,
    *,
    force: str = "force_n",
    amplitude_n: float = 4000.0,
    frequency_hz: float = 0.05,
) -> dict[str, jnp.ndarray]:
    """SPEC 6 indices of one closed-loop run: the one index function of hydrajax.

    The one diverged-run policy: a run that diverged (``traj.diverged`` latched at any
    sample: a non-finite output or |F| beyond the divergence force) or whose force is not
    finite has no indices: every one is ``inf``, never the small number a clipped blow-up
    could give.  Callers that print JSON turn ``inf`` into null.

    Args:
        traj: a ``Trajectory`` of one run (leaves (K,)); vmap for a batch.
        reference: "square" (Table 3) or "sine" (Table 4).
        force: which force to judge: "force_n" (true, load cell) or "force_pipeline_n"
            (the controller's estimate).
        amplitude_n, frequency_hz: the reference's A and f.

    Returns:
        dict with the ``INDEX_NAMES[reference]`` keys, ``finite`` (all force samples
        finite) and ``diverged`` (the run diverged), each a scalar array.
    """
    f = getattr(traj, force)
    if reference == "square":
        m = square_metrics(traj.t_s, f, traj.force_ref_n, amplitude_n, frequency_hz)
    elif reference == "sine":
        m = sine_metrics(f, traj.force_ref_n)
    else:
        raise ValueError(f"unknown reference {reference!r}; choose one of {tuple(INDEX_NAMES)}")
    diverged = jnp.any(traj.diverged)
    bad = diverged | ~m.finite
    out = {k: jnp.where(bad, jnp.inf, getattr(m, k)) for k in INDEX_NAMES[reference]}
    out["finite"] = m.finite
    out["diverged"] = diverged
    return out

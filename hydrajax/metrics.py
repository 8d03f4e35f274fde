"""Performance indices of a closed-loop run, computed on sampled trajectories.

Two families, both from one function, :func:`indices`:

* **The paper's (Tables 3-4)**, kept for the comparison with the paper: the square's first
  rising phase only (t_s, e_s, delta) and the sine's M_e, mu, sigma.
* **The whole run**, which specs, tuning and verification judge: every edge of a stepped
  reference (square, staircase), both directions.  For an edge of step size
  S = |r after - r before| (the run starts at rest, so the first level is an edge from 0):

  - overshoot = the peak beyond the new level, in the step's direction, over the phase
    up to the next edge, in % of S (signed: negative when the force never reaches the level);
  - t_s = time after the edge until |F - r| <= 5 % of S for the rest of the phase, provided
    the band then holds for at least ``SETTLE_HOLD_S`` (1 s, or half the phase when the
    phase is shorter than 2 s) before the next edge; else the phase never settles (inf).
    The hold is what makes an error that happens to lie in the band at the last sample of
    an oscillating phase count as unsettled;
  - the run's value is the worst edge;
  - *never settled*: some phase never settles, or the health verdict
    (``hydrajax.health``) names an oscillation, a spectral peak or sustained saturation.
    The sine has no edges: there it is the health part alone.

All functions are pure ``jax.numpy`` (vmappable, jittable).  A settling time that never
happens is ``inf``; a run that diverged is reported by ``finite`` = False, never by NaN.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax import health as health_mod
from hydrajax.references import MAX_PHASES  # the static bound of the per-phase reductions

SETTLING_BAND = 0.05  # |F - r| <= 5 % of the step (of A for Table 3's first phase)
SETTLE_HOLD_S = 1.0
"""How long the band must hold before the next edge for a phase to count as settled, s:
the window of Table 3's e_s and of the health verdict."""
STEPPED_REFERENCES: tuple[str, ...] = ("square", "staircase")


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
    """t_s, e_s, delta of the first rising phase [0, 1/(2f)) (model.md §13)."""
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
    """M_e, mu, sigma of the tracking error over the whole run (model.md §13)."""
    finite = jnp.all(jnp.isfinite(force_n))
    err = jnp.where(jnp.isfinite(force_n), force_n, 0.0) - ref_n
    inf = jnp.inf
    return SineMetrics(
        M_e_n=jnp.where(finite, jnp.max(jnp.abs(err)), inf),
        mu_n=jnp.where(finite, jnp.mean(err), inf),
        sigma_n=jnp.where(finite, jnp.std(err), inf),
        finite=finite,
    )


class StepMetrics(NamedTuple):
    """Whole-run indices of a stepped reference (module docstring).

    Attributes:
        overshoot_pct: worst edge's overshoot, % of its step (signed).
        settling_s: worst edge's settling time, s (inf: some phase never settles).
        phases_unsettled: number of phases that never settle.
        worst_overshoot_at_s, worst_settling_at_s: the time of those edges, s.
        n_edges: edges judged.
        finite: the trajectory stayed finite.
    """

    overshoot_pct: jnp.ndarray
    settling_s: jnp.ndarray
    phases_unsettled: jnp.ndarray
    worst_overshoot_at_s: jnp.ndarray
    worst_settling_at_s: jnp.ndarray
    n_edges: jnp.ndarray
    finite: jnp.ndarray


class PhaseTable(NamedTuple):
    """Per-phase values of a stepped run, padded to ``MAX_PHASES`` (``valid`` marks real ones).

    Attributes:
        valid: the phase exists.
        edge_s: time of its edge, s.
        level_n, step_n: the new level and the signed step r_after - r_before, N.
        overshoot_pct: peak beyond the new level in the step's direction, % of |step|.
        settling_s: settling time after the edge, s (inf: never settles).
        settled: the band held for the hold time before the next edge.
    """

    valid: jnp.ndarray
    edge_s: jnp.ndarray
    level_n: jnp.ndarray
    step_n: jnp.ndarray
    overshoot_pct: jnp.ndarray
    settling_s: jnp.ndarray
    settled: jnp.ndarray


def edges_of(ref_n: jnp.ndarray) -> jnp.ndarray:
    """(K,) True at the samples where a stepped reference jumps; sample 0 is an edge when
    the first level is not 0 (the run starts at rest, at zero force).

    A stepped reference is constant between edges, so any change is an edge; the
    tolerance only absorbs rounding of levels built by arithmetic."""
    prev = jnp.concatenate([jnp.zeros_like(ref_n[:1]), ref_n[:-1]])
    scale = 1.0 + jnp.max(jnp.abs(ref_n))
    return jnp.abs(ref_n - prev) > 1e-9 * scale


def phase_ids(ref_n: jnp.ndarray) -> jnp.ndarray:
    """(K,) phase index of each sample (-1 before the first edge: nothing to judge)."""
    return jnp.cumsum(edges_of(ref_n).astype(jnp.int32)) - 1


class PhaseSamples(NamedTuple):
    """Each sample's place in its phase (leaves (K,)): what a smooth loss needs per sample.

    Attributes:
        judged: the sample lies after the first edge.
        since_edge_s: time since its phase's edge, s.
        step_size_n: |step| of its phase, N (1 where not judged: a safe divisor).
        direction: sign of its phase's step (+1 rising, -1 falling; 0 where not judged).
    """

    judged: jnp.ndarray
    since_edge_s: jnp.ndarray
    step_size_n: jnp.ndarray
    direction: jnp.ndarray


def phase_samples(t_s: jnp.ndarray, ref_n: jnp.ndarray) -> PhaseSamples:
    """Per-sample phase data of a stepped reference (depends on the reference alone, so a
    loss gets no gradient through it)."""
    edge = edges_of(ref_n)
    prev = jnp.concatenate([jnp.zeros_like(ref_n[:1]), ref_n[:-1]])
    judged = phase_ids(ref_n) >= 0
    # Carry each edge's time and step forward to the samples of its phase.
    idx = jnp.arange(ref_n.shape[0])
    last_edge = jax.lax.cummax(jnp.where(edge, idx, 0))
    step = (ref_n - prev)[last_edge]
    return PhaseSamples(
        judged=judged,
        since_edge_s=t_s - t_s[last_edge],
        step_size_n=jnp.where(judged, jnp.abs(step), 1.0),
        direction=jnp.where(judged, jnp.sign(step), 0.0),
    )


def phase_table(t_s: jnp.ndarray, force_n: jnp.ndarray, ref_n: jnp.ndarray) -> PhaseTable:
    """Overshoot and settling of every phase of a stepped run (module docstring)."""
    k = ref_n.shape[0]
    idx = jnp.arange(k)
    edge = edges_of(ref_n)
    seg = phase_ids(ref_n)
    prev = jnp.concatenate([jnp.zeros_like(ref_n[:1]), ref_n[:-1]])
    m = MAX_PHASES

    def seg_sum(x):
        return jax.ops.segment_sum(x, seg, num_segments=m)

    def seg_max(x):
        return jax.ops.segment_max(x, seg, num_segments=m)

    count = seg_sum(jnp.ones_like(idx))
    valid = count > 0
    step = seg_sum(jnp.where(edge, ref_n - prev, 0.0))
    level = seg_sum(jnp.where(edge, ref_n, 0.0))
    start = seg_sum(jnp.where(edge, idx, 0))
    end = start + count - 1
    size = jnp.where(valid, jnp.abs(step), 1.0)
    # Per-sample view of the sample's phase (samples before the first edge get phase 0's
    # values and are masked out by ``judged``).
    s_k = jnp.clip(seg, 0, m - 1)
    judged = seg >= 0
    f = jnp.where(jnp.isfinite(force_n), force_n, 0.0)
    err = f - ref_n
    direction = jnp.sign(step)[s_k]
    beyond = jnp.where(judged, direction * err / size[s_k] * 100.0, -jnp.inf)
    overshoot = seg_max(beyond)
    outside = judged & (jnp.abs(err) > SETTLING_BAND * size[s_k])
    last_out = seg_max(jnp.where(outside, idx, -1))
    ts = t_s[1] - t_s[0] if k > 1 else jnp.asarray(1.0, t_s.dtype)
    hold = jnp.minimum(
        jnp.round(SETTLE_HOLD_S / ts), jnp.floor(count / 2.0)
    )  # samples the band must hold before the next edge
    never_out = last_out < start
    settled = valid & (never_out | (end - last_out >= jnp.maximum(hold, 1.0)))
    t_back_in = t_s[jnp.clip(last_out + 1, 0, k - 1)]
    settling = jnp.where(never_out, 0.0, t_back_in - t_s[jnp.clip(start, 0, k - 1)])
    settling = jnp.where(settled, settling, jnp.inf)
    return PhaseTable(
        valid=valid,
        edge_s=jnp.where(valid, t_s[jnp.clip(start, 0, k - 1)], jnp.inf),
        level_n=level,
        step_n=step,
        overshoot_pct=jnp.where(valid, overshoot, -jnp.inf),
        settling_s=jnp.where(valid, settling, 0.0),
        settled=settled | ~valid,
    )


def step_metrics(t_s: jnp.ndarray, force_n: jnp.ndarray, ref_n: jnp.ndarray) -> StepMetrics:
    """Whole-run overshoot and settling of a stepped reference: the worst edge."""
    table = phase_table(t_s, force_n, ref_n)
    finite = jnp.all(jnp.isfinite(force_n))
    i_over = jnp.argmax(table.overshoot_pct)
    i_settle = jnp.argmax(table.settling_s)
    inf = jnp.inf
    n_edges = jnp.sum(table.valid)
    return StepMetrics(
        overshoot_pct=jnp.where(finite & (n_edges > 0), table.overshoot_pct[i_over], inf),
        settling_s=jnp.where(finite, table.settling_s[i_settle], inf),
        phases_unsettled=jnp.sum(~table.settled),
        worst_overshoot_at_s=table.edge_s[i_over],
        worst_settling_at_s=table.edge_s[i_settle],
        n_edges=n_edges,
        finite=finite,
    )


INDEX_NAMES: dict[str, tuple[str, ...]] = {
    "square": ("t_s_s", "e_s_pct", "delta_pct"),
    "sine": ("M_e_n", "mu_n", "sigma_n"),
    "staircase": (),
}
"""The paper's indices of each reference (Tables 3-4), in table order; the staircase is not
the paper's and has none."""

WHOLE_RUN_NAMES: dict[str, tuple[str, ...]] = {
    "square": ("overshoot_pct", "settling_s", "never_settled"),
    "staircase": ("overshoot_pct", "settling_s", "never_settled"),
    "sine": ("M_e_n", "never_settled"),
}
"""The whole-run indices of each reference, the ones specs judge (keys of :func:`indices`)."""

DETAIL_NAMES: dict[str, tuple[str, ...]] = {
    "square": ("phases_unsettled", "worst_overshoot_at_s", "worst_settling_at_s", "n_edges"),
    "staircase": ("phases_unsettled", "worst_overshoot_at_s", "worst_settling_at_s", "n_edges"),
    "sine": (),
}
"""Where the worst edge was and how many phases failed (also keys of :func:`indices`)."""


def names(reference: str) -> tuple[str, ...]:
    """Every index :func:`indices` returns for ``reference``, paper's first, no repeats."""
    out: list[str] = []
    for group in (INDEX_NAMES, WHOLE_RUN_NAMES, DETAIL_NAMES):
        out += [k for k in group[reference] if k not in out]
    return tuple(out)


DEFINITIONS: dict[str, str] = {
    "t_s_s": "Table 3 (square, first rising phase only): time after which |F - r| <= 5 % of A "
    "for the rest of the phase, s (inf: never settles)",
    "e_s_pct": "Table 3: |mean(F - r)| over the last 1 s of the first rising phase, % of A",
    "delta_pct": "Table 3: overshoot (max F - A) / A over the first rising phase, % (signed)",
    "M_e_n": "sine: max |F - r| over the whole run, N (Table 4)",
    "mu_n": "Table 4 (sine): mean(F - r) over the run, N",
    "sigma_n": "Table 4 (sine): standard deviation of F - r over the run, N",
    "overshoot_pct": "whole run, worst edge (both directions): peak of F beyond the new level "
    "in the step's direction, % of the step size S = |r after - r before| (signed)",
    "settling_s": "whole run, worst edge: time after the edge until |F - r| <= 5 % of S for "
    f"the rest of the phase, the band then held >= {SETTLE_HOLD_S:g} s (or half a shorter "
    "phase) before the next edge, s (inf: some phase never settles)",
    "never_settled": "some phase never settles, or the health verdict names an oscillation, "
    "a spectral peak or sustained saturation (the sine: the health part alone)",
    "phases_unsettled": "number of phases that never settle",
    "worst_overshoot_at_s": "time of the edge with the worst overshoot, s",
    "worst_settling_at_s": "time of the edge with the worst settling time, s",
    "n_edges": "edges judged (the first level counts: the run starts at rest)",
}
"""One line per index, for help texts and JSON output."""


# Jitted: called eagerly (reports, the API), these few dozen operations would each be a
# program of their own, compiled once and loaded from the persistent cache by every later
# run (about 3 ms each, inside a second run's 5 s compile budget); inside another jit this inlines.
@functools.partial(
    jax.jit, static_argnames=("reference", "force", "amplitude_n", "frequency_hz", "ts_s")
)
def indices(
    traj,
    reference: str,
    *,
    force: str = "force_n",
    amplitude_n: float = 4000.0,
    frequency_hz: float = 0.05,
    ts_s: float = 0.01,
) -> dict[str, jnp.ndarray]:
    """Every index of one closed-loop run: the one index function of hydrajax.

    The one diverged-run policy: a run that diverged (``traj.diverged`` latched at any
    sample: a non-finite output or |F| beyond the divergence force) or whose force is not
    finite has no indices: every one is ``inf`` (``never_settled`` True), never the small
    number a clipped blow-up could give.  Callers that print JSON turn ``inf`` into null.

    Args:
        traj: a ``Trajectory`` of one run (leaves (K,)); vmap for a batch.
        reference: "square", "staircase" or "sine".
        force: which force to judge: "force_n" (true, load cell) or "force_pipeline_n"
            (the controller's estimate).  The health part of ``never_settled`` always
            judges the true force: an oscillation of the load is one whatever is estimated.
        amplitude_n, frequency_hz: the reference's A and f (Table 3's first phase and the
            health verdict's thresholds).
        ts_s: sampling period, s (the health verdict's window length).

    Returns:
        dict with the :func:`names` keys, ``finite`` (all force samples finite) and
        ``diverged`` (the run diverged), each a scalar array.
    """
    if reference not in WHOLE_RUN_NAMES:
        raise ValueError(f"unknown reference {reference!r}; choose one of {tuple(WHOLE_RUN_NAMES)}")
    f = getattr(traj, force)
    values: dict[str, jnp.ndarray] = {}
    finite = jnp.all(jnp.isfinite(f))
    if reference == "square":
        table3 = square_metrics(traj.t_s, f, traj.force_ref_n, amplitude_n, frequency_hz)
        values.update(table3._asdict())
    if reference == "sine":
        values.update(sine_metrics(f, traj.force_ref_n)._asdict())
    unsettled = jnp.zeros((), bool)
    if reference in STEPPED_REFERENCES:
        step = step_metrics(traj.t_s, f, traj.force_ref_n)._asdict()
        unsettled = step["phases_unsettled"] > 0
        values.update(step)
    h = health_mod.health_arrays(traj, amplitude_n, frequency_hz, ts_s)
    values["never_settled"] = unsettled | h.oscillating | h.spectral_peak | h.saturating
    diverged = jnp.any(traj.diverged)
    bad = diverged | ~finite
    out: dict[str, jnp.ndarray] = {}
    for k in names(reference):
        v = values[k]
        if k == "never_settled":
            out[k] = v | bad
        elif k in ("phases_unsettled", "n_edges"):
            out[k] = v
        else:
            out[k] = jnp.where(bad, jnp.inf, v)
    out["finite"] = finite
    out["diverged"] = diverged
    return out

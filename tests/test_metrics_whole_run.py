"""Whole-run indices: every edge of a stepped reference judged, and "never settled"."""

import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydrajax import metrics
from hydrajax.closed_loop import Trajectory
from hydrajax.references import STAIRCASE_LEVELS, make_reference

A = 4000.0
TS = 0.01


def _traj(force: np.ndarray, ref: np.ndarray) -> Trajectory:
    """One run with the given true force and reference (other leaves zero, nothing
    saturated, the estimate equal to the truth)."""
    k = force.shape[0]
    zeros = np.zeros(k)
    fields = dict.fromkeys(Trajectory._fields, zeros)
    fields.update(
        t_s=np.arange(k) * TS,
        force_ref_n=ref,
        force_n=force,
        force_pipeline_n=force,
        saturated=zeros.astype(bool),
        measurement_held=zeros.astype(bool),
        finite=np.ones(k, bool),
        diverged=zeros.astype(bool),
    )
    return Trajectory(**{f: jnp.asarray(v) for f, v in fields.items()})


def _first_order(ref: np.ndarray, tau_s: float = 0.02) -> np.ndarray:
    """An exact first-order response to a stepped reference: no overshoot, settles fast."""
    out = np.zeros_like(ref)
    a = np.exp(-TS / tau_s)
    y = 0.0
    for k, r in enumerate(ref):
        y = a * y + (1.0 - a) * r
        out[k] = y
    return out


def _square() -> np.ndarray:
    return np.asarray(make_reference("square", 20.0).force_n)


def test_falling_edge_overshoot_is_judged_against_the_step():
    # A user's run: the rising edge clean, the falling edge (+4 -> -4 kN, at 10 s) dipping
    # to -5,591 N.  Table 3 (first rising phase) sees about 1 %; the whole run must see
    # (5591 - 4000) / 8000 = 19.9 % of the 8 kN step.
    ref = _square()
    force = _first_order(ref)
    t = np.arange(ref.size) * TS
    # Bumps 0.2 s after each edge, where the 20 ms lag has settled to 8 kN exp(-10) = 0.4 N:
    # 1.09 % above +4 kN at the rise, 1,591 N below -4 kN at the fall.
    force = force + 0.0109 * A * np.exp(-(((t - 0.2) / 0.01) ** 2))
    force = force - (5591.0 - 4000.0) * np.exp(-(((t - 10.2) / 0.01) ** 2))
    m = metrics.indices(_traj(force, ref), "square")
    k = int(np.argmin(force))
    want = (-4000.0 - force[k]) / 8000.0 * 100.0
    np.testing.assert_allclose(float(m["overshoot_pct"]), want, rtol=1e-12)
    assert 19.0 < float(m["overshoot_pct"]) < 21.5  # "about 20 %"
    assert float(m["worst_overshoot_at_s"]) == pytest.approx(10.0, abs=1e-9)
    assert float(m["delta_pct"]) < 1.5  # Table 3 sees the rising edge only
    assert int(m["n_edges"]) == 2


def test_oscillation_whose_last_sample_is_in_band_is_never_settled():
    # A 15 Hz oscillation growing through the 5 % band (200 N of the 4 kN step) in the
    # first phase: its last sample happens to lie inside the band.  Table 3 reports a
    # finite t_s of about 9.99 s; the whole run must call it never settled.
    ref = _square()[:1000]  # the first phase only
    t = np.arange(ref.size) * TS
    amp = 50.0 + 300.0 * t / 10.0  # 50 -> 350 N: above the band for the last seconds
    osc = amp * np.sin(2 * np.pi * 15.0 * t)
    osc[-1] = 0.0  # the last sample in the band
    force = _first_order(ref) + osc
    m = metrics.indices(_traj(force, ref), "square")
    assert np.isfinite(float(m["t_s_s"])) and float(m["t_s_s"]) > 9.9  # Table 3 is fooled
    assert bool(m["never_settled"])
    assert np.isinf(float(m["settling_s"]))
    assert int(m["phases_unsettled"]) == 1


def test_clean_response_settles_every_staircase_edge():
    ref = np.asarray(make_reference("staircase", 20.0).force_n)
    force = _first_order(ref)
    m = metrics.indices(_traj(force, ref), "staircase")
    assert int(m["n_edges"]) == len(STAIRCASE_LEVELS)
    assert not bool(m["never_settled"])
    # A first-order lag never overshoots: the peak beyond each level is <= 0.
    assert float(m["overshoot_pct"]) <= 0.0
    # 5 % band of a first-order response with tau = 20 ms: ln(20) tau = 60 ms, on the
    # 10 ms grid 70 ms at most.
    assert 0.05 <= float(m["settling_s"]) <= 0.07 + 1e-9


def test_staircase_has_every_edge_size_in_both_directions():
    ref = np.asarray(make_reference("staircase", 20.0).force_n)
    prev = np.concatenate([[0.0], ref[:-1]])
    steps = (ref - prev)[ref != prev]
    sizes = sorted({round(float(s)) for s in steps})
    assert sizes == [-8000, -4000, -2000, 2000, 4000, 8000]  # A = 4 kN
    assert np.max(np.abs(ref)) == A


@settings(max_examples=30, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 10_000),
    noise=st.floats(0.0, 300.0),
)
def test_phase_table_matches_a_plain_loop(seed, noise):
    # The per-phase reductions against a plain Python loop over phases.
    ref = np.asarray(make_reference("staircase", 8.0).force_n)
    rng = np.random.default_rng(seed)
    force = _first_order(ref) + noise * rng.standard_normal(ref.size)
    table = metrics.phase_table(jnp.arange(ref.size) * TS, jnp.asarray(force), jnp.asarray(ref))
    prev = np.concatenate([[0.0], ref[:-1]])
    starts = list(np.flatnonzero(ref != prev)) + [ref.size]
    hold = round(metrics.SETTLE_HOLD_S / TS)
    for p, (a, b) in enumerate(zip(starts[:-1], starts[1:], strict=True)):
        step = ref[a] - prev[a]
        err = force[a:b] - ref[a:b]
        want_over = np.max(np.sign(step) * err) / abs(step) * 100.0
        out = np.flatnonzero(np.abs(err) > 0.05 * abs(step))
        need = max(min(hold, (b - a) // 2), 1)
        if out.size == 0:
            want_ts = 0.0
        elif (b - a - 1) - out[-1] >= need:
            want_ts = (out[-1] + 1) * TS
        else:
            want_ts = np.inf
        # Sums and maxima of float64 samples: exact up to the time grid's rounding.
        np.testing.assert_allclose(float(table.overshoot_pct[p]), want_over, rtol=1e-12)
        np.testing.assert_allclose(float(table.settling_s[p]), want_ts, rtol=1e-9, atol=1e-12)
    assert int(np.sum(np.asarray(table.valid))) == len(starts) - 1


def test_sine_never_settled_comes_from_the_health_verdict():
    ref = np.asarray(make_reference("sine", 20.0).force_n)
    t = np.arange(ref.size) * TS
    calm = metrics.indices(_traj(ref + 5.0, ref), "sine")
    assert not bool(calm["never_settled"])
    # 150 N at 15 Hz over the last second: above the health verdict's 40 N spectral line.
    ringing = ref + 150.0 * np.sin(2 * np.pi * 15.0 * t) * (t >= 18.0)
    assert bool(metrics.indices(_traj(ringing, ref), "sine")["never_settled"])


def test_diverged_run_has_no_indices():
    ref = _square()
    force = _first_order(ref)
    force[500:] = np.nan
    m = metrics.indices(_traj(force, ref), "square")
    assert np.isinf(float(m["overshoot_pct"])) and np.isinf(float(m["settling_s"]))
    assert bool(m["never_settled"])

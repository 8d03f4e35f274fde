"""The reference's edge shaping (``edge_shaping_tau_s``, ``controller.shape_reference``)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax.control.controller import EdgeShapingState, shape_reference
from hydrajax.references import make_reference

TS_S = 0.01


def _shape(ref, tau_s, start_n=0.0):
    """Run shape_reference over a whole reference; (shaped, shaped rate)."""
    zero = jnp.zeros(())
    first = jnp.arange(ref.force_n.shape[0]) == 0

    def step(state, x):
        tau, ts = jnp.asarray(tau_s), jnp.asarray(TS_S)
        state, f, rate = shape_reference(state, x[0], x[1], tau, ts, x[2])
        return state, (f, rate)

    init = EdgeShapingState(jnp.asarray(start_n), zero, zero)
    _, (f, rate) = jax.lax.scan(step, init, (ref.force_n, ref.rate_n_per_s, first))
    return np.asarray(f), np.asarray(rate)


def test_a_smooth_reference_passes_without_lag():
    """The stated sine: the trapezoidal jump is O(Ts^3 r'''), 1e-5 N per sample."""
    ref = make_reference("sine", 20.0, TS_S)
    f, rate = _shape(ref, 0.03)
    # 1e-3 N: 2,000 samples of at most 1e-5 N each, decaying with a = 0.72 (the residue
    # holds about 1 / (1 - a) = 3.5 samples' worth), against a 4 kN sine.
    np.testing.assert_allclose(f, np.asarray(ref.force_n), atol=1e-3)
    # The rate differs by residue / tau: 1e-3 N / 0.03 s.
    np.testing.assert_allclose(rate, np.asarray(ref.rate_n_per_s), atol=0.05)


def test_an_edge_becomes_a_first_order_approach():
    """The square from rest: sample k follows A (1 - exp(-(k + 1) Ts / tau)), and the
    rate fed forward is that approach's exact derivative."""
    tau = 0.04
    ref = make_reference("square", 20.0, TS_S)
    f, rate = _shape(ref, tau)
    a = float(ref.force_n[0])
    k = np.arange(50)
    expected = a * (1.0 - np.exp(-(k + 1) * TS_S / tau))
    # 1e-9 N: the same recursion in float64, a few ulp of 4 kN per sample.
    np.testing.assert_allclose(f[:50], expected, atol=1e-9)
    np.testing.assert_allclose(rate[:50], a * np.exp(-(k + 1) * TS_S / tau) / tau, rtol=1e-12)
    # The falling edge at 10 s: -2A, the same approach from +A.
    i = int(round(10.0 / TS_S))
    assert float(ref.force_n[i]) == -a and float(ref.force_n[i - 1]) == a
    np.testing.assert_allclose(f[i], a - 2 * a * (1 - np.exp(-TS_S / tau)), rtol=1e-12)
    # Shaped, the edge never goes beyond its new level (a first-order approach).
    assert np.all(f[i:] >= -a - 1e-9)


def test_off_is_the_reference_itself():
    """tau = 0: bit for bit the reference and its rate, also from a rest force of 30 N."""
    for name in ("square", "sine", "staircase"):
        ref = make_reference(name, 20.0, TS_S)
        f, rate = _shape(ref, 0.0, start_n=30.0)
        np.testing.assert_array_equal(f, np.asarray(ref.force_n))
        np.testing.assert_array_equal(rate, np.asarray(ref.rate_n_per_s))

"""Robust tuning loss: spec penalties, the risk measure, its gradient.

The penalty and risk tests run on synthetic trajectories (no simulation): a spec's
violation is a function of the force signal alone.  One closed-loop test checks the
gradient of the whole robust loss (sampled rigs with friction, mismatch and sensor noise)
against central differences.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydrajax import gains_io
from hydrajax.closed_loop import Trajectory
from hydrajax.references import AMPLITUDE_N, make_reference
from hydrajax.scenarios import UncertaintyRanges, sample_scenarios
from hydrajax.specs import Specs
from hydrajax.tune import robust
from hydrajax.tune.params import to_unconstrained

A = AMPLITUDE_N
TS = 0.01


def _traj(square_force: np.ndarray, sine_force: np.ndarray, u=None) -> Trajectory:
    """A (2, 1, K) robust trajectory with the given true forces (other leaves zero)."""
    k = square_force.shape[0]
    t = np.arange(k) * TS
    refs = [np.asarray(make_reference(r, k * TS).force_n) for r in robust.ROBUST_REFERENCES]
    force = np.stack([square_force, sine_force])[:, None, :]
    ref = np.stack(refs)[:, None, :]
    zeros = np.zeros_like(force)
    fields = dict.fromkeys(Trajectory._fields, zeros)
    fields.update(
        t_s=np.broadcast_to(t, force.shape),
        force_ref_n=ref,
        force_n=force,
        u_ma=zeros if u is None else np.broadcast_to(u, force.shape),
        saturated=zeros.astype(bool),
        measurement_held=zeros.astype(bool),
        finite=np.ones_like(force, bool),
        diverged=zeros.astype(bool),
    )
    return Trajectory(**{f: jnp.asarray(v) for f, v in fields.items()})


def _clean(k: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """Forces that meet every default spec: a first-order step (tau 20 ms) and the sine."""
    t = np.arange(k) * TS
    square = A * (1.0 - np.exp(-t / 0.02))
    sine = np.asarray(make_reference("sine", k * TS).force_n) + 10.0
    return square, sine


SETTINGS = robust.RobustSettings()


def test_violations_are_zero_when_every_spec_holds():
    v, perf, diverged = robust.spec_violations(_traj(*_clean()), SETTINGS)
    assert v.shape == (1, len(SETTINGS.specs.active))
    np.testing.assert_array_equal(np.asarray(v), 0.0)  # exactly zero: an exact penalty
    assert not bool(diverged[0]) and np.all(np.asarray(perf) > 0)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    overshoot=st.floats(0.0, 1.0),  # peak above A, as a fraction of A
    ripple=st.floats(0.0, 0.3),  # settled error amplitude, fraction of A
    sine_bias=st.floats(0.0, 500.0),  # N added to the sine's error
)
def test_each_violation_is_zero_inside_its_spec_and_grows_outside(overshoot, ripple, sine_bias):
    square, sine = _clean()
    t = np.arange(square.size) * TS
    # Overshoot: a bump at 50 ms; ripple: a settled 10 Hz error from 0.3 s on.
    square = square + overshoot * A * np.exp(-(((t - 0.05) / 0.01) ** 2))
    square = square + ripple * A * np.sin(2 * np.pi * 10 * t) * (t >= 0.3)
    sine = sine + sine_bias
    v = np.asarray(robust.spec_violations(_traj(square, sine), SETTINGS)[0][0])
    names = SETTINGS.specs.active
    peak_pct = 100.0 * (np.max(square) / A - 1.0)
    me = np.max(np.abs(sine - np.asarray(make_reference("sine", 1.0).force_n)))
    expect_zero = {
        "overshoot_pct": peak_pct <= SETTINGS.specs.overshoot_pct,
        "settling_time_s": ripple * 1.0 <= 0.05,  # |ripple sin| stays inside the 5 % band
        "sine_max_error_n": me <= SETTINGS.specs.sine_max_error_n,
    }
    for name, zero in expect_zero.items():
        value = v[names.index(name)]
        assert value >= 0.0
        if zero:
            assert value == 0.0, name
        elif name != "settling_time_s" or ripple > 0.06:
            # Clearly outside (the ripple's peaks must poke out of the band at samples).
            assert value > 0.0, name
    # Growth: a larger violation gives a larger penalty (monotone in each input).
    worse = np.asarray(
        robust.spec_violations(_traj(square + 0.1 * A * (t > 0.3), sine + 100.0), SETTINGS)[0][0]
    )
    assert worse[names.index("sine_max_error_n")] > v[names.index("sine_max_error_n")]
    assert worse[names.index("settling_time_s")] >= v[names.index("settling_time_s")]


def test_diverged_rig_gets_the_fixed_violation_and_finite_terms():
    square, sine = _clean()
    square[40:] = np.nan
    v, perf, diverged = robust.spec_violations(_traj(square, sine), SETTINGS)
    assert bool(diverged[0])
    np.testing.assert_array_equal(np.asarray(v), robust.DIVERGED_VIOLATION)
    assert np.all(np.isfinite(np.asarray(perf)))


def test_command_rms_spec_uses_the_larger_run():
    square, sine = _clean()
    s = robust.RobustSettings(specs=Specs(command_rms_ma=2.0))
    ok = robust.spec_violations(_traj(square, sine, u=np.full(square.size, 1.5)), s)[0]
    bad = robust.spec_violations(_traj(square, sine, u=np.full(square.size, 3.0)), s)[0]
    i = s.specs.active.index("command_rms_ma")
    assert float(ok[0, i]) == 0.0
    np.testing.assert_allclose(float(bad[0, i]), 0.5, rtol=1e-12)  # (3 - 2) / 2


@pytest.mark.parametrize("alpha", [0.1, 0.25, 0.5, 1.0])
def test_cvar_is_the_mean_of_the_worst_fraction(alpha):
    losses = jnp.asarray([3.0, 1.0, 7.0, 2.0, 5.0, 4.0, 6.0, 0.5])
    s = robust.RobustSettings(cvar_alpha=alpha)
    m = math.ceil(alpha * losses.size)
    want = np.mean(np.sort(np.asarray(losses))[::-1][:m])
    np.testing.assert_allclose(float(robust.risk_of(losses, s)), want, rtol=1e-15)
    # A risk measure sits between the mean and the max.
    assert float(jnp.mean(losses)) <= float(robust.risk_of(losses, s)) <= float(jnp.max(losses))


def test_soft_worst_brackets_mean_and_max():
    losses = jnp.asarray([1.0, 2.0, 3.0])
    s = robust.RobustSettings(risk="soft_worst", temperature=0.05)
    value = float(robust.risk_of(losses, s))
    # T log(mean exp(l/T)) is within T log(n) of the max, above the mean.
    assert 2.0 <= value <= 3.0 and 3.0 - value <= 0.05 * math.log(3) + 1e-12


def test_settings_are_validated():
    with pytest.raises(ValueError, match="unknown risk"):
        robust.RobustSettings(risk="max")
    with pytest.raises(ValueError, match="cvar_alpha"):
        robust.RobustSettings(cvar_alpha=0.0)


# slow: the robust value-and-grad over rigs with noise and friction (2 min compile)
@pytest.mark.slow
def test_robust_gradient_matches_central_differences():
    # Two sampled rigs (mismatch, friction, sensor noise; no quantisation: a rounded reading
    # is piecewise constant in the gains, so finite differences would see its steps while
    # the gradient passes straight through), 0.5 s square + sine, EFABC baseline.  The
    # same rigs and noise for every evaluation (common random numbers).
    ranges = UncertaintyRanges(quant_x_p_m=(0.0, 0.0))
    scen = sample_scenarios(jax.random.PRNGKey(7), 2, ranges)
    batch = robust.make_robust_batch(scen, 0.5)
    base = gains_io.load_preset("baseline", "efabc")
    z0, spec = to_unconstrained(base, "efabc")
    # Specs scaled so that the short, untuned runs violate some and meet others: every
    # term of the loss carries gradient.
    s = robust.RobustSettings(specs=Specs(overshoot_pct=20.0, settling_time_s=0.3))
    scales = robust.start_scales(base, batch, settings=s)
    (j, aux), g = robust.robust_loss_and_grad(z0, base, batch, scales, spec=spec, settings=s)
    g = np.asarray(g)
    assert np.isfinite(float(j)) and np.all(np.isfinite(g)) and int(aux.n_diverged) == 0
    f = jax.jit(lambda z: robust.robust_objective(z, base, batch, scales, spec, s)[0])
    # The three coordinates with the largest gradient (a zero one would test nothing).
    for i in np.argsort(-np.abs(g))[:3]:
        h = 1e-5  # unconstrained (log) coordinates: a 1e-5 relative change of a gain
        e = jnp.zeros_like(z0).at[i].set(h)
        fd = (float(f(z0 + e)) - float(f(z0 - e))) / (2 * h)
        # Central differences: O(h^2) truncation plus the closed loop's rounding lifted by
        # 1/h (~1e-9 here); 1e-4 relative to the largest component.
        assert abs(fd - g[i]) <= 1e-4 * np.max(np.abs(g)), (i, fd, g[i])

"""Closed loop: baseline stability, adaptation, gradients, vmap, references."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import metrics
from hydrajax._pytree import broadcast_batch, replace
from hydrajax.closed_loop import simulate_closed_loop, simulate_closed_loop_batch
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams
from hydrajax.physics.fluid import fluid_at_depth
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.references import make_reference

DEPTHS_M = (0.0, 4500.0, 11000.0)
A_N = 4000.0


def test_references_match_spec():
    sq = make_reference("square", 20.0)
    t = np.arange(2000) * 0.01
    assert np.all(np.asarray(sq.force_n)[t < 10.0] == A_N)
    assert np.all(np.asarray(sq.force_n)[t >= 10.0] == -A_N)
    assert np.all(np.asarray(sq.rate_n_per_s) == 0.0)
    si = make_reference("sine", 20.0)
    # Analytic derivative vs central difference of the analytic sine: O(Ts^2) = 2e-4 rel.
    fd = np.gradient(np.asarray(si.force_n), 0.01)
    np.testing.assert_allclose(np.asarray(si.rate_n_per_s)[1:-1], fd[1:-1], rtol=0, atol=0.05)
    with pytest.raises(ValueError, match="unknown reference"):
        make_reference("triangle")


def test_metrics_on_synthetic_signals():
    t = jnp.arange(2000) * 0.01
    r = make_reference("square").force_n
    f = A_N * (1.0 - jnp.exp(-t / 0.5)) * (t < 10.0) - A_N * (t >= 10.0)
    m = metrics.square_metrics(t, f, r)
    # 5 % band reached at t = 0.5 ln 20 = 1.498 s: first sample inside is 1.50 s.
    np.testing.assert_allclose(m.t_s_s, 1.50, atol=1e-9)
    assert float(m.delta_pct) < 0.0 and float(m.e_s_pct) < 1e-6
    never = metrics.square_metrics(t, 0.5 * r, r)
    assert np.isinf(never.t_s_s)
    s = metrics.sine_metrics(r + 10.0, r)
    np.testing.assert_allclose([s.M_e_n, s.mu_n, s.sigma_n], [10.0, 10.0, 0.0], atol=1e-9)
    bad = metrics.sine_metrics(r.at[5].set(jnp.nan), r)
    assert not bool(bad.finite) and np.isinf(bad.M_e_n)  # divergence is flagged, not NaN


@pytest.fixture(scope="module")
def baseline_runs():
    """Baseline gains (the dataclass defaults) at 3 depths x 2 references, per controller."""
    plants = jax.vmap(plant_params_at_depth)(jnp.asarray(DEPTHS_M))
    out = {}
    for kind in CONTROLLER_KINDS:
        c = ControllerParams(kind=kind)
        for ref in ("square", "sine"):
            reference = make_reference(ref)
            out[kind, ref] = jax.vmap(lambda p, c=c, r=reference: simulate_closed_loop(p, c, r))(
                plants
            )
    return out


@pytest.mark.parametrize("kind", CONTROLLER_KINDS)
# slow: 3 controllers x 2 references x 3 depths, 20 s (51 s)
@pytest.mark.slow
def test_baseline_gains_are_stable_at_all_depths(baseline_runs, kind):
    for ref in ("square", "sine"):
        tr = baseline_runs[kind, ref]
        err = np.asarray(tr.force_n - tr.force_ref_n)
        assert np.all(np.isfinite(err))
        # Acceptance: no sustained oscillation, error std over the last 5 s below 25 % of A.
        assert np.all(err[:, -500:].std(axis=1) < 0.25 * A_N), (kind, ref)
    sine = baseline_runs[kind, "sine"]
    m = jax.vmap(metrics.sine_metrics)(sine.force_n, sine.force_ref_n)
    if kind == "efabc":
        assert np.all(np.asarray(m.M_e_n) < 400.0)  # acceptance: EFABC sine M_e < 400 N


# slow: shares them
@pytest.mark.slow
def test_pipeline_force_tracks_true_force_in_closed_loop(baseline_runs):
    tr = baseline_runs["efabc", "sine"]
    est_err = np.abs(np.asarray(tr.force_pipeline_n - tr.force_n)).max()
    port_err = np.abs(np.asarray(tr.force_valve_port_n - tr.force_n)).max()
    assert est_err < 0.1 * port_err  # the paper's Figs. 8-10 point, measured here ~100x


# slow: (50 s)
@pytest.mark.slow
def test_adaptation_helps_against_a_stiffer_oil():
    # At 11,000 m, true beta_e 1.8x the oil the controller assumes.  Measured on the fitted
    # truth lines: adaptation helps at 11,000 m (13.5 vs 24.7 N) and against a
    # softer oil at 0 m (x0.6: 3.6 vs 27.3 N), but not against x1.8 at 0 m (9.73 vs 9.72 N;
    # with the old jw truth lines it did there, 11.4 vs 16.0 N), so the check runs deep.
    nominal = fluid_at_depth(11000.0)
    truth = replace(nominal, beta_e_pa=1.8 * nominal.beta_e_pa)
    plant = PlantParams(fluid=truth)
    ref = make_reference("sine", 40.0)  # two periods: the second shows the adapted loop
    runs = {}
    for adapt in (True, False):
        c = ControllerParams(kind="eabc", adapt=adapt)
        runs[adapt] = simulate_closed_loop(plant, c, ref, controller_fluid=nominal)
    second = slice(2000, None)
    me = {
        a: float(np.max(np.abs(np.asarray(tr.force_n - tr.force_ref_n)[second])))
        for a, tr in runs.items()
    }
    # Over the second period; measured 13.5 vs 24.7 N, so a 20 % margin is far from noise.
    assert me[True] < 0.8 * me[False]
    g = ControllerParams().backstepping
    th4, th5 = np.asarray(runs[True].theta4_hat), np.asarray(runs[True].theta5_hat)
    assert np.all((th4 >= g.theta4_min) & (th4 <= g.theta4_max))  # projection holds
    assert np.all((th5 >= g.theta5_min) & (th5 <= g.theta5_max))
    assert np.ptp(th5) > 0.0  # it really adapted


@pytest.mark.parametrize("how", ["vmap", "batch_last"])
# slow: (27 s); batched against a loop stays for the sweep (test_sweep.py)
@pytest.mark.slow
def test_batched_over_depths_equals_separate_calls(how):
    ref = make_reference("sine", 1.0)
    c = ControllerParams(kind="efabc")
    n = len(DEPTHS_M)
    plants = jax.vmap(plant_params_at_depth)(jnp.asarray(DEPTHS_M))
    if how == "vmap":
        batched = jax.vmap(lambda p: simulate_closed_loop(p, c, ref))(plants)
    else:  # the fast path every batched job uses; a chunk of 2 exercises the blocking
        batched = simulate_closed_loop_batch(
            plants, broadcast_batch(c, n), broadcast_batch(ref, n), chunk_size=2
        )
    for i, z in enumerate(DEPTHS_M):
        one = simulate_closed_loop(plant_params_at_depth(z), c, ref)
        # XLA fuses the two programs differently, so other a*b + c become FMAs and batched
        # linear algebra reorders sums: chamber pressures differ by ~1e-14 relative, the
        # rest-state solve (condition ~1e4, slow observer mode) and the cancellation in
        # A1 P1 - A2 P2 (7e6 Pa each) lift that to ~1e-10 of A in force (measured
        # 1.05e-10 A for vmap).  1e-9 A = 4 uN still catches any real coupling of runs.
        np.testing.assert_allclose(batched.force_n[i], one.force_n, rtol=0, atol=1e-9 * A_N)
        np.testing.assert_allclose(batched.u_ma[i], one.u_ma, rtol=0, atol=1e-9)


# slow: compiles every controller kind's closed loop once more (81 s)
@pytest.mark.slow
def test_changing_gain_values_does_not_recompile(xla_compiles):
    ref = make_reference("sine", 0.2)
    p = plant_params_at_depth(0.0)
    c = ControllerParams(kind="efabc")
    simulate_closed_loop(p, c, ref)
    before = simulate_closed_loop._cache_size()
    # Gains are pytree leaves: a new value of the same type reuses the compiled loop.
    c2 = replace(c, backstepping=replace(c.backstepping, k1_per_s=12.0, kappa=0.5))
    simulate_closed_loop(p, c2, ref)
    assert simulate_closed_loop._cache_size() == before
    # The batched fast path too, with new gains and new depths of the same batch size.
    n = 2
    plants = jax.vmap(plant_params_at_depth)(jnp.asarray([0.0, 4500.0]))
    refs = broadcast_batch(ref, n)
    # It is two programs (prepare_batch, run_from_start): count every compilation.
    other = jax.vmap(plant_params_at_depth)(jnp.asarray([1000.0, 11000.0]))
    ctrls = broadcast_batch(c, n), broadcast_batch(c2, n)
    simulate_closed_loop_batch(plants, ctrls[0], refs)
    before = len(xla_compiles)
    simulate_closed_loop_batch(other, ctrls[1], refs)
    assert len(xla_compiles) == before


# slow: (12 s)
@pytest.mark.slow
def test_nan_measurement_is_held_not_propagated():
    from hydrajax.control.controller import controller_init, controller_step
    from hydrajax.control.model import controller_model
    from hydrajax.control.sensors import Measurement

    p = plant_params_at_depth(4500.0)
    model = controller_model(p)
    ctrl = ControllerParams(kind="efabc")
    good = Measurement(jnp.asarray(0.0), jnp.asarray(6.637e6), jnp.asarray(8.363e6))
    s = controller_init(ctrl, model, good)
    s, u_good, _ = controller_step(s, good, 1000.0, 0.0, ctrl, model)
    dropout = good._replace(p1s_pa=jnp.asarray(jnp.nan))
    s2, u, diag = controller_step(s, dropout, 1000.0, 0.0, ctrl, model)
    # A pressure-sensor drop-out: the last good reading is used and the sample flagged.
    assert bool(diag.measurement_held) and np.isfinite(float(u))
    assert all(np.all(np.isfinite(np.asarray(x))) for x in jax.tree_util.tree_leaves(s2))

"""The benchmark's yardstick: the batch-last open-loop plant and the numba plant.

Both must compute the same thing as ``simulate_open_loop``; otherwise the speed ratio
``hydrajax bench`` reports compares different work.
"""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.simulate import SimConfig, simulate_open_loop, simulate_open_loop_batch
from hydrajax.studies import compiled_baseline

DEPTHS_M = jnp.array([0.0, 5500.0, 11000.0])


def _commands(horizon_s: float, ts_s: float = 0.01) -> jnp.ndarray:
    """(3, K) valve commands that open both metering edges and saturate (12 mA > 10 mA)."""
    t = jnp.arange(round(horizon_s / ts_s)) * ts_s
    base = 3.0 * jnp.sin(2 * jnp.pi * 5.0 * t) + jnp.where(t > 0.5 * horizon_s, 1.0, -1.0)
    return jnp.stack([base, -base, 4.0 * base])


# The benchmark's blocks (64 and more) use "leaves"; "flat" (blocks <= 16) is the slow stage's.
@pytest.mark.parametrize("layout", [pytest.param("flat", marks=pytest.mark.slow), "leaves"])
def test_open_loop_batch_equals_vmap_of_one_run(layout):
    """simulate_open_loop_batch (batch-last, blocks) == vmap(simulate_open_loop).

    Same arithmetic in another memory layout; XLA may fuse the leaf-by-leaf stages
    differently, so rounding-level differences over 0.2 s (800 RK4 steps) are allowed:
    1e-10 of the force scale (the chambers' ~1e4-1e5 N), far below any physics effect.
    """
    params = jax.vmap(plant_params_at_depth)(DEPTHS_M)
    u = _commands(0.2)
    config = SimConfig(state_layout=layout)
    one = jax.vmap(lambda p, uk: simulate_open_loop(p, uk, config).outputs)(params, u)
    # chunk_size 2: three runs in two blocks, the last padded (map_in_blocks).
    batch = simulate_open_loop_batch(params, u, config, chunk_size=2)
    scale = float(jnp.max(jnp.abs(one.force_n)))
    assert float(jnp.max(jnp.abs(batch.force_n - one.force_n))) <= 1e-10 * scale
    np.testing.assert_allclose(batch.p1s_pa, one.p1s_pa, rtol=0, atol=1e-10 * 15e6)
    np.testing.assert_allclose(batch.x_p_m, one.x_p_m, rtol=0, atol=1e-10 * 1e-3)


def test_open_loop_batch_refuses_bad_arguments():
    params = jax.vmap(plant_params_at_depth)(DEPTHS_M)
    with pytest.raises(ValueError, match="devices"):
        simulate_open_loop_batch(params, _commands(0.02), devices=0)
    with pytest.raises(ValueError, match=r"u_ma must be \(B, K\) with B = 3"):
        simulate_open_loop_batch(params, _commands(0.02)[:2])
    with pytest.raises(ValueError, match="u_ma must be"):
        simulate_open_loop_batch(params, _commands(0.02)[0])
    with pytest.raises(ValueError, match="params must be a batch"):
        simulate_open_loop_batch(plant_params_at_depth(0.0), _commands(0.02))
    with pytest.raises(ValueError, match="chunk_size"):
        simulate_open_loop_batch(params, _commands(0.02), chunk_size=0)


@pytest.mark.slow  # numba compiles its parallel kernel (~20 s cold) beside the JAX reference
def test_numba_plant_agrees_with_jax_to_1e9_over_one_second():
    """The compiled plant's force within 1e-9 relative of the JAX plant over 1 s.

    Same rhs, same operation order, IEEE arithmetic on both sides (fastmath off); the
    differences left are XLA's own rounding choices (e.g. rsqrt), ~1e-13 per step, which
    the lightly damped line modes carry but do not amplify over 4000 RK4 steps.
    Relative to the largest |F| of the run.  One-core and prange kernels both checked.
    """
    pytest.importorskip("numba")
    params = jax.vmap(plant_params_at_depth)(DEPTHS_M)
    u = _commands(1.0)
    config = SimConfig()
    ref = jax.vmap(lambda p, uk: simulate_open_loop(p, uk, config).outputs.force_n)(params, u)
    ref = np.asarray(ref)
    arrays = compiled_baseline.plant_arrays(params)
    for parallel in (False, True):
        got = compiled_baseline.simulate_force(
            arrays, np.asarray(u), config.ts_s, config.n_substeps, parallel=parallel
        )
        rel = np.max(np.abs(got - ref), axis=1) / np.max(np.abs(ref), axis=1)
        assert np.all(rel <= 1e-9), (parallel, rel)
    # Not a trivially quiet run: the force swings by kN (the commands saturate).
    assert np.all(np.ptp(ref, axis=1) > 1e3)


def test_numba_plant_refuses_bad_arguments():
    pytest.importorskip("numba")
    params = jax.vmap(plant_params_at_depth)(DEPTHS_M[:1])
    arrays = compiled_baseline.plant_arrays(params)
    with pytest.raises(ValueError, match="u_ma must be"):
        compiled_baseline.simulate_force(arrays, np.zeros((2, 5)), 0.01, 40)
    with pytest.raises(ValueError, match="n_substeps"):
        compiled_baseline.simulate_force(arrays, np.zeros((1, 5)), 0.01, 0)

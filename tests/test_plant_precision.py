"""``SimConfig.plant_precision="float32"``: the plant's RK4 substeps in float32, the
controller and the trajectory in float64 ("float32 forward with float64 where it
matters").

The whole-float32 closed loop is not an option: its force departs from float64's by up
to 317 N (5-317 N per run) on a 2 s sine at batch 8 from the first samples on (the
controller's arithmetic; the open-loop plant alone agrees to 0.02 N), so only the plant
goes to float32 (`experiments/results/float32_closed_loop.md`).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.faults import FaultScenario
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import SimConfig

DEPTHS_M = (0.0, 4500.0, 11000.0)
BUDGET_N = 0.4  # model.md §6: the default integration's force error budget, 1e-4 x 4000 N


def _runs(config: SimConfig, horizon_s: float = 1.0, gains=None):
    b = len(DEPTHS_M)
    plants = jax.vmap(plant_params_at_depth)(jnp.asarray(DEPTHS_M))
    ctrl = broadcast_batch(gains or gains_io.load_preset("baseline", "efabc"), b)
    ref = broadcast_batch(make_reference("sine", horizon_s), b)
    return simulate_closed_loop_batch(plants, ctrl, ref, config=config)


def test_float32_plant_stays_within_the_integration_budget():
    full = _runs(SimConfig())
    mixed = _runs(SimConfig(plant_precision="float32"))
    # What the caller gets is the default float: the controller ran in float64.
    assert mixed.force_n.dtype == jnp.float64
    assert mixed.u_ma.dtype == jnp.float64
    assert not bool(jnp.any(mixed.diverged))
    # float32 rounding of the plant (eps 6e-8 of ~2e7 Pa chamber pressures, 4000 RK4
    # substeps) against the 0.4 N budget that the 40-substep discretisation itself uses
    # 0.10-0.15 N of (experiments/results/substep_study.md); measured 0.11 N at 2 s.
    err = float(jnp.max(jnp.abs(mixed.force_n - full.force_n)))
    assert 0.0 < err < BUDGET_N  # > 0: the float32 path did run


def test_float32_plant_gradient_is_parallel_to_float64():
    base = gains_io.load_preset("baseline", "efabc")

    def loss(bandwidth, config):
        gains = dataclasses.replace(base, w0_rad_per_s=bandwidth)
        tr = _runs(config, 0.5, gains)
        return jnp.mean((tr.force_n - tr.force_ref_n) ** 2)

    w0 = jnp.asarray(base.w0_rad_per_s)
    g64 = jax.grad(loss)(w0, SimConfig())
    g32 = jax.grad(loss)(w0, SimConfig(plant_precision="float32"))
    # One scalar: "parallel" is the same sign and size.  The float32 plant moves the force
    # by up to ~0.1 N against tracking errors of ~50 N (2e-3 of them), so the loss, and its
    # gradient, move by a few 1e-3 (measured 2.4e-3); a dropped or mis-signed cotangent
    # would be off by order 1.  (The robust main-job loss: cosine 0.99999999, README.)
    assert np.isfinite(float(g32))
    np.testing.assert_allclose(float(g32), float(g64), rtol=1e-2)


def test_bad_plant_precision_and_faults_are_refused():
    with pytest.raises(ValueError, match="plant_precision"):
        SimConfig(plant_precision="float16")
    plants = jax.vmap(plant_params_at_depth)(jnp.asarray([0.0]))
    ctrl = broadcast_batch(gains_io.load_preset("baseline", "efabc"), 1)
    ref = broadcast_batch(make_reference("sine", 0.1), 1)
    with pytest.raises(ValueError, match="fault"):
        simulate_closed_loop_batch(
            plants,
            ctrl,
            ref,
            config=SimConfig(plant_precision="float32"),
            faults=FaultScenario(),
        )


def test_a_robust_job_can_train_on_the_float32_plant():
    from hydrajax.scenarios import sample_scenarios
    from hydrajax.tune import config as cfg
    from hydrajax.tune import robust_loop

    rc = cfg.robust_from_dict({"training_plant_precision": "float32"})
    assert rc.training_plant_precision == "float32"
    assert cfg.robust_from_dict({}).training_plant_precision == "default"
    with pytest.raises(cfg.ConfigError, match="training_plant_precision"):
        cfg.robust_from_dict({"training_plant_precision": "float16"})
    # The training batches carry it; the default job's are the default SimConfig (the
    # same compiled program as before the option existed).
    config = dataclasses.replace(cfg.default_config(), robust=rc)
    rigs = sample_scenarios(jax.random.PRNGKey(0), 2, rc.uncertainty)
    assert robust_loop.training_batch(config, rigs, 0.5).sim.plant_precision == "float32"
    default = robust_loop.training_batch(cfg.default_config(), rigs, 0.5)
    assert default.sim == SimConfig()

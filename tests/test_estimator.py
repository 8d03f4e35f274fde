"""Pipeline-model chamber-pressure estimate vs the truth on open-loop runs (model.md §8)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.control import estimator as est
from hydrajax.control.model import controller_model
from hydrajax.control.sensors import Measurement
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.simulate import simulate_open_loop


def run_front_end(depth_m, inflow_model="velocity_compression", freq_hz=5.0, amp_ma=0.3):
    params = plant_params_at_depth(depth_m)
    t = np.arange(300) * 0.01
    res = simulate_open_loop(params, jnp.asarray(amp_ma * np.sin(2 * np.pi * freq_hz * t)))
    y = res.outputs
    model = controller_model(params)
    mats = est.frontend_matrices(30.0, model, inflow_model)
    meas = Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)
    s0 = est.frontend_init(mats, jax.tree_util.tree_map(lambda a: a[0], meas))
    _, e = jax.lax.scan(lambda s, m: est.frontend_step(s, m, mats, model), s0, meas)
    return y, e, model


@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
# slow: an open-loop 5 Hz run per depth (56 s)
@pytest.mark.slow
def test_pipeline_estimate_beats_valve_port_pressure(depth_m):
    y, e, model = run_front_end(depth_m)
    rms = lambda x: float(np.sqrt(np.mean(np.asarray(x) ** 2)))  # noqa: E731
    for p_hat, p_s, p_c in ((e.p1c_pa, y.p1s_pa, y.p1c_pa), (e.p2c_pa, y.p2s_pa, y.p2c_pa)):
        # Acceptance: RMS error at least 3x smaller than using the port pressure directly
        # (measured: 12x at 0 m up to 78x at 11,000 m).
        assert rms(p_hat - p_c) * 3.0 < rms(p_s - p_c)
    f_port = model.a1_m2 * y.p1s_pa - model.a2_m2 * y.p2s_pa
    assert rms(e.force_n - y.force_n) * 3.0 < rms(f_port - y.force_n)


# slow: (16 s)
@pytest.mark.slow
def test_estimate_exact_at_rest_and_finite():
    y, e, _ = run_front_end(4500.0, amp_ma=0.0)
    # At rest there is no flow: the estimate must equal the truth to rounding of 1e7 Pa.
    np.testing.assert_allclose(e.p1c_pa, y.p1c_pa, rtol=1e-10)
    np.testing.assert_allclose(e.force_n, y.force_n, atol=1e-4)


# slow: (19 s); the estimator's accuracy against the port pressure is already slow, its rest
# state stays in test_observer
@pytest.mark.slow
def test_inflow_forms_estimate_equally_well_where_both_are_stable():
    # model.md §8 offers two inflow forms; which estimates better?  With the 4-mode jw estimator the
    # velocity-only form is unstable (see test_observer); with 'linear' modes it is stable
    # at 0 m, which allows a like-for-like comparison.  Measured: 0.51 N (velocity) vs
    # 0.54 N (velocity + compression) RMS force error, against 131 N for the port force:
    # accuracy is a tie, stability decides (compression is the default).
    params = plant_params_at_depth(0.0)
    t = np.arange(300) * 0.01
    y = simulate_open_loop(params, jnp.asarray(0.3 * np.sin(2 * np.pi * 5.0 * t))).outputs
    meas = Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)
    errs = {}
    for inflow in est.INFLOW_MODELS:
        model = controller_model(params, method="linear")
        mats = est.frontend_matrices(30.0, model, inflow)
        assert np.max(np.abs(np.linalg.eigvals(np.asarray(mats.phi)))) < 1.0
        s0 = est.frontend_init(mats, jax.tree_util.tree_map(lambda a: a[0], meas))
        step = lambda s, m, mats=mats, model=model: est.frontend_step(s, m, mats, model)  # noqa: E731
        _, e = jax.lax.scan(step, s0, meas)
        errs[inflow] = float(np.sqrt(np.mean(np.asarray(e.force_n - y.force_n) ** 2)))
    # Both well below 2 N RMS (the port-pressure force is off by 131 N RMS here).
    assert errs["velocity_compression"] < 2.0 and errs["velocity"] < 2.0

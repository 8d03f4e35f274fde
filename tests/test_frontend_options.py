"""The optional front-end terms: DC anchor of the pipeline force, measurement
pre-filters.  Off by default, so every gain file without them runs as before."""

from __future__ import annotations

import math
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax._pytree import broadcast_batch, replace
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.control import controller as ctl
from hydrajax.control.sensors import Measurement
from hydrajax.references import make_reference
from hydrajax.scenarios import nominal_scenarios, scenario_plants

TS_S = 0.01
ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_prefilter_is_the_exact_first_order_lag():
    # y_k = y_{k-1} + a (m_k - y_{k-1}), a = 1 - exp(-Ts / tau): after k samples of a unit
    # step, 1 - exp(-k Ts / tau) exactly (to rounding).
    tau = 0.02
    p = replace(ctl.ControllerParams(kind="pi"), prefilter_tau_x_p_s=tau, prefilter_tau_p_s=tau)
    y = Measurement(jnp.asarray(0.0), jnp.asarray(0.0), jnp.asarray(0.0))
    one = Measurement(jnp.asarray(1.0), jnp.asarray(1.0), jnp.asarray(1.0))
    for k in range(1, 6):
        y = ctl._prefilter(y, one, p, jnp.asarray(TS_S))
        expect = 1.0 - math.exp(-k * TS_S / tau)
        np.testing.assert_allclose(np.asarray(y), expect, rtol=1e-13)  # rounding of k steps


def test_prefilter_off_passes_the_reading_bit_for_bit_and_has_a_finite_gradient():
    p = ctl.ControllerParams(kind="pi")  # taus 0: off
    prev = Measurement(jnp.asarray(3.0), jnp.asarray(4.0), jnp.asarray(5.0))
    meas = Measurement(jnp.asarray(1e-4), jnp.asarray(7.1e6), jnp.asarray(6.9e6))
    out = ctl._prefilter(prev, meas, p, jnp.asarray(TS_S))
    assert all(float(a) == float(b) for a, b in zip(out, meas, strict=True))

    def f(tau):
        q = replace(p, prefilter_tau_p_s=tau)
        return ctl._prefilter(prev, meas, q, jnp.asarray(TS_S)).p1s_pa

    # At tau = 0 the where-guard must not leak 0 * inf into the backward pass.
    for tau in (0.0, 1e-3):
        assert np.isfinite(float(jax.grad(f)(jnp.asarray(tau))))


@pytest.fixture(scope="module")
def stiff_rig_runs():
    """Tuned nominal PI on a rig whose load is twice as stiff as the controller's model
    (0 m, no noise), DC anchor off and on: one batch of two runs, 3 s of the square."""
    base = gains_io.load_gains(ROOT / "tuning/results/nominal/tuned_pi.yaml").params
    scen = nominal_scenarios(jnp.array([0.0, 0.0]))._replace(stiffness_scale=jnp.array([2.0, 2.0]))
    truth, nominal = scenario_plants(scen)
    ctrl = jax.tree_util.tree_map(
        lambda *x: jnp.stack(x), base, replace(base, dc_anchor_rad_per_s=30.0)
    )
    ref = broadcast_batch(make_reference("square", 3.0, TS_S), 2)
    return simulate_closed_loop_batch(truth, ctrl, ref, controller_plant=nominal)


# slow: stiff-rig closed loops (21 s); the pre-filter's exact lag stays
@pytest.mark.slow
def test_dc_anchor_removes_the_slow_force_bias_of_a_stiffness_mismatch(stiff_rig_runs):
    # The finding behind the anchor: with the load twice as stiff as the model, the ESO's
    # disturbance estimate settles through the line resistance (a ~2e5 N s/m damper on the
    # estimated piston) in seconds, and the pipeline force is thousands of newtons off
    # meanwhile; PI regulates that estimate, so the true force sits near 7.4 kN for 4 kN.
    # The anchor pulls the force the law uses to the valve-port force at DC (exact there:
    # no flow, no line drop), so the true force is on the reference within the 5 % band.
    f = np.asarray(stiff_rig_runs.force_n)
    off, on = f[0, 200:300], f[1, 200:300]  # 2-3 s after the step
    assert np.max(np.abs(off - 4000.0)) > 0.5 * 4000.0
    assert np.max(np.abs(on - 4000.0)) < 0.05 * 4000.0  # the settling band of model.md §13


# slow: shares them
@pytest.mark.slow
def test_anchor_off_is_the_paper_front_end(stiff_rig_runs):
    # Off, the force the law used (diagnostic force_pipeline_n) is the pipeline estimate
    # itself: at 3 s it is on the reference while the true force is not (the bias above).
    f_hat = np.asarray(stiff_rig_runs.force_pipeline_n)[0, -1]
    assert abs(f_hat - 4000.0) < 0.01 * 4000.0  # PI's integrator has removed its own error
    assert abs(np.asarray(stiff_rig_runs.force_n)[0, -1] - f_hat) > 1000.0


def test_gain_file_round_trips_the_front_end_and_omits_it_when_off(tmp_path):
    base = gains_io.load_preset("baseline", "eabc")
    path = tmp_path / "g.yaml"
    gains_io.save_gains(path, base)
    assert "frontend" not in path.read_text()  # off: the file is as before
    on = replace(base, dc_anchor_rad_per_s=12.5, prefilter_tau_x_p_s=0.003, prefilter_tau_p_s=0.0)
    gains_io.save_gains(path, on)
    back = gains_io.load_gains(path).params
    for name in ("dc_anchor_rad_per_s", "prefilter_tau_x_p_s", "prefilter_tau_p_s"):
        assert float(getattr(back, name)) == float(getattr(on, name))  # float-exact


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("  dc_anchor_rad_per_s: -1.0\n", "frontend.dc_anchor_rad_per_s"),
        ("  prefilter_tau_p_s: .nan\n", "frontend.prefilter_tau_p_s"),
        ("  dc_anchor_rad_per_sec: 3.0\n", "frontend.dc_anchor_rad_per_sec"),
    ],
)
def test_bad_front_end_entries_name_the_key(tmp_path, text, key):
    path = tmp_path / "g.yaml"
    gains_io.save_gains(path, gains_io.load_preset("baseline", "pi"))
    body = path.read_text()
    path.write_text(body.replace("provenance:", "frontend:\n" + text + "provenance:", 1))
    with pytest.raises(gains_io.GainsFileError) as e:
        gains_io.load_gains(path)
    assert key in str(e.value)


def test_estimator_on_fitted_lines_is_the_fitted_model_and_stays_close_to_jw():
    # ControllerParams.estimator_lines picks the estimator's line model.  The
    # closed loop must build the controller from exactly that model, and on the ideal rig
    # the two estimators give nearly the same tracking (the line model is one part of the
    # front end; the DC is exact in both), so a large difference would be a wiring error.
    from hydrajax.closed_loop import simulate_closed_loop
    from hydrajax.control.model import controller_model
    from hydrajax.physics.plant import plant_params_at_depth

    plant = plant_params_at_depth(4500.0)
    jw = gains_io.load_preset("robust_start", "efabc")
    fitted = replace(jw, estimator_lines="fitted")
    ref = make_reference("sine", 1.0, TS_S)
    runs = {}
    for name, ctrl in (("jw", jw), ("fitted", fitted)):
        tr = simulate_closed_loop(plant, ctrl, ref)
        assert np.all(np.isfinite(np.asarray(tr.force_n)))
        runs[name] = np.asarray(tr.force_n)
    a, b = (controller_model(plant, TS_S, method=m) for m in ("jw", "fitted"))
    assert not np.allclose(a.line_bg, b.line_bg)  # the two models differ ...
    diff = np.max(np.abs(runs["jw"] - runs["fitted"]))
    # ... and so do the runs (> 1 mN: not the same program), by a small fraction of the
    # 2 kN amplitude (measured 0.23 N at 4500 m, 0.57 N at 0 m, over 1 s of sine; 5 N is
    # 20x that and still 0.25 % of the amplitude).
    assert 1e-3 < diff < 5.0, diff

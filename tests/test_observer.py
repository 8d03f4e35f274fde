"""ESO (eq. 22 corrected) and the fused estimator + ESO front end: stability, convergence."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import scipy.linalg

from hydrajax.control import estimator as est
from hydrajax.control import observer
from hydrajax.control.model import controller_model
from hydrajax.control.sensors import Measurement
from hydrajax.physics.plant import plant_params_at_depth

MODEL = controller_model(plant_params_at_depth(0.0))


@pytest.mark.parametrize("w0", [5.0, 10.0, 30.0, 60.0, 100.0])
def test_eso_error_map_stable_at_10_ms(w0):
    phi, _ = observer.eso_discrete(w0, MODEL)
    # The error map of the discrete ESO is Phi itself (inputs cancel in the error).
    assert np.max(np.abs(np.linalg.eigvals(np.asarray(phi)))) < 1.0


def _constant_disturbance_run(w0, n_samples):
    """Truth at rest under a constant disturbance d2; the ESO starts with d2_hat = 0.

    With constant inputs the ZOH discretisation is exact, so the sampled estimation error
    equals the continuous one: no discretisation error enters the comparison.
    """
    th1 = MODEL.stiffness_n_per_m / MODEL.mass_kg
    th3 = MODEL.a1_m2 / MODEL.mass_kg
    d2 = 5.0  # m/s^2, ~90 N of unmodelled load on 17.8 kg
    p_l = 2e6
    x1 = (th3 * p_l + d2) / th1  # static equilibrium of x1'' = -th1 x1 + th3 P_L + d2
    phi, gamma = observer.eso_discrete(w0, MODEL)
    s = observer.eso_init(jnp.asarray(x1))
    hist = []
    for _ in range(n_samples):
        s = observer.eso_step(s, jnp.asarray(x1), jnp.asarray(p_l), phi, gamma)
        hist.append((float(s.x2_hat_m_per_s), float(s.d2_hat_m_per_s2)))
    return np.array(hist), d2


@pytest.mark.parametrize("w0", [10.0, 30.0, 100.0])
def test_eso_estimates_converge_to_constant_disturbance(w0):
    ts = float(MODEL.ts_s)
    n = int(np.ceil(12.0 / (w0 * ts)))
    hist, d2 = _constant_disturbance_run(w0, n)
    t = (np.arange(n) + 1) * ts
    # Independent reference: the continuous error system e' = A e, e(0) = (0, 0, -d2), by
    # scipy's expm.  Constant inputs make the ZOH map exact, so agreement is to rounding.
    a, _ = observer.eso_continuous(w0, MODEL)
    e0 = np.array([0.0, 0.0, -d2])
    ref = np.array([scipy.linalg.expm(np.asarray(a) * tk) @ e0 for tk in t])
    np.testing.assert_allclose(hist[:, 0], ref[:, 1], atol=1e-9 * d2 / w0)  # velocity error
    np.testing.assert_allclose(hist[:, 1] - d2, ref[:, 2], atol=1e-9 * d2)  # disturbance
    # Converged: disturbance within 1 % and velocity error within 1 % of d2/w0 (its natural
    # scale; the true velocity is 0) by t = 12/w0.  A "1 % after 5/w0" target cannot hold:
    # even the ideal triple pole gives e^-5 (1 + 5 + 12.5) = 12.5 % there, and theta2 = b/m
    # splits the triple pole so the slowest mode is slower still (-4.5 1/s at w0 = 10).
    assert abs(hist[-1, 1] - d2) < 0.01 * d2
    assert abs(hist[-1, 0]) < 0.01 * d2 / w0


@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
@pytest.mark.parametrize("w0", [5.0, 30.0, 100.0])
def test_fused_front_end_stable(depth_m, w0):
    model = controller_model(plant_params_at_depth(depth_m))
    mats = est.frontend_matrices(w0, model, "velocity_compression")
    rho = np.max(np.abs(np.linalg.eigvals(np.asarray(mats.phi))))
    assert rho < 1.0  # exact discretisation of a Hurwitz system


# slow: (8 s: the only user of the velocity-only front end); its stable twin stays
@pytest.mark.slow
def test_velocity_only_inflow_makes_the_fused_front_end_unstable_at_0m():
    # Documented finding (estimator.py): with Q_d = A v_hat only, the truncated jw line
    # model loaded by the estimated mass is unstable; the compression form fixes it.
    model = controller_model(plant_params_at_depth(0.0), n_modes=2)
    mats = est.frontend_matrices(30.0, model, "velocity")
    assert np.max(np.abs(np.linalg.eigvals(np.asarray(mats.phi)))) > 1.0


def test_front_end_rest_state_reproduces_measured_pressures():
    meas = Measurement(jnp.asarray(0.0), jnp.asarray(6.637e6), jnp.asarray(8.363e6))
    mats = est.frontend_matrices(30.0, MODEL)
    s = est.frontend_init(mats, meas)
    s2, e = est.frontend_step(s, meas, mats, MODEL)
    # At rest (no flow) the chamber pressures equal the port pressures; rounding of the
    # (I - Phi) solve on 1e7 Pa values gives ~1e-6 Pa.
    np.testing.assert_allclose(e.p1c_pa, 6.637e6, rtol=1e-10)
    np.testing.assert_allclose(e.p2c_pa, 8.363e6, rtol=1e-10)
    np.testing.assert_allclose(s2.z, s.z, rtol=1e-9, atol=1e-12)


# slow: (11 s)
@pytest.mark.slow
def test_front_end_gradient_in_w0_finite():
    def f(w0):
        mats = est.frontend_matrices(w0, MODEL)
        return jnp.sum(mats.phi) + jnp.sum(mats.gamma_now)

    assert np.isfinite(jax.grad(f)(30.0))

"""The sensor-noise floor of the sine error (``hydrajax.studies.floor``).

The linearisation is checked against finite differences of the simulator's own period map,
the Riccati solutions against their equations, the LQG loop against perturbed gains (it is
the optimum of its cost), and the floor against what the shipped controllers reach on the
same rig, sensors and held force in the nonlinear closed loop.
"""

import functools
import pathlib

import jax
import jax.flatten_util
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.control.sensors import SensorParams
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import Reference
from hydrajax.scenarios import UncertaintyRanges
from hydrajax.simulate import SimConfig
from hydrajax.studies import floor as fl

RANGES = UncertaintyRanges()
# The sensors of model.md §15 (the default ranges fix them): 0.5 um + 1 um quantiser, 10 kPa.
SENSORS = SensorParams(
    noise_x_p_m=RANGES.noise_x_p_m[1],
    noise_p_pa=RANGES.noise_p_pa[1],
    quant_x_p_m=RANGES.quant_x_p_m[1],
    quant_p_pa=RANGES.quant_p_pa[1],
)
PARAMS = plant_params_at_depth(0.0)
SHIPPED = ("pi", "eabc", "efabc")
GAINS = pathlib.Path(__file__).resolve().parents[1] / "tuning" / "results"
HOLD_S = 3.0  # held force: the first 0.5 s dropped, 250 samples of regulation error kept
HOLD_SEEDS = 8  # 2,000 samples in all, ample to resolve a 2x gap


@pytest.fixture(scope="module")
def point():
    """The nominal 0 m rig at rest at F0 = 0 with model.md §15 sensors: model, weights, loop."""
    lin = fl.linearise(PARAMS, 0.0)
    var = fl.noise_variances(SENSORS)
    rho, w = fl.choose_weights(lin, var)
    design = fl.lqg_design(lin, var, rho, w)
    return lin, var, design, fl.closed_loop(lin, design)


def _scaled_columns(a, b, scale):
    """[A, B] in the study's scaled units (each state over its ``state_scale``)."""
    return np.column_stack([a * scale[None, :], b]) / scale[:, None]


def test_jacfwd_matches_central_differences_of_the_period_map():
    phi, z0, _ = fl.period_map(PARAMS, 0.0)
    phi = jax.jit(phi)
    scale = np.asarray(jax.flatten_util.ravel_pytree(fl.state_scale(PARAMS.n_modes))[0])
    jac = _scaled_columns(*fl.period_jacobians(PARAMS, 0.0, edge="mean"), scale)

    def central(j, h):
        dz, du = np.zeros(z0.size), 0.0
        if j < z0.size:
            dz[j] = h * scale[j]
        else:
            du = h
        return (np.asarray(phi(z0 + dz, du)) - np.asarray(phi(z0 - dz, -du))) / (2 * h) / scale

    norm = np.max(np.abs(jac))
    kink = (0, z0.size)  # the spool x_v and the command: they switch the metering edge
    smooth = [j for j in range(jac.shape[1]) if j not in kink]
    # Smooth columns, step 1e-4 of each state's scale (100 Pa, 1 nm, ...): truncation
    # O(h^2) ~ 1e-8 and rounding eps |z| / h ~ 1e-11; measured 2e-10.
    err = max(np.max(np.abs(jac[:, j] - central(j, 1e-4))) for j in smooth) / norm
    assert err < 1e-8, err
    # Across the kink the central difference is the mean of the two one-sided slopes plus
    # the two edges' curvature difference times h: first order (measured 2.5e-6 at
    # h = 1e-4, 2.5e-7 at 1e-5).  It must converge to jacfwd's edge mean at that rate.
    for j in kink:
        e4, e5 = (np.max(np.abs(jac[:, j] - central(j, h))) / norm for h in (1e-4, 1e-5))
        assert e5 < 1e-6 and 5.0 < e4 / e5 < 20.0, (j, e4, e5)
    # One edge alone is not the small-signal map: the supply side's slope is 6 % off.
    supply = _scaled_columns(*fl.period_jacobians(PARAMS, 0.0, edge="supply"), scale)
    assert np.max(np.abs(supply[:, z0.size] - central(z0.size, 1e-5))) / norm > 1e-2


def test_reduction_drops_only_the_conserved_volume(point):
    lin = point[0]
    # One mode the valve cannot move (the oil volumes at null spool), exactly singular.
    assert lin.dropped_singular_values.shape == (1,)
    assert lin.dropped_singular_values[0] < 1e-13  # rounding of O(1) scaled entries
    lam = np.linalg.eigvals(lin.a)
    # What remains: the force integrator at 1 and modes inside the unit circle.
    assert np.sum(np.abs(lam - 1.0) < 1e-8) == 1
    assert np.max(np.abs(lam[np.abs(lam - 1.0) >= 1e-8])) < 0.99


def test_dare_solutions_satisfy_their_equations(point):
    lin, var, design, _ = point
    q = np.outer(lin.h_n, lin.h_n)
    res_reg = fl.dare_residual(lin.a, lin.b_per_ma, q, design.rho_n2_per_ma2, design.x_reg)
    a_a, _, c_a, g = fl.augmented_model(lin, var)
    w = design.disturbance_var_ma2 * np.outer(g, g)
    res_est = fl.dare_residual(a_a.T, c_a.T, w, np.eye(3), design.p_est)
    # scipy's Schur solver leaves ~1e-12 relative on these scaled problems (measured 1.2e-12
    # and 7.7e-13); 1e-9 still flags a wrong matrix by many orders.
    assert res_reg < 1e-9, res_reg
    assert res_est < 1e-9, res_est


def test_lqg_gains_minimise_their_cost(point):
    lin, _, design, loop = point
    best = fl.h2_cost(loop, design)
    rng = np.random.default_rng(7)
    for _ in range(6):
        # 1 % random perturbations of either gain: the cost is quadratic at its minimum,
        # so any direction raises it (measured by 2.5e-6 to 8e-5 relative; the Lyapunov
        # solve's rounding is ~1e-12, hence the 1e-9 margin).
        k = design.k * (1.0 + 0.01 * rng.standard_normal(design.k.shape))
        m = design.m * (1.0 + 0.01 * rng.standard_normal(design.m.shape))
        for other in (design._replace(k=k), design._replace(m=m)):
            cl = fl.closed_loop(lin, other)
            if fl.noise_floor(cl).spectral_radius < 1.0:
                assert fl.h2_cost(cl, other) > best * (1.0 + 1e-9)


def test_floor_is_positive_finite_and_meets_the_settling_spec(point):
    lin, var, design, loop = point
    nf = fl.noise_floor(loop)
    assert np.isfinite(nf.sigma_e_n) and nf.sigma_e_n > 0.0
    assert nf.spectral_radius < 1.0
    t_step, u_pk = fl.step_response(lin, design.k)
    assert t_step <= fl.SETTLING_TIME_S and u_pk <= lin.u_max_ma
    assert fl.disturbance_settling_s(lin, design.m, var) <= fl.SETTLING_TIME_S
    # The bounds bind: a slightly slower regulator or estimator misses 0.3 s (bisection).
    slower = fl.regulator_gain(lin, design.rho_n2_per_ma2 * 1.01)[0]
    assert fl.step_response(lin, slower)[0] > fl.SETTLING_TIME_S
    quieter = fl.estimator_gain(lin, var, design.disturbance_var_ma2 / 1.01)[0]
    assert fl.disturbance_settling_s(lin, quieter, var) > fl.SETTLING_TIME_S
    # The Monte Carlo loop reproduces the Lyapunov variance (2000 runs x 1500 stationary
    # samples: the standard error of the sample variance is well under 1 %).
    e = fl.simulate_errors(loop, n_runs=2000, seed=3)[:, 500:]
    assert abs(np.std(e) / nf.sigma_e_n - 1.0) < 0.02


def test_floor_loop_on_the_nonlinear_plant_matches_its_linear_sigma(point):
    lin, _, design, loop = point
    keys = jax.random.split(jax.random.PRNGKey(11), 8)
    err = np.stack(
        [fl.simulate_nonlinear_hold(PARAMS, lin, design, SENSORS, 2000, k) for k in keys]
    )
    sigma = np.std(err[:, 100:])
    # The simulator's plant and sensor chain (real 1 um quantiser) under the linear design:
    # 8 runs x 1,900 correlated samples estimate sigma to ~2 % (one standard error,
    # measured from the spread of such estimates); 8 % is four of them.  Measured +0.7 %.
    assert abs(sigma / fl.noise_floor(loop).sigma_e_n - 1.0) < 0.08, sigma


@functools.cache
def _shipped_hold_std(kind: str) -> float:
    """Force-error std of a shipped gain file holding F0 = 0 on the same rig and sensors
    (nonlinear closed loop, ``HOLD_SEEDS`` noise seeds through one compiled program)."""
    n = int(round(HOLD_S / 0.01))
    ref = Reference(jnp.zeros(n), jnp.zeros(n))
    ctrl = gains_io.load_gains(GAINS / f"tuned_{kind}.yaml").params
    force = [
        np.asarray(
            simulate_closed_loop(
                PARAMS, ctrl, ref, SimConfig(), SENSORS, jax.random.PRNGKey(s)
            ).force_n
        )[50:]
        for s in range(HOLD_SEEDS)
    ]
    return float(np.std(np.concatenate(force)))


@pytest.mark.parametrize(
    "kind",
    [
        "pi",
        # Slow: one closed-loop compile each (13 s on 2 cores); PI keeps the check here.
        pytest.param("eabc", marks=pytest.mark.slow),
        pytest.param("efabc", marks=pytest.mark.slow),
    ],
)
def test_floor_is_below_each_shipped_controller(point, kind):
    # The floor is the optimum of a loop that knows the rig exactly and needs no more
    # feedback speed than the 0.3 s spec; the shipped gains see the same sensors on the same
    # rig and held force, so they cannot regulate with less noise in the force.  Measured
    # 5.9 N against 13-17 N.
    sigma = fl.noise_floor(point[3]).sigma_e_n
    shipped = _shipped_hold_std(kind)
    assert sigma < shipped, (sigma, shipped)

"""The uncertain rig (model.md §15): draws, plants, sensors, friction, all-off = nominal."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import scenarios as sc
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import prepare_batch, simulate_closed_loop_batch
from hydrajax.control import sensors as sensors_mod
from hydrajax.control.controller import ControllerParams
from hydrajax.control.sensors import SensorParams
from hydrajax.physics import cylinder as cyl_mod
from hydrajax.physics.cylinder import CylinderParams
from hydrajax.physics.plant import PlantOutputs, plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import SimConfig

KEY = jax.random.PRNGKey(14)
M = 16  # scenarios of the draw tests (one compile of the sampler per size)
N = 3  # closed loops of the run tests
HORIZON_S = 0.3  # the square's 0 -> 4 kN step and the first 0.2 s after it
CTRL = ControllerParams(kind="pi")  # the smallest program; the plumbing is the same for all


# --- draws ---------------------------------------------------------------------------


def test_draws_are_deterministic_and_inside_their_ranges():
    r = sc.UncertaintyRanges()
    a = sc.sample_scenarios(KEY, M, r)
    b = sc.sample_scenarios(KEY, M, r)
    for name in a._fields:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))  # same key: same bits
    c = sc.sample_scenarios(jax.random.PRNGKey(15), M, r)
    assert not np.array_equal(a.beta_scale, c.beta_scale)
    for name in sc.RANGE_FIELDS:
        low, high = getattr(r, name)
        x = np.asarray(getattr(a, name))
        assert x.shape == (M,) and np.all((x >= low) & (x <= high)), name
        if low < high:  # the range is used, not collapsed to one end (16 draws)
            assert np.ptp(x) > 0.5 * (high - low), name
    assert set(np.asarray(a.line_length_m)) == set(r.line_lengths_m)  # both lengths, only them
    assert a.key.shape == (M, 2) and len({tuple(k) for k in np.asarray(a.key)}) == M


def test_depth_is_stratified_one_draw_per_stratum():
    n = M
    d = np.asarray(sc.sample_scenarios(KEY, n).depth_m)
    width = 11000.0 / n
    np.testing.assert_array_equal(np.floor(d / width), np.arange(n))
    iid = np.asarray(sc.sample_scenarios(KEY, n, stratified=False).depth_m)
    assert np.all((iid >= 0.0) & (iid <= 11000.0))


def test_common_random_numbers_per_field():
    # Each field has its own stream: fixing one range leaves every other draw unchanged.
    a = sc.sample_scenarios(KEY, M)
    b = sc.sample_scenarios(KEY, M, dataclasses.replace(sc.UncertaintyRanges(), beta_scale=1.1))
    np.testing.assert_array_equal(b.beta_scale, 1.1)
    for name in a._fields:
        if name != "beta_scale":
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_off_is_the_nominal_rig():
    s = sc.sample_scenarios(KEY, M, sc.UncertaintyRanges.off())
    truth, nominal = sc.scenario_plants(s)
    for t, n in zip(
        jax.tree_util.tree_leaves(truth), jax.tree_util.tree_leaves(nominal), strict=True
    ):
        np.testing.assert_array_equal(t, n)  # bit for bit: every scale is exactly 1
    for name in sc.SENSOR_FIELDS:
        np.testing.assert_array_equal(getattr(s, name), 0.0)


def test_truth_carries_the_mismatch_and_nominal_does_not():
    s = sc.nominal_scenarios([1000.0, 9000.0])._replace(
        temperature_c=jnp.array([15.0, 0.0]),
        beta_scale=jnp.array([1.3, 0.7]),
        stiffness_scale=jnp.array([2.0, 0.5]),
        kq_scale=jnp.array([1.1, 0.9]),
        p_supply_pa=jnp.array([16e6, 14e6]),
        line_length_m=jnp.array([3.747, 3.474]),
        coulomb_n=jnp.array([300.0, 0.0]),
        damping_scale=jnp.array([0.5, 2.0]),
    )
    truth, nominal = sc.scenario_plants(s)
    ref = jax.vmap(plant_params_at_depth)(s.depth_m, s.temperature_c)
    nom = jax.vmap(plant_params_at_depth)(s.depth_m)
    # Products of two doubles: exact to 1 ulp.
    rt = dict(rtol=1e-15, atol=0)
    np.testing.assert_allclose(truth.fluid.beta_e_pa, ref.fluid.beta_e_pa * s.beta_scale, **rt)
    np.testing.assert_allclose(truth.fluid.nu_m2_per_s, ref.fluid.nu_m2_per_s, **rt)
    np.testing.assert_allclose(truth.cylinder.stiffness_n_per_m, 5e7 * s.stiffness_scale, **rt)
    np.testing.assert_allclose(truth.cylinder.damping_n_s_per_m, 25.0 * s.damping_scale, **rt)
    np.testing.assert_allclose(truth.valve.k_q, 4.66e-4 * s.kq_scale, **rt)
    np.testing.assert_array_equal(truth.valve.p_supply_pa, s.p_supply_pa)
    np.testing.assert_array_equal(truth.line.length_m, s.line_length_m)
    np.testing.assert_array_equal(truth.cylinder.f_coulomb_n, s.coulomb_n)
    # The controller's rig: nominal at the depth, 2 C oil; nothing of the mismatch.
    for a, b in zip(
        jax.tree_util.tree_leaves(nominal), jax.tree_util.tree_leaves(nom), strict=True
    ):
        np.testing.assert_array_equal(a, b)


def test_clip_scenario_projects_into_the_ranges():
    r = sc.UncertaintyRanges()
    s = sc.sample_scenarios(KEY, N)._replace(
        depth_m=jnp.array([-5.0, 12000.0, 10.0]), beta_scale=jnp.array([0.1, 2.0, 1.0])
    )
    c = sc.clip_scenario(s, r)
    np.testing.assert_array_equal(c.depth_m, [0.0, 11000.0, 10.0])
    np.testing.assert_array_equal(c.beta_scale, [0.7, 1.3, 1.0])


# --- the uncertainty block -----------------------------------------------------------


def test_uncertainty_dict_round_trip_and_fixed_values():
    r = sc.UncertaintyRanges()
    assert sc.uncertainty_from_dict(sc.uncertainty_to_dict(r)) == r
    assert sc.uncertainty_from_dict(None) == r
    fixed = sc.uncertainty_from_dict({"beta_scale": 1.2, "line_lengths_m": [3.747]})
    assert fixed.beta_scale == (1.2, 1.2) and fixed.line_lengths_m == (3.747,)
    off = sc.uncertainty_from_dict({"all_off": True, "coulomb_n": [0.0, 100.0]})
    assert off == dataclasses.replace(sc.UncertaintyRanges.off(), coulomb_n=(0.0, 100.0))


@pytest.mark.parametrize(
    ("block", "match"),
    [
        (
            {"beta_scal": [0.7, 1.3]},
            r"uncertainty\.beta_scal: unknown key \(did you mean 'beta_scale'",
        ),
        ({"beta_scale": "wide"}, r"uncertainty\.beta_scale: expected a number or a list"),
        ({"beta_scale": [0.7, "1.3"]}, r"uncertainty\.beta_scale\[1\]: expected a number"),
        ({"beta_scale": [0.7, float("nan")]}, r"uncertainty\.beta_scale\[1\]: expected a finite"),
        ({"coulomb_n": float("inf")}, r"uncertainty\.coulomb_n: expected a finite"),
        ({"beta_scale": [1.3, 0.7]}, r"uncertainty\.beta_scale: low 1\.3 is above high 0\.7"),
        ({"beta_scale": [0.0, 1.3]}, r"uncertainty\.beta_scale: 0\.0 is out of range: must be > 0"),
        ({"depth_m": [0.0, 12000.0]}, r"uncertainty\.depth_m: .* outside the admissible range"),
        ({"coulomb_n": [-1.0, 300.0]}, r"uncertainty\.coulomb_n: .* outside the admissible"),
        ({"line_lengths_m": []}, r"uncertainty\.line_lengths_m: expected a non-empty list"),
        ({"line_lengths_m": [3.4, -1.0]}, r"uncertainty\.line_lengths_m\[1\]: -1\.0 is out of"),
        ({"all_off": "yes"}, r"uncertainty\.all_off: expected true or false"),
        ([1, 2], r"uncertainty: expected a mapping"),
    ],
)
def test_uncertainty_block_errors_name_the_key(block, match):
    with pytest.raises(sc.UncertaintyError, match=match):
        sc.uncertainty_from_dict(block)


def test_ranges_validate_when_built_in_python():
    with pytest.raises(ValueError, match="beta_scale: low 2.0 is above high 1.0"):
        sc.UncertaintyRanges(beta_scale=(2.0, 1.0))


# --- sensors: the low-pass -----------------------------------------------------------


def _outputs(x_p, p1, p2):
    z = jnp.zeros_like(x_p)
    return PlantOutputs(x_p, z, p1, p2, z, z, z, z, z, z)


def test_low_pass_off_is_measure_to_the_bit():
    rng = np.random.default_rng(0)
    y = _outputs(*(jnp.asarray(rng.normal(size=50) * s) for s in (1e-4, 7e6, 8e6)))
    keys = jax.random.split(KEY, 50)
    s = SensorParams(noise_x_p_m=0.5e-6, noise_p_pa=1e4, quant_x_p_m=1e-6, quant_p_pa=610.0)
    want = jax.vmap(sensors_mod.measure, in_axes=(0, 0, None))(y, keys, s)
    state = sensors_mod.filter_init(_outputs(*(jnp.full(50, 3.0) for _ in range(3))))
    got, _ = jax.vmap(sensors_mod.sense, in_axes=(0, 0, None, 0, None))(y, keys, s, state, 0.01)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


def _filtered(sensors, y, n, ts_s=0.01):
    """n samples of constant outputs y through the chain, the low-pass starting at rest at 0."""

    def step(z, k):
        m, z = sensors_mod.sense(y, k, sensors, z, ts_s)
        return z, m

    zero = jnp.zeros(())
    z0 = sensors_mod.filter_init(_outputs(zero, zero, zero))
    return jax.lax.scan(step, z0, jax.random.split(KEY, n))[1]


def test_low_pass_step_response_and_noise_reduction():
    tau = 0.05
    a = np.exp(-0.01 / tau)
    y = _outputs(jnp.asarray(1e-4), jnp.asarray(7e6), jnp.asarray(8e6))
    m = _filtered(SensorParams(filter_tau_x_p_s=tau, filter_tau_p_s=tau), y, 50)
    k = np.arange(50)
    # From rest at 0, a unit step: z_k = 1 - a^(k+1) (exact recursion; rounding ~1e-16).
    np.testing.assert_allclose(np.asarray(m.x_p_m) / 1e-4, 1.0 - a ** (k + 1), rtol=1e-12)
    np.testing.assert_allclose(np.asarray(m.p1s_pa) / 7e6, 1.0 - a ** (k + 1), rtol=1e-12)
    # White noise through z = a z + (1 - a) s: variance x (1 - a) / (1 + a).  20,000
    # samples after the transient: the sample variance's relative standard error is
    # ~sqrt(2 (1 + a^2)/(1 - a^2) / 20000) = 4 %, so 15 % is > 3 sigma.
    sigma = 1e4
    n = 20500
    m = _filtered(SensorParams(noise_p_pa=sigma, filter_tau_p_s=tau), y, n)
    var = np.var(np.asarray(m.p1s_pa)[500:])
    np.testing.assert_allclose(var, sigma**2 * (1 - a) / (1 + a), rtol=0.15)


def test_low_pass_gradient_at_tau_zero_is_finite():
    y = _outputs(jnp.asarray(1e-4), jnp.asarray(7e6), jnp.asarray(8e6))

    def reading(tau):
        s = SensorParams(noise_p_pa=1e4, filter_tau_p_s=tau)
        return jnp.sum(_filtered(s, y, 5).p1s_pa)

    g = jax.grad(reading)(0.0)
    assert np.isfinite(g)  # the double where keeps -Ts/0 out of the derivative


# --- friction ------------------------------------------------------------------------


def test_coulomb_friction_is_smooth_at_zero_velocity():
    cyl = CylinderParams(f_coulomb_n=300.0)
    f = lambda v: cyl_mod.load_force_n(0.0, v, cyl)  # noqa: E731
    df, d2f = jax.grad(f), jax.grad(jax.grad(f))
    # tanh: slope F_c / v_s at 0, the same from both sides (continuous derivative).
    slope = 300.0 / cyl.v_coulomb_m_per_s
    np.testing.assert_allclose(df(0.0), slope, rtol=1e-15)
    for v in (1e-12, -1e-12):
        np.testing.assert_allclose(df(v), slope, rtol=1e-12)  # |d2f| v / slope ~ 1e-16
        assert np.isfinite(d2f(v))
    assert float(f(0.0)) == 0.0
    # The hand-written adjoint of the piston equation has the same friction slope (at and
    # near v = 0, where tanh is not saturated; tests/test_adjoint.py checks v = 2 mm/s).
    for v in (0.0, 0.5e-4, -1e-4):
        want = jax.vjp(lambda x, vv: cyl_mod.piston_acceleration(1e3, x, vv, cyl), 1e-5, v)[1](1.0)
        got = cyl_mod.piston_acceleration_vjp(1e-5, v, cyl, 1.0)[1:]
        np.testing.assert_allclose(got, want, rtol=1e-14)


# --- closed loops (one compile of each program, shared) -------------------------------
# Two programs pairs in all: the nominal path (ideal sensors, controller from the truth)
# and the scenario path (per-run sensors, controller from the nominal rig); every other
# run below changes values only.


def _f64(x):
    return jnp.full(N, x, jnp.float64)  # same dtype and weak type as the drawn leaves


def _start_args(s, ref):
    """``prepare_batch``'s arguments exactly as ``simulate_scenarios`` passes them (so the
    compiled start of the fixture's runs is reused)."""
    truth, nominal = sc.scenario_plants(s)
    return (
        truth,
        broadcast_batch(CTRL, N),
        broadcast_batch(ref, N),
        s.key,
        None,
        SimConfig(),
        sc.scenario_sensors(s),
        None,
        nominal,
    )


@pytest.fixture(scope="module")
def runs():
    ref = make_reference("square", HORIZON_S)
    off = sc.sample_scenarios(KEY, N, sc.UncertaintyRanges.off())
    nominal = simulate_closed_loop_batch(
        jax.vmap(plant_params_at_depth)(off.depth_m),
        broadcast_batch(CTRL, N),
        broadcast_batch(ref, N),
    )
    friction = off._replace(coulomb_n=_f64(300.0))
    rig = sc.sample_scenarios(KEY, N)._replace(filter_tau_p_s=jnp.array([0.0, 0.02, 0.0]))
    return {
        "ref": ref,
        "off": off,
        "nominal": nominal,
        "off_run": sc.simulate_scenarios(CTRL, off, ref),
        "friction_run": sc.simulate_scenarios(CTRL, friction, ref),
        "rig": rig,
        "rig_run": sc.simulate_scenarios(CTRL, rig, ref),
    }


# slow: four scenario batches, 20 s (36 s); the draws and ranges stay
@pytest.mark.slow
def test_all_off_equals_the_nominal_run_bit_for_bit(runs):
    # The scenario path (truth and nominal plants built from the scenario, controller from
    # ``controller_plant``, per-run zero-noise sensors through the low-pass) against the
    # path without scenarios (``controller_plant=None``, ``sensors=None``).
    # Before committing, the latter was also checked against main's code to the bit.
    got, want = runs["off_run"], runs["nominal"]
    for name in got._fields:
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name), err_msg=name)


# slow: shares them
@pytest.mark.slow
def test_realistic_rig_runs_and_differs(runs):
    tr = runs["rig_run"]
    assert np.all(np.isfinite(np.asarray(tr.force_n)))
    # Noise reaches the controller: the command is not the nominal run's (10 kPa of
    # pressure noise alone is ~20 N of force estimate).
    assert np.max(np.abs(np.asarray(tr.u_ma) - np.asarray(runs["nominal"].u_ma))) > 1e-3


# slow: shares them
@pytest.mark.slow
def test_controller_model_is_built_from_the_nominal_rig(runs):
    s = runs["rig"]
    args = _start_args(s, runs["ref"])
    truth, nominal = args[0], args[-1]
    m = prepare_batch(*args).models
    np.testing.assert_array_equal(m.stiffness_n_per_m, 5e7)  # not 5e7 x stiffness_scale
    np.testing.assert_array_equal(m.damping_n_s_per_m, 25.0)
    np.testing.assert_array_equal(m.k_q, 4.66e-4)
    np.testing.assert_array_equal(m.p_supply_pa, 15e6)
    np.testing.assert_array_equal(m.beta_e_pa, nominal.fluid.beta_e_pa)
    np.testing.assert_array_equal(m.v_line_m3, np.pi * 0.004**2 / 4.0 * 3.474)
    # ... while the truth differs in each of them.
    assert np.all(np.asarray(truth.cylinder.stiffness_n_per_m) != 5e7)
    assert np.all(np.asarray(truth.valve.k_q) != 4.66e-4)
    assert np.all(np.asarray(truth.fluid.beta_e_pa) != np.asarray(m.beta_e_pa))


# slow: shares them
@pytest.mark.slow
def test_friction_dissipates_on_a_trajectory(runs):
    tr = runs["friction_run"]
    cyl = CylinderParams(f_coulomb_n=300.0)
    v = np.asarray(tr.v_p_m_per_s)
    power = np.asarray(cyl_mod.load_force_n(0.0, v, cyl)) * v  # taken out of the piston, W
    assert np.all(power >= 0.0)
    # The step moves the piston faster than v_s = 0.1 mm/s: the friction is exercised
    # (saturated), not a numerical zero, and it changes the run.
    assert np.max(np.abs(v)) > 1e-4 and np.sum(power) > 0.0
    assert np.max(np.abs(np.asarray(tr.force_n) - np.asarray(runs["off_run"].force_n))) > 1.0


@pytest.mark.slow  # its own differentiated program: ~30-70 s to compile on 2 shared cores
# slow: shares them
@pytest.mark.slow
def test_closed_loop_gradient_wrt_coulomb_is_finite(runs):
    ref = runs["ref"]
    base = runs["off"]

    def loss(coulomb_n):
        s = base._replace(coulomb_n=jnp.full(N, coulomb_n))
        truth, nominal = jax.vmap(sc.truth_plant)(s), jax.vmap(sc.nominal_plant)(s)
        tr = simulate_closed_loop_batch(
            truth,
            broadcast_batch(CTRL, N),
            broadcast_batch(ref, N),
            controller_plant=nominal,
        )
        return jnp.mean((tr.force_n - tr.force_ref_n) ** 2) / 4000.0**2

    value_and_grad = jax.jit(jax.value_and_grad(loss))
    value, grad = value_and_grad(150.0)
    assert np.isfinite(value) and np.isfinite(grad) and grad != 0.0
    # Central difference of the same loss, from the same program.  The loss is rugged in
    # F_c on the 1 N scale (the lightly damped piston mode meets tanh(v / 0.1 mm/s):
    # steps of 1 N move it by ~5e-4 relative, so h = 10 N or 1 N miss the derivative by
    # 5x-10x and in sign); h = 1e-4 N is inside the smooth scale: measured agreement
    # ~1e-6 relative at N = 1, and rounding (~1e-13 / h) is far below 1e-4.
    h = 1e-4
    fd = (value_and_grad(150.0 + h)[0] - value_and_grad(150.0 - h)[0]) / (2 * h)
    np.testing.assert_allclose(grad, fd, rtol=1e-4)

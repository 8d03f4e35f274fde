"""Plant (model.md §6): rest state, mass balance, RK4 order, substeps, vmap, grads, NaN safety."""

from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.excitation import standard_command_ma
from hydrajax.integrate import hold_period, rk4_step
from hydrajax.physics import plant as plant_mod
from hydrajax.physics import valve as valve_mod
from hydrajax.physics.fluid import fluid_at_depth
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.simulate import DEFAULT_SUBSTEPS, SimConfig, simulate_open_loop

DEPTHS_M = (0.0, 4500.0, 11000.0)


@pytest.mark.parametrize("depth_m", DEPTHS_M)
def test_rest_state_stays_put(depth_m):
    res = simulate_open_loop(plant_params_at_depth(depth_m), jnp.zeros(100))
    f = np.asarray(res.outputs.force_n)
    # model.md §6 initial state: F = 0 and P1 + P2 = P_s; acceptance: drift < 1e-6 N over 1 s.
    assert abs(f[0]) < 1e-6
    assert np.max(np.abs(f - f[0])) < 1e-6
    np.testing.assert_allclose(res.outputs.p1c_pa[0], 6.637e6, rtol=1e-4)  # model.md §6: 6.637 MPa
    np.testing.assert_allclose(res.outputs.p2c_pa[0], 8.363e6, rtol=1e-4)  # model.md §6: 8.363 MPa
    # No flow, so the valve-port pressure equals the chamber pressure (rounding only).
    np.testing.assert_allclose(res.outputs.p1s_pa, res.outputs.p1c_pa, rtol=1e-12)


def test_positive_command_pushes_force_up():
    # 100 samples, as test_rest_state_stays_put: the same compiled program (the command is
    # an argument); the checks read the first 20 (0.2 s).
    res = simulate_open_loop(plant_params_at_depth(0.0), jnp.full(100, 0.05))
    f = np.asarray(res.outputs.force_n)[:20]
    assert np.all(np.diff(f[1:]) > 0) and f[-1] > 500.0  # ~4.8 kN/s at 0.05 mA
    # A flow into chamber 1 through line A needs P_1s > P_1c (positive line resistance).
    assert np.all(np.asarray(res.outputs.p1s_pa - res.outputs.p1c_pa)[2:20] > 0)


class _Accounting(NamedTuple):
    plant: plant_mod.PlantState
    inflow_1_m3: jnp.ndarray  # integral of Q_1c
    compression_1_m3: jnp.ndarray  # integral of V1/beta dP1c/dt
    outflow_2_m3: jnp.ndarray  # integral of Q_2c
    compression_2_m3: jnp.ndarray  # integral of V2/beta dP2c/dt


def test_chamber_mass_balance():
    params = plant_params_at_depth(4500.0)
    plant = plant_mod.build_plant(params)
    cyl = params.cylinder
    beta = params.fluid.beta_e_pa

    def rhs(acc, u, plant):
        d = plant_mod.rhs(acc.plant, u, plant)
        y = plant_mod.outputs(acc.plant, plant)
        v1 = cyl.v10_m3 + cyl.a1_m2 * acc.plant.x_p_m
        v2 = cyl.v20_m3 - cyl.a2_m2 * acc.plant.x_p_m
        return _Accounting(
            d, y.q1c_m3_per_s, v1 / beta * d.p1c_pa, y.q2c_m3_per_s, v2 / beta * d.p2c_pa
        )

    x0 = plant_mod.equilibrium_state(plant)
    zero = jnp.zeros(())
    acc0 = _Accounting(x0, zero, zero, zero, zero)
    u = standard_command_ma(1.0, scale=5.0)
    period = lambda a, u_k: (hold_period(rhs, a, u_k, plant, 0.01, DEFAULT_SUBSTEPS), None)  # noqa: E731
    acc, _ = jax.jit(lambda a: jax.lax.scan(period, a, u))(acc0)
    dx = acc.plant.x_p_m - x0.x_p_m
    # Inflow = volume swept + oil compressed (eq. 12); RK4 applies the same linear weights
    # to every component, so the balance holds to rounding, far below 1e-9 of the flows.
    bal_1 = acc.inflow_1_m3 - (cyl.a1_m2 * dx + acc.compression_1_m3)
    bal_2 = acc.outflow_2_m3 - (cyl.a2_m2 * dx - acc.compression_2_m3)
    assert abs(bal_1) <= 1e-9 * abs(acc.compression_1_m3)
    assert abs(bal_2) <= 1e-9 * abs(acc.compression_2_m3)
    assert abs(acc.compression_1_m3) > 1e-8  # the run really moved oil (~0.1 cm^3)


@jax.jit
def _force_with_substeps(params, u, n_substeps):
    """Open-loop force with ``n_substeps`` RK4 steps per 10 ms, ``n_substeps`` traced.

    The same integration as ``simulate_open_loop`` (``rk4_step`` of ``plant.rhs`` with the
    command held, output before each period), but one compiled program serves every
    substep count (a static count compiles five programs: 31 s of the default suite).
    """
    plant = plant_mod.build_plant(params)
    dt = 0.01 / n_substeps

    def period(x, u_k):
        y = plant_mod.outputs(x, plant).force_n
        x = jax.lax.fori_loop(
            0, n_substeps, lambda _, s: rk4_step(plant_mod.rhs, s, u_k, plant, dt), x
        )
        return x, y

    return jax.lax.scan(period, plant_mod.equilibrium_state(plant), u)[1]


def test_rk4_fourth_order_convergence():
    params = plant_params_at_depth(4500.0)
    u = jnp.full(20, 1.0)  # 0.2 s valve step
    ref = _force_with_substeps(params, u, 2560)
    # The traced-count program is the simulator's integration: equal to it at 40.
    np.testing.assert_allclose(
        _force_with_substeps(params, u, 40),
        simulate_open_loop(params, u, SimConfig(n_substeps=40)).outputs.force_n,
        rtol=0,
        atol=1e-9,  # rounding of a differently fused loop, 1e-13 of the ~4 kN force
    )
    ns = np.array([40, 80, 160, 320])
    errs = [float(jnp.max(jnp.abs(_force_with_substeps(params, u, int(n)) - ref))) for n in ns]
    slope = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    # Acceptance: 4 +- 0.3.  Below 40 substeps h*lambda_max ~ 1 is outside the asymptotic range.
    assert abs(slope - 4.0) < 0.3, (errs, slope)


@pytest.mark.parametrize("depth_m", DEPTHS_M)
def test_default_substeps_within_1e4_of_a_4x_finer_run(depth_m):
    params = plant_params_at_depth(depth_m)
    u = standard_command_ma(20.0)
    coarse = simulate_open_loop(params, u, SimConfig(n_substeps=DEFAULT_SUBSTEPS))
    fine = simulate_open_loop(params, u, SimConfig(n_substeps=4 * DEFAULT_SUBSTEPS))
    # model.md §6: the default must keep the force within 1e-4 * 4000 N of a 4x finer run.
    assert float(jnp.max(jnp.abs(coarse.outputs.force_n - fine.outputs.force_n))) < 0.4


# slow: (13 s)
@pytest.mark.slow
def test_vmap_over_depth_equals_loop():
    depths = jnp.array(DEPTHS_M)
    u = standard_command_ma(1.0)
    batched = jax.vmap(lambda z: simulate_open_loop(plant_params_at_depth(z), u))(depths)
    for k, z in enumerate(DEPTHS_M):
        one = simulate_open_loop(plant_params_at_depth(z), u)
        # Same arithmetic, batched: only reassociation differences (~1e-15 relative).
        np.testing.assert_allclose(
            batched.outputs.force_n[k], one.outputs.force_n, rtol=0, atol=1e-12 * 4000.0
        )


@jax.jit
def _loss(beta_e, nu, scale):
    fluid = fluid_at_depth(4500.0, nu_m2_per_s=nu, beta_e_pa=beta_e)
    u = standard_command_ma(0.3, scale=scale)
    res = simulate_open_loop(PlantParams(fluid=fluid), u)
    return jnp.mean((res.outputs.force_n / 1000.0) ** 2) + jnp.mean(res.outputs.p1s_pa / 1e7)


# slow: differentiated plant runs (44 s); the closed-loop gradients are checked by test_tune.py
# and test_robust.py
@pytest.mark.slow
def test_gradients_match_central_differences():
    x = np.array([7.6e8, 93e-6, 3.0])
    grad = np.asarray(jax.grad(lambda v: _loss(v[0], v[1], v[2]))(jnp.asarray(x)))
    assert np.all(np.isfinite(grad))
    for i in range(3):
        h = 1e-5 * x[i]
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        fd = (float(_loss(*xp)) - float(_loss(*xm))) / (2 * h)
        # Central difference at h = 1e-5 x: truncation ~1e-10, rounding ~1e-16/1e-5 relative.
        np.testing.assert_allclose(grad[i], fd, rtol=1e-5)


def test_no_nan_at_zero_spool_and_zero_pressure_difference():
    valve = valve_mod.ValveParams()

    def flows(x_v, p1s, p2s):
        q1, q2 = valve_mod.valve_flows(x_v, p1s, p2s, valve)
        return q1 + 2.0 * q2

    cases = [
        (0.0, 6.6e6, 8.4e6),  # spool exactly at null
        (1e-6, 15e6, 0.0),  # both open edges at exactly zero pressure drop
        (-1e-6, 0.0, 15e6),  # same, other direction
        (0.0, 15e6, 15e6),
        (2e-6, 16e6, -1e6),  # port above supply / below return: reverse flow
    ]
    for x_v, p1, p2 in cases:
        val = flows(x_v, p1, p2)
        grads = jax.grad(flows, argnums=(0, 1, 2))(x_v, p1, p2)
        assert np.isfinite(val) and all(np.isfinite(g) for g in grads)
    q1, _ = valve_mod.valve_flows(2e-6, 16e6, 8e6, valve)
    assert q1 < 0  # P_1s above supply pushes oil back into the supply edge, not clipped


# slow: (13 s)
@pytest.mark.slow
def test_gradient_through_spool_zero_crossing_is_finite():
    def loss(amp):
        # A sine command makes the spool cross zero repeatedly.
        u = amp * jnp.sin(2 * jnp.pi * 5.0 * jnp.arange(40) * 0.01)
        res = simulate_open_loop(plant_params_at_depth(0.0), u)
        return jnp.sum(res.outputs.force_n**2)

    g = jax.grad(loss)(0.2)
    assert np.isfinite(g) and g > 0


def test_signed_root_properties():
    dp = jnp.array([-1e7, -1e3, 0.0, 1e3, 7e5, 1e7])
    r = valve_mod.signed_root(dp, 1e4)
    assert float(r[2]) == 0.0
    np.testing.assert_allclose(r, -valve_mod.signed_root(-dp, 1e4), rtol=0)  # odd function
    # Away from the transition it is the square root to 0.25 (dp_t/dp)^2 (5e-5 at 0.7 MPa).
    np.testing.assert_allclose(r[4:], np.sqrt(dp[4:]), rtol=6e-5)
    slope0 = jax.grad(lambda x: valve_mod.signed_root(x, 1e4))(0.0)
    np.testing.assert_allclose(slope0, 1.0 / np.sqrt(1e4), rtol=1e-12)  # finite slope at 0

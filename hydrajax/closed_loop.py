"""Closed-loop simulation: plant + sensors + controller in one ``lax.scan`` (SPEC 4-5).

At each sample t_k: the sensors read the plant, the controller computes u_k, and the plant
is integrated over [t_k, t_k+1) with u_k held (RK4 substeps).  Everything that depends only
on depth and parameters (line matrices, estimator and ESO discretisations) is computed once,
before the loop.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax.control.controller import ControllerParams, controller_init, controller_step
from hydrajax.control.model import ControllerModel, controller_model
from hydrajax.control.sensors import SensorParams, measure
from hydrajax.faults import FaultScenario, faulty_period_step, sensed
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.fluid import FluidProps
from hydrajax.physics.plant import PlantParams
from hydrajax.references import Reference
from hydrajax.simulate import SimConfig, plant_period_step


class Trajectory(NamedTuple):
    """Sampled closed-loop trajectory; every leaf has shape (K,).

    Attributes:
        t_s: sample instants.
        force_ref_n: reference r.
        force_n: true force (load cell).
        force_pipeline_n: force from the pipeline-model chamber estimates (fed back).
        force_valve_port_n: naive force from the valve-port pressures.
        x_p_m: piston displacement.
        v_p_m_per_s, v_hat_m_per_s: true and ESO velocity.
        d_hat_m_per_s2: ESO disturbance estimate.
        p1c_pa, p2c_pa, p1c_hat_pa, p2c_hat_pa: true and estimated chamber pressures.
        p1s_pa, p2s_pa: valve-port pressures.
        u_ma: applied (saturated) command.
        k1f_per_s, k2f_per_s: gains in use (scheduled for EFABC).
        theta4_hat, theta5_hat: adaptive estimates.
        saturated: command saturated at this sample.
        measurement_held: a non-finite sensor reading was replaced by the last good one.
        finite: all plant outputs finite at this sample.
        diverged: the run has diverged at or before this sample (a non-finite output, or
            |F| > ``DIVERGENCE_FORCE_N``); it stays True once set (see ``divergence_time_s``).
    """

    t_s: jnp.ndarray
    force_ref_n: jnp.ndarray
    force_n: jnp.ndarray
    force_pipeline_n: jnp.ndarray
    force_valve_port_n: jnp.ndarray
    x_p_m: jnp.ndarray
    v_p_m_per_s: jnp.ndarray
    v_hat_m_per_s: jnp.ndarray
    d_hat_m_per_s2: jnp.ndarray
    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    p1c_hat_pa: jnp.ndarray
    p2c_hat_pa: jnp.ndarray
    p1s_pa: jnp.ndarray
    p2s_pa: jnp.ndarray
    u_ma: jnp.ndarray
    k1f_per_s: jnp.ndarray
    k2f_per_s: jnp.ndarray
    theta4_hat: jnp.ndarray
    theta5_hat: jnp.ndarray
    saturated: jnp.ndarray
    measurement_held: jnp.ndarray
    finite: jnp.ndarray
    diverged: jnp.ndarray


DIVERGENCE_FORCE_N = 1e6
"""|F| beyond which a run counts as diverged: 250x the 4 kN amplitude, 6x the largest force
the chambers can make at 15 MPa (A1 P_s ~ 0.12 MN), so only an unstable numerical run gets
there.  The tuning loss uses the same default (``LossSettings.divergence_force_n``)."""


def divergence_time_s(traj: Trajectory) -> jnp.ndarray:
    """First sample time at which the run diverged, s; +inf if it never did (vmappable)."""
    return jnp.min(jnp.where(traj.diverged, traj.t_s, jnp.inf), axis=-1)


@jax.jit
def simulate_closed_loop(
    plant_params: PlantParams,
    ctrl_params: ControllerParams,
    reference: Reference,
    config: SimConfig = SimConfig(),
    sensors: SensorParams = SensorParams(),
    key: jax.Array | None = None,
    controller_fluid: FluidProps | None = None,
    faults: FaultScenario | None = None,
) -> Trajectory:
    """Run one controller against one plant on one reference.

    Args:
        plant_params: the true plant (one depth; ``vmap`` over a batch).
        ctrl_params: controller parameters (``vmap`` over gain sets of one kind).
        reference: sampled reference (length K sets the horizon).
        config: sampling period (= controller period) and RK4 substeps.
        sensors: sensor noise / quantisation (off by default).
        key: PRNG key for sensor noise (default PRNGKey(0)).
        controller_fluid: oil the controller assumes; default: the plant's (depth known).
        faults: sensor and plant faults (``hydrajax.faults``); None: the healthy rig.

    Returns:
        Trajectory sampled at t_k = k Ts.
    """
    plant = plant_mod.build_plant(plant_params)
    model: ControllerModel = controller_model(plant_params, config.ts_s, fluid=controller_fluid)
    key = jax.random.PRNGKey(0) if key is None else key
    n = reference.force_n.shape[0]
    keys = jax.random.split(key, n)

    x0 = plant_mod.equilibrium_state(plant)
    y0 = plant_mod.outputs(x0, plant)
    m0 = measure(y0, keys[0], sensors)
    frozen0 = jnp.stack(list(m0))
    if faults is not None:
        m0, _ = sensed(m0, frozen0, 0.0, faults)
    c0 = controller_init(ctrl_params, model, m0)
    t = jnp.arange(n) * config.ts_s

    def step(carry, inputs):
        x, c, frozen, diverged = carry
        r, r_dot, k, t_k = inputs
        y = plant_mod.outputs(x, plant)
        meas = measure(y, k, sensors)
        if faults is not None:
            meas, frozen = sensed(meas, frozen, t_k, faults)
        c, u, diag = controller_step(c, meas, r, r_dot, ctrl_params, model)
        if faults is None:
            x_next = plant_period_step(x, u, plant, config)
        else:
            x_next = faulty_period_step(x, u, plant, t_k, config.ts_s, config.n_substeps, faults)
        finite = jnp.isfinite(y.force_n) & jnp.isfinite(y.p1s_pa) & jnp.isfinite(y.p2s_pa)
        # |F| <= limit is False for NaN too; the flag latches.
        diverged = diverged | ~(finite & (jnp.abs(y.force_n) <= DIVERGENCE_FORCE_N))
        out = Trajectory(
            t_s=t_k,
            force_ref_n=r,
            force_n=y.force_n,
            force_pipeline_n=diag.force_pipeline_n,
            force_valve_port_n=diag.force_valve_port_n,
            x_p_m=y.x_p_m,
            v_p_m_per_s=y.v_p_m_per_s,
            v_hat_m_per_s=diag.v_hat_m_per_s,
            d_hat_m_per_s2=diag.d_hat_m_per_s2,
            p1c_pa=y.p1c_pa,
            p2c_pa=y.p2c_pa,
            p1c_hat_pa=diag.p1c_hat_pa,
            p2c_hat_pa=diag.p2c_hat_pa,
            p1s_pa=y.p1s_pa,
            p2s_pa=y.p2s_pa,
            u_ma=u,
            k1f_per_s=diag.k1f_per_s,
            k2f_per_s=diag.k2f_per_s,
            theta4_hat=diag.theta4_hat,
            theta5_hat=diag.theta5_hat,
            saturated=diag.saturated,
            measurement_held=diag.measurement_held,
            finite=finite,
            diverged=diverged,
        )
        return (x_next, c, frozen, diverged), out

    carry0 = (x0, c0, frozen0, jnp.asarray(False))
    xs = (reference.force_n, reference.rate_n_per_s, keys, t)
    _, traj = jax.lax.scan(step, carry0, xs)
    return traj

"""Adaptive dynamic-surface backstepping on the load pressure (EABC, eqs. 26-33).

Per sample, with e3 = P_L_hat - P_Ld and the measured x1, P_1s, P_2s, the ESO velocity x2h
and the open-loop spool estimate x4h:

    x4d = (-k1 e3 + kappa th4 f1 x2h + P_Ld') / (th5 f2)      eq. (28), virtual control
    tau x4f' + x4f = x4d                                       eq. (30), DSC filter (exact)
    e4 = x4h - x4f                                             eq. (31)
    u = (th6 x4h - gamma th5 f2 e3 + x4f' - k2 e4) / th7       eq. (33)

Adaptive laws from V = e3^2/2 + lam1 th4~^2/2 + lam2 th5~^2/2 + e4^2/(2 gamma) + s^2/2
(eq. 45; th~ = th_hat - th):  th4' = -e3 f1 x2h / lam1 and th5' = +e3 f2 x4d / lam2 (the
printed th5 law has the wrong sign), projected onto their bounds and frozen while u is
saturated.  As model.md §10 says, the cross term of eq. (33) mixes Pa and m, hence the weight gamma.

``kappa`` (1 in the paper, the default) weights the velocity compensation of eq. (28).
The term is as large as the reference feed-forward (about two thirds of the chamber inflow
moves the piston against the stiff load), so it is only as good as the ESO velocity: with
a half-sample-delayed (ZOH) front end it turned estimate errors into positive feedback at
4500 m and below; with the first-order-hold front end every kappa in [0, 1] is stable at all
three depths (experiments/baseline_gains.py).  kappa is exposed as a tunable in [0, 1].
"""

from __future__ import annotations

from typing import NamedTuple

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass
from hydrajax.control.model import ControllerModel
from hydrajax.control.sensors import Measurement
from hydrajax.physics.valve import signed_root


@pytree_dataclass
class BacksteppingGains:
    """Tunable EABC gains and adaptation settings (SI).

    Attributes:
        k1_per_s: load-pressure error gain (a rate, 1/s).
        k2_per_s: spool error gain (1/s).
        lambda1: adaptation weight of theta4 (beta_e), dimensionless.
        lambda2: adaptation weight of theta5 (beta_e k_q).
        tau_s: DSC filter time constant.
        kappa: weight of the velocity compensation term of eq. (28), dimensionless.
        gamma: weight of the e3 cross term in eq. (33), m^2/Pa^2 (model.md §10: it mixes Pa and
            m; 1e-24 keeps it below 1 % of the spool-rate terms at e3 ~ 0.1 MPa).
        theta4_init, theta4_min, theta4_max: initial value and bounds of theta4_hat, Pa.
        theta5_init, theta5_min, theta5_max: the same for theta5_hat.
    """

    k1_per_s: jnp.ndarray = 10.0
    k2_per_s: jnp.ndarray = 400.0
    lambda1: jnp.ndarray = 1e-3
    lambda2: jnp.ndarray = 10.0
    tau_s: jnp.ndarray = 0.01
    kappa: jnp.ndarray = 1.0
    gamma: jnp.ndarray = 1e-24
    theta4_init: jnp.ndarray = 7e8
    theta4_min: jnp.ndarray = 6e8
    theta4_max: jnp.ndarray = 18e8
    theta5_init: jnp.ndarray = 3.262e5
    theta5_min: jnp.ndarray = 2.796e5
    theta5_max: jnp.ndarray = 8.388e5


class BacksteppingState(NamedTuple):
    """Adaptive estimates, DSC filter output and spool model state."""

    theta4_hat: jnp.ndarray
    theta5_hat: jnp.ndarray
    x4f_m: jnp.ndarray
    x4_hat_m: jnp.ndarray


class BacksteppingOutput(NamedTuple):
    """Raw command and diagnostics of one sample."""

    u_ma: jnp.ndarray
    x4d_m: jnp.ndarray
    f1: jnp.ndarray
    f2: jnp.ndarray


def backstepping_init(gains: BacksteppingGains) -> BacksteppingState:
    """Initial adaptive estimates; the DSC filter is seeded with x4d on the first sample."""
    zero = jnp.zeros_like(jnp.asarray(gains.theta4_init, dtype=float))
    return BacksteppingState(
        theta4_hat=zero + gains.theta4_init,
        theta5_hat=zero + gains.theta5_init,
        x4f_m=zero,
        x4_hat_m=zero,
    )


def pressure_coefficients(
    meas: Measurement, x4_m: jnp.ndarray, model: ControllerModel, include_line_volume: bool
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """f1 = A1/V1 + n A2/V2 and f2 = R1/V1 + n R2/V2 of eq. (18), from measured data.

    R1, R2 are the metering-edge roots at the measured port pressures, switched on the sign
    of the spool estimate (eq. 14).  With ``include_line_volume`` each chamber volume gets
    the oil of its line added (without it only ~0.63 of the commanded pressure rate
    is reached).  f2 is floored at 1 % of its null-point value: a port at supply pressure
    would otherwise make the virtual control of eq. (28) divide by ~0.
    """
    n_area = model.a2_m2 / model.a1_m2
    v_extra = model.v_line_m3 if include_line_volume else 0.0
    v1 = model.v10_m3 + model.a1_m2 * meas.x_p_m + v_extra
    v2 = model.v20_m3 - model.a2_m2 * meas.x_p_m + v_extra
    r1, r2 = metering_roots(meas, x4_m, model)
    f1 = model.a1_m2 / v1 + n_area * model.a2_m2 / v2
    f2 = r1 / v1 + n_area * r2 / v2
    f2_floor = 0.01 * jnp.sqrt(model.p_supply_pa - model.p_return_pa) / model.v10_m3
    return f1, jnp.maximum(f2, f2_floor)


def metering_roots(
    meas: Measurement, x4_m: jnp.ndarray, model: ControllerModel
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """R1, R2 of eq. (14): the signed square roots of the pressure drops across the two
    metering edges the spool estimate ``x4_m`` opens (supply to port 1 and port 2 to return
    for x4 >= 0, the other pair below), at the measured port pressures.  The valve flows are
    Q1 = k_q x4 R1 into line 1 and Q2 = k_q x4 R2 out of line 2."""
    root = lambda dp: signed_root(dp, model.dp_transition_pa)  # noqa: E731
    p_s, p_0 = model.p_supply_pa, model.p_return_pa
    to_supply = x4_m >= 0.0
    r1 = jnp.where(to_supply, root(p_s - meas.p1s_pa), root(meas.p1s_pa - p_0))
    r2 = jnp.where(to_supply, root(meas.p2s_pa - p_0), root(p_s - meas.p2s_pa))
    return r1, r2


def line_drop_force_n(meas: Measurement, x4_m: jnp.ndarray, model: ControllerModel) -> jnp.ndarray:
    """The force the two lines' laminar resistance takes off the valve-port force:
    R (A1 Q1 + A2 Q2) with Q1, Q2 the valve flows of the spool estimate (``metering_roots``)
    and R the DC resistance of one line in the assumed oil.

    Below the lines' first mode the flow is nearly the same along each line, so the port
    pressure leads the chamber pressure by R Q (the supply side) and lags it by R Q (the
    return side): A1 P_1c - A2 P_2c = A1 P_1s - A2 P_2s - R (A1 Q1 + A2 Q2).  The flow comes
    from the command history (the spool model), not from the noisy measured velocity."""
    r1, r2 = metering_roots(meas, x4_m, model)
    flow_term = model.k_q * x4_m * (model.a1_m2 * r1 + model.a2_m2 * r2)
    return model.line_resistance_pa_s_per_m3 * flow_term


def backstepping_command(
    state: BacksteppingState,
    meas: Measurement,
    e3_pa: jnp.ndarray,
    p_ld_rate_pa_per_s: jnp.ndarray,
    x2_hat_m_per_s: jnp.ndarray,
    k1_per_s: jnp.ndarray,
    k2_per_s: jnp.ndarray,
    gains: BacksteppingGains,
    model: ControllerModel,
    first_sample: jnp.ndarray,
    include_line_volume: bool,
) -> BacksteppingOutput:
    """Evaluate eqs. (28), (31), (33) at the current sample (no state change)."""
    f1, f2 = pressure_coefficients(meas, state.x4_hat_m, model, include_line_volume)
    th4, th5 = state.theta4_hat, state.theta5_hat
    velocity_comp = gains.kappa * th4 * f1 * x2_hat_m_per_s
    x4d = (-k1_per_s * e3_pa + velocity_comp + p_ld_rate_pa_per_s) / (th5 * f2)
    x4f = jnp.where(first_sample, x4d, state.x4f_m)  # eq. (30): x4f(0) = x4d(0)
    x4f_rate = (x4d - x4f) / gains.tau_s
    e4 = state.x4_hat_m - x4f
    theta6 = 1.0 / model.tau_v_s
    theta7 = model.k_i_m_per_ma / model.tau_v_s
    u = (
        theta6 * state.x4_hat_m - gains.gamma * th5 * f2 * e3_pa + x4f_rate - k2_per_s * e4
    ) / theta7
    return BacksteppingOutput(u_ma=u, x4d_m=x4d, f1=f1, f2=f2)


def backstepping_update(
    state: BacksteppingState,
    out: BacksteppingOutput,
    e3_pa: jnp.ndarray,
    x2_hat_m_per_s: jnp.ndarray,
    u_applied_ma: jnp.ndarray,
    saturated: jnp.ndarray,
    gains: BacksteppingGains,
    model: ControllerModel,
    first_sample: jnp.ndarray,
    adapt: bool,
) -> BacksteppingState:
    """Advance adaptation, DSC filter and spool model to the next sample."""
    ts = model.ts_s
    th4, th5 = state.theta4_hat, state.theta5_hat
    if adapt:
        # Lyapunov-consistent laws (see module docstring), frozen under saturation.
        run = jnp.where(saturated, 0.0, 1.0)
        th4 = th4 + run * ts * (-e3_pa * out.f1 * x2_hat_m_per_s / gains.lambda1)
        th5 = th5 + run * ts * (e3_pa * out.f2 * out.x4d_m / gains.lambda2)
        th4 = jnp.clip(th4, gains.theta4_min, gains.theta4_max)  # projection onto bounds
        th5 = jnp.clip(th5, gains.theta5_min, gains.theta5_max)
    # Exact discretisation of the first-order filter and of the spool model (eq. 15).
    a_f = jnp.exp(-ts / gains.tau_s)
    x4f = jnp.where(first_sample, out.x4d_m, state.x4f_m)
    x4f = a_f * x4f + (1.0 - a_f) * out.x4d_m
    x4 = spool_model_step(state.x4_hat_m, u_applied_ma, model)
    return BacksteppingState(theta4_hat=th4, theta5_hat=th5, x4f_m=x4f, x4_hat_m=x4)


def spool_model_step(
    x4_m: jnp.ndarray, u_applied_ma: jnp.ndarray, model: ControllerModel
) -> jnp.ndarray:
    """The spool estimate one sample on: eq. (15)'s first-order valve, discretised exactly
    under a held command."""
    a_v = jnp.exp(-model.ts_s / model.tau_v_s)
    return a_v * x4_m + (1.0 - a_v) * model.k_i_m_per_ma * u_applied_ma

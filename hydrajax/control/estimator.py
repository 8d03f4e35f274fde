"""Pipeline-model chamber-pressure estimator fused with the ESO (model.md §8).

Each line is the eq. (1) modal model: inputs the measured valve-port pressure P_u and the
flow Q_d at the cylinder end, output the cylinder-end pressure P_d.  Q_d comes from the
ESO's velocity estimate (the paper: Q_d = A1 v_hat for line A, -A2 v_hat for line B), and
the ESO in turn is driven by the load pressure P_L = P_1c - (A2/A1) P_2c of the estimator.

That loop is stiff: the line resistance acts on the estimated piston like a damper of
~2e5 N s/m on 17.8 kg, and the estimated mass on the line compliance rings near 2900 rad/s.
Run at Ts = 0.01 s as two blocks that exchange last-sample values it diverges (spectral
radius 84 at 0 m), and even an exact algebraic solve of the exchange leaves the ringing mode
unstable at low viscosity.  So the whole front end -- ESO (3 states) plus both estimator
lines (2 x 2n states) -- is assembled as ONE linear time-invariant system in the measured
inputs (x_p, P_1s, P_2s) and discretised exactly (ZOH) once per run: stable whenever the
continuous system is, for any Ts.

Chamber inflow, both forms of model.md §8 (``tests/test_estimator.py`` measures which
estimates better):

* ``velocity``: Q_1c = A1 v_hat, Q_2c = A2 v_hat (paper);
* ``velocity_compression``: adds the compression flow V/beta dP_c/dt of each chamber, with
  dP_c/dt taken from the estimator's own line equations (solved algebraically: P_d' depends
  linearly on Q_d).  Against the stiff load the piston barely moves and about a third of the
  inflow is oil compression.
"""

from __future__ import annotations

from typing import NamedTuple

import jax.numpy as jnp

from hydrajax.control.model import ControllerModel
from hydrajax.control.observer import eso_continuous
from hydrajax.control.sensors import Measurement
from hydrajax.integrate import foh_discretise

INFLOW_MODELS: tuple[str, ...] = ("velocity", "velocity_compression")


class FrontEndMatrices(NamedTuple):
    """Discrete front end z_k = Phi z_{k-1} + Gamma_prev w_{k-1} + Gamma_now w_k.

    w = [x_p, P_1s, P_2s] is the measurement.  The measured signals are taken as linear
    between samples (first-order hold): exact for ramps, so the estimate neither lags the
    newest sample (ZOH of w_{k-1}) nor leads it (ZOH of w_k); at 5 Hz the
    half-sample phase error of ZOH (0.16 rad) vanishes.  Exact at DC.

    Attributes:
        phi: (m, m) with m = 3 + 4 n; states [x1h, x2h, d2h, line A (n x 2), line B (n x 2)].
        gamma_prev, gamma_now: (m, 3) weights of the previous and the newest measurement.
        c_p1c, c_p2c: (m,) rows reading the estimated chamber pressures from z.
    """

    phi: jnp.ndarray
    gamma_prev: jnp.ndarray
    gamma_now: jnp.ndarray
    c_p1c: jnp.ndarray
    c_p2c: jnp.ndarray


class FrontEndEstimate(NamedTuple):
    """What the front end hands to the control law each sample (SI)."""

    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    force_n: jnp.ndarray  # "force from the pipeline model", A1 P1c_hat - A2 P2c_hat
    v_hat_m_per_s: jnp.ndarray
    d_hat_m_per_s2: jnp.ndarray


def _line_block(
    model: ControllerModel,
    area_sign: float,
    area: jnp.ndarray,
    volume: jnp.ndarray,
    inflow_model: str,
):
    """Continuous equations of one estimator line with its inflow law.

    Returns (A_xx (2n, 2n), a_xv (2n,), b_xp (2n,)) such that the line states obey
    x' = A_xx x + a_xv v_hat + b_xp P_u.  ``area_sign`` is +1 for line A (Q_d = +A1 v) and
    -1 for line B (Q_d = -A2 v).
    """
    a, bg = model.line_a, model.line_bg
    n = a.shape[0]
    eye_n = jnp.eye(n)
    # Block-diagonal modal feedback; inputs P_u (column 0 of B G) and Q_d (column 1).
    a_xx = jnp.einsum("ij,iab->iajb", eye_n, a).reshape(2 * n, 2 * n)
    b_p = bg[:, :, 0].reshape(2 * n)
    b_q = bg[:, :, 1].reshape(2 * n)
    c_p = jnp.tile(jnp.array([1.0, 0.0]), n)  # P_d = sum of the modal pressures
    # Q_d = s A v + k P_d' with P_d' = c_p (A_xx x + b_p P_u + b_q Q_d), k = V/beta (or 0).
    k = volume / model.beta_e_pa if inflow_model == "velocity_compression" else 0.0
    denom = 1.0 - k * (c_p @ b_q)  # c_p b_q < 0 (flow into the end lowers P_d'): denom > 1
    q_x = k * (c_p @ a_xx) / denom
    q_v = area_sign * area / denom
    q_p = k * (c_p @ b_p) / denom
    return a_xx + jnp.outer(b_q, q_x), b_q * q_v, b_p + b_q * q_p, c_p


def frontend_continuous(
    w0_rad_per_s: jnp.ndarray, model: ControllerModel, inflow_model: str = "velocity_compression"
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """The continuous fused front end z' = A z + B w, w = [x_p, P_1s, P_2s].

    Returns:
        (A (m, m), B (m, 3)), states ordered [x1h, x2h, d2h, line A, line B].
    """
    if inflow_model not in INFLOW_MODELS:
        raise ValueError(f"unknown inflow_model {inflow_model!r}; choose one of {INFLOW_MODELS}")
    n2 = 2 * model.line_a.shape[0]
    a_e, b_e = eso_continuous(w0_rad_per_s, model)  # ESO inputs [x1, P_L]
    a_a, v_a, p_a, c_p = _line_block(model, +1.0, model.a1_m2, model.v10_m3, inflow_model)
    a_b, v_b, p_b, _ = _line_block(model, -1.0, model.a2_m2, model.v20_m3, inflow_model)
    n_area = model.a2_m2 / model.a1_m2
    zeros_n = jnp.zeros((n2, n2))
    zeros_3n = jnp.zeros((n2, 3))
    # ESO rows: P_L = c_p x_A - n c_p x_B enters through the ESO's P_L column.
    eso_rows = jnp.concatenate(
        [a_e, jnp.outer(b_e[:, 1], c_p), jnp.outer(b_e[:, 1], -n_area * c_p)], axis=1
    )
    # Line rows: only the ESO velocity (state index 1) couples into the lines.
    line_a_rows = jnp.concatenate([zeros_3n.at[:, 1].set(v_a), a_a, zeros_n], axis=1)
    line_b_rows = jnp.concatenate([zeros_3n.at[:, 1].set(v_b), zeros_n, a_b], axis=1)
    a_c = jnp.concatenate([eso_rows, line_a_rows, line_b_rows], axis=0)
    zero_col = jnp.zeros(n2)
    b_c = jnp.concatenate(
        [
            jnp.stack([b_e[:, 0], jnp.zeros(3), jnp.zeros(3)], axis=1),
            jnp.stack([zero_col, p_a, zero_col], axis=1),
            jnp.stack([zero_col, zero_col, p_b], axis=1),
        ],
        axis=0,
    )
    return a_c, b_c


def frontend_matrices(
    w0_rad_per_s: jnp.ndarray, model: ControllerModel, inflow_model: str = "velocity_compression"
) -> FrontEndMatrices:
    """Assemble the continuous front end and discretise it exactly at the controller period."""
    a_c, b_c = frontend_continuous(w0_rad_per_s, model, inflow_model)
    n2 = 2 * model.line_a.shape[0]
    c_p = jnp.tile(jnp.array([1.0, 0.0]), n2 // 2)  # P_d = sum of the modal pressures
    # Balance units before the exponential: every state and input measured in Pa.
    z0 = model.z0_pa_s_per_m3
    line_scale = jnp.tile(jnp.stack([jnp.ones_like(z0), z0]), n2 // 2)
    eso_scale = jnp.stack(
        [
            model.stiffness_n_per_m / model.a1_m2,  # m -> Pa of spring force
            z0 * model.a1_m2,  # m/s -> Pa of line pressure drop
            model.mass_kg / model.a1_m2,  # m/s^2 -> Pa of inertia force
        ]
    )
    state_scale = jnp.concatenate([eso_scale, line_scale, line_scale])
    input_scale = jnp.stack([eso_scale[0], jnp.ones_like(z0), jnp.ones_like(z0)])
    phi, g_prev, g_now = foh_discretise(a_c, b_c, model.ts_s, state_scale, input_scale)
    zeros_line = jnp.zeros(n2)
    c_p1c = jnp.concatenate([jnp.zeros(3), c_p, zeros_line])
    c_p2c = jnp.concatenate([jnp.zeros(3), zeros_line, c_p])
    return FrontEndMatrices(phi=phi, gamma_prev=g_prev, gamma_now=g_now, c_p1c=c_p1c, c_p2c=c_p2c)


def _inputs(meas: Measurement) -> jnp.ndarray:
    return jnp.stack([meas.x_p_m, meas.p1s_pa, meas.p2s_pa])


class FrontEndState(NamedTuple):
    """Front-end memory: the fused state z and the previous measurement w_{k-1}."""

    z: jnp.ndarray
    w_prev: jnp.ndarray


def frontend_init(mats: FrontEndMatrices, meas: Measurement) -> FrontEndState:
    """Rest state for a constant measurement: z = (I - Phi)^-1 (Gamma_prev + Gamma_now) w."""
    eye = jnp.eye(mats.phi.shape[0])
    w = _inputs(meas)
    z = jnp.linalg.solve(eye - mats.phi, (mats.gamma_prev + mats.gamma_now) @ w)
    return FrontEndState(z=z, w_prev=w)


def frontend_estimate(
    z: jnp.ndarray, mats: FrontEndMatrices, model: ControllerModel
) -> FrontEndEstimate:
    """Read the estimates out of the front-end state."""
    p1c = mats.c_p1c @ z
    p2c = mats.c_p2c @ z
    return FrontEndEstimate(
        p1c_pa=p1c,
        p2c_pa=p2c,
        force_n=model.a1_m2 * p1c - model.a2_m2 * p2c,
        v_hat_m_per_s=z[1],
        d_hat_m_per_s2=z[2],
    )


def frontend_step(
    state: FrontEndState, meas: Measurement, mats: FrontEndMatrices, model: ControllerModel
) -> tuple[FrontEndState, FrontEndEstimate]:
    """One sample: update with the newest measurement, then read the estimates."""
    w = _inputs(meas)
    z = _matvec(mats.phi, state.z) + _matvec(mats.gamma_prev, state.w_prev)
    z = z + _matvec(mats.gamma_now, w)
    return FrontEndState(z=z, w_prev=w), frontend_estimate(z, mats, model)


def _matvec(a: jnp.ndarray, x: jnp.ndarray) -> jnp.ndarray:
    """``a @ x`` as a multiply and a sum.  Under ``vmap`` a matrix product becomes a batched
    dot, which XLA:CPU hands to a library (Eigen) call; a loop holding one cannot be
    compiled into a single function (``hydrajax.xla_flags``), and this product runs once
    per sample inside the closed loop.  At 19 x 19 the multiply-sum costs no more."""
    return jnp.sum(a * x[..., None, :], axis=-1)


def valve_port_force_n(meas: Measurement, model: ControllerModel) -> jnp.ndarray:
    """The naive force A1 P_1s - A2 P_2s that ignores the lines (paper, Figs. 8-10)."""
    return model.a1_m2 * meas.p1s_pa - model.a2_m2 * meas.p2s_pa

"""Extended state observer for piston velocity and lumped disturbance (eq. 22, corrected).

Continuous form (model.md §8), with x1 the measured displacement and x3 = P_L the load pressure
from the pipeline estimator:

    x1h' = x2h - 3 w0 (x1h - x1)
    x2h' = -theta1 x1 - theta2 x2h + theta3 x3 + d2h - 3 w0^2 (x1h - x1)
    d2h' = -w0^3 (x1h - x1)

theta1 = k/m, theta2 = b/m, theta3 = A1/m.  The *measured* x1 is used in the spring term:
with x1h there, the ~1676 rad/s spring-mass mode enters the observer and a 10 ms update is
unstable.  The observer is linear time-invariant in (x1, x3), so it is discretised exactly
(ZOH) once per run: stable for every w0 > 0 and any Ts.
"""

from __future__ import annotations

from typing import NamedTuple

import jax.numpy as jnp

from hydrajax.control.model import ControllerModel
from hydrajax.integrate import zoh_discretise


class EsoState(NamedTuple):
    """Estimates of displacement (m), velocity (m/s) and disturbance d2 (m/s^2)."""

    x1_hat_m: jnp.ndarray
    x2_hat_m_per_s: jnp.ndarray
    d2_hat_m_per_s2: jnp.ndarray


def eso_continuous(w0_rad_per_s: jnp.ndarray, model: ControllerModel):
    """Continuous observer matrices (A (3, 3), B (3, 2)) for inputs [x1, P_L]."""
    w = jnp.asarray(w0_rad_per_s)
    th1 = model.stiffness_n_per_m / model.mass_kg
    th2 = model.damping_n_s_per_m / model.mass_kg
    th3 = model.a1_m2 / model.mass_kg
    zero = jnp.zeros_like(w)
    a = jnp.stack(
        [
            jnp.stack([-3.0 * w, zero + 1.0, zero]),
            jnp.stack([-3.0 * w**2, zero - th2, zero + 1.0]),
            jnp.stack([-(w**3), zero, zero]),
        ]
    )
    b = jnp.stack(
        [
            jnp.stack([3.0 * w, zero]),
            jnp.stack([3.0 * w**2 - th1, zero + th3]),
            jnp.stack([w**3, zero]),
        ]
    )
    return a, b


def eso_discrete(w0_rad_per_s: jnp.ndarray, model: ControllerModel):
    """Exact ZOH discretisation (Phi (3, 3), Gamma (3, 2)) at the controller period."""
    a, b = eso_continuous(w0_rad_per_s, model)
    # Balance with the paper's scaled error (eq. 24): (x1, x2/w0, d2/w0^2).
    w = jnp.asarray(w0_rad_per_s, dtype=a.dtype)
    state_scale = jnp.stack([jnp.ones_like(w), 1.0 / w, 1.0 / w**2])
    return zoh_discretise(a, b, model.ts_s, state_scale=state_scale)


def eso_init(x1_m: jnp.ndarray) -> EsoState:
    """Start at the measured displacement, at rest, with no disturbance."""
    zero = jnp.zeros_like(x1_m)
    return EsoState(x1_m, zero, zero)


def eso_step(
    state: EsoState, x1_m: jnp.ndarray, p_l_pa: jnp.ndarray, phi: jnp.ndarray, gamma: jnp.ndarray
) -> EsoState:
    """One sample: the newest inputs are treated as held over the past period (no delay)."""
    x = jnp.stack(state)
    x = phi @ x + gamma @ jnp.stack([x1_m, p_l_pa])
    return EsoState(x[0], x[1], x[2])

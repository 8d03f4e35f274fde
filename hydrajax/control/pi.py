"""PI force controller with conditional-integration anti-windup (model.md §9)."""

from __future__ import annotations

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass


@pytree_dataclass
class PIGains:
    """u = kp e + ki int(e) dt, e = F_d - F_hat.

    Attributes:
        kp_ma_per_n: proportional gain, mA/N.
        ki_ma_per_n_s: integral gain, mA/(N s).
    """

    kp_ma_per_n: jnp.ndarray = 6e-4
    ki_ma_per_n_s: jnp.ndarray = 5e-3


def pi_command(
    integral_n_s: jnp.ndarray,
    error_n: jnp.ndarray,
    gains: PIGains,
    ts_s: jnp.ndarray,
    u_max_ma: jnp.ndarray,
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """One sample of the PI law.

    Anti-windup: the integral is frozen while the command is saturated *and* the error
    would drive it further into saturation (conditional integration).

    Returns:
        (new integral (N s), raw command u (mA, before saturation)).
    """
    u = gains.kp_ma_per_n * error_n + gains.ki_ma_per_n_s * integral_n_s
    winding_up = (jnp.abs(u) >= u_max_ma) & (jnp.sign(error_n) == jnp.sign(u))
    new_integral = integral_n_s + jnp.where(winding_up, 0.0, error_n * ts_s)
    return new_integral, u

"""Servo valve: first-order spool and critically lapped four-way metering edges (eqs. 13-15).

The command ``u_ma`` is a current in mA, the only non-SI quantity in hydrajax.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass


@pytree_dataclass
class ValveParams:
    """Servo-valve data (Table 2 and model.md §4).

    Attributes:
        tau_v_s: spool time constant, s (1/1068).
        k_i_m_per_ma: spool gain, m/mA (+-60 um at 10 mA).
        k_q: flow gain, m^2 s^-1 Pa^-1/2 (3.14 L/min at full spool and 3.5 MPa per edge).
        p_supply_pa: supply pressure P_s (gauge to the compensated ambient), Pa.
        p_return_pa: return pressure P_0, Pa.
        dp_transition_pa: width of the smooth root's transition around dp = 0, Pa.
        u_max_ma: command saturation, mA.
    """

    tau_v_s: jnp.ndarray = 1.0 / 1068.0
    k_i_m_per_ma: jnp.ndarray = 6e-6
    k_q: jnp.ndarray = 4.66e-4
    p_supply_pa: jnp.ndarray = 15e6
    p_return_pa: jnp.ndarray = 0.0
    dp_transition_pa: jnp.ndarray = 1e4
    u_max_ma: jnp.ndarray = 10.0


def spool_rhs(x_v_m: jnp.ndarray, u_ma: jnp.ndarray, valve: ValveParams) -> jnp.ndarray:
    """Spool dynamics x_v' = -x_v/tau_v + (k_i/tau_v) u (eq. 15)."""
    return (valve.k_i_m_per_ma * u_ma - x_v_m) / valve.tau_v_s


def signed_root(dp_pa: jnp.ndarray, dp_transition_pa: jnp.ndarray) -> jnp.ndarray:
    """Sign-preserving square root dp / (dp^2 + dp_t^2)^(1/4) (model.md §4).

    Smooth (C-infinity) through dp = 0 with slope 1/sqrt(dp_t) there, equal to
    sign(dp) sqrt|dp| within 0.25 (dp_t/dp)^2 relative (5e-5 at the 0.7 MPa minimum
    edge drop of normal runs).  The radicand is >= dp_t^2 > 0: no sqrt of zero.

    Evaluated as dp * rsqrt(sqrt(.)): two vectorised square-root instructions instead of a
    general ``pow``, which XLA's CPU backend evaluates far more slowly (measured while
    profiling: the batch-64 plant step went from 1.6 to 2.7 M trajectory-steps/s).
    """
    radicand = dp_pa * dp_pa + dp_transition_pa * dp_transition_pa
    return dp_pa * jax.lax.rsqrt(jnp.sqrt(radicand))


def valve_flows(
    x_v_m: jnp.ndarray, p1s_pa: jnp.ndarray, p2s_pa: jnp.ndarray, valve: ValveParams
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Metering-edge flows of eq. (13).

    Args:
        x_v_m: spool displacement, m.
        p1s_pa, p2s_pa: pressures at valve ports A and B, Pa.
        valve: valve data.

    Returns:
        (q1s, q2s) in m^3/s: q1s flows out of port A toward line A, q2s flows from line B
        into port B.  A port pressure above supply (or below return) reverses the flow
        through the open edge; it is not clipped.
    """
    root = lambda dp: signed_root(dp, valve.dp_transition_pa)  # noqa: E731
    dp1, dp2 = _edge_drops(x_v_m, p1s_pa, p2s_pa, valve)
    return valve.k_q * x_v_m * root(dp1), valve.k_q * x_v_m * root(dp2)


def _edge_drops(
    x_v_m: jnp.ndarray, p1s_pa: jnp.ndarray, p2s_pa: jnp.ndarray, valve: ValveParams
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Pressure drops across the two open metering edges, (P_s - P_1s, P_2s - P_0) for
    x_v >= 0, (P_1s - P_0, P_s - P_2s) otherwise.

    The s(x_v) switch of eq. (14).  Both branches are finite with finite derivatives for any
    pressure, so a plain where cannot leak NaN; the flow is continuous (zero) at x_v = 0, only
    its slope changes between the edges, as for a real critically lapped spool.  Selecting the
    drop first and rooting once per flow halves the roots of rooting both candidates (same
    values and derivatives; profiled: batch-64 plant step 2.7 -> 4.0 M trajectory-steps/s).
    """
    p_s, p_0 = valve.p_supply_pa, valve.p_return_pa
    opening_to_supply = x_v_m >= 0.0
    dp1 = jnp.where(opening_to_supply, p_s - p1s_pa, p1s_pa - p_0)
    dp2 = jnp.where(opening_to_supply, p2s_pa - p_0, p_s - p2s_pa)
    return dp1, dp2


def signed_root_slope(dp_pa: jnp.ndarray, dp_transition_pa: jnp.ndarray) -> jnp.ndarray:
    """d/d(dp) of ``signed_root``: R^(-1/4) (1 - dp^2 / (2 R)) with R = dp^2 + dp_t^2 > 0."""
    radicand = dp_pa * dp_pa + dp_transition_pa * dp_transition_pa
    return jax.lax.rsqrt(jnp.sqrt(radicand)) * (1.0 - 0.5 * dp_pa * dp_pa / radicand)


def valve_flows_vjp(
    x_v_m: jnp.ndarray,
    p1s_pa: jnp.ndarray,
    p2s_pa: jnp.ndarray,
    valve: ValveParams,
    q1s_bar: jnp.ndarray,
    q2s_bar: jnp.ndarray,
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Transpose of the Jacobian of ``valve_flows`` in (x_v, P_1s, P_2s).

    The edge switch is a step in x_v with zero derivative (as autodiff of ``where`` has);
    the flow is continuous there because both branches vanish with x_v.

    Returns:
        (x_v_bar, p1s_bar, p2s_bar).
    """
    dp_t = valve.dp_transition_pa
    dp1, dp2 = _edge_drops(x_v_m, p1s_pa, p2s_pa, valve)
    x_v_bar = valve.k_q * (q1s_bar * signed_root(dp1, dp_t) + q2s_bar * signed_root(dp2, dp_t))
    dp1_bar = q1s_bar * valve.k_q * x_v_m * signed_root_slope(dp1, dp_t)
    dp2_bar = q2s_bar * valve.k_q * x_v_m * signed_root_slope(dp2, dp_t)
    opening_to_supply = x_v_m >= 0.0  # d(drop)/d(port pressure) is -1 or +1 by edge
    p1s_bar = jnp.where(opening_to_supply, -dp1_bar, dp1_bar)
    p2s_bar = jnp.where(opening_to_supply, dp2_bar, -dp2_bar)
    return x_v_bar, p1s_bar, p2s_bar

"""Double-acting cylinder chambers, piston and stiff load (eqs. 11-12)."""

from __future__ import annotations

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass


@pytree_dataclass
class CylinderParams:
    """Cylinder, piston and load data (Table 2 and model.md §5).

    Attributes:
        a1_m2, a2_m2: piston areas facing chamber 1 (bore) and chamber 2 (annulus), m^2.
        v10_m3, v20_m3: chamber volumes at x_p = 0, m^3.
        c_internal_m3_per_s_pa: internal (cross-piston) leakage coefficient c_i.
        c_external_m3_per_s_pa: external leakage coefficient c_e.
        mass_kg: equivalent moving mass m.
        damping_n_s_per_m: viscous damping b.
        stiffness_n_per_m: load stiffness k.
        f_coulomb_n: Coulomb friction level of the optional load friction.
        v_coulomb_m_per_s: velocity scale of its tanh smoothing (finite slope at v = 0).
        b_load_n_s_per_m: extra viscous load friction.
        f_external_n: constant external load force.
    """

    a1_m2: jnp.ndarray = 2.375e-3
    a2_m2: jnp.ndarray = 1.885e-3
    v10_m3: jnp.ndarray = 7.55e-5
    v20_m3: jnp.ndarray = 7.55e-5
    c_internal_m3_per_s_pa: jnp.ndarray = 0.0
    c_external_m3_per_s_pa: jnp.ndarray = 0.0
    mass_kg: jnp.ndarray = 17.8
    damping_n_s_per_m: jnp.ndarray = 25.0
    stiffness_n_per_m: jnp.ndarray = 5e7
    f_coulomb_n: jnp.ndarray = 0.0
    v_coulomb_m_per_s: jnp.ndarray = 1e-4
    b_load_n_s_per_m: jnp.ndarray = 0.0
    f_external_n: jnp.ndarray = 0.0


def chamber_volumes(x_p_m: jnp.ndarray, cyl: CylinderParams) -> tuple[jnp.ndarray, jnp.ndarray]:
    """V1 = V10 + A1 x_p, V2 = V20 - A2 x_p (eq. 12), m^3."""
    return cyl.v10_m3 + cyl.a1_m2 * x_p_m, cyl.v20_m3 - cyl.a2_m2 * x_p_m


def chamber_pressure_rates(
    p1c_pa: jnp.ndarray,
    p2c_pa: jnp.ndarray,
    q1c_m3_per_s: jnp.ndarray,
    q2c_m3_per_s: jnp.ndarray,
    x_p_m: jnp.ndarray,
    v_p_m_per_s: jnp.ndarray,
    beta_e_pa: jnp.ndarray,
    cyl: CylinderParams,
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Chamber continuity (eq. 12).

    ``q1c`` flows into chamber 1 and ``q2c`` out of chamber 2, both at the cylinder end of
    the lines (the line outputs, not the valve flows).
    """
    v1, v2 = chamber_volumes(x_p_m, cyl)
    leak_internal = cyl.c_internal_m3_per_s_pa * (p1c_pa - p2c_pa)
    dp1 = (
        beta_e_pa
        / v1
        * (
            q1c_m3_per_s
            - cyl.a1_m2 * v_p_m_per_s
            - leak_internal
            - cyl.c_external_m3_per_s_pa * p1c_pa
        )
    )
    dp2 = (
        beta_e_pa
        / v2
        * (
            -q2c_m3_per_s
            + cyl.a2_m2 * v_p_m_per_s
            + leak_internal
            - cyl.c_external_m3_per_s_pa * p2c_pa
        )
    )
    return dp1, dp2


def chamber_pressure_rates_vjp(
    p1c_pa: jnp.ndarray,
    p2c_pa: jnp.ndarray,
    q1c_m3_per_s: jnp.ndarray,
    q2c_m3_per_s: jnp.ndarray,
    x_p_m: jnp.ndarray,
    v_p_m_per_s: jnp.ndarray,
    beta_e_pa: jnp.ndarray,
    cyl: CylinderParams,
    dp1_bar: jnp.ndarray,
    dp2_bar: jnp.ndarray,
) -> tuple[jnp.ndarray, ...]:
    """Transpose of the Jacobian of ``chamber_pressure_rates`` in its state arguments.

    dP1/dt = beta/V1 (.), linear in the pressures, flows and velocity; V1 = V10 + A1 x_p
    gives d(dP1/dt)/dx_p = -(dP1/dt) A1 / V1 (and +(dP2/dt) A2 / V2 for chamber 2).

    Returns:
        (p1c_bar, p2c_bar, q1c_bar, q2c_bar, x_p_bar, v_p_bar).
    """
    v1, v2 = chamber_volumes(x_p_m, cyl)
    dp1, dp2 = chamber_pressure_rates(
        p1c_pa, p2c_pa, q1c_m3_per_s, q2c_m3_per_s, x_p_m, v_p_m_per_s, beta_e_pa, cyl
    )
    g1 = dp1_bar * beta_e_pa / v1
    g2 = dp2_bar * beta_e_pa / v2
    c_i, c_e = cyl.c_internal_m3_per_s_pa, cyl.c_external_m3_per_s_pa
    p1c_bar = -(c_i + c_e) * g1 + c_i * g2
    p2c_bar = c_i * g1 - (c_i + c_e) * g2
    v_p_bar = -cyl.a1_m2 * g1 + cyl.a2_m2 * g2
    x_p_bar = -dp1_bar * dp1 * cyl.a1_m2 / v1 + dp2_bar * dp2 * cyl.a2_m2 / v2
    return p1c_bar, p2c_bar, g1, -g2, x_p_bar, v_p_bar


def piston_force_n(p1c_pa: jnp.ndarray, p2c_pa: jnp.ndarray, cyl: CylinderParams) -> jnp.ndarray:
    """Hydraulic output force F = A1 P1c - A2 P2c (what the load cell measures), N."""
    return cyl.a1_m2 * p1c_pa - cyl.a2_m2 * p2c_pa


def load_force_n(x_p_m: jnp.ndarray, v_p_m_per_s: jnp.ndarray, cyl: CylinderParams) -> jnp.ndarray:
    """External load F_l: smooth Coulomb + viscous friction + constant force (model.md §5)."""
    coulomb = cyl.f_coulomb_n * jnp.tanh(v_p_m_per_s / cyl.v_coulomb_m_per_s)
    return coulomb + cyl.b_load_n_s_per_m * v_p_m_per_s + cyl.f_external_n


def piston_acceleration(
    force_n: jnp.ndarray, x_p_m: jnp.ndarray, v_p_m_per_s: jnp.ndarray, cyl: CylinderParams
) -> jnp.ndarray:
    """m x'' = F - b x' - k x - F_l (eq. 11), m/s^2."""
    f_load = load_force_n(x_p_m, v_p_m_per_s, cyl)
    spring_damper = cyl.damping_n_s_per_m * v_p_m_per_s + cyl.stiffness_n_per_m * x_p_m
    return (force_n - spring_damper - f_load) / cyl.mass_kg


def piston_acceleration_vjp(
    x_p_m: jnp.ndarray, v_p_m_per_s: jnp.ndarray, cyl: CylinderParams, acc_bar: jnp.ndarray
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Transpose of the Jacobian of ``piston_acceleration``: (force_bar, x_p_bar, v_p_bar)."""
    h = acc_bar / cyl.mass_kg
    tanh_v = jnp.tanh(v_p_m_per_s / cyl.v_coulomb_m_per_s)
    d_load_dv = cyl.f_coulomb_n * (1.0 - tanh_v * tanh_v) / cyl.v_coulomb_m_per_s
    v_p_bar = -h * (cyl.damping_n_s_per_m + cyl.b_load_n_s_per_m + d_load_dv)
    return h, -h * cyl.stiffness_n_per_m, v_p_bar

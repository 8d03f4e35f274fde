"""Working depth -> hydraulic-oil properties (model.md §1).

The rig is pressure compensated: ambient sea pressure does not load the pistons, it only
changes the oil.  Viscosity follows Barus' law in ambient pressure, the effective bulk
modulus combines the oil (taken at the mean chamber pressure) in series with hose/seal
compliance, and density follows the Tait-like law implied by a linear bulk modulus.

Everything is pure ``jax.numpy`` and differentiable in depth and temperature.  Any property
can be overridden directly, e.g. to emulate the paper's lab oils (32#, 150#) at 20 C.
"""

from __future__ import annotations

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass

MAX_DEPTH_M = 11_000.0
"""Deepest working depth the ambient-pressure map is defined for (Challenger Deep)."""

_P_AMB_KNEE_DEPTH_M = 4_500.0
_P_AMB_KNEE_PA = 45e6  # paper: 45 MPa at 4500 m
_P_AMB_MAX_PA = 115e6  # paper: 115 MPa at 11,000 m

NU0_M2_PER_S = 43.99e-6  # model.md §1: 10# aviation oil at 2 C, atmospheric pressure
BARUS_PER_PA = 0.016634e-6  # model.md §1: a = 0.016634 /MPa
K_OIL0_PA = 1.73e9  # model.md §1: oil bulk modulus at zero gauge pressure
K_OIL_SLOPE = 10.0  # model.md §1: dK/dp of the oil (dimensionless)
K_COMPLIANCE_PA = 1.143e9  # model.md §1: hose + seal compliance, beta_e(0 m) = 0.70 GPa
P_MEAN_CHAMBER_PA = 7.5e6  # model.md §1: mean chamber gauge pressure (P_s / 2)
RHO0_KG_PER_M3 = 862.9  # model.md §1: density at 2 C, atmospheric pressure
T_REF_C = 2.0  # model.md §1: deep-sea default temperature

# Temperature sensitivity is an assumption (model.md §1):
# viscosity-temperature exponent fitted to 44 cSt at 2 C and the YH-10 / MIL-H-5606
# class rating of ~10 cSt at 50 C, ln(4.4)/48 K; thermal expansion of a mineral oil.
VISCOSITY_TEMP_COEFF_PER_K = 0.0309
THERMAL_EXPANSION_PER_K = 7.0e-4

TEMPERATURE_RANGE_C = (-54.0, 135.0)
"""Oil temperatures the temperature law may be used at: the MIL-H-5606 service range of the
10# oil class it is fitted to; far outside it the exponential fit is meaningless."""


@pytree_dataclass
class FluidProps:
    """Oil state seen by the lines and chambers (all SI).

    Attributes:
        p_amb_pa: ambient sea pressure (gauge of the compensator), Pa.
        nu_m2_per_s: kinematic viscosity, m^2/s.
        beta_e_pa: effective bulk modulus (oil + hose/seal compliance), Pa.
        rho_kg_per_m3: density, kg/m^3.
    """

    p_amb_pa: jnp.ndarray
    nu_m2_per_s: jnp.ndarray
    beta_e_pa: jnp.ndarray
    rho_kg_per_m3: jnp.ndarray

    @property
    def c_m_per_s(self) -> jnp.ndarray:
        """Speed of sound c = sqrt(beta_e / rho) (eq. 8)."""
        return jnp.sqrt(self.beta_e_pa / self.rho_kg_per_m3)


def ambient_pressure_pa(depth_m: jnp.ndarray) -> jnp.ndarray:
    """Paper's depth map: 0 / 45 / 115 MPa at 0 / 4500 / 11,000 m, piecewise linear.

    Beyond 11,000 m the last segment is extrapolated (callers validate the range).
    """
    depth_m = jnp.asarray(depth_m)
    shallow = depth_m * (_P_AMB_KNEE_PA / _P_AMB_KNEE_DEPTH_M)
    deep_slope = (_P_AMB_MAX_PA - _P_AMB_KNEE_PA) / (MAX_DEPTH_M - _P_AMB_KNEE_DEPTH_M)
    deep = _P_AMB_KNEE_PA + (depth_m - _P_AMB_KNEE_DEPTH_M) * deep_slope
    # Both branches are finite everywhere, so a plain where is gradient-safe.
    return jnp.where(depth_m <= _P_AMB_KNEE_DEPTH_M, shallow, deep)


def kinematic_viscosity_m2_per_s(
    p_amb_pa: jnp.ndarray, temperature_c: jnp.ndarray = T_REF_C
) -> jnp.ndarray:
    """Barus law nu = nu0(T) exp(a p_amb) (model.md §1)."""
    nu0 = NU0_M2_PER_S * jnp.exp(-VISCOSITY_TEMP_COEFF_PER_K * (temperature_c - T_REF_C))
    return nu0 * jnp.exp(BARUS_PER_PA * p_amb_pa)


def effective_bulk_modulus_pa(p_amb_pa: jnp.ndarray) -> jnp.ndarray:
    """1/beta_e = 1/K_oil + 1/K_c with K_oil at the mean chamber pressure (model.md §1)."""
    k_oil = K_OIL0_PA + K_OIL_SLOPE * (p_amb_pa + P_MEAN_CHAMBER_PA)
    return 1.0 / (1.0 / k_oil + 1.0 / K_COMPLIANCE_PA)


def density_kg_per_m3(p_amb_pa: jnp.ndarray, temperature_c: jnp.ndarray = T_REF_C) -> jnp.ndarray:
    """rho = rho0(T) (1 + K' p / K0)^(1/K'), the density of a linear-bulk-modulus oil."""
    rho0 = RHO0_KG_PER_M3 / (1.0 + THERMAL_EXPANSION_PER_K * (temperature_c - T_REF_C))
    return rho0 * (1.0 + K_OIL_SLOPE * p_amb_pa / K_OIL0_PA) ** (1.0 / K_OIL_SLOPE)


def fluid_at_depth(
    depth_m: jnp.ndarray,
    temperature_c: jnp.ndarray = T_REF_C,
    *,
    nu_m2_per_s: jnp.ndarray | None = None,
    beta_e_pa: jnp.ndarray | None = None,
    rho_kg_per_m3: jnp.ndarray | None = None,
) -> FluidProps:
    """Oil properties at a working depth; any property may be overridden.

    Args:
        depth_m: working depth below the surface, m (0 to 11,000; not checked here so the
            function stays traceable, see ``validate_depth``).
        temperature_c: oil temperature, degrees C.
        nu_m2_per_s, beta_e_pa, rho_kg_per_m3: optional overrides (e.g. lab oils).

    Returns:
        FluidProps with float leaves of the broadcast shape of the inputs.
    """
    depth_m = jnp.asarray(depth_m, dtype=jnp.result_type(float))
    p_amb = ambient_pressure_pa(depth_m)
    nu = kinematic_viscosity_m2_per_s(p_amb, temperature_c)
    beta = effective_bulk_modulus_pa(p_amb)
    rho = density_kg_per_m3(p_amb, temperature_c)
    return FluidProps(
        p_amb_pa=p_amb,
        nu_m2_per_s=nu if nu_m2_per_s is None else jnp.asarray(nu_m2_per_s) + 0.0 * p_amb,
        beta_e_pa=beta if beta_e_pa is None else jnp.asarray(beta_e_pa) + 0.0 * p_amb,
        rho_kg_per_m3=rho if rho_kg_per_m3 is None else jnp.asarray(rho_kg_per_m3) + 0.0 * p_amb,
    )


def validate_depth(depth_m: float, *, allow_extrapolation: bool = False) -> float:
    """Check a concrete depth at the API edge; raise ``ValueError`` naming the field."""
    depth = float(depth_m)
    if not jnp.isfinite(depth):
        raise ValueError(f"depth_m must be finite, got {depth_m!r}")
    if depth < 0.0:
        raise ValueError(f"depth_m must be >= 0 m (below the surface), got {depth:g}")
    if depth > MAX_DEPTH_M and not allow_extrapolation:
        raise ValueError(
            f"depth_m = {depth:g} m is beyond the {MAX_DEPTH_M:g} m of the ambient-pressure map; "
            "pass allow_extrapolation (CLI: --allow-extrapolation) to extrapolate"
        )
    return depth

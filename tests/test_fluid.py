"""Fluid model (model.md §1): expected values, differentiability, overrides."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.physics import fluid


@pytest.mark.parametrize(
    ("depth_m", "nu_cst", "beta_gpa", "rho"),
    [(0.0, 44.0, 0.70, 862.9), (4500.0, 93.0, 0.76, 883.1), (11000.0, 297.7, 0.82, 908.0)],
)
def test_expected_values_within_one_percent(depth_m, nu_cst, beta_gpa, rho):
    f = fluid.fluid_at_depth(depth_m)
    # model.md §1 gives these to 3-4 significant figures; 1 % tolerance.
    np.testing.assert_allclose(f.nu_m2_per_s * 1e6, nu_cst, rtol=1e-2)
    np.testing.assert_allclose(f.beta_e_pa / 1e9, beta_gpa, rtol=1e-2)
    np.testing.assert_allclose(f.rho_kg_per_m3, rho, rtol=1e-2)


def test_barus_law_reproduces_paper_viscosities():
    # model.md §1: the Barus fit reproduces the paper's two data points within 0.1 %.
    np.testing.assert_allclose(fluid.kinematic_viscosity_m2_per_s(45e6) * 1e6, 92.96, rtol=1e-3)
    np.testing.assert_allclose(fluid.kinematic_viscosity_m2_per_s(115e6) * 1e6, 297.74, rtol=1e-3)


def test_ambient_pressure_map():
    p = fluid.ambient_pressure_pa(jnp.array([0.0, 2250.0, 4500.0, 11000.0]))
    # Piecewise linear map, exact in floating point up to rounding of the slopes.
    np.testing.assert_allclose(p, [0.0, 22.5e6, 45e6, 115e6], rtol=1e-12, atol=1e-6)


def test_gradients_in_depth_and_temperature_are_finite_and_signed():
    def props(z, t):
        f = fluid.fluid_at_depth(z, t)
        return jnp.stack([f.nu_m2_per_s, f.beta_e_pa, f.rho_kg_per_m3])

    for z in [0.0, 4500.0, 11000.0]:
        jz, jt = jax.jacobian(props, argnums=(0, 1))(z, 2.0)
        assert np.all(np.isfinite(jz)) and np.all(np.isfinite(jt))
        # Physics: deeper = more viscous, stiffer, denser; warmer = thinner, lighter.
        assert np.all(np.asarray(jz) > 0)
        assert jt[0] < 0 and jt[2] < 0


def test_depth_gradient_matches_finite_difference():
    nu = lambda z: fluid.fluid_at_depth(z).nu_m2_per_s  # noqa: E731
    z, h = 7000.0, 1.0
    fd = (nu(z + h) - nu(z - h)) / (2 * h)
    # Central difference of a smooth exponential: O(h^2) error ~ 1e-10 relative at h = 1 m.
    np.testing.assert_allclose(jax.grad(nu)(z), fd, rtol=1e-8)


def test_overrides_replace_properties():
    f = fluid.fluid_at_depth(4500.0, nu_m2_per_s=50e-6, beta_e_pa=1e9, rho_kg_per_m3=850.0)
    assert float(f.nu_m2_per_s) == 50e-6 and float(f.beta_e_pa) == 1e9
    assert float(f.rho_kg_per_m3) == 850.0
    assert float(f.p_amb_pa) == 45e6  # ambient pressure still follows the depth


def test_vmap_over_depth():
    depths = jnp.linspace(0.0, 11000.0, 5)
    batched = jax.vmap(fluid.fluid_at_depth)(depths)
    for k, z in enumerate(depths):
        one = fluid.fluid_at_depth(z)
        np.testing.assert_allclose(batched.beta_e_pa[k], one.beta_e_pa, rtol=1e-15)


@pytest.mark.parametrize("bad", [-1.0, 11000.5, float("nan"), float("inf")])
def test_validate_depth_rejects_out_of_range(bad):
    with pytest.raises(ValueError, match="depth_m"):
        fluid.validate_depth(bad)


def test_validate_depth_allows_extrapolation_when_asked():
    assert fluid.validate_depth(12000.0, allow_extrapolation=True) == 12000.0

"""Transmission line (SPEC 2): exact model, Bessel ratio, modal approximation, causalities."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import special

from hydrajax.physics import line
from hydrajax.physics.fluid import FluidProps

# SPEC 2 reference conditions (rho = 850, beta_e = 7e8) and the three viscosities.
NUS = (44e-6, 93e-6, 298e-6)


def consts(nu, beta=7e8, rho=850.0):
    f = FluidProps(p_amb_pa=0.0, nu_m2_per_s=nu, beta_e_pa=beta, rho_kg_per_m3=rho)
    return line.line_constants(f, line.LineGeometry())


def gain_curve(f_hz, h):
    return np.abs(np.asarray(h)[:, 0, 0])


def exact_peak(nu, f_max=130.0):
    f = np.linspace(1.0, f_max, 6001)
    return line.first_peak(f, gain_curve(f, line.exact_transfer_eq1(2j * np.pi * f, consts(nu))))


def modal_peak(nu, n, method="jw", f_max=130.0):
    f = np.linspace(1.0, f_max, 6001)
    m = line.modal_line_eq1(consts(nu), n, method)
    return line.first_peak(f, gain_curve(f, line.modal_transfer(2j * np.pi * f, m)))


def test_series_bessel_ratio_matches_scipy_on_its_range():
    # Used on the imaginary axis (s = j omega) up to |s_bar| = 600; also check other angles.
    mags = np.logspace(-4, np.log10(600.0), 300)
    for angle in (np.pi / 2, np.pi / 4, 0.0, -np.pi / 2):
        s = mags * np.exp(1j * angle)
        ref = special.iv(0, np.sqrt(s)) / special.iv(2, np.sqrt(s))
        got = np.asarray(line.bessel_ratio(jnp.asarray(s)))
        # Acceptance: 1e-10; the series' cancellation costs ~3 digits at |s| = 600.
        np.testing.assert_allclose(got, ref, rtol=1e-10)


def test_hankel_tail_matches_scipy_beyond_series_range():
    s = 1j * np.logspace(np.log10(600.0 + 1e-6), 7, 200)
    z = np.sqrt(s)
    ref = special.ive(0, z) / special.ive(2, z)  # scaled Bessel: the same ratio, no overflow
    got = np.asarray(line.bessel_ratio(jnp.asarray(s)))
    # 20-term Hankel sums: truncation and the neglected e^(-2z) branch are both < 1e-14.
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_bessel_ratio_gradient_finite_across_branch_switch():
    f = lambda w: jnp.real(line.bessel_ratio(1j * w))  # noqa: E731
    for w in (599.0, 600.0, 601.0, 1e5):
        g = jax.grad(f)(w)
        assert np.isfinite(g)


@pytest.mark.parametrize("nu", NUS)
def test_exact_matrix_has_unit_determinant(nu):
    f = np.logspace(-1, 3, 400)
    h = np.asarray(line.exact_transfer_eq1(2j * np.pi * f, consts(nu)))
    det = h[:, 0, 0] * h[:, 1, 1] - h[:, 0, 1] * h[:, 1, 0]
    # det = sech^2 + tanh^2 = 1 identically; rounding of the entries gives ~1e-15.
    np.testing.assert_allclose(det, 1.0, atol=1e-10)


@pytest.mark.parametrize("nu", NUS)
def test_exact_dc_limit_is_laminar_resistance(nu):
    c = consts(nu)
    h = np.asarray(line.exact_transfer_eq1(1e-9j, c))
    r = float(c.resistance_pa_s_per_m3)
    mu = nu * 850.0
    # R = 8 Z0 Dn = 128 mu l / (pi d^4) (SPEC 2), exact identity.
    np.testing.assert_allclose(r, 128 * mu * 3.474 / (np.pi * 0.004**4), rtol=1e-12)
    # At omega = 1e-9 rad/s the deviation from DC is O(s_bar) ~ 1e-10.
    np.testing.assert_allclose(h[0, 0], 1.0, atol=1e-8)
    np.testing.assert_allclose(h[1, 1], 1.0, atol=1e-8)
    np.testing.assert_allclose(h[0, 1], -r, rtol=1e-8)
    np.testing.assert_allclose(h[1, 0] * r, 0.0, atol=1e-8)


@pytest.mark.parametrize(
    ("nu", "f_ref", "g_ref"), [(44e-6, 57.88, 4.548), (93e-6, 55.02, 2.782), (298e-6, 36.18, 1.092)]
)
def test_exact_first_resonance_matches_spec(nu, f_ref, g_ref):
    f_pk, g_pk = exact_peak(nu)
    # SPEC prints 4 significant figures; acceptance asks +-0.05 Hz and +-0.01 in gain.
    assert abs(f_pk - f_ref) < 0.05
    assert abs(g_pk - g_ref) < 0.01


@pytest.mark.parametrize("method", line.MODAL_METHODS)
@pytest.mark.parametrize("n", [1, 2, 4, 6, 8])
@pytest.mark.parametrize("nu", NUS)
def test_modal_dc_gain_exact_with_g(nu, n, method):
    c = consts(nu)
    dc = np.asarray(line.modal_dc_gain(line.modal_line_eq1(c, n, method)))
    r = float(c.resistance_pa_s_per_m3)
    expected = np.array([[1.0, -r], [0.0, 1.0]])
    # G is built to make this exact; only rounding of a 2x2 solve remains (~1e-16).
    scale = np.array([[1.0, r], [1.0 / r, 1.0]])  # compare in consistent units
    np.testing.assert_allclose(dc / scale, expected / scale, atol=1e-12)


def test_modal_dc_gain_wrong_without_g():
    c = consts(44e-6)
    r = float(c.resistance_pa_s_per_m3)
    for n in (1, 2, 6):
        dc = np.asarray(line.modal_dc_gain(line.modal_line_eq1(c, n, "jw", use_g=False)))
        # Without G the pressure gain is sum of the truncated Leibniz series (4/pi at n = 1)
        # and the resistance is off by tens of percent: both far beyond rounding.
        assert abs(dc[0, 0] - 1.0) > 0.03
        assert abs(dc[0, 1] / -r - 1.0) > 0.15


@pytest.mark.parametrize("nu", (44e-6, 93e-6))
@pytest.mark.parametrize("n", [4, 6, 8])
def test_jw_first_peak_within_2p5_percent(nu, n):
    f_exact, _ = exact_peak(nu)
    f_modal, _ = modal_peak(nu, n)
    assert abs(f_modal / f_exact - 1.0) < 0.025  # SPEC 2 / acceptance


def test_jw_peak_error_falls_with_modes_at_high_viscosity():
    f_exact, _ = exact_peak(298e-6)
    errs = [abs(modal_peak(298e-6, n)[0] / f_exact - 1.0) for n in (2, 4, 8)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 0.06  # acceptance: below 6 % at n = 8 (SPEC: about 5.3 %)


@pytest.mark.parametrize("nu", NUS)
def test_low_frequency_magnitude_error_decreases_with_modes(nu):
    c = consts(nu)
    f_c1 = float(c.c_m_per_s / (4.0 * c.length_m))  # omega_c1 / (2 pi)
    f = np.linspace(0.1, f_c1, 400)
    exact = np.asarray(line.exact_transfer_eq1(2j * np.pi * f, c))
    errs = []
    for n in (2, 4, 8):
        modal = np.asarray(line.modal_transfer(2j * np.pi * f, line.modal_line_eq1(c, n, "jw")))
        # Relative magnitude error of all four entries, worst over the band below omega_c1.
        errs.append(np.max(np.abs(np.abs(modal) - np.abs(exact)) / np.abs(exact)))
    assert errs[0] > errs[1] > errs[2]


def test_eq2_is_the_mirror_of_eq1():
    c = consts(93e-6)
    m1 = line.modal_line_eq1(c, 6)
    m2 = line.modal_line_eq2(c, 6)
    r = float(c.resistance_pa_s_per_m3)
    t = np.diag([1.0, -1.0])
    s = 2j * np.pi * np.array([0.5, 20.0, 60.0, 300.0])
    h1 = np.asarray(line.modal_transfer(s, m1))
    h2 = np.asarray(line.modal_transfer(s, m2))
    # T H T with T = diag(1, -1) is an exact sign flip: equality to rounding.
    np.testing.assert_allclose(h2, t @ h1 @ t, rtol=1e-12, atol=0)
    dc2 = np.asarray(line.modal_dc_gain(m2))
    np.testing.assert_allclose(dc2[0, 1] / r, 1.0, rtol=1e-12)  # positive line resistance
    assert float(m2.g[0, 1]) < 0.0  # SPEC 2: G'_12 < 0


def test_modal_rest_state_matches_spec_formula():
    c = consts(44e-6)
    n = 6
    m2 = line.modal_line_eq2(c, n)
    p_c = 6.637e6
    x = np.asarray(line.modal_steady_state(m2, jnp.array([p_c, 0.0])))
    i = np.arange(1, n + 1)
    weights = (-1.0) ** (i + 1) * 4.0 / (np.pi * (2 * i - 1))
    expected = weights * p_c / weights.sum()
    np.testing.assert_allclose(x[:, 0], expected, rtol=1e-12)  # closed form, rounding only
    np.testing.assert_allclose(x[:, 1], 0.0, atol=1e-20)
    np.testing.assert_allclose(x[:, 0].sum(), p_c, rtol=1e-14)
    dx = np.asarray(line.modal_rhs(jnp.asarray(x), jnp.array([p_c, 0.0]), m2))
    # At rest: derivative ~ rounding of A12 Q (0) and A21 P ~ 4e-2 against its cancellation.
    assert np.max(np.abs(dx[:, 0])) < 1e-6 and np.max(np.abs(dx[:, 1])) < 1e-15


def test_linear_method_has_unit_factors_and_jw_factors_exceed_one():
    a, b = line.modal_factors(0.04, 4, "linear")
    np.testing.assert_array_equal(a, 1.0)
    np.testing.assert_array_equal(b, 1.0)
    a, b = line.modal_factors(0.04, 4, "jw")
    assert np.all(np.asarray(a) > 1.0) and np.all(np.asarray(b) > 0.0)
    with pytest.raises(ValueError, match="unknown modal method"):
        line.modal_factors(0.04, 4, "bogus")


def test_modal_matrices_differentiable_in_viscosity():
    def peak_damping(nu):
        m = line.modal_line_eq1(consts(nu), 6)
        return jnp.sum(m.a[:, 1, 1]) + jnp.sum(m.g)

    g = jax.grad(peak_damping)(93e-6)
    h = 1e-10
    fd = (peak_damping(93e-6 + h) - peak_damping(93e-6 - h)) / (2 * h)
    assert np.isfinite(g)
    # Smooth function of nu; central difference at h = 1e-6 nu: truncation ~1e-12, rounding ~1e-8.
    np.testing.assert_allclose(g, fd, rtol=1e-6)

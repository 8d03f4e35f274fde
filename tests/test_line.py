"""Transmission line (model.md §2-3): exact model, Bessel ratio, modal approximation, causality."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import special

from hydrajax.physics import line
from hydrajax.physics.fluid import FluidProps

# Reference conditions of the exact-line checks (rho = 850, beta_e = 7e8) and the three viscosities.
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
    # R = 8 Z0 Dn = 128 mu l / (pi d^4) (model.md §2), exact identity.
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
    # The reference values have 4 significant figures; acceptance asks +-0.05 Hz and +-0.01 in gain.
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
    assert abs(f_modal / f_exact - 1.0) < 0.025  # acceptance: jw within 2.5 % at n >= 4


def test_jw_peak_error_falls_with_modes_at_high_viscosity():
    f_exact, _ = exact_peak(298e-6)
    errs = [abs(modal_peak(298e-6, n)[0] / f_exact - 1.0) for n in (2, 4, 8)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 0.06  # acceptance: below 6 % at n = 8 (expected: about 5.3 %)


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
    assert float(m2.g[0, 1]) < 0.0  # model.md §3: G'_12 < 0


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


# slow: (58 s)
@pytest.mark.slow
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


# ----------------------------------------------------------------------------------------
# Method `fitted`: exact poles, fitted residues, friction block
# ----------------------------------------------------------------------------------------

BAND_HZ = np.linspace(0.5, 200.0, 2000)  # the band, 0.1 Hz spacing


def np_transfer(s, m):
    """sum_i (s I - A_i)^-1 B_i G in numpy (= line.modal_transfer, no per-shape compiles)."""
    a, bg = np.asarray(m.a), np.asarray(m.bg)
    return np.einsum("fnij,njk->fik", np.linalg.inv(s[:, None, None, None] * np.eye(2) - a), bg)


def normalised_errors(nu, n, method="fitted", beta=7e8):
    """max_f |H_modal - H_exact| / max_f |H_exact| per eq. (1) entry, shape (2, 2)."""
    c = consts(nu, beta)
    s = 2j * np.pi * BAND_HZ
    exact = np.asarray(line.exact_transfer_eq1(s, c))
    modal = np_transfer(s, line.modal_line_eq1(c, n, method))
    return np.abs(modal - exact).max(axis=0) / np.abs(exact).max(axis=0)


@pytest.mark.parametrize("nu", NUS)
def test_fitted_converges_to_exact_line_in_all_four_entries(nu):
    errs = {n: normalised_errors(nu, n) for n in (2, 4, 6, 8, 16)}
    # Acceptance: <= 2 % at n = 6 and <= 0.5 % at n = 16 on every entry
    # (measured: <= 1.2 % and <= 0.06 %, experiments/results/line_fitted.md).
    assert np.all(errs[6] <= 0.02), errs[6]
    assert np.all(errs[16] <= 0.005), errs[16]
    # ... and every entry's error falls monotonically n = 2 -> 4 -> 8 -> 16.
    chain = np.stack([errs[n] for n in (2, 4, 8, 16)])
    assert np.all(np.diff(chain, axis=0) < 0.0), chain


@pytest.mark.parametrize(
    ("nu", "beta"), [(60e-6, 7e8), (150e-6, 9e8), (220e-6, 1.1e9), (280e-6, 8e8)]
)
def test_fitted_meets_two_percent_between_the_tabulated_viscosities(nu, beta):
    # Off the three reference points (and off the table's nodes): interpolation in Dn.
    assert np.all(normalised_errors(nu, 6, beta=beta) <= 0.02)


@pytest.mark.parametrize("nu", NUS)
def test_fitted_first_peak_within_half_percent(nu):
    f_exact, _ = exact_peak(nu)
    for n in (6, 16):
        f_modal, _ = modal_peak(nu, n, "fitted")
        assert abs(f_modal / f_exact - 1.0) < 0.005  # acceptance: 0.5 %


@pytest.mark.parametrize("nu", (44e-6, 71e-6, 298e-6))
def test_fitted_dc_gain_exact_off_the_table_nodes(nu):
    c = consts(nu)
    r = float(c.resistance_pa_s_per_m3)
    scale = np.array([[1.0, r], [1.0 / r, 1.0]])
    expected = np.array([[1.0, -r], [0.0, 1.0]])
    for n in (2, 3, 6, 16):
        dc = np.asarray(line.modal_dc_gain(line.modal_line_eq1(c, n, "fitted")))
        # The last block absorbs the interpolation's DC defect: rounding only.
        np.testing.assert_allclose(dc / scale, expected / scale, atol=1e-12)


@pytest.mark.parametrize("nu", NUS)
def test_fitted_is_stable_and_passive(nu):
    c = consts(nu)
    r = float(c.resistance_pa_s_per_m3)
    f = np.concatenate([np.linspace(1e-3, 5e3, 50001), np.logspace(np.log10(5e3), 5, 2000)])
    for n in (2, 4, 6, 16):
        m = line.modal_line_eq1(c, n, "fitted")
        assert np.all(np.linalg.eigvals(np.asarray(m.a)).real < 0.0)
        h = np_transfer(2j * np.pi * f, m)
        # Impedance entries of eq. (1): P_d = -Z Q_d (Q_d leaves the line) and Q_u = Y P_u;
        # Re Z >= 0, Re Y >= 0 on the j omega axis (the table keeps a 1 % margin).
        assert np.min(-h[:, 0, 1].real) / r >= 0.0
        assert np.min(h[:, 1, 0].real) * r >= 0.0
        # eq. (2) is the mirror T H T (an exact sign flip): the same impedances.
        h2 = np_transfer(2j * np.pi * f[::50], line.mirror_to_eq2(m))
        np.testing.assert_allclose(h2[:, 0, 1], -h[::50, 0, 1], rtol=1e-12)


def scipy_gamma_squared(lam, dn):
    """Gamma^2 = lambda^2 I0/I2 (sqrt(lambda/Dn)) from scipy (independent of line.py)."""
    z = np.sqrt(lam / dn)
    return lam**2 * special.ive(0, z) / special.ive(2, z)


@pytest.mark.parametrize("nu", (44e-6, 93e-6, 298e-6))
def test_fitted_acoustic_poles_are_the_exact_poles(nu):
    c = consts(nu)  # 93 cSt: Dn = 0.089 lies between two table nodes
    dn = float(c.dissipation_number)
    m = line.modal_line_eq1(c, 6, "fitted")
    rate = float(c.c_m_per_s / c.length_m)
    eig = np.linalg.eigvals(np.asarray(m.a[:5])) / rate  # 5 acoustic blocks, lambda units
    lam = eig[np.arange(5), np.argmax(eig.imag, axis=1)]
    w = (np.arange(1, 6) - 0.5) * np.pi
    # Blocked-line poles: Gamma^2(p_i) = -w_i^2.  Cubic Hermite interpolation on the
    # 0.09-wide log(Dn) grid leaves ~1e-6 at 44-93 cSt and 1.1e-5 at 298 cSt, where the first
    # pole moves fastest (it reaches the real axis near Dn = 0.47).
    np.testing.assert_allclose(scipy_gamma_squared(lam, dn), -(w**2), rtol=3e-5)
    # The friction block: a real double pole at -Dn j21^2.
    np.testing.assert_allclose(np.asarray(m.a[5]) / rate, -dn * 5.135622301840683**2 * np.eye(2))


@pytest.mark.slow
def test_fitted_acoustic_blocks_newton_converges():
    # Compiling the Newton iteration (Bessel series under jvp) takes ~1 min: slow.
    dn = 0.0890
    a, p, k = line.fitted_acoustic_blocks(jnp.asarray(dn), 8)
    w = (np.arange(1, 9) - 0.5) * np.pi
    np.testing.assert_allclose(scipy_gamma_squared(np.asarray(p), dn), -(w**2), rtol=1e-11)
    # Rank-one residues (det H = 1), and A_i has eigenvalues p_i, p_i*.
    det = np.linalg.det(np.asarray(k))
    assert np.all(np.abs(det) < 1e-12 * np.abs(np.asarray(k)).max(axis=(1, 2)) ** 2)
    eig = np.sort(np.linalg.eigvals(np.asarray(a)).imag, axis=1)[:, 1]
    np.testing.assert_allclose(eig, np.asarray(p).imag, rtol=1e-12)


def test_fitted_matrices_differentiable_in_viscosity_and_bulk_modulus():
    def flat(x):
        nu, beta = x[0] * 1e-4, x[1] * 1e9  # O(1) arguments for the finite differences
        c = consts(nu, beta)
        m = line.modal_line_eq1(c, 6, "fitted")
        rate = c.c_m_per_s / c.length_m
        z0 = c.z0_pa_s_per_m3
        unit = jnp.stack([jnp.stack([1.0 + 0.0 * z0, 1.0 / z0]), jnp.stack([z0, 1.0 + 0.0 * z0])])
        # Dimensionless (P, Z0 Q) form: every entry O(1).
        return jnp.concatenate([(m.a * unit[None]).ravel(), (m.bg * unit[None]).ravel()]) / rate

    x0 = jnp.array([0.93, 0.7])
    jac = np.asarray(jax.jacfwd(flat)(x0))
    assert np.all(np.isfinite(jac))
    h = 1e-6
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        fd = (np.asarray(flat(x0 + e)) - np.asarray(flat(x0 - e))) / (2 * h)
        # Central difference: truncation ~h^2 = 1e-12, rounding ~1e-16/h = 1e-10.
        np.testing.assert_allclose(jac[:, k], fd, rtol=1e-5, atol=1e-5 * np.abs(fd).max())


def test_fitted_rejects_untabulated_mode_counts():
    with pytest.raises(ValueError, match="tabulated"):
        line.modal_line_eq1(consts(93e-6), line.FITTED_MAX_MODES + 1, "fitted")
    with pytest.raises(ValueError, match="no alpha/beta"):
        line.modal_factors(0.04, 4, "fitted")

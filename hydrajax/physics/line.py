"""Hydraulic transmission line: exact dissipative model and modal approximation (model.md §2-3).

Two causalities of the same line appear in hydrajax:

* eq. (1), inputs (P_u, Q_d) -> outputs (P_d, Q_u): the controller's estimator, driven by
  the pressure measured at the valve port and an estimate of the chamber inflow;
* eq. (2), inputs (P_d, Q_u) -> outputs (P_u, Q_d): the plant ("truth") lines, driven by the
  chamber pressure and the valve flow.  Its outputs are states, so there is no algebraic loop.

The exact model (Bessel-function friction, used for validation) is evaluated in the
frequency domain.  The modal model (Hullender/Yang type, eqs. 4-10) is a sum of n
second-order modes with frequency-dependent correction factors alpha_i, beta_i and the
input modifier G that makes the DC gain exact (methods ``jw``, ``linear``).

Method ``fitted`` keeps the same realisation, n blocks x_i' = A_i x_i + B_i G u
with outputs sum_i x_i (no feedthrough, so the plant stays explicit and the eq. (2) outputs
stay states), but chooses A_i and B_i G so that all four entries of eq. (1) converge to the
exact line.  In lambda = s l / c and (P, Z0 Q) units the exact matrix depends on Dn only:
H = [[sech G, -sqrt(N) tanh G], [tanh G / sqrt(N), sech G]], G = lambda sqrt(N(lambda/Dn)).

1. H is meromorphic in s (even in sqrt N); its acoustic poles are cosh G = 0, i.e.
   G^2(p_i) = -((i - 1/2) pi)^2, and each residue is rank one, K_i = v_i u_i^T (det H = 1
   forces det K_i = 0).  A 2-state block with C = I realises one such pair exactly:
   A_i = V diag(p_i, p_i*) V^-1, V = [v_i, v_i*], B_i G = 2 Re K_i
   (``fitted_acoustic_blocks``; Hsue and Hullender 1981 use the same exact poles).
2. The acoustic partial-fraction sum does not converge to H: with 200 exact modes it
   still misses up to 17 % of the off-diagonal entries at DC (44 cSt).  The remainder is
   the non-modal part of frequency-dependent friction, centred on the singularities of N
   (I2(sqrt s_bar) = 0, lambda = -Dn j_{2,k}^2) on the negative real axis.  For n >= 3 the
   n-th block is therefore a friction block A = r I, r = -Dn j_{2,1}^2: one real pole with a
   full 2x2 residue (``fitted_friction_pole``); n - 1 acoustic blocks remain.
3. With the A_i fixed, the response is linear in the B_i G ("residue correction"): they
   are the weighted least-squares fit of all four entries over theta = omega l / c <= 2 pi
   (0.5-200 Hz at every depth, weight 1) and up to theta = n_a pi (weight 0.003), subject to
   the exact DC gain D = [[1, -8 Dn], [0, 1]] (equality) and Re Z >= 0 on a dense grid for
   the two impedance entries (-P_d/Q_d, Q_u/P_u), so that the line is passive.  The fit is
   done once per Dn by ``experiments/fit_line_modes.py`` and committed as a table
   (``line_fitted.npz``, 41 nodes, 0.01 <= Dn <= 0.4, n = 1..16); here it is interpolated
   (cubic Hermite in log Dn, differentiable) and the last block absorbs the interpolation's
   ~1e-7 DC defect, so the DC gain is exact to rounding at every Dn.
   ``experiments/results/line_fitted.md`` has the measured errors: n = 6 within 1.2 % and
   n = 16 within 0.06 % on all four entries at 44-298 cSt (``jw``: 17-24 %).  n = 1 is a
   single acoustic block whose residues the DC gain fixes: exact DC, not passive.

Conventions: ``s`` is the Laplace variable in rad/s (complex); ``s_bar = s r0^2 / nu`` is
its dimensionless form.  Matrices act on column vectors [pressure (Pa), flow (m^3/s)].
"""

from __future__ import annotations

import functools
import pathlib
from typing import Literal

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax._pytree import pytree_dataclass, static_field
from hydrajax.physics.fluid import FluidProps

ModalMethod = Literal["jw", "linear", "fitted"]
MODAL_METHODS: tuple[str, ...] = ("jw", "linear", "fitted")

# |s_bar| above which the power series of I0/I2 hands over to the Hankel expansion.  At
# 600 the series loses ~3 digits to cancellation (terms reach ~e^17 for imaginary s_bar)
# and the 20-term Hankel expansion is accurate to ~1e-15 (|sqrt(s_bar)| >= 24.5).
_SERIES_LIMIT = 600.0
_SERIES_TERMS = 64  # |q|^64 / (64!)^2 < 1e-30 at |q| = 150: far below float64 epsilon
_HANKEL_TERMS = 20


@pytree_dataclass
class LineGeometry:
    """Geometry of one pipeline (Table 2: d = 4 mm, l = 3.474 m).

    Attributes:
        diameter_m: inner diameter d, m.
        length_m: length l, m.
    """

    diameter_m: jnp.ndarray = 0.004
    length_m: jnp.ndarray = 3.474


@pytree_dataclass
class LineConstants:
    """Derived line constants (eqs. 5-8).

    Attributes:
        c_m_per_s: speed of sound, m/s.
        z0_pa_s_per_m3: line impedance constant Z0 = 4 rho c / (pi d^2), Pa s/m^3.
        dissipation_number: Dn = 4 l nu / (c d^2), dimensionless.
        radius_m: r0 = d/2, m.
        resistance_pa_s_per_m3: laminar DC resistance R = 8 Z0 Dn = 128 mu l / (pi d^4).
        nu_m2_per_s: kinematic viscosity (needed to scale s), m^2/s.
        length_m: line length, m.
    """

    c_m_per_s: jnp.ndarray
    z0_pa_s_per_m3: jnp.ndarray
    dissipation_number: jnp.ndarray
    radius_m: jnp.ndarray
    resistance_pa_s_per_m3: jnp.ndarray
    nu_m2_per_s: jnp.ndarray
    length_m: jnp.ndarray

    def modal_frequency_rad_per_s(self, n_modes: int) -> jnp.ndarray:
        """omega_ci = (i - 1/2) pi c / l, i = 1..n (eq. 5), shape (n,)."""
        i = jnp.arange(1, n_modes + 1)
        return (i - 0.5) * jnp.pi * self.c_m_per_s / self.length_m


def line_constants(fluid: FluidProps, geometry: LineGeometry) -> LineConstants:
    """Evaluate eqs. (5)-(8) for one fluid state and line geometry."""
    d = jnp.asarray(geometry.diameter_m)
    length = jnp.asarray(geometry.length_m)
    c = fluid.c_m_per_s
    z0 = 4.0 * fluid.rho_kg_per_m3 * c / (jnp.pi * d**2)
    dn = 4.0 * length * fluid.nu_m2_per_s / (c * d**2)
    return LineConstants(
        c_m_per_s=c,
        z0_pa_s_per_m3=z0,
        dissipation_number=dn,
        radius_m=d / 2.0,
        resistance_pa_s_per_m3=8.0 * z0 * dn,
        nu_m2_per_s=jnp.asarray(fluid.nu_m2_per_s),
        length_m=length,
    )


# ----------------------------------------------------------------------------------------
# Exact dissipative model
# ----------------------------------------------------------------------------------------


def _bessel_ratio_series(s_bar: jnp.ndarray) -> jnp.ndarray:
    """I0(sqrt s)/I2(sqrt s) from the two entire power series in q = s/4 (model.md §2).

    I0 = sum q^k/(k!)^2 and I2 = q sum q^k/(k!(k+2)!), both summed in nested (Horner)
    form so that no factorial is ever formed (no overflow, also in float32).
    """
    q = s_bar / 4.0
    num = jnp.ones_like(q)
    den = jnp.ones_like(q)
    for k in range(_SERIES_TERMS, 0, -1):
        num = 1.0 + q * num / (k * k)
        den = 1.0 + q * den / (k * (k + 2))
    return num / (q * 0.5 * den)


def _bessel_ratio_hankel(s_bar: jnp.ndarray) -> jnp.ndarray:
    """I0(z)/I2(z), z = sqrt(s_bar), from Hankel's large-argument expansion.

    I_v(z) ~ e^z / sqrt(2 pi z) * sum_k (-1)^k a_k(v) / z^k with
    a_k/a_{k-1} = (4 v^2 - (2k - 1)^2) / (8 k); the common prefactor cancels in the ratio.
    To first orders this is N ~ 1 + 2/z + 3/z^2; the full 20 terms are used so that
    the switch from the series is seamless to ~1e-15.
    """
    z = jnp.sqrt(s_bar)
    sum_i0 = jnp.ones_like(z)
    sum_i2 = jnp.ones_like(z)
    for k in range(_HANKEL_TERMS, 0, -1):
        odd2 = (2 * k - 1) ** 2
        sum_i0 = 1.0 - (0.0 - odd2) / (8.0 * k * z) * sum_i0
        sum_i2 = 1.0 - (16.0 - odd2) / (8.0 * k * z) * sum_i2
    return sum_i0 / sum_i2


def bessel_ratio(s_bar: jnp.ndarray) -> jnp.ndarray:
    """N(s_bar) = I0(sqrt s_bar) / I2(sqrt s_bar) for complex s_bar != 0.

    Both branches are evaluated on inputs clamped into their own domain (double where),
    so neither the overflowing series nor the singular expansion can leak inf/NaN into
    values or gradients.
    """
    s_bar = jnp.asarray(s_bar, dtype=jnp.result_type(s_bar, 1j))
    small = jnp.abs(s_bar) <= _SERIES_LIMIT
    s_series = jnp.where(small, s_bar, 1.0)
    s_hankel = jnp.where(small, 2.0 * _SERIES_LIMIT, s_bar)
    return jnp.where(small, _bessel_ratio_series(s_series), _bessel_ratio_hankel(s_hankel))


def exact_transfer_eq1(s: jnp.ndarray, const: LineConstants) -> jnp.ndarray:
    """Exact transfer matrix of eq. (1): [P_d, Q_u] = H(s) [P_u, Q_d].

    Args:
        s: Laplace variable in rad/s (complex), any shape S.
        const: line constants.

    Returns:
        complex array of shape S + (2, 2).
    """
    s = jnp.asarray(s, dtype=jnp.result_type(s, 1j))
    s_bar = s * const.radius_m**2 / const.nu_m2_per_s
    n = bessel_ratio(s_bar)
    root_n = jnp.sqrt(n)
    gamma = const.dissipation_number * s_bar * root_n  # propagation operator, = s l/c sqrt(N)
    zc = const.z0_pa_s_per_m3 * root_n  # characteristic impedance
    sech = 1.0 / jnp.cosh(gamma)
    tanh = jnp.tanh(gamma)
    return jnp.stack([jnp.stack([sech, -zc * tanh], -1), jnp.stack([tanh / zc, sech], -1)], -2)


# ----------------------------------------------------------------------------------------
# Modal approximation
# ----------------------------------------------------------------------------------------


@pytree_dataclass
class ModalLine:
    """State-space matrices of an n-mode line (one causality).

    Each mode i has state x_i (2,) and obeys x_i' = A_i x_i + B_i G u; the line outputs
    are sum_i x_i.  ``bg`` caches B_i G so that the hot loop does one product per mode.

    Attributes:
        a: (n, 2, 2) feedback matrices A_i.
        b: (n, 2, 2) input matrices B_i.
        g: (2, 2) input modifier G.
        bg: (n, 2, 2) products B_i G.
        causality: "eq1" (estimator: inputs P_u, Q_d) or "eq2" (plant: inputs P_d, Q_u).
    """

    a: jnp.ndarray
    b: jnp.ndarray
    g: jnp.ndarray
    bg: jnp.ndarray
    causality: str = static_field(default="eq1")

    @property
    def n_modes(self) -> int:
        return self.a.shape[-3]


def modal_factors(
    dissipation_number: jnp.ndarray, n_modes: int, method: ModalMethod = "jw"
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Frequency-dependent modification factors alpha_i, beta_i, shape (n,) each.

    They depend only on Dn and the mode index (model.md §3): the dimensionless modal frequency
    is w_i = omega_ci r0^2 / nu = (i - 1/2) pi / Dn.

    * ``jw``: match the exact friction at s = j w_i: alpha_i^2 = Re N(j w_i),
      8 alpha_i beta_i = -w_i Im N(j w_i).
    * ``linear``: alpha = beta = 1 (steady laminar friction, for contrast).

    ``fitted`` has no alpha/beta (its blocks are built from exact poles and fitted residues,
    see ``fitted_blocks_dimless``) and raises here.
    """
    i = jnp.arange(1, n_modes + 1)
    dn = jnp.asarray(dissipation_number)
    if method == "linear":
        ones = jnp.ones(i.shape, dtype=jnp.result_type(dn, float))
        return ones, ones
    if method == "jw":
        w = (i - 0.5) * jnp.pi / dn
        n_jw = bessel_ratio(1j * w)
        alpha = jnp.sqrt(jnp.real(n_jw))  # Re N > 1 on the imaginary axis: no sqrt at 0
        beta = -w * jnp.imag(n_jw) / (8.0 * alpha)
        return alpha, beta
    if method == "fitted":
        raise ValueError("modal method 'fitted' has no alpha/beta factors; use modal_line_eq1")
    raise ValueError(f"unknown modal method {method!r}; choose one of {MODAL_METHODS}")


def _inv2(m: jnp.ndarray) -> jnp.ndarray:
    """Inverse of a batch of 2x2 matrices (..., 2, 2) by the adjugate formula."""
    a, b = m[..., 0, 0], m[..., 0, 1]
    c, d = m[..., 1, 0], m[..., 1, 1]
    det = a * d - b * c
    adj = jnp.stack([jnp.stack([d, -b], -1), jnp.stack([-c, a], -1)], -2)
    return adj / det[..., None, None]


def modal_line_eq1(
    const: LineConstants, n_modes: int, method: ModalMethod = "jw", *, use_g: bool = True
) -> ModalLine:
    """Modal matrices for the eq. (1) causality (eqs. 4, 9, with the corrected B_i of model.md §3).

    Args:
        const: line constants.
        n_modes: number of modes n >= 1.
        method: alpha/beta method, see ``modal_factors``; or ``fitted`` (exact poles and
            fitted residues, ``fitted_blocks_dimless``).
        use_g: apply the input modifier G (model.md §3: not optional; False only to show why).
            For ``fitted`` it is the final DC correction of the last block instead (G = I).
    """
    if n_modes < 1:
        raise ValueError(f"n_modes must be >= 1, got {n_modes}")
    if method == "fitted":
        return _fitted_line_eq1(const, n_modes, use_g=use_g)
    alpha, beta = modal_factors(const.dissipation_number, n_modes, method)
    omega = const.modal_frequency_rad_per_s(n_modes)
    i = jnp.arange(1, n_modes + 1)
    sign = jnp.where(i % 2 == 1, 1.0, -1.0)  # (-1)^(i+1)
    z0 = const.z0_pa_s_per_m3
    d = 2.0 * const.radius_m
    nu = const.nu_m2_per_s
    zeros = jnp.zeros_like(omega)
    a = jnp.stack(
        [
            jnp.stack([zeros, sign * z0 * omega], -1),
            jnp.stack([-sign * omega / (z0 * alpha**2), -32.0 * nu * beta / (d**2 * alpha)], -1),
        ],
        -2,
    )
    # model.md §3: 8 nu / (d^2 Dn) = 2 c / l; both printed B21 signs are wrong.
    k_in = 8.0 * nu / (d**2 * const.dissipation_number)
    b = jnp.stack(
        [
            jnp.stack([zeros, zeros - k_in * z0], -1),
            jnp.stack([k_in / (z0 * alpha**2), zeros], -1),
        ],
        -2,
    )
    dc_target = jnp.array([[1.0, 0.0], [0.0, 1.0]]) + jnp.array([[0.0, -1.0], [0.0, 0.0]]) * (
        8.0 * z0 * const.dissipation_number
    )
    if use_g:
        sum_ainv_b = jnp.sum(_inv2(a) @ b, axis=0)
        g = -_inv2(sum_ainv_b) @ dc_target
    else:
        g = jnp.eye(2, dtype=a.dtype)
    return ModalLine(a=a, b=b, g=g, bg=b @ g, causality="eq1")


# ----------------------------------------------------------------------------------------
# Fitted modal line: exact poles, fitted residues, one friction block
# ----------------------------------------------------------------------------------------

FITTED_MAX_MODES = 16
"""Largest block count the committed ``fitted`` table holds."""

FITTED_TABLE_PATH = pathlib.Path(__file__).with_name("line_fitted.npz")
"""Coefficient table written by ``experiments/fit_line_modes.py``."""

_J21_SQUARED = 5.135622301840683**2  # first zero of J2: I2(sqrt s_bar) = 0 at s_bar = -j21^2
_NEWTON_STEPS = 40  # from the lossless pole; converges quadratically within ~8 at Dn <= 0.4


def fitted_acoustic_count(n_modes: int) -> int:
    """Acoustic blocks of an n-block ``fitted`` line: n for n <= 2, else n - 1 (+ friction)."""
    return n_modes if n_modes <= 2 else n_modes - 1


def fitted_friction_pole(dissipation_number: jnp.ndarray) -> jnp.ndarray:
    """Real pole of the friction block, lambda = s l / c = -Dn j_{2,1}^2 (dimensionless).

    It sits at the first singularity of N = I0/I2 (I2(sqrt s_bar) = 0, s_bar = -j_{2,1}^2),
    where the exact line's non-modal (frequency-dependent friction) part is centred.
    """
    return -jnp.asarray(dissipation_number) * _J21_SQUARED


def fitted_acoustic_blocks(
    dissipation_number: jnp.ndarray, n_blocks: int
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Exact poles of the blocked line and the matching 2x2 blocks (dimensionless).

    In lambda = s l / c and (P, Z0 Q) units, Gamma^2 = lambda^2 N(lambda / Dn); the poles
    of eq. (1) are the roots of cosh Gamma = 0, Gamma^2(p_i) = -w_i^2 with
    w_i = (i - 1/2) pi, found by Newton from the lossless p_i = j w_i.  With
    u(lambda) = Gamma^2, sinh Gamma = j sigma_i (sigma_i = (-1)^(i+1)) and
    Gamma(p_i) = j w_i (so sqrt N = j w_i / p_i), the residue of H at p_i is

        K_i = (2 / u'(p_i)) [[w_i sigma_i, w_i^2 / p_i], [p_i, w_i sigma_i]],

    rank one (det = 0): K_i = v_i u_i^T with v_i = [w_i sigma_i, p_i].  A 2-state block
    with outputs = states (eq. 3) realises exactly such a pole pair: A_i = V diag(p, p*)
    V^-1 with V = [v_i, v_i*] is real, and B_i G = 2 Re K_i gives the exact residues.

    Args:
        dissipation_number: Dn (scalar).
        n_blocks: number of poles m.

    Returns:
        (a (m, 2, 2) real, poles (m,) complex, residues K (m, 2, 2) complex).
    """
    dn = jnp.asarray(dissipation_number)
    w = (jnp.arange(1, n_blocks + 1) - 0.5) * jnp.pi
    sigma = jnp.where(jnp.arange(n_blocks) % 2 == 0, 1.0, -1.0)

    def gamma_sq(lam):
        return lam**2 * bessel_ratio(lam / dn)

    def newton(lam, _):
        val, slope = jax.jvp(gamma_sq, (lam,), (jnp.ones_like(lam),))
        return lam - (val + w**2) / slope, None

    p, _ = jax.lax.scan(newton, 1j * w + 0.0 * dn, None, length=_NEWTON_STEPS)
    _, du = jax.jvp(gamma_sq, (p,), (jnp.ones_like(p),))
    k = (2.0 / du)[:, None, None] * jnp.stack(
        [jnp.stack([w * sigma, w**2 / p], -1), jnp.stack([p, w * sigma], -1)], -2
    )
    v = jnp.stack([w * sigma + 0.0j, p], -1)  # (m, 2) modal shapes
    vv = jnp.stack([v, jnp.conj(v)], -1)  # (m, 2, 2), columns v, v*
    diag = jnp.stack(
        [jnp.stack([p, jnp.zeros_like(p)], -1), jnp.stack([jnp.zeros_like(p), jnp.conj(p)], -1)],
        -2,
    )
    a = jnp.real(vv @ diag @ _inv2(vv))
    return a, p, k


@functools.lru_cache(maxsize=1)
def _fitted_table() -> dict[str, np.ndarray]:
    """The committed table plus Hermite slopes d(value)/d(log Dn) at every node (numpy)."""
    if not FITTED_TABLE_PATH.exists():
        raise FileNotFoundError(
            f"{FITTED_TABLE_PATH} is missing: run experiments/fit_line_modes.py to build it"
        )
    with np.load(FITTED_TABLE_PATH) as data:
        table = {key: np.asarray(data[key]) for key in data.files}
    h = float(table["log_dn"][1] - table["log_dn"][0])  # uniform grid in log Dn
    for key in list(table):
        if key != "log_dn":
            table[key + "_slope"] = np.gradient(table[key], h, axis=0, edge_order=2)
    return table


def clear_fitted_table_cache() -> None:
    """Forget the loaded ``fitted`` table (after rebuilding it)."""
    _fitted_table.cache_clear()


def _hermite(log_dn: jnp.ndarray, key: str) -> jnp.ndarray:
    """Cubic Hermite interpolation of table[key] in log Dn (C1, clamped to the table range).

    Outside [Dn_min, Dn_max] the end values are used (the gradient in Dn is then zero; the
    DC correction still follows Dn exactly).
    """
    table = _fitted_table()
    grid = table["log_dn"]
    h = float(grid[1] - grid[0])
    t = (jnp.clip(log_dn, grid[0], grid[-1]) - grid[0]) / h
    k = jnp.clip(jnp.floor(t), 0, grid.size - 2).astype(jnp.int32)
    x = t - k
    y, m = jnp.asarray(table[key]), jnp.asarray(table[key + "_slope"]) * h
    h00 = (1.0 + 2.0 * x) * (1.0 - x) ** 2
    h10 = x * (1.0 - x) ** 2
    h01 = x**2 * (3.0 - 2.0 * x)
    h11 = x**2 * (x - 1.0)
    return h00 * y[k] + h10 * m[k] + h01 * y[k + 1] + h11 * m[k + 1]


def fitted_blocks_dimless(
    dissipation_number: jnp.ndarray, n_modes: int, *, dc_fix: bool = True
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Dimensionless ``fitted`` blocks (A_i, B_i G), each (n, 2, 2), in lambda = s l / c.

    Acoustic blocks (``fitted_acoustic_blocks``) and, for n >= 3, the friction block
    A = r I (``fitted_friction_pole``); B_i G from the committed least-squares table, all
    interpolated in log Dn.  ``dc_fix`` then moves the last block's B G by
    -A_n (D - D_modal) so that the DC gain -sum A_i^-1 B_i G equals D = [[1, -8 Dn], [0, 1]]
    to rounding (the table meets it at its nodes; interpolation leaves ~1e-7).
    """
    # One compiled program per block count instead of ~40 op-by-op dispatches (inlined when
    # called under an outer jit); the table enters as constants.
    if not 1 <= n_modes <= FITTED_MAX_MODES:
        raise ValueError(
            f"modal method 'fitted' is tabulated for 1 <= n_modes <= {FITTED_MAX_MODES}, "
            f"got {n_modes}"
        )
    return _fitted_blocks_jit(jnp.asarray(dissipation_number), n_modes, dc_fix)


def _fitted_blocks(
    dissipation_number: jnp.ndarray, n_modes: int, dc_fix: bool
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Body of ``fitted_blocks_dimless`` (traced once per block count)."""
    dn = jnp.asarray(dissipation_number)
    log_dn = jnp.log(dn)
    n_a = fitted_acoustic_count(n_modes)
    a = _hermite(log_dn, "a_acoustic")[:n_a]
    if n_a < n_modes:
        a = jnp.concatenate([a, (fitted_friction_pole(dn) * jnp.eye(2))[None]], axis=0)
    bg = _hermite(log_dn, f"bg_{n_modes}")
    if dc_fix:
        target = jnp.stack([jnp.stack([1.0, -8.0 * dn]), jnp.stack([0.0 * dn, 1.0 + 0.0 * dn])])
        dc = -jnp.sum(_inv2(a) @ bg, axis=0)
        bg = bg.at[-1].add(-a[-1] @ (target - dc))
    return a, bg


_fitted_blocks_jit = jax.jit(_fitted_blocks, static_argnums=(1, 2))


def _fitted_line_eq1(const: LineConstants, n_modes: int, *, use_g: bool = True) -> ModalLine:
    """Eq. (1) ``fitted`` line in SI units.

    A = (c/l) S A~ S^-1 and B G = (c/l) S BG~ S^-1 with S = diag(1, 1/Z0): the states
    become (P, Q) and the time scale seconds; G = I (the input modifier is folded in).
    """
    a, bg = fitted_blocks_dimless(const.dissipation_number, n_modes, dc_fix=use_g)
    rate = const.c_m_per_s / const.length_m
    z0 = const.z0_pa_s_per_m3
    # S M S^-1 scales the (0, 1) entry by Z0 and the (1, 0) entry by 1/Z0.
    unit = jnp.stack([jnp.stack([1.0 + 0.0 * z0, z0]), jnp.stack([1.0 / z0, 1.0 + 0.0 * z0])])
    a_si = rate * a * unit[None]
    bg_si = rate * bg * unit[None]
    eye = jnp.eye(2, dtype=a_si.dtype)
    return ModalLine(a=a_si, b=bg_si, g=eye, bg=bg_si, causality="eq1")


def mirror_to_eq2(line: ModalLine) -> ModalLine:
    """Eq. (2) causality from eq. (1): u <-> d and Q -> -Q, i.e. T (.) T with T = diag(1, -1).

    States become (P_ui, Q_di); inputs (P_d, Q_u); outputs (P_u, Q_d).  Reusing the
    eq. (1) matrices unchanged would give a negative line resistance.
    """
    if line.causality != "eq1":
        raise ValueError("mirror_to_eq2 expects an eq. (1) line")
    t = jnp.array([1.0, -1.0])
    flip = t[:, None] * t[None, :]  # T M T flips the off-diagonal signs
    a, b, g = line.a * flip[None], line.b * flip[None], line.g * flip
    return ModalLine(a=a, b=b, g=g, bg=b @ g, causality="eq2")


def modal_line_eq2(
    const: LineConstants, n_modes: int, method: ModalMethod = "jw", *, use_g: bool = True
) -> ModalLine:
    """Plant (truth) line in the eq. (2) causality."""
    return mirror_to_eq2(modal_line_eq1(const, n_modes, method, use_g=use_g))


def modal_rhs(modes: jnp.ndarray, line_input: jnp.ndarray, line: ModalLine) -> jnp.ndarray:
    """Modal state derivative x_i' = A_i x_i + B_i G u (eq. 9).

    Written component by component so that one code serves one line and a batch-last
    batch of lines (structure of arrays, no ``vmap`` in the hot loop): every array may
    carry trailing batch axes ``...``.

    Args:
        modes: (n, 2, ...) modal states [P_i, Q_i].
        line_input: (2, ...) inputs [pressure, flow] of the line's causality.
        line: modal matrices, a and bg of shape (n, 2, 2, ...).
    """
    p, q = modes[:, 0], modes[:, 1]
    u0, u1 = line_input[0:1], line_input[1:2]  # (1, ...): broadcast over the modes
    a, bg = line.a, line.bg
    dp = a[:, 0, 0] * p + a[:, 0, 1] * q + bg[:, 0, 0] * u0 + bg[:, 0, 1] * u1
    dq = a[:, 1, 0] * p + a[:, 1, 1] * q + bg[:, 1, 0] * u0 + bg[:, 1, 1] * u1
    return jnp.stack([dp, dq], axis=1)


def modal_rhs_vjp(
    modes_dot_bar: jnp.ndarray, line: ModalLine
) -> tuple[jnp.ndarray, tuple[jnp.ndarray, jnp.ndarray]]:
    """Transpose of ``modal_rhs`` (it is linear in the modes and the input).

    Args:
        modes_dot_bar: (n, 2, ...) cotangent of the modal derivatives.
        line: the matrices ``modal_rhs`` used.

    Returns:
        (modes_bar (n, 2, ...), (u0_bar, u1_bar) each (...)): A_i^T g_i per mode and
        sum_i (B_i G)^T g_i for the two line inputs.
    """
    gp, gq = modes_dot_bar[:, 0], modes_dot_bar[:, 1]
    a, bg = line.a, line.bg
    p_bar = a[:, 0, 0] * gp + a[:, 1, 0] * gq
    q_bar = a[:, 0, 1] * gp + a[:, 1, 1] * gq
    u0_bar = jnp.sum(bg[:, 0, 0] * gp + bg[:, 1, 0] * gq, axis=0)
    u1_bar = jnp.sum(bg[:, 0, 1] * gp + bg[:, 1, 1] * gq, axis=0)
    return jnp.stack([p_bar, q_bar], axis=1), (u0_bar, u1_bar)


def modal_output(modes: jnp.ndarray) -> jnp.ndarray:
    """Line outputs = sum of the modal contributions (eq. 3, without its stray row).

    ``modes`` is (n, 2, ...) (trailing batch axes allowed); the result is (2, ...).
    """
    return jnp.sum(modes, axis=0)


def modal_steady_state(line: ModalLine, line_input: jnp.ndarray) -> jnp.ndarray:
    """Modal states at rest under a constant input: x_i = -A_i^-1 B_i G u, shape (n, 2)."""
    return -jnp.einsum("nij,nj->ni", _inv2(line.a), line.bg @ line_input)


def modal_dc_gain(line: ModalLine) -> jnp.ndarray:
    """DC gain of the modal model, -sum_i A_i^-1 B_i G (eq. 10), shape (2, 2)."""
    return -jnp.sum(_inv2(line.a) @ line.bg, axis=0)


def modal_transfer(s: jnp.ndarray, line: ModalLine) -> jnp.ndarray:
    """Frequency response of the modal model, sum_i (sI - A_i)^-1 B_i G.

    Args:
        s: Laplace variable in rad/s (complex), shape S.
        line: modal matrices.

    Returns:
        complex array of shape S + (2, 2).
    """
    s = jnp.asarray(s, dtype=jnp.result_type(s, 1j))
    lead = (1,) * s.ndim
    eye = jnp.eye(2).reshape(lead + (1, 2, 2))
    a = line.a.reshape(lead + line.a.shape)
    bg = line.bg.reshape(lead + line.bg.shape)
    resolvent = _inv2(s[..., None, None, None] * eye - a)  # S + (n, 2, 2)
    return jnp.sum(resolvent @ bg, axis=-3)


def first_peak(freq_hz, gain):
    """Frequency and height of the first local maximum of a sampled |H(f)| curve.

    Uses a parabola through the three samples around the first interior maximum, so the
    peak is located to a small fraction of the grid spacing.  Inputs are 1-D numpy-like.

    Returns:
        (peak_freq_hz, peak_gain) as Python floats; (nan, nan) if no interior maximum.
    """
    import numpy as np

    f = np.asarray(freq_hz, dtype=float)
    g = np.asarray(gain, dtype=float)
    interior = np.nonzero((g[1:-1] > g[:-2]) & (g[1:-1] >= g[2:]))[0]
    if interior.size == 0:
        return float("nan"), float("nan")
    k = interior[0] + 1
    y0, y1, y2 = g[k - 1], g[k], g[k + 1]
    denom = y0 - 2.0 * y1 + y2
    shift = 0.5 * (y0 - y2) / denom if denom != 0 else 0.0
    h = f[k + 1] - f[k]
    return float(f[k] + shift * h), float(y1 - 0.25 * (y0 - y2) * shift)

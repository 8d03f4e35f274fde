"""Independent numpy/scipy reference of the hydraulic plant, for tests only.

This module is *not* part of the ``hydrajax`` library and never imports it (or JAX). It
re-implements the truth plant of ``docs/model.md`` §2-6 from the model's text alone,
so that the JAX simulator can be checked against a second, independently written model
integrated with a high-order adaptive solver (``scipy.integrate.solve_ivp``, DOP853, tight
tolerances) instead of fixed-step RK4.

Plant (model.md §2-6, paper eqs. 1-16):

* two modal transmission lines in the eq. (2) causality (valve port -> chamber), each with
  ``n_modes`` second-order modes and the steady-state input modifier G;
* a first-order servo-valve spool and the eq. (13) metering-edge flows with a smooth,
  sign-preserving square root;
* two compressible chambers (eq. 12, no leakage) and a spring-loaded piston (eq. 11, no
  external load).

Full state vector layout (length ``5 + 4 * n_modes``), also used by ``final_state``::

    [x_p, v_p, P1c, P2c, x_v,                       # piston, chambers, spool
     P_u1^A, Q_d1^A, ..., P_un^A, Q_dn^A,           # line A modes (port A -> chamber 1)
     P_u1^B, Q_d1^B, ..., P_un^B, Q_dn^B]           # line B modes (port B -> chamber 2)

Units are SI (Pa, m, m^3/s, s, N) everywhere except the valve command ``u_ma`` (mA).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.special import ive

# --- Constants (model.md §2-6) - --------------------------------------------------------
LINE_DIAMETER_M = 4e-3  # d, Table 2
LINE_LENGTH_M = 3.474  # l, Table 2 (not the text's 3.747 m)

P_SUPPLY_PA = 15e6  # P_s, gauge
P_RETURN_PA = 0.0  # P_0, gauge
TAU_V_S = 1.0 / 1068.0  # spool time constant, eq. (15)
K_I_M_PER_MA = 6e-6  # spool gain, eq. (15)
K_Q = 4.66e-4  # flow gain, m^2 s^-1 Pa^-1/2, eq. (13)
DP_T_PA = 1e4  # sroot transition pressure (model.md §4)

V10_M3 = 7.55e-5  # chamber dead volumes, eq. (12)
V20_M3 = 7.55e-5
A1_M2 = 2.375e-3  # piston areas, eq. (11)
A2_M2 = 1.885e-3
MASS_KG = 17.8
DAMPING_N_S_PER_M = 25.0
STIFFNESS_N_PER_M = 5e7

# Number of non-line states ([x_p, v_p, P1c, P2c, x_v]).
N_MECH = 5

# Typical magnitudes used to build the per-state absolute tolerance (atol = rtol * scale).
_SCALE_X_P = 1e-5
_SCALE_V_P = 1e-3
_SCALE_P = 1e7
_SCALE_X_V = 1e-5
_SCALE_Q = 1e-5


# --- Transmission line (model.md §2-3) - -----------------------------------------------------
def line_constants(
    nu: float,
    beta_e: float,
    rho: float,
    d: float = LINE_DIAMETER_M,
    l: float = LINE_LENGTH_M,  # noqa: E741 (the paper's symbol)
) -> dict[str, float]:
    """Scalar line constants of model.md §2 (eqs. 5-8).

    Args:
        nu: Kinematic viscosity [m^2/s].
        beta_e: Effective bulk modulus [Pa].
        rho: Density [kg/m^3].
        d: Line inner diameter [m].
        l: Line length [m].

    Returns:
        Dict with ``c`` [m/s], ``z0`` [Pa s/m^3], ``dn`` [-] and ``r`` = 8 Z0 Dn, the laminar
        line resistance [Pa s/m^3] (equal to 128 mu l / (pi d^4)).
    """
    c = np.sqrt(beta_e / rho)  # eq. (8)
    z0 = 4.0 * rho * c / (np.pi * d**2)  # eq. (7)
    dn = 4.0 * l * nu / (c * d**2)  # eq. (6)
    return {"c": float(c), "z0": float(z0), "dn": float(dn), "r": float(8.0 * z0 * dn)}


def modal_factors(
    nu: float, omega_c: np.ndarray, method: str, d: float = LINE_DIAMETER_M
) -> tuple[np.ndarray, np.ndarray]:
    """Per-mode frequency-dependent modification factors alpha_i, beta_i (model.md §3).

    Args:
        nu: Kinematic viscosity [m^2/s].
        omega_c: Modal undamped natural frequencies omega_ci [rad/s], shape (n,).
        method: ``"jw"`` (exact N evaluated at s_bar = j w_i) or ``"linear"`` (alpha = beta = 1).
        d: Line inner diameter [m].

    Returns:
        ``(alpha, beta)``, each of shape (n,).

    Raises:
        ValueError: For an unknown ``method``.
    """
    n = omega_c.shape[0]
    if method == "linear":
        return np.ones(n), np.ones(n)
    if method != "jw":
        raise ValueError(f"unknown modal method {method!r} (expected 'jw' or 'linear')")
    r0 = 0.5 * d
    w = omega_c * r0**2 / nu  # dimensionless modal frequency w_i
    root = np.sqrt(1j * w)
    # N(s_bar) = I0(sqrt s_bar) / I2(sqrt s_bar); the exponentially scaled ive has the same
    # ratio and cannot overflow for large w (low viscosity / high modes).
    big_n = ive(0, root) / ive(2, root)
    alpha = np.sqrt(big_n.real)  # alpha_i^2 = Re N(j w_i)
    beta = -w * big_n.imag / (8.0 * alpha)  # 8 alpha_i beta_i = -w_i Im N(j w_i)
    return alpha, beta


def line_matrices_eq1(
    nu: float,
    beta_e: float,
    rho: float,
    n_modes: int,
    method: str,
    d: float = LINE_DIAMETER_M,
    l: float = LINE_LENGTH_M,  # noqa: E741 (the paper's symbol)
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Modal matrices of one line in the eq. (1) causality (model.md §3).

    Mode i has states (P_di, Q_ui) and inputs (P_u, Q_d); x_i' = A_i x_i + B_i G u, and the
    outputs (P_d, Q_u) are the sums of the modal states over i.

    Args:
        nu: Kinematic viscosity [m^2/s].
        beta_e: Effective bulk modulus [Pa].
        rho: Density [kg/m^3].
        n_modes: Number of modes n >= 1.
        method: ``"jw"`` or ``"linear"`` (see :func:`modal_factors`).
        d: Line inner diameter [m].
        l: Line length [m].

    Returns:
        ``(A, B, G)`` with A, B of shape (n, 2, 2) and G of shape (2, 2).
    """
    k = line_constants(nu, beta_e, rho, d, l)
    c, z0, dn = k["c"], k["z0"], k["dn"]
    i = np.arange(1, n_modes + 1)
    omega_c = (i - 0.5) * np.pi * c / l  # eq. (5), written as (i - 1/2) pi c / l
    sigma = (-1.0) ** (i + 1)
    alpha, beta = modal_factors(nu, omega_c, method, d)

    # A_i as printed in eq. (9).
    a = np.zeros((n_modes, 2, 2))
    a[:, 0, 1] = sigma * z0 * omega_c
    a[:, 1, 0] = -sigma * omega_c / (z0 * alpha**2)
    a[:, 1, 1] = -32.0 * nu * beta / (d**2 * alpha)
    # B_i with the self-consistent signs of model.md §3 (B12 < 0, B21 > 0).
    b = np.zeros((n_modes, 2, 2))
    b[:, 0, 1] = -8.0 * nu * z0 / (d**2 * dn)
    b[:, 1, 0] = 8.0 * nu / (d**2 * z0 * dn * alpha**2)
    # G = -(sum_i A_i^-1 B_i)^-1 [[1, -8 Z0 Dn], [0, 1]] (eq. 9): makes the DC gain exact.
    s = np.linalg.solve(a, b).sum(axis=0)
    dc_target = np.array([[1.0, -8.0 * z0 * dn], [0.0, 1.0]])
    g = -np.linalg.solve(s, dc_target)
    return a, b, g


def line_matrices_eq2(
    nu: float,
    beta_e: float,
    rho: float,
    n_modes: int,
    method: str,
    d: float = LINE_DIAMETER_M,
    l: float = LINE_LENGTH_M,  # noqa: E741 (the paper's symbol)
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Modal matrices of one line in the mirrored eq. (2) causality (plant lines, model.md §3).

    States per mode (P_ui, Q_di), inputs (P_d, Q_u), outputs (P_u, Q_d) = sums over modes.
    Obtained from eq. (1) by T = diag(1, -1): A' = T A T, B' = T B T, G' = T G T. The DC
    matrix is then [[1, +R], [0, 1]] (positive line resistance).

    Args:
        nu: Kinematic viscosity [m^2/s].
        beta_e: Effective bulk modulus [Pa].
        rho: Density [kg/m^3].
        n_modes: Number of modes n >= 1.
        method: ``"jw"`` or ``"linear"``.
        d: Line inner diameter [m].
        l: Line length [m].

    Returns:
        ``(A', B', G')`` with shapes (n, 2, 2), (n, 2, 2), (2, 2).
    """
    a, b, g = line_matrices_eq1(nu, beta_e, rho, n_modes, method, d, l)
    t = np.diag([1.0, -1.0])
    return t @ a @ t, t @ b @ t, t @ g @ t


def line_block_matrices(
    nu: float, beta_e: float, rho: float, n_modes: int, method: str
) -> tuple[np.ndarray, np.ndarray]:
    """Block form of one eq. (2) line: z' = L z + M u, z = [P_u1, Q_d1, ..., P_un, Q_dn].

    Args:
        nu: Kinematic viscosity [m^2/s].
        beta_e: Effective bulk modulus [Pa].
        rho: Density [kg/m^3].
        n_modes: Number of modes.
        method: ``"jw"`` or ``"linear"``.

    Returns:
        ``(L, M)`` of shapes (2n, 2n) (block diagonal) and (2n, 2).
    """
    a, b, g = line_matrices_eq2(nu, beta_e, rho, n_modes, method)
    big_l = np.zeros((2 * n_modes, 2 * n_modes))
    for i in range(n_modes):
        big_l[2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = a[i]
    big_m = (b @ g).reshape(2 * n_modes, 2)  # stacked B_i' G'
    return big_l, big_m


def line_steady_state(p_c_pa: float, n_modes: int) -> np.ndarray:
    """No-flow modal steady state of an eq. (2) line at chamber pressure P_c (model.md §3).

    P_ui = sigma_i 4 / (pi (2i - 1)) P_c / S_n, Q_di = 0, with S_n the sum of the weights, so
    that sum_i P_ui = P_c. This is exact for any alpha_i, beta_i since -A_i^-1 B_i is upper
    triangular with diagonal sigma_i 4 / (pi (2i - 1)).

    Args:
        p_c_pa: Chamber pressure [Pa].
        n_modes: Number of modes.

    Returns:
        Modal state vector, shape (2n,), interleaved (P_ui, Q_di).
    """
    i = np.arange(1, n_modes + 1)
    weights = (-1.0) ** (i + 1) * 4.0 / (np.pi * (2 * i - 1))
    z = np.zeros(2 * n_modes)
    z[0::2] = weights * p_c_pa / weights.sum()
    return z


# --- Plant (model.md §4-6) - -------------------------------------------------------------------
def sroot(dp_pa: float, dp_t_pa: float = DP_T_PA) -> float:
    """Smooth sign-preserving square root dp / (dp^2 + dp_t^2)^(1/4) (model.md §4).

    Args:
        dp_pa: Pressure drop [Pa].
        dp_t_pa: Transition pressure [Pa].

    Returns:
        Approximately sign(dp) sqrt(|dp|) [Pa^1/2], linear near 0.
    """
    return dp_pa / (dp_pa * dp_pa + dp_t_pa * dp_t_pa) ** 0.25


def valve_flows(x_v_m: float, p1s_pa: float, p2s_pa: float) -> tuple[float, float]:
    """Metering-edge flows of eq. (13) (model.md §4).

    Args:
        x_v_m: Spool displacement [m].
        p1s_pa: Port A pressure [Pa].
        p2s_pa: Port B pressure [Pa].

    Returns:
        ``(Q1s, Q2s)`` [m^3/s]: Q1s flows out of the valve into line A, Q2s from line B into
        the valve. Reverse flow (e.g. P1s > P_s) follows from the signed root, not clipped.
    """
    if x_v_m >= 0.0:
        q1s = K_Q * x_v_m * sroot(P_SUPPLY_PA - p1s_pa)
        q2s = K_Q * x_v_m * sroot(p2s_pa - P_RETURN_PA)
    else:
        q1s = K_Q * x_v_m * sroot(p1s_pa - P_RETURN_PA)
        q2s = K_Q * x_v_m * sroot(P_SUPPLY_PA - p2s_pa)
    return q1s, q2s


def initial_state(n_modes: int = 6) -> np.ndarray:
    """Rig at rest, F = 0 with equal metering-edge drops (model.md §6).

    P1c = A2 P_s / (A1 + A2), P2c = P_s - P1c, piston and spool at zero, line modes at their
    no-flow steady state for the chamber pressures (which does not depend on the fluid).

    Args:
        n_modes: Modes per line.

    Returns:
        Full state vector, shape (5 + 4 n_modes,), layout in the module docstring.
    """
    p1c = A2_M2 * P_SUPPLY_PA / (A1_M2 + A2_M2)
    p2c = P_SUPPLY_PA - p1c
    mech = np.array([0.0, 0.0, p1c, p2c, 0.0])
    return np.concatenate([mech, line_steady_state(p1c, n_modes), line_steady_state(p2c, n_modes)])


def state_scale(n_modes: int) -> np.ndarray:
    """Typical magnitude of each state, used for atol = rtol * scale.

    Args:
        n_modes: Modes per line.

    Returns:
        Shape (5 + 4 n_modes,).
    """
    mech = np.array([_SCALE_X_P, _SCALE_V_P, _SCALE_P, _SCALE_P, _SCALE_X_V])
    line = np.tile([_SCALE_P, _SCALE_Q], 2 * n_modes)
    return np.concatenate([mech, line])


def make_rhs(
    nu_m2_per_s: float,
    beta_e_pa: float,
    rho_kg_per_m3: float,
    n_modes: int = 6,
    method: str = "jw",
) -> Callable[[float, np.ndarray, float], np.ndarray]:
    """Build the plant vector field f(t, y, u_ma) -> y' (model.md §2-6).

    Args:
        nu_m2_per_s: Kinematic viscosity [m^2/s].
        beta_e_pa: Effective bulk modulus [Pa] (lines and chambers).
        rho_kg_per_m3: Density [kg/m^3].
        n_modes: Modes per line.
        method: Modal factor method, ``"jw"`` or ``"linear"``.

    Returns:
        ``rhs(t, y, u_ma)`` returning dy/dt, shape (5 + 4 n_modes,).
    """
    big_l, big_m = line_block_matrices(nu_m2_per_s, beta_e_pa, rho_kg_per_m3, n_modes, method)
    nz = 2 * n_modes
    ia = slice(N_MECH, N_MECH + nz)  # line A modes
    ib = slice(N_MECH + nz, N_MECH + 2 * nz)  # line B modes
    beta_e = float(beta_e_pa)

    def rhs(t: float, y: np.ndarray, u_ma: float) -> np.ndarray:
        x_p, v_p, p1c, p2c, x_v = y[0], y[1], y[2], y[3], y[4]
        za = y[ia]
        zb = y[ib]
        # Line outputs are sums of the modal states (model.md §3, eq. 2 causality).
        p1s = za[0::2].sum()  # port A pressure
        q1c = za[1::2].sum()  # flow into chamber 1
        p2s = zb[0::2].sum()  # port B pressure
        q2c = -zb[1::2].sum()  # line B output is -Q2c (Q2c flows out of chamber 2)
        q1s, q2s = valve_flows(x_v, p1s, p2s)  # eq. (13)

        dy = np.empty_like(y)
        dy[0] = v_p
        # eq. (11): m x_p'' = A1 P1c - A2 P2c - b x_p' - k x_p (F_l = 0).
        force = A1_M2 * p1c - A2_M2 * p2c
        dy[1] = (force - DAMPING_N_S_PER_M * v_p - STIFFNESS_N_PER_M * x_p) / MASS_KG
        # eq. (12) with c_i = c_e = 0; chamber inflow is the line output, not the valve flow.
        dy[2] = beta_e / (V10_M3 + A1_M2 * x_p) * (q1c - A1_M2 * v_p)
        dy[3] = beta_e / (V20_M3 - A2_M2 * x_p) * (-q2c + A2_M2 * v_p)
        # eq. (15): first-order spool.
        dy[4] = (K_I_M_PER_MA * u_ma - x_v) / TAU_V_S
        # Lines: line A inputs [P1c, Q1s]; line B inputs [P2c, -Q2s] (model.md §3).
        dy[ia] = big_l @ za + big_m @ np.array([p1c, q1s])
        dy[ib] = big_l @ zb + big_m @ np.array([p2c, -q2s])
        return dy

    return rhs


def simulate_reference(
    u_ma: np.ndarray,
    *,
    nu_m2_per_s: float,
    beta_e_pa: float,
    rho_kg_per_m3: float,
    n_modes: int = 6,
    method: str = "jw",
    ts_s: float = 0.01,
    rtol: float = 1e-12,
) -> dict[str, np.ndarray]:
    """Simulate the open-loop plant from rest under a zero-order-held command.

    Each period [k ts, (k+1) ts) is integrated separately with DOP853 (restarting where the
    command jumps), from the model.md §6 initial state. The command is used as given (no
    saturation is applied here).

    Args:
        u_ma: Valve command [mA], shape (K,); u_ma[k] is held over [k ts, (k+1) ts).
        nu_m2_per_s: Kinematic viscosity [m^2/s].
        beta_e_pa: Effective bulk modulus [Pa].
        rho_kg_per_m3: Density [kg/m^3].
        n_modes: Modes per line.
        method: Modal factor method, ``"jw"`` or ``"linear"``.
        ts_s: Sample / hold period [s].
        rtol: Relative tolerance; atol = rtol * typical state magnitude (see
            :func:`state_scale`).

    Returns:
        Dict of arrays of shape (K,) sampled at t_k = k ts, i.e. at the start of period k
        before u_ma[k] acts (index 0 is the initial state): ``t_s``, ``force_n``
        (A1 P1c - A2 P2c), ``p1s_pa``, ``p2s_pa`` (valve-port pressures), ``p1c_pa``,
        ``p2c_pa``, ``x_p_m``, ``v_p_m_per_s``, ``x_v_m``; plus ``final_state``, the full
        state vector at t = K ts, shape (5 + 4 n_modes,).

    Raises:
        RuntimeError: If the solver fails in some period.
    """
    u = np.asarray(u_ma, dtype=float).reshape(-1)
    n_steps = u.shape[0]
    rhs = make_rhs(nu_m2_per_s, beta_e_pa, rho_kg_per_m3, n_modes, method)
    atol = rtol * state_scale(n_modes)
    nz = 2 * n_modes

    y = initial_state(n_modes)
    states = np.empty((n_steps, y.shape[0]))
    for k in range(n_steps):
        states[k] = y
        t0 = k * ts_s
        sol = solve_ivp(
            rhs,
            (t0, t0 + ts_s),
            y,
            method="DOP853",
            rtol=rtol,
            atol=atol,
            args=(float(u[k]),),
        )
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed in period {k}: {sol.message}")
        y = sol.y[:, -1].copy()

    line_a = states[:, N_MECH : N_MECH + nz]
    line_b = states[:, N_MECH + nz : N_MECH + 2 * nz]
    return {
        "t_s": np.arange(n_steps) * ts_s,
        "force_n": A1_M2 * states[:, 2] - A2_M2 * states[:, 3],
        "p1s_pa": line_a[:, 0::2].sum(axis=1),
        "p2s_pa": line_b[:, 0::2].sum(axis=1),
        "p1c_pa": states[:, 2].copy(),
        "p2c_pa": states[:, 3].copy(),
        "x_p_m": states[:, 0].copy(),
        "v_p_m_per_s": states[:, 1].copy(),
        "x_v_m": states[:, 4].copy(),
        "final_state": y,
    }

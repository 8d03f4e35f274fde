"""The physical floor of the sine tracking error M_e: what the sensors leave to the optimal
linear controller sampling at Ts (model.md §7, §15).

M_e = max_k |F_k - r_k| over the 2,000 samples of the 20 s sine (model.md §13).  With a 0.05 Hz
sine the deterministic part of the error can be made small; what no controller removes is
the sensor noise it has to feed back.  This module computes that floor for one rig and one
held force level F0, in five steps.

1. **Linearise the sampled period map** x_{k+1} = Phi(x_k, u_k): one control period with
   the command held, integrated by the simulator's own period step
   (``simulate.plant_period_step``: ``n_substeps`` RK4 substeps), differentiated with
   ``jax.jacfwd`` at the rest state at F0 (``plant.equilibrium_state``: spool at null, no
   flow).  Two facts of the plant shape the model:

   * The critically lapped spool switches metering edge at x_v = 0 (``valve._edge_drops``):
     the flow gain is k_q sqrt(P_s - P_1) on one side and k_q sqrt(P_1) on the other (12 %
     apart at F0 = 0, 1 % at 4 kN).  Phi has a kink there and ``jax.jacfwd`` at x_v = 0
     returns the supply side's slope.  The default ``edge="mean"`` averages the two
     one-sided Jacobians: the statistical (describing-function) linearisation of a
     piecewise-linear gain under a zero-mean symmetric spool motion, E[x f(x)] / E[x^2],
     which is also what a central difference across the kink converges to.
   * At null spool both lines are closed, so the oil volumes behind the valve are
     conserved: the map has two eigenvalues at 1.  One is the force integrator the valve
     drives; the other, a combination of the two volumes, no command changes (a left
     eigenvector w with w'(A - I) = 0 and w'B = 0).  It starts at 0 and nothing drives
     it, so it is dropped: every state the loop can reach lies in w'x = 0, an invariant
     subspace, and the reduced model is exact there (the dropped singular value is
     returned as a check).

   States are scaled to O(1) before anything else (:func:`state_scale`): the raw entries span
   pressures of 1e7 Pa and flows of 1e-5 m^3/s, which no Riccati solver digests.

2. **Sensors** (``hydrajax.control.sensors``): the controller sees x_p, P_1s, P_2s; each
   channel has Gaussian noise sigma and a quantiser of step q, modelled as additive white
   noise of variance sigma^2 + q^2/12 (valid when the noise dithers the quantiser,
   sigma >~ q/2 (Widrow): model.md §15's 0.5 um on a 1 um step is at that edge).  The force
   output row H is the load cell, F = A1 P_1c - A2 P_2c.

3. **What forces feedback.**  The model.md plant has no process noise.  A controller that
   knew the rig exactly would then track the known sine by feedforward alone and never use a
   sensor: without a feedback requirement the floor is 0.  Feedback is needed because the
   controller does not know the rig (model.md §15).  The model gets an unknown input
   disturbance d at the valve command, a random walk d_{k+1} = d_k + w_k with variance
   ``disturbance_var_ma2`` per sample: at low frequency the valve null, the flow-gain and
   supply errors, friction and the load's and the oil's mismatch all appear as an unknown
   flow.  The LQG controller for that model, u = -K x_hat - d_hat with the filtered
   (current-sample) Kalman estimate, minimises E[e^2 + rho (u + d)^2] over all causal
   controllers (certainty equivalence; the weight acts on the command the valve is
   actually asked for).  Both weights come from the 0.3 s settling spec (model.md §13-14, 5 %
   band):

   * ``rho_n2_per_ma2`` (command weight): the largest rho whose regulator settles the
     4 kN step (from the rest state at F0 to F0 + 4 kN along the force integrator) within
     0.3 s with a peak command within +-u_max;
   * ``disturbance_var_ma2``: the smallest W whose estimator finds an unknown step of d
     within 5 % in 0.3 s.

   The noise floor falls as rho rises and W falls (``experiments/floor_study.py`` tables
   it), so the floor sits on those two bounds.  The estimator's bound is the one that
   matters: measured at 0 m, four decades of rho move the floor by 12 %, four decades of W
   by 2.2x.

4. **Floor sigma**: the stationary standard deviation of e = F - r in that loop driven by
   the sensor noise alone (discrete Lyapunov equation).  What it bounds: the loop is the
   optimum of its model, and its model is the true rig, so a controller built from the
   nominal rig (the shipped ones) with the same sensors and a feedback at least as fast
   is not expected below it.  It is not a theorem for every controller that meets 0.3 s:
   the two settling tests are the H2 surrogate of that requirement.

5. **Implied M_e floor**: E[max_k |e_k|] over the K = 2,000 samples of a run, by Monte
   Carlo of the noise-only linear loop from rest with a known initial state (as every run
   starts).  This is exact for the linear-Gaussian model, correlation included; the i.i.d.
   Gaussian value E[max of K |N(0, sigma^2)|] (:func:`iid_expected_max_abs`) is an upper
   reference, since correlated samples are fewer independent draws.

scipy (``scipy.linalg.solve_discrete_are``, ``solve_discrete_lyapunov``) is imported inside
the functions that need it: it is a test-time dependency of hydrajax, not a run-time one.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from jax.flatten_util import ravel_pytree

from hydrajax.control.sensors import SensorParams, measure
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import PlantParams, PlantState
from hydrajax.references import AMPLITUDE_N
from hydrajax.simulate import SimConfig, plant_period_step

SETTLING_TIME_S = 0.3  # the default settling spec (hydrajax.specs.Specs.settling_time_s)
SETTLING_BAND = 0.05  # model.md §13: the 5 % band, of the step size
RUN_SAMPLES = 2000  # 20 s at Ts = 0.01 s: the sine run M_e is taken over
EDGES: tuple[str, ...] = ("mean", "supply", "return")
SENSED: tuple[str, ...] = ("x_p_m", "p1s_pa", "p2s_pa")  # model.md §7, what the controller sees

EDGE_PROBE_M = 1e-30
"""Spool offset that selects the return edge for ``jax.jacfwd``: far below any physical
scale (its flows are ~1e-27 m^3/s), so it changes the point by nothing but the branch of
``valve._edge_drops``'s x_v >= 0 switch."""

UNCONTROLLABLE_TOL = 1e-9
"""Singular values of [A - I, B] (scaled) below this times the largest are conserved
modes the valve cannot move.  Measured: 1e-15 for the conserved volume, 5.5e-2 next."""


def state_scale(n_modes: int) -> PlantState:
    """Typical sizes of the state's deviations in a 4 kN manoeuvre (the DARE's units).

    Spool 10 um (60 um at full command), piston 10 um (80 um for 4 kN), velocity 1 mm/s,
    pressures 1 MPa (4 kN is 0.94 MPa of load pressure), line flows 1e-5 m^3/s (the valve
    gives 5e-5 at full opening).
    """
    mode = jnp.tile(jnp.asarray([1e6, 1e-5]), (n_modes, 1))
    return PlantState(1e-5, 1e-5, 1e-3, 1e6, 1e6, mode, mode)


class LinearPlant(NamedTuple):
    """The sampled plant linearised at a held force, reduced to its reachable states.

    The state is zeta (n,), the reduced scaled coordinates: the full state deviation is
    x - x0 = diag(scale) basis zeta (``full_state``).

    Attributes:
        a: (n, n) discrete state matrix over one period Ts.
        b_per_ma: (n,) input column, per mA of held command.
        c: (3, n) sensed outputs (x_p in m, P_1s and P_2s in Pa; ``SENSED`` order).
        h_n: (n,) the load-cell force, N.
        ts_s: the period, s.
        force_n: the held force F0, N.
        u_max_ma: the valve's command limit, mA.
        scale: (N,) the full state's scale (``state_scale`` flattened).
        basis: (N, n) orthonormal basis of the reachable subspace (scaled coordinates).
        dropped_singular_values: the singular values of the dropped conserved modes (the
            reduction's exactness, ~1e-15).
    """

    a: np.ndarray
    b_per_ma: np.ndarray
    c: np.ndarray
    h_n: np.ndarray
    ts_s: float
    force_n: float
    u_max_ma: float
    scale: np.ndarray
    basis: np.ndarray
    dropped_singular_values: np.ndarray


def period_map(params: PlantParams, force_n=0.0, config: SimConfig = SimConfig()):
    """The simulator's period map on flat states, and the rest state at ``force_n``.

    Returns:
        (phi, z0, unravel): phi(z, u_ma) -> z_next is one period Ts with u held, through
        ``simulate.plant_period_step`` (RK4, ``config.n_substeps``) in forward-mode
        differentiable form; z0 the flat rest state; unravel maps flat to ``PlantState``.
    """
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, jnp.asarray(force_n, float))
    z0, unravel = ravel_pytree(x0)
    # Forward mode needs the autodiff path (SimConfig.adjoint); no checkpoint: no backward.
    cfg = dataclasses.replace(config, adjoint="autodiff", checkpoint_period=False)

    def phi(z, u_ma):
        return ravel_pytree(plant_period_step(unravel(z), u_ma, plant, cfg))[0]

    return phi, z0, unravel


@jax.jit
def _jacobians_at(params: PlantParams, force_n, config: SimConfig, x_v0_m):
    """(A, B, z_next) of the period map at the rest state with the spool at ``x_v0_m``:
    one compiled program for every rig and force (they are traced arguments)."""
    phi, z0, _ = period_map(params, force_n, config)
    z = z0.at[0].set(x_v0_m)  # x_v is the first leaf of PlantState
    a, b = jax.jacfwd(phi, argnums=(0, 1))(z, 0.0)
    return a, b, phi(z, 0.0)


def period_jacobians(
    params: PlantParams, force_n=0.0, config: SimConfig = SimConfig(), edge: str = "mean"
) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the full period map at the rest state, SI units (flat state order).

    Args:
        params: the (true) plant.
        force_n: the held force F0, N.
        config: Ts and RK4 substeps (the simulator's).
        edge: "supply" or "return" (one metering edge's one-sided Jacobian) or "mean"
            (their average, the module docstring's statistical linearisation).

    Returns:
        A (N, N) and B (N,) with z_next - z0 = A (z - z0) + B u_ma, to first order.
    """
    if edge not in EDGES:
        raise ValueError(f"unknown edge {edge!r}; choose one of {EDGES}")
    # x_v = 0 takes the x_v >= 0 (supply) branch; the probe the return branch.
    probes = {"supply": 0.0, "return": -EDGE_PROBE_M}
    sides = ("supply", "return") if edge == "mean" else (edge,)
    a_sum, b_sum = 0.0, 0.0
    for side in sides:
        a, b, z_next = _jacobians_at(params, jnp.asarray(force_n, float), config, probes[side])
        # The probe must keep its side over the whole period, else the branches mix.
        if side == "return" and not bool(z_next[0] < 0.0):
            raise ValueError("the spool probe crossed null within the period: too few substeps")
        a_sum, b_sum = a_sum + np.asarray(a), b_sum + np.asarray(b)
    return a_sum / len(sides), b_sum / len(sides)


def _output_rows(params: PlantParams, force_n) -> np.ndarray:
    """(4, N) Jacobian of (x_p, P_1s, P_2s, F) in the flat state (the outputs are linear)."""
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, jnp.asarray(force_n, float))
    z0, unravel = ravel_pytree(x0)

    def out(z):
        y = plant_mod.outputs(unravel(z), plant)
        return jnp.stack([y.x_p_m, y.p1s_pa, y.p2s_pa, y.force_n])

    return np.asarray(jax.jacfwd(out)(z0))


def linearise(
    params: PlantParams, force_n=0.0, config: SimConfig = SimConfig(), edge: str = "mean"
) -> LinearPlant:
    """The sampled plant at the rest state under ``force_n``, scaled and reduced.

    Args and ``edge``: as :func:`period_jacobians`.

    Returns:
        :class:`LinearPlant`.
    """
    a_full, b_full = period_jacobians(params, force_n, config, edge)
    scale = np.asarray(ravel_pytree(state_scale(params.n_modes))[0])
    a_s = a_full * scale[None, :] / scale[:, None]
    b_s = b_full / scale
    rows = _output_rows(params, force_n) * scale[None, :]
    # Conserved modes: left null vectors of [A - I, B] (PBH test at z = 1).
    n = a_s.shape[0]
    pbh = np.hstack([a_s - np.eye(n), b_s[:, None]])
    _, sv, vt = np.linalg.svd(pbh.T)
    dropped = sv < UNCONTROLLABLE_TOL * sv[0]
    w = vt[dropped]  # (k, N): w'(A - I) = 0, w'B = 0
    # Orthonormal basis of w'x = 0: the last N - k right singular vectors of w.
    basis = np.linalg.svd(w)[2][w.shape[0] :].T if w.size else np.eye(n)
    return LinearPlant(
        a=basis.T @ a_s @ basis,
        b_per_ma=basis.T @ b_s,
        c=rows[:3] @ basis,
        h_n=rows[3] @ basis,
        ts_s=float(config.ts_s),
        force_n=float(force_n),
        u_max_ma=float(params.valve.u_max_ma),
        scale=scale,
        basis=basis,
        dropped_singular_values=sv[dropped],
    )


def full_state(lin: LinearPlant, zeta: np.ndarray) -> np.ndarray:
    """The full state deviation (SI, flat ``PlantState`` order) of reduced coordinates."""
    return lin.scale * (lin.basis @ zeta)


def noise_variances(sensors: SensorParams) -> np.ndarray:
    """(3,) measurement noise variances of (x_p, P_1s, P_2s): sigma^2 + q^2 / 12 each.

    Raises:
        ValueError: a sensor low-pass is on (its output noise is not white: the floor
            models the bare sensors; a filter is part of the controller here), or a
            channel is noise-free (a perfect sensor has no floor).
    """
    if float(sensors.filter_tau_x_p_s) > 0.0 or float(sensors.filter_tau_p_s) > 0.0:
        raise ValueError("the floor models unfiltered sensors: set the filter time constants to 0")
    sig = np.array(
        [float(sensors.noise_x_p_m), float(sensors.noise_p_pa), float(sensors.noise_p_pa)]
    )
    q = np.array([float(sensors.quant_x_p_m), float(sensors.quant_p_pa), float(sensors.quant_p_pa)])
    var = sig**2 + q**2 / 12.0
    if not np.all(var > 0.0):
        raise ValueError(f"every sensed channel needs noise or quantisation, got variances {var}")
    return var


class LqgDesign(NamedTuple):
    """The LQG controller for one rig, its weights and its Riccati solutions.

    Attributes:
        k: (n,) regulator gain: u = -k x_hat - d_hat.
        m: (n + 1, 3) filter gain on the whitened innovation (measurement / sigma).
        x_reg: (n, n) regulator DARE solution.
        p_est: (n + 1, n + 1) a-priori estimation-error covariance (estimator DARE).
        rho_n2_per_ma2: command weight.
        disturbance_var_ma2: variance of the input disturbance's increment per sample.
        noise_var: (3,) the measurement noise variances designed for (SI).
    """

    k: np.ndarray
    m: np.ndarray
    x_reg: np.ndarray
    p_est: np.ndarray
    rho_n2_per_ma2: float
    disturbance_var_ma2: float
    noise_var: np.ndarray


def augmented_model(lin: LinearPlant, noise_var: np.ndarray):
    """(A_a, B_a, C_a, G) of the plant with the input disturbance state d appended; the
    measurement rows whitened (divided by the noise standard deviations)."""
    n = lin.a.shape[0]
    b = lin.b_per_ma
    a_a = np.block([[lin.a, b[:, None]], [np.zeros((1, n)), np.ones((1, 1))]])
    b_a = np.append(b, 0.0)
    c_a = np.hstack([lin.c / np.sqrt(noise_var)[:, None], np.zeros((3, 1))])
    g = np.zeros(n + 1)
    g[-1] = 1.0
    return a_a, b_a, c_a, g


def regulator_gain(lin: LinearPlant, rho_n2_per_ma2: float) -> tuple[np.ndarray, np.ndarray]:
    """(K, X): the LQR gain of E[e^2 + rho (u + d)^2] and its DARE solution
    (``scipy.linalg.solve_discrete_are``, imported here: a test-time dependency)."""
    from scipy.linalg import solve_discrete_are

    b = lin.b_per_ma[:, None]
    rho = float(rho_n2_per_ma2)
    x = solve_discrete_are(lin.a, b, np.outer(lin.h_n, lin.h_n), np.array([[rho]]))
    return (b.T @ x @ lin.a)[0] / (rho + (b.T @ x @ b)[0, 0]), x


def estimator_gain(
    lin: LinearPlant, noise_var: np.ndarray, disturbance_var_ma2: float
) -> tuple[np.ndarray, np.ndarray]:
    """(M, P): the filtered-estimate Kalman gain on the whitened innovation and the
    a-priori error covariance of the plant with the input disturbance appended
    (``scipy.linalg.solve_discrete_are`` on the dual, imported here)."""
    from scipy.linalg import solve_discrete_are

    a_a, _, c_a, g = augmented_model(lin, noise_var)
    w = float(disturbance_var_ma2) * np.outer(g, g)
    p = solve_discrete_are(a_a.T, c_a.T, w, np.eye(3))  # whitened: V = I
    return p @ c_a.T @ np.linalg.inv(c_a @ p @ c_a.T + np.eye(3)), p


def lqg_design(
    lin: LinearPlant, noise_var: np.ndarray, rho_n2_per_ma2: float, disturbance_var_ma2: float
) -> LqgDesign:
    """The LQG controller (module docstring, step 3): two discrete Riccati equations,
    independent by the separation principle."""
    k, x = regulator_gain(lin, rho_n2_per_ma2)
    m, p = estimator_gain(lin, noise_var, disturbance_var_ma2)
    return LqgDesign(
        k, m, x, p, float(rho_n2_per_ma2), float(disturbance_var_ma2), np.asarray(noise_var, float)
    )


def dare_residual(a, b, q, r, x) -> float:
    """Relative residual of A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q = 0 (Frobenius norms,
    over the norm of the largest term)."""
    b = np.atleast_2d(np.asarray(b).T).T if np.ndim(b) == 1 else np.asarray(b)
    r = np.atleast_2d(r)
    axa = a.T @ x @ a
    axb = a.T @ x @ b
    res = axa - x - axb @ np.linalg.solve(r + b.T @ x @ b, axb.T) + q
    return float(
        np.linalg.norm(res) / max(np.linalg.norm(axa), np.linalg.norm(x), np.linalg.norm(q))
    )


class ClosedLoop(NamedTuple):
    """The LQG loop in (plant state x, a-priori estimation error eps), driven by the
    whitened sensor noise v (unit variance) and the disturbance increment w.

    s_{k+1} = f s_k + g_v v_k + g_w w_k;  e_k = e_row s_k;
    u_k + d_k = u_row s_k + u_v v_k (the command; = u_k in noise-only runs, d = 0).
    """

    f: np.ndarray
    g_v: np.ndarray
    g_w: np.ndarray
    e_row: np.ndarray
    u_row: np.ndarray
    u_v: np.ndarray


def closed_loop(lin: LinearPlant, design: LqgDesign) -> ClosedLoop:
    """Assemble the loop: x+ = A x + B (u + d), u + d = -K x - [K, 1] eps_f, with the
    filtered error eps_f = (I - M C_a) eps + M v and eps+ = A_a eps_f - G w."""
    a_a, _, c_a, g = augmented_model(lin, design.noise_var)
    n = lin.a.shape[0]
    b = lin.b_per_ma
    ka = np.append(design.k, 1.0)
    i_mc = np.eye(n + 1) - design.m @ c_a
    f = np.block(
        [
            [lin.a - np.outer(b, design.k), -np.outer(b, ka @ i_mc)],
            [np.zeros((n + 1, n)), a_a @ i_mc],
        ]
    )
    g_v = np.vstack([-np.outer(b, ka @ design.m), a_a @ design.m])
    g_w = np.concatenate([np.zeros(n), -g])
    e_row = np.concatenate([lin.h_n, np.zeros(n + 1)])
    u_row = np.concatenate([-design.k, -ka @ i_mc])
    return ClosedLoop(f, g_v, g_w, e_row, u_row, -ka @ design.m)


class NoiseFloor(NamedTuple):
    """Stationary statistics of the loop under sensor noise alone.

    Attributes:
        sigma_e_n: standard deviation of the force error, N.
        sigma_u_ma: RMS command, mA.
        spectral_radius: of the loop matrix (< 1: stable).
    """

    sigma_e_n: float
    sigma_u_ma: float
    spectral_radius: float


def noise_floor(loop: ClosedLoop) -> NoiseFloor:
    """Force-error and command standard deviations driven by the sensor noise (discrete
    Lyapunov equation; scipy imported here, a test-time dependency)."""
    from scipy.linalg import solve_discrete_lyapunov

    cov = solve_discrete_lyapunov(loop.f, loop.g_v @ loop.g_v.T)
    var_e = loop.e_row @ cov @ loop.e_row
    var_u = loop.u_row @ cov @ loop.u_row + loop.u_v @ loop.u_v
    radius = float(np.max(np.abs(np.linalg.eigvals(loop.f))))
    return NoiseFloor(math.sqrt(max(var_e, 0.0)), math.sqrt(max(var_u, 0.0)), radius)


def h2_cost(loop: ClosedLoop, design: LqgDesign) -> float:
    """E[e^2 + rho (u + d)^2] under the design's noise and disturbance: what LQG minimises
    (scipy imported here).  Any other gain pair (k, m) gives more."""
    from scipy.linalg import solve_discrete_lyapunov

    q = loop.g_v @ loop.g_v.T + design.disturbance_var_ma2 * np.outer(loop.g_w, loop.g_w)
    cov = solve_discrete_lyapunov(loop.f, q)
    var_u = loop.u_row @ cov @ loop.u_row + loop.u_v @ loop.u_v
    return float(loop.e_row @ cov @ loop.e_row + design.rho_n2_per_ma2 * var_u)


def _settling_index(excess: np.ndarray) -> int:
    """Samples until ``excess`` (True = outside the band) is False for the rest (model.md §13)."""
    out = np.nonzero(excess)[0]
    return 0 if out.size == 0 else int(out[-1]) + 1


def step_direction(lin: LinearPlant, step_n: float = AMPLITUDE_N) -> np.ndarray:
    """The rest-to-rest state change of a force step: the force integrator's eigenvector
    (eigenvalue 1), scaled to H v = step_n."""
    lam, vec = np.linalg.eig(lin.a)
    i = int(np.argmin(np.abs(lam - 1.0)))
    if abs(lam[i] - 1.0) > 1e-8:
        raise ValueError(f"no force integrator: the eigenvalue nearest 1 is {lam[i]}")
    v = np.real(vec[:, i])
    return v * (step_n / (lin.h_n @ v))


def step_response(
    lin: LinearPlant, k: np.ndarray, step_n: float = AMPLITUDE_N, horizon_s: float = 3.0
) -> tuple[float, float]:
    """The step of the regulator with gain ``k``: from rest to rest ``step_n`` further,
    the state known (the reference is; the estimator is not involved).

    Returns:
        (t_s in s, into 5 % of the step and held over ``horizon_s``; peak |u| in mA).
    """
    x = -step_direction(lin, step_n)
    cl = lin.a - np.outer(lin.b_per_ma, k)
    n_steps = int(round(horizon_s / lin.ts_s))
    e, u = np.empty(n_steps), np.empty(n_steps)
    for i in range(n_steps):
        e[i], u[i] = lin.h_n @ x, -k @ x
        x = cl @ x
    t_s = _settling_index(np.abs(e) > SETTLING_BAND * abs(step_n)) * lin.ts_s
    return (t_s if t_s < horizon_s else math.inf), float(np.max(np.abs(u)))


def disturbance_settling_s(
    lin: LinearPlant, m: np.ndarray, noise_var: np.ndarray, horizon_s: float = 5.0
) -> float:
    """Time for the filtered estimate d_hat (filter gain ``m``, designed for ``noise_var``)
    to come within 5 % of an unknown step of d and stay: the estimation-error dynamics
    alone, independent of the regulator."""
    a_a, _, c_a, _ = augmented_model(lin, noise_var)
    i_mc = np.eye(a_a.shape[0]) - m @ c_a
    eps = np.zeros(a_a.shape[0])
    eps[-1] = -1.0  # the step is unknown: the prior says d = 0
    n_steps = int(round(horizon_s / lin.ts_s))
    err = np.empty(n_steps)
    for i in range(n_steps):
        filtered = i_mc @ eps
        err[i] = filtered[-1]
        eps = a_a @ filtered
    t_s = _settling_index(np.abs(err) > SETTLING_BAND) * lin.ts_s
    return t_s if t_s < horizon_s else math.inf


BISECTIONS = 20  # a decade split 2^20 times: the boundary to 2e-6 in log10
RHO_RANGE_LOG10 = (2.0, 12.0)  # N^2/mA^2: deadbeat at the bottom, > 1 s settling at the top
DISTURBANCE_RANGE_LOG10 = (-16.0, 0.0)  # mA^2 per sample: d_hat found in 1 sample to never


def choose_weights(
    lin: LinearPlant, noise_var: np.ndarray, settle_s: float = SETTLING_TIME_S
) -> tuple[float, float]:
    """(rho, W): the largest command weight whose 4 kN step settles within ``settle_s``
    with |u| <= u_max, and the smallest disturbance variance whose estimator finds an
    unknown step of d within ``settle_s`` (module docstring, step 3).

    Both are found by scanning a decade grid and bisecting the crossing in log10
    (settling times are multiples of Ts, so each test is a step function of its weight;
    ``_first_crossing``).  The two are independent (separation principle): the
    regulator test does not see W, the estimator test does not see rho.
    """

    def reg_ok(rho):
        t_s, u_pk = step_response(lin, regulator_gain(lin, rho)[0])
        return t_s <= settle_s + 1e-9 and u_pk <= lin.u_max_ma

    def est_ok(w):
        m = estimator_gain(lin, noise_var, w)[0]
        return disturbance_settling_s(lin, m, noise_var) <= settle_s + 1e-9

    rho = _first_crossing(reg_ok, *RHO_RANGE_LOG10, ascending=True)
    w = _first_crossing(
        est_ok, DISTURBANCE_RANGE_LOG10[1], DISTURBANCE_RANGE_LOG10[0], ascending=False
    )
    return rho, w


def _first_crossing(ok, start: float, stop: float, ascending: bool) -> float:
    """The admissible weight farthest from ``start`` before ``ok`` turns False.

    Walks decades from ``start`` toward ``stop``; the admissible set is an interval (at
    the light end of rho the step's peak command may exceed u_max, at the heavy end it
    settles too late), so the walk first finds an admissible decade, then bisects the
    first decade (in log10) where ``ok`` turns False after it.
    """
    step = 1.0 if ascending else -1.0
    edges = np.arange(start, stop + step * 0.5, step)
    good = next((e for e in edges if ok(10.0**e)), None)
    if good is None:
        raise ValueError(f"no admissible weight in 1e{start:g}..1e{stop:g}: the spec cannot be met")
    for hi in edges[edges * step > good * step]:
        if not ok(10.0**hi):
            bad = hi
            for _ in range(BISECTIONS):
                mid = 0.5 * (good + bad)
                good, bad = (mid, bad) if ok(10.0**mid) else (good, mid)
            return 10.0**good
        good = hi
    return 10.0**good


def error_impulse_response(loop: ClosedLoop, n_samples: int = RUN_SAMPLES) -> np.ndarray:
    """(3, n_samples) taps h_j of e_k = sum_j h_j v_{k-j} from a known initial state:
    h_0 = 0 (the command acts after the sample), h_j = e_row F^(j-1) G_v."""
    taps = np.zeros((n_samples, loop.g_v.shape[1]))
    row = loop.e_row.copy()
    for j in range(1, n_samples):
        taps[j] = row @ loop.g_v
        row = row @ loop.f
    return taps.T


def simulate_errors(
    loop: ClosedLoop, n_samples: int = RUN_SAMPLES, n_runs: int = 4000, seed: int = 0
) -> np.ndarray:
    """(n_runs, n_samples) force errors of the noise-only loop from rest (known state).

    The loop is linear and starts at 0, so each run is the causal convolution of its
    whitened noise with the impulse response (exact; by FFT of twice the length, so that
    nothing wraps round).  Noise from ``numpy.random.default_rng(seed)``.
    """
    taps = error_impulse_response(loop, n_samples)
    n_fft = 2 * n_samples
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((n_runs, taps.shape[0], n_samples))
    spec = np.fft.rfft(v, n_fft, axis=-1) * np.fft.rfft(taps, n_fft, axis=-1)[None]
    return np.fft.irfft(spec.sum(axis=1), n_fft, axis=-1)[:, :n_samples]


def run_peaks(
    loop: ClosedLoop, n_samples: int = RUN_SAMPLES, n_runs: int = 4000, seed: int = 0
) -> np.ndarray:
    """(n_runs,) max_k |e_k| of independent noise-only runs of ``n_samples``, N."""
    return np.max(np.abs(simulate_errors(loop, n_samples, n_runs, seed)), axis=1)


def expected_max_abs(
    loop: ClosedLoop, n_samples: int = RUN_SAMPLES, n_runs: int = 4000, seed: int = 0
) -> tuple[float, float]:
    """E[max_k |e_k|] over a run of ``n_samples`` by Monte Carlo: (mean, standard error), N."""
    peak = run_peaks(loop, n_samples, n_runs, seed)
    return float(np.mean(peak)), float(np.std(peak, ddof=1) / math.sqrt(n_runs))


def iid_expected_max_abs(sigma: float, n_samples: int = RUN_SAMPLES) -> float:
    """E[max of n i.i.d. |N(0, sigma^2)|] = sigma int_0^inf 1 - erf(z / sqrt 2)^n dz
    (trapezoid on a fine grid; the integrand is below 1e-16 beyond z = 12)."""
    z = np.linspace(0.0, 12.0, 24001)
    cdf_abs = np.array([math.erf(t / math.sqrt(2.0)) for t in z])
    integrand = 1.0 - cdf_abs**n_samples
    return float(sigma * np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(z)))


class FloorResult(NamedTuple):
    """The floor at one rig and held force (module docstring).

    Attributes:
        force_n: the held force F0, N.
        rho_n2_per_ma2, disturbance_var_ma2: the chosen weights.
        sigma_e_n: the floor's force-error standard deviation, N.
        sigma_u_ma: its RMS command, mA.
        step_settling_s, step_peak_ma: the regulator's 4 kN step.
        disturbance_settling_s: the estimator's time to find a step of d.
        me_floor_n, me_floor_se_n: E[max |e|] over a 2,000-sample run (Monte Carlo) and
            its standard error, N.
        me_floor_p99_n: the 99th percentile of that maximum over runs, N.
        me_iid_n: the i.i.d. Gaussian reference for the same sigma, N.
        n_states: the reduced model's state count.
    """

    force_n: float
    rho_n2_per_ma2: float
    disturbance_var_ma2: float
    sigma_e_n: float
    sigma_u_ma: float
    step_settling_s: float
    step_peak_ma: float
    disturbance_settling_s: float
    me_floor_n: float
    me_floor_se_n: float
    me_floor_p99_n: float
    me_iid_n: float
    n_states: int


def floor_design(
    params: PlantParams,
    sensors: SensorParams,
    force_n=0.0,
    config: SimConfig = SimConfig(),
    settle_s: float = SETTLING_TIME_S,
) -> tuple[LinearPlant, LqgDesign, ClosedLoop]:
    """The floor's linear model, its LQG design at the chosen weights and its loop."""
    lin = linearise(params, force_n, config)
    var = noise_variances(sensors)
    design = lqg_design(lin, var, *choose_weights(lin, var, settle_s))
    return lin, design, closed_loop(lin, design)


def floor_at(
    params: PlantParams,
    sensors: SensorParams,
    force_n=0.0,
    config: SimConfig = SimConfig(),
    settle_s: float = SETTLING_TIME_S,
    n_runs: int = 4000,
    seed: int = 0,
) -> FloorResult:
    """Linearise, choose the weights, design, and evaluate the floor (module docstring).

    ``n_runs`` Monte-Carlo runs give the implied M_e floor; ``n_runs = 0`` skips them (the
    three ``me_floor`` fields are then nan, ``me_iid_n`` is still given).
    """
    lin, design, loop = floor_design(params, sensors, force_n, config, settle_s)
    var, rho, w = design.noise_var, design.rho_n2_per_ma2, design.disturbance_var_ma2
    nf = noise_floor(loop)
    t_step, u_pk = step_response(lin, design.k)
    peaks = run_peaks(loop, RUN_SAMPLES, n_runs, seed) if n_runs > 0 else np.full(2, np.nan)
    return FloorResult(
        force_n=float(force_n),
        rho_n2_per_ma2=rho,
        disturbance_var_ma2=w,
        sigma_e_n=nf.sigma_e_n,
        sigma_u_ma=nf.sigma_u_ma,
        step_settling_s=t_step,
        step_peak_ma=u_pk,
        disturbance_settling_s=disturbance_settling_s(lin, design.m, var),
        me_floor_n=float(np.mean(peaks)),
        me_floor_se_n=float(np.std(peaks, ddof=1) / math.sqrt(max(n_runs, 1))),
        me_floor_p99_n=float(np.percentile(peaks, 99)),
        me_iid_n=iid_expected_max_abs(nf.sigma_e_n),
        n_states=int(lin.a.shape[0]),
    )


def simulate_nonlinear_hold(
    params: PlantParams,
    lin: LinearPlant,
    design: LqgDesign,
    sensors: SensorParams,
    n_samples: int,
    key: jax.Array,
    config: SimConfig = SimConfig(),
) -> np.ndarray:
    """(n_samples,) force error F - F0 of the LQG loop run on the nonlinear plant.

    The check of the whole chain: the design on the reduced linear model, the edge-mean
    linearisation and the q^2/12 quantiser model, against the simulator's own period step
    and its sensor chain (``sensors.measure``: Gaussian noise, then the real quantiser).
    The loop holds F0 = ``lin.force_n`` from the rest state; the controller acts on the
    deviations from the rest readings; the command is saturated as the rig's is.
    """
    a_a, b_a, c_a, _ = augmented_model(lin, design.noise_var)
    gains = (a_a, b_a, c_a, design.m, np.append(design.k, 1.0), 1.0 / np.sqrt(design.noise_var))
    keys = jax.random.split(key, n_samples)
    err = _hold_loop(params, lin.force_n, *(jnp.asarray(g) for g in gains), sensors, keys, config)
    return np.asarray(err)


@jax.jit
def _hold_loop(params, force_n, a_a, b_a, c_a, m, ka, inv_sigma, sensors, keys, config):
    """The scan of :func:`simulate_nonlinear_hold` (one program for every rig)."""
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, jnp.asarray(force_n, float))
    y0 = plant_mod.outputs(x0, plant)
    m0 = jnp.stack([y0.x_p_m, y0.p1s_pa, y0.p2s_pa])
    u_max = params.valve.u_max_ma
    cfg = dataclasses.replace(config, adjoint="autodiff", checkpoint_period=False)

    def step(carry, k):
        x, est_prior = carry
        y = plant_mod.outputs(x, plant)
        meas = measure(y, k, sensors)
        dev = (jnp.stack([meas.x_p_m, meas.p1s_pa, meas.p2s_pa]) - m0) * inv_sigma
        est = est_prior + m @ (dev - c_a @ est_prior)  # the filtered (current) estimate
        u = jnp.clip(-ka @ est, -u_max, u_max)
        x_next = plant_period_step(x, u, plant, cfg)
        return (x_next, a_a @ est + b_a * u), y.force_n - force_n

    _, err = jax.lax.scan(step, (x0, jnp.zeros(a_a.shape[0], a_a.dtype)), keys)
    return err

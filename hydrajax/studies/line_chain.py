"""The whole plant's small-signal response with modal lines against the exact line.

``modal_chain_response`` linearises the JAX plant (valve + two modal lines + chambers +
piston and load) at rest by automatic differentiation and evaluates
C (jw I - A)^-1 B from the valve command to the piston force.  ``exact_chain_response``
solves the same linear chain frequency by frequency with each line replaced by the exact
(Bessel) transfer matrix of eq. (1), ``physics.line.exact_transfer_eq1``.  The lumped
coefficients (spool, metering edges, chambers, piston) come from the same physics functions
in both, so the difference between the two is the line model alone.

The force response of a spring-loaded cylinder fed by a flow source integrates (F ~ K/s at
low frequency), so the responses are reported as force rate per mA, s H(s): flat at low
frequency, with the line / load resonances on top.  That is where the closed loop lives.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from jax.flatten_util import ravel_pytree

from hydrajax.physics import cylinder as cyl_mod
from hydrajax.physics import line as line_mod
from hydrajax.physics import plant as plant_mod
from hydrajax.physics import valve as valve_mod
from hydrajax.physics.plant import PlantParams

REST_FORCE_N = 2000.0
"""The operating point: model.md §6 equilibrium under this piston force (spool at null)."""


def modal_chain_response(params: PlantParams, freq_hz, force_n: float = REST_FORCE_N):
    """Force rate per mA, s H(s) at s = 2 pi j f, of the JAX plant linearised at rest.

    Args:
        params: the plant (its ``n_modes`` and ``modal_method`` choose the line model).
        freq_hz: frequencies, Hz (1-D).
        force_n: the rest force of the operating point.

    Returns:
        complex numpy array, N/(s mA), one entry per frequency.
    """
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, force_n)
    z0, unravel = ravel_pytree(x0)

    def flat_rhs(z, u):
        return ravel_pytree(plant_mod.rhs(unravel(z), u, plant))[0]

    a = np.asarray(jax.jacfwd(flat_rhs, 0)(z0, 0.0))
    b = np.asarray(jax.jacfwd(flat_rhs, 1)(z0, 0.0))
    c = np.asarray(jax.grad(lambda z: plant_mod.outputs(unravel(z), plant).force_n)(z0))
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    eye = np.eye(a.shape[0])
    # One batched solve over frequencies: (F, n, n) x (n,).
    resp = np.linalg.solve(
        s[:, None, None] * eye - a, np.broadcast_to(b[:, None], (len(s), len(b), 1))
    )
    return s * (resp[..., 0] @ c)


def _lumped_coefficients(params: PlantParams, force_n: float):
    """Jacobians of the spool, metering edges, chambers and piston at the rest point."""
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, force_n)
    cyl, valve = params.cylinder, params.valve
    spool = jax.grad(valve_mod.spool_rhs, (0, 1))(x0.x_v_m, 0.0, valve)
    # At rest the valve ports sit at the chamber pressures (no flow, no line drop).
    edges = jax.jacfwd(lambda v: jnp.stack(valve_mod.valve_flows(v[0], v[1], v[2], valve)))(
        jnp.stack([x0.x_v_m, x0.p1c_pa, x0.p2c_pa])
    )
    chambers = jax.jacfwd(
        lambda v: jnp.stack(
            cyl_mod.chamber_pressure_rates(
                v[0], v[1], v[2], v[3], v[4], v[5], params.fluid.beta_e_pa, cyl
            )
        )
    )(jnp.stack([x0.p1c_pa, x0.p2c_pa, 0.0, 0.0, x0.x_p_m, 0.0]))
    force = jax.grad(lambda v: cyl_mod.piston_force_n(v[0], v[1], cyl))(jnp.stack([1.0, 1.0]))
    accel = jax.grad(lambda v: cyl_mod.piston_acceleration(v[0], v[1], v[2], cyl))(
        jnp.stack([jnp.asarray(force_n, float), x0.x_p_m, 0.0])
    )
    return tuple(np.asarray(x, dtype=float) for x in (spool, edges, chambers, force, accel))


def exact_chain_response(params: PlantParams, freq_hz, force_n: float = REST_FORCE_N):
    """Force rate per mA, s H(s), of the same linear chain with exact (Bessel) lines.

    Unknowns per frequency: x_v, P1s, Q1s, P1c, Q1c, P2s, Q2s, P2c, Q2c, x_p, v_p for a
    1 mA command.  Line A in the eq. (2) causality: [P1s, Q1c] = H2 [P1c, Q1s]; line B:
    [P2s, -Q2c] = H2 [P2c, -Q2s] (model.md §3 signs), with H2 = T H1 T, T = diag(1, -1), the
    eq. (1) matrix seen from the other end.
    """
    spool, edges, chambers, force, accel = _lumped_coefficients(params, force_n)
    const = line_mod.line_constants(params.fluid, params.line)
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    t = np.diag([1.0, -1.0])
    h2 = t @ np.asarray(line_mod.exact_transfer_eq1(s, const)) @ t
    m = np.zeros((len(s), 11, 11), dtype=complex)
    rhs = np.zeros((len(s), 11), dtype=complex)
    m[:, 0, 0] = s - spool[0]  # s x_v = a_v x_v + b_v u
    rhs[:, 0] = spool[1]
    m[:, 1, [2, 0, 1, 5]] = [1.0, -edges[0, 0], -edges[0, 1], -edges[0, 2]]  # Q1s
    m[:, 2, [6, 0, 1, 5]] = [1.0, -edges[1, 0], -edges[1, 1], -edges[1, 2]]  # Q2s
    m[:, 3, 1], m[:, 3, 3], m[:, 3, 2] = 1.0, -h2[:, 0, 0], -h2[:, 0, 1]  # P1s
    m[:, 4, 4], m[:, 4, 3], m[:, 4, 2] = 1.0, -h2[:, 1, 0], -h2[:, 1, 1]  # Q1c
    m[:, 5, 5], m[:, 5, 7], m[:, 5, 6] = 1.0, -h2[:, 0, 0], h2[:, 0, 1]  # P2s
    m[:, 6, 8], m[:, 6, 7], m[:, 6, 6] = -1.0, -h2[:, 1, 0], h2[:, 1, 1]  # -Q2c
    for row, i, own in ((7, 0, 3), (8, 1, 7)):  # s P_ic = d(P_ic')/d(P1c, P2c, Q1c, Q2c, x, v)
        m[:, row, [3, 7, 4, 8, 9, 10]] = -chambers[i]
        m[:, row, own] += s
    m[:, 9, 9], m[:, 9, 10] = s, -1.0  # s x_p = v_p
    # s v_p = a_F (A1 P1c - A2 P2c) + a_x x_p + a_v v_p
    m[:, 10, 10] = s - accel[2]
    m[:, 10, 3], m[:, 10, 7], m[:, 10, 9] = -accel[0] * force[0], -accel[0] * force[1], -accel[1]
    sol = np.linalg.solve(m, rhs[..., None])[..., 0]
    return s * (force[0] * sol[:, 3] + force[1] * sol[:, 7])


def normalised_error(model, exact) -> float:
    """max_f |model - exact| / max_f |exact| (the measure of the line-model checks)."""
    return float(np.max(np.abs(model - exact)) / np.max(np.abs(exact)))


def resonance_peaks_hz(freq_hz, response) -> np.ndarray:
    """Frequencies of the local maxima of |response| (grid points), ascending."""
    g = np.abs(np.asarray(response))
    i = np.where((g[1:-1] > g[:-2]) & (g[1:-1] > g[2:]))[0] + 1
    return np.asarray(freq_hz)[i]

"""Fixed-step explicit Runge-Kutta integration of pytree vector fields (model.md §6).

An integrator turns ``rhs(state, inputs, params) -> state_dot`` into a step.  The control
period is split into an integer number of RK4 substeps with the command held (ZOH), so the
step is exactly aligned with the sampling instants of the controller.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import jax
import jax.numpy as jnp
from jax.flatten_util import ravel_pytree

State = TypeVar("State")
Rhs = Callable[[State, Any, Any], State]


def tree_axpy(a: jnp.ndarray, x: Any, y: Any) -> Any:
    """y + a x over matching pytrees."""
    return jax.tree_util.tree_map(lambda xi, yi: yi + a * xi, x, y)


def rk4_stages(rhs: Rhs, state: State, inputs: Any, params: Any, dt_s: jnp.ndarray):
    """One classical RK4 step and its four stage states: (y, (x1, x2, x3, x4)).

    x1 is ``state``; x2 = x1 + dt/2 k1, x3 = x1 + dt/2 k2, x4 = x1 + dt k3, k_i = rhs(x_i).
    The one definition of the step's arithmetic (``rk4_step`` and the adjoint's forward
    pass use it; under ``jit`` the stages a caller drops cost nothing).
    """
    k1 = rhs(state, inputs, params)
    x2 = tree_axpy(0.5 * dt_s, k1, state)
    k2 = rhs(x2, inputs, params)
    x3 = tree_axpy(0.5 * dt_s, k2, state)
    k3 = rhs(x3, inputs, params)
    x4 = tree_axpy(dt_s, k3, state)
    k4 = rhs(x4, inputs, params)
    y = jax.tree_util.tree_map(
        lambda x, a, b, c, d: x + dt_s / 6.0 * (a + 2.0 * b + 2.0 * c + d), state, k1, k2, k3, k4
    )
    return y, (state, x2, x3, x4)


def rk4_step(rhs: Rhs, state: State, inputs: Any, params: Any, dt_s: jnp.ndarray) -> State:
    """One classical 4th-order Runge-Kutta step with inputs held over the step."""
    return rk4_stages(rhs, state, inputs, params, dt_s)[0]


def hold_period(
    rhs: Rhs,
    state: State,
    inputs: Any,
    params: Any,
    period_s: jnp.ndarray,
    n_substeps: int,
    project: Callable[[State], State] | None = None,
    flatten: bool = False,
) -> State:
    """Integrate over one sampling period with ``inputs`` held, in ``n_substeps`` RK4 steps.

    ``project``, if given, is applied to the state after every substep (a constraint such as
    the cavitation clamp of ``hydrajax.faults``).  ``flatten`` runs the substeps on one
    flat vector of the whole state (``ravel_pytree``): every RK4 stage update is then one
    fused loop instead of one per leaf, which pays when the arrays are short (few
    trajectories: per-kernel overhead dominates) and costs when they are long (the
    concatenations); same arithmetic either way.  ``hydrajax.closed_loop`` picks it by
    batch size (measured in BENCHMARKS.md).
    """
    if n_substeps < 1:
        raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
    dt = period_s / n_substeps
    if not flatten:

        def body(_, x):
            x = rk4_step(rhs, x, inputs, params, dt)
            return x if project is None else project(x)

        return jax.lax.fori_loop(0, n_substeps, body, state)

    flat0, unravel = ravel_pytree(state)

    def flat_rhs(x, u, p):
        return ravel_pytree(rhs(unravel(x), u, p))[0]

    def flat_body(_, x):
        x = rk4_step(flat_rhs, x, inputs, params, dt)
        return x if project is None else ravel_pytree(project(unravel(x)))[0]

    return unravel(jax.lax.fori_loop(0, n_substeps, flat_body, flat0))


def zoh_discretise(
    a: jnp.ndarray,
    b: jnp.ndarray,
    period_s: jnp.ndarray,
    state_scale: jnp.ndarray | None = None,
    input_scale: jnp.ndarray | None = None,
):
    """Exact zero-order-hold discretisation of x' = A x + B u over one period.

    Uses the augmented-matrix exponential expm([[A, B], [0, 0]] T) = [[Phi, Gamma], [0, I]],
    which needs no inverse of A.  Works on batches: a (..., n, n), b (..., n, m).

    Badly scaled systems (a line mixes Pa and m^3/s: entries from 1e-11 to 1e11) overflow
    the scaling-and-squaring of expm.  ``state_scale`` s and ``input_scale`` v balance it:
    the exponential is taken of diag(s) A diag(s)^-1 and diag(s) B diag(v)^-1, and the result
    is transformed back exactly.

    Returns:
        (Phi, Gamma) with x_{k+1} = Phi x_k + Gamma u_k.
    """
    n, m = a.shape[-1], b.shape[-1]
    s = jnp.ones(n, dtype=a.dtype) if state_scale is None else jnp.asarray(state_scale)
    v = jnp.ones(m, dtype=a.dtype) if input_scale is None else jnp.asarray(input_scale)
    s_col, s_row = s[..., :, None], s[..., None, :]
    a_bal = a * s_col / s_row
    b_bal = b * s_col / v[..., None, :]
    batch = a.shape[:-2]
    top = jnp.concatenate([a_bal, b_bal], axis=-1)
    bottom = jnp.zeros(batch + (m, n + m), dtype=top.dtype)
    aug = jnp.concatenate([top, bottom], axis=-2) * period_s
    e = jax.scipy.linalg.expm(aug)
    phi = e[..., :n, :n] / s_col * s_row
    gamma = e[..., :n, n:] / s_col * v[..., None, :]
    return phi, gamma


def foh_discretise(
    a: jnp.ndarray,
    b: jnp.ndarray,
    period_s: jnp.ndarray,
    state_scale: jnp.ndarray | None = None,
    input_scale: jnp.ndarray | None = None,
):
    """Exact first-order-hold (triangle) discretisation of x' = A x + B u.

    For an input that is linear between samples, u(t) = u_{k-1} + (u_k - u_{k-1}) t / T,
    x_k = Phi x_{k-1} + Gamma_prev u_{k-1} + Gamma_now u_k exactly.  From one exponential,
    expm([[A, B, 0], [0, 0, I/T], [0, 0, 0]] T) = [[Phi, G_a, G_b], ...] with
    G_a = int_0^T e^{As} ds B and G_b = int_0^T e^{As} (T - s)/T ds B, the weights are
    Gamma_now = G_b and Gamma_prev = G_a - G_b.  Scaling as in ``zoh_discretise``.

    Returns:
        (Phi, Gamma_prev, Gamma_now).
    """
    n, m = a.shape[-1], b.shape[-1]
    s = jnp.ones(n, dtype=a.dtype) if state_scale is None else jnp.asarray(state_scale)
    v = jnp.ones(m, dtype=a.dtype) if input_scale is None else jnp.asarray(input_scale)
    a_bal = a * s[:, None] / s[None, :]
    b_bal = b * s[:, None] / v[None, :]
    t = jnp.asarray(period_s, dtype=a.dtype)
    zero_nm, zero_mn, zero_mm = jnp.zeros((n, m)), jnp.zeros((m, n)), jnp.zeros((m, m))
    aug = jnp.concatenate(
        [
            jnp.concatenate([a_bal * t, b_bal * t, zero_nm], axis=1),
            jnp.concatenate([zero_mn, zero_mm, jnp.eye(m)], axis=1),
            jnp.concatenate([zero_mn, zero_mm, zero_mm], axis=1),
        ],
        axis=0,
    )
    e = jax.scipy.linalg.expm(aug)
    phi = e[:n, :n] / s[:, None] * s[None, :]
    g_a = e[:n, n : n + m] / s[:, None] * v[None, :]
    g_b = e[:n, n + m :] / s[:, None] * v[None, :]
    return phi, g_a - g_b, g_b

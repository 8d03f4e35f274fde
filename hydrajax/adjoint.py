"""Discrete adjoint of a held-input RK4 period (issue 5: gradients at a few forwards' cost).

Reverse-mode autodiff of ``integrate.hold_period`` transposes every RK4 substep op by op,
leaf by leaf, and reads its stage residuals back from stacked arrays; at the tuning batch
that backward loop compiled to ~6x the kernels of the forward loop (BENCHMARKS.md), and the
kernel count is what sets the time at a handful of trajectories.  Here the period gets a
``jax.custom_vjp`` whose backward pass runs the exact adjoint of each classical RK4 step
backwards through the period, calling a hand-written vector-Jacobian product of the
right-hand side (``plant.rhs_vjp``) at the four stage states.  It is the derivative of the
same discrete steps (discretise-then-differentiate, not an adjoint ODE), so it equals
autodiff to rounding: tests/test_adjoint.py.

The substep states the adjoint needs are either kept by the forward pass (``store_substeps``:
n_substeps states per period, no recomputation) or recomputed from the period's start state
in the backward pass (memory like ``jax.checkpoint`` on the period).

Only the state and the held input take the fast path.  If the parameters or the period are
perturbed too (a sensitivity with respect to a plant parameter), the backward pass falls
back to ``jax.vjp`` of each RK4 step, which covers every argument.  Forward-mode
(``jax.jvp``) is not defined for a ``custom_vjp``; use ``SimConfig(adjoint="autodiff")``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp
from jax.custom_derivatives import SymbolicZero
from jax.flatten_util import ravel_pytree

from hydrajax.integrate import Rhs, rk4_step, tree_axpy

RhsVjp = Callable[[Any, Any, Any, Any], tuple[Any, Any]]
"""``rhs_vjp(state, inputs, params, state_dot_bar) -> (state_bar, inputs_bar)``: the
transpose of the Jacobian of ``rhs`` in (state, inputs) applied to ``state_dot_bar``."""


def _scale(a, x):
    return jax.tree_util.tree_map(lambda xi: a * xi, x)


def _add(*trees):
    return jax.tree_util.tree_map(lambda *xs: sum(xs[1:], xs[0]), *trees)


def rk4_step_vjp(rhs: Rhs, rhs_vjp: RhsVjp, x, u, p, h, y_bar):
    """Adjoint of one RK4 step y = x + h/6 (k1 + 2 k2 + 2 k3 + k4): returns (x_bar, u_bar).

    The stage states x2 = x + h/2 k1, x3 = x + h/2 k2, x4 = x + h k3 are recomputed (three
    right-hand sides), then the stages are transposed last to first: k4 = f(x4) receives
    h/6 y_bar, k3 receives h/3 y_bar plus h times x4's cotangent, and so on.
    """
    k1 = rhs(x, u, p)
    x2 = tree_axpy(0.5 * h, k1, x)
    k2 = rhs(x2, u, p)
    x3 = tree_axpy(0.5 * h, k2, x)
    k3 = rhs(x3, u, p)
    x4 = tree_axpy(h, k3, x)
    x4_bar, u4_bar = rhs_vjp(x4, u, p, _scale(h / 6.0, y_bar))
    x3_bar, u3_bar = rhs_vjp(x3, u, p, tree_axpy(h, x4_bar, _scale(h / 3.0, y_bar)))
    x2_bar, u2_bar = rhs_vjp(x2, u, p, tree_axpy(0.5 * h, x3_bar, _scale(h / 3.0, y_bar)))
    x1_bar, u1_bar = rhs_vjp(x, u, p, tree_axpy(0.5 * h, x2_bar, _scale(h / 6.0, y_bar)))
    return _add(y_bar, x4_bar, x3_bar, x2_bar, x1_bar), _add(u4_bar, u3_bar, u2_bar, u1_bar)


def _substeps(rhs: Rhs, x, u, p, h, n_substeps: int, keep: bool):
    """``n_substeps`` RK4 steps; with ``keep`` also the (stacked) state before each one."""

    def body(x_k, _):
        return rk4_step(rhs, x_k, u, p, h), (x_k if keep else None)

    return jax.lax.scan(body, x, None, length=n_substeps)


@functools.partial(jax.custom_vjp, nondiff_argnums=(0, 1, 6, 7))
def _period(rhs, rhs_vjp, x, u, p, period_s, n_substeps, store_substeps):
    return _substeps(rhs, x, u, p, period_s / n_substeps, n_substeps, keep=False)[0]


def _is_primal(a) -> bool:
    return isinstance(a, jax.custom_derivatives.CustomVJPPrimal)


def _period_fwd(rhs, rhs_vjp, x, u, p, period_s, n_substeps, store_substeps):
    x, u, p, period_s, perturbed = _values(x, u, p, period_s)
    y, xs = _substeps(rhs, x, u, p, period_s / n_substeps, n_substeps, keep=store_substeps)
    # The pytree *structure* of the marker carries the static flag to the backward pass.
    marker = () if perturbed else None
    return y, (x if xs is None else xs, u, p, period_s, marker)


def _values(x, u, p, period_s):
    """Unwrap the primals; report whether params or period carry a tangent."""
    leaves = jax.tree_util.tree_leaves((p, period_s), is_leaf=_is_primal)
    perturbed = any(leaf.perturbed for leaf in leaves)
    x, u, p, period_s = jax.tree_util.tree_map(
        lambda a: a.value, (x, u, p, period_s), is_leaf=_is_primal
    )
    return x, u, p, period_s, perturbed


def _period_bwd(rhs, rhs_vjp, n_substeps, store_substeps, res, y_bar):
    x_or_xs, u, p, period_s, marker = res
    y_bar = jax.tree_util.tree_map(
        lambda g: jnp.zeros(g.aval.shape, g.aval.dtype) if isinstance(g, SymbolicZero) else g,
        y_bar,
        is_leaf=lambda g: isinstance(g, SymbolicZero),
    )
    h = period_s / n_substeps
    if store_substeps:
        xs = x_or_xs
    else:
        _, xs = _substeps(rhs, x_or_xs, u, p, h, n_substeps, keep=True)
    zeros = lambda t: jax.tree_util.tree_map(jnp.zeros_like, t)  # noqa: E731

    if marker is None:  # only state and input are differentiated: the hand-written adjoint

        def back(carry, x_k):
            x_bar, u_bar = carry
            x_bar, du = rk4_step_vjp(rhs, rhs_vjp, x_k, u, p, h, x_bar)
            return (x_bar, _add(u_bar, du)), None

        (x_bar, u_bar), _ = jax.lax.scan(back, (y_bar, zeros(u)), xs, reverse=True)
        return x_bar, u_bar, None, None

    def step(x_k, u_k, p_k, period_k):
        return rk4_step(rhs, x_k, u_k, p_k, period_k / n_substeps)

    def back_all(carry, x_k):
        x_bar, u_bar, p_bar, t_bar = carry
        _, vjp = jax.vjp(step, x_k, u, p, period_s)
        dx, du, dp, dt = vjp(x_bar)
        return (dx, _add(u_bar, du), _add(p_bar, dp), t_bar + dt), None

    carry0 = (y_bar, zeros(u), zeros(p), jnp.zeros_like(period_s))
    (x_bar, u_bar, p_bar, t_bar), _ = jax.lax.scan(back_all, carry0, xs, reverse=True)
    return x_bar, u_bar, p_bar, t_bar


_period.defvjp(_period_fwd, _period_bwd, symbolic_zeros=True)


def hold_period_adjoint(
    rhs: Rhs,
    rhs_vjp: RhsVjp,
    state,
    inputs,
    params,
    period_s,
    n_substeps: int,
    flatten: bool = False,
    store_substeps: bool = True,
):
    """``integrate.hold_period`` (no projection) with the discrete RK4 adjoint as its VJP.

    The forward values are those of ``hold_period`` (same steps, same order).

    Args:
        rhs, rhs_vjp: the vector field and the transpose of its Jacobian (``RhsVjp``).
        state, inputs, params: as for ``hold_period``; ``inputs`` is held over the period.
        period_s: the sampling period, split into ``n_substeps`` RK4 steps.
        flatten: integrate (and adjoin) the state as one flat vector, as in ``hold_period``.
        store_substeps: keep the n_substeps states of the period for the backward pass
            (n_substeps times the memory of one state per period), else recompute them
            there (one more pass over the substeps).
    """
    if n_substeps < 1:
        raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
    period_s = jnp.asarray(period_s)
    if not flatten:
        return _period(rhs, rhs_vjp, state, inputs, params, period_s, n_substeps, store_substeps)
    flat0, unravel = ravel_pytree(state)

    def flat_rhs(x, u, p):
        return ravel_pytree(rhs(unravel(x), u, p))[0]

    def flat_rhs_vjp(x, u, p, x_dot_bar):
        x_bar, u_bar = rhs_vjp(unravel(x), u, p, unravel(x_dot_bar))
        return ravel_pytree(x_bar)[0], u_bar

    flat1 = _period(
        flat_rhs, flat_rhs_vjp, flat0, inputs, params, period_s, n_substeps, store_substeps
    )
    return unravel(flat1)

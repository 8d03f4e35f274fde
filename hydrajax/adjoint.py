"""Discrete adjoint of a held-input RK4 period (gradients at a few forwards' cost).

Reverse-mode autodiff of ``integrate.hold_period`` transposes every RK4 substep op by op,
leaf by leaf, and reads its stage residuals back from stacked arrays; at the tuning batch
that backward loop compiled to ~6x the kernels of the forward loop (BENCHMARKS.md), and the
kernel count is what sets the time at a handful of trajectories.  Here the period gets a
``jax.custom_vjp`` whose backward pass runs the exact adjoint of each classical RK4 step
backwards through the period, calling a hand-written vector-Jacobian product of the
right-hand side (``plant.rhs_vjp_at``) at the four stage states.  It is the derivative of the
same discrete steps (discretise-then-differentiate, not an adjoint ODE), so it equals
autodiff to rounding: tests/test_adjoint.py.

The VJP needs only a *linearisation point* of each stage state (``plant.rhs_point``: the
plant's five scalar states and four line outputs; the modal states enter linearly).  The
points of all 4 n_substeps stages of a period are either kept by the forward pass
(``store_substeps``: no right-hand side is evaluated backwards, and for the 6-mode plant a
period's points are 36 numbers per substep against a state's 29) or recomputed from the
period's start state in the backward pass (memory like ``jax.checkpoint`` on the period).
The difference was measured against keeping only the substep states (three stage
right-hand sides recomputed per substep backwards): BENCHMARKS.md.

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

from hydrajax.integrate import Rhs, rk4_stages, rk4_step, tree_axpy

Point = Callable[[Any], Any]
"""``point(state) -> P``: what the Jacobian of ``rhs`` depends on at ``state`` (for the plant
``plant.rhs_point``: 9 numbers instead of the 5 + 4n of a state)."""

VjpAt = Callable[[Any, Any, Any, Any], tuple[Any, Any]]
"""``vjp_at(point(state), inputs, params, state_dot_bar) -> (state_bar, inputs_bar)``: the
transpose of the Jacobian of ``rhs`` in (state, inputs) applied to ``state_dot_bar``."""


def _scale(a, x):
    return jax.tree_util.tree_map(lambda xi: a * xi, x)


def _add(*trees):
    return jax.tree_util.tree_map(lambda *xs: sum(xs[1:], xs[0]), *trees)


def _stack(trees):
    return jax.tree_util.tree_map(lambda *xs: jnp.stack(xs), *trees)


def _stage(points, i):
    return jax.tree_util.tree_map(lambda a: a[i], points)


def rk4_step_points(rhs: Rhs, point: Point, x, u, p, h):
    """One RK4 step (``integrate.rk4_stages``'s arithmetic) and the linearisation points of
    its four stages, stacked on a new leading axis: (y, points)."""
    y, stages = rk4_stages(rhs, x, u, p, h)
    return y, _stack([point(s) for s in stages])


def rk4_step_vjp(vjp_at: VjpAt, points, u, p, h, y_bar):
    """Adjoint of one RK4 step y = x + h/6 (k1 + 2 k2 + 2 k3 + k4): returns (x_bar, u_bar).

    ``points`` are the stage states' linearisation points (``rk4_step_points``).  The
    stages are transposed last to first: k4 = f(x4) receives h/6 y_bar, k3 receives h/3
    y_bar plus h times x4's cotangent, and so on.
    """
    x4_bar, u4_bar = vjp_at(_stage(points, 3), u, p, _scale(h / 6.0, y_bar))
    x3_bar, u3_bar = vjp_at(_stage(points, 2), u, p, tree_axpy(h, x4_bar, _scale(h / 3.0, y_bar)))
    x2_bar, u2_bar = vjp_at(
        _stage(points, 1), u, p, tree_axpy(0.5 * h, x3_bar, _scale(h / 3.0, y_bar))
    )
    x1_bar, u1_bar = vjp_at(
        _stage(points, 0), u, p, tree_axpy(0.5 * h, x2_bar, _scale(h / 6.0, y_bar))
    )
    return _add(y_bar, x4_bar, x3_bar, x2_bar, x1_bar), _add(u4_bar, u3_bar, u2_bar, u1_bar)


def _substeps(rhs: Rhs, x, u, p, h, n_substeps: int, keep: bool):
    """``n_substeps`` RK4 steps; with ``keep`` also the (stacked) state before each one."""

    def body(x_k, _):
        return rk4_step(rhs, x_k, u, p, h), (x_k if keep else None)

    return jax.lax.scan(body, x, None, length=n_substeps)


def _substep_points(rhs: Rhs, point: Point, x, u, p, h, n_substeps: int):
    """``n_substeps`` RK4 steps and every stage's linearisation point, (n_substeps, 4, ...)."""

    def body(x_k, _):
        return rk4_step_points(rhs, point, x_k, u, p, h)

    return jax.lax.scan(body, x, None, length=n_substeps)


@functools.partial(jax.custom_vjp, nondiff_argnums=(0, 1, 2, 7, 8))
def _period(rhs, point, vjp_at, x, u, p, period_s, n_substeps, store_substeps):
    return _substeps(rhs, x, u, p, period_s / n_substeps, n_substeps, keep=False)[0]


def _is_primal(a) -> bool:
    return isinstance(a, jax.custom_derivatives.CustomVJPPrimal)


def _period_fwd(rhs, point, vjp_at, x, u, p, period_s, n_substeps, store_substeps):
    x, u, p, period_s, perturbed = _values(x, u, p, period_s)
    h = period_s / n_substeps
    if perturbed:  # the jax.vjp fallback needs the substep states
        y, kept = _substeps(rhs, x, u, p, h, n_substeps, keep=store_substeps)
    elif store_substeps:
        y, kept = _substep_points(rhs, point, x, u, p, h, n_substeps)
    else:
        y, kept = _substeps(rhs, x, u, p, h, n_substeps, keep=False)
    # The pytree *structure* of the marker carries the static flag to the backward pass.
    marker = () if perturbed else None
    return y, (x if kept is None else kept, u, p, period_s, marker)


def _values(x, u, p, period_s):
    """Unwrap the primals; report whether params or period carry a tangent."""
    leaves = jax.tree_util.tree_leaves((p, period_s), is_leaf=_is_primal)
    perturbed = any(leaf.perturbed for leaf in leaves)
    x, u, p, period_s = jax.tree_util.tree_map(
        lambda a: a.value, (x, u, p, period_s), is_leaf=_is_primal
    )
    return x, u, p, period_s, perturbed


def _period_bwd(rhs, point, vjp_at, n_substeps, store_substeps, res, y_bar):
    kept, u, p, period_s, marker = res
    y_bar = jax.tree_util.tree_map(
        lambda g: jnp.zeros(g.aval.shape, g.aval.dtype) if isinstance(g, SymbolicZero) else g,
        y_bar,
        is_leaf=lambda g: isinstance(g, SymbolicZero),
    )
    h = period_s / n_substeps
    zeros = lambda t: jax.tree_util.tree_map(jnp.zeros_like, t)  # noqa: E731

    if marker is None:  # only state and input are differentiated: the hand-written adjoint
        if store_substeps:
            points = kept
        else:
            _, points = _substep_points(rhs, point, kept, u, p, h, n_substeps)

        def back(carry, points_k):
            x_bar, u_bar = carry
            x_bar, du = rk4_step_vjp(vjp_at, points_k, u, p, h, x_bar)
            return (x_bar, _add(u_bar, du)), None

        (x_bar, u_bar), _ = jax.lax.scan(back, (y_bar, zeros(u)), points, reverse=True)
        return x_bar, u_bar, None, None

    if store_substeps:
        xs = kept
    else:
        _, xs = _substeps(rhs, kept, u, p, h, n_substeps, keep=True)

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
    point: Point,
    vjp_at: VjpAt,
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
        rhs: the vector field.
        point, vjp_at: the transpose of its Jacobian, as a function of a linearisation
            point of the state (``Point``, ``VjpAt``).
        state, inputs, params: as for ``hold_period``; ``inputs`` is held over the period.
        period_s: the sampling period, split into ``n_substeps`` RK4 steps.
        flatten: integrate (and adjoin) the state as one flat vector, as in ``hold_period``.
        store_substeps: keep the linearisation points of the period's 4 n_substeps RK4
            stages for the backward pass, else recompute them there from the period's
            start state (one more pass over the substeps).
    """
    if n_substeps < 1:
        raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
    period_s = jnp.asarray(period_s)
    if not flatten:
        return _period(
            rhs, point, vjp_at, state, inputs, params, period_s, n_substeps, store_substeps
        )
    flat0, unravel = ravel_pytree(state)
    unravel_point = ravel_pytree(point(state))[1]  # only its structure is used (traced: DCE)

    def flat_rhs(x, u, p):
        return ravel_pytree(rhs(unravel(x), u, p))[0]

    def flat_point(x):
        return ravel_pytree(point(unravel(x)))[0]

    def flat_vjp_at(flat_p, u, p, x_dot_bar):
        x_bar, u_bar = vjp_at(unravel_point(flat_p), u, p, unravel(x_dot_bar))
        return ravel_pytree(x_bar)[0], u_bar

    flat1 = _period(
        flat_rhs,
        flat_point,
        flat_vjp_at,
        flat0,
        inputs,
        params,
        period_s,
        n_substeps,
        store_substeps,
    )
    return unravel(flat1)

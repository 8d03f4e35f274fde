"""Tuning loss over a batch of depths x references, in one ``vmap``.

Per trajectory (reference r, depth d) the raw term is the normalised ISE of the *true*
force error (load cell, not the estimate the controller sees),

    term_rd = mean_k (F_k - r_k)^2 / A^2
              + w_s mean_k [t_k - t_edge(k) >= T_s] (F_k - r_k)^2 / A^2   (settled error)
              + w_u mean_k (u_k / u_max)^2                   (control effort, optional)
              + w_o (max_k(sign(r_k) F_k) - A)_+^2 / A^2     (overshoot, optional)

t_edge(k) is the time of the last reference jump (|r_k - r_(k-1)| > A/10, and the step from
rest at t = 0): the *settled* term counts the error only once T_s has passed since a square
edge (always, for the sine, where it is just w_s x the ISE and cancels in the
normalisation).  It is what the plain ISE misses: a square run's ISE is dominated by the
unavoidable step itself, so a faster step bought with a sustained oscillation still lowers
it (measured: with w_s = 10 the tuner kept a +-100 N limit cycle at 0 m).  With the
default w_s = 100 the settled term of the baseline preset is as large as its ISE (0.3 to
1.8 times at 0 to 11,000 m): step and settling count about equally.

Each term is divided by its value at the *start* parameters (``scales``) so that 1.0 means
"as good as the start": the square wave's ISE (dominated by the step) is ~1e4 times the
sine's, and without this the sine would not count.  The references of one depth combine by
a weighted geometric mean, l_d = exp(sum_r w_r log(term_rd / scale_rd) / sum_r w_r), so
halving either error counts the same.  Depths reduce by

* ``mean``:  L = mean_d l_d;
* ``worst``: L = (mean_d l_d^(1/T))^T, the soft maximum T logsumexp(log l_d / T) (minus
  log D) on the log-loss: scale-free, between the mean (T = 1) and the max (T -> 0).

The optimiser minimises J = log L (its gradient is scale-free, like the loss).

Divergence: a trajectory with any non-finite leaf or |F| > ``divergence_force_n`` gets the
finite penalty term (F_div / A)^2 (as if the force sat at the threshold) and is counted.
Its error is masked *before* squaring (double ``where``) and a per-trajectory gradient
guard zeroes its parameter cotangent when that is non-finite (NaN states inside the scan
give 0 * NaN in the backward pass, which no ``where`` after the scan can catch).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import (
    LoopStart,
    Trajectory,
    prepare_batch,
    run_from_start,
    simulate_closed_loop_batch,
)
from hydrajax.control.controller import ControllerParams
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.references import AMPLITUDE_N, Reference, make_reference
from hydrajax.simulate import SimConfig
from hydrajax.tune.params import ParamSpec, from_unconstrained

REDUCTIONS: tuple[str, ...] = ("mean", "worst")
_LOG_FLOOR = 1e-300  # keeps log(l_d) finite if a term were exactly 0


@dataclasses.dataclass(frozen=True)
class LossSettings:
    """Static loss configuration (hashable: a static ``jit`` argument).

    Attributes:
        reduction: "mean" or "worst" over depths.
        temperature: T of the soft worst case, on the log-loss (0.1: a depth 10 % worse
            than the others already carries most of the weight).
        reference_weights: weight of each reference in the per-depth geometric mean.
        settle_weight: w_s of the settled-error term.
        settle_time_s: T_s, time after a reference jump from which the error counts as
            settled.
        effort_weight: w_u of the control-effort term.
        overshoot_weight: w_o of the overshoot term.
        divergence_force_n: |F| above which a run counts as diverged, N.
        amplitude_n: reference amplitude A, N.
        devices: local devices the R x D runs are sharded over (execution only: the
            loss and gradient are the same to rounding; ``tune --devices``).
    """

    reduction: str = "worst"
    temperature: float = 0.1
    reference_weights: tuple[float, ...] = (1.0, 1.0)
    settle_weight: float = 100.0
    settle_time_s: float = 0.5
    effort_weight: float = 0.0
    overshoot_weight: float = 0.0
    divergence_force_n: float = 1e6
    amplitude_n: float = AMPLITUDE_N
    devices: int = 1

    def __post_init__(self):
        if self.reduction not in REDUCTIONS:
            raise ValueError(f"unknown reduction {self.reduction!r}; choose one of {REDUCTIONS}")
        if not self.temperature > 0:
            raise ValueError(f"temperature must be > 0, got {self.temperature}")

    @property
    def penalty(self) -> float:
        """Raw term given to a diverged trajectory."""
        return (self.divergence_force_n / self.amplitude_n) ** 2


class Batch(NamedTuple):
    """Everything one loss evaluation runs (a pytree: pass it through ``jit``).

    Attributes:
        depths_m: (D,) working depths.
        plants: PlantParams with (D,) leaves (``jax.vmap(plant_params_at_depth)``).
        refs: Reference with (R, K) leaves, the references stacked.
        sim: sampling and integration settings of every run.
    """

    depths_m: jnp.ndarray
    plants: PlantParams
    refs: Reference
    sim: SimConfig = SimConfig()


class LossAux(NamedTuple):
    """Diagnostics of one evaluation.

    Attributes:
        loss: L = exp(J) (1.0 = the start parameters).
        terms: (R, D) raw terms (before normalisation).
        per_depth: (D,) normalised per-depth losses l_d.
        diverged: (R, D) bool, the runs that diverged.
        n_diverged: their count.
    """

    loss: jnp.ndarray
    terms: jnp.ndarray
    per_depth: jnp.ndarray
    diverged: jnp.ndarray
    n_diverged: jnp.ndarray


def make_batch(
    depths_m: Sequence[float],
    references: Sequence[str],
    horizon_s: float,
    ts_s: float = 0.01,
    sim: SimConfig | None = None,
    rig: Any = None,
) -> Batch:
    """Plants at ``depths_m`` and the named references sampled over ``horizon_s``.

    ``sim``: integration settings (default: ``SimConfig(ts_s=ts_s)``).  ``rig``: a rig
    file's ``hydrajax.rig.Rig``: its plants and its sampling period; None:
    the paper's rig.
    """
    depths = jnp.asarray([float(d) for d in depths_m])
    if rig is None or rig.is_paper():
        plants = jax.vmap(plant_params_at_depth)(depths)
    else:
        plants = jax.vmap(rig.plant_params)(depths)
    if rig is not None:
        ts_s = float(rig.ts_s)
    refs = [make_reference(name, horizon_s, ts_s) for name in references]
    stacked = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *refs)
    sim = SimConfig(ts_s=ts_s) if sim is None else sim
    return Batch(depths_m=depths, plants=plants, refs=stacked, sim=sim)


# --- gradient guard -------------------------------------------------------------------


@jax.custom_vjp
def gradient_guard(tree):
    """Identity; in reverse mode a cotangent with any non-finite entry becomes 0."""
    return tree


def _gradient_guard_fwd(tree):
    return tree, None


def _gradient_guard_bwd(_, ct):
    leaves = jax.tree_util.tree_leaves(ct)
    ok = jnp.all(jnp.stack([jnp.all(jnp.isfinite(c)) for c in leaves]))
    return (jax.tree_util.tree_map(lambda c: jnp.where(ok, c, jnp.zeros_like(c)), ct),)


gradient_guard.defvjp(_gradient_guard_fwd, _gradient_guard_bwd)


# --- simulation and terms -------------------------------------------------------------


@jax.jit
def _flat_runs(params: ControllerParams, batch: Batch, key: jax.Array):
    """Plants, guarded parameter copies, references and keys of the R*D runs, flat.

    Flat order r * D + d, the order of the (R, D) result.  Each run gets its own copy of
    the parameters so that the gradient guard acts per trajectory.
    """
    n_ref, n_dep = batch.refs.force_n.shape[0], batch.depths_m.shape[0]
    b = n_ref * n_dep
    plants = jax.tree_util.tree_map(
        lambda x: jnp.tile(x, (n_ref,) + (1,) * (x.ndim - 1)), batch.plants
    )
    refs = jax.tree_util.tree_map(lambda x: jnp.repeat(x, n_dep, axis=0), batch.refs)
    ctrl = jax.vmap(gradient_guard)(broadcast_batch(params, b))
    return plants, ctrl, refs, jax.random.split(key, b)


def _by_reference_and_depth(traj: Trajectory, batch: Batch) -> Trajectory:
    """(R*D, K) leaves -> (R, D, K)."""
    shape = (batch.refs.force_n.shape[0], batch.depths_m.shape[0])
    return jax.tree_util.tree_map(lambda x: x.reshape(shape + x.shape[1:]), traj)


def simulate_batch(params: ControllerParams, batch: Batch, key: jax.Array, devices: int = 1):
    """All references x depths as one flat batch of R*D closed loops; leaves (R, D, K).

    The R*D runs go through ``simulate_closed_loop_batch`` (batch-last plant, one
    ``vmap``-ed controller), optionally sharded over ``devices`` local devices.
    """
    plants, ctrl, refs, keys = _flat_runs(params, batch, key)
    traj = simulate_closed_loop_batch(
        plants, ctrl, refs, config=batch.sim, keys=keys, devices=devices
    )
    return _by_reference_and_depth(traj, batch)


def trajectory_ok(traj: Trajectory, settings: LossSettings) -> jnp.ndarray:
    """True where a trajectory stayed finite and below the force threshold; (...,) of (..., K)."""
    floats = [leaf for leaf in traj if jnp.issubdtype(leaf.dtype, jnp.floating)]
    finite = jnp.stack([jnp.all(jnp.isfinite(leaf), axis=-1) for leaf in floats])
    ok = jnp.all(finite, axis=0) & jnp.all(traj.finite, axis=-1)
    force = jnp.where(jnp.isfinite(traj.force_n), traj.force_n, jnp.inf)
    return ok & jnp.all(jnp.abs(force) <= settings.divergence_force_n, axis=-1)


def settled_mask(ref_n: jnp.ndarray, t_s: jnp.ndarray, settings: LossSettings) -> jnp.ndarray:
    """True where T_s has passed since the last reference jump; shape of ``ref_n`` (..., K).

    Depends on the reference only (no gradient flows through it).
    """
    a = settings.amplitude_n
    prev = jnp.concatenate([jnp.zeros_like(ref_n[..., :1]), ref_n[..., :-1]], axis=-1)
    jump = jnp.abs(ref_n - prev) > 0.1 * a  # the sine moves ~13 N per sample, edges 4-8 kN
    jump_t = jnp.where(jump, t_s, -jnp.inf)
    last = jax.lax.cummax(jump_t, axis=jump_t.ndim - 1)
    return t_s - last >= settings.settle_time_s - 1e-9


def raw_terms(
    traj: Trajectory, u_max_ma: jnp.ndarray, settings: LossSettings, n_samples: int | None = None
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Raw terms and divergence flags of trajectories with leaves (..., K).

    Args:
        traj: trajectories.
        u_max_ma: command limit, broadcastable to the leading shape.
        settings: loss settings.
        n_samples: use only the first ``n_samples`` samples (the loss of a shorter
            horizon, from a longer run: the closed loop is causal).

    Returns:
        (terms, diverged), each of the leading shape.
    """
    if n_samples is not None:
        traj = jax.tree_util.tree_map(lambda x: x[..., :n_samples], traj)
    ok = trajectory_ok(traj, settings)
    a = settings.amplitude_n
    okk = ok[..., None]
    # Double where: the diverged run's samples are replaced *before* any arithmetic.
    force = jnp.where(okk, traj.force_n, 0.0)
    ref = jnp.where(okk, traj.force_ref_n, 0.0)
    sq_err = ((force - ref) / a) ** 2
    term = jnp.mean(sq_err, axis=-1)
    if settle_weight := settings.settle_weight:
        settled = settled_mask(traj.force_ref_n, traj.t_s, settings)
        term = term + settle_weight * jnp.mean(jnp.where(settled, sq_err, 0.0), axis=-1)
    if settings.effort_weight:
        u = jnp.where(okk, traj.u_ma, 0.0) / jnp.asarray(u_max_ma)[..., None]
        term = term + settings.effort_weight * jnp.mean(u**2, axis=-1)
    if settings.overshoot_weight:
        over = jnp.max(jnp.sign(ref) * force, axis=-1) - a
        term = term + settings.overshoot_weight * (jnp.maximum(over, 0.0) / a) ** 2
    return jnp.where(ok, term, settings.penalty), ~ok


def reduce_terms(
    terms: jnp.ndarray, scales: jnp.ndarray, settings: LossSettings
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """J = log L and the per-depth losses l_d from (R, D) raw terms and their scales."""
    w = jnp.asarray(settings.reference_weights, dtype=terms.dtype)
    if w.shape[0] != terms.shape[0]:
        raise ValueError(f"{w.shape[0]} reference weights for {terms.shape[0]} references")
    log_norm = jnp.log(jnp.maximum(terms / scales, _LOG_FLOOR))
    log_l = jnp.sum(w[:, None] * log_norm, axis=0) / jnp.sum(w)  # (D,) geometric mean
    if settings.reduction == "mean":
        j = jax.nn.logsumexp(log_l) - jnp.log(log_l.shape[0])
    else:
        t = settings.temperature
        j = t * (jax.nn.logsumexp(log_l / t) - jnp.log(log_l.shape[0]))
    return j, jnp.exp(log_l)


def objective(
    vector: jnp.ndarray,
    base: ControllerParams,
    batch: Batch,
    scales: jnp.ndarray,
    key: jax.Array,
    spec: ParamSpec,
    settings: LossSettings,
) -> tuple[jnp.ndarray, LossAux]:
    """J(vector) = log L and its diagnostics (unjitted; see :func:`loss_and_grad`)."""
    params = from_unconstrained(vector, spec, base)
    traj = simulate_batch(params, batch, key, settings.devices)
    return _objective_of(traj, batch, scales, settings)


def _objective_of(
    traj: Trajectory, batch: Batch, scales: jnp.ndarray, settings: LossSettings
) -> tuple[jnp.ndarray, LossAux]:
    """J and its diagnostics from the (R, D, K) trajectories."""
    terms, diverged = _batch_terms(traj, batch, settings)
    j, per_depth = reduce_terms(terms, scales, settings)
    return j, LossAux(jnp.exp(j), terms, per_depth, diverged, jnp.sum(diverged))


def canonical(tree):
    """Every leaf as a concrete, strongly typed array (outside ``jit`` only).

    Gain files and presets hold weakly typed 0-d arrays, vectors mapped back hold strong
    ones: passing both kinds to one jitted function would compile it twice.
    """
    return jax.tree_util.tree_map(lambda x: jnp.asarray(np.asarray(x)), tree)


def loss_and_grad(
    vector: jnp.ndarray,
    base: ControllerParams,
    batch: Batch,
    scales: jnp.ndarray,
    key: jax.Array,
    *,
    spec: ParamSpec,
    settings: LossSettings,
) -> tuple[tuple[jnp.ndarray, LossAux], jnp.ndarray]:
    """Value and gradient of J over the whole batch (three compiled programs).

    The same derivative as ``jax.value_and_grad(objective)`` (tested), split where the
    batch is sharded (``hydrajax.closed_loop`` docstring): (1) the start of every run and
    the pullback of its controller state, on one device; (2) the time loops, sharded over
    ``settings.devices``, and J with its cotangents for the start and the parameter copies;
    (3) the pullback to the parameter vector.  Results are then the same to the bit for
    any device count.

    Args:
        vector: (spec.size,) unconstrained parameters.
        base: start parameters (frozen values, options).
        batch: depths x references (the horizon is the references' length K; a new K
            compiles once).
        scales: (R, D) raw terms of the start parameters on this horizon.
        key: PRNG key (sensor noise, if the plant's sensors had any).
        spec: vector layout (static).
        settings: loss settings (static).

    Returns:
        ((J, aux), dJ/dvector).
    """
    start, ctrl, refs, pullback = _start_and_pullback(
        canonical(vector), canonical(base), batch, key, spec=spec
    )
    (j, aux), cotangents = _loss_and_cotangents(
        start, ctrl, refs, batch, canonical(scales), settings=settings
    )
    return (j, aux), _pull_back(pullback, cotangents)


def loss_and_grad_programs(
    vector: jnp.ndarray,
    base: ControllerParams,
    batch: Batch,
    scales: jnp.ndarray,
    key: jax.Array,
    *,
    spec: ParamSpec,
    settings: LossSettings,
) -> tuple[jax.stages.Lowered, ...]:
    """The three programs of :func:`loss_and_grad`, lowered for these arguments.

    For measurements (compile time, XLA memory analysis of each program); the first two
    are run once to get the arguments of the later ones.  Same arguments as
    :func:`loss_and_grad`.
    """
    vector, base, scales = canonical(vector), canonical(base), canonical(scales)
    start, ctrl, refs, pullback = _start_and_pullback(vector, base, batch, key, spec=spec)
    _, cotangents = _loss_and_cotangents(start, ctrl, refs, batch, scales, settings=settings)
    return (
        _start_and_pullback.lower(vector, base, batch, key, spec=spec),
        _loss_and_cotangents.lower(start, ctrl, refs, batch, scales, settings=settings),
        _pull_back.lower(pullback, cotangents),
    )


@functools.partial(jax.jit, static_argnames=("spec",))
def _start_and_pullback(
    vector: jnp.ndarray, base: ControllerParams, batch: Batch, key: jax.Array, *, spec: ParamSpec
):
    """Stage 1 of ``loss_and_grad``: the runs' start and the VJP of its parameter part."""

    def start_of(v):
        plants, ctrl, refs, keys = _flat_runs(from_unconstrained(v, spec, base), batch, key)
        start = prepare_batch(plants, ctrl, refs, keys, config=batch.sim)
        # Only the controller state depends on the parameters (``LoopStart``): the plant,
        # its rest state and the controller's model depend on depth alone.  Leaving them
        # out of the pullback also keeps the plant adjoint on its fast path
        # (``hydrajax.adjoint``: a plant-parameter tangent switches to autodiff).
        return (start.c0, ctrl), (start, refs)

    (_, ctrl), pullback, (start, refs) = jax.vjp(start_of, vector, has_aux=True)
    return start, ctrl, refs, pullback


@functools.partial(jax.jit, static_argnames=("settings",))
def _loss_and_cotangents(
    start: LoopStart,
    ctrl: ControllerParams,
    refs: Reference,
    batch: Batch,
    scales: jnp.ndarray,
    *,
    settings: LossSettings,
):
    """Stage 2: the sharded time loops, J, and dJ/d(controller start, parameter copies)."""

    def loss(c0, ctrl_copies):
        traj = run_from_start(
            start._replace(c0=c0), ctrl_copies, refs, batch.sim, devices=settings.devices
        )
        return _objective_of(_by_reference_and_depth(traj, batch), batch, scales, settings)

    j, pullback, aux = jax.vjp(loss, start.c0, ctrl, has_aux=True)
    return (j, aux), pullback(jnp.ones_like(j))


@jax.jit
def _pull_back(pullback, cotangents):
    """Stage 3: dJ/dvector from stage 2's cotangents."""
    return pullback(cotangents)[0]


def evaluate(
    params: ControllerParams, batch: Batch, key: jax.Array, *, settings: LossSettings
) -> tuple[jnp.ndarray, jnp.ndarray, Trajectory]:
    """Forward run of the batch: raw terms (R, D), divergence flags, trajectories.

    Compiled programs as ``simulate_closed_loop_batch`` (the same for any device count).
    """
    traj = simulate_batch(canonical(params), batch, key, settings.devices)
    terms, diverged = _terms(traj, batch, settings)
    return terms, diverged, traj


def _batch_terms(
    traj: Trajectory, batch: Batch, settings: LossSettings
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Raw terms and divergence flags of the batch's (R, D, K) trajectories."""
    return raw_terms(traj, batch.plants.valve.u_max_ma[None, :], settings)


_terms = jax.jit(_batch_terms, static_argnames=("settings",))

"""Open-loop simulation: a sampled valve command in, sampled plant outputs out (model.md §6-7).

The time loop is a ``jax.lax.scan`` over control periods (outer) with RK4 substeps inside
(``integrate.hold_period``).  Outputs are taken at the sampling instants t_k = k Ts, before
command u[k] acts, which is what a controller sampling at t_k would see.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass, static_field
from hydrajax.adjoint import hold_period_adjoint
from hydrajax.faults import FaultScenario, faulty_period_step
from hydrajax.integrate import hold_period, rk4_step
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import PlantOutputs, PlantParams, PlantState
from hydrajax.sharding import check_devices, map_in_blocks, map_over_devices

DEFAULT_SUBSTEPS = 40
"""RK4 substeps per 10 ms period (0.25 ms).  Chosen by ``experiments/substep_study.py``:
the force stays within 1e-4 * 4000 N of a 4x finer run over 20 s at all three depths."""

FLAT_STATE_MAX_BLOCK = 1
"""Blocks of at most this many trajectories integrate the plant state as one flat vector
(``integrate.hold_period(flatten=True)``), larger ones leaf by leaf.  It was 16 while XLA
ran every fused operation as its own kernel (flat = fewer, larger kernels; B = 6 tuning
loss value-and-grad 2.6 s flat vs 3.6 s leaves).  With the CLI's loop options
(``hydrajax.xla_flags``: each loop one function) leaves win from B = 3, measured in one
process, interleaved, 2 s forward EFABC: B = 1: flat 6.7 ms vs leaves 8.6 ms; B = 3:
19.1 vs 12.2 ms; B = 16: 70 vs 32 ms; the B = 6 nominal loss value-and-grad 0.56-0.85 s
flat vs 0.45-0.51 s leaves (BENCHMARKS.md "Layout" has the bench's own run)."""

OPEN_LOOP_CHUNK = 128
"""Trajectories per batch-last block of :func:`simulate_open_loop_batch` (as the closed
loop's ``DEFAULT_CHUNK``)."""

REFERENCE_SUBSTEPS = 160
"""Substeps of the "reference" accuracy setting (force within 1e-6 * 4000 N of 4x finer)."""


STATE_LAYOUTS: tuple[str, ...] = ("auto", "leaves", "flat")

ADJOINTS: tuple[str, ...] = ("auto", "stored", "recompute", "autodiff")
PLANT_PRECISIONS: tuple[str, ...] = ("default", "float32")

MAX_COMMAND_DELAY_SAMPLES = 4
"""``SimConfig.command_delay_s`` may be at most this many sampling periods (40 ms at 0.01 s):
a computation delay beyond a few samples is a different rig, not a slow computer."""

ADJOINT_STORE_BUDGET_BYTES = 512 * 2**20
"""``adjoint="auto"`` keeps the RK4 stages' linearisation points (``plant.RhsPoint``: 4 x 9
numbers per substep and trajectory) for the backward pass while they take at most this much
(the robust main job, 60 runs x 4 s windows: 276 MB; the nominal tuning loss, 6 runs x 20
s: 138 MB), and recomputes them beyond (e.g. 128 runs x 20 s would need 2.9 GB).  The
budget counts the whole batch of ``simulate_closed_loop_batch`` (all devices together, so
that the choice, and with it the gradient's last bits, does not depend on the device
count), but only one trajectory under a user's ``vmap`` of ``simulate_closed_loop``:
choose "recompute" for a large vmapped batch."""


@pytree_dataclass
class SimConfig:
    """Sampling and integration settings.

    Attributes:
        ts_s: sampling (control) period Ts, s.  The rig's xPC runs at 0.01 s.
        n_substeps: RK4 substeps per period (static: it sets the loop length).
        adjoint: how reverse mode differentiates the plant's RK4 substeps (static; the
            same derivative to rounding, tests/test_adjoint.py): "stored" and "recompute"
            run the hand-written discrete adjoint of the RK4 steps
            (``hydrajax.adjoint``) with the RK4 stages' linearisation points
            (``plant.RhsPoint``) kept by the forward pass or recomputed per period in the
            backward pass; "autodiff" lets JAX transpose the
            substeps (needed for forward mode, ``jax.jvp``); "auto" is "stored" within
            ``ADJOINT_STORE_BUDGET_BYTES``, else "recompute".  Measured: BENCHMARKS.md.
        checkpoint_period: with ``adjoint="autodiff"`` (and for fault scenarios, which
            always use it), keep the plant state once per sample and recompute that
            period's substeps in the backward pass (``jax.checkpoint``) instead of
            storing every substep's stages (static; same results either way).
        state_layout: how the closed loop's RK4 substeps hold a block of plant states
            (static): "leaves" (one batch-last array per state variable), "flat" (one
            vector of all of them, ``integrate.hold_period(flatten=True)``) or "auto"
            (flat for blocks of at most ``FLAT_STATE_MAX_BLOCK`` trajectories).
            Same arithmetic; the speed differs (BENCHMARKS.md).
        plant_precision: the closed loop's plant arithmetic (static): "default" (JAX's
            default float, float64 where x64 is on) or "float32" (the RK4 substeps, where
            nearly all the time goes, in float32; the controller, the sensors and the
            trajectory stay in the default float: "float32 forward with
            float64 where it matters").  Measured at batch 64, 2 s sine, 0-11,000 m: the
            force within 0.12 N of float64's (the 40-substep discretisation error is
            0.10-0.15 N, the budget 0.4 N) and the forward about 2x faster
            (``experiments/plant_float32.py``).  Fault scenarios refuse it; the open-loop
            API ignores it.
        command_delay_s: computation delay d, s (static; 0 to ``MAX_COMMAND_DELAY_SAMPLES``
            periods).  The command computed from the samples at t_k acts on the valve from
            t_k + d; until then the previous one holds (commands queue).  With d = m Ts +
            delta, 0 <= delta < Ts, the plant over [t_k, t_k+1) sees u_{k-m-1} for its
            first delta and u_{k-m} for the rest; before the first command arrives the
            valve holds the rest command 0.  The switch lands exactly at delta: the
            substep that contains it is split into two RK4 steps there
            (``switched_period_step``).  0 (default) is the loop without delay, the same
            program and the same numbers to the bit.  The trajectory's ``u_ma`` stays the
            command as computed at t_k.  Closed loop only; fault scenarios refuse a delay.
    """

    ts_s: float = 0.01
    n_substeps: int = static_field(default=DEFAULT_SUBSTEPS)
    checkpoint_period: bool = static_field(default=True)
    state_layout: str = static_field(default="auto")
    adjoint: str = static_field(default="auto")
    plant_precision: str = static_field(default="default")
    command_delay_s: float = static_field(default=0.0)

    def __post_init__(self):
        check_command_delay(self.command_delay_s, self.ts_s)
        if self.plant_precision not in PLANT_PRECISIONS:
            raise ValueError(
                f"unknown plant_precision {self.plant_precision!r}; choose one of "
                f"{PLANT_PRECISIONS}"
            )
        if self.adjoint not in ADJOINTS:
            raise ValueError(f"unknown adjoint {self.adjoint!r}; choose one of {ADJOINTS}")
        if self.state_layout not in STATE_LAYOUTS:
            raise ValueError(
                f"unknown state_layout {self.state_layout!r}; choose one of {STATE_LAYOUTS}"
            )


def check_command_delay(delay_s, ts_s) -> None:
    """Raise ValueError unless 0 <= ``delay_s`` <= ``MAX_COMMAND_DELAY_SAMPLES`` x ``ts_s``.

    The upper bound is checked where ``ts_s`` is a concrete number: a ``SimConfig`` rebuilt
    inside ``jit`` holds a traced period, and one rebuilt by ``jit(...).lower`` or
    ``eval_shape`` holds a placeholder (an ``ArgInfo`` or a shape); it was checked when it
    was made.
    """
    if isinstance(delay_s, bool) or not isinstance(delay_s, int | float):
        raise ValueError(f"command_delay_s must be a number of seconds, got {delay_s!r}")
    if not math.isfinite(delay_s) or delay_s < 0.0:
        raise ValueError(f"command_delay_s must be a finite number >= 0 s, got {delay_s!r}")
    if isinstance(ts_s, jax.core.Tracer):
        return
    try:
        float(ts_s)
    except TypeError:  # a placeholder leaf, not a number (docstring)
        return
    limit_s = MAX_COMMAND_DELAY_SAMPLES * float(ts_s)
    if delay_s > limit_s * (1.0 + 1e-12):
        raise ValueError(
            f"command_delay_s = {delay_s:g} s exceeds {MAX_COMMAND_DELAY_SAMPLES} sampling "
            f"periods ({limit_s:g} s at Ts = {float(ts_s):g} s)"
        )


def delay_split(delay_s: float, ts_s) -> tuple[jnp.ndarray, jnp.ndarray]:
    """(m, delta): the delay as whole periods m (int) and the rest 0 <= delta < Ts, s.

    A delay within 1e-9 of a whole number of periods counts as that number (0.03 / 0.01 is
    2.9999999999999996 in floating point); ``switched_period_step`` snaps delta the same
    way to the substep grid.
    """
    ratio = delay_s / ts_s
    m = jnp.floor(ratio + 1e-9)
    m = jnp.clip(m, 0, MAX_COMMAND_DELAY_SAMPLES).astype(jnp.int32)
    return m, jnp.maximum(delay_s - m * ts_s, 0.0)


def switched_period_step(
    state: PlantState,
    u_old_ma: jnp.ndarray,
    u_new_ma: jnp.ndarray,
    switch_s: jnp.ndarray,
    plant: plant_mod.Plant,
    config: SimConfig,
) -> PlantState:
    """One period with ``u_old_ma`` held over [0, switch_s) and ``u_new_ma`` over the rest.

    The period's ``n_substeps`` RK4 substeps of h = Ts / n each take the command that holds
    over them; the one substep that contains the switch (switch_s / h not an integer) is
    two RK4 steps, of lengths delta - j h with the old command and (j + 1) h - delta with
    the new one.  A switch within 1e-6 h of a substep boundary is snapped to it, so that a
    delay of whole substeps runs the plain substeps, no split.  Differentiated by JAX
    (forward and reverse mode), not by the hand-written adjoint.
    """
    n = config.n_substeps
    h = config.ts_s / n
    pos = switch_s / h
    pos_round = jnp.round(pos)
    pos = jnp.where(jnp.abs(pos - pos_round) < 1e-6, pos_round, pos)
    j = jnp.floor(pos)
    frac = pos - j

    def plain(i, x):
        u = jnp.where(i < j, u_old_ma, u_new_ma)
        return rk4_step(plant_mod.rhs, x, u, plant, h)

    def split(i, x):
        x = rk4_step(plant_mod.rhs, x, u_old_ma, plant, frac * h)
        return rk4_step(plant_mod.rhs, x, u_new_ma, plant, (1.0 - frac) * h)

    def body(i, x):
        return jax.lax.cond((i == j) & (frac > 0.0), split, plain, i, x)

    def period(x):
        return jax.lax.fori_loop(0, n, body, x)

    return (jax.checkpoint(period) if config.checkpoint_period else period)(state)


class OpenLoopResult(NamedTuple):
    """Sampled trajectory of an open-loop run.

    Attributes:
        t_s: (K,) sampling instants k Ts.
        outputs: PlantOutputs with (K,) leaves, at the sampling instants.
        u_ma: (K,) command actually applied (after saturation).
        final_state: plant state at K Ts.
    """

    t_s: jnp.ndarray
    outputs: PlantOutputs
    u_ma: jnp.ndarray
    final_state: PlantState


def saturate_ma(u_ma: jnp.ndarray, u_max_ma: jnp.ndarray) -> jnp.ndarray:
    """Clip the command to +-u_max (the servo amplifier's limit)."""
    return jnp.clip(u_ma, -u_max_ma, u_max_ma)


def stores_substeps(config: SimConfig, n_samples: int, state: PlantState, copies: int = 1) -> bool:
    """Whether the adjoint keeps the RK4 stage points of ``n_samples`` periods of ``state``.

    ``state`` is one trajectory's or a batch-last block's, run ``copies`` times in one
    program (the blocks of a batch, whose residuals reverse mode keeps together).
    """
    if config.adjoint != "auto":
        return config.adjoint == "stored"
    # A point is len(RhsPoint._fields) arrays the size of a scalar state leaf, whatever the
    # batch layout (batch-first or batch-last) of ``state``.
    scalar_bytes = state.x_v_m.size * state.x_v_m.dtype.itemsize
    per_substep = 4 * len(plant_mod.RhsPoint._fields) * scalar_bytes  # four RK4 stages
    return copies * n_samples * config.n_substeps * per_substep <= ADJOINT_STORE_BUDGET_BYTES


def plant_period_step(
    state: PlantState,
    u_ma: jnp.ndarray,
    plant: plant_mod.Plant,
    config: SimConfig,
    flatten: bool = False,
    store_substeps: bool = False,
) -> PlantState:
    """Advance the plant by one sampling period with ``u_ma`` held (ZOH).

    ``flatten``: integrate the state as one flat vector (``integrate.hold_period``).
    Reverse mode follows ``config.adjoint``; ``store_substeps`` is the caller's
    ``stores_substeps`` decision (it knows the horizon) and counts only for the
    hand-written adjoint.
    """
    if config.adjoint == "autodiff":

        def period(x, u):
            return hold_period(
                plant_mod.rhs, x, u, plant, config.ts_s, config.n_substeps, flatten=flatten
            )

        return (jax.checkpoint(period) if config.checkpoint_period else period)(state, u_ma)
    return hold_period_adjoint(
        plant_mod.rhs,
        plant_mod.rhs_point,
        plant_mod.rhs_vjp_at,
        state,
        u_ma,
        plant,
        config.ts_s,
        config.n_substeps,
        flatten=flatten,
        store_substeps=store_substeps,
    )


@jax.jit
def simulate_open_loop(
    params: PlantParams,
    u_ma: jnp.ndarray,
    config: SimConfig = SimConfig(),
    state0: PlantState | None = None,
    faults: FaultScenario | None = None,
) -> OpenLoopResult:
    """Simulate the plant under a sampled command sequence.

    Args:
        params: plant parameters (one depth; ``jax.vmap`` over a batch of them).
        u_ma: (K,) valve command in mA, held over each period and saturated at +-u_max.
        config: sampling period and substeps.
        state0: initial state; default: the rig at rest at F = 0 (``equilibrium_state``).
        faults: plant faults (``hydrajax.faults.FaultScenario``: supply sag, stuck spool,
            cavitation; its sensor faults do not apply without a controller); None: healthy.

    Returns:
        OpenLoopResult with outputs at t_k = k Ts, k = 0..K-1.
    """
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant) if state0 is None else state0
    u_sat = saturate_ma(jnp.asarray(u_ma), params.valve.u_max_ma)

    t = jnp.arange(u_sat.shape[0]) * config.ts_s
    store = stores_substeps(config, u_sat.shape[0], x0)

    def step(state, inputs):
        u_k, t_k = inputs
        y = plant_mod.outputs(state, plant)
        if faults is None:
            return plant_period_step(state, u_k, plant, config, store_substeps=store), y
        return faulty_period_step(state, u_k, plant, t_k, config.ts_s, config.n_substeps, faults), y

    final, ys = jax.lax.scan(step, x0, (u_sat, t))
    return OpenLoopResult(t_s=t, outputs=ys, u_ma=u_sat, final_state=final)


def batch_last(tree):
    """Move the leading batch axis of every leaf to the end (structure of arrays)."""
    return jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 0, -1), tree)


def uses_flat_layout(config: SimConfig, batch: int, chunk_size: int) -> bool:
    """Whether blocks of a batch of ``batch`` runs integrate their state as one flat vector:
    ``config.state_layout``, with "auto" flat for blocks (min(batch, chunk_size)) of at
    most ``FLAT_STATE_MAX_BLOCK`` trajectories."""
    return config.state_layout == "flat" or (
        config.state_layout == "auto" and min(batch, chunk_size) <= FLAT_STATE_MAX_BLOCK
    )


@jax.jit
def open_loop_start(params: PlantParams) -> tuple[plant_mod.Plant, PlantState]:
    """Built plants (modal line matrices) and rest states of B parameter sets (leading B)."""
    plants = jax.vmap(plant_mod.build_plant)(params)
    return plants, jax.vmap(plant_mod.equilibrium_state)(plants)


@functools.partial(jax.jit, static_argnames=("chunk_size", "devices"))
def open_loop_from_start(
    plants: plant_mod.Plant,
    x0: PlantState,
    u_ma: jnp.ndarray,
    config: SimConfig = SimConfig(),
    chunk_size: int = OPEN_LOOP_CHUNK,
    devices: int = 1,
) -> PlantOutputs:
    """The time loops of :func:`simulate_open_loop_batch` from ``open_loop_start``'s plants
    and states (leading axis B): what the benchmark times against the compiled plant."""
    check_devices(devices)
    flat = uses_flat_layout(config, u_ma.shape[0], chunk_size)

    def block(plants_c, x0_c, u):
        plant = batch_last(plants_c)
        u_sat = saturate_ma(u, plant.params.valve.u_max_ma[:, None])

        def step(x, u_k):
            y = plant_mod.outputs(x, plant)
            return plant_period_step(x, u_k, plant, config, flat), y

        _, ys = jax.lax.scan(step, batch_last(x0_c), jnp.swapaxes(u_sat, 0, 1))
        return jax.tree_util.tree_map(lambda x: jnp.swapaxes(x, 0, 1), ys)

    return map_over_devices(
        lambda *a: map_in_blocks(block, chunk_size, *a), devices, plants, x0, u_ma
    )


def simulate_open_loop_batch(
    params: PlantParams,
    u_ma: jnp.ndarray,
    config: SimConfig = SimConfig(),
    chunk_size: int = OPEN_LOOP_CHUNK,
    devices: int = 1,
) -> PlantOutputs:
    """B open-loop runs from rest in the closed loop's fast layout.

    The plant state of a block of trajectories is held batch-last (each state a (C,) row),
    so one RK4 substep is a few elementwise loops over C, exactly as inside
    ``closed_loop.simulate_closed_loop_batch``; blocks of ``chunk_size`` run one after
    another, and ``devices`` shards the blocks.  Two programs: ``open_loop_start`` (line
    matrices, rest states) and ``open_loop_from_start`` (the time loops).  Equal to
    ``jax.vmap(simulate_open_loop)`` to rounding (tests/test_compiled_baseline.py);
    forward only (no sensors, no faults).  It is the JAX side of the benchmark against the
    compiled (numba) plant.

    Args:
        params: B plants (leading axis B).
        u_ma: (B, K) valve commands, held over each period and saturated at +-u_max.
        config: sampling period and substeps; the layout follows ``config.state_layout``.
        chunk_size: trajectories per batch-last block.
        devices: local devices to shard the batch over.

    Returns:
        PlantOutputs with (B, K) leaves at the sampling instants t_k = k Ts.
    """
    check_devices(devices)
    u = jnp.asarray(u_ma)
    b = {jnp.shape(x)[0] if jnp.ndim(x) else None for x in jax.tree_util.tree_leaves(params)}
    if None in b or len(b) != 1:
        raise ValueError(
            "params must be a batch: every leaf with the same leading axis B "
            "(e.g. jax.vmap(plant_params_at_depth)(depths))"
        )
    (n,) = b
    if u.ndim != 2 or u.shape[0] != n:
        raise ValueError(f"u_ma must be (B, K) with B = {n} plants, got shape {u.shape}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size must be an integer >= 1, got {chunk_size!r}")
    plants, x0 = open_loop_start(params)
    return open_loop_from_start(plants, x0, u, config, chunk_size, devices)

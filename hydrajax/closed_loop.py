"""Closed-loop simulation: plant + sensors + controller in one ``lax.scan`` (model.md §7-11).

At each sample t_k: the sensors read the plant, the controller computes u_k, and the plant
is integrated over [t_k, t_k+1) with u_k held (RK4 substeps); with a computation delay
(``SimConfig.command_delay_s``) the commands queue and the earlier one holds first.
Everything that depends only on depth and parameters (line matrices, estimator and ESO
discretisations, rest states) is computed once, before the loop (``_prepare``).

Two entry points share one implementation (``_time_loop`` on a block of C trajectories):
``simulate_closed_loop`` for one run (C = 1; ``vmap`` over it works) and
``simulate_closed_loop_batch`` for B runs in the fast layout: the plant state is
held batch-last, so each RK4 substep is a handful of elementwise loops over C, blocks of
at most ``DEFAULT_CHUNK`` trajectories run one after another, and ``devices=N`` shards the
blocks over N devices (``hydrajax.sharding``).

The batch runs as two compiled programs: ``prepare_batch`` (the start, on one device) and
``run_from_start`` (the time loop, sharded).  Why two: the closed loop lifts a 1e-16
change of its start to ~1e-9 of the tuning loss (every plant parameter perturbed by 1e-15
relative moves J by ~1e-9 and its gradient by ~1e-8: ``experiments/sharding_equality.py``),
and XLA compiles the start's complex line functions and matrix exponentials with different
rounding inside a sharded program.  Built by one program whatever the device count, the start is
the same to the bit, and so is the sharded time loop for the tuning loss and the sweeps
tested (6-8 runs); a batch of 128 agrees to ~1e-11, XLA's code for the vmapped
controller over 128 rows differing from 32 in the last bit (``tests/test_sharding.py``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from hydrajax._pytree import broadcast_batch
from hydrajax.control.controller import (
    ControllerParams,
    ControllerState,
    controller_init,
    controller_step,
)
from hydrajax.control.model import ControllerModel, controller_model
from hydrajax.control.sensors import Measurement, SensorParams, filter_init, sense
from hydrajax.faults import FaultScenario, faulty_period_step, sensed
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.fluid import FluidProps
from hydrajax.physics.plant import PlantParams
from hydrajax.references import Reference
from hydrajax.sharding import check_devices, map_in_blocks, map_over_devices
from hydrajax.simulate import (  # noqa: F401  (FLAT_STATE_MAX_BLOCK: re-exported)
    FLAT_STATE_MAX_BLOCK,
    MAX_COMMAND_DELAY_SAMPLES,
    SimConfig,
    batch_last,
    delay_split,
    plant_period_step,
    stores_substeps,
    switched_period_step,
    uses_flat_layout,
)


class Trajectory(NamedTuple):
    """Sampled closed-loop trajectory; every leaf has shape (K,).

    Attributes:
        t_s: sample instants.
        force_ref_n: reference r.
        force_n: true force (load cell).
        force_pipeline_n: force from the pipeline-model chamber estimates (fed back).
        force_valve_port_n: naive force from the valve-port pressures.
        x_p_m: piston displacement.
        v_p_m_per_s, v_hat_m_per_s: true and ESO velocity.
        d_hat_m_per_s2: ESO disturbance estimate.
        p1c_pa, p2c_pa, p1c_hat_pa, p2c_hat_pa: true and estimated chamber pressures.
        p1s_pa, p2s_pa: valve-port pressures.
        u_ma: applied (saturated) command.
        k1f_per_s, k2f_per_s: gains in use (scheduled for EFABC).
        theta4_hat, theta5_hat: adaptive estimates.
        saturated: command saturated at this sample.
        measurement_held: a non-finite sensor reading was replaced by the last good one.
        x_v_m: spool displacement (true).
        x_p_meas_m, p1s_meas_pa, p2s_meas_pa: what the sensors read (noise, quantisation
            and sensor faults included, before the controller holds a non-finite
            reading): the signals a rig logs (``hydrajax.logs``).
        finite: all plant outputs finite at this sample.
        diverged: the run has diverged at or before this sample (a non-finite output, or
            |F| > ``DIVERGENCE_FORCE_N``); it stays True once set (see ``divergence_time_s``).
    """

    t_s: jnp.ndarray
    force_ref_n: jnp.ndarray
    force_n: jnp.ndarray
    force_pipeline_n: jnp.ndarray
    force_valve_port_n: jnp.ndarray
    x_p_m: jnp.ndarray
    v_p_m_per_s: jnp.ndarray
    v_hat_m_per_s: jnp.ndarray
    d_hat_m_per_s2: jnp.ndarray
    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    p1c_hat_pa: jnp.ndarray
    p2c_hat_pa: jnp.ndarray
    p1s_pa: jnp.ndarray
    p2s_pa: jnp.ndarray
    u_ma: jnp.ndarray
    k1f_per_s: jnp.ndarray
    k2f_per_s: jnp.ndarray
    theta4_hat: jnp.ndarray
    theta5_hat: jnp.ndarray
    saturated: jnp.ndarray
    measurement_held: jnp.ndarray
    finite: jnp.ndarray
    diverged: jnp.ndarray
    x_v_m: jnp.ndarray
    x_p_meas_m: jnp.ndarray
    p1s_meas_pa: jnp.ndarray
    p2s_meas_pa: jnp.ndarray


DIVERGENCE_FORCE_N = 1e6
"""|F| beyond which a run counts as diverged: 250x the 4 kN amplitude, 6x the largest force
the chambers can make at 15 MPa (A1 P_s ~ 0.12 MN), so only an unstable numerical run gets
there.  The tuning loss uses the same default (``LossSettings.divergence_force_n``)."""


def divergence_time_s(traj: Trajectory) -> jnp.ndarray:
    """First sample time at which the run diverged, s; +inf if it never did (vmappable)."""
    return jnp.min(jnp.where(traj.diverged, traj.t_s, jnp.inf), axis=-1)


DEFAULT_CHUNK = 128
"""Trajectories per batch-last block (docs/performance.md: blocks of <= 128 keep the working set of
one RK4 substep in cache; ``experiments/benchmark.py`` measures the effect)."""


PREPARE_BLOCK = 8
"""Trajectories whose start matrices are built in one piece (``prepare_batch``)."""


def _ideal_measurement(y: plant_mod.PlantOutputs) -> Measurement:
    """What noise-free sensors read: x_p and the two valve-port pressures (model.md §7)."""
    return Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)


class LoopStart(NamedTuple):
    """Everything a batch of closed loops needs before the time loop (leading axis B).

    Built by :func:`prepare_batch` from the parameters alone: the modal line matrices, the
    controller's model and discretised front end (matrix exponentials), the rest states.
    Only ``c0`` depends on the controller parameters (its front-end matrices on the ESO
    bandwidth); the rest is a function of the plant and the rig the controller assumes.

    Attributes:
        sensors: per-run sensor settings (leading axis B) when they were given per run,
            else None (shared settings are an argument of the time loop).
        filter0: the sensors' low-pass state before the first sample (None without
            sensors; ``hydrajax.control.sensors.sense``).
    """

    plants: plant_mod.Plant
    models: ControllerModel
    x0: plant_mod.PlantState
    c0: ControllerState
    frozen0: jnp.ndarray
    keys: jax.Array
    sensors: SensorParams | None = None
    filter0: Measurement | None = None


def sensors_per_run(sensors: SensorParams | None) -> bool:
    """Whether ``sensors`` holds one setting per run (leaves with a leading batch axis).

    Shared settings (scalar leaves) keep the shape of the program they had before per-run
    settings existed (``in_axes=None``), so their results are unchanged to the bit.
    """
    return sensors is not None and any(jnp.ndim(x) > 0 for x in jax.tree_util.tree_leaves(sensors))


def _sense_all(sensors: SensorParams, per_run: bool, ts_s):
    """Sensor chain of a block of C runs: (outputs, keys, low-pass state) -> (readings, state)."""
    axis = 0 if per_run else None
    return lambda y, k, z: jax.vmap(sense, in_axes=(0, 0, axis, 0, None))(  # noqa: E731
        y, k, sensors, z, ts_s
    )


def _prepare(
    plant_params: PlantParams,
    ctrl_params: ControllerParams,
    reference: Reference,
    keys: jax.Array,
    controller_fluid: FluidProps | None,
    controller_plant: PlantParams | None,
    run_sensors: SensorParams | None,
    *,
    config: SimConfig,
    sensors: SensorParams | None,
    faults: FaultScenario | None,
) -> LoopStart:
    """The start of C runs; ``run_sensors``: per-run settings (C,), else ``sensors`` shared."""
    n = reference.force_n.shape[-1]
    plants = jax.vmap(plant_mod.build_plant)(plant_params)
    # The controller's model: the nominal rig it is built from (default: the true plant,
    # the behaviour without scenarios) and the oil it assumes (default: that rig's).
    model_plant = plant_params if controller_plant is None else controller_plant
    fluid = model_plant.fluid if controller_fluid is None else controller_fluid
    method = ctrl_params.estimator_lines  # static: the same for every run of the batch
    models: ControllerModel = jax.vmap(
        lambda p, f: controller_model(p, config.ts_s, fluid=f, method=method)
    )(model_plant, fluid)
    x0 = jax.vmap(plant_mod.equilibrium_state)(plants)
    y0 = jax.vmap(plant_mod.outputs)(x0, plants)
    active = run_sensors if run_sensors is not None else sensors
    if active is None:
        sample_keys, filter0 = None, None
        m0 = _ideal_measurement(y0)
    else:
        sample_keys = jax.vmap(lambda k: jax.random.split(k, n))(keys)  # (C, K, 2)
        filter0 = jax.vmap(filter_init)(y0)
        sense_all = _sense_all(active, run_sensors is not None, config.ts_s)
        # The time loop repeats this first sample with the same key and low-pass state.
        m0, _ = sense_all(y0, sample_keys[:, 0], filter0)
    frozen0 = jnp.stack(list(m0), axis=-1)
    if faults is not None:
        m0, _ = jax.vmap(sensed, in_axes=(0, 0, None, None))(m0, frozen0, 0.0, faults)
    c0 = jax.vmap(controller_init)(ctrl_params, models, m0)
    return LoopStart(plants, models, x0, c0, frozen0, sample_keys, run_sensors, filter0)


def _floats_as(tree, dtype):
    """``tree`` with every floating leaf cast to ``dtype`` (others unchanged)."""
    return jax.tree_util.tree_map(
        lambda v: v.astype(dtype) if jnp.issubdtype(v.dtype, jnp.floating) else v, tree
    )


def _time_loop(
    start: LoopStart,
    ctrl_params: ControllerParams,
    reference: Reference,
    config: SimConfig,
    sensors: SensorParams | None,
    faults: FaultScenario | None,
    flat: bool,
    store: bool,
) -> Trajectory:
    """The closed loop of a block of C trajectories; inputs and outputs lead with C.

    ``flat``, ``store``: the state layout and whether the adjoint keeps the substep
    states (``_loop_choices``), decided for the whole batch so that the arithmetic of a
    trajectory does not depend on how the batch is split into blocks and devices.

    Layout (docs/performance.md, *What makes the closed loop fast*): the controller, which runs
    once per sample, is ``vmap``-ed over the block; the plant, which runs 4 x n_substeps
    right-hand sides per sample, is integrated batch-last -- every state and matrix entry a
    contiguous (C,) row -- so the RK4 substeps are elementwise loops over C with no
    ``vmap`` (and no per-trajectory small-matrix products) inside the hot loop.
    """
    n = reference.force_n.shape[-1]
    t = jnp.arange(n) * config.ts_s
    models = start.models
    plant = batch_last(start.plants)
    x0 = batch_last(start.x0)
    low = config.plant_precision == "float32"
    if low:
        if faults is not None:
            raise ValueError("plant_precision='float32' is for runs without fault scenarios")
        # The plant (its matrices and state) in float32 for the RK4 substeps; what the
        # controller sees, and the trajectory, in the default float (SimConfig).
        plant, x0 = _floats_as(plant, jnp.float32), _floats_as(x0, jnp.float32)
    high = jnp.result_type(float)
    # Per-run sensor settings travel in the start (split with it into blocks and devices).
    per_run = start.sensors is not None
    active = start.sensors if per_run else sensors
    if active is None:
        sense_all = lambda y, k, z: (_ideal_measurement(y), z)  # noqa: E731
    else:
        sense_all = _sense_all(active, per_run, config.ts_s)
    sensed_all = jax.vmap(sensed, in_axes=(0, 0, None, None))
    step_controllers = jax.vmap(controller_step)
    if faults is None:
        # Reverse mode: the hand-written RK4 adjoint unless config.adjoint says otherwise
        # (``simulate.plant_period_step``, ``hydrajax.adjoint``).
        period = lambda x, u, t_k: plant_period_step(x, u, plant, config, flat, store)  # noqa: E731
    else:
        period = lambda x, u, t_k: faulty_period_step(  # noqa: E731
            x, u, plant, t_k, config.ts_s, config.n_substeps, faults, flat
        )
        if config.checkpoint_period:
            # Faults (the cavitation projection, timed events) keep JAX's autodiff; this
            # keeps the plant state once per sample and recomputes that period's RK4
            # substeps in the backward pass instead of storing every substep's stages
            # (docs/performance.md, *The gradient: a discrete adjoint*; the controller's few
            # residuals are kept as usual).
            period = jax.checkpoint(period)

    delayed = config.command_delay_s > 0.0
    if delayed:
        if faults is not None:
            raise ValueError("command_delay_s > 0 is for runs without fault scenarios")
        # The command queue (SimConfig.command_delay_s): queue[i] = u_{k-i}.
        n_delay, switch_s = delay_split(config.command_delay_s, config.ts_s)
        period_delayed = lambda x, q: switched_period_step(  # noqa: E731
            x, q[n_delay + 1], q[n_delay], switch_s, plant, config
        )

    def step(carry, inputs):
        x, c, frozen, diverged, z = carry[:5]
        r, r_dot, k, t_k = inputs
        y = plant_mod.outputs(x, plant)  # (C,) leaves
        if low:
            y = _floats_as(y, high)
        meas, z = sense_all(y, k, z)
        if faults is not None:
            meas, frozen = sensed_all(meas, frozen, t_k, faults)
        c, u, diag = step_controllers(c, meas, r, r_dot, ctrl_params, models)
        u_plant = u.astype(jnp.float32) if low else u
        if delayed:
            queue = jnp.concatenate([u_plant[None], carry[5][:-1]], axis=0)
            x_next = period_delayed(x, queue)
        else:
            x_next = period(x, u_plant, t_k)
        finite = jnp.isfinite(y.force_n) & jnp.isfinite(y.p1s_pa) & jnp.isfinite(y.p2s_pa)
        # |F| <= limit is False for NaN too; the flag latches.
        diverged = diverged | ~(finite & (jnp.abs(y.force_n) <= DIVERGENCE_FORCE_N))
        out = Trajectory(
            t_s=jnp.broadcast_to(t_k, r.shape),
            force_ref_n=r,
            force_n=y.force_n,
            force_pipeline_n=diag.force_pipeline_n,
            force_valve_port_n=diag.force_valve_port_n,
            x_p_m=y.x_p_m,
            v_p_m_per_s=y.v_p_m_per_s,
            v_hat_m_per_s=diag.v_hat_m_per_s,
            d_hat_m_per_s2=diag.d_hat_m_per_s2,
            p1c_pa=y.p1c_pa,
            p2c_pa=y.p2c_pa,
            p1c_hat_pa=diag.p1c_hat_pa,
            p2c_hat_pa=diag.p2c_hat_pa,
            p1s_pa=y.p1s_pa,
            p2s_pa=y.p2s_pa,
            u_ma=u,
            k1f_per_s=diag.k1f_per_s,
            k2f_per_s=diag.k2f_per_s,
            theta4_hat=diag.theta4_hat,
            theta5_hat=diag.theta5_hat,
            saturated=diag.saturated,
            measurement_held=diag.measurement_held,
            finite=finite,
            diverged=diverged,
            x_v_m=y.x_v_m,
            x_p_meas_m=meas.x_p_m,
            p1s_meas_pa=meas.p1s_pa,
            p2s_meas_pa=meas.p2s_pa,
        )
        new_carry = (x_next, c, frozen, diverged, z)
        return (new_carry + (queue,) if delayed else new_carry), out

    carry0 = (
        x0,
        start.c0,
        start.frozen0,
        jnp.zeros(reference.force_n.shape[:-1], bool),
        start.filter0,
    )
    if delayed:
        # Before the first command arrives the valve holds the rest command, 0 mA.
        queue_len = MAX_COMMAND_DELAY_SAMPLES + 2
        carry0 = carry0 + (jnp.zeros((queue_len,) + x0.x_v_m.shape, x0.x_v_m.dtype),)
    xs = (
        jnp.swapaxes(reference.force_n, 0, 1),
        jnp.swapaxes(reference.rate_n_per_s, 0, 1),
        None if start.keys is None else jnp.swapaxes(start.keys, 0, 1),
        t,
    )
    _, traj = jax.lax.scan(step, carry0, xs)
    return jax.tree_util.tree_map(lambda x: jnp.swapaxes(x, 0, 1), traj)


def _loop_choices(
    start: LoopStart, n_samples: int, config: SimConfig, chunk_size: int
) -> tuple[bool, bool]:
    """(flat state layout, adjoint keeps the RK4 stage points) for a whole batch of B runs.

    Flat for blocks of at most ``FLAT_STATE_MAX_BLOCK``, the block being min(B,
    ``chunk_size``); the stage points are kept if the whole batch's fit the adjoint's
    budget (``stores_substeps``).  Both from B, never from a device's share of it.
    """
    flat = uses_flat_layout(config, start.x0.x_p_m.shape[0], chunk_size)
    return flat, stores_substeps(config, n_samples, start.x0)


@jax.jit
def prepare_batch(
    plant_params: PlantParams,
    ctrl_params: ControllerParams,
    reference: Reference,
    keys: jax.Array,
    controller_fluid: FluidProps | None = None,
    config: SimConfig = SimConfig(),
    sensors: SensorParams | None = None,
    faults: FaultScenario | None = None,
    controller_plant: PlantParams | None = None,
) -> LoopStart:
    """Start matrices and rest states of B closed loops (one program, one device).

    Arguments as :func:`simulate_closed_loop_batch` (``keys`` required); per-run
    ``sensors`` are kept in the start (``LoopStart.sensors``), so that
    :func:`run_from_start` needs them no more.  Built in blocks
    of ``PREPARE_BLOCK`` (``lax.map``): the program's shapes do not grow with B, and
    inside a sharded program on 2 CPU host devices (a user's own ``jit`` around the
    batch) the front-end discretisation of more than ~12 trajectories in one piece
    deadlocked XLA (measured: 12 ran, 14 hung; both host devices share one thread pool).
    """
    run_sensors = sensors if sensors_per_run(sensors) else None
    shared = None if run_sensors is not None else sensors
    prepare = functools.partial(_prepare, config=config, sensors=shared, faults=faults)
    return map_in_blocks(
        prepare,
        PREPARE_BLOCK,
        plant_params,
        ctrl_params,
        reference,
        keys,
        controller_fluid,
        controller_plant,
        run_sensors,
    )


@functools.partial(jax.jit, static_argnames=("chunk_size", "devices", "summary"))
def run_from_start(
    start: LoopStart,
    ctrl_params: ControllerParams,
    reference: Reference,
    config: SimConfig = SimConfig(),
    sensors: SensorParams | None = None,
    faults: FaultScenario | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    devices: int = 1,
    summary: Callable[[Trajectory], Any] | None = None,
) -> Any:
    """The time loops of B closed loops from their ``prepare_batch`` start.

    Arguments as :func:`simulate_closed_loop_batch`; shared ``sensors`` must be the ones
    given to :func:`prepare_batch`, per-run ones are taken from ``start`` (the argument
    is then ignored).  Each device runs its share of the batch in blocks of at most
    ``chunk_size``; nothing is communicated inside the loop.
    """
    if start.sensors is not None:
        sensors = None  # per-run settings: split with the start, never closed over whole
    flat, store = _loop_choices(start, reference.force_n.shape[-1], config, chunk_size)
    loop = functools.partial(
        _time_loop, config=config, sensors=sensors, faults=faults, flat=flat, store=store
    )
    traj = map_over_devices(
        lambda *a: map_in_blocks(loop, chunk_size, *a), devices, start, ctrl_params, reference
    )
    return traj if summary is None else summary(traj)


def simulate_closed_loop_batch(
    plant_params: PlantParams,
    ctrl_params: ControllerParams,
    reference: Reference,
    config: SimConfig = SimConfig(),
    sensors: SensorParams | None = None,
    keys: jax.Array | None = None,
    controller_fluid: FluidProps | None = None,
    faults: FaultScenario | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    devices: int = 1,
    summary: Callable[[Trajectory], Any] | None = None,
    controller_plant: PlantParams | None = None,
) -> Any:
    """Run B closed loops at once, in the fast batch-last layout.

    Equal to ``jax.vmap(simulate_closed_loop)`` over the same inputs to rounding (tested),
    and several times faster: use it for every batch of trajectories.  Two compiled
    programs, ``prepare_batch`` then ``run_from_start`` (module docstring): called at the
    top level, the result is the same to the bit for any ``devices``; under a caller's
    ``jit`` they fuse into one program, equal to rounding (~1e-9 of a loss).

    Args:
        plant_params: B plants (leaves with a leading axis B, e.g.
            ``jax.vmap(plant_params_at_depth)(depths)``).
        ctrl_params: B controllers (leading axis B) of one kind; ``broadcast_batch`` makes
            B copies of one gain set.
        reference: B references, leaves (B, K).
        config: sampling period and substeps (shared).
        sensors: sensor noise / low-pass / quantisation: shared (scalar leaves) or one
            setting per run (leaves (B,), e.g. ``scenarios.scenario_sensors``); None:
            ideal sensors (the default, and the same result as an all-zero
            ``SensorParams()`` without drawing the per-sample random numbers).
        keys: (B, 2) PRNG keys for sensor noise (default: PRNGKey(0) for every trajectory,
            what ``simulate_closed_loop`` uses).
        controller_fluid: B oils the controllers assume; default: the oil of
            ``controller_plant`` (each true plant's when that is None).
        faults: one fault scenario applied to every trajectory; None: the healthy rig.
        chunk_size: trajectories per batch-last block; larger batches run block after
            block (the last one padded with copies of the last trajectory).
        devices: shard the time loops over this many local devices (``hydrajax.sharding``).
        summary: optional function of the (B, K) trajectories, applied inside the time
            loop's program, so that XLA computes only what it needs (a sweep's indices
            use 6 of the 28 trajectory leaves; measured in
            ``experiments/sharding_equality.py``).  Static: pass the same function
            object every call (a new lambda compiles anew).
        controller_plant: B rigs the controllers are built from (``controller_model``:
            geometry, valve, load, oil); default: each true plant, the behaviour without
            scenarios (bit for bit).  ``controller_fluid``, if given, overrides its oil.

    Returns:
        Trajectory with (B, K) leaves, or ``summary`` of it.
    """
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size must be an integer >= 1, got {chunk_size!r}")
    check_devices(devices)
    if keys is None:
        keys = broadcast_batch(jax.random.PRNGKey(0), reference.force_n.shape[0])
    start = prepare_batch(
        plant_params,
        ctrl_params,
        reference,
        keys,
        controller_fluid,
        config,
        sensors,
        faults,
        controller_plant,
    )
    return run_from_start(
        start, ctrl_params, reference, config, sensors, faults, chunk_size, devices, summary
    )


@jax.jit
def simulate_closed_loop(
    plant_params: PlantParams,
    ctrl_params: ControllerParams,
    reference: Reference,
    config: SimConfig = SimConfig(),
    sensors: SensorParams | None = None,
    key: jax.Array | None = None,
    controller_fluid: FluidProps | None = None,
    faults: FaultScenario | None = None,
    controller_plant: PlantParams | None = None,
) -> Trajectory:
    """Run one controller against one plant on one reference.

    For many trajectories use :func:`simulate_closed_loop_batch` (same results, faster);
    ``vmap`` over this function works too.

    Args:
        plant_params: the true plant (one depth).
        ctrl_params: controller parameters.
        reference: sampled reference (length K sets the horizon).
        config: sampling period (= controller period) and RK4 substeps.
        sensors: sensor noise / quantisation; None (default): ideal sensors.
        key: PRNG key for sensor noise (default PRNGKey(0)).
        controller_fluid: oil the controller assumes; default: that of ``controller_plant``
            (the true plant's when None: depth known).
        faults: sensor and plant faults (``hydrajax.faults``); None: the healthy rig.
        controller_plant: the rig the controller is built from; default: the true plant.

    Returns:
        Trajectory sampled at t_k = k Ts.
    """
    key = jax.random.PRNGKey(0) if key is None else key
    one = lambda tree: None if tree is None else broadcast_batch(tree, 1)  # noqa: E731
    start = _prepare(
        one(plant_params),
        one(ctrl_params),
        one(reference),
        one(key),
        one(controller_fluid),
        one(controller_plant),
        None,
        config=config,
        sensors=sensors,
        faults=faults,
    )
    flat, store = _loop_choices(start, reference.force_n.shape[-1], config, 1)
    traj = _time_loop(start, one(ctrl_params), one(reference), config, sensors, faults, flat, store)
    return jax.tree_util.tree_map(lambda x: x[0], traj)

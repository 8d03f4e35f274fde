"""One closed-loop run in one call: the Python face of ``hydrajax simulate``.

``hydrajax.run(...)`` (re-exported by the package root) builds the plant at a depth (or
takes one), the controller from a gain file, a preset or parameters, samples the
reference, runs ``simulate_closed_loop`` with optional sensor noise and faults, and
returns the trajectory with its model.md §13 indices and its health verdict.  The CLI's
``simulate`` calls this function, so the same arguments give the same numbers to the bit.

Precision: hydrajax's numbers are float64 numbers.  JAX starts in float32 and
STYLE 5 keeps ``jax.config`` out of the library, so :func:`run` refuses to run in
float32 (:class:`PrecisionError`, saying the one line to add) instead of returning
silently different numbers.  The lower-level functions (``simulate_closed_loop`` ...)
run in either precision (``tests/test_float32.py``).
"""

from __future__ import annotations

import math
import os
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from hydrajax import gains_io, metrics
from hydrajax.closed_loop import Trajectory, simulate_closed_loop
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams
from hydrajax.control.sensors import SensorParams
from hydrajax.faults import FaultScenario, fault_onsets_s
from hydrajax.health import Health, health
from hydrajax.physics import fluid
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.references import AMPLITUDE_N, FREQUENCY_HZ, REFERENCES, make_reference
from hydrajax.simulate import SimConfig

MIN_SAMPLES = 2  # a run of one sample has no dynamics (and no log: hydrajax.logs)
X64_HINT = 'import jax; jax.config.update("jax_enable_x64", True)'


class PrecisionError(RuntimeError):
    """A public entry point was called with JAX in float32 (see the module docstring)."""


def require_x64() -> None:
    """Raise :class:`PrecisionError` unless JAX computes in float64.

    Reads the default float type JAX gives a Python float (no ``jax.config`` call).
    """
    if jnp.asarray(1.0).dtype != jnp.float64:
        raise PrecisionError(
            "hydrajax needs float64 and JAX is in float32 (its default): run "
            f"`{X64_HINT}` before any other JAX call; float32 gives other numbers silently"
        )


class Run(NamedTuple):
    """One closed-loop run and what it means.

    Attributes:
        trajectory: the sampled run (``closed_loop.Trajectory``, leaves (K,)).
        metrics: indices on the true force (``metrics.names(reference)`` keys: the
            paper's Table 3/4 indices and the whole-run ones; floats, ``inf`` for
            never-settled or diverged runs, ``never_settled`` a bool, counts ints).
        metrics_estimated: the same on the pipeline-model force (what is fed back).
        health: ``health.Health`` verdict (``healthy``, ``reasons``, ``numbers``).
        controller: the controller parameters used.
        plant: the plant parameters used.
        reference: "square" or "sine".
        amplitude_n, frequency_hz, duration_s, ts_s: the reference and the sampling.
    """

    trajectory: Trajectory
    metrics: dict[str, float]
    metrics_estimated: dict[str, float]
    health: Health
    controller: ControllerParams
    plant: PlantParams
    reference: str
    amplitude_n: float
    frequency_hz: float
    duration_s: float
    ts_s: float


def _plain(x) -> float | bool | int:
    """A scalar index as a Python value: bools stay bools, counts ints, the rest floats."""
    v = jnp.asarray(x)
    if v.dtype == jnp.bool_:
        return bool(v)
    if jnp.issubdtype(v.dtype, jnp.integer):
        return int(v)
    return float(v)


def _finite_positive(value: Any, name: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def controller_params(
    controller: str | None = None,
    gains: str | os.PathLike[str] | ControllerParams | None = None,
    preset: str | None = None,
) -> ControllerParams:
    """The controller of a run: ``gains`` (file or parameters), else ``preset`` of a kind.

    Args:
        controller: "pi", "eabc" or "efabc"; required with a preset, optional with
            ``gains`` (then it must match the file's kind).
        gains: a gain file (schema ``hydrajax.gains/v1``) or ``ControllerParams``.
        preset: a shipped preset name (``gains_io.PRESETS``; default "baseline").

    Raises:
        ValueError: unknown kind or preset, both ``gains`` and ``preset``, a kind that
            does not match the gains; ``gains_io.GainsFileError`` (a ValueError) for a
            bad file.
    """
    if controller is not None and controller not in CONTROLLER_KINDS:
        raise ValueError(f"unknown controller {controller!r}; choose one of {CONTROLLER_KINDS}")
    if gains is not None:
        if preset is not None:
            raise ValueError("give gains or preset, not both")
        params = gains if isinstance(gains, ControllerParams) else gains_io.load_gains(gains).params
        if controller is not None and controller != params.kind:
            held = (
                "the gains given hold" if isinstance(gains, ControllerParams) else f"{gains} holds"
            )
            raise ValueError(f"controller {controller!r} but {held} {params.kind!r} gains")
        return params
    if controller is None:
        raise ValueError("controller is required unless gains are given")
    return gains_io.load_preset(preset or "baseline", controller)


def run(
    controller: str | None = None,
    *,
    depth_m: float | None = None,
    plant: PlantParams | None = None,
    reference: str = "sine",
    gains: str | os.PathLike[str] | ControllerParams | None = None,
    preset: str | None = None,
    sensors: SensorParams | None = None,
    seed: int = 0,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
    duration_s: float = 20.0,
    faults: FaultScenario | None = None,
    config: SimConfig = SimConfig(),
    allow_extrapolation: bool = False,
) -> Run:
    """One closed-loop run at one depth: trajectory, model.md §13 indices and health verdict.

    Args:
        controller: "pi", "eabc" or "efabc" (see :func:`controller_params`).
        depth_m: working depth, m (0 to 11,000): the paper's rig (Table 2) at that depth,
            with the controller's oil model of the same depth.  Exactly one of
            ``depth_m`` and ``plant``.
        plant: a plant of your own (e.g. ``plant_params_at_depth(0.0, cylinder=...)``).
        reference: "sine", "square" or "staircase" (``references.REFERENCES``).
        gains, preset: the controller's parameters (see :func:`controller_params`).
        sensors: sensor noise and quantisation (``SensorParams``); None: ideal sensors.
        seed: seed of the sensor noise (``jax.random.PRNGKey(seed)``).
        amplitude_n, frequency_hz: the reference's A (N) and f (Hz); the indices and the
            health thresholds are relative to them.
        duration_s: horizon, s (at least 2 samples).
        faults: sensor / plant faults (``hydrajax.faults``); every onset must fall inside
            the horizon.
        config: sampling period and RK4 substeps.
        allow_extrapolation: allow depths beyond 11,000 m.

    Returns:
        :class:`Run`.

    Raises:
        PrecisionError: JAX is in float32.
        ValueError: any argument out of range (the message names it).
    """
    require_x64()
    if (depth_m is None) == (plant is None):
        raise ValueError("give exactly one of depth_m and plant")
    if reference not in REFERENCES:
        raise ValueError(f"unknown reference {reference!r}; choose one of {REFERENCES}")
    ts_s = float(config.ts_s)
    amplitude_n = _finite_positive(amplitude_n, "amplitude_n")
    frequency_hz = _finite_positive(frequency_hz, "frequency_hz")
    duration_s = _finite_positive(duration_s, "duration_s")
    nyquist = 0.5 / ts_s
    if frequency_hz >= nyquist:
        raise ValueError(
            f"frequency_hz = {frequency_hz:g} Hz is not below the Nyquist frequency "
            f"{nyquist:g} Hz of Ts = {ts_s:g} s"
        )
    n = int(round(duration_s / ts_s))
    if n < MIN_SAMPLES:
        raise ValueError(
            f"duration_s = {duration_s:g} s gives {n} sample(s) at Ts = {ts_s:g} s; "
            f"a run needs at least {MIN_SAMPLES} ({MIN_SAMPLES * ts_s:g} s)"
        )
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if faults is not None:
        last = (n - 1) * ts_s
        for name, onset in fault_onsets_s(faults):
            if onset > last + 1e-9:
                raise ValueError(
                    f"fault {name} starts at {onset:g} s, after the run's last sample "
                    f"({last:g} s of a {duration_s:g} s horizon): it would never act"
                )
    ctrl = controller_params(controller, gains, preset)
    if plant is None:
        depth = fluid.validate_depth(depth_m, allow_extrapolation=allow_extrapolation)
        plant = plant_params_at_depth(jnp.asarray(depth))
    ref = make_reference(reference, duration_s, ts_s, amplitude_n, frequency_hz)
    # Ideal sensors draw no noise: no key then, which is also the call
    # ``simulate_closed_loop(plant, ctrl, ref)`` makes (one compiled program for both).
    key = None if sensors is None else jax.random.PRNGKey(seed)
    traj = simulate_closed_loop(plant, ctrl, ref, config, sensors=sensors, key=key, faults=faults)
    kw = {"amplitude_n": amplitude_n, "frequency_hz": frequency_hz, "ts_s": ts_s}
    on_true = metrics.indices(traj, reference, force="force_n", **kw)
    on_est = metrics.indices(traj, reference, force="force_pipeline_n", **kw)
    names = metrics.names(reference)
    return Run(
        trajectory=traj,
        metrics={k: _plain(on_true[k]) for k in names},
        metrics_estimated={k: _plain(on_est[k]) for k in names},
        health=health(traj, amplitude_n, frequency_hz, ts_s),
        controller=ctrl,
        plant=plant,
        reference=reference,
        amplitude_n=amplitude_n,
        frequency_hz=frequency_hz,
        duration_s=duration_s,
        ts_s=ts_s,
    )

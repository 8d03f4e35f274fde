"""Where the nonlinear loop goes unstable: the checks of the linear margins (docs/margins.md).

The loop is ``closed_loop.simulate_closed_loop`` itself, ideal sensors, from the rig at rest
(F = 0), with a small force step at ``STEP_SAMPLE``.  It is unstable when the oscillation
that the step leaves grows: :func:`growth_rate` compares the largest sample-to-sample
force change in a late window with that in an earlier one (the differences remove the
slow, non-oscillating tail that a near-integrator leaves; a diverged run counts as growing).

* gain: the true valve's spool gain k_i is scaled by g while the controller keeps its
  nominal model (``controller_plant``), a pure factor g on the loop at the valve command
  as long as nothing saturates; bisected in g (a traced value: one compiled program);
* delay: ``SimConfig.command_delay_s`` is raised on the substep grid (a static setting:
  one program per delay) and bisected to one substep.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import jax.numpy as jnp
import numpy as np

from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.control.controller import ControllerParams
from hydrajax.physics.plant import PlantParams
from hydrajax.references import Reference
from hydrajax.simulate import MAX_COMMAND_DELAY_SAMPLES, SimConfig

STEP_SAMPLE = 10  # the step comes after 0.1 s at rest
STEP_N = 10.0
"""The probing step, N: 0.25 % of the 4 kN amplitude, small enough that a growing
oscillation stays far from saturation over the run, large enough to sit 1e12 above
rounding."""

HORIZON_SAMPLES = 400  # 4 s
WINDOWS = ((110, 210), (300, 400))  # (start, stop) samples of the early and the late window


class Instability(NamedTuple):
    """A bracket of the instability point: stable at ``stable``, unstable at ``unstable``."""

    stable: float
    unstable: float

    @property
    def mid(self) -> float:
        return 0.5 * (self.stable + self.unstable)


def step_reference(n: int = HORIZON_SAMPLES, step_n: float = STEP_N) -> Reference:
    """Rest, then a step of ``step_n`` at ``STEP_SAMPLE`` (rate 0: a step has none)."""
    r = np.zeros(n)
    r[STEP_SAMPLE:] = step_n
    return Reference(force_n=jnp.asarray(r), rate_n_per_s=jnp.zeros(n))


def growth_rate(force_n: np.ndarray) -> float:
    """Growth per sample of the oscillation left by the step (> 0: unstable; inf: diverged).

    log(max |dF| over the late window / max |dF| over the early one) / their distance.
    """
    f = np.asarray(force_n, float)
    if not np.all(np.isfinite(f)):
        return math.inf
    df = np.abs(np.diff(f))
    (a0, a1), (b0, b1) = WINDOWS
    early, late = np.max(df[a0:a1]), np.max(df[b0:b1])
    if early == 0.0:
        return -math.inf
    return math.log(max(late, 1e-300) / early) / (b0 - a0)


LIMIT_CYCLE_FACTOR = 1.0
"""A late sample-to-sample force change above this times the step is a limit cycle: an
unstable loop reaches one, bounded by the valve's nonlinearity, within a few tenths of a
second (measured: 13x to 500x the step), where its growth rate is 0 again.  A decaying
response 1 s after the step changes by far less than the step per sample, even near the
margin, where the oscillation decays slowly but started below the step."""


def unstable(force_n: np.ndarray, step_n: float = STEP_N) -> bool:
    """Whether the oscillation the step left grows or has become a limit cycle."""
    f = np.asarray(force_n, float)
    if not np.all(np.isfinite(f)):
        return True
    late = np.max(np.abs(np.diff(f))[WINDOWS[1][0] : WINDOWS[1][1]])
    return growth_rate(f) > 0.0 or late > LIMIT_CYCLE_FACTOR * abs(step_n)


def _run(plant: PlantParams, ctrl, nominal: PlantParams, config: SimConfig) -> bool:
    """Whether the nonlinear loop is unstable under the probing step."""
    traj = simulate_closed_loop(plant, ctrl, step_reference(), config, controller_plant=nominal)
    return unstable(np.asarray(traj.force_n))


def with_valve_gain(plant: PlantParams, factor: float) -> PlantParams:
    """The plant with its spool gain k_i times ``factor``."""
    valve = dataclasses.replace(plant.valve, k_i_m_per_ma=plant.valve.k_i_m_per_ma * factor)
    return dataclasses.replace(plant, valve=valve)


def gain_instability(
    plant: PlantParams,
    ctrl: ControllerParams,
    config: SimConfig = SimConfig(),
    bracket: tuple[float, float] = (1.0, 4.0),
    rel_tol: float = 2e-3,
) -> Instability:
    """The factor on the valve's spool gain at which the nonlinear loop goes unstable.

    Args:
        bracket: (stable, unstable) factors to start from; the upper one is doubled until
            unstable (up to 64).
        rel_tol: bisect until the bracket is this narrow relative to its middle.

    Raises:
        ValueError: the loop is unstable at the lower end of ``bracket``.
    """
    lo, hi = bracket
    if _run(with_valve_gain(plant, lo), ctrl, plant, config):
        raise ValueError(f"the nonlinear loop is unstable at a valve gain factor {lo:g}")
    while not _run(with_valve_gain(plant, hi), ctrl, plant, config):
        lo, hi = hi, 2.0 * hi
        if hi > 64.0:
            return Instability(lo, math.inf)
    while hi - lo > rel_tol * 0.5 * (lo + hi):
        mid = 0.5 * (lo + hi)
        if _run(with_valve_gain(plant, mid), ctrl, plant, config):
            hi = mid
        else:
            lo = mid
    return Instability(lo, hi)


def delay_instability(
    plant: PlantParams,
    ctrl: ControllerParams,
    config: SimConfig = SimConfig(),
    guess_s: float | None = None,
) -> Instability:
    """The computation delay at which the nonlinear loop goes unstable, to one substep, s.

    On the substep grid from 0 to ``MAX_COMMAND_DELAY_SAMPLES`` periods: from ``guess_s``
    (e.g. the linear prediction) it walks down while unstable and up while stable, one
    substep at a time, until one substep separates a stable delay from an unstable one;
    without a guess it bisects the whole range.  inf as the unstable end when the loop is
    stable at the largest delay.  Each delay is its own compiled program.
    """
    h = float(config.ts_s) / config.n_substeps
    top = MAX_COMMAND_DELAY_SAMPLES * config.n_substeps

    def unstable_at(j: int) -> bool:
        cfg = dataclasses.replace(config, command_delay_s=j * h)
        return _run(plant, ctrl, plant, cfg)

    if guess_s is not None and math.isfinite(guess_s):
        j = min(max(int(round(guess_s / h)), 1), top)
        if unstable_at(j):
            while j > 0 and unstable_at(j - 1):
                j -= 1
            if j == 0:
                raise ValueError("the nonlinear loop is unstable without a delay")
            return Instability((j - 1) * h, j * h)
        while j < top and not unstable_at(j + 1):
            j += 1
        return Instability(j * h, math.inf if j == top else (j + 1) * h)
    lo, hi = 0, top
    if unstable_at(lo):
        raise ValueError("the nonlinear loop is unstable without a delay")
    if not unstable_at(hi):
        return Instability(hi * h, math.inf)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if unstable_at(mid) else (mid, hi)
    return Instability(lo * h, hi * h)

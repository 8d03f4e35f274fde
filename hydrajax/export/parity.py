"""How closely the exported C controller reproduces the JAX controller (the parity checks
of tests/test_export_c.py and experiments/export_parity.py).

* :func:`replay_errors`: open loop.  The measurement stream of a JAX closed-loop run
  (noise and sensor faults included: ``Trajectory.x_p_meas_m`` ...) is fed to the C code
  sample by sample; its commands and diagnostics are compared with the JAX controller's
  of the same run.
* :func:`index_differences`: in the loop.  The indices (``metrics.indices``) of the JAX
  plant closed around the C controller (``export.loop``) against the JAX closed loop's.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import metrics
from hydrajax.closed_loop import Trajectory, simulate_closed_loop
from hydrajax.control.sensors import SensorParams
from hydrajax.faults import FaultScenario, parse_fault
from hydrajax.references import Reference, make_reference
from hydrajax.simulate import SimConfig

PARITY_SENSORS = SensorParams(noise_x_p_m=1e-7, noise_p_pa=2e4, quant_p_pa=100.0)
"""Sensor noise of the parity runs: model.md §15's order of magnitude (0.1 um, 20 kPa) and
a 100 Pa A/D step."""

PARITY_FAULTS = ("drift:p1s:2e4:5", "freeze:x_p:14", "dropout:p2s:16")
"""Sensor faults of the parity runs: a growing bias on P_1s from 5 s, the displacement
frozen from 14 s, P_2s reading NaN from 16 s (held by the controller)."""


def parity_faults() -> FaultScenario:
    scenario = None
    for spec in PARITY_FAULTS:
        scenario = parse_fault(spec, scenario)
    return scenario


class Run(NamedTuple):
    trajectory: Trajectory
    reference: Reference
    reference_name: str
    depth_m: float
    config: SimConfig
    sensors: SensorParams | None
    key: jax.Array
    faults: FaultScenario | None
    plant: object


def jax_run(
    params,
    rig,
    depth_m: float,
    reference_name: str,
    *,
    duration_s: float = 20.0,
    sensors: SensorParams | None = PARITY_SENSORS,
    faults: FaultScenario | None = None,
    seed: int = 1,
) -> Run:
    """One JAX closed-loop run on ``rig`` (None: the paper's) at ``depth_m``."""
    from hydrajax.rig import Rig

    r = Rig() if rig is None else rig
    config = SimConfig(ts_s=float(r.ts_s))
    ref = make_reference(reference_name, duration_s, float(r.ts_s))
    plant = r.plant_params(jnp.asarray(depth_m))
    key = jax.random.PRNGKey(seed)
    traj = simulate_closed_loop(plant, params, ref, config, sensors=sensors, key=key, faults=faults)
    return Run(traj, ref, reference_name, float(depth_m), config, sensors, key, faults, plant)


class ReplayErrors(NamedTuple):
    """Largest sample-by-sample differences C - JAX over a run.

    Attributes:
        u_rel: max |u_C - u_JAX| / u_max.
        u_worst_sample: the sample where it occurs.
        u_rel_after_first: the same over the samples after the first (the first carries
            the rest-state solve: Gaussian elimination in C, LAPACK's LU in JAX).
        force_rel: max |F_C - F_JAX| / (A1 P_s) of the estimated force fed back.
        k1_rel, k2_rel: max |k_C - k_JAX| / (k_max - k_min) of the gains in use.
        theta4_rel, theta5_rel: max |theta_C - theta_JAX| / (theta_max - theta_min).
        held_equal: the measurement-held flags agree at every sample.
        saturated_mismatch: samples where one side saturated and the other did not.
        out_of_range: samples the C code's plausibility window held (0 in a meaningful
            parity run: the JAX controller has no such window).
        held_samples: samples with a held (non-finite) reading.
    """

    u_rel: float
    u_worst_sample: int
    u_rel_after_first: float
    force_rel: float
    k1_rel: float
    k2_rel: float
    theta4_rel: float
    theta5_rel: float
    held_equal: bool
    saturated_mismatch: int
    out_of_range: int
    held_samples: int


def _max_abs(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64))))


def replay_errors(ctrl, run: Run, params, tables) -> ReplayErrors:
    """Replay ``run``'s measurement stream through ``ctrl`` (a ``CController`` of
    ``params``; ``tables`` its ``ExportTables``) and compare with the JAX controller."""
    from hydrajax.export.runtime import FLAG_HELD, FLAG_OUT_OF_RANGE, FLAG_SATURATED

    t = run.trajectory
    out = ctrl.replay(
        run.depth_m,
        t.x_p_meas_m,
        t.p1s_meas_pa,
        t.p2s_meas_pa,
        run.reference.force_n,
        run.reference.rate_n_per_s,
    )
    s = tables.scalars
    g = params.backstepping
    k1_range = s["k1_max_per_s"] - s["k1_min_per_s"]
    k2_range = s["k2_max_per_s"] - s["k2_min_per_s"]
    held_c = (out.flags & FLAG_HELD) != 0
    sat_c = (out.flags & FLAG_SATURATED) != 0
    du = np.abs(out.u_ma - np.asarray(t.u_ma, np.float64))
    return ReplayErrors(
        u_rel=float(np.max(du)) / s["u_max_ma"],
        u_worst_sample=int(np.argmax(du)),
        u_rel_after_first=float(np.max(du[1:])) / s["u_max_ma"],
        force_rel=_max_abs(out.diag["force_pipeline_n"], t.force_pipeline_n)
        / (s["a1_m2"] * s["p_supply_pa"]),
        k1_rel=_max_abs(out.diag["k1f_per_s"], t.k1f_per_s) / k1_range,
        k2_rel=_max_abs(out.diag["k2f_per_s"], t.k2f_per_s) / k2_range,
        theta4_rel=_max_abs(out.diag["theta4_hat"], t.theta4_hat)
        / float(g.theta4_max - g.theta4_min),
        theta5_rel=_max_abs(out.diag["theta5_hat"], t.theta5_hat)
        / float(g.theta5_max - g.theta5_min),
        held_equal=bool(np.array_equal(held_c, np.asarray(t.measurement_held))),
        saturated_mismatch=int(np.sum(sat_c != np.asarray(t.saturated))),
        out_of_range=int(np.sum((out.flags & FLAG_OUT_OF_RANGE) != 0)),
        held_samples=int(np.sum(np.asarray(t.measurement_held))),
    )


def in_loop(ctrl, run: Run) -> Trajectory:
    """The JAX plant of ``run`` closed around ``ctrl`` (same reference, noise, faults)."""
    from hydrajax.export.loop import closed_loop_with_c

    return closed_loop_with_c(
        ctrl,
        run.depth_m,
        run.plant,
        run.reference,
        run.config,
        sensors=run.sensors,
        key=run.key,
        faults=run.faults,
    )


def index_differences(
    a: Trajectory, b: Trajectory, reference_name: str, ts_s: float
) -> dict[str, float]:
    """Per index of ``metrics.names``: |I_a - I_b| / max(|I_a|, |I_b|) (0 where both are
    0 or both infinite)."""
    ia = metrics.indices(a, reference_name, ts_s=ts_s)
    ib = metrics.indices(b, reference_name, ts_s=ts_s)
    out = {}
    for k in metrics.names(reference_name):
        x, y = float(ia[k]), float(ib[k])
        if x == y:
            out[k] = 0.0
        elif math.isinf(x) or math.isinf(y):
            out[k] = math.inf
        else:
            out[k] = abs(x - y) / max(abs(x), abs(y))
    return out

"""The JAX plant closed around the exported C controller, one sample at a time.

The same sample sequence as ``closed_loop._time_loop``: at t_k the sensors read the plant
(noise from the k-th key of ``jax.random.split(key, K)``, low-pass, quantiser, then the
sensor faults), the controller computes u_k, and the plant is integrated over
[t_k, t_k+1) with u_k held.  Only the controller differs: the C code through
:class:`hydrajax.export.runtime.CController`.  The result is a ``Trajectory`` that
``metrics.indices`` judges like any other (docs/deployment.md, *Before the first run*).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax.closed_loop import DIVERGENCE_FORCE_N, Trajectory
from hydrajax.control.sensors import Measurement, SensorParams, filter_init, sense
from hydrajax.faults import FaultScenario, faulty_period_step, sensed
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import PlantParams
from hydrajax.references import Reference
from hydrajax.simulate import SimConfig, plant_period_step


def _sample_functions(plant, sensors, faults, config: SimConfig):
    """The two per-sample programs, compiled with the run's constants closed over (only the
    changing state crosses the Python boundary each sample)."""

    @jax.jit
    def read(x, z, frozen, key, t_k):
        y = plant_mod.outputs(x, plant)
        if sensors is None:
            meas = Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)
        else:
            meas, z = sense(y, key, sensors, z, config.ts_s)
        if faults is not None:
            meas, frozen = sensed(meas, frozen, t_k, faults)
        row = jnp.stack([*(jnp.asarray(v, jnp.float64) for v in y), *meas])
        return row, z, frozen

    @jax.jit
    def advance(x, u, t_k):
        if faults is None:
            return plant_period_step(x, u, plant, config)
        return faulty_period_step(x, u, plant, t_k, config.ts_s, config.n_substeps, faults)

    return read, advance


def closed_loop_with_c(
    ctrl,
    depth_m: float,
    plant_params: PlantParams,
    reference: Reference,
    config: SimConfig = SimConfig(),
    sensors: SensorParams | None = None,
    key: jax.Array | None = None,
    faults: FaultScenario | None = None,
) -> Trajectory:
    """Run the exported controller ``ctrl`` (a ``CController``) against the JAX plant.

    Arguments as ``closed_loop.simulate_closed_loop``; ``depth_m`` is the depth the C
    controller is told (``hj_init``).  Returns a ``Trajectory`` (NumPy leaves (K,)).
    """
    if float(getattr(config, "command_delay_s", 0.0)) > 0.0:
        raise ValueError("closed_loop_with_c applies each command at its sample (no command delay)")
    key = jax.random.PRNGKey(0) if key is None else key
    n = int(reference.force_n.shape[-1])
    plant = plant_mod.build_plant(plant_params)
    x = plant_mod.equilibrium_state(plant)
    y0 = plant_mod.outputs(x, plant)
    keys = jax.random.split(key, n) if sensors is not None else jnp.zeros((n, 2), jnp.uint32)
    z = filter_init(y0)
    frozen = jnp.stack([y0.x_p_m, y0.p1s_pa, y0.p2s_pa])
    if sensors is not None:
        m0, _ = sense(y0, keys[0], sensors, z, config.ts_s)
        frozen = jnp.stack(list(m0))
    else:
        m0 = Measurement(y0.x_p_m, y0.p1s_pa, y0.p2s_pa)
    if faults is not None:
        m0, _ = sensed(m0, frozen, 0.0, faults)
    ctrl.init(depth_m, tuple(float(v) for v in m0))
    r = np.asarray(reference.force_n, np.float64)
    rd = np.asarray(reference.rate_n_per_s, np.float64)
    rows: dict[str, list[float]] = {name: [] for name in Trajectory._fields}
    read, advance = _sample_functions(plant, sensors, faults, config)
    names = plant_mod.PlantOutputs._fields
    diverged = False
    for k in range(n):
        t_k = k * float(config.ts_s)
        row_k, z, frozen = read(x, z, frozen, keys[k], t_k)
        row_k = np.asarray(row_k)
        yf = dict(zip(names, row_k[: len(names)].tolist(), strict=True))
        m = tuple(row_k[len(names) :].tolist())
        u, d = ctrl.step(m, r[k], rd[k])
        x = advance(x, u, t_k)
        finite = all(np.isfinite([yf["force_n"], yf["p1s_pa"], yf["p2s_pa"]]))
        diverged = diverged or not (finite and abs(yf["force_n"]) <= DIVERGENCE_FORCE_N)
        row = {
            "t_s": t_k,
            "force_ref_n": r[k],
            "force_n": yf["force_n"],
            "force_pipeline_n": d["force_pipeline_n"],
            "force_valve_port_n": d["force_valve_port_n"],
            "x_p_m": yf["x_p_m"],
            "v_p_m_per_s": yf["v_p_m_per_s"],
            "v_hat_m_per_s": d["v_hat_m_per_s"],
            "d_hat_m_per_s2": d["d_hat_m_per_s2"],
            "p1c_pa": yf["p1c_pa"],
            "p2c_pa": yf["p2c_pa"],
            "p1c_hat_pa": d["p1c_hat_pa"],
            "p2c_hat_pa": d["p2c_hat_pa"],
            "p1s_pa": yf["p1s_pa"],
            "p2s_pa": yf["p2s_pa"],
            "u_ma": u,
            "k1f_per_s": d["k1f_per_s"],
            "k2f_per_s": d["k2f_per_s"],
            "theta4_hat": d["theta4_hat"],
            "theta5_hat": d["theta5_hat"],
            "saturated": bool(d["flags"] & 0x01),
            "measurement_held": bool(d["flags"] & 0x02),
            "finite": finite,
            "diverged": diverged,
            "x_v_m": yf["x_v_m"],
            "x_p_meas_m": m[0],
            "p1s_meas_pa": m[1],
            "p2s_meas_pa": m[2],
        }
        for name in Trajectory._fields:
            rows[name].append(row[name])
    return Trajectory(**{name: jnp.asarray(np.asarray(v)) for name, v in rows.items()})

"""Vectorised sweeps: one gain set over many depths (and optionally a second parameter).

Every (depth, value) point is one closed-loop run; all points of a reference run in ONE
jitted batched call (``simulate_closed_loop_batch``) and only the model.md §13 indices come back
(no trajectories), so a 45-depth sweep costs one compile and little memory.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import files, health, metrics, plotting
from hydrajax import rig as rig_mod
from hydrajax._pytree import broadcast_batch, replace
from hydrajax.closed_loop import divergence_time_s, simulate_closed_loop_batch
from hydrajax.control.controller import ControllerParams
from hydrajax.control.sensors import SensorParams
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.references import AMPLITUDE_N, FREQUENCY_HZ, make_reference
from hydrajax.sharding import check_devices
from hydrajax.simulate import SimConfig

TS_S = 0.01  # the rig's sampling period (SimConfig's default, which the batch uses)

# Second swept parameter: name -> (description with unit, how it modifies the plant).
SECOND_PARAMETERS: dict[str, str] = {
    "beta_scale": "true effective bulk modulus / model value (-)",
    "stiffness_n_per_m": "load stiffness k (N/m)",
    "line_length_m": "length of both lines (m)",
}


def _plant_at(
    depth_m: jnp.ndarray, name: str | None, value: jnp.ndarray, rig_plant: tuple | None = None
) -> PlantParams:
    """The rig at ``depth_m`` with the second parameter set (traceable).

    ``rig_plant``: (template, beta_e_scale, temperature_c) of a rig file
    (``hydrajax.rig.plant_at``); None: the paper's rig.
    """
    p = (
        plant_params_at_depth(depth_m)
        if rig_plant is None
        else rig_mod.plant_at(depth_m, *rig_plant)
    )
    if name is None:
        return p
    if name == "beta_scale":
        return replace(p, fluid=replace(p.fluid, beta_e_pa=p.fluid.beta_e_pa * value))
    if name == "stiffness_n_per_m":
        return replace(p, cylinder=replace(p.cylinder, stiffness_n_per_m=value))
    if name == "line_length_m":
        return replace(p, line=replace(p.line, length_m=value))
    raise ValueError(f"unknown sweep parameter {name!r}; choose one of {tuple(SECOND_PARAMETERS)}")


@functools.partial(jax.jit, static_argnames=("name", "nominal_fluid"))
def _grid_plants(depths, values, rig_plant=None, *, name, nominal_fluid):
    """The plants of the grid points and the oils their controllers assume (None: the plant's)."""
    plants = jax.vmap(lambda z, v: _plant_at(z, name, v, rig_plant))(depths, values)
    # beta_scale models a mismatch: the controller keeps the oil model of the depth.
    nominal = jax.vmap(lambda z: _plant_at(z, None, 0.0, rig_plant))
    ctrl_fluid = nominal(depths).fluid if nominal_fluid else None
    return plants, ctrl_fluid


@functools.cache
def _summary(amplitude_n: float, frequency_hz: float, ts_s: float):
    """The in-program reduction of a sweep batch: indices and health of every point.

    Cached, so that the same (A, f, Ts) gives the same function object: the batch's
    ``summary`` is static (a new function would compile the batch anew).
    """

    def indices_of(tr) -> dict[str, jnp.ndarray]:
        """Indices (``metrics.indices``: inf where diverged) and health verdicts; the
        batch's reference is not known here, so both readings are kept and the caller
        uses its reference's (``_INDEX_NAMES``)."""
        out: dict[str, jnp.ndarray] = {}
        kw = {"amplitude_n": amplitude_n, "frequency_hz": frequency_hz, "ts_s": ts_s}
        for reference in ("square", "sine"):
            m = jax.vmap(functools.partial(metrics.indices, reference=reference, **kw))(tr)
            out.update({k: m[k] for k in metrics.INDEX_NAMES[reference]})
            if reference == "square":
                out.update(overshoot_pct=m["overshoot_pct"], settling_s=m["settling_s"])
            out[f"{reference}_never_settled"] = m["never_settled"]
        out["finite"] = m["finite"]
        out["diverged"] = m["diverged"]
        out["diverged_at_s"] = divergence_time_s(tr)
        verdict = jax.vmap(lambda t: health.health_arrays(t, amplitude_n, frequency_hz, ts_s))(tr)
        out.update({f"health.{k}": v for k, v in verdict._asdict().items()})
        return out

    return indices_of


def _indices(
    ctrl: ControllerParams,
    depths,
    name,
    values,
    reference,
    nominal_fluid,
    devices,
    sensors,
    seed,
    summary,
    rig_plant=None,
    config: SimConfig = SimConfig(),
):
    """The model.md §13 indices of every grid point (depths[i], values[i]): one batched closed loop.

    Called at the top level, so the batch runs as ``simulate_closed_loop_batch``'s two
    programs and the result does not depend on ``devices`` (``hydrajax.closed_loop``).
    Every point draws the same sensor noise (one seed: common random numbers, so depths
    differ by the plant only).
    """
    n = depths.shape[0]
    plants, ctrl_fluid = _grid_plants(
        depths, values, rig_plant, name=name, nominal_fluid=nominal_fluid
    )
    return simulate_closed_loop_batch(
        plants,
        broadcast_batch(ctrl, n),
        broadcast_batch(reference, n),
        config=config,
        sensors=sensors,
        keys=broadcast_batch(jax.random.PRNGKey(seed), n),
        controller_fluid=ctrl_fluid,
        devices=devices,
        summary=summary,
    )


_INDEX_NAMES: dict[str, tuple[str, ...]] = {
    "sine": ("M_e_n", "mu_n", "sigma_n", "sine_never_settled"),
    "square": (
        "t_s_s",
        "e_s_pct",
        "delta_pct",
        "overshoot_pct",
        "settling_s",
        "square_never_settled",
    ),
}
"""The CSV's indices of each reference: the paper's, then the whole-run ones (a sweep's
square judges both edges; its sine the health part of "never settled")."""


def _cell(x) -> str:
    v = np.asarray(x)
    return str(bool(v)) if v.dtype == bool else repr(float(v))


def health_of(result: dict[str, Any], reference: str, i: int, j: int) -> health.Health:
    """The health verdict of grid point (depth i, second value j) of a ``sweep`` result."""
    res = result[reference]
    arrays = health.HealthArrays(
        **{k: res[f"health.{k}"][i, j] for k in health.HealthArrays._fields}
    )
    return health.verdict(arrays, result["amplitude_n"], result["frequency_hz"])


def sweep(
    ctrl: ControllerParams,
    depths_m: Sequence[float],
    references: Sequence[str] = ("sine", "square"),
    second: str | None = None,
    second_values: Sequence[float] | None = None,
    duration_s: float = 20.0,
    devices: int = 1,
    sensors: SensorParams | None = None,
    seed: int = 0,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
    rig: rig_mod.Rig | None = None,
) -> dict[str, Any]:
    """Run ``ctrl`` at every depth (x every second-parameter value), one vmap per reference.

    Args:
        ctrl: controller parameters (any kind).
        depths_m: depths, m.
        references: "sine" (M_e, mu, sigma) and/or "square" (t_s, e_s, delta).
        second: optional second parameter, a key of ``SECOND_PARAMETERS``.
        second_values: its values (required with ``second``).
        duration_s: horizon of each run, s.
        devices: shard the grid points over this many local devices
            (``hydrajax.sharding``; the grid is padded with copies of its last point to a
            multiple of ``devices``).
        sensors: sensor noise / quantisation of every run (None: ideal sensors).
        seed: noise seed, the same for every point (common random numbers).
        amplitude_n, frequency_hz: the references' A and f.
        rig: a rig file's rig (``hydrajax.rig``): its plant, its sampling period, and its
            sensors where ``sensors`` is None; None: the paper's rig, ideal sensors.

    Returns:
        {"depths_m", "second", "second_values", "amplitude_n", "frequency_hz",
        reference: {index: array (n_depth, n_second)}}; the health verdict's arrays are
        the ``health.<field>`` entries (:func:`health_of` gives one point's verdict).
    """
    depths = np.asarray(depths_m, dtype=float)
    if second is not None and second not in SECOND_PARAMETERS:
        raise ValueError(
            f"unknown sweep parameter {second!r}; choose one of {tuple(SECOND_PARAMETERS)}"
        )
    values = np.asarray([0.0] if second is None else second_values, dtype=float)
    grid_d, grid_v = (a.ravel() for a in np.meshgrid(depths, values, indexing="ij"))
    out: dict[str, Any] = {
        "depths_m": depths,
        "second": second,
        "second_values": values,
        "amplitude_n": float(amplitude_n),
        "frequency_hz": float(frequency_hz),
    }
    check_devices(devices)
    ts_s = TS_S if rig is None else float(rig.ts_s)
    config = SimConfig() if rig is None else SimConfig(ts_s=ts_s)
    rig_plant = None
    if rig is not None:
        rig_plant = (rig.template(), jnp.asarray(rig.beta_e_scale), jnp.asarray(rig.temperature_c))
        sensors = rig.sensors_unless(sensors)
    summary = _summary(float(amplitude_n), float(frequency_hz), ts_s)
    for ref_name in references:
        ref = make_reference(ref_name, duration_s, ts_s, amplitude_n, frequency_hz)
        res = jax.device_get(
            _indices(
                ctrl,
                jnp.asarray(grid_d),
                second,
                jnp.asarray(grid_v),
                ref,
                second == "beta_scale",
                devices,
                sensors,
                seed,
                summary,
                rig_plant,
                config,
            )
        )
        out[ref_name] = {k: np.asarray(v).reshape(len(depths), len(values)) for k, v in res.items()}
    return out


def write_sweep(results: dict[str, dict[str, Any]], out_dir: str) -> list[str]:
    """CSV (one row per gain set, depth, second value) and PNGs of the indices vs depth.

    Args:
        results: label -> output of ``sweep`` (all with the same grid).
        out_dir: folder, created if missing.  Files are written atomically.

    Returns:
        Paths written.
    """
    import csv
    import io
    import os

    os.makedirs(out_dir, exist_ok=True)
    first = next(iter(results.values()))
    depths, second, values = first["depths_m"], first["second"], first["second_values"]
    refs = [r for r in ("sine", "square") if r in first]
    index_names = _INDEX_NAMES
    buf = io.StringIO()
    w = csv.writer(buf)
    header = ["gains", "depth_m"] + ([second] if second else [])
    header += [k if k.startswith(f"{r}_") else f"{r}_{k}" for r in refs for k in index_names[r]]
    header += ["finite"] + [f"{r}_diverged_at_s" for r in refs]
    header += [f"{r}_{c}" for r in refs for c in ("healthy", "health_reasons")]
    w.writerow(header)
    for label, res in results.items():
        for i, z in enumerate(depths):
            for j, v in enumerate(values):
                row = [label, f"{z:g}"] + ([f"{v:g}"] if second else [])
                row += [_cell(res[r][k][i, j]) for r in refs for k in index_names[r]]
                row.append(str(all(bool(res[r]["finite"][i, j]) for r in refs)))
                # Empty: never diverged.
                for r in refs:
                    t_div = float(res[r]["diverged_at_s"][i, j])
                    row.append(repr(t_div) if np.isfinite(t_div) else "")
                for r in refs:
                    verdict = health_of(res, r, i, j)
                    row += [str(verdict.healthy), health.reasons_text(verdict)]
                w.writerow(row)
    paths = []
    csv_path = os.path.join(out_dir, "sweep.csv")
    files.write_text(csv_path, buf.getvalue())
    paths.append(csv_path)
    panels = [
        (r, k) for r in refs for k in ({"sine": ("M_e_n", "sigma_n"), "square": ("t_s_s",)}[r])
    ]
    labels = {"M_e_n": "sine M_e (N)", "sigma_n": "sine sigma (N)", "t_s_s": "square t_s (s)"}
    fig = plotting.figure((7.5, 2.4 * len(panels)), layout="tight")
    axes = np.atleast_1d(fig.subplots(len(panels), 1, sharex=True))
    any_sick = False
    for ax, (r, k) in zip(axes, panels, strict=True):
        for label, res in results.items():
            for j, v in enumerate(values):
                y = np.where(np.isfinite(res[r][k][:, j]), res[r][k][:, j], np.nan)
                name = label if second is None else f"{label}, {second} = {v:g}"
                ax.plot(depths, y, ".-", ms=3, lw=1, label=name)
                sick = ~np.asarray(res[r]["health.healthy"][:, j], bool)
                if np.any(sick):
                    ax.plot(depths[sick], y[sick], "x", color="tab:red", ms=6, label="_")
                    any_sick = True
        ax.set_ylabel(labels[k])
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("working depth (m)")
    note = "; red x: unhealthy (sweep.csv gives the reasons)" if any_sick else ""
    fig.suptitle(f"depth sweep (gaps: never settled or diverged{note})", fontsize=10)
    png = os.path.join(out_dir, "sweep.png")
    plotting.save(fig, png, dpi=120)
    paths.append(png)
    return paths

"""Reproduce the paper's comparison (section 5.4, Tables 3-4, Figs 8-22) in simulation.

``run_comparison`` runs every controller of a gain-set dictionary at every depth on every
reference.  Per controller it makes ONE jitted call that ``vmap``s the closed loop over depths
(``vmap(plant_params_at_depth)``) and over the stacked references, and computes the model.md §13
indices on the true force (load cell) and on the fed-back pipeline-model force.  A controller
kind is static (it selects code), so three kinds cost three compilations and three calls.

``write_report`` turns a result into the Table 3 / Table 4 analogues (markdown), a long-form
CSV and four figures, each written atomically (temp file + ``os.replace``).

Result layout (all numpy)::

    result["trajectories"][name][reference]      Trajectory, leaves (n_depth, K)
    result["metrics"][name][reference][on][idx]  (n_depth,), on in ("true", "estimated")
    result["finite"][name][reference][on]        (n_depth,) bool: the force stayed finite
    result["diagnostics"][name][reference][key]  (n_depth,), see ``DIAGNOSTICS``

Display conventions (the paper's): a settling time that never happens prints as ">10"
(the phase length), a run that left the finite numbers prints as "diverged"; NaN is never
printed.  Engineering units (kN, mm/s) appear only in the figures (STYLE 1).
"""

from __future__ import annotations

import csv
import functools
import io
import math
import os
import sys
import time
from collections.abc import Mapping, Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import files, plotting
from hydrajax import health as health_mod
from hydrajax import metrics as metrics_mod
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import Trajectory, simulate_closed_loop_batch
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams
from hydrajax.control.sensors import SensorParams
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import (
    AMPLITUDE_N,
    FREQUENCY_HZ,
    REFERENCES,
    Reference,
    make_reference,
)
from hydrajax.simulate import SimConfig

PAPER_DEPTHS_M: tuple[float, ...] = (0.0, 4500.0, 11000.0)
PAPER_OILS: tuple[str, ...] = ("10#", "32#", "150#")  # lab oils that emulate those depths
LABELS: dict[str, str] = {"pi": "PI", "eabc": "EABC", "efabc": "EFABC"}
SQUARE_INDICES: tuple[str, ...] = metrics_mod.INDEX_NAMES["square"]
SINE_INDICES: tuple[str, ...] = metrics_mod.INDEX_NAMES["sine"]
ON: tuple[str, ...] = ("true", "estimated")

# Steady-oscillation diagnostics over the last TAIL_S of each run (limit cycles show there).
TAIL_S = 5.0
DIAGNOSTICS: tuple[str, ...] = (
    "tail_sigma_n",  # std(F - r) over the tail, N
    "tail_dominant_hz",  # frequency of the largest non-DC FFT line of F - r over the tail
    "u_tail_sigma_ma",  # std of the applied command over the tail (chattering)
    "saturated_frac",  # fraction of samples with |u_raw| > u_max, whole run
)

# Paper Table 3 (square) and Table 4 (sine), experiment; None = printed "-".
PAPER_TABLE3: dict[str, tuple[tuple[float | None, ...], ...]] = {
    "pi": ((4.24, 3.81, 8.65), (math.inf, None, None), (math.inf, None, None)),
    "eabc": ((3.50, 4.72, 4.99), (math.inf, None, None), (5.29, 6.25, -1.78)),
    "efabc": ((2.24, 3.16, 6.19), (1.31, 1.13, 5.89), (5.88, 0.60, -4.22)),
}
PAPER_TABLE4: dict[str, tuple[tuple[float, ...], ...]] = {
    "pi": ((243.52, -1.59, 103.83), (613.15, -13.88, 340.91), (1027.30, -122.70, 264.32)),
    "eabc": ((237.65, -86.36, 133.65), (1373.89, 60.82, 561.02), (1100.31, 34.49, 313.21)),
    "efabc": ((175.28, -115.36, 147.08), (430.99, 37.84, 200.93), (525.81, -35.28, 276.15)),
}

_HEADERS = {
    "t_s_s": "t_s (s)",
    "e_s_pct": "e_s (%)",
    "delta_pct": "δ (%)",
    "M_e_n": "M_e (N)",
    "mu_n": "μ (N)",
    "sigma_n": "σ (N)",
    "tail_sigma_n": f"σ last {TAIL_S:g} s (N)",
    "tail_dominant_hz": "dominant f (Hz)",
    "u_tail_sigma_ma": f"σ_u last {TAIL_S:g} s (mA)",
    "saturated_frac": "saturated (%)",
}
# A run oscillates if its tail error std exceeds the settling band (5 % of A).
OSCILLATION_SIGMA_N = metrics_mod.SETTLING_BAND * AMPLITUDE_N
TRACKING_Y_CAP = 3.0  # tracking plots show at most +-3 A (a limit cycle would flatten the rest)
MAX_PNG_BYTES = 200_000
PNG_DPI = 100


# ----------------------------------------------------------------------------------------
# Running the comparison
# ----------------------------------------------------------------------------------------


def _amplitude(result: Mapping[str, Any]) -> float:
    return float(result.get("amplitude_n", AMPLITUDE_N))


def _frequency(result: Mapping[str, Any]) -> float:
    return float(result.get("frequency_hz", FREQUENCY_HZ))


def _phase(result: Mapping[str, Any]) -> float:
    return square_phase_s(result["duration_s"], _frequency(result))


def square_phase_s(duration_s: float, frequency_hz: float = FREQUENCY_HZ) -> float:
    """Length of the first rising phase inside the horizon, s (10 s for the full run)."""
    return min(0.5 / frequency_hz, duration_s)


@functools.partial(
    jax.jit, static_argnames=("reference_names", "amplitude_n", "frequency_hz", "ts_s")
)
def _indices_of(
    traj: Trajectory,
    reference_names: tuple[str, ...],
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
    ts_s: float = 0.01,
) -> dict:
    """The model.md §13 indices [ref][on][name] -> (n_depth,) of a (n_ref, n_depth, K) trajectory.

    Each [ref] also holds "health": the ``health.HealthArrays`` of every depth.
    """
    mets = {}
    kw = {"amplitude_n": amplitude_n, "frequency_hz": frequency_hz}
    for i, name in enumerate(reference_names):
        tr = jax.tree_util.tree_map(lambda x, i=i: x[i], traj)
        mets[name] = {
            on: jax.vmap(functools.partial(metrics_mod.indices, reference=name, force=force, **kw))(
                tr
            )
            for on, force in (("true", "force_n"), ("estimated", "force_pipeline_n"))
        }
        mets[name]["health"] = jax.vmap(
            lambda t: health_mod.health_arrays(t, amplitude_n, frequency_hz, ts_s)
        )(tr)
    return mets


def _batched_kind(
    plants: Any,
    ctrl: ControllerParams,
    refs: Reference,
    config: SimConfig,
    reference_names: tuple[str, ...],
    sensors: SensorParams | None = None,
    seed: int = 0,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
) -> tuple[Trajectory, dict]:
    """All (reference, depth) runs of one controller, in one batch, and their indices.

    Args:
        plants: PlantParams with a leading depth axis (n_depth,).
        ctrl: one controller (its static kind picks the compiled code).
        refs: references stacked on a leading axis, leaves (n_ref, K).
        config: sampling settings.
        reference_names: names of the stacked references, in order (static).
        sensors, seed: sensor noise of every run, and its seed (the same for every run).
        amplitude_n, frequency_hz: the references' A and f (indices and health).

    Returns:
        (Trajectory with leaves (n_ref, n_depth, K), indices [ref][on][name] -> (n_depth,)).
    """
    n_ref = len(reference_names)
    n_depth = jax.tree_util.tree_leaves(plants)[0].shape[0]
    # Flatten (reference, depth) into one batch for the batch-last closed loop.
    flat_plants = jax.tree_util.tree_map(
        lambda x: jnp.broadcast_to(x, (n_ref, *x.shape)).reshape(-1, *x.shape[1:]), plants
    )
    flat_refs = jax.tree_util.tree_map(lambda x: jnp.repeat(x, n_depth, axis=0), refs)
    n = n_ref * n_depth
    traj = simulate_closed_loop_batch(
        flat_plants,
        broadcast_batch(ctrl, n),
        flat_refs,
        config,
        sensors=sensors,
        keys=broadcast_batch(jax.random.PRNGKey(seed), n),
    )
    traj = jax.tree_util.tree_map(lambda x: x.reshape(n_ref, n_depth, *x.shape[1:]), traj)
    return traj, _indices_of(
        traj, reference_names, float(amplitude_n), float(frequency_hz), float(config.ts_s)
    )


def _diagnostics(traj: Trajectory, ts_s: float) -> dict[str, np.ndarray]:
    """Tail oscillation and saturation indices of one batch (leaves (n_depth, K)), numpy."""
    err = np.asarray(traj.force_n) - np.asarray(traj.force_ref_n)
    u = np.asarray(traj.u_ma)
    n_tail = max(2, min(err.shape[-1], int(round(TAIL_S / ts_s))))
    tail = err[:, -n_tail:]
    finite = np.all(np.isfinite(err), axis=-1)
    with np.errstate(invalid="ignore", over="ignore"):
        spec = np.abs(np.fft.rfft(tail - tail.mean(axis=-1, keepdims=True), axis=-1))
        freqs = np.fft.rfftfreq(n_tail, ts_s)
        dominant = freqs[1:][np.argmax(np.nan_to_num(spec[:, 1:], nan=0.0), axis=-1)]
        out = {
            "tail_sigma_n": np.std(tail, axis=-1),
            "tail_dominant_hz": dominant,
            "u_tail_sigma_ma": np.std(u[:, -n_tail:], axis=-1),
            "saturated_frac": np.mean(np.asarray(traj.saturated, dtype=float), axis=-1),
        }
    # A diverged run has no meaningful tail: mark it inf (printed "diverged"), never NaN.
    return {k: np.where(finite, v, np.inf) for k, v in out.items()}


def run_comparison(
    gain_sets: Mapping[str, ControllerParams],
    depths_m: Sequence[float] = PAPER_DEPTHS_M,
    references: Sequence[str] = REFERENCES,
    duration_s: float = 20.0,
    config: SimConfig = SimConfig(),
    progress: bool = True,
    sensors: SensorParams | None = None,
    seed: int = 0,
    amplitude_n: float = AMPLITUDE_N,
    frequency_hz: float = FREQUENCY_HZ,
    rig: Any = None,
) -> dict[str, Any]:
    """Every controller x depth x reference, one jitted batched call per controller.

    Args:
        gain_sets: controller name (normally its kind: "pi", "eabc", "efabc") -> parameters.
        depths_m: working depths, m (the plant and the controller's model follow model.md §1).
        references: reference names ("square", "sine"), each of ``duration_s``.
        duration_s: horizon, s (the paper's: one 20 s period of the 0.05 Hz references).
        config: sampling period and RK4 substeps (model.md §6-7 defaults).
        progress: print one line per batched call (name, seconds) to stderr.
        sensors: sensor noise / quantisation of every run (None: ideal sensors).
        seed: its seed, the same for every run (common random numbers).
        amplitude_n, frequency_hz: the references' A and f.
        rig: a rig file's ``hydrajax.rig.Rig``: its plant at every depth
            (``config`` should carry its sampling period); None: the paper's rig.

    Returns:
        Dict described in the module docstring, plus "names", "depths_m", "references",
        "duration_s", "ts_s", "amplitude_n", "frequency_hz", "wall_s" (seconds per
        batched call), "gain_sets" and "health" ([name][reference]: a
        ``health.Health`` per depth).
    """
    if not gain_sets:
        raise ValueError("gain_sets is empty")
    references = tuple(references)
    for r in references:
        if r not in REFERENCES:
            raise ValueError(f"unknown reference {r!r}; choose from {REFERENCES}")
    if len(set(references)) != len(references):
        raise ValueError(f"references repeat: {references}")
    depths = np.asarray(depths_m, dtype=float).reshape(-1)
    ts_s = float(config.ts_s)
    if rig is None or rig.is_paper():
        plants = jax.vmap(plant_params_at_depth)(jnp.asarray(depths))
    else:
        plants = jax.vmap(rig.plant_params)(jnp.asarray(depths))
    sampled = [make_reference(r, duration_s, ts_s, amplitude_n, frequency_hz) for r in references]
    refs = jax.tree_util.tree_map(lambda *xs: jnp.stack(xs), *sampled)

    result: dict[str, Any] = {
        "names": tuple(gain_sets),
        "depths_m": depths,
        "references": references,
        "duration_s": float(duration_s),
        "ts_s": ts_s,
        "amplitude_n": float(amplitude_n),
        "frequency_hz": float(frequency_hz),
        "health": {},
        "gain_sets": dict(gain_sets),
        "trajectories": {},
        "metrics": {},
        "finite": {},
        "diagnostics": {},
        "wall_s": {},
    }
    for name, ctrl in gain_sets.items():
        if not isinstance(ctrl, ControllerParams):
            raise TypeError(f"gain_sets[{name!r}] is {type(ctrl).__name__}, not ControllerParams")
        t0 = time.perf_counter()
        traj, mets = jax.block_until_ready(
            _batched_kind(
                plants,
                ctrl,
                refs,
                config,
                reference_names=references,
                sensors=sensors,
                seed=seed,
                amplitude_n=amplitude_n,
                frequency_hz=frequency_hz,
            )
        )
        wall = time.perf_counter() - t0
        result["wall_s"][name] = wall
        if progress:
            print(
                f"run_comparison: {name} ({ctrl.kind}): {len(references)} references x "
                f"{depths.size} depths x {duration_s:g} s in {wall:.1f} s (incl. compile)",
                file=sys.stderr,
                flush=True,
            )
        traj_np = jax.tree_util.tree_map(np.asarray, traj)
        result["trajectories"][name] = {}
        result["metrics"][name] = {}
        result["finite"][name] = {}
        result["diagnostics"][name] = {}
        result["health"][name] = {}
        for i, ref in enumerate(references):
            tr = jax.tree_util.tree_map(lambda x, i=i: x[i], traj_np)
            result["trajectories"][name][ref] = tr
            result["metrics"][name][ref] = {
                on: {k: np.asarray(mets[ref][on][k]) for k in metrics_mod.INDEX_NAMES[ref]}
                for on in ON
            }
            result["finite"][name][ref] = {on: np.asarray(mets[ref][on]["finite"]) for on in ON}
            result["diagnostics"][name][ref] = _diagnostics(tr, ts_s)
            result["health"][name][ref] = health_mod.verdicts(
                mets[ref]["health"], amplitude_n, frequency_hz
            )
    return result


# ----------------------------------------------------------------------------------------
# Formatting
# ----------------------------------------------------------------------------------------


def controller_label(name: str) -> str:
    """Display name of a controller ("efabc" -> "EFABC")."""
    return LABELS.get(name, name)


def depth_label(depth_m: float) -> str:
    """Display depth ("11,000 m")."""
    return f"{depth_m:,.0f} m"


def ordered_names(result: Mapping[str, Any]) -> list[str]:
    """Controllers in the paper's row order (PI, EABC, EFABC), then any others."""
    names = list(result["names"])
    known = [k for k in CONTROLLER_KINDS if k in names]
    return known + [n for n in names if n not in known]


def format_value(index: str, value: float, finite: bool, phase_s: float = 10.0) -> str:
    """One table cell: ">10" for a settling that never happens, "diverged", never "nan".

    "n/a" marks an index that is undefined for a finite run (e.g. e_s when the horizon ends
    before the last second of the square's first phase).

    Args:
        index: index name (``SQUARE_INDICES``, ``SINE_INDICES`` or ``DIAGNOSTICS``).
        value: its value.
        finite: whether the run stayed finite.
        phase_s: length of the square's first phase (what ">..." refers to).
    """
    v = float(value)
    if not finite:
        return "diverged"
    if math.isnan(v):
        return "n/a"
    if math.isinf(v):
        if index == "e_s_pct":  # metrics: inf e_s = the horizon has no last second of phase
            return "n/a"
        return f">{phase_s:g}" if index == "t_s_s" else "diverged"
    if index == "t_s_s":
        return f"{v:.2f}"
    if index in ("e_s_pct", "tail_dominant_hz"):
        return f"{v:.2f}"
    if index == "delta_pct":
        return f"{v:+.2f}"
    if index == "mu_n":
        return f"{v:+.1f}"
    if index == "saturated_frac":
        return f"{100.0 * v:.1f}"
    if index == "u_tail_sigma_ma":
        return f"{v:.3f}"
    return f"{v:.1f}"


def _markdown(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _index_table(result: Mapping[str, Any], reference: str, indices: tuple[str, ...], on: str):
    depths = result["depths_m"]
    phase = _phase(result)
    header = ["controller"] + [f"{_HEADERS[i]} {depth_label(d)}" for d in depths for i in indices]
    rows = []
    for name in ordered_names(result):
        m = result["metrics"][name][reference][on]
        fin = result["finite"][name][reference][on]
        rows.append(
            [controller_label(name)]
            + [
                format_value(i, m[i][d], bool(fin[d]), phase)
                for d in range(depths.size)
                for i in indices
            ]
        )
    return _markdown(header, rows)


def _paper_table(table: Mapping[str, tuple], indices: tuple[str, ...]) -> str:
    header = ["controller (paper)"] + [
        f"{_HEADERS[i]} {depth_label(d)} ({oil})"
        for d, oil in zip(PAPER_DEPTHS_M, PAPER_OILS, strict=True)
        for i in indices
    ]
    rows = []
    for kind in CONTROLLER_KINDS:
        cells = [controller_label(kind)]
        for per_depth in table[kind]:
            for i, v in zip(indices, per_depth, strict=True):
                cells.append("-" if v is None else format_value(i, v, True))
        rows.append(cells)
    return _markdown(header, rows)


def _same_depths_as_paper(result: Mapping[str, Any]) -> bool:
    d = np.asarray(result["depths_m"])
    return d.shape == (len(PAPER_DEPTHS_M),) and bool(np.allclose(d, PAPER_DEPTHS_M))


def table3_markdown(result: Mapping[str, Any], on: str = "true") -> str:
    """Table 3 analogue (square, first rising phase): rows controllers, t_s / e_s / δ by depth.

    Args:
        result: output of ``run_comparison`` (must contain the "square" reference).
        on: "true" (load-cell force) or "estimated" (pipeline-model force).
    """
    return _index_table(result, "square", SQUARE_INDICES, on)


def table4_markdown(result: Mapping[str, Any], on: str = "true") -> str:
    """Table 4 analogue (sine, whole run): rows controllers, M_e / μ / σ by depth."""
    return _index_table(result, "sine", SINE_INDICES, on)


def health_cell(verdict: health_mod.Health) -> str:
    """'healthy', or 'UNHEALTHY: reason; reason' (a table cell, a CSV value)."""
    return "healthy" if verdict.healthy else "UNHEALTHY: " + health_mod.reasons_text(verdict)


def diagnostics_markdown(result: Mapping[str, Any], reference: str = "sine") -> str:
    """Limit-cycle diagnostics of one reference: tail error std, dominant f, σ_u, saturation,
    and the health verdict (``hydrajax.health``)."""
    depths = result["depths_m"]
    header = ["controller", "depth"] + [_HEADERS[k] for k in DIAGNOSTICS] + ["health"]
    rows = []
    for name in ordered_names(result):
        diag = result["diagnostics"][name][reference]
        fin = result["finite"][name][reference]["true"]
        verdicts = result["health"][name][reference]
        for d, depth in enumerate(depths):
            rows.append(
                [controller_label(name), depth_label(depth)]
                + [format_value(k, diag[k][d], bool(fin[d])) for k in DIAGNOSTICS]
                + [health_cell(verdicts[d])]
            )
    return _markdown(header, rows)


def unhealthy_runs(result: Mapping[str, Any]) -> list[str]:
    """'EFABC sine 11,000 m: reason; ...' for every run whose verdict is unhealthy."""
    out = []
    for name in ordered_names(result):
        for ref in result["references"]:
            for depth, verdict in zip(result["depths_m"], result["health"][name][ref], strict=True):
                if not verdict.healthy:
                    out.append(
                        f"{controller_label(name)} {ref} {depth_label(depth)}: "
                        + health_mod.reasons_text(verdict)
                    )
    return out


def _report_markdown(
    result: Mapping[str, Any], title: str, paper_note: str | None, reference: str
) -> str:
    """Full table3.md / table4.md text: true and estimated force, paper values, notes."""
    square = reference == "square"
    table = table3_markdown if square else table4_markdown
    what = (
        f"square reference (Table 3 analogue): first rising phase "
        f"[0, {_phase(result):g} s) of the ±{_amplitude(result):g} N, "
        f"{_frequency(result):g} Hz square wave"
        if square
        else f"sine reference (Table 4 analogue): {_amplitude(result):g} N, "
        f"{_frequency(result):g} Hz, "
        f"error F - r over [0, {result['duration_s']:g} s)"
    )
    out = [f"# {title}: {what}\n"]
    if reference not in result["references"]:
        out.append(f"The {reference} reference was not run.\n")
        return "\n".join(out)
    defs = (
        't_s: time after which |F - r| <= 5 % of A for the rest of the phase (">10": never); '
        "e_s: |mean(F - r)| over the phase's last 1 s, % of A; δ: (max F - A)/A, % (model.md §13)."
        if square
        else "M_e = max |F - r|, μ = mean(F - r), σ = std(F - r), in N (model.md §13)."
    )
    out.append(defs + ' "diverged": the run left the finite numbers.\n')
    out.append("## On the true force (load cell)\n")
    out.append(table(result, "true"))
    out.append("## On the pipeline-model force estimate (the force that is fed back)\n")
    out.append(table(result, "estimated"))
    if _same_depths_as_paper(result):
        out.append(
            "## Paper (experiment; depths emulated by the lab oils 10#, 32#, 150#)\n\n"
            'Printed "-": the paper gives no value (the response did not settle).\n'
        )
        out.append(
            _paper_table(PAPER_TABLE3, SQUARE_INDICES)
            if square
            else _paper_table(PAPER_TABLE4, SINE_INDICES)
        )
    if paper_note:
        out.append(paper_note.rstrip() + "\n")
    return "\n".join(out)


def _ordering(values: list[tuple[str, float, str]]) -> str:
    """'A < B = C' from (label, value, shown) triples; inf (diverged / never) sorts last."""
    vals = sorted(values, key=lambda x: (x[1], x[0]))
    parts = [f"{vals[0][0]} ({vals[0][2]})"]
    for prev, cur in zip(vals, vals[1:], strict=False):
        same = prev[1] == cur[1] or (
            math.isfinite(prev[1]) and math.isclose(prev[1], cur[1], rel_tol=1e-9)
        )
        parts.append(("= " if same else "< ") + f"{cur[0]} ({cur[2]})")
    return " ".join(parts)


def summary_sentence(result: Mapping[str, Any], on: str = "true") -> str:
    """Ordering of the controllers per depth by sine M_e and by square t_s (smaller first).

    Example: "0 m: EFABC (125.8 N) < EABC (127.9 N) < PI (243.5 N) by sine M_e; ...".
    """
    phase = _phase(result)
    clauses = []
    for d, depth in enumerate(result["depths_m"]):
        parts = []
        for ref, idx, unit, what in (
            ("sine", "M_e_n", " N", "sine M_e"),
            ("square", "t_s_s", " s", "square t_s"),
        ):
            if ref not in result["references"]:
                continue
            vals = []
            for name in ordered_names(result):
                fin = bool(result["finite"][name][ref][on][d])
                v = float(result["metrics"][name][ref][on][idx][d]) if fin else math.inf
                shown = format_value(idx, v, fin, phase)
                vals.append((controller_label(name), v, shown + (unit if math.isfinite(v) else "")))
            parts.append(f"{_ordering(vals)} by {what}")
        clauses.append(f"{depth_label(depth)}: " + "; ".join(parts))
    return ". ".join(clauses) + "."


def metrics_rows(result: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Long-form rows (controller, depth_m, reference, metric, value, on, status).

    ``status`` is "ok", "not_settled" (t_s = inf; value "inf"), "diverged" (value empty) or
    "undefined" (value empty: e.g. e_s when the horizon ends before the phase's last second),
    so that no NaN reaches the CSV.  Diagnostics are rows with on = "true".
    """
    rows = []
    for name in ordered_names(result):
        for ref in result["references"]:
            items = [(on, result["metrics"][name][ref][on]) for on in ON]
            items.append(("true", result["diagnostics"][name][ref]))
            for on, table in items:
                fin = result["finite"][name][ref][on]
                for metric, vals in table.items():
                    for d, depth in enumerate(result["depths_m"]):
                        v = float(vals[d])
                        if not fin[d] or (math.isinf(v) and metric not in ("t_s_s", "e_s_pct")):
                            status, value = "diverged", ""
                        elif math.isnan(v) or (math.isinf(v) and metric == "e_s_pct"):
                            status, value = "undefined", ""
                        elif math.isinf(v):
                            status, value = "not_settled", "inf"
                        else:
                            status, value = "ok", repr(v)
                        rows.append(
                            {
                                "controller": name,
                                "depth_m": f"{depth:g}",
                                "reference": ref,
                                "metric": metric,
                                "value": value,
                                "on": on,
                                "status": status,
                            }
                        )
            for depth, verdict in zip(result["depths_m"], result["health"][name][ref], strict=True):
                rows.append(
                    {
                        "controller": name,
                        "depth_m": f"{depth:g}",
                        "reference": ref,
                        "metric": "healthy",
                        "value": str(verdict.healthy),
                        "on": "true",
                        "status": "ok" if verdict.healthy else "unhealthy",
                    }
                )
    return rows


# ----------------------------------------------------------------------------------------
# Figures
# ----------------------------------------------------------------------------------------

_COLORS = {"pi": "tab:blue", "eabc": "tab:orange", "efabc": "tab:green"}
# EFABC often lies on EABC (it is EABC plus gain scheduling): dashed, so that both show.
_DASHES = {"efabc": (0, (4, 2))}
N_PER_KN = 1e3
MM_PER_M = 1e3


def _figure(n_rows: int, n_cols: int, width_in: float = 10.0, row_in: float = 2.4):
    fig = plotting.figure((width_in, 0.6 + row_in * n_rows))
    axes = fig.subplots(n_rows, n_cols, sharex=True, squeeze=False)
    return fig, axes


def _robust_limits(curves: list[np.ndarray], pad: float = 0.08) -> tuple[float, float] | None:
    """y-limits covering every finite sample (None if nothing is finite)."""
    finite = [c[np.isfinite(c)] for c in curves]
    finite = [c for c in finite if c.size]
    if not finite:
        return None
    lo = min(float(c.min()) for c in finite)
    hi = max(float(c.max()) for c in finite)
    span = max(hi - lo, 1e-12)
    return lo - pad * span, hi + pad * span


def _pick_run(result: Mapping[str, Any]) -> tuple[str, str]:
    """The run shown in the estimator figures: EFABC on the square, as the paper does."""
    names = ordered_names(result)
    name = "efabc" if "efabc" in names else names[-1]
    ref = "square" if "square" in result["references"] else result["references"][0]
    return name, ref


def _rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if x.size else math.inf


def plot_tracking(result: Mapping[str, Any], reference: str, title: str):
    """(a) rows = depths: r and F of every controller (kN), and the error F - r (N).

    Controllers that oscillate (tail error std > 5 % of A, ``OSCILLATION_SIGMA_N`` at the
    paper's A) are drawn behind
    the others, translucent, and named so in the error panel's legend; the axes are capped at
    ``TRACKING_Y_CAP`` x A so that such a band does not flatten the other curves.
    """
    depths = result["depths_m"]
    fig, axes = _figure(depths.size, 2)
    names = ordered_names(result)
    cap = TRACKING_Y_CAP * _amplitude(result)
    oscillating_n = metrics_mod.SETTLING_BAND * _amplitude(result)
    for d, depth in enumerate(depths):
        ax_f, ax_e = axes[d]
        tr0 = result["trajectories"][names[0]][reference]
        t = tr0.t_s[d]
        ax_f.plot(t, tr0.force_ref_n[d] / N_PER_KN, "k--", lw=1.0, label="reference r", zorder=9)
        sigma = {n: float(result["diagnostics"][n][reference]["tail_sigma_n"][d]) for n in names}
        # Largest steady oscillation first, i.e. at the back.
        for z, name in enumerate(sorted(names, key=lambda n: -sigma[n])):
            tr = result["trajectories"][name][reference]
            fin = bool(result["finite"][name][reference]["true"][d])
            osc = (not fin) or sigma[name] > oscillating_n
            lab = controller_label(name)
            if not fin:
                lab += " (diverged)"
            elif osc:
                lab += f" (oscillating, σ last {TAIL_S:g} s = {sigma[name]:.0f} N)"
            style = {
                "color": _COLORS.get(name),
                "ls": _DASHES.get(name, "-"),
                "zorder": 2 + z,
                "alpha": 0.55 if osc else 1.0,
            }
            ax_f.plot(t, tr.force_n[d] / N_PER_KN, lw=0.9, label=controller_label(name), **style)
            ax_e.plot(t, tr.force_n[d] - tr.force_ref_n[d], lw=0.8, label=lab, **style)
        ax_e.axhline(0.0, color="k", lw=0.5)
        if reference == "square":
            band = metrics_mod.SETTLING_BAND * _amplitude(result)
            for s in (band, -band):
                ax_e.axhline(s, color="grey", lw=0.6, ls=":")
        errs = [result["trajectories"][n][reference].force_n[d] - tr0.force_ref_n[d] for n in names]
        forces = [result["trajectories"][n][reference].force_n[d] for n in names]
        for ax, curves, unit in ((ax_e, errs, 1.0), (ax_f, forces, N_PER_KN)):
            lim = _robust_limits([np.clip(c, -cap, cap) / unit for c in curves])
            if lim is not None:
                ax.set_ylim(*lim)
        ax_f.set_ylabel(f"{depth_label(depth)}\nforce (kN)")
        ax_e.set_ylabel("error F - r (N)")
        # Legend per row only where a controller oscillates (its label says so).
        if any(sigma[n] > oscillating_n for n in names):
            ax_e.legend(loc="upper right", fontsize=7, framealpha=0.9)
        for ax in (ax_f, ax_e):
            ax.grid(True, alpha=0.4)
    axes[0, 0].set_title("force tracking", fontsize=10)
    axes[0, 1].set_title(
        "tracking error" + (" (dotted: ±5 % A settling band)" if reference == "square" else ""),
        fontsize=10,
    )
    handles, labels = axes[0, 0].get_legend_handles_labels()
    order = [labels.index("reference r")] + [labels.index(controller_label(n)) for n in names]
    axes[0, 0].legend(
        [handles[i] for i in order], [labels[i] for i in order], loc="best", fontsize=8, ncol=2
    ).set_zorder(20)
    for ax in axes[-1]:
        ax.set_xlabel("time t (s)")
    fig.suptitle(f"{title}: {reference} reference, true force (load cell)", fontsize=11)
    return fig


def plot_velocity_estimate(result: Mapping[str, Any], title: str):
    """(b) ESO velocity v_hat vs true piston velocity per depth (paper Figs 12, 14, 16)."""
    name, ref = _pick_run(result)
    depths = result["depths_m"]
    fig, axes = _figure(depths.size, 1, width_in=9.0, row_in=2.2)
    tr = result["trajectories"][name][ref]
    for d, depth in enumerate(depths):
        ax = axes[d, 0]
        v = tr.v_p_m_per_s[d] * MM_PER_M
        vh = tr.v_hat_m_per_s[d] * MM_PER_M
        ax.plot(tr.t_s[d], v, color="k", lw=1.0, label="true velocity")
        ax.plot(
            tr.t_s[d],
            vh,
            color="tab:red",
            lw=0.9,
            ls="--",
            label=f"ESO estimate (rms error {_rms(vh - v):.3g} mm/s)",
        )
        ax.legend(loc="upper right", fontsize=8)
        lim = _robust_limits([v, vh])
        if lim is not None:
            ax.set_ylim(*lim)
        ax.set_ylabel(f"{depth_label(depth)}\nvelocity (mm/s)")
        ax.grid(True, alpha=0.4)
    axes[-1, 0].set_xlabel("time t (s)")
    fig.suptitle(
        f"{title}: piston velocity, {controller_label(name)} on the {ref} reference", fontsize=11
    )
    return fig


def plot_force_estimate(result: Mapping[str, Any], title: str):
    """(c) valve-port force vs pipeline-model force vs true force, and their errors (Figs 8-10)."""
    name, ref = _pick_run(result)
    depths = result["depths_m"]
    fig, axes = _figure(depths.size, 2)
    tr = result["trajectories"][name][ref]
    for d, depth in enumerate(depths):
        ax_f, ax_e = axes[d]
        t = tr.t_s[d]
        f_true, f_pipe, f_port = tr.force_n[d], tr.force_pipeline_n[d], tr.force_valve_port_n[d]
        ax_f.plot(t, f_true / N_PER_KN, color="k", lw=1.2, label="true (load cell)")
        ax_f.plot(t, f_pipe / N_PER_KN, color="tab:green", lw=0.9, ls="--", label="pipeline model")
        ax_f.plot(t, f_port / N_PER_KN, color="tab:purple", lw=0.8, label="valve-port pressures")
        e_pipe, e_port = f_pipe - f_true, f_port - f_true
        lab_port = f"valve-port - true (rms {_rms(e_port):.3g} N)"
        lab_pipe = f"pipeline model - true (rms {_rms(e_pipe):.3g} N)"
        ax_e.plot(t, e_port, color="tab:purple", lw=0.8, label=lab_port)
        ax_e.plot(t, e_pipe, color="tab:green", lw=0.9, label=lab_pipe)
        ax_e.legend(loc="upper right", fontsize=8)
        ax_e.axhline(0.0, color="k", lw=0.5)
        lim = _robust_limits([e_pipe, e_port])
        if lim is not None:
            ax_e.set_ylim(*lim)
        ax_f.set_ylabel(f"{depth_label(depth)}\nforce (kN)")
        ax_e.set_ylabel("force error (N)")
        for ax in (ax_f, ax_e):
            ax.grid(True, alpha=0.4)
    axes[0, 0].set_title("force: true vs estimates", fontsize=10)
    axes[0, 1].set_title("estimate - true force", fontsize=10)
    axes[0, 0].legend(loc="best", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time t (s)")
    fig.suptitle(
        f"{title}: force feedback, {controller_label(name)} on the {ref} reference", fontsize=11
    )
    return fig


# ----------------------------------------------------------------------------------------
# Writing
# ----------------------------------------------------------------------------------------


def write_report(
    result: Mapping[str, Any], out_dir: str | os.PathLike, title: str, paper_note: str | None
) -> list[str]:
    """Tables, CSV and figures of one comparison, each written atomically.

    Args:
        result: output of ``run_comparison``.
        out_dir: folder (created if missing).
        title: heading of the tables and figures (e.g. the gain-set name).
        paper_note: optional text appended to table3.md and table4.md.

    Returns:
        Paths written: table3.md, table4.md, diagnostics.md, metrics.csv,
        tracking_<reference>.png per reference run, velocity_estimate.png, force_estimate.png.
    """
    out_dir = os.fspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    written = []

    def put_text(fname: str, text: str) -> None:
        path = os.path.join(out_dir, fname)
        files.write_text(path, text)
        written.append(path)

    put_text("table3.md", _report_markdown(result, title, paper_note, "square"))
    put_text("table4.md", _report_markdown(result, title, paper_note, "sine"))
    diag = [f"# {title}: limit-cycle diagnostics (last {TAIL_S:g} s of each run)\n"]
    for ref in result["references"]:
        diag += [f"## {ref} reference\n", diagnostics_markdown(result, ref)]
    put_text("diagnostics.md", "\n".join(diag))

    buf = io.StringIO()
    writer = csv.DictWriter(
        buf,
        fieldnames=["controller", "depth_m", "reference", "metric", "value", "on", "status"],
        lineterminator="\n",
    )
    writer.writeheader()
    writer.writerows(metrics_rows(result))
    put_text("metrics.csv", buf.getvalue())

    figures = [
        (f"tracking_{ref}.png", plot_tracking(result, ref, title)) for ref in result["references"]
    ]
    figures += [
        ("velocity_estimate.png", plot_velocity_estimate(result, title)),
        ("force_estimate.png", plot_force_estimate(result, title)),
    ]
    for fname, fig in figures:
        path = os.path.join(out_dir, fname)
        files.write_figure(fig, path, dpi=PNG_DPI, max_bytes=MAX_PNG_BYTES)
        written.append(path)
    return written

"""Monte-Carlo verification of a gain set against specifications (model.md §14, §16).

``verify`` runs the controller on N fresh scenarios of the uncertain rig
(``hydrajax.scenarios``), each on the square, the staircase and the sine reference, plus
the nominal rig (ideal sensors) on a depth grid, and judges every run against
:class:`Specs` with the whole-run indices (``hydrajax.metrics``: every edge of the square
and the staircase, both directions, the worst edge counting; a run that never settles
violates every spec):

* per spec: pass rate, k violations in N, the worst case and the scenario that produced
  it, and the a-posteriori statement "violation probability < eps_s with confidence
  1 - beta", eps_s = ``specs.violation_bound(k, N, beta)`` (exact binomial tail);
* a spec *holds at the stated level* when eps_s <= eps; the verification passes when
  every active spec holds and no grid run diverged or failed to settle (the grid is the
  noise-free nominal rig: a sanity floor, not a statistical statement; its spec margins
  are reported, not judged).

What is honest about it:

* the scenarios are drawn i.i.d. (depth not stratified, ``stratified=False``) by
  default, the independence the binomial statement assumes; the statement is about the
  distribution ``UncertaintyRanges`` defines, nothing outside it;
* with ``duration_s`` < 20 the square's falling edge (at 10 s) and the staircase's later
  edges are cut short or missing, and the sine's M_e covers part of its period only: the
  report says which horizon was used.  The paper's first-rising-phase indices (Table 3)
  are reported beside the whole-run ones and judge nothing.

All runs go through ``simulate_scenarios`` (one compiled pair of programs for any N):
rows of (scenario, reference) in chunks of ``chunk`` rows, the last chunk padded with
copies of its last row; ``devices`` shards each chunk.
"""

from __future__ import annotations

import csv
import functools
import io
import math
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import files, metrics, plotting, schema
from hydrajax import rig as rig_mod
from hydrajax.closed_loop import Trajectory, divergence_time_s
from hydrajax.control.controller import ControllerParams
from hydrajax.references import make_reference
from hydrajax.scenarios import (
    RigBase,
    Scenario,
    UncertaintyRanges,
    nominal_scenarios,
    sample_scenarios,
    scenario_at,
    scenario_table,
    simulate_scenarios,
    uncertainty_to_dict,
)
from hydrajax.sharding import pad_batch
from hydrajax.simulate import SimConfig
from hydrajax.specs import (
    DEFINITIONS,
    SPEC_INDEX,
    SPEC_UNITS,
    VERIFY_REFERENCES,
    Specs,
    scenarios_needed,
    spec_margins,
    specs_to_dict,
    violation_bound,
)

SCHEMA = "hydrajax.verify/v1"
DEFAULT_SCENARIOS = 299  # model.md §16: k = 0 in 299 shows < 1 % at 95 % confidence
DEFAULT_SEED = 914_014
"""Seed of the verification draws: not one the tuner uses (its seeds are small)."""
DEFAULT_EPS = 0.01
DEFAULT_BETA = 0.05
GRID_DEPTHS_M: tuple[float, ...] = tuple(float(z) for z in np.arange(0.0, 11000.1, 500.0))
DEFAULT_CHUNK = 64
"""Runs per batched call: one compiled program for any N, progress between calls."""

SQUARE_PHASE_S = 10.0  # Table 3's first rising phase [0, 1/(2f))
REFERENCES: tuple[str, ...] = VERIFY_REFERENCES
TABLE_KEYS: tuple[str, ...] = ("t_s_s", "e_s_pct", "delta_pct", "M_e_n", "mu_n", "sigma_n")
"""The paper's indices (Tables 3-4), reported beside the whole-run ones."""
STEP_KEYS: tuple[str, ...] = (
    "overshoot_pct",
    "settling_s",
    "never_settled",
    "worst_overshoot_at_s",
)
"""Whole-run indices of each stepped run, kept per reference (``square_overshoot_pct``)."""
INDEX_KEYS: tuple[str, ...] = (
    *TABLE_KEYS,
    "overshoot_pct",
    "settling_s",
    *(f"{r}_{k}" for r in ("square", "staircase") for k in STEP_KEYS),
    "sine_never_settled",
)


def _rms(u: jnp.ndarray) -> jnp.ndarray:
    """RMS over the last axis; sqrt only of a positive number (no sqrt at 0)."""
    m = jnp.mean(u * u, axis=-1)
    on = m > 0.0
    return jnp.where(on, jnp.sqrt(jnp.where(on, m, 1.0)), 0.0)


def _run_summary(traj: Trajectory, ts_s: float = 0.01) -> dict[str, jnp.ndarray]:
    """Every row's indices as a stepped run and as a sine run (the caller keeps the ones
    of the row's reference: ``_per_run``)."""
    step = jax.vmap(functools.partial(metrics.indices, reference="square", ts_s=ts_s))(traj)
    sine = jax.vmap(functools.partial(metrics.indices, reference="sine", ts_s=ts_s))(traj)
    out: dict[str, jnp.ndarray] = {k: step[k] for k in metrics.names("square")}
    out.update({k: sine[k] for k in metrics.INDEX_NAMES["sine"]})
    out["health_never_settled"] = sine["never_settled"]  # the health part alone
    out["diverged"] = step["diverged"]
    out["finite"] = step["finite"]
    out["diverged_at_s"] = divergence_time_s(traj)
    out["u_rms_ma"] = _rms(traj.u_ma)
    return out


@functools.cache
def _summary_for(ts_s: float) -> Callable[[Trajectory], dict[str, jnp.ndarray]]:
    """One summary function per sampling period: the batched program takes it as a static
    argument, hashed by identity, so a new partial per call would compile anew."""
    return functools.partial(_run_summary, ts_s=ts_s)


def _concat(a: Scenario, b: Scenario) -> Scenario:
    return jax.tree_util.tree_map(lambda x, y: jnp.concatenate([x, y]), a, b)


def run_rows(
    ctrl: ControllerParams,
    rows: Scenario,
    references: Sequence[str],
    duration_s: float,
    *,
    config: SimConfig = SimConfig(),
    chunk: int = DEFAULT_CHUNK,
    devices: int = 1,
    progress: Callable[[int, int, float], None] | None = None,
    base: RigBase | None = None,
) -> dict[str, np.ndarray]:
    """Indices of R runs: row i is scenario ``rows[i]`` on reference ``references[i]``
    (drawn around ``base``, a rig file's ``Rig.base()``; None: the paper's rig).

    Args:
        ctrl: the controller.
        rows: R scenarios (leaves (R,)).
        references: R reference names ("square" or "sine").
        duration_s: horizon of every run, s.
        config: sampling and integration.
        chunk: rows per batched call (min(chunk, R); the last call padded).
        devices: shard each call over this many local devices.
        progress: called after each call with (rows done, R, seconds so far).

    Returns:
        {index name: (R,) array} of ``_run_summary``'s keys.
    """
    r = len(references)
    refs = {name: make_reference(name, duration_s, config.ts_s) for name in set(references)}
    ref = jax.tree_util.tree_map(
        lambda *xs: jnp.stack(xs), *[refs[name] for name in references]
    )  # (R, K)
    size = min(chunk, r)
    (rows_p, ref_p), _ = pad_batch((rows, ref), size)
    n_calls = rows_p.depth_m.shape[0] // size
    summary = _summary_for(float(config.ts_s))
    parts = []
    t0 = time.perf_counter()
    for c in range(n_calls):
        sl = slice(c * size, (c + 1) * size)
        block = jax.tree_util.tree_map(lambda x, sl=sl: x[sl], (rows_p, ref_p))
        out = simulate_scenarios(
            ctrl,
            block[0],
            block[1],
            config,
            devices=devices,
            summary=summary,
            base=base,
        )
        parts.append(jax.device_get(out))
        if progress is not None:
            progress(min((c + 1) * size, r), r, time.perf_counter() - t0)
    return {k: np.concatenate([np.asarray(p[k]) for p in parts])[:r] for k in parts[0]}


def _per_run(indices: dict[str, np.ndarray], rows: dict[str, np.ndarray]):
    """One dict per scenario from its rows (``rows[reference][i]``: scenario i's row of
    that reference): the paper's indices of the square and the sine, each stepped run's
    whole-run indices, and the worst over the runs that each spec judges."""
    out = []
    n = len(rows["sine"])
    for s in range(n):
        sq, st, si = (int(rows[r][s]) for r in ("square", "staircase", "sine"))
        d = {k: float(indices[k][sq]) for k in metrics.INDEX_NAMES["square"]}
        d.update({k: float(indices[k][si]) for k in metrics.INDEX_NAMES["sine"]})
        for name, i in (("square", sq), ("staircase", st)):
            d[f"{name}_overshoot_pct"] = float(indices["overshoot_pct"][i])
            d[f"{name}_settling_s"] = float(indices["settling_s"][i])
            d[f"{name}_never_settled"] = bool(indices["never_settled"][i])
            d[f"{name}_worst_overshoot_at_s"] = float(indices["worst_overshoot_at_s"][i])
            d[f"{name}_diverged"] = bool(indices["diverged"][i])
        d["sine_never_settled"] = bool(indices["health_never_settled"][si])
        d["sine_diverged"] = bool(indices["diverged"][si])
        d["overshoot_pct"] = max(d["square_overshoot_pct"], d["staircase_overshoot_pct"])
        d["settling_s"] = max(d["square_settling_s"], d["staircase_settling_s"])
        d["u_rms_ma"] = max(float(indices["u_rms_ma"][i]) for i in (sq, st, si))
        d["diverged"] = d["square_diverged"] or d["staircase_diverged"] or d["sine_diverged"]
        d["never_settled"] = not d["diverged"] and (
            d["square_never_settled"] or d["staircase_never_settled"] or d["sine_never_settled"]
        )
        out.append(d)
    return out


def verify(
    ctrl: ControllerParams,
    *,
    ranges: UncertaintyRanges | None = None,
    specs: Specs = Specs(),
    n_scenarios: int = DEFAULT_SCENARIOS,
    seed: int = DEFAULT_SEED,
    duration_s: float = 20.0,
    eps: float = DEFAULT_EPS,
    beta: float = DEFAULT_BETA,
    grid_depths_m: Sequence[float] = GRID_DEPTHS_M,
    stratified: bool = False,
    config: SimConfig = SimConfig(),
    chunk: int = DEFAULT_CHUNK,
    devices: int = 1,
    progress: Callable[[int, int, float], None] | None = None,
    rig: Any = None,
) -> dict[str, Any]:
    """Verify ``ctrl`` on ``n_scenarios`` scenarios x ``REFERENCES`` plus the nominal grid.

    Args:
        ctrl: the controller (e.g. ``gains_io.load_gains(path).params``).
        ranges: the uncertainty the scenarios are drawn from (default: model.md §15's, or the
            rig's ``Rig.uncertainty_ranges()``).
        specs: the limits.
        n_scenarios: N, independent scenarios (>= 1).
        seed: PRNG seed of the draws (the same seed gives the same scenarios and noise).
        duration_s: horizon of each run, s (module docstring: what < 20 s means).
        eps, beta: the stated level: a spec holds when its violation probability is
            below eps with confidence 1 - beta.
        grid_depths_m: depths of the nominal, noise-free grid (may be empty).
        stratified: stratify the scenarios' depths (not i.i.d.: off by default).
        config: sampling and integration.
        chunk, devices, progress: as :func:`run_rows`.
        rig: a rig file's ``hydrajax.rig.Rig``: the scenarios are drawn around
            it and the grid is its nominal plant; ``config``'s sampling period should be
            the rig's.  None: the paper's rig.

    Returns:
        Plain data (JSON-ready once ``inf`` is mapped, ``report_json``): settings, per
        spec results, the joint result, the grid, per-scenario rows, timing, ``passed``.
    """
    if isinstance(n_scenarios, bool) or not isinstance(n_scenarios, int) or n_scenarios < 1:
        raise ValueError(f"n_scenarios must be an integer >= 1, got {n_scenarios!r}")
    for name, x in (("eps", eps), ("beta", beta)):
        if not 0.0 < float(x) < 1.0:
            raise ValueError(f"{name} must lie in (0, 1), got {x!r}")
    t_start = time.perf_counter()
    if ranges is None:
        ranges = UncertaintyRanges() if rig is None else rig.uncertainty_ranges()
    base = None if rig is None else rig.base()
    n = n_scenarios
    scen = sample_scenarios(jax.random.PRNGKey(seed), n, ranges, stratified=stratified)
    grid = list(grid_depths_m)
    g = len(grid)
    n_ref = len(REFERENCES)
    rows = scen
    for _ in REFERENCES[1:]:
        rows = _concat(rows, scen)
    refs = [r for r in REFERENCES for _ in range(n)]
    if g:
        grid_s = nominal_scenarios(grid, off=None if rig is None else rig.off_ranges())
        for _ in REFERENCES:
            rows = _concat(rows, grid_s)
        refs += [r for r in REFERENCES for _ in range(g)]
    idx = run_rows(
        ctrl,
        rows,
        refs,
        duration_s,
        config=config,
        chunk=chunk,
        devices=devices,
        progress=progress,
        base=base,
    )
    wall_s = time.perf_counter() - t_start
    runs = _per_run(idx, {r: j * n + np.arange(n) for j, r in enumerate(REFERENCES)})
    at = n_ref * n
    grid_runs = (
        _per_run(idx, {r: at + j * g + np.arange(g) for j, r in enumerate(REFERENCES)}) if g else []
    )
    coords = scenario_table(scen)
    for i, d in enumerate(runs):
        d["scenario"] = i
        d.update({k: coords[k][i] for k in coords})
        d["margins"] = spec_margins(d, specs)
    for z, d in zip(grid, grid_runs, strict=True):
        d["depth_m"] = z
        d["margins"] = spec_margins(d, specs)

    results = {}
    for name in specs.active:
        margins = np.array([d["margins"][name] for d in runs])
        values = np.array([d[SPEC_INDEX[name]] for d in runs])
        k = int(np.sum(margins < 0.0))
        # The worst: the smallest margin; among equal ones (-inf: diverged or never
        # settled) the largest index value.
        worst = int(np.lexsort((-values, margins))[0])
        bound = violation_bound(k, n, beta)
        results[name] = {
            "limit": getattr(specs, name),
            "unit": SPEC_UNITS[name],
            "definition": DEFINITIONS[name],
            "violations": k,
            "pass_rate": 1.0 - k / n,
            "violation_bound": bound,
            "holds": bound <= eps,
            "worst_value": runs[worst][SPEC_INDEX[name]],
            "worst_margin": float(margins[worst]),
            "worst_scenario": worst,
            "worst_rig": scenario_at(scen, worst),
            "worst_diverged": runs[worst]["diverged"],
            "grid_worst_margin": min((d["margins"][name] for d in grid_runs), default=None),
        }
    any_violation = [any(m < 0.0 for m in d["margins"].values()) for d in runs]
    k_all = int(sum(any_violation))
    grid_bad = [d["depth_m"] for d in grid_runs if d["diverged"] or d["never_settled"]]
    passed = all(r["holds"] for r in results.values()) and not grid_bad
    return {
        "schema": SCHEMA,
        "settings": {
            "n_scenarios": n,
            "seed": seed,
            "duration_s": duration_s,
            "square_window_s": min(duration_s, SQUARE_PHASE_S),
            "references": list(REFERENCES),
            "eps": eps,
            "beta": beta,
            "stratified_depth": stratified,
            "grid_depths_m": grid,
            "uncertainty": uncertainty_to_dict(ranges),
            "specs": specs_to_dict(specs),
            "ts_s": float(config.ts_s),
            "n_substeps": config.n_substeps,
            **rig_mod.line_models(rig, ctrl.estimator_lines),
        },
        "specs": results,
        "joint": {
            "violations": k_all,
            "pass_rate": 1.0 - k_all / n,
            "violation_bound": violation_bound(k_all, n, beta),
            "holds": violation_bound(k_all, n, beta) <= eps,
        },
        "scenarios_needed_for_eps": scenarios_needed(eps, beta),
        "scenarios_needed": {
            f"{level:g}": scenarios_needed(level, beta) for level in (1e-2, 1e-3, 1e-4, 1e-5)
        },
        "index_definitions": {k: metrics.DEFINITIONS[k] for k in metrics.DEFINITIONS},
        "diverged": int(sum(d["diverged"] for d in runs)),
        "never_settled": int(sum(d["never_settled"] for d in runs)),
        "grid_failures_m": grid_bad,
        "passed": passed,
        "runs": runs,
        "grid": grid_runs,
        "timing": {
            "wall_s": wall_s,
            "runs": n_ref * (n + g),
            "seconds_per_scenario": wall_s / n,
        },
    }


def statement(result: dict[str, Any], name: str) -> str:
    """The a-posteriori sentence of one spec."""
    r, s = result["specs"][name], result["settings"]
    conf = 100.0 * (1.0 - s["beta"])
    verdict = "holds" if r["holds"] else "does NOT hold"
    head = f"{r['violations']} violations in {s['n_scenarios']} scenarios: "
    if r["violation_bound"] >= 1.0:
        claim = "no bound on the violation probability can be given"
    else:
        claim = (
            f"the violation probability is below {100.0 * r['violation_bound']:.4g} % "
            f"with {conf:g} % confidence"
        )
    return f"{head}{claim}; at the stated {100.0 * s['eps']:g} % the spec {verdict}"


# --------------------------------------------------------------------------------------
# Outputs
# --------------------------------------------------------------------------------------


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, float | np.floating):
        return schema.finite_or_none(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def report_json(result: dict[str, Any], **extra: Any) -> dict[str, Any]:
    """``result`` as strict-JSON data (inf and NaN as null), with ``extra`` keys first."""
    return _jsonable({**extra, **result})


def _fmt(x: float | None, digits: int = 4) -> str:
    if x is None:
        return "-"
    x = float(x)
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}g}"


_COORD_FIELDS = (
    "depth_m",
    "temperature_c",
    "beta_scale",
    "stiffness_scale",
    "kq_scale",
    "p_supply_pa",
    "line_length_m",
    "coulomb_n",
    "damping_scale",
    "noise_x_p_m",
    "noise_p_pa",
    "quant_x_p_m",
    "quant_p_pa",
    "filter_tau_x_p_s",
    "filter_tau_p_s",
)
_RUN_FIELDS = (*INDEX_KEYS, "u_rms_ma", "diverged", "never_settled")


def scenarios_csv(result: dict[str, Any]) -> str:
    """One row per scenario: coordinates, indices, margins, pass flags (inf as ``inf``)."""
    names = list(result["specs"])
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(
        ["scenario", *_COORD_FIELDS, *_RUN_FIELDS]
        + [f"margin_{n}" for n in names]
        + [f"pass_{n}" for n in names]
    )
    for d in result["runs"]:
        w.writerow(
            [d["scenario"]]
            + [repr(float(d[k])) for k in _COORD_FIELDS]
            + [repr(float(d[k])) if not isinstance(d[k], bool) else str(d[k]) for k in _RUN_FIELDS]
            + [repr(float(d["margins"][n])) for n in names]
            + [str(d["margins"][n] >= 0.0) for n in names]
        )
    return buf.getvalue()


def grid_csv(result: dict[str, Any]) -> str:
    """One row per grid depth (nominal rig, ideal sensors)."""
    names = list(result["specs"])
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["depth_m", *_RUN_FIELDS] + [f"margin_{n}" for n in names])
    for d in result["grid"]:
        w.writerow(
            [repr(float(d["depth_m"]))]
            + [repr(float(d[k])) if not isinstance(d[k], bool) else str(d[k]) for k in _RUN_FIELDS]
            + [repr(float(d["margins"][n])) for n in names]
        )
    return buf.getvalue()


def markdown(result: dict[str, Any], label: str = "") -> str:
    """The verification report (markdown)."""
    s = result["settings"]
    conf = 100.0 * (1.0 - s["beta"])
    lines = [
        f"# Verification{': ' + label if label else ''}",
        "",
        f"**{'PASSED' if result['passed'] else 'FAILED'}**: every spec must hold with "
        f"violation probability below {100 * s['eps']:g} % at {conf:g} % confidence on "
        f"{s['n_scenarios']} independent scenarios (seed {s['seed']}), and no run of the "
        "nominal depth grid may diverge or fail to settle.",
        "",
        f"- runs: {s['n_scenarios']} scenarios x {{{', '.join(s['references'])}}} + "
        f"{len(s['grid_depths_m'])} grid depths x the same, {s['duration_s']:g} s each; "
        "overshoot and t_s judged on every edge of the square and the staircase, both "
        "directions (the worst edge counts; a run that never settles violates every spec), "
        f"Ts = {s['ts_s']:g} s, {s['n_substeps']} RK4 substeps; truth plant lines "
        f"{s.get('truth_lines', '?')}, the controller's estimator {s.get('estimator_lines', '?')}",
        f"- depths {'stratified' if s['stratified_depth'] else 'i.i.d. uniform'}; the "
        "controller is built from the nominal rig at the scenario's depth (oil assumed at 2 C)",
        f"- showing {100 * s['eps']:g} % with k = 0 needs "
        f"{result['scenarios_needed_for_eps']} scenarios (1e-3: "
        f"{result['scenarios_needed']['0.001']}, 1e-4: {result['scenarios_needed']['0.0001']}, "
        f"1e-5: {result['scenarios_needed']['1e-05']})",
        f"- diverged scenarios: {result['diverged']}; never settled: {result['never_settled']}",
        f"- grid failures (diverged or never settled): "
        f"{', '.join(f'{z:g} m' for z in result['grid_failures_m']) or 'none'}",
        f"- wall time {result['timing']['wall_s']:.1f} s "
        f"({result['timing']['seconds_per_scenario']:.3g} s per scenario, compile included)",
        "",
        "## Specs",
        "",
        "| spec | limit | pass rate | k | bound (eps at "
        f"{conf:g} %) | holds | worst value | worst margin | worst scenario | grid worst margin |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, r in result["specs"].items():
        lines.append(
            f"| {name} | {_fmt(r['limit'])} {r['unit']} | {100 * r['pass_rate']:.1f} % | "
            f"{r['violations']} | {100 * r['violation_bound']:.4g} % | "
            f"{'yes' if r['holds'] else '**no**'} | {_fmt(r['worst_value'])} | "
            f"{_fmt(r['worst_margin'])} | #{r['worst_scenario']} | "
            f"{_fmt(r['grid_worst_margin'])} |"
        )
    j = result["joint"]
    lines += [
        f"| all together | - | {100 * j['pass_rate']:.1f} % | {j['violations']} | "
        f"{100 * j['violation_bound']:.4g} % | {'yes' if j['holds'] else '**no**'} | | | | |",
        "",
    ]
    lines += [f"- **{name}**: {statement(result, name)}." for name in result["specs"]]
    lines += ["", "## Worst cases (the rig that produced each)", ""]
    lines += ["| spec | " + " | ".join(_COORD_FIELDS[:9]) + " |"]
    lines += ["|---" * 10 + "|"]
    for name, r in result["specs"].items():
        rig = r["worst_rig"]
        lines.append(f"| {name} | " + " | ".join(_fmt(rig[k]) for k in _COORD_FIELDS[:9]) + " |")
    lines += [
        "",
        "## Nominal depth grid (ideal sensors)",
        "",
        "| depth (m) | overshoot, worst edge (%) | t_s, worst edge (s) | never settled | "
        "sine M_e (N) | u RMS (mA) | diverged | Table 3 delta (%) | Table 3 t_s (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for d in result["grid"]:
        lines.append(
            f"| {d['depth_m']:g} | {_fmt(d['overshoot_pct'])} | {_fmt(d['settling_s'])} | "
            f"{d['never_settled']} | {_fmt(d['M_e_n'])} | {_fmt(d['u_rms_ma'])} | "
            f"{d['diverged']} | {_fmt(d['delta_pct'])} | {_fmt(d['t_s_s'])} |"
        )
    lines += [
        "",
        "Definitions: " + "; ".join(f"{n}: {r['definition']}" for n, r in result["specs"].items()),
        "",
        "Indices: "
        + "; ".join(f"{k}: {v}" for k, v in result.get("index_definitions", {}).items()),
        "",
    ]
    return "\n".join(lines)


def _clipped(values: np.ndarray, top: float) -> tuple[np.ndarray, np.ndarray]:
    """Values with inf shown at ``top`` (returned mask: which were inf)."""
    bad = ~np.isfinite(values)
    return np.where(bad, top, values), bad


def plot_depth(result: dict[str, Any], path: str) -> None:
    """Spec indices vs depth: scenarios (pass / fail), the nominal grid, the limits."""
    names = list(result["specs"])
    fig = plotting.figure((7.5, 2.3 * max(1, len(names))), layout="tight")
    axes = np.atleast_1d(fig.subplots(max(1, len(names)), 1, sharex=True))
    depth = np.array([d["depth_m"] for d in result["runs"]])
    for ax, name in zip(axes, names, strict=False):
        r = result["specs"][name]
        key = SPEC_INDEX[name]
        v = np.array([d[key] for d in result["runs"]])
        ok = np.array([d["margins"][name] >= 0.0 for d in result["runs"]])
        finite = v[np.isfinite(v)]
        top = max(r["limit"] * 1.5, float(np.max(finite)) * 1.05 if finite.size else 1.0)
        shown, bad = _clipped(v, top)
        ax.plot(depth[ok], shown[ok], ".", ms=4, color="tab:blue", label="scenario, met")
        ax.plot(depth[~ok], shown[~ok], ".", ms=5, color="tab:red", label="scenario, violated")
        if np.any(bad):
            ax.plot(depth[bad], shown[bad], "x", color="tab:red", label="inf (diverged/never)")
        if result["grid"]:
            gz = np.array([d["depth_m"] for d in result["grid"]])
            gv, _ = _clipped(np.array([d[key] for d in result["grid"]]), top)
            ax.plot(gz, gv, "-", lw=1.2, color="k", label="nominal grid")
        ax.axhline(r["limit"], color="tab:orange", lw=1, ls="--", label="limit")
        if key in ("M_e_n", "u_rms_ma") and finite.size and np.min(finite) > 0.0:
            ax.set_yscale("log")  # errors of failing gains span decades
        ax.set_ylabel(f"{key} ({r['unit']})")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("working depth (m)")
    fig.suptitle("verification: spec indices vs depth", fontsize=10)
    plotting.save(fig, path, dpi=110)


def plot_margins(result: dict[str, Any], path: str) -> None:
    """Sorted normalised margins (margin / limit) of each spec: the pass rate is where the
    curve crosses 0.  Symmetric-log axis (linear within +-1), so gains that miss a spec
    by orders of magnitude still show; -inf (diverged / never settled) at the bottom."""
    fig = plotting.figure((6.5, 3.8), layout="tight")
    ax = fig.subplots()
    n = len(result["runs"])
    frac = (np.arange(n) + 0.5) / n
    curves = {
        name: np.sort(np.array([d["margins"][name] for d in result["runs"]]) / r["limit"])
        for name, r in result["specs"].items()
    }
    finite = np.concatenate([m[np.isfinite(m)] for m in curves.values()] + [np.array([-1.0])])
    bottom = 2.0 * min(float(np.min(finite)), -1.0)
    for name, m in curves.items():
        shown = np.where(np.isfinite(m), m, bottom)
        r = result["specs"][name]
        ax.step(frac, shown, where="mid", label=f"{name} ({100 * r['pass_rate']:.1f} % met)")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_ylim(1.2 * bottom, 1.5)
    ax.set_xlabel("fraction of scenarios (sorted by margin)")
    ax.set_ylabel("margin / limit (> 0: met; 1: index 0)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("verification: spec margins (bottom line: diverged or never settled)", fontsize=10)
    plotting.save(fig, path, dpi=110)


def write_outputs(
    result: dict[str, Any], out_dir: str, *, label: str = "", json_text: str
) -> list[str]:
    """report.md, verify.json, scenarios.csv, grid.csv and two PNGs in ``out_dir``.

    Args:
        result: the output of :func:`verify`.
        out_dir: folder (created if missing); files are written atomically.
        label: what was verified (the gain file), for the report's title.
        json_text: the JSON document to store (the CLI's ``--json`` output).

    Returns:
        Paths written.
    """
    os.makedirs(out_dir, exist_ok=True)
    paths = {
        "report.md": markdown(result, label),
        "verify.json": json_text,
        "scenarios.csv": scenarios_csv(result),
        "grid.csv": grid_csv(result),
    }
    written = []
    for name, text in paths.items():
        p = os.path.join(out_dir, name)
        files.write_text(p, text if text.endswith("\n") else text + "\n")
        written.append(p)
    for name, plot in (("metrics_vs_depth.png", plot_depth), ("margins.png", plot_margins)):
        p = os.path.join(out_dir, name)
        plot(result, p)
        written.append(p)
    return written

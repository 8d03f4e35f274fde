"""After tuning: Table 3/4 metrics before/after, the gain file, a markdown report, plots.

Metrics are computed on the full 20 s references at every tuning depth, for the start
parameters ("before") and the best validated parameters ("after"), by
:func:`depth_metrics`: the same jitted batch run a reader of the gain file repeats to
check them (``depth_metrics(load_gains(path).params, depths)`` reproduces the recorded
numbers; the "after" parameters are passed through the file format before they are
simulated, so the check sees exactly the same inputs).

Files written next to ``<out>.yaml``: ``<out>.md`` (report), ``<out>_loss.png`` (loss
history), ``<out>_square.png`` and ``<out>_sine.png`` (force tracking before/after per
depth).  The optimiser adds ``<out>.csv`` (log) and ``<out>.ckpt.npz`` (checkpoint).
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
import optax

import hydrajax
from hydrajax import files, gains_io, health, metrics, plotting
from hydrajax import rig as rig_mod
from hydrajax.closed_loop import Trajectory
from hydrajax.control.controller import ControllerParams
from hydrajax.references import AMPLITUDE_N, DURATION_S, FREQUENCY_HZ
from hydrajax.tune import loss as loss_mod
from hydrajax.tune.config import dump_config
from hydrajax.tune.params import from_unconstrained

REPORT_REFERENCES = ("square", "sine")  # Tables 3 and 4
METRIC_KEYS = metrics.INDEX_NAMES


def depth_key(depth_m: float) -> str:
    """Metrics key of a depth: ``depth_4500_m``."""
    return f"depth_{float(depth_m):g}_m"


def _metric_dict(traj: Trajectory, name: str, force: str) -> dict[str, Any]:
    """Indices of one run; on the true force also its health verdict (``hydrajax.health``)."""
    m = metrics.indices(traj, name, force=force, amplitude_n=AMPLITUDE_N, frequency_hz=FREQUENCY_HZ)
    out: dict[str, Any] = {k: float(m[k]) for k in METRIC_KEYS[name]}
    out["finite"] = bool(m["finite"])
    if force == "force_n":
        verdict = health.health(traj, AMPLITUDE_N, FREQUENCY_HZ)
        out["healthy"] = verdict.healthy
        out["health_reasons"] = health.reasons_text(verdict)
    return out


@jax.jit
def _run_of(traj: Trajectory, r, d) -> Trajectory:
    """Run (reference r, depth d) of a (R, D, K) batch: one program, not one per leaf."""
    return jax.tree_util.tree_map(lambda x: x[r, d], traj)


def simulate_report(
    params: ControllerParams, depths_m: Sequence[float], seed: int = 0, rig: Any = None
) -> Trajectory:
    """Square and sine, 20 s, at every depth, in one batch: leaves (2, D, K); on ``rig``
    (a rig file's ``Rig``; None: the paper's)."""
    batch = loss_mod.make_batch(depths_m, REPORT_REFERENCES, DURATION_S, rig=rig)
    settings = loss_mod.LossSettings()
    _, _, traj = loss_mod.evaluate(params, batch, jax.random.PRNGKey(seed), settings=settings)
    return traj


def depth_metrics(
    params: ControllerParams, depths_m: Sequence[float], seed: int = 0, rig: Any = None
) -> tuple[dict[str, dict[str, Any]], Trajectory]:
    """Table 3/4 indices per depth (true and estimated force) and the trajectories.

    Returns:
        ({depth_key: {"square": {...}, "sine": {...}, "square_estimated": {...},
        "sine_estimated": {...}}}, trajectories with leaves (2, D, K)).
    """
    traj = simulate_report(params, depths_m, seed, rig)
    out: dict[str, dict[str, Any]] = {}
    for d, depth in enumerate(depths_m):
        entry: dict[str, Any] = {}
        for r, name in enumerate(REPORT_REFERENCES):
            one = _run_of(traj, r, d)
            entry[name] = _metric_dict(one, name, "force_n")
            entry[f"{name}_estimated"] = _metric_dict(one, name, "force_pipeline_n")
        out[depth_key(depth)] = entry
    return out, traj


def as_file_params(params: ControllerParams, provenance: dict[str, Any]) -> ControllerParams:
    """``params`` exactly as a gain file written from them loads back."""
    return gains_io.params_from_dict(gains_io.gains_to_dict(params, provenance))


# --- plots ----------------------------------------------------------------------------


def plot_loss(path: pathlib.Path, history: list[dict], validation: list[dict], config) -> None:
    """Training loss per iteration (coloured by stage) and validation loss."""
    fig = plotting.figure((8.0, 4.5))
    ax = fig.subplots()
    it = np.array([h["iteration"] for h in history], dtype=float)
    loss = np.array([np.nan if h["loss"] is None else h["loss"] for h in history], dtype=float)
    stage = np.array([h["stage"] for h in history])
    for s, st in enumerate(config.stages, start=1):
        m = stage == s
        if np.any(m):
            ax.semilogy(
                it[m], loss[m], ".-", ms=3, lw=1, label=f"train, {st.horizon_s:g} s windows"
            )
    if validation:
        vi = [v["iteration"] for v in validation]
        vl = [v["loss"] for v in validation]
        ax.semilogy(
            vi, vl, "ko--", ms=4, lw=1, label=f"validation ({config.validation_horizon_s:g} s)"
        )
    ax.axhline(1.0, color="gray", lw=0.8, ls=":")
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss  (1 = start parameters)")
    ax.set_title(
        f"{config.controller}: {config.reduction} loss over depths "
        f"{', '.join(f'{d:g}' for d in config.depths_m)} m",
        fontsize=10,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    plotting.save(fig, path)


def plot_tracking(
    path: pathlib.Path,
    name: str,
    depths_m: Sequence[float],
    before: Trajectory,
    after: Trajectory,
    kind: str,
) -> None:
    """Force before/after per depth: full run left, the detail right (step or error)."""
    r = REPORT_REFERENCES.index(name)
    n = len(depths_m)
    fig = plotting.figure((10.0, 2.6 * n + 0.6))
    axes = np.atleast_2d(fig.subplots(n, 2, squeeze=False))
    for d, depth in enumerate(depths_m):
        t = np.asarray(before.t_s[r, d])
        ref = np.asarray(before.force_ref_n[r, d])
        fb, fa = np.asarray(before.force_n[r, d]), np.asarray(after.force_n[r, d])
        ax = axes[d, 0]
        ax.plot(t, ref, "k-", lw=0.8, label="reference")
        ax.plot(t, fb, color="tab:red", lw=0.9, label="before (start)")
        ax.plot(t, fa, color="tab:blue", lw=0.9, label="after (tuned)")
        ax.set_ylabel(f"{depth:g} m\nforce (N)")
        ax = axes[d, 1]
        if name == "square":
            m = t <= 2.0
            band = metrics.SETTLING_BAND * AMPLITUDE_N
            ax.plot(t[m], ref[m], "k-", lw=0.8)
            ax.fill_between(t[m], ref[m] - band, ref[m] + band, color="gray", alpha=0.2, lw=0)
            ax.plot(t[m], fb[m], color="tab:red", lw=0.9)
            ax.plot(t[m], fa[m], color="tab:blue", lw=0.9)
            ax.set_title("first step, 5 % band" if d == 0 else "", fontsize=9)
        else:
            ax.plot(t, fb - ref, color="tab:red", lw=0.9)
            ax.plot(t, fa - ref, color="tab:blue", lw=0.9)
            ax.set_ylabel("F - r (N)")
            ax.set_title("tracking error" if d == 0 else "", fontsize=9)
        for a in axes[d]:
            a.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="best")
    for a in axes[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(f"{kind}: {name} reference, before vs after tuning", fontsize=10)
    plotting.save(fig, path)


# --- markdown -------------------------------------------------------------------------


def _num(x: Any, spec: str = ".4g") -> str:
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return format(x, spec)


def _health_cell(square: dict[str, Any], sine: dict[str, Any]) -> str:
    """'healthy', or which reference is not and why (older files have no verdict: '-')."""
    if "healthy" not in square or "healthy" not in sine:
        return "-"
    sick = [(r, m) for r, m in (("square", square), ("sine", sine)) if not m["healthy"]]
    if not sick:
        return "healthy"
    return "; ".join(f"{r}: {m['health_reasons']}" for r, m in sick)


def metrics_table(depth_metrics_doc: dict[str, Any], depths_m: Sequence[float]) -> str:
    """Markdown before/after table of Table 3/4 indices per depth (true force)."""
    head = (
        "| depth | | t_s (s) | e_s (%) | delta (%) | M_e (N) | mu (N) | sigma (N) | health |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for depth in depths_m:
        entry = depth_metrics_doc[depth_key(depth)]
        for when in ("before", "after"):
            sq, si = entry[when]["square"], entry[when]["sine"]
            rows.append(
                f"| {depth:g} m | {when} | {_num(sq['t_s_s'], '.2f')}"
                f" | {_num(sq['e_s_pct'], '.3f')} | {_num(sq['delta_pct'], '.2f')}"
                f" | {_num(si['M_e_n'], '.2f')}"
                f" | {_num(si['mu_n'], '.3f')} | {_num(si['sigma_n'], '.3f')}"
                f" | {_health_cell(sq, si)} |"
            )
    return head + "\n".join(rows) + "\n"


def _history_summary(result) -> str:
    lines = [
        "| stage | horizon | iterations | first loss | last loss | compile (s) | s / it |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in result.timings:
        rows = [h for h in result.history if h["stage"] == t["stage"]]
        if not rows:
            continue
        first, last = rows[0]["loss"], rows[-1]["loss"]
        lines.append(
            f"| {t['stage']} | {t['horizon_s']:g} s | {len(rows)} | "
            f"{_num(first) if first is not None else '-'} | "
            f"{_num(last) if last is not None else '-'} | "
            f"{_num(t.get('compile_s', math.nan), '.1f') if 'compile_s' in t else '-'} | "
            f"{_num(t['step_s'], '.2f') if 'step_s' in t else '-'} |"
        )
    columns = (
        [f"{d:g} m" for d in result.config.depths_m]
        if result.config.robust is None
        else [f"pass {n}" for n in result.config.robust.specs.active]
    )
    val = [
        "| iteration | validation loss | " + " | ".join(columns) + " |",
        "|---|---|" + "---|" * len(columns),
    ]
    for v in result.validation:
        val.append(
            f"| {v['iteration']} | {v['loss']:.4f} | "
            + " | ".join(f"{x:.4f}" for x in v["per_depth"])
            + " |"
        )
    return "\n".join(lines) + "\n\n" + "\n".join(val) + "\n"


def _yaml_safe(x: Any) -> Any:
    """-inf (a diverged rig's margin) as null: the gain file's free sections take +inf only."""
    if isinstance(x, dict):
        return {k: _yaml_safe(v) for k, v in x.items()}
    if isinstance(x, float) and x == -math.inf:
        return None
    return x


def robust_markdown(summary: dict[str, Any], result) -> str:
    """The robust job's sections: each spec on the validation rigs, the worst rigs found."""
    c = result.config
    rc = c.robust
    lines = [
        f"## Specs on the {summary['rigs']} validation rigs "
        f"(seed {summary['seed']}, {summary['horizon_s']:g} s, never trained on)",
        "",
        "| spec | run | limit | met on | median | worst | worst margin | worst rig |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, d in summary["specs"].items():
        rig = d["worst_rig"]
        where = (
            f"{rig['depth_m']:.0f} m, beta x{rig['beta_scale']:.2f}, "
            f"k x{rig['stiffness_scale']:.2f}, F_c {rig['coulomb_n']:.0f} N"
        )
        lines.append(
            f"| {name} | {d['run']} | {d['limit']:g} {d['unit']} | "
            f"{100 * d['pass_rate']:.0f} % | {_num(d['median_value'])} | "
            f"{_num(d['worst_value'])} | {_num(d['worst_margin'])} | {where} |"
        )
    lines += [
        "",
        f"All specs met on {100 * summary['pass_all']:.0f} % of the validation rigs; "
        f"{summary['diverged']} diverged, {summary.get('never_settled', 0)} never settled.  "
        "`hydrajax verify --gains` gives the statement on fresh rigs.",
        "",
    ]
    limits = summary.get("scheduled_gains_at_limits")
    if limits:
        lines += [
            "## The fuzzy scheduler's gains on the validation rigs",
            "",
            "Fraction of all validation samples (every run, rig and time) at which each "
            "scheduled gain sits at a bound (within 2 knee widths, `controller.soft_bound`): "
            "a gain that lives at a bound is a fixed gain, not a self-tuned one.",
            "",
            "| gain | bounds (1/s) | median (1/s) | at the lower bound | at the upper bound |",
            "|---|---|---|---|---|",
        ]
        for name, d in limits.items():
            lines.append(
                f"| {name} | {d['min']:g} - {d['max']:g} | {d['median']:.4g} | "
                f"{100 * d['at_min']:.1f} % | {100 * d['at_max']:.1f} % |"
            )
        lines.append("")
    zero = summary.get("zero_gradient")
    if zero is not None:
        lines += [
            "## Parameters the loss cannot move",
            "",
            f"Gradient of the training loss at the tuned gains on {zero['batches']} training "
            f"batches ({zero['horizon_s']:g} s windows): "
            + (
                "**WARNING**: exactly zero on every batch for "
                + ", ".join(f"`{n}`" for n in zero["parameters"])
                + " (held where the loss cannot see them: their values are not tuned ones)."
                if zero["parameters"]
                else "no tuned parameter has an exactly zero gradient."
            ),
            "",
        ]
    if result.worst_case:
        lines += [
            "## Worst-case search",
            "",
            f"After each stage: {rc.worst_case} worst validation rigs, {rc.worst_case_steps} "
            f"signed-gradient steps of {rc.worst_case_step:g} x range on the rig coordinates; "
            "the rigs found join every later batch.",
            "",
            "| stage | from rig | loss before | loss found | depth | beta x | k x | kq x | "
            "p_s (MPa) | T (C) | F_c (N) | damping x |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for w in result.worst_case:
            r = w["rig"]
            lines.append(
                f"| {w['stage']} | {w['from_validation_rig']} | {_num(w['loss_start'])} | "
                f"{_num(w['loss_found'])} | {r['depth_m']:.0f} | {r['beta_scale']:.3f} | "
                f"{r['stiffness_scale']:.3f} | {r['kq_scale']:.3f} | "
                f"{r['p_supply_pa'] / 1e6:.2f} | {r['temperature_c']:.1f} | "
                f"{r['coulomb_n']:.0f} | {r['damping_scale']:.3f} |"
            )
        lines.append("")
    return "\n".join(lines)


def starts_markdown(starts: list[dict[str, Any]]) -> str:
    """The multi-start table: each start's seed and validation loss, and which was kept."""
    lines = [
        f"## Multi-start: {len(starts)} runs, the best by validation loss kept",
        "",
        "| start | seed | validation loss | kept | CSV log |",
        "|---|---|---|---|---|",
    ]
    for r in starts:
        lines.append(
            f"| {r['start'] + 1} | {r['seed']} | {r['validation_loss']:.4g} | "
            f"{'yes' if r['kept'] else ''} | {r['log']} |"
        )
    return "\n".join(lines) + "\n\n"


def write_markdown(
    path: pathlib.Path,
    result,
    doc_metrics: dict,
    yaml_path: pathlib.Path,
    wall_s: float,
    plots: dict[str, pathlib.Path],
    robust_summary: dict[str, Any] | None = None,
    starts: list[dict[str, Any]] | None = None,
) -> None:
    c = result.config
    n_div = sum(h["n_diverged"] for h in result.history)
    if c.robust is None:
        depths = ", ".join(f"{d:g}" for d in c.depths_m)
        loss_text = f"""Gradient tuning of `{c.controller}` from `{c.start}` at {depths} m
on {", ".join(c.references)} (hydrajax {hydrajax.__version__}, jax {jax.__version__}, optax
{optax.__version__}).  Loss: per (depth, reference) ISE of the true force / A^2, normalised by
the start parameters, geometric mean over references, `{c.reduction}` over depths
(temperature {c.temperature:g} on the log-loss).  1.0 = the start parameters."""
        robust_text = ""
        metrics_title = "Table 3/4 indices before / after (true force, 20 s, Ts = 0.01 s)"
    else:
        rc = c.robust
        specs = ", ".join(f"{n} <= {getattr(rc.specs, n):g}" for n in rc.specs.active)
        v = hydrajax.__version__
        loss_text = f"""Robust gradient tuning of `{c.controller}` from `{c.start}` (hydrajax {v},
jax {jax.__version__}, optax {optax.__version__}) against the specs {specs}, over rigs drawn
from the uncertainty in the configuration below (sensor noise, model mismatch, friction, the
whole depth range; the controller knows only its depth): {rc.scenarios} fresh rigs per
iteration + {rc.worst_case} worst-case rigs, each on square and sine.  Loss: `{rc.risk}`
(alpha {rc.cvar_alpha:g}) over rigs of w_p x normalised ISE + {rc.spec_weight:g} x spec
violations (`hydrajax.tune.robust`); the best point is chosen on {rc.validation_scenarios}
fixed validation rigs (seed {rc.validation_seed})."""
        robust_text = robust_markdown(robust_summary, result) if robust_summary else ""
        if starts:
            robust_text += starts_markdown(starts)
        metrics_title = (
            "Ideal rig (no noise, no mismatch): Table 3/4 indices before / after "
            "(true force, 20 s, Ts = 0.01 s)"
        )
    lines = rig_mod.line_models(c.rig, result.base.estimator_lines)
    truth_lines, estimator_lines = lines["truth_lines"], lines["estimator_lines"]
    text = f"""# Tuned {c.controller} gains: `{yaml_path.name}`

{loss_text}

- best validation loss: **{result.best_loss:.4f}** ({c.validation_horizon_s:g} s horizon) at
  iteration {result.best_iteration} of {result.iterations_done}
- rejected steps: {result.n_rejected}; diverged runs seen: {n_div}
- wall time of the job: {wall_s:.0f} s (tuning loop {result.wall_s:.0f} s)
- line models: truth plant {truth_lines}, the controller's estimator {estimator_lines}

{robust_text}
## {metrics_title}

{metrics_table(doc_metrics, c.depths_m)}
Square: first rising phase [0, 10 s); sine: whole 20 s.  Estimated-force indices are in
the YAML (`square_estimated`, `sine_estimated`).  health: the `hydrajax.health` verdict of
each 20 s run on the true force (error RMS, spectral peak, saturation, estimate departure over
its last second; divergence), `healthy` and `health_reasons` in the YAML.

## Loss history

{_history_summary(result)}
![loss history]({plots["loss"].name})

## Tracking

![square]({plots["square"].name})

![sine]({plots["sine"].name})

## Configuration

```yaml
{dump_config(c).rstrip()}
```
"""
    files.write_text(path, text)


# --- the whole report -----------------------------------------------------------------


def provenance(result, loss_value: float, wall_s: float | None = None) -> dict[str, Any]:
    """Provenance of a tuned gain file (versions and time are added by ``gains_io``)."""
    c = result.config
    prov: dict[str, Any] = {
        "source": "hydrajax tune",
        "start": c.start,
        "depths_m": [float(d) for d in c.depths_m],
        "references": list(c.references),
        "loss": f"{c.reduction} over depths of normalised ISE (1 = start), "
        f"{c.validation_horizon_s:g} s validation",
        "loss_value": float(loss_value),
        "iterations": int(result.iterations_done),
        "best_iteration": int(result.best_iteration),
        "seed": int(c.seed),
        "optax_version": optax.__version__,
        "rig": rig_mod.provenance(c.rig, result.base.estimator_lines),
        "config": c.to_dict(),
    }
    if wall_s is not None:
        prov["wall_s"] = float(wall_s)
    return prov


def best_params(result) -> ControllerParams:
    """The best validated parameters as concrete arrays."""
    p = from_unconstrained(jnp.asarray(result.best_vector), result.spec, result.base)
    return jax.tree_util.tree_map(lambda x: jnp.asarray(np.asarray(x)), p)


def write_partial(result, out_path: str | os.PathLike[str]) -> pathlib.Path:
    """The best-so-far gains of an interrupted run (``partial: true``, no metrics)."""
    prov = provenance(result, result.best_loss)
    return gains_io.save_gains(out_path, best_params(result), prov, {}, partial=True)


def write_report(
    result,
    out_path: str | os.PathLike[str],
    t_job_s: float,
    starts: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """Metrics, gain file, markdown and plots of a finished run.

    Args:
        result: :class:`hydrajax.tune.optimizer.OptimiseResult`.
        out_path: the gain file to write.
        t_job_s: ``time.perf_counter()`` at the start of the job (for the wall time).
        starts: a multi-start job's rows (``hydrajax.tune._multi_start``), listed in the
            report; None or empty for a single run.

    Returns:
        {"yaml", "markdown", "plots", "metrics", "params"}.
    """
    import time

    out = pathlib.Path(out_path)
    c = result.config
    prov = provenance(result, result.best_loss)
    after = as_file_params(best_params(result), prov)
    before = result.base
    m_before, tr_before = depth_metrics(before, c.depths_m, c.seed, c.rig)
    m_after, tr_after = depth_metrics(after, c.depths_m, c.seed, c.rig)
    doc_metrics = {
        depth_key(d): {"before": m_before[depth_key(d)], "after": m_after[depth_key(d)]}
        for d in c.depths_m
    }
    plots = {
        "loss": out.with_name(out.stem + "_loss.png"),
        "square": out.with_name(out.stem + "_square.png"),
        "sine": out.with_name(out.stem + "_sine.png"),
    }
    plot_loss(plots["loss"], result.history, result.validation, c)
    for name in REPORT_REFERENCES:
        plot_tracking(plots[name], name, c.depths_m, tr_before, tr_after, c.controller)
    wall = time.perf_counter() - t_job_s
    prov["wall_s"] = float(wall)
    header = (
        f"Tuned {c.controller} gains (hydrajax tune): start {c.start}, depths "
        f"{', '.join(f'{d:g}' for d in c.depths_m)} m, references {', '.join(c.references)}.\n"
        f"Report: {out.stem}.md.  metrics: Table 3/4 indices per depth, before/after, 20 s."
    )
    summary = None
    if c.robust is not None:
        from hydrajax.tune.robust_loop import robust_summary

        summary = robust_summary(after, c, jax.local_device_count())
        doc_metrics = {**doc_metrics, "robust_validation": _yaml_safe(summary)}
        header = (
            f"Robust-tuned {c.controller} gains (hydrajax tune): start {c.start}, specs "
            f"{', '.join(c.robust.specs.active)} over the uncertain rig.\n"
            f"Report: {out.stem}.md.  metrics: ideal-rig Table 3/4 indices per depth "
            "before/after, and robust_validation (each spec on the validation rigs)."
        )
    gains_io.save_gains(out, after, prov, doc_metrics, header=header)
    md = out.with_suffix(".md")
    write_markdown(md, result, doc_metrics, out, wall, plots, summary, starts)
    return {"yaml": out, "markdown": md, "plots": plots, "metrics": doc_metrics, "params": after}

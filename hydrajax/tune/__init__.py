"""Gradient tuning of the force controllers across depths.

``tune(config, out_path)`` runs the whole job: the horizon-curriculum Adam loop over one
jitted value-and-grad of the batched loss (all depths x references in one ``vmap``), then
the Table 3/4 metrics before/after, the gain file, a markdown report and plots.

Modules, in data-flow order: ``params`` (unconstrained vector <-> ControllerParams),
``loss`` (batched loss, divergence handling), ``config`` (the job and its YAML),
``optimizer`` (the loop, checkpoints, progress, CSV log), ``report`` (metrics and files).
"""

from __future__ import annotations

import os
import pathlib
import sys
import time
from typing import Any, NamedTuple, TextIO

from hydrajax.control.controller import ControllerParams
from hydrajax.tune.config import (
    ConfigError,
    RobustConfig,
    Stage,
    TuneConfig,
    default_config,
    load_config,
)
from hydrajax.tune.optimizer import OptimiseResult, optimise
from hydrajax.tune.params import from_unconstrained, make_spec, to_unconstrained

__all__ = [
    "ConfigError",
    "RobustConfig",
    "Stage",
    "TuneConfig",
    "TuneResult",
    "default_config",
    "from_unconstrained",
    "load_config",
    "make_spec",
    "to_unconstrained",
    "tune",
]

DEFAULT_OUT = pathlib.Path("tuning/results/tuned_efabc.yaml")


class TuneResult(NamedTuple):
    """Outcome of :func:`tune`.

    Attributes:
        params: best validated controller (as written to the file).
        loss: its validation loss (1.0 = start parameters).
        completed: all iterations ran (False: stopped early; the file is ``partial``).
        paths: files written ("yaml", "markdown", "log", "checkpoint", "plots").
        metrics: per depth, before/after Table 3/4 indices (empty if not completed).
        optimisation: the loop's full record.
        wall_s: wall time of the call.
    """

    params: ControllerParams
    loss: float
    completed: bool
    paths: dict[str, Any]
    metrics: dict[str, Any]
    optimisation: OptimiseResult
    wall_s: float


def start_path(out: pathlib.Path, i: int) -> pathlib.Path:
    """Where start ``i`` of a multi-start job keeps its checkpoint and CSV log."""
    return out.with_name(f"{out.stem}_start{i}{out.suffix}")


def _multi_start(config, out, resume, stop_after, progress, on_interrupt, devices):
    """``config.robust.starts`` runs with seeds seed, seed + 1, ...; the best by validation
    loss (the same validation rigs and start scales for all, so the losses compare).

    Each start keeps its own checkpoint and CSV log (:func:`start_path`), so ``resume``
    continues whichever was interrupted and reuses the finished ones.  The winner's CSV log
    is copied to the job's own log path.  Returns (the winner's result, one row per start).
    """
    import dataclasses

    from hydrajax import files
    from hydrajax.tune import optimizer as opt_mod
    from hydrajax.tune.robust_loop import optimise_robust

    n = config.robust.starts
    results, rows = [], []
    for i in range(n):
        cfg = dataclasses.replace(
            config,
            seed=config.seed + i,
            robust=dataclasses.replace(config.robust, starts=1),
        )
        if progress is not None:
            print(f"start {i + 1}/{n} (seed {cfg.seed})", file=progress)
        res = optimise_robust(
            cfg, start_path(out, i), resume, stop_after, progress, on_interrupt, devices
        )
        if not res.completed:
            return res, rows
        results.append(res)
        rows.append(
            {"start": i, "seed": cfg.seed, "validation_loss": float(res.best_loss),
             "log": str(opt_mod.log_path(start_path(out, i)).name)}
        )  # fmt: skip
    best = min(range(n), key=lambda i: results[i].best_loss)
    for row in rows:
        row["kept"] = row["start"] == best
    winner = opt_mod.log_path(start_path(out, best))
    files.write_text(opt_mod.log_path(out), winner.read_text(encoding="utf-8"))
    if progress is not None:
        losses = ", ".join(f"{r['validation_loss']:.4g}" for r in rows)
        print(f"multi-start: validation losses {losses}; kept start {best + 1}", file=progress)
    return results[best], rows


def tune(
    config: TuneConfig | None = None,
    out_path: str | os.PathLike[str] = DEFAULT_OUT,
    resume: bool = False,
    *,
    stop_after: int | None = None,
    progress: TextIO | None = sys.stderr,
    devices: int | None = None,
) -> TuneResult:
    """Run a tuning job and write its gain file, report and plots.

    Args:
        config: the job (default: the built-in main job, :func:`default_config`: robust
            EFABC).
        out_path: gain file to write; report, plots, CSV log and checkpoint go next to it.
        resume: continue from ``<out>.ckpt.npz`` (same config required).
        stop_after: stop after this many iterations (checkpointed; writes the best-so-far
            as a ``partial`` file) -- what an interruption does, for tests.
        progress: progress-bar stream (None: silent).
        devices: local devices the loss's runs are sharded over (``hydrajax.sharding``);
            None: every local device, at most one per run (depths x references).  Only
            the speed depends on it (results agree to rounding, ~1e-8).

    Returns:
        :class:`TuneResult`.

    Raises:
        KeyboardInterrupt: on Ctrl-C (Python's handler: wherever it lands), or, inside
            ``hydrajax.interrupt.stop_at_safe_points`` (the CLI), at the loop's next safe
            point after SIGINT / SIGTERM; the checkpoint and the best-so-far gains
            (``partial``) are written first, and ``resume=True`` then ends with exactly the
            uninterrupted run's gains.  Under ``stop_at_safe_points`` a signal that comes
            during the report (after the loop's last safe point) lets it finish.
    """
    from hydrajax.tune import optimizer as opt_mod
    from hydrajax.tune import report

    t0 = time.perf_counter()
    config = default_config() if config is None else config
    out = pathlib.Path(out_path)

    def on_interrupt(partial: OptimiseResult) -> None:
        report.write_partial(partial, out)
        if progress is not None:
            print(
                f"interrupted: best-so-far gains in {out} (partial), resume with --resume",
                file=progress,
            )

    if devices is None:
        import jax

        runs = (
            2 * (config.robust.scenarios + config.robust.worst_case)
            if config.robust is not None
            else len(config.depths_m) * len(config.references)
        )
        devices = min(jax.local_device_count(), runs)
    starts: list[dict[str, Any]] = []
    if config.robust is not None and config.robust.starts > 1:
        res, starts = _multi_start(config, out, resume, stop_after, progress, on_interrupt, devices)
    elif config.robust is not None:
        from hydrajax.tune.robust_loop import optimise_robust

        res = optimise_robust(config, out, resume, stop_after, progress, on_interrupt, devices)
    else:
        res = optimise(config, out, resume, stop_after, progress, on_interrupt, devices)
    paths: dict[str, Any] = {
        "log": opt_mod.log_path(out),
        "checkpoint": opt_mod.checkpoint_path(out),
    }
    if not res.completed:
        report.write_partial(res, out)
        paths["yaml"] = out
        params = report.best_params(res)
        return TuneResult(params, res.best_loss, False, paths, {}, res, time.perf_counter() - t0)
    try:
        files = report.write_report(res, out, t0, starts=starts)
    except KeyboardInterrupt:
        # Interrupted while simulating the before/after metrics: the loop is finished and
        # checkpointed, so keep its best gains as a partial file; --resume writes the report.
        on_interrupt(res)
        raise
    paths.update(yaml=files["yaml"], markdown=files["markdown"], plots=files["plots"])
    if progress is not None:
        print(
            f"wrote {files['yaml']} (validation loss {res.best_loss:.4f}, 1 = start), "
            f"{files['markdown']}",
            file=progress,
        )
    return TuneResult(
        files["params"],
        res.best_loss,
        True,
        paths,
        files["metrics"],
        res,
        time.perf_counter() - t0,
    )

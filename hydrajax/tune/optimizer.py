"""The tuning loop: curriculum, Adam, NaN-safe steps, validation, checkpoints (SPEC 7).

Per iteration: one jitted value-and-grad of J = log L over the whole batch (depths x
references, :func:`hydrajax.tune.loss.loss_and_grad`), then one step of
``optax.chain(clip_by_global_norm(c), adam)`` with an iteration-indexed schedule (warm
restarts per stage) times a learning-rate multiplier.  Gradients through long rollouts of
a badly tuned loop explode (PERF_NOTES), so the horizon grows stage by stage
(2 -> 5 -> 10 -> 20 s by default); each stage has its own sample count K, hence one
compile per stage.

A step is *rejected* when J or the gradient is non-finite or a run diverged: the
parameters and optimiser state go back to the last accepted point (to the best validated
point at a stage start) and the multiplier halves.  The full-horizon validation loss is
evaluated every ``validate_every`` iterations (for free in a stage whose horizon is the
validation horizon) and the best validated parameters are the result.

Checkpoints (``<out>.ckpt.npz``, written atomically) hold everything the loop carries, so
``resume`` reproduces an uninterrupted run bit for bit.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import pathlib
import sys
import time
from collections.abc import Callable
from typing import Any, NamedTuple, TextIO

import jax
import jax.numpy as jnp
import numpy as np
import optax

from hydrajax import files, gains_io
from hydrajax.control.controller import ControllerParams
from hydrajax.tune import loss as loss_mod
from hydrajax.tune.config import TuneConfig
from hydrajax.tune.params import ParamSpec, from_unconstrained, to_unconstrained

CHECKPOINT_VERSION = 1


class OptimiseResult(NamedTuple):
    """What the loop produced.

    Attributes:
        config: the job.
        spec: vector layout.
        base: start parameters.
        start_vector, best_vector, final_vector: unconstrained vectors.
        best_loss: best validation loss (1.0 = start).
        best_iteration: iterations done when the best was reached.
        iterations_done: iterations completed (== total unless stopped early).
        completed: all iterations done.
        history: one dict per iteration (the CSV rows).
        validation: one dict per validation (iteration, loss, per-depth losses).
        n_rejected: rejected steps.
        timings: per stage: compile seconds, median seconds per iteration.
        wall_s: wall time of this call.
    """

    config: TuneConfig
    spec: ParamSpec
    base: ControllerParams
    start_vector: np.ndarray
    best_vector: np.ndarray
    final_vector: np.ndarray
    best_loss: float
    best_iteration: int
    iterations_done: int
    completed: bool
    history: list[dict[str, Any]]
    validation: list[dict[str, Any]]
    n_rejected: int
    timings: list[dict[str, Any]]
    wall_s: float


# --- setup helpers --------------------------------------------------------------------


def start_params(config: TuneConfig) -> ControllerParams:
    """The start point: a preset by name, or a gain file."""
    if config.start in gains_io.PRESETS:
        return gains_io.load_preset(config.start, config.controller)
    params = gains_io.load_gains(config.start).params
    if params.kind != config.controller:
        raise ValueError(
            f"start file {config.start} holds {params.kind} gains, the job tunes "
            f"{config.controller}"
        )
    return params


def loss_settings(config: TuneConfig, devices: int = 1) -> loss_mod.LossSettings:
    """The static loss settings of a job (``devices``: shard its runs, execution only)."""
    return loss_mod.LossSettings(
        devices=devices,
        reduction=config.reduction,
        temperature=float(config.temperature),
        reference_weights=tuple(float(w) for w in config.reference_weights),
        settle_weight=float(config.settle_weight),
        settle_time_s=float(config.settle_time_s),
        effort_weight=float(config.effort_weight),
        overshoot_weight=float(config.overshoot_weight),
        divergence_force_n=float(config.divergence_force_n),
    )


def learning_rate(config: TuneConfig, iteration: int) -> float:
    """Peak-relative schedule value at ``iteration`` (0-based), before the multiplier.

    ``cosine``: every stage restarts (a new horizon is a new problem) at
    ``learning_rate * stage_lr_decay**s``, warms up linearly from 10 % over
    ``warmup_iterations`` and decays by a half cosine to ``final_lr_fraction`` of its peak.
    ``exponential``: one decay from ``learning_rate`` to ``final_lr_fraction`` of it over
    all iterations.  ``constant``: ``learning_rate``.
    """
    lr, frac = float(config.learning_rate), float(config.final_lr_fraction)
    if config.schedule == "constant":
        return lr
    if config.schedule == "exponential":
        return lr * frac ** (iteration / max(config.total_iterations - 1, 1))
    s = stage_of(config, iteration)
    j = iteration - sum(st.iterations for st in config.stages[:s])
    n = config.stages[s].iterations
    peak = lr * float(config.stage_lr_decay) ** s
    warm = min(config.warmup_iterations, n - 1)
    if j < warm:
        return peak * (0.1 + 0.9 * j / warm)
    span = max(n - 1 - warm, 1)
    cos = 0.5 * (1.0 + math.cos(math.pi * (j - warm) / span))
    return peak * (frac + (1.0 - frac) * cos)


def make_optimizer(config: TuneConfig) -> optax.GradientTransformation:
    """``chain(clip_by_global_norm(c), adam(1))``: the loop multiplies the Adam direction by
    the iteration-indexed schedule and the NaN-safety multiplier (so that a rejected step,
    which does not advance Adam, does not shift the schedule either)."""
    return optax.chain(optax.clip_by_global_norm(float(config.clip_norm)), optax.adam(1.0))


def stage_of(config: TuneConfig, iteration: int) -> int:
    """Index of the stage that runs iteration ``iteration`` (0-based)."""
    end = 0
    for s, stage in enumerate(config.stages):
        end += stage.iterations
        if iteration < end:
            return s
    return len(config.stages) - 1


def n_samples(horizon_s: float, ts_s: float = 0.01) -> int:
    """Samples K of a horizon (as ``make_reference`` counts them)."""
    return int(round(horizon_s / ts_s))


def checkpoint_path(out_path: str | os.PathLike[str]) -> pathlib.Path:
    """``tuned.yaml`` -> ``tuned.ckpt.npz`` next to it."""
    p = pathlib.Path(out_path)
    return p.with_name(p.stem + ".ckpt.npz")


def log_path(out_path: str | os.PathLike[str]) -> pathlib.Path:
    """``tuned.yaml`` -> ``tuned.csv`` (the per-iteration log)."""
    p = pathlib.Path(out_path)
    return p.with_name(p.stem + ".csv")


# --- checkpoints ----------------------------------------------------------------------


def _config_json(config: TuneConfig) -> str:
    return json.dumps(config.to_dict(), sort_keys=True)


def _text_array(text: str) -> np.ndarray:
    """Text as UTF-8 bytes (a numpy unicode array would take 4 bytes a character)."""
    return np.frombuffer(text.encode("utf-8"), dtype=np.uint8)


def _array_text(a: np.ndarray) -> str:
    return np.asarray(a, dtype=np.uint8).tobytes().decode("utf-8")


class _Loop:
    """Mutable loop state; everything in it goes into the checkpoint."""

    def __init__(self, x0: np.ndarray, opt_state: Any, key: np.ndarray):
        self.iteration = 0
        self.x = x0
        self.opt_state = opt_state
        self.lr_mult = 1.0
        self.key = key
        self.best_x = x0
        self.best_loss = math.inf
        self.best_iteration = 0
        self.best_opt = opt_state
        self.good_x: np.ndarray | None = None  # last accepted point (None at a stage start)
        self.good_opt: Any = None
        self.good_loss = math.inf  # its loss
        self.n_rejected = 0
        self.history: list[dict[str, Any]] = []
        self.validation: list[dict[str, Any]] = []

    def to_arrays(self, config: TuneConfig) -> dict[str, np.ndarray]:
        opt_leaves = jax.tree_util.tree_leaves(self.opt_state)
        out = {
            "version": np.asarray(CHECKPOINT_VERSION),
            "config_json": _text_array(_config_json(config)),
            "iteration": np.asarray(self.iteration),
            "vector": np.asarray(self.x),
            "lr_mult": np.asarray(self.lr_mult),
            "rng": np.asarray(self.key),
            "best_vector": np.asarray(self.best_x),
            "best_loss": np.asarray(self.best_loss),
            "best_iteration": np.asarray(self.best_iteration),
            "has_good": np.asarray(self.good_x is not None),
            "good_vector": np.asarray(self.x if self.good_x is None else self.good_x),
            "good_loss": np.asarray(self.good_loss),
            "n_rejected": np.asarray(self.n_rejected),
            "history_json": _text_array(json.dumps(self.history)),
            "validation_json": _text_array(json.dumps(self.validation)),
            "n_opt": np.asarray(len(opt_leaves)),
        }
        good_leaves = jax.tree_util.tree_leaves(
            self.opt_state if self.good_opt is None else self.good_opt
        )
        best_leaves = jax.tree_util.tree_leaves(self.best_opt)
        for i, (a, b, c) in enumerate(zip(opt_leaves, good_leaves, best_leaves, strict=True)):
            out[f"opt_{i}"] = np.asarray(a)
            out[f"good_opt_{i}"] = np.asarray(b)
            out[f"best_opt_{i}"] = np.asarray(c)
        return out

    @classmethod
    def from_arrays(cls, d: Any, config: TuneConfig, opt_template: Any, source: str) -> _Loop:
        if int(d["version"]) != CHECKPOINT_VERSION:
            raise ValueError(f"{source}: checkpoint version {int(d['version'])} is not supported")
        saved = json.loads(_array_text(d["config_json"]))
        if saved != json.loads(_config_json(config)):
            diff = sorted(k for k in saved if saved[k] != config.to_dict().get(k))
            raise ValueError(
                f"{source}: checkpoint was made with a different config "
                f"(differs in: {', '.join(diff) or 'keys'}); remove it or drop --resume"
            )
        treedef = jax.tree_util.tree_structure(opt_template)
        n = int(d["n_opt"])

        def tree(prefix: str) -> Any:
            return jax.tree_util.tree_unflatten(
                treedef, [jnp.asarray(d[f"{prefix}_{i}"]) for i in range(n)]
            )

        opt, good_opt = tree("opt"), tree("good_opt")
        loop = cls(np.asarray(d["vector"]), opt, np.asarray(d["rng"]))
        loop.iteration = int(d["iteration"])
        loop.lr_mult = float(d["lr_mult"])
        loop.best_x = np.asarray(d["best_vector"])
        loop.best_loss = float(d["best_loss"])
        loop.best_iteration = int(d["best_iteration"])
        loop.best_opt = tree("best_opt")
        if bool(d["has_good"]):
            loop.good_x, loop.good_opt = np.asarray(d["good_vector"]), good_opt
        loop.good_loss = float(d["good_loss"])
        loop.n_rejected = int(d["n_rejected"])
        loop.history = json.loads(_array_text(d["history_json"]))
        loop.validation = json.loads(_array_text(d["validation_json"]))
        return loop


def save_checkpoint(path: pathlib.Path, loop: _Loop, config: TuneConfig) -> None:
    """Write the loop state atomically."""
    files.write_npz(path, loop.to_arrays(config))


def load_checkpoint(path: pathlib.Path, config: TuneConfig, opt_template: Any) -> _Loop:
    """Read a checkpoint written by :func:`save_checkpoint` for the same config."""
    with np.load(path, allow_pickle=False) as d:
        return _Loop.from_arrays(d, config, opt_template, str(path))


# --- progress and log -----------------------------------------------------------------


def _fmt_time(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(round(s))
    return f"{s // 60}:{s % 60:02d}"


def _fmt(x: float, spec: str) -> str:
    """A number for people; never 'nan'."""
    return format(x, spec) if math.isfinite(x) else "nonfinite"


class Progress:
    """One line per iteration on ``stream`` (a ``\\r``-updated line when it is a tty)."""

    def __init__(self, stream: TextIO | None, total: int):
        self.stream, self.total = stream, total
        self.tty = bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())

    def line(self, text: str) -> None:
        if self.stream is None:
            return
        if self.tty:
            self.stream.write("\r\x1b[2K" + text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def message(self, text: str) -> None:
        """A line that stays (stage changes, validations)."""
        if self.stream is None:
            return
        if self.tty:
            self.stream.write("\r\x1b[2K" + text + "\n")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.stream is not None and self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _csv_fields(depths: tuple[float, ...]) -> list[str]:
    per_depth = [f"loss_{d:g}m" for d in depths]
    return [
        "iteration",
        "stage",
        "horizon_s",
        "loss",
        *per_depth,
        "n_diverged",
        "accepted",
        "grad_norm",
        "lr",
        "val_loss",
        "seconds",
    ]


def write_log(path: pathlib.Path, loop: _Loop, config: TuneConfig) -> None:
    """(Re)write the CSV log from the history (atomic; rewritten whole, so a resumed run's
    log has no duplicate or missing rows)."""
    fields = _csv_fields(config.depths_m)
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=fields)
    w.writeheader()
    for row in loop.history:
        w.writerow({k: ("" if row.get(k) is None else row[k]) for k in fields})
    files.write_text(path, buf.getvalue())


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


# --- the loop -------------------------------------------------------------------------


def optimise(
    config: TuneConfig,
    out_path: str | os.PathLike[str],
    resume: bool = False,
    stop_after: int | None = None,
    progress: TextIO | None = sys.stderr,
    on_interrupt: Callable[[OptimiseResult], None] | None = None,
    devices: int = 1,
) -> OptimiseResult:
    """Run (or continue) the tuning loop of ``config``.

    Args:
        config: the job.
        out_path: the gain file the job will write; the checkpoint and the CSV log go
            next to it (``<stem>.ckpt.npz``, ``<stem>.csv``).
        resume: continue from the checkpoint (it must come from the same config).
        stop_after: stop once this many iterations are done (checkpointed), as an
            interruption would (for tests); None runs to the end.
        progress: stream for the progress bar (None: silent).
        on_interrupt: called with the best-so-far result on KeyboardInterrupt (after the
            checkpoint is written), before the interrupt propagates.
        devices: shard the depths x references runs of every loss evaluation over this
            many local devices (the same loss and gradient to rounding; a checkpoint made
            with one device count resumes with another).

    Returns:
        The result; ``best_vector`` holds the best validated parameters.
    """
    t_call = time.perf_counter()
    out = pathlib.Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    ckpt, log = checkpoint_path(out), log_path(out)

    base = start_params(config)
    x0_j, spec = to_unconstrained(base, config.controller, config.freeze)
    x0 = np.asarray(x0_j, dtype=np.float64)
    settings = loss_settings(config, devices)
    opt = make_optimizer(config)
    total = config.total_iterations
    update = jax.jit(opt.update)

    # The start's raw terms on the validation horizon normalise every loss; the shorter
    # stage horizons take the prefix of the same runs (the loop is causal).
    val_batch = loss_mod.make_batch(config.depths_m, config.references, config.validation_horizon_s)
    eval_key = jax.random.PRNGKey(config.seed)
    _, _, traj0 = loss_mod.evaluate(base, val_batch, eval_key, settings=settings)
    u_max = val_batch.plants.valve.u_max_ma[None, :]
    k_val = n_samples(config.validation_horizon_s)
    val_scales = np.asarray(loss_mod.raw_terms(traj0, u_max, settings)[0])
    stage_scales = [
        np.asarray(loss_mod.raw_terms(traj0, u_max, settings, n_samples(s.horizon_s))[0])
        for s in config.stages
    ]
    if not np.all(np.isfinite(val_scales) & (val_scales > 0)):
        raise ValueError("the start parameters diverge on the validation horizon")

    def validate_point(x: np.ndarray) -> tuple[float, np.ndarray]:
        params = from_unconstrained(jnp.asarray(x), spec, base)
        terms, _, _ = loss_mod.evaluate(params, val_batch, eval_key, settings=settings)
        j, per_depth = loss_mod.reduce_terms(terms, jnp.asarray(val_scales), settings)
        return float(np.exp(float(j))), np.asarray(per_depth)

    if resume and ckpt.exists():
        loop = load_checkpoint(ckpt, config, opt.init(jnp.asarray(x0)))
        if progress is not None:
            print(f"resuming from {ckpt} at iteration {loop.iteration}/{total}", file=progress)
    else:
        if resume and progress is not None:
            print(f"no checkpoint at {ckpt}: starting afresh", file=progress)
        loop = _Loop(x0, opt.init(jnp.asarray(x0)), np.asarray(jax.random.PRNGKey(config.seed)))

    bar = Progress(progress, total)
    timings: list[dict[str, Any]] = [
        {"stage": s + 1, "horizon_s": st.horizon_s, "iterations": st.iterations}
        for s, st in enumerate(config.stages)
    ]
    step_times: dict[int, list[float]] = {}

    def record_validation(k: int, loss: float, per_depth: np.ndarray) -> None:
        loop.validation.append(
            {"iteration": k, "loss": loss, "per_depth": [float(v) for v in per_depth]}
        )
        if loss < loop.best_loss:
            loop.best_loss, loop.best_x, loop.best_iteration = loss, loop.x.copy(), k
            loop.best_opt = loop.opt_state

    def result(completed: bool) -> OptimiseResult:
        return OptimiseResult(
            config=config,
            spec=spec,
            base=base,
            start_vector=x0,
            best_vector=loop.best_x,
            final_vector=loop.x,
            best_loss=loop.best_loss,
            best_iteration=loop.best_iteration,
            iterations_done=loop.iteration,
            completed=completed,
            history=loop.history,
            validation=loop.validation,
            n_rejected=loop.n_rejected,
            timings=timings,
            wall_s=time.perf_counter() - t_call,
        )

    def eta(i_next: int) -> float:
        """Seconds left: measured step times, scaled by horizon for stages not yet run."""
        per_sim_s = [np.median(v) / config.stages[s].horizon_s for s, v in step_times.items() if v]
        rate = float(np.median(per_sim_s)) if per_sim_s else math.nan
        compile_s = [t["compile_s"] for t in timings if "compile_s" in t]
        c_est = float(np.mean(compile_s)) if compile_s else math.nan
        left = 0.0
        for i in range(i_next, total):
            s = stage_of(config, i)
            v = step_times.get(s)
            left += float(np.median(v)) if v else rate * config.stages[s].horizon_s
        if i_next < total:
            later = range(stage_of(config, i_next), len(config.stages))
            left += c_est * sum(1 for s in later if s not in step_times)
        return left

    current_stage, batch, scales = -1, None, None
    try:
        if loop.iteration == 0 and not loop.validation:
            record_validation(0, *validate_point(loop.x))
            bar.message(f"start: validation loss {loop.best_loss:.4f} (1 = start parameters)")
        while loop.iteration < total:
            i = loop.iteration
            s = stage_of(config, i)
            stage = config.stages[s]
            if s != current_stage:
                current_stage = s
                batch = loss_mod.make_batch(config.depths_m, config.references, stage.horizon_s)
                scales = jnp.asarray(stage_scales[s])
                if i == sum(st.iterations for st in config.stages[:s]):
                    # Nothing accepted yet at this horizon.
                    loop.good_x, loop.good_opt, loop.good_loss = None, None, math.inf
                bar.message(
                    f"stage {s + 1}/{len(config.stages)}: {stage.horizon_s:g} s windows, "
                    f"{stage.iterations} iterations (compiling...)"
                )
            t0 = time.perf_counter()
            key = jax.random.fold_in(jnp.asarray(loop.key), i)
            (j, aux), g = loss_mod.loss_and_grad(
                jnp.asarray(loop.x), base, batch, scales, key, spec=spec, settings=settings
            )
            j, g = float(j), np.asarray(g)
            per_depth = np.asarray(aux.per_depth)
            n_div = int(aux.n_diverged)
            dt = time.perf_counter() - t0
            if s not in step_times:
                step_times[s] = []
                timings[s]["first_call_s"] = dt
            else:
                if not step_times[s]:  # first call = compile + one step
                    timings[s]["compile_s"] = max(timings[s]["first_call_s"] - dt, 0.0)
                step_times[s].append(dt)
            gnorm = float(np.sqrt(np.sum(g * g))) if np.all(np.isfinite(g)) else math.inf
            accepted = math.isfinite(j) and math.isfinite(gnorm) and n_div == 0
            # A loss jump means the last step crossed a stability edge: undo it.
            blew_up = accepted and math.exp(j) > config.max_loss_increase * loop.good_loss
            accepted = accepted and not blew_up
            lr = learning_rate(config, i) * loop.lr_mult
            val_loss = None
            if accepted:
                loss_now = math.exp(j)
                if n_samples(stage.horizon_s) == k_val:
                    # Full horizon: this evaluation is a validation of the current point.
                    record_validation(i, loss_now, per_depth)
                    val_loss = loss_now
                updates, new_opt = update(jnp.asarray(g), loop.opt_state, jnp.asarray(loop.x))
                new_x = loop.x + lr * np.asarray(updates)
                loop.good_x, loop.good_opt, loop.good_loss = loop.x, loop.opt_state, loss_now
                loop.x, loop.opt_state = new_x, new_opt
                loop.lr_mult = min(1.0, loop.lr_mult * config.lr_recovery)
            else:
                loss_now = math.exp(j) if math.isfinite(j) else math.inf
                loop.n_rejected += 1
                loop.lr_mult *= 0.5
                if loop.good_x is not None and not np.array_equal(loop.good_x, loop.x):
                    loop.x, loop.opt_state = loop.good_x, loop.good_opt
                else:
                    loop.x = loop.best_x.copy()
            loop.iteration = i + 1
            k = loop.iteration
            if (k % config.validate_every == 0 or k == total) and not (
                n_samples(stage.horizon_s) == k_val and k != total
            ):
                v_loss, v_depth = validate_point(loop.x)
                record_validation(k, v_loss, v_depth)
                val_loss = v_loss
                if v_loss > config.max_loss_increase * loop.best_loss:
                    # The short windows led over a stability edge of the full horizon:
                    # back to the best validated point, with half the step.
                    loop.x, loop.opt_state = loop.best_x.copy(), loop.best_opt
                    loop.good_x, loop.good_opt, loop.good_loss = None, None, math.inf
                    loop.lr_mult *= 0.5
                    loop.n_rejected += 1
                    bar.message(
                        f"it {k}: validation loss {v_loss:.4g} > {config.max_loss_increase:g} x "
                        f"best {loop.best_loss:.4g}: back to iteration {loop.best_iteration}"
                    )
            worst = int(np.argmax(per_depth))
            loop.history.append(
                {
                    "iteration": k,
                    "stage": s + 1,
                    "horizon_s": stage.horizon_s,
                    "loss": _finite_or_none(loss_now),
                    **{
                        f"loss_{d:g}m": _finite_or_none(float(v))
                        for d, v in zip(config.depths_m, per_depth, strict=True)
                    },
                    "n_diverged": n_div,
                    "accepted": int(accepted),
                    "grad_norm": _finite_or_none(gnorm),
                    "lr": lr,
                    "val_loss": val_loss,
                    "seconds": dt,
                }
            )
            bar.line(
                f"it {k}/{total}  stage {s + 1} ({stage.horizon_s:g} s)  "
                f"loss {_fmt(loss_now, '.4f')}  worst {config.depths_m[worst]:g} m  "
                f"|g| {_fmt(gnorm, '.2e')}  lr {lr:.3g}  {dt:.2f} s/it  "
                f"best val {loop.best_loss:.4f}  ETA {_fmt_time(eta(k))}"
                + (
                    ""
                    if accepted
                    else f"  REJECTED ({'loss jump' if blew_up else f'{n_div} diverged'})"
                )
            )
            if k % config.checkpoint_every == 0 or k == total:
                save_checkpoint(ckpt, loop, config)
                write_log(log, loop, config)
            if stop_after is not None and k >= stop_after and k < total:
                save_checkpoint(ckpt, loop, config)
                write_log(log, loop, config)
                bar.close()
                return result(completed=False)
        bar.close()
        for s, v in step_times.items():
            if v:
                timings[s]["step_s"] = float(np.median(v))
        save_checkpoint(ckpt, loop, config)
        write_log(log, loop, config)
    except KeyboardInterrupt:
        # The loop variables change only at the end of an iteration: they are consistent.
        # (Also after the last iteration: an interrupt while the final checkpoint is being
        # written must still leave the best-so-far file; --resume then only reports.)
        save_checkpoint(ckpt, loop, config)
        write_log(log, loop, config)
        bar.close()
        if on_interrupt is not None:
            on_interrupt(result(completed=False))
        raise
    return result(completed=True)

"""The tuning loop: curriculum, Adam, NaN-safe steps, validation, checkpoints.

Per iteration: one jitted value-and-grad of J = log L over the whole batch (depths x
references, :func:`hydrajax.tune.loss.loss_and_grad`), then one step of
``optax.chain(clip_by_global_norm(c), adam)`` with an iteration-indexed schedule (warm
restarts per stage) times a learning-rate multiplier.  Gradients through long rollouts of
a badly tuned loop explode (docs/performance.md), so the horizon grows stage by stage
(2 -> 5 -> 10 -> 20 s by default); each stage has its own sample count K, hence one
compile per stage.

A step is *rejected* when J or the gradient is non-finite or a run diverged: the
parameters and optimiser state go back to the last accepted point (to the best validated
point at a stage start) and the multiplier halves.  The full-horizon validation loss is
evaluated every ``validate_every`` iterations (for free in a stage whose horizon is the
validation horizon) and the best validated parameters are the result.

Checkpoints (``<out>.ckpt.npz``, written atomically) hold everything the loop carries, so
``resume`` reproduces an uninterrupted run bit for bit.

Interrupts: the carried state is replaced only at the end of an iteration, so the
checkpoint written on a ``KeyboardInterrupt`` is a point the uninterrupted run passes
through.  A Ctrl-C from Python's default handler lands anywhere (library use); under
``hydrajax.interrupt.stop_at_safe_points`` (the CLI) a signal only requests a stop and the
loop raises at its next safe point (``interrupt.check``: after the start-up, the start
validation, each iteration with its validation, each checkpoint write).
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

from hydrajax import files, gains_io, interrupt
from hydrajax.control.controller import ControllerParams
from hydrajax.schema import finite_or_none
from hydrajax.tune import loss as loss_mod
from hydrajax.tune.config import TuneConfig
from hydrajax.tune.params import (
    ParamSpec,
    from_unconstrained,
    off_frontend,
    to_unconstrained,
)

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
        worst_case: robust jobs: the rigs each stage's worst-case search found
            (``hydrajax.tune.robust_loop``); empty otherwise.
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
    worst_case: tuple[dict[str, Any], ...] = ()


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


def make_schedule(config: TuneConfig) -> optax.Schedule:
    """The iteration-indexed learning rate of a job, before the NaN-safety multiplier.

    ``cosine``: every stage restarts (a new horizon is a new problem) at
    ``learning_rate * stage_lr_decay**s``, warms up linearly from 10 % over
    ``warmup_iterations`` and decays by a half cosine to ``final_lr_fraction`` of its peak
    at the stage's last iteration (``optax.warmup_cosine_decay_schedule`` per stage, joined
    by ``optax.join_schedules``).  ``exponential``: one decay from ``learning_rate`` to
    ``final_lr_fraction`` of it over all iterations.  ``constant``: ``learning_rate``.
    """
    lr, frac = float(config.learning_rate), float(config.final_lr_fraction)
    if config.schedule == "constant":
        return optax.constant_schedule(lr)
    if config.schedule == "exponential":
        return optax.exponential_decay(lr, max(config.total_iterations - 1, 1), frac)
    pieces, boundaries, start = [], [], 0
    for s, stage in enumerate(config.stages):
        n = stage.iterations
        peak = lr * float(config.stage_lr_decay) ** s
        warm = min(config.warmup_iterations, n - 1)
        span = max(n - 1 - warm, 1)
        pieces.append(
            optax.warmup_cosine_decay_schedule(0.1 * peak, peak, warm, warm + span, frac * peak)
        )
        if s:
            boundaries.append(start)
        start += n
    return optax.join_schedules(pieces, boundaries)


def learning_rate(config: TuneConfig, iteration: int) -> float:
    """:func:`make_schedule` of ``config`` at ``iteration`` (0-based), as a float."""
    return float(make_schedule(config)(iteration))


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


def text_array(text: str) -> np.ndarray:
    """Text as UTF-8 bytes (a numpy unicode array would take 4 bytes a character)."""
    return np.frombuffer(text.encode("utf-8"), dtype=np.uint8)


def array_text(a: np.ndarray) -> str:
    return np.asarray(a, dtype=np.uint8).tobytes().decode("utf-8")


class LoopState(NamedTuple):
    """Everything the loop carries from one iteration to the next (all of it checkpointed).

    The step logic is a set of functions of this state (:func:`judge_step`,
    :func:`apply_step`, :func:`with_validation`, :func:`rollback_to_best`,
    :func:`start_stage`), each returning a new state; :func:`optimise` only orchestrates.

    Attributes:
        iteration: iterations done.
        x: current unconstrained vector; opt_state: its Adam state.
        lr_mult: NaN-safety multiplier of the schedule (halves on a rejected step).
        key: PRNG key of the job (folded with the iteration for each loss evaluation).
        best_x, best_loss, best_iteration, best_opt: the best validated point.
        good_x, good_opt, good_loss: the last accepted point of this stage (None / inf at a
            stage start: nothing accepted yet at this horizon).
        n_rejected: rejected steps so far.
        history: one dict per iteration (the CSV rows); validation: one per validation.
    """

    iteration: int
    x: np.ndarray
    opt_state: Any
    lr_mult: float
    key: np.ndarray
    best_x: np.ndarray
    best_loss: float
    best_iteration: int
    best_opt: Any
    good_x: np.ndarray | None
    good_opt: Any
    good_loss: float
    n_rejected: int
    history: tuple[dict[str, Any], ...]
    validation: tuple[dict[str, Any], ...]


def initial_state(x0: np.ndarray, opt_state: Any, key: np.ndarray) -> LoopState:
    """The state before the first iteration."""
    return LoopState(
        iteration=0,
        x=x0,
        opt_state=opt_state,
        lr_mult=1.0,
        key=key,
        best_x=x0,
        best_loss=math.inf,
        best_iteration=0,
        best_opt=opt_state,
        good_x=None,
        good_opt=None,
        good_loss=math.inf,
        n_rejected=0,
        history=(),
        validation=(),
    )


class StepVerdict(NamedTuple):
    """What one loss evaluation says about the current point.

    Attributes:
        accepted: J and the gradient are finite, no run diverged and the loss did not jump.
        blew_up: finite, but more than ``max_loss_increase`` x the last accepted loss (the
            last step crossed a stability edge).
        loss: exp(J) (inf if J is not finite).
        grad_norm: Euclidean norm of the gradient (inf if not finite).
    """

    accepted: bool
    blew_up: bool
    loss: float
    grad_norm: float


def judge_step(
    j: float, g: np.ndarray, n_diverged: int, good_loss: float, max_loss_increase: float
) -> StepVerdict:
    """Accept or reject the point just evaluated (pure)."""
    gnorm = float(np.sqrt(np.sum(g * g))) if np.all(np.isfinite(g)) else math.inf
    finite = math.isfinite(j) and math.isfinite(gnorm) and n_diverged == 0
    loss = math.exp(j) if math.isfinite(j) else math.inf
    blew_up = finite and loss > max_loss_increase * good_loss
    return StepVerdict(finite and not blew_up, blew_up, loss, gnorm)


def apply_step(
    state: LoopState,
    verdict: StepVerdict,
    g: np.ndarray,
    lr: float,
    update: Callable[..., tuple[Any, Any]],
    lr_recovery: float,
) -> LoopState:
    """Take the optimiser step (accepted) or roll back (rejected).

    Accepted: Adam's update scaled by ``lr``; the old point becomes the last good one and the
    multiplier recovers.  Rejected: back to the last accepted point of this stage (or to the
    best validated point if there is none, or if it is the point that just failed), with
    half the step.

    Args:
        state: the loop state at the evaluated point.
        verdict: :func:`judge_step` of that evaluation.
        g: the gradient there.
        lr: schedule value x multiplier for this iteration.
        update: ``optax`` update function ``(g, opt_state, x) -> (updates, opt_state)``.
        lr_recovery: factor by which the multiplier grows back after an accepted step.
    """
    if verdict.accepted:
        updates, new_opt = update(jnp.asarray(g), state.opt_state, jnp.asarray(state.x))
        return state._replace(
            x=state.x + lr * np.asarray(updates),
            opt_state=new_opt,
            good_x=state.x,
            good_opt=state.opt_state,
            good_loss=verdict.loss,
            lr_mult=min(1.0, state.lr_mult * lr_recovery),
        )
    state = state._replace(n_rejected=state.n_rejected + 1, lr_mult=state.lr_mult * 0.5)
    if state.good_x is not None and not np.array_equal(state.good_x, state.x):
        return state._replace(x=state.good_x, opt_state=state.good_opt)
    return state._replace(x=state.best_x.copy())


def with_validation(
    state: LoopState, iteration: int, loss: float, per_depth: np.ndarray
) -> LoopState:
    """Record a full-horizon validation of ``state.x``; it becomes the best if it is."""
    entry = {"iteration": iteration, "loss": loss, "per_depth": [float(v) for v in per_depth]}
    state = state._replace(validation=(*state.validation, entry))
    if loss < state.best_loss:
        state = state._replace(
            best_loss=loss,
            best_x=state.x.copy(),
            best_iteration=iteration,
            best_opt=state.opt_state,
        )
    return state


def rollback_to_best(state: LoopState) -> LoopState:
    """Back to the best validated point with half the step (the short windows led over a
    stability edge of the full horizon)."""
    return start_stage(state)._replace(
        x=state.best_x.copy(),
        opt_state=state.best_opt,
        lr_mult=state.lr_mult * 0.5,
        n_rejected=state.n_rejected + 1,
    )


def start_stage(state: LoopState) -> LoopState:
    """Nothing is accepted yet at a new horizon."""
    return state._replace(good_x=None, good_opt=None, good_loss=math.inf)


def state_to_arrays(state: LoopState, config: TuneConfig) -> dict[str, np.ndarray]:
    """The checkpoint's arrays (format ``CHECKPOINT_VERSION``)."""
    opt_leaves = jax.tree_util.tree_leaves(state.opt_state)
    out = {
        "version": np.asarray(CHECKPOINT_VERSION),
        "config_json": text_array(_config_json(config)),
        "iteration": np.asarray(state.iteration),
        "vector": np.asarray(state.x),
        "lr_mult": np.asarray(state.lr_mult),
        "rng": np.asarray(state.key),
        "best_vector": np.asarray(state.best_x),
        "best_loss": np.asarray(state.best_loss),
        "best_iteration": np.asarray(state.best_iteration),
        "has_good": np.asarray(state.good_x is not None),
        "good_vector": np.asarray(state.x if state.good_x is None else state.good_x),
        "good_loss": np.asarray(state.good_loss),
        "n_rejected": np.asarray(state.n_rejected),
        "history_json": text_array(json.dumps(list(state.history))),
        "validation_json": text_array(json.dumps(list(state.validation))),
        "n_opt": np.asarray(len(opt_leaves)),
    }
    good_leaves = jax.tree_util.tree_leaves(
        state.opt_state if state.good_opt is None else state.good_opt
    )
    best_leaves = jax.tree_util.tree_leaves(state.best_opt)
    for i, (a, b, c) in enumerate(zip(opt_leaves, good_leaves, best_leaves, strict=True)):
        out[f"opt_{i}"] = np.asarray(a)
        out[f"good_opt_{i}"] = np.asarray(b)
        out[f"best_opt_{i}"] = np.asarray(c)
    return out


def state_from_arrays(d: Any, config: TuneConfig, opt_template: Any, source: str) -> LoopState:
    """Inverse of :func:`state_to_arrays`; refuses another version or another config."""
    if int(d["version"]) != CHECKPOINT_VERSION:
        raise ValueError(f"{source}: checkpoint version {int(d['version'])} is not supported")
    saved = json.loads(array_text(d["config_json"]))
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

    has_good = bool(d["has_good"])
    return LoopState(
        iteration=int(d["iteration"]),
        x=np.asarray(d["vector"]),
        opt_state=tree("opt"),
        lr_mult=float(d["lr_mult"]),
        key=np.asarray(d["rng"]),
        best_x=np.asarray(d["best_vector"]),
        best_loss=float(d["best_loss"]),
        best_iteration=int(d["best_iteration"]),
        best_opt=tree("best_opt"),
        good_x=np.asarray(d["good_vector"]) if has_good else None,
        good_opt=tree("good_opt") if has_good else None,
        good_loss=float(d["good_loss"]),
        n_rejected=int(d["n_rejected"]),
        history=tuple(json.loads(array_text(d["history_json"]))),
        validation=tuple(json.loads(array_text(d["validation_json"]))),
    )


def save_checkpoint(path: pathlib.Path, state: LoopState, config: TuneConfig) -> None:
    """Write the loop state atomically."""
    files.write_npz(path, state_to_arrays(state, config))


def load_checkpoint(path: pathlib.Path, config: TuneConfig, opt_template: Any) -> LoopState:
    """Read a checkpoint written by :func:`save_checkpoint` for the same config."""
    with np.load(path, allow_pickle=False) as d:
        return state_from_arrays(d, config, opt_template, str(path))


# --- progress and log -----------------------------------------------------------------


def fmt_time(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(round(s))
    return f"{s // 60}:{s % 60:02d}"


def fmt(x: float, spec: str) -> str:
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


def write_log(path: pathlib.Path, state: LoopState, config: TuneConfig) -> None:
    """(Re)write the CSV log from the history (atomic; rewritten whole, so a resumed run's
    log has no duplicate or missing rows)."""
    fields = _csv_fields(config.depths_m)
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=fields)
    w.writeheader()
    for row in state.history:
        w.writerow({k: ("" if row.get(k) is None else row[k]) for k in fields})
    files.write_text(path, buf.getvalue())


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
            checkpoint is written), before the interrupt propagates.  The interrupt is
            Python's own Ctrl-C wherever it lands, or, under
            ``hydrajax.interrupt.stop_at_safe_points`` (the CLI), ``interrupt.Interrupted``
            raised by the loop at its next safe point.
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
    x0_j, spec = to_unconstrained(base, config.controller, off_frontend(base, config.freeze))
    x0 = np.asarray(x0_j, dtype=np.float64)
    settings = loss_settings(config, devices)
    opt = make_optimizer(config)
    total = config.total_iterations
    update = jax.jit(opt.update)
    schedule = make_schedule(config)

    # The start's raw terms on the validation horizon normalise every loss; the shorter
    # stage horizons take the prefix of the same runs (the loop is causal).
    val_batch = loss_mod.make_batch(
        config.depths_m, config.references, config.validation_horizon_s, rig=config.rig
    )
    eval_key = jax.random.PRNGKey(config.seed)
    interrupt.phase_reached("compile")  # the job's first compile comes next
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
        interrupt.phase_reached("validation")
        params = from_unconstrained(jnp.asarray(x), spec, base)
        terms, _, _ = loss_mod.evaluate(params, val_batch, eval_key, settings=settings)
        j, per_depth = loss_mod.reduce_terms(terms, jnp.asarray(val_scales), settings)
        return float(np.exp(float(j))), np.asarray(per_depth)

    if resume and ckpt.exists():
        state = load_checkpoint(ckpt, config, opt.init(jnp.asarray(x0)))
        if progress is not None:
            print(f"resuming from {ckpt} at iteration {state.iteration}/{total}", file=progress)
    else:
        if resume and progress is not None:
            print(f"no checkpoint at {ckpt}: starting afresh", file=progress)
        state = initial_state(
            x0, opt.init(jnp.asarray(x0)), np.asarray(jax.random.PRNGKey(config.seed))
        )

    bar = Progress(progress, total)
    timings: list[dict[str, Any]] = [
        {"stage": s + 1, "horizon_s": st.horizon_s, "iterations": st.iterations}
        for s, st in enumerate(config.stages)
    ]
    step_times: dict[int, list[float]] = {}

    def result(completed: bool) -> OptimiseResult:
        return OptimiseResult(
            config=config,
            spec=spec,
            base=base,
            start_vector=x0,
            best_vector=state.best_x,
            final_vector=state.x,
            best_loss=state.best_loss,
            best_iteration=state.best_iteration,
            iterations_done=state.iteration,
            completed=completed,
            history=list(state.history),
            validation=list(state.validation),
            n_rejected=state.n_rejected,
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

    def timed(s: int, dt: float) -> None:
        """Per-stage step times; the first call of a stage is compile + one step."""
        if s not in step_times:
            step_times[s] = []
            timings[s]["first_call_s"] = dt
        else:
            if not step_times[s]:
                timings[s]["compile_s"] = max(timings[s]["first_call_s"] - dt, 0.0)
            step_times[s].append(dt)

    current_stage, batch, scales = -1, None, None
    try:
        # Safe points (``interrupt.check``): a stop requested by the CLI's signal handler
        # leaves through the KeyboardInterrupt path below, after the start-up, the start
        # validation, every iteration and every checkpoint write.
        interrupt.check()
        if state.iteration == 0 and not state.validation:
            state = with_validation(state, 0, *validate_point(state.x))
            bar.message(f"start: validation loss {state.best_loss:.4f} (1 = start parameters)")
            interrupt.check()
        while state.iteration < total:
            # One iteration computes ``nxt`` from ``state``; ``state`` is replaced only at
            # its end, so an interrupt anywhere checkpoints a consistent point.
            i = state.iteration
            s = stage_of(config, i)
            stage = config.stages[s]
            nxt = state
            if s != current_stage:
                current_stage = s
                batch = loss_mod.make_batch(
                    config.depths_m, config.references, stage.horizon_s, rig=config.rig
                )
                scales = jnp.asarray(stage_scales[s])
                if i == sum(st.iterations for st in config.stages[:s]):
                    nxt = start_stage(nxt)
                bar.message(
                    f"stage {s + 1}/{len(config.stages)}: {stage.horizon_s:g} s windows, "
                    f"{stage.iterations} iterations (compiling...)"
                )
            t0 = time.perf_counter()
            key = jax.random.fold_in(jnp.asarray(nxt.key), i)
            (j, aux), g = loss_mod.loss_and_grad(
                jnp.asarray(nxt.x), base, batch, scales, key, spec=spec, settings=settings
            )
            interrupt.phase_reached("iteration")
            j, g = float(j), np.asarray(g)
            per_depth = np.asarray(aux.per_depth)
            n_div = int(aux.n_diverged)
            dt = time.perf_counter() - t0
            timed(s, dt)
            verdict = judge_step(j, g, n_div, nxt.good_loss, config.max_loss_increase)
            lr = float(schedule(i)) * nxt.lr_mult
            full_horizon = n_samples(stage.horizon_s) == k_val
            val_loss = None
            if verdict.accepted and full_horizon:
                # Full horizon: this evaluation is a validation of the current point.
                nxt = with_validation(nxt, i, verdict.loss, per_depth)
                val_loss = verdict.loss
            nxt = apply_step(nxt, verdict, g, lr, update, config.lr_recovery)
            k = i + 1
            nxt = nxt._replace(iteration=k)
            if (k % config.validate_every == 0 or k == total) and not (full_horizon and k != total):
                v_loss, v_depth = validate_point(nxt.x)
                nxt = with_validation(nxt, k, v_loss, v_depth)
                val_loss = v_loss
                if v_loss > config.max_loss_increase * nxt.best_loss:
                    nxt = rollback_to_best(nxt)
                    bar.message(
                        f"it {k}: validation loss {v_loss:.4g} > {config.max_loss_increase:g} x "
                        f"best {nxt.best_loss:.4g}: back to iteration {nxt.best_iteration}"
                    )
            row = {
                "iteration": k,
                "stage": s + 1,
                "horizon_s": stage.horizon_s,
                "loss": finite_or_none(verdict.loss),
                **{
                    f"loss_{d:g}m": finite_or_none(float(v))
                    for d, v in zip(config.depths_m, per_depth, strict=True)
                },
                "n_diverged": n_div,
                "accepted": int(verdict.accepted),
                "grad_norm": finite_or_none(verdict.grad_norm),
                "lr": lr,
                "val_loss": val_loss,
                "seconds": dt,
            }
            state = nxt._replace(history=(*nxt.history, row))
            worst = int(np.argmax(per_depth))
            rejected = "loss jump" if verdict.blew_up else f"{n_div} diverged"
            bar.line(
                f"it {k}/{total}  stage {s + 1} ({stage.horizon_s:g} s)  "
                f"loss {fmt(verdict.loss, '.4f')}  worst {config.depths_m[worst]:g} m  "
                f"|g| {fmt(verdict.grad_norm, '.2e')}  lr {lr:.3g}  {dt:.2f} s/it  "
                f"best val {state.best_loss:.4f}  ETA {fmt_time(eta(k))}"
                + ("" if verdict.accepted else f"  REJECTED ({rejected})")
            )
            interrupt.check()  # safe point: the iteration, its validation included, is done
            if k % config.checkpoint_every == 0 or k == total:
                interrupt.phase_reached("checkpoint")
                save_checkpoint(ckpt, state, config)
                write_log(log, state, config)
                interrupt.check()
            if stop_after is not None and k >= stop_after and k < total:
                save_checkpoint(ckpt, state, config)
                write_log(log, state, config)
                bar.close()
                return result(completed=False)
        bar.close()
        for s, v in step_times.items():
            if v:
                timings[s]["step_s"] = float(np.median(v))
        save_checkpoint(ckpt, state, config)
        write_log(log, state, config)
        interrupt.check()
    except KeyboardInterrupt:
        # ``state`` changes only at the end of an iteration: it is consistent.  (Also after
        # the last iteration: an interrupt while the final checkpoint is being written must
        # still leave the best-so-far file; --resume then only reports.)
        save_checkpoint(ckpt, state, config)
        write_log(log, state, config)
        bar.close()
        if on_interrupt is not None:
            on_interrupt(result(completed=False))
        raise
    return result(completed=True)

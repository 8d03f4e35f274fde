"""The robust tuning loop: fresh rigs each iteration, held-out validation rigs,
and a worst-case search after every curriculum stage.

Per iteration i (stage s, horizon H_s):

1. draw ``robust.scenarios`` fresh rigs from key fold_in(key, i) (depth stratified; both
   references of a rig share it: common random numbers), append the worst-case set W;
2. one jitted value-and-grad of J = log risk (``hydrajax.tune.robust``) over those rigs
   on H_s windows; the Adam step, the NaN-safe reject / roll-back and the learning-rate
   schedule are the nominal loop's (``hydrajax.tune.optimizer``: same pure pieces);
3. every ``validate_every`` iterations: J on the fixed validation rigs (``validation_seed``,
   never trained on) over the full validation horizon; the best validated point is the
   result (a noisy training loss cannot pick it).

After each stage (the last included): the worst-case search.  From the ``worst_case``
validation rigs with the largest per-rig loss at the best point, climb the per-rig loss
l_s by ``worst_case_steps`` signed-gradient steps in the continuous rig coordinates
(``scenarios.PLANT_COORDINATES``: depth, oil temperature, mismatch scales, supply, friction),
each step ``worst_case_step`` of the coordinate's range, projected back into the ranges
(``clip_scenario``), on the first stage's windows.  The rigs found replace W (the systune
loop: tune, find the worst plant, add it, retune); the report lists them.  Signed steps,
because the coordinates' gradients differ by orders of magnitude (a pascal of supply
against a stiffness ratio).

Checkpoint: the nominal loop's arrays plus W, the rigs found so far and how many stages'
searches have run (:class:`WorstCase`), so ``--resume`` continues bit for bit from any
point: a checkpoint taken after a stage's last iteration but before its search has
finished resumes with that search, from the same best point, before the next stage.
Interrupts as in the nominal loop (``hydrajax.tune.optimizer``), with one more safe point:
after each search.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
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

from hydrajax import files, interrupt
from hydrajax._pytree import replace
from hydrajax.control.controller import ControllerParams
from hydrajax.scenarios import (
    PLANT_COORDINATES,
    SCENARIO_FIELDS,
    Scenario,
    clip_scenario,
    sample_scenarios,
    scenario_at,
)
from hydrajax.schema import finite_or_none
from hydrajax.simulate import SimConfig
from hydrajax.specs import SPEC_NAMES
from hydrajax.tune import optimizer as opt_mod
from hydrajax.tune import robust as rb
from hydrajax.tune.config import TuneConfig
from hydrajax.tune.loss import canonical
from hydrajax.tune.params import (
    FRONTEND_START,
    from_unconstrained,
    off_frontend,
    to_unconstrained,
)

_WORST_INIT_STREAM = 0x57  # fold_in stream of W's first draw (before any search)


def robust_settings(config: TuneConfig, devices: int = 1) -> rb.RobustSettings:
    """The static loss settings of a robust job."""
    rc = config.robust
    return rb.RobustSettings(
        specs=rc.specs,
        risk=rc.risk,
        cvar_alpha=float(rc.cvar_alpha),
        temperature=float(rc.risk_temperature),
        spec_weight=float(rc.spec_weight),
        performance_weight=float(rc.performance_weight),
        divergence_force_n=float(config.divergence_force_n),
        devices=devices,
    )


def rig_batch(config: TuneConfig) -> dict[str, Any]:
    """``make_robust_batch``'s rig arguments of a job: its rig file's base and sampling
    period, or nothing (the paper's rig, its own code path)."""
    if config.rig is None:
        return {}
    return {"sim": SimConfig(ts_s=float(config.rig.ts_s)), "base": config.rig.base()}


def training_batch(config: TuneConfig, rigs: Scenario, horizon_s: float) -> rb.RobustBatch:
    """A batch the job trains on (an iteration's, the worst-case search's): the job's
    references (the falling sine if asked) and ``robust.training_plant_precision``.
    Validation batches are built with the default precision."""
    kw = rig_batch(config)
    sim = dataclasses.replace(
        kw.pop("sim", SimConfig()), plant_precision=config.robust.training_plant_precision
    )
    return rb.make_robust_batch(
        rigs, horizon_s, sim=sim, falling_sine=config.robust.falling_sine, **kw
    )


def validation_batch(config: TuneConfig, rigs: Scenario) -> rb.RobustBatch:
    """The validation batch: square and sine over the validation horizon, and the staircase
    where the horizon is long enough for it (``robust.STAIRCASE_MIN_HORIZON_S``)."""
    horizon = float(config.validation_horizon_s)
    return rb.make_robust_batch(
        rigs,
        horizon,
        staircase=horizon >= rb.STAIRCASE_MIN_HORIZON_S,
        **rig_batch(config),
    )


def robust_start_params(config: TuneConfig) -> ControllerParams:
    """The start gains, with every tuned front-end term that is off moved to
    ``FRONTEND_START`` (a log coordinate cannot start at 0)."""
    base = opt_mod.start_params(config)
    changes = {
        name: value
        for name, value in FRONTEND_START.items()
        if name not in config.freeze and float(np.asarray(getattr(base, name))) == 0.0
    }
    return replace(base, **changes) if changes else base


def validation_scenarios(config: TuneConfig) -> Scenario:
    """The fixed validation rigs of a robust job."""
    rc = config.robust
    return sample_scenarios(
        jax.random.PRNGKey(rc.validation_seed), rc.validation_scenarios, rc.uncertainty
    )


class TrainingProblem(NamedTuple):
    """What one training iteration of a robust job differentiates (``robust_loss_and_grad``'s
    arguments): the start point, its spec, a batch of fresh + worst-case rigs, the scales."""

    vector: jnp.ndarray
    base: ControllerParams
    batch: rb.RobustBatch
    scales: jnp.ndarray
    spec: Any
    settings: rb.RobustSettings


def training_problem(
    config: TuneConfig, horizon_s: float, devices: int = 1, seed: int = 0
) -> TrainingProblem:
    """A training iteration of ``config``'s robust job on ``horizon_s`` windows at the start
    gains: ``robust.scenarios`` fresh rigs plus ``robust.worst_case`` more (as the job's
    batch before its first search), every training reference, unit performance scales
    (the job's come from the validation rigs; the cost is the same).  For benchmarks and
    gradient checks: ``rb.robust_loss_and_grad(p.vector, p.base, p.batch, p.scales,
    spec=p.spec, settings=p.settings)``."""
    if config.robust is None:
        raise ValueError("training_problem needs a config with a robust: block")
    rc = config.robust
    base = robust_start_params(config)
    z0, spec = to_unconstrained(base, config.controller, off_frontend(base, config.freeze))
    key = jax.random.PRNGKey(seed)
    rigs = _concat(
        sample_scenarios(key, rc.scenarios, rc.uncertainty),
        sample_scenarios(jax.random.fold_in(key, 1), max(rc.worst_case, 1), rc.uncertainty),
    )
    batch = training_batch(config, rigs, horizon_s)
    scales = jnp.ones(3 if rc.falling_sine else 2)
    return TrainingProblem(z0, base, batch, scales, spec, robust_settings(config, devices))


# The host-side helpers of the loop are jitted: eager, each of their operations would be a
# program of its own, compiled once and loaded from the persistent cache by every later run
# (~3 ms each; a second run is to spend < 5 s compiling).
@jax.jit
def _concat(a: Scenario, b: Scenario) -> Scenario:
    return jax.tree_util.tree_map(lambda x, y: jnp.concatenate([x, y]), a, b)


@jax.jit
def _take(s: Scenario, idx: jnp.ndarray) -> Scenario:
    return jax.tree_util.tree_map(lambda x: x[idx], s)


def _spans(config: TuneConfig) -> dict[str, float]:
    r = config.robust.uncertainty
    return {name: float(getattr(r, name)[1] - getattr(r, name)[0]) for name in PLANT_COORDINATES}


@functools.partial(jax.jit, static_argnames=("settings",))
def _per_rig_loss_grad(params, batch, scales, *, settings):
    """d(sum_s l_s)/d(rig coordinates): each rig's loss depends on its own coordinates
    only, so this is every rig's own gradient (one reverse pass for all)."""

    def total(coords):
        scen = batch.scenarios._replace(**coords)
        traj = rb.simulate_robust(params, batch._replace(scenarios=scen), settings.devices)
        _, aux = rb.robust_terms(traj, scales, settings)
        return jnp.sum(aux.per_scenario), aux.per_scenario

    coords = {name: getattr(batch.scenarios, name) for name in PLANT_COORDINATES}
    (_, per), g = jax.value_and_grad(total, has_aux=True)(coords)
    return per, g


def worst_case_search(
    params: ControllerParams,
    start: Scenario,
    config: TuneConfig,
    horizon_s: float,
    scales: jnp.ndarray,
    settings: rb.RobustSettings,
) -> tuple[Scenario, np.ndarray, np.ndarray]:
    """Climb the per-rig loss from ``start`` (module docstring).

    Returns:
        (the rigs found, their loss at the start, their loss at the end).
    """
    rc = config.robust
    spans = _spans(config)
    params = canonical(params)  # one program whatever typing the caller's gains have
    scen = start
    first = None
    per = None
    for step in range(rc.worst_case_steps + 1):
        batch = training_batch(config, scen, horizon_s)
        per, g = _per_rig_loss_grad(params, batch, scales, settings=settings)
        per = np.asarray(per)
        if first is None:
            first = per
        if step == rc.worst_case_steps:
            break
        moved = {}
        for name in PLANT_COORDINATES:
            gi = jnp.nan_to_num(g[name])  # a diverged rig's zeroed or NaN cotangent: stay
            moved[name] = getattr(scen, name) + rc.worst_case_step * spans[name] * jnp.sign(gi)
        # Unsharded again: the moved rigs would otherwise carry the gradient's sharding
        # and the next call compile a second program of the same shapes.
        scen = canonical(clip_scenario(scen._replace(**moved), rc.uncertainty))
    return scen, first, per


def _stage_end(config: TuneConfig, i: int) -> bool:
    """Iteration index i (0-based) is the last of its stage."""
    ends = np.cumsum([s.iterations for s in config.stages]) - 1
    return int(i) in set(int(e) for e in ends)


def _csv_fields(config: TuneConfig) -> list[str]:
    specs = [f"pass_{n}" for n in SPEC_NAMES if n in config.robust.specs.active]
    return [
        "iteration",
        "stage",
        "horizon_s",
        "loss",
        "pass_all",
        *specs,
        "n_diverged",
        "accepted",
        "grad_norm",
        "lr",
        "val_loss",
        "val_pass_all",
        "seconds",
    ]


def write_log(path: pathlib.Path, state: opt_mod.LoopState, config: TuneConfig) -> None:
    """(Re)write the CSV log from the history (atomic)."""
    fields = _csv_fields(config)
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=fields)
    w.writeheader()
    for row in state.history:
        w.writerow({k: ("" if row.get(k) is None else row[k]) for k in fields})
    files.write_text(path, buf.getvalue())


class WorstCase(NamedTuple):
    """What the worst-case searches carry between iterations (all of it checkpointed).

    Attributes:
        rigs: W, the rigs every iteration's batch appends (before the first search: extra
            fresh rigs).
        found: one entry per rig found, in search order (stage, from_validation_rig,
            loss_start, loss_found, rig): the report's list.
        stages_done: stages whose end-of-stage search has run (the search of stage s, 0-based,
            is due once that stage's last iteration is done and ``stages_done == s``).
    """

    rigs: Scenario
    found: tuple[dict[str, Any], ...]
    stages_done: int


def _search_due(config: TuneConfig, iterations_done: int, stages_done: int) -> int | None:
    """The stage (0-based) whose worst-case search must run before anything else, if any."""
    rc = config.robust
    if not (rc.worst_case and rc.worst_case_steps >= 0):
        return None
    ends = np.cumsum([st.iterations for st in config.stages])
    if stages_done < len(ends) and iterations_done >= int(ends[stages_done]):
        return stages_done
    return None


def _save(
    path: pathlib.Path, state: opt_mod.LoopState, config: TuneConfig, search: WorstCase
) -> None:
    arrays = opt_mod.state_to_arrays(state, config)
    for name, leaf in zip(SCENARIO_FIELDS, search.rigs, strict=True):
        arrays[f"worst_{name}"] = np.asarray(leaf)
    arrays["worst_found_json"] = opt_mod.text_array(json.dumps(list(search.found)))
    arrays["worst_case_stages_done"] = np.asarray(search.stages_done)
    files.write_npz(path, arrays)


def _load(path: pathlib.Path, config: TuneConfig, opt_template: Any):
    with np.load(path, allow_pickle=False) as d:
        state = opt_mod.state_from_arrays(d, config, opt_template, str(path))
        if "worst_depth_m" not in d:
            raise ValueError(f"{path}: not a robust job's checkpoint; remove it or drop --resume")
        rigs = Scenario(*(jnp.asarray(d[f"worst_{n}"]) for n in SCENARIO_FIELDS))
        found = tuple(json.loads(opt_mod.array_text(d["worst_found_json"])))
        if "worst_case_stages_done" in d:
            done = int(d["worst_case_stages_done"])
        else:
            # Written before the count was stored: each search adds worst_case entries, and
            # only once it has finished, so the entries say how many ran.
            done = len(found) // max(config.robust.worst_case, 1)
    return state, WorstCase(rigs, found, done)


def _prefix(traj, k: int):
    """The first k samples of every run."""
    return jax.tree_util.tree_map(lambda x: x[..., :k], traj)


@functools.partial(jax.jit, static_argnames=("settings", "samples", "falling_sine"))
def _scales(
    traj, settings: rb.RobustSettings, samples: int | None = None, falling_sine: bool = False
) -> jnp.ndarray:
    """Mean raw ISE of each reference over the rigs that did not diverge.  ``samples``
    None: of every run of the (validation) batch, (R,).  Else on the first ``samples``
    samples, for a training batch: (2,) square and sine, or with ``falling_sine`` (3,), the
    falling sine taking the sine's (the same signal, sign flipped)."""
    if samples is not None:
        traj = _prefix(traj, samples)
    _, performance, diverged = rb.spec_violations(traj, settings)
    keep = ~diverged
    total = jnp.sum(jnp.where(keep[None, :], performance, 0.0), axis=-1)
    scales = total / jnp.maximum(jnp.sum(keep), 1)
    if samples is None:
        return scales  # the validation batch's own references
    # A training batch: square and sine (the validation staircase has no training run).
    pair = scales[:2]
    return jnp.concatenate([pair, pair[1:2]]) if falling_sine else pair


_decode = jax.jit(from_unconstrained, static_argnums=1)
_terms = jax.jit(rb.robust_terms, static_argnames=("settings",))


def _pass_rates(violations: np.ndarray, diverged: np.ndarray) -> tuple[float, np.ndarray]:
    ok = (violations <= 0.0) & ~diverged[:, None]
    return float(np.mean(np.all(ok, axis=1))), np.mean(ok, axis=0)


def optimise_robust(
    config: TuneConfig,
    out_path: str | os.PathLike[str],
    resume: bool = False,
    stop_after: int | None = None,
    progress: TextIO | None = sys.stderr,
    on_interrupt: Callable[[opt_mod.OptimiseResult], None] | None = None,
    devices: int = 1,
) -> opt_mod.OptimiseResult:
    """Run (or continue) a robust tuning job (``config.robust`` set); arguments as
    :func:`hydrajax.tune.optimizer.optimise`.  ``validation`` entries hold the validation
    rigs' pass rates (``per_depth`` is kept for the report: per-spec pass rates), and
    ``timings`` gains a ``worst_case`` list (the rigs the search found, per stage)."""
    if config.robust is None:
        raise ValueError("optimise_robust needs a config with a robust: block")
    t_call = time.perf_counter()
    rc = config.robust
    out = pathlib.Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    ckpt, log = opt_mod.checkpoint_path(out), opt_mod.log_path(out)

    base = robust_start_params(config)
    x0_j, spec = to_unconstrained(base, config.controller, off_frontend(base, config.freeze))
    x0 = np.asarray(x0_j, dtype=np.float64)
    settings = robust_settings(config, devices)
    opt = opt_mod.make_optimizer(config)
    total = config.total_iterations
    update = jax.jit(opt.update)
    schedule = opt_mod.make_schedule(config)

    val_scen = validation_scenarios(config)
    val_batch = validation_batch(config, val_scen)
    # One compiled program runs the validation rigs over the full horizon (start, every
    # validation, the report).  The start's mean ISE on them normalises the performance
    # term; the stage horizons take the prefix of the same runs (the loop is causal).
    interrupt.phase_reached("compile")  # the job's first compile comes next
    traj0 = simulate_validation(base, val_batch, devices)
    val_scales = _scales(traj0, settings)
    stage_scales = [
        _scales(traj0, settings, opt_mod.n_samples(s.horizon_s), rc.falling_sine)
        for s in config.stages
    ]
    if not np.all(np.isfinite(np.asarray(val_scales)) & (np.asarray(val_scales) > 0)):
        raise ValueError("the start parameters diverge on every validation rig")

    def validate_point(x: np.ndarray) -> tuple[float, np.ndarray, rb.RobustAux]:
        interrupt.phase_reached("validation")
        params = _decode(jnp.asarray(x), spec, base)
        traj = simulate_validation(params, val_batch, devices)
        _, aux = _terms(traj, val_scales, settings)
        v = np.asarray(aux.violations)
        _, per_spec = _pass_rates(v, np.asarray(aux.diverged))
        return float(aux.risk), per_spec, aux

    if resume and ckpt.exists():
        state, search = _load(ckpt, config, opt.init(jnp.asarray(x0)))
        if progress is not None:
            print(f"resuming from {ckpt} at iteration {state.iteration}/{total}", file=progress)
    else:
        if resume and progress is not None:
            print(f"no checkpoint at {ckpt}: starting afresh", file=progress)
        key0 = jax.random.PRNGKey(config.seed)
        state = opt_mod.initial_state(x0, opt.init(jnp.asarray(x0)), np.asarray(key0))
        # Before any search W holds extra fresh rigs (a fixed batch size: one compile).
        worst = sample_scenarios(
            jax.random.fold_in(key0, _WORST_INIT_STREAM), max(rc.worst_case, 1), rc.uncertainty
        )
        search = WorstCase(worst, (), 0)
    n_worst = rc.worst_case

    bar = opt_mod.Progress(progress, total)
    timings: list[dict[str, Any]] = [
        {"stage": s + 1, "horizon_s": st.horizon_s, "iterations": st.iterations}
        for s, st in enumerate(config.stages)
    ]
    step_times: dict[int, list[float]] = {}

    def result(completed: bool) -> opt_mod.OptimiseResult:
        return opt_mod.OptimiseResult(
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
            worst_case=tuple(search.found),
        )

    def eta(i_next: int) -> float:
        left = 0.0
        for i in range(i_next, total):
            s = opt_mod.stage_of(config, i)
            v = step_times.get(s)
            if v:
                left += float(np.median(v))
            else:
                known = [
                    np.median(t) / config.stages[k].horizon_s for k, t in step_times.items() if t
                ]
                left += float(np.median(known)) * config.stages[s].horizon_s if known else math.nan
        return left

    def checkpoint() -> None:
        interrupt.phase_reached("checkpoint")
        _save(ckpt, state, config, search)
        write_log(log, state, config)

    def batch_for(i: int, horizon_s: float) -> rb.RobustBatch:
        key = jax.random.fold_in(jnp.asarray(state.key), i)
        fresh = sample_scenarios(key, rc.scenarios, rc.uncertainty)
        rigs = _concat(fresh, search.rigs) if n_worst else fresh
        return training_batch(config, rigs, horizon_s)

    def run_search(s: int) -> WorstCase:
        """Stage s's worst-case search from the best validated point (module docstring)."""
        interrupt.phase_reached("search")
        best = _decode(jnp.asarray(state.best_x), spec, base)
        _, _, v_aux = validate_point(state.best_x)
        order = np.argsort(-np.asarray(v_aux.per_scenario))[:n_worst]
        # The first stage's windows for every search: one compiled program, and the
        # square's step and the sine's steep start are in them.
        bar.message(
            f"stage {s + 1} worst-case search: {rc.worst_case_steps} steps on "
            f"{n_worst} rigs{'' if searched else ' (compiling...)'}"
        )
        found, l_start, l_end = worst_case_search(
            best,
            _take(val_scen, order),
            config,
            config.stages[0].horizon_s,
            stage_scales[0],
            settings,
        )
        entries = tuple(
            {
                "stage": s + 1,
                "from_validation_rig": int(order[r]),
                "loss_start": float(l_start[r]),
                "loss_found": float(l_end[r]),
                "rig": scenario_at(found, r),
            }
            for r in range(n_worst)
        )
        bar.message(
            f"stage {s + 1} worst-case search: {n_worst} rigs, per-rig loss "
            f"{np.round(l_start, 3).tolist()} -> {np.round(l_end, 3).tolist()}"
        )
        return WorstCase(found, (*search.found, *entries), s + 1)

    # Phases, each followed by a safe point (``interrupt.check``: a stop requested by the
    # CLI's signal handler leaves here, through the KeyboardInterrupt path below): the start
    # validation, an iteration (its validation included), the end-of-stage search, a
    # checkpoint write.  ``state`` and ``search`` are each replaced in one assignment at the
    # end of their phase, so the checkpoint written on the way out (or after a Ctrl-C
    # anywhere) is a point the uninterrupted run also passes through: a search that has not
    # finished is not in it, and the resumed run runs it first (``_search_due``).
    current_stage = -1
    searched = False  # the first search in this process compiles its program
    checkpoint_due = False
    try:
        interrupt.check()  # a stop requested during the start-up (its compiles)
        if state.iteration == 0 and not state.validation:
            loss0, per_spec0, _ = validate_point(state.x)
            state = opt_mod.with_validation(state, 0, loss0, per_spec0)
            bar.message(
                f"start: validation risk {loss0:.4g} on {rc.validation_scenarios} rigs, "
                f"pass rate per spec {np.round(per_spec0, 2).tolist()}"
            )
            interrupt.check()
        while True:
            due = _search_due(config, state.iteration, search.stages_done)
            if due is not None:
                search = run_search(due)
                searched = True
                interrupt.check()
            if checkpoint_due:
                checkpoint()
                checkpoint_due = False
                interrupt.check()
            if stop_after is not None and stop_after <= state.iteration < total:
                checkpoint()
                bar.close()
                return result(completed=False)
            if state.iteration >= total:
                break
            i = state.iteration
            s = opt_mod.stage_of(config, i)
            stage = config.stages[s]
            nxt = state
            if s != current_stage:
                current_stage = s
                scales = stage_scales[s]
                if i == sum(st.iterations for st in config.stages[:s]):
                    nxt = opt_mod.start_stage(nxt)
                bar.message(
                    f"stage {s + 1}/{len(config.stages)}: {stage.horizon_s:g} s windows, "
                    f"{rc.scenarios} + {n_worst} rigs x (square, sine"
                    f"{', falling sine' if rc.falling_sine else ''}), "
                    f"{stage.iterations} iterations (compiling...)"
                )
            t0 = time.perf_counter()
            batch = batch_for(i, stage.horizon_s)
            (j, aux), g = rb.robust_loss_and_grad(
                jnp.asarray(nxt.x), base, batch, scales, spec=spec, settings=settings
            )
            interrupt.phase_reached("iteration")
            j, g = float(j), np.asarray(g)
            n_div = int(aux.n_diverged)
            pass_all, per_spec = _pass_rates(np.asarray(aux.violations), np.asarray(aux.diverged))
            dt = time.perf_counter() - t0
            if s not in step_times:
                step_times[s] = []
                timings[s]["first_call_s"] = dt
            else:
                if not step_times[s]:
                    timings[s]["compile_s"] = max(timings[s]["first_call_s"] - dt, 0.0)
                step_times[s].append(dt)
            # A diverged rig is part of the robust problem (its penalty is in J), not a
            # reason to reject, and each iteration's rigs are new, so a loss above the last
            # batch's is no evidence of a bad step either: only a non-finite J or gradient
            # rejects.  ``max_loss_increase`` guards the fixed validation rigs instead.
            verdict = opt_mod.judge_step(j, g, 0, nxt.good_loss, math.inf)
            lr = float(schedule(i)) * nxt.lr_mult
            nxt = opt_mod.apply_step(nxt, verdict, g, lr, update, config.lr_recovery)
            k = i + 1
            nxt = nxt._replace(iteration=k)
            val_loss = val_pass = None
            if k % config.validate_every == 0 or k == total or _stage_end(config, i):
                val_loss, v_spec, v_aux = validate_point(nxt.x)
                val_pass, _ = _pass_rates(np.asarray(v_aux.violations), np.asarray(v_aux.diverged))
                nxt = opt_mod.with_validation(nxt, k, val_loss, v_spec)
                if val_loss > config.max_loss_increase * nxt.best_loss:
                    nxt = opt_mod.rollback_to_best(nxt)
                    bar.message(
                        f"it {k}: validation risk {val_loss:.4g} > {config.max_loss_increase:g}"
                        f" x best {nxt.best_loss:.4g}: back to iteration {nxt.best_iteration}"
                    )
            row = {
                "iteration": k,
                "stage": s + 1,
                "horizon_s": stage.horizon_s,
                "loss": finite_or_none(verdict.loss),
                "pass_all": pass_all,
                **{f"pass_{n}": float(p) for n, p in zip(rc.specs.active, per_spec, strict=True)},
                "n_diverged": n_div,
                "accepted": int(verdict.accepted),
                "grad_norm": finite_or_none(verdict.grad_norm),
                "lr": lr,
                "val_loss": val_loss,
                "val_pass_all": val_pass,
                "seconds": dt,
            }
            state = nxt._replace(history=(*nxt.history, row))
            bar.line(
                f"it {k}/{total}  stage {s + 1} ({stage.horizon_s:g} s)  "
                f"risk {opt_mod.fmt(verdict.loss, '.4g')}  pass {pass_all:.2f}  "
                f"div {n_div}  |g| {opt_mod.fmt(verdict.grad_norm, '.2e')}  lr {lr:.3g}  "
                f"{dt:.2f} s/it  best val {state.best_loss:.4g}  "
                f"ETA {opt_mod.fmt_time(eta(k))}"
                + ("" if verdict.accepted else "  REJECTED")
                + ("" if val_pass is None else f"  val pass {val_pass:.2f}")
            )
            # Written after this stage's search, if one is due now: with its rigs.
            checkpoint_due = k % config.checkpoint_every == 0 or k == total
            interrupt.check()
        bar.close()
        for s, v in step_times.items():
            if v:
                timings[s]["step_s"] = float(np.median(v))
        checkpoint()
        interrupt.check()
    except KeyboardInterrupt:
        # ``state`` and ``search`` are whole (see the phases above), so this checkpoint is a
        # point of the uninterrupted run; a Ctrl-C while it is written loses only this write
        # (the previous checkpoint stays: the write is atomic).
        checkpoint()
        bar.close()
        if on_interrupt is not None:
            on_interrupt(result(completed=False))
        raise
    return result(completed=True)


def robust_summary(params: ControllerParams, config: TuneConfig, devices: int = 1) -> dict:
    """Spec by spec on the validation rigs, full horizon (systune's report of each goal):
    limit, pass rate, worst value and its rig, worst margin (limit - value, in the spec's
    unit; negative = violated)."""
    from hydrajax import metrics
    from hydrajax.specs import SPEC_INDEX, SPEC_REFERENCE, SPEC_UNITS, spec_margins

    rc = config.robust
    scen = validation_scenarios(config)
    batch = validation_batch(config, scen)
    traj = simulate_validation(params, batch, devices)  # the loop's rigs and program
    ts_s = float(batch.sim.ts_s)
    n_refs = int(batch.refs.force_n.shape[0])
    # The stepped runs: the square [0] and the staircase [2] when the horizon allows one
    # (``validation_batch``: square, sine, staircase; no falling sine).
    stepped_runs = [0, 2] if n_refs == 3 else [0]
    present = (*rb.ROBUST_REFERENCES, "staircase") if n_refs == 3 else rb.ROBUST_REFERENCES

    def run(i: int, reference: str) -> dict:
        one = jax.tree_util.tree_map(lambda x: x[i], traj)
        return jax.vmap(lambda t: metrics.indices(t, reference, ts_s=ts_s))(one)

    si = run(1, "sine")
    steps = [run(i, "square") for i in stepped_runs]
    sq = steps[0]
    u = np.asarray(traj.u_ma)
    rms = np.sqrt(np.mean(u**2, axis=-1)).max(axis=0)
    n = int(scen.depth_m.shape[0])
    values = []
    for r in range(n):
        v = {k: float(np.asarray(x)[r]) for k, x in {**si, **sq}.items() if k != "finite"}
        for key in ("overshoot_pct", "settling_s"):  # the worst stepped run
            v[key] = max(float(np.asarray(m[key])[r]) for m in steps)
        v["u_rms_ma"] = float(rms[r])
        runs = [si, *steps]
        v["diverged"] = any(bool(np.asarray(m["diverged"])[r]) for m in runs)
        v["never_settled"] = any(bool(np.asarray(m["never_settled"])[r]) for m in runs)
        values.append(v)
    margins = [spec_margins(v, rc.specs) for v in values]
    out: dict[str, Any] = {
        "rigs": n,
        "seed": rc.validation_seed,
        "horizon_s": float(config.validation_horizon_s),
        "specs": {},
    }
    for name in rc.specs.active:
        m = np.array([mg[name] for mg in margins])
        worst = int(np.argmin(m))
        out["specs"][name] = {
            "limit": float(getattr(rc.specs, name)),
            "unit": SPEC_UNITS[name],
            "run": "+".join(r for r in SPEC_REFERENCE[name] if r in present),
            "pass_rate": float(np.mean(m >= 0.0)),
            "worst_value": values[worst][SPEC_INDEX[name]],
            "worst_margin": float(m[worst]),
            "median_value": float(np.median([v[SPEC_INDEX[name]] for v in values])),
            "worst_rig": scenario_at(scen, worst),
        }
    out["pass_all"] = float(np.mean([all(x >= 0 for x in mg.values()) for mg in margins]))
    out["diverged"] = int(sum(v["diverged"] for v in values))
    out["never_settled"] = int(sum(v["never_settled"] and not v["diverged"] for v in values))
    if params.kind == "efabc":
        out["scheduled_gains_at_limits"] = gains_at_limits(params, traj)
    out["zero_gradient"] = zero_gradient_parameters(params, config, devices)
    return out


def zero_gradient_parameters(
    params: ControllerParams, config: TuneConfig, devices: int = 1, seeds: int = 2
) -> dict[str, Any]:
    """The tuned parameters whose loss gradient at ``params`` is exactly zero on every one
    of ``seeds`` training batches (the last stage's windows; ``training_problem``'s rigs).

    A parameter held where the loss cannot see it (behind a clip, a frozen bound, a branch
    never taken) has a structurally zero gradient: the tuner cannot move it, and its value
    in the gain file is not a tuned one.  Returns {"horizon_s", "batches", "parameters"}.
    """
    horizon = float(config.stages[-1].horizon_s)
    zero = None
    labels: tuple[str, ...] = ()
    for seed in range(seeds):
        p = training_problem(config, horizon, devices, seed=seed)
        vector, _ = to_unconstrained(params, config.controller, off_frontend(p.base, config.freeze))
        _, g = rb.robust_loss_and_grad(
            vector, p.base, p.batch, p.scales, spec=p.spec, settings=p.settings
        )
        z = np.asarray(g) == 0.0
        zero = z if zero is None else zero & z
        labels = p.spec.labels()
    names = [labels[i] for i in np.flatnonzero(zero)] if zero is not None else []
    # A mapping (name -> its gradient, 0.0): gain files hold numbers and mappings only.
    return {"horizon_s": horizon, "batches": seeds, "parameters": dict.fromkeys(names, 0.0)}


AT_LIMIT_WIDTHS = 2.0
"""A scheduled gain is "at a limit" within this many knee widths of the bound
(``controller.soft_bound``: the knee is w = 1 % of the interval wide and sits w ln 2 from
the hard clip at the bound itself)."""


def gains_at_limits(params: ControllerParams, traj) -> dict[str, dict[str, float]]:
    """Fraction of all validation samples (every run, rig and time) at which EFABC's
    scheduled gains k1f, k2f sit at their lower or upper bound, and the bounds: a gain that
    lives at a bound is a fixed gain, not a self-tuned one."""
    from hydrajax.control.controller import SOFT_BOUND_FRACTION

    s = params.schedule
    out = {}
    for name, series, lo, hi in (
        ("k1f_per_s", traj.k1f_per_s, s.k1_min_per_s, s.k1_max_per_s),
        ("k2f_per_s", traj.k2f_per_s, s.k2_min_per_s, s.k2_max_per_s),
    ):
        k = np.asarray(series, float)
        lo, hi = float(lo), float(hi)
        near = AT_LIMIT_WIDTHS * SOFT_BOUND_FRACTION * (hi - lo)
        out[name] = {
            "min": lo,
            "max": hi,
            "at_min": float(np.mean(k <= lo + near)),
            "at_max": float(np.mean(k >= hi - near)),
            "median": float(np.median(k)),
        }
    return out


def simulate_validation(params: ControllerParams, batch: rb.RobustBatch, devices: int):
    """The validation rigs' trajectories: one compiled program for the start gains, every
    decoded point and the report's loaded gains (``canonical``: a preset's or a gain file's
    Python floats are weakly typed in ``jit``'s cache key, decoded gains strong, and each
    kind would compile its own program)."""
    return _simulate_jit(canonical(params), batch, devices)


@functools.partial(jax.jit, static_argnames=("devices",))
def _simulate_jit(params, batch, devices):
    return rb.simulate_robust(params, batch, devices)

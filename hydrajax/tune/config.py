"""Tuning job configuration: a frozen dataclass, its YAML form and its validation.

The defaults *are* the main job: EFABC from the ``baseline`` preset at 0, 4500
and 11,000 m on square + sine, worst-case loss, a 2 -> 5 -> 10 -> 20 s horizon curriculum.
``tuning/three_depths.yaml`` holds the same values (a test keeps them equal).

YAML keys are the field names; ``stages`` is a list of ``{horizon_s, iterations}``.
Loading uses ``yaml.safe_load`` and rejects unknown keys, wrong types and out-of-range
values with a :class:`ConfigError` naming the key.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import pathlib
from collections.abc import Mapping
from typing import Any

import yaml

from hydrajax import files, schema
from hydrajax import rig as rig_mod
from hydrajax.control.controller import CONTROLLER_KINDS
from hydrajax.references import DURATION_S, REFERENCES
from hydrajax.scenarios import UncertaintyRanges, uncertainty_from_dict, uncertainty_to_dict
from hydrajax.schema import SchemaError
from hydrajax.simulate import PLANT_PRECISIONS
from hydrajax.specs import Specs, specs_from_dict, specs_to_dict
from hydrajax.tune.loss import REDUCTIONS

SCHEDULES: tuple[str, ...] = ("cosine", "exponential", "constant")


DEFAULT_FREEZE: dict[str, tuple[str, ...]] = {
    # The nominal job keeps PI's w0 at its start value (the layout and results from before
    # it was a PI tunable).  Front-end terms that are off in the start gains stay off in
    # every job (``params.off_frontend``); the robust job switches them on.
    "pi": ("w0_rad_per_s",),
    # eq. (36)'s upper clips stay at the preset's 60 / 1500 1/s: one main-job run with them
    # free ended at validation loss 0.042 against 0.022 with them fixed (the
    # landscape is multi-modal).  ``freeze: []`` opens them.
    "efabc": ("k1_max_per_s", "k2_max_per_s"),
}


# The robust job tunes the front end too (under noise its bandwidth is part of
# the trade-off): w0, the DC anchor and the measurement pre-filters are open.
ROBUST_FREEZE: dict[str, tuple[str, ...]] = {
    "efabc": ("k1_max_per_s", "k2_max_per_s"),
    # PI keeps the line-drop correction off.  Its integrator sits inside the correction's
    # own loop (command -> spool model -> modelled drop -> force estimate -> error ->
    # integral -> command), a positive loop with infinite DC gain: the PI controller alone
    # is then unstable whatever w is.  Trained with the correction open, a replay of a run
    # through the exported C code drifted apart from rounding to 1.2 u_max in 20 s
    # (experiments/export_parity.py).  The backstepping laws have no integrator there.
    "pi": ("line_drop_weight", "line_drop_rad_per_s"),
}


GAIN_SCHEMA_PREFIX = "hydrajax.gains/"  # gains_io.SCHEMA's family (a file of another kind)


class ConfigError(ValueError):
    """An invalid tuning configuration; the message names the key."""

    def __init__(self, problem: str, key: str = "", source: str = "<config>"):
        self.problem, self.key, self.source = problem, key, source
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {problem}")


@dataclasses.dataclass(frozen=True)
class Stage:
    """One curriculum stage: ``iterations`` optimiser steps on ``horizon_s`` windows."""

    horizon_s: float
    iterations: int


RISKS: tuple[str, ...] = ("cvar", "soft_worst", "mean")  # tune.robust.RISKS


@dataclasses.dataclass(frozen=True)
class RobustConfig:
    """The robust job's part of a config (YAML block ``robust:``).

    With it, the loss is ``hydrajax.tune.robust``'s: specs as exact penalties over sampled
    rigs, reduced by a risk measure; ``depths_m``, ``references`` and the nominal loss's
    weights are not used.

    Attributes:
        specs: the limits the job tunes for (``hydrajax.specs.Specs``).
        uncertainty: the rig's ranges (``hydrajax.scenarios.UncertaintyRanges``).
        scenarios: fresh rigs per iteration (each on square and sine; depth stratified).
        validation_scenarios: fixed rigs of the best-so-far choice (drawn with
            ``validation_seed``, never trained on).
        validation_seed: their seed (neither the job's ``seed`` nor ``verify``'s).
        risk, cvar_alpha, risk_temperature: the risk measure over rigs.
        spec_weight, performance_weight: w_c and w_p of the per-rig loss.
        worst_case: rigs the worst-case search adds to every later iteration's batch.
        worst_case_steps: signed-gradient ascent steps of that search per stage end.
        worst_case_step: each step's size as a fraction of each coordinate's range.
        falling_sine: train on the sign-flipped sine too (``tune.robust.FALLING_SINE``):
            the short windows then see the fall through zero where the 20 s sine's M_e
            peaks (measured on the first robust run: 24 of 32 validation rigs peaked at
            8-12 s).  Validation and verification use the 20 s sine itself.
        training_plant_precision: the plant arithmetic of the training batches and the
            worst-case search (``SimConfig.plant_precision``): "default" (float64 with
            x64) or "float32" (the RK4 substeps in float32, the controller in float64;
            ``experiments/results/plant_float32.md``).  Validation, the report
            and ``verify`` always run the default.
        starts: independent runs of the job, with seeds ``seed``, ``seed + 1``, ...
            (other training rigs and noise; the same start gains and validation rigs):
            the one with the best validation loss is kept (``hydrajax.tune.tune``), so a
            single poor basin does not decide the result.
    """

    specs: Specs = Specs()
    uncertainty: UncertaintyRanges = UncertaintyRanges()
    scenarios: int = 16
    validation_scenarios: int = 32
    validation_seed: int = 7001
    risk: str = "cvar"
    cvar_alpha: float = 0.25
    risk_temperature: float = 0.1
    spec_weight: float = 10.0
    performance_weight: float = 1.0
    worst_case: int = 4
    worst_case_steps: int = 4
    worst_case_step: float = 0.1
    falling_sine: bool = True
    training_plant_precision: str = "default"
    starts: int = 1

    def __post_init__(self):
        for name in ("scenarios", "validation_scenarios", "starts"):
            _integer(getattr(self, name), f"robust.{name}", 1)
        _integer(self.validation_seed, "robust.validation_seed", 0)
        _choice(self.risk, "robust.risk", RISKS)
        a = _real(self.cvar_alpha, "robust.cvar_alpha", 0.0)
        if a > 1.0:
            _fail(f"{a!r} is out of range: must be <= 1", "robust.cvar_alpha")
        _real(self.risk_temperature, "robust.risk_temperature", 0.0)
        _real(self.spec_weight, "robust.spec_weight", 0.0, strict=False)
        _real(self.performance_weight, "robust.performance_weight", 0.0, strict=False)
        _integer(self.worst_case, "robust.worst_case", 0)
        _integer(self.worst_case_steps, "robust.worst_case_steps", 0)
        st = _real(self.worst_case_step, "robust.worst_case_step", 0.0)
        if st > 1.0:
            _fail(f"{st!r} is out of range: must be <= 1", "robust.worst_case_step")
        if not self.specs.active:
            _fail("needs at least one active spec", "robust.specs")
        if not isinstance(self.falling_sine, bool):
            _fail(f"expected true or false, got {self.falling_sine!r}", "robust.falling_sine")
        _choice(self.training_plant_precision, "robust.training_plant_precision", PLANT_PRECISIONS)

    def to_dict(self) -> dict[str, Any]:
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d["specs"] = specs_to_dict(self.specs)
        d["uncertainty"] = uncertainty_to_dict(self.uncertainty)
        return d


def robust_from_dict(d: Any, rig: rig_mod.Rig | None = None) -> RobustConfig:
    """The ``robust:`` block (``{}`` or ``true``: every default).  With ``rig`` (a rig
    file) the uncertainty defaults are that rig's (``Rig.uncertainty_ranges``)."""
    if d is True or d is None:
        d = {}
    if not isinstance(d, Mapping):
        _fail(f"expected a mapping, got {type(d).__name__}", "robust")
    names = [f.name for f in dataclasses.fields(RobustConfig)]
    kwargs: dict[str, Any] = {}
    for k, v in d.items():
        if k not in names:
            close = difflib.get_close_matches(str(k), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            _fail(f"unknown key{hint}", f"robust.{k}")
        try:
            if k == "specs":
                v = specs_from_dict(v, "robust.specs")
            elif k == "uncertainty":
                if rig is None:
                    v = uncertainty_from_dict(v, "robust.uncertainty")
                else:
                    v = rig.uncertainty_ranges(v, "robust.uncertainty")
        except SchemaError as e:
            _fail(e.problem, e.key)
        kwargs[k] = v
    if rig is not None and "uncertainty" not in kwargs:
        kwargs["uncertainty"] = rig.uncertainty_ranges()
    return RobustConfig(**kwargs)


@dataclasses.dataclass(frozen=True)
class TuneConfig:
    """A tuning job.

    Attributes:
        controller: "pi", "eabc" or "efabc".
        start: preset name ("baseline", "paper_literal") or a gain file to start from.
        depths_m: depths of the tuning batch, m.
        references: reference names ("square", "sine").
        reference_weights: weight of each reference in the per-depth geometric mean.
        reduction: "worst" (soft worst case over depths) or "mean".
        temperature: soft-worst temperature on the log-loss.
        settle_weight, settle_time_s: weight of the settled-error term (error counted from
            ``settle_time_s`` after each square edge; see ``hydrajax.tune.loss``).
        effort_weight, overshoot_weight: optional loss terms (0 = off).
        divergence_force_n: |F| above which a run counts as diverged, N.
        freeze: tunable names held at their start value.
        stages: horizon curriculum, short windows first.
        learning_rate: Adam peak step in the unconstrained (mostly log) coordinates.
        schedule: "cosine" (per stage: linear warm-up, then cosine decay to
            ``final_lr_fraction`` of the stage's peak), "exponential" (one decay to
            ``final_lr_fraction`` over all iterations) or "constant".
        stage_lr_decay: the cosine peak of stage s is ``learning_rate * stage_lr_decay**s``
            (longer horizons have sharper losses).
        warmup_iterations: warm-up length of each cosine stage.
        final_lr_fraction: learning rate at the end (of each stage for cosine), as a
            fraction of the peak.
        clip_norm: global-norm gradient clip (on dJ/dz, J = log L: dimensionless).
        max_loss_increase: a step is rejected (undone, learning rate halved) if the
            loss rises above this factor times the last accepted loss of the same stage
            (gain steps that cross a stability edge; ``inf`` disables the check).
        lr_recovery: the learning-rate multiplier grows by this factor per accepted
            step, back up to 1 (1 = halvings are permanent).
        seed: PRNG seed (sensor-noise keys; recorded in the checkpoint).
        checkpoint_every: iterations between checkpoints.
        validate_every: iterations between full-horizon validations (best-so-far).
        validation_horizon_s: validation (and report) horizon, s.
        robust: the robust job (:class:`RobustConfig`); None: the nominal loss over
            ``depths_m`` x ``references`` on the ideal rig.
    """

    controller: str = "efabc"
    start: str = "baseline"
    depths_m: tuple[float, ...] = (0.0, 4500.0, 11000.0)
    references: tuple[str, ...] = ("square", "sine")
    reference_weights: tuple[float, ...] = (1.0, 1.0)
    reduction: str = "worst"
    temperature: float = 0.1
    settle_weight: float = 100.0
    settle_time_s: float = 0.5
    effort_weight: float = 0.0
    overshoot_weight: float = 0.0
    divergence_force_n: float = 1e6
    # None: the controller's default, DEFAULT_FREEZE (resolved in __post_init__).
    freeze: tuple[str, ...] | None = None
    stages: tuple[Stage, ...] = (
        Stage(2.0, 120),
        Stage(5.0, 80),
        Stage(10.0, 45),
        Stage(20.0, 30),
    )
    learning_rate: float = 0.05
    schedule: str = "cosine"
    stage_lr_decay: float = 0.7
    warmup_iterations: int = 5
    final_lr_fraction: float = 0.1
    clip_norm: float = 1.0
    max_loss_increase: float = 1.5
    lr_recovery: float = 1.05
    seed: int = 0
    checkpoint_every: int = 10
    validate_every: int = 10
    validation_horizon_s: float = DURATION_S
    robust: RobustConfig | None = None
    rig: rig_mod.Rig | None = None

    def __post_init__(self):
        if self.freeze is None:
            table = ROBUST_FREEZE if self.robust is not None else DEFAULT_FREEZE
            object.__setattr__(self, "freeze", table.get(self.controller, ()))
        validate(self)

    @property
    def total_iterations(self) -> int:
        """Iterations over all stages."""
        return sum(s.iterations for s in self.stages)

    def to_dict(self) -> dict[str, Any]:
        """Plain Python data (YAML/JSON-ready), the inverse of :func:`config_from_dict`."""
        d = dataclasses.asdict(self)
        for k, v in d.items():
            if isinstance(v, tuple):
                d[k] = list(v)
        d["stages"] = [{"horizon_s": s.horizon_s, "iterations": s.iterations} for s in self.stages]
        if self.robust is None:
            del d["robust"]  # the nominal job's YAML (and checkpoint key) is unchanged
        else:
            d["robust"] = self.robust.to_dict()
        if self.rig is None:
            del d["rig"]  # the paper rig's YAML (and checkpoint key) is unchanged
        else:
            d["rig"] = rig_mod.rig_to_dict(self.rig)
        return d


ROBUST_STAGES: tuple[Stage, ...] = (Stage(2.0, 100), Stage(4.0, 60))
"""The robust main job's curriculum: the square's first step (overshoot, t_s <= 0.3 s) and
the sine's steepest stretch fit in 2-4 s windows; the 20 s validation judges the whole run."""


TRAINING_SPECS = Specs(overshoot_pct=3.0)
"""The limits the main job tunes for: the stated specs (``Specs()``: overshoot 5 %, t_s 0.3 s,
sine M_e 60 N), with the overshoot aimed at 3 % so that rigs the training draws never
sampled keep a margin.  Measured (README, verify seed 914014 / 271828): gains tuned for 5 %
met it on 95.3 % / 91.6 % of fresh rigs, every violation in the shallow, stiff corner.  The
M_e target (60 N) is already below the 80 N that verification asks for.  ``hydrajax verify``
judges the stated specs, not these."""


TRAINING_BETA_MARGIN: dict[str, float] = {"efabc": 0.08, "eabc": 0.0, "pi": 0.0}
"""How far below the stated uncertainty's lowest bulk-modulus ratio each controller's main
job draws its training rigs (EFABC: model.md §15's 0.7 -> 0.62), as :data:`TRAINING_SPECS` aims
below the stated overshoot.  Measured by ``experiments/beta_margin_study.py``
(``experiments/results/beta_margin/summary.md``; docs/tuning-and-verification.md, *The
bulk-modulus margin*): EFABC trained on 0.7-1.3 fell into a 50 Hz limit
cycle (the sampling's Nyquist rate) on 2 of 1,000 fresh rigs, both at a ratio of 0.72
with a soft load; trained on 0.62-1.3, none for seeds 0-2, with fewer overshoot
failures.  EABC lost by it (seeds 0-2: M_e <= 80 N 1.9 points lower on average) and PI
was not studied: both keep the stated range.
Verification always judges the stated ranges."""


def training_ranges(ranges: UncertaintyRanges, controller: str = "efabc") -> UncertaintyRanges:
    """The ranges ``controller``'s main job trains on: ``ranges`` with the bulk-modulus
    ratio's lower bound :data:`TRAINING_BETA_MARGIN` lower (never by more than half)."""
    low, high = ranges.beta_scale
    margin = TRAINING_BETA_MARGIN.get(controller, 0.0)  # an unknown one fails in TuneConfig
    widened = round(max(low - margin, 0.5 * low), 12)  # 0.62, not 0.6199...
    return dataclasses.replace(ranges, beta_scale=(widened, high))


MAIN_JOB_STARTS = 2
"""Runs of the main job, the best by validation kept (``RobustConfig.starts``).  The seed
moves the verified result more than most settings do (README, *Whole-run verdicts*), and
two starts cost twice one job's time; the main job's time budget allows two."""


def default_config(controller: str = "efabc", rig: rig_mod.Rig | None = None) -> TuneConfig:
    """The built-in main job: robust tuning of ``controller`` from the
    ``robust_start`` preset against :data:`TRAINING_SPECS` over the default uncertain rig
    (around ``rig``, a rig file, if given), widened by :func:`training_ranges`."""
    stated = UncertaintyRanges() if rig is None else rig.uncertainty_ranges()
    robust = RobustConfig(
        specs=TRAINING_SPECS,
        uncertainty=training_ranges(stated, controller),
        starts=MAIN_JOB_STARTS,
    )
    return TuneConfig(
        controller=controller,
        start="robust_start",
        rig=rig,
        robust=robust,
        stages=ROBUST_STAGES,
        learning_rate=0.1,
        warmup_iterations=5,
        final_lr_fraction=0.1,
        validate_every=10,
        checkpoint_every=10,
    )


def replace(config: TuneConfig, **changes: Any) -> TuneConfig:
    """A copy of ``config`` with fields changed (validated again)."""
    return dataclasses.replace(config, **changes)


def scale_iterations(config: TuneConfig, total: int) -> TuneConfig:
    """Spread ``total`` iterations over the stages in the config's proportions (>= 1 each)."""
    if total < len(config.stages):
        raise ConfigError(f"needs at least {len(config.stages)} (one per stage)", "iterations")
    old = config.total_iterations
    counts = [max(1, round(s.iterations * total / old)) for s in config.stages]
    counts[-1] = max(1, counts[-1] + total - sum(counts))
    while sum(counts) > total:  # rounding up of the small stages overshot
        i = max(range(len(counts)), key=lambda j: counts[j])
        counts[i] -= 1
    stages = tuple(Stage(s.horizon_s, n) for s, n in zip(config.stages, counts, strict=True))
    return replace(config, stages=stages)


# --- validation ----------------------------------------------------------------------

_FIELDS = {f.name: f for f in dataclasses.fields(TuneConfig)}


def _fail(problem: str, key: str) -> None:
    raise ConfigError(problem, key)


def _real(x: Any, key: str, lo: float | None = None, strict: bool = True) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float):
        _fail(f"expected a number, got {type(x).__name__} {x!r}", key)
    x = float(x)
    if not math.isfinite(x):
        _fail(f"expected a finite number, got {x!r}", key)
    if lo is not None and (x <= lo if strict else x < lo):
        _fail(f"{x!r} is out of range: must be {'>' if strict else '>='} {lo:g}", key)
    return x


def _integer(x: Any, key: str, lo: int) -> int:
    if isinstance(x, bool) or not isinstance(x, int):
        _fail(f"expected an integer, got {type(x).__name__} {x!r}", key)
    if x < lo:
        _fail(f"{x!r} is out of range: must be >= {lo}", key)
    return int(x)


def _choice(x: Any, key: str, choices: tuple[str, ...]) -> str:
    return schema.choice(x, key, choices, error=ConfigError)


def validate(c: TuneConfig) -> None:
    """Raise :class:`ConfigError` (naming the field) if ``c`` is not a valid job."""
    _choice(c.controller, "controller", CONTROLLER_KINDS)
    if not isinstance(c.start, str) or not c.start:
        _fail("expected a preset name or a gain file path", "start")
    if not c.depths_m:
        _fail("needs at least one depth", "depths_m")
    for i, d in enumerate(c.depths_m):
        _real(d, f"depths_m[{i}]", 0.0, strict=False)
    if not c.references:
        _fail("needs at least one reference", "references")
    for i, r in enumerate(c.references):
        _choice(r, f"references[{i}]", REFERENCES)
    if len(set(c.references)) != len(c.references):
        _fail("a reference is listed twice", "references")
    if len(c.reference_weights) != len(c.references):
        _fail(
            f"{len(c.reference_weights)} weights for {len(c.references)} references",
            "reference_weights",
        )
    for i, w in enumerate(c.reference_weights):
        _real(w, f"reference_weights[{i}]", 0.0)
    _choice(c.reduction, "reduction", REDUCTIONS)
    _real(c.temperature, "temperature", 0.0)
    _real(c.settle_weight, "settle_weight", 0.0, strict=False)
    _real(c.settle_time_s, "settle_time_s", 0.0, strict=False)
    _real(c.effort_weight, "effort_weight", 0.0, strict=False)
    _real(c.overshoot_weight, "overshoot_weight", 0.0, strict=False)
    _real(c.divergence_force_n, "divergence_force_n", 0.0)
    for i, name in enumerate(c.freeze):
        if not isinstance(name, str):
            _fail(f"expected a tunable name, got {name!r}", f"freeze[{i}]")
    if not c.stages:
        _fail("needs at least one stage", "stages")
    for i, s in enumerate(c.stages):
        _real(s.horizon_s, f"stages[{i}].horizon_s", 0.0)
        _integer(s.iterations, f"stages[{i}].iterations", 1)
        if s.horizon_s > c.validation_horizon_s + 1e-12:
            _fail(
                f"{s.horizon_s:g} s is longer than validation_horizon_s "
                f"({c.validation_horizon_s:g} s)",
                f"stages[{i}].horizon_s",
            )
    _real(c.learning_rate, "learning_rate", 0.0)
    _choice(c.schedule, "schedule", SCHEDULES)
    _real(c.stage_lr_decay, "stage_lr_decay", 0.0)
    _integer(c.warmup_iterations, "warmup_iterations", 0)
    _real(c.final_lr_fraction, "final_lr_fraction", 0.0)
    _real(c.clip_norm, "clip_norm", 0.0)
    if c.max_loss_increase != math.inf:
        _real(c.max_loss_increase, "max_loss_increase", 1.0)
    _real(c.lr_recovery, "lr_recovery", 1.0, strict=False)
    _integer(c.seed, "seed", 0)
    _integer(c.checkpoint_every, "checkpoint_every", 1)
    _integer(c.validate_every, "validate_every", 1)
    _real(c.validation_horizon_s, "validation_horizon_s", 0.0)
    if c.rig is not None and not isinstance(c.rig, rig_mod.Rig):
        _fail(f"expected a rig (hydrajax.rig.Rig), got {type(c.rig).__name__}", "rig")


def _rig(v: Any, source: str) -> rig_mod.Rig | None:
    """The ``rig:`` key: a rig file's path (relative to the config's folder) or its
    content inline; None or absent: the paper's rig."""
    if v is None or isinstance(v, rig_mod.Rig):
        return v
    try:
        if isinstance(v, str):
            here = pathlib.Path(source).parent if source != "<config>" else pathlib.Path(".")
            path = pathlib.Path(v) if pathlib.Path(v).is_absolute() else here / v
            return rig_mod.load_rig(path)
        return rig_mod.rig_from_dict(v)
    except rig_mod.RigFileError as e:
        key = f"rig.{e.key}" if e.key else "rig"
        _fail(e.problem if isinstance(v, Mapping) else str(e), key)


# --- YAML ----------------------------------------------------------------------------

_TUPLE_FIELDS = ("depths_m", "references", "reference_weights", "freeze")


def config_from_dict(
    d: Any, source: str = "<config>", rig_override: rig_mod.Rig | None = None
) -> TuneConfig:
    """Build a config from plain data (missing keys take the defaults).

    ``rig``: a rig file (path relative to the config's folder) or its content; the
    ``robust.uncertainty`` defaults then are that rig's.  ``rig_override`` (``--rig``)
    replaces it.

    Raises:
        ConfigError: unknown key, wrong type or out-of-range value (naming the key).
    """
    try:
        if d is None:
            d = {}
        if not isinstance(d, Mapping):
            _fail(f"expected a mapping, got {type(d).__name__}", "(top level)")
        if "schema" in d and str(d["schema"]).startswith(GAIN_SCHEMA_PREFIX):
            _fail(
                f"this is a gain file (schema {d['schema']}), not a tuning config; give it to "
                "simulate / sweep / reproduce as --gains, or write a config with keys such as "
                "controller, start, depths_m, stages (tuning/three_depths.yaml)",
                "",
            )
        kwargs: dict[str, Any] = {}
        rig = _rig(d.get("rig"), source) if rig_override is None else rig_override
        if rig is not None:
            kwargs["rig"] = rig
        for k, v in d.items():
            if k == "rig":
                continue
            if k not in _FIELDS:
                close = difflib.get_close_matches(str(k), list(_FIELDS), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                _fail(f"unknown key{hint}", str(k))
            if k in _TUPLE_FIELDS:
                if not isinstance(v, list | tuple):
                    _fail(f"expected a list, got {type(v).__name__} {v!r}", k)
                v = tuple(v)
            elif k == "stages":
                v = _stages(v)
            elif k == "robust":
                v = None if v is False else robust_from_dict(v, rig)
            kwargs[k] = v
        return TuneConfig(**kwargs)
    except ConfigError as e:
        raise ConfigError(e.problem, e.key, source) from None


def _stages(v: Any) -> tuple[Stage, ...]:
    if not isinstance(v, list | tuple):
        _fail(f"expected a list of {{horizon_s, iterations}}, got {type(v).__name__}", "stages")
    out = []
    for i, s in enumerate(v):
        key = f"stages[{i}]"
        if not isinstance(s, Mapping):
            _fail(f"expected a mapping {{horizon_s, iterations}}, got {s!r}", key)
        for k in s:
            if k not in ("horizon_s", "iterations"):
                _fail("unknown key; expected horizon_s, iterations", f"{key}.{k}")
        for k in ("horizon_s", "iterations"):
            if k not in s:
                _fail("missing required key", f"{key}.{k}")
        out.append(
            Stage(
                horizon_s=_real(s["horizon_s"], f"{key}.horizon_s", 0.0),
                iterations=_integer(s["iterations"], f"{key}.iterations", 1),
            )
        )
    return tuple(out)


def load_config(path: str | os.PathLike[str], rig: rig_mod.Rig | None = None) -> TuneConfig:
    """Read a tuning config YAML (``yaml.safe_load``); ``rig`` replaces its ``rig:``."""
    source = str(path)
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"cannot read config ({e})", "", source) from None
    try:
        d = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ConfigError(f"invalid YAML ({' '.join(str(e).split())})", "", source) from None
    return config_from_dict(d, source, rig)


def dump_config(config: TuneConfig, header: str | None = None) -> str:
    """YAML text of a config (``load_config`` of it gives ``config`` back)."""
    body = yaml.safe_dump(config.to_dict(), sort_keys=False, default_flow_style=None, width=100)
    if not header:
        return body
    return "".join(f"# {line}".rstrip() + "\n" for line in header.splitlines()) + body


def save_config(path: str | os.PathLike[str], config: TuneConfig, header: str | None = None):
    """Write a config YAML."""
    files.write_text(path, dump_config(config, header))

"""Robust tuning loss: specifications as exact penalties, a risk measure over rigs.

One evaluation runs n sampled rigs (``hydrajax.scenarios``: depth, oil, mismatch, friction,
sensor noise; the controller built from the nominal rig at the rig's depth) on the square
and the sine reference, 2n closed loops in one batch.  Per rig s the loss is

    l_s = w_p (ISE_sq,s / S_sq + ISE_si,s / S_si) / 2  +  w_c sum_j v_j,s

where ISE is mean_k ((F_k - r_k) / A)^2 of the true force, S the same of the start
parameters (``scales``: 1.0 means "as good as the start"), and v_j >= 0 the violation of
spec j (``hydrajax.specs``; zero exactly when the spec holds, growing with the violation;
an exact penalty, so a large enough w_c makes the penalised minimum the constrained one):

* overshoot (square, every edge, both directions; ``hydrajax.metrics``): with S_k, d_k the
  size and sign of the step of sample k's phase,
  v = (max_k d_k (F_k - r_k) / S_k - delta_max / 100)_+ / (delta_max / 100)
  (the max over samples is the worst edge's peak);
* settling (square, every edge): the error envelope after t_s,max, not the scalar t_s
  (whose derivative is zero almost everywhere):  v = mean_{k: t_k - t_edge(k) >= t_s,max}
  (|F_k - r_k| / S_k - b)_+ / b, b = 5 % (the settling band);
* sine max error: v = (max_k |F_k - r_k| - M_max)_+ / M_max;
* command RMS (optional): v = (max over both runs of rms(u) - u_max,rms)_+ / u_max,rms.

A rig whose run diverged (non-finite, or |F| > ``divergence_force_n``) gets the fixed
violation ``DIVERGED_VIOLATION`` on every spec and the penalty ISE (F_div / A)^2, with the
error masked before squaring and its parameter cotangent zeroed by the gradient guard
(``hydrajax.tune.loss.gradient_guard``), as in the nominal loss.

Over rigs the losses reduce by a risk measure, not the mean:

* ``cvar``: CVaR_alpha, the mean of the ceil(alpha n) largest l_s (alpha = 0.25: the worst
  quarter; its gradient flows through those rigs);
* ``soft_worst``: T logsumexp(l_s / T) - T log n (between the mean and the max);
* ``mean``: for contrast.

A training horizon shorter than the square's period would hold the rising edge alone: in a
shorter window the training square has three phases, +A, -A, +A (``training_square_hz``),
so every evaluation sees the rise from rest, a falling edge and a rising edge from -A; at
the 20 s validation horizon it is the stated 0.05 Hz square.  Validation also runs the
staircase (``staircase=True``: 2, 4 and 8 kN edges both ways), which training windows are
too short for.

The optimiser minimises J = log(risk).  Everything is one jitted value-and-grad; the rigs
are an argument, so each iteration can draw a fresh batch without recompiling.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import Trajectory, simulate_closed_loop_batch
from hydrajax.control.controller import ControllerParams
from hydrajax.metrics import SETTLING_BAND, edges_of, phase_samples
from hydrajax.references import AMPLITUDE_N, FREQUENCY_HZ, Reference, make_reference
from hydrajax.scenarios import RigBase, Scenario, scenario_plants, scenario_sensors
from hydrajax.simulate import SimConfig
from hydrajax.specs import Specs
from hydrajax.tune.loss import canonical, gradient_guard
from hydrajax.tune.params import ParamSpec, from_unconstrained

RISKS: tuple[str, ...] = ("cvar", "soft_worst", "mean")
ROBUST_REFERENCES: tuple[str, ...] = ("square", "sine")
FALLING_SINE = "falling_sine"
"""The optional third training run: the sine with its sign flipped, -A sin(2 pi f t).  Its
start is the full sine's stretch around t = 1/(2f) = 10 s (force through zero, steepest
fall), where the sine's M_e peaks on most rigs; a window from t = 0 of the sine itself
never reaches it (``make_robust_batch(..., falling_sine=True)``)."""
DIVERGED_VIOLATION = 10.0
"""Violation of every spec on a diverged rig: ten times "twice the limit"."""


@dataclasses.dataclass(frozen=True)
class RobustSettings:
    """Static settings of the robust loss (hashable: a static ``jit`` argument).

    Attributes:
        specs: the limits (``hydrajax.specs.Specs``; None switches a spec off).
        risk: "cvar", "soft_worst" or "mean" over rigs.
        cvar_alpha: fraction of the worst rigs CVaR averages.
        temperature: T of ``soft_worst``.
        spec_weight: w_c, weight of the spec violations.
        performance_weight: w_p, weight of the normalised ISE (the secondary goal).
        divergence_force_n: |F| above which a run counts as diverged, N.
        amplitude_n, frequency_hz: the references' A and f.
        devices: local devices the 2n runs are sharded over (execution only).
    """

    specs: Specs = Specs()
    risk: str = "cvar"
    cvar_alpha: float = 0.25
    temperature: float = 0.1
    spec_weight: float = 10.0
    performance_weight: float = 1.0
    divergence_force_n: float = 1e6
    amplitude_n: float = AMPLITUDE_N
    frequency_hz: float = FREQUENCY_HZ
    devices: int = 1

    def __post_init__(self):
        if self.risk not in RISKS:
            raise ValueError(f"unknown risk {self.risk!r}; choose one of {RISKS}")
        if not 0.0 < self.cvar_alpha <= 1.0:
            raise ValueError(f"cvar_alpha must be in (0, 1], got {self.cvar_alpha}")
        if not self.temperature > 0:
            raise ValueError(f"temperature must be > 0, got {self.temperature}")
        if not (self.spec_weight >= 0 and self.performance_weight >= 0):
            raise ValueError("spec_weight and performance_weight must be >= 0")


class RobustBatch(NamedTuple):
    """One evaluation's runs (a pytree: pass it through ``jit``).

    Attributes:
        scenarios: n rigs (leaves (n,)).
        refs: square and sine, leaves (2, K).
        sim: sampling and integration settings.
        base: the rig the scenarios are drawn around (``Rig.base()``; None: the paper's).
    """

    scenarios: Scenario
    refs: Reference
    sim: SimConfig = SimConfig()
    base: RigBase | None = None


class RobustAux(NamedTuple):
    """Diagnostics of one evaluation.

    Attributes:
        risk: the risk measure of the per-rig losses (exp(J)).
        per_scenario: (n,) l_s.
        violations: (n, S) v_j,s of the active specs (``Specs.active`` order).
        performance: (R, n) raw ISE of each run (square, sine[, falling sine]).
        diverged: (n,) either run of the rig diverged.
        n_diverged: their count.
    """

    risk: jnp.ndarray
    per_scenario: jnp.ndarray
    violations: jnp.ndarray
    performance: jnp.ndarray
    diverged: jnp.ndarray
    n_diverged: jnp.ndarray


def training_square_hz(horizon_s: float) -> float:
    """The training square's frequency (module docstring): the stated square at the stated
    horizon or longer; in a shorter window three phases, +A, -A, +A, so the window holds a
    falling edge and a rising edge from -A."""
    horizon_s = float(horizon_s)
    return FREQUENCY_HZ if horizon_s >= 1.0 / FREQUENCY_HZ - 1e-9 else 1.5 / horizon_s


STAIRCASE_MIN_HORIZON_S = 8.0
"""The staircase joins a batch (``make_robust_batch(staircase=True)``) only at horizons of
at least this: below, its eight phases are shorter than 1 s."""


def make_robust_batch(
    scenarios: Scenario,
    horizon_s: float,
    sim: SimConfig | None = None,
    falling_sine: bool = False,
    base: RigBase | None = None,
    staircase: bool = False,
) -> RobustBatch:
    """The square and the sine of ``horizon_s`` for every rig of ``scenarios``, then the
    falling sine (:data:`FALLING_SINE`) and the staircase if asked (refs (R, K) in that
    order); ``base``: the rig they are drawn around (default: the paper's).

    Raises:
        ValueError: ``staircase`` with a horizon below :data:`STAIRCASE_MIN_HORIZON_S`.
    """
    sim = SimConfig() if sim is None else sim
    freq = {"square": training_square_hz(horizon_s), "sine": FREQUENCY_HZ}
    refs = [
        make_reference(name, horizon_s, float(sim.ts_s), frequency_hz=freq[name])
        for name in ROBUST_REFERENCES
    ]
    if falling_sine:
        refs.append(make_reference("sine", horizon_s, float(sim.ts_s), amplitude_n=-AMPLITUDE_N))
    if staircase:
        if horizon_s < STAIRCASE_MIN_HORIZON_S:
            raise ValueError(
                f"a staircase needs a horizon of at least {STAIRCASE_MIN_HORIZON_S:g} s, "
                f"got {horizon_s:g} s"
            )
        refs.append(make_reference("staircase", horizon_s, float(sim.ts_s)))
    stacked = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *refs)
    return RobustBatch(scenarios=scenarios, refs=stacked, sim=sim, base=base)


def simulate_robust(params: ControllerParams, batch: RobustBatch, devices: int = 1) -> Trajectory:
    """The R n closed loops of a batch (truth rigs, nominal controller models, sensors);
    leaves (R, n, K) in the batch's reference order (``make_robust_batch``).
    Common random numbers: every reference of a rig sees the same rig and the same
    sensor-noise key."""
    n = batch.scenarios.depth_m.shape[0]
    n_refs = batch.refs.force_n.shape[0]
    both = jax.tree_util.tree_map(lambda x: jnp.concatenate([x] * n_refs), batch.scenarios)
    truth, nominal = scenario_plants(both, batch.base)
    refs = jax.tree_util.tree_map(lambda x: jnp.repeat(x, n, axis=0), batch.refs)
    # One guarded copy of the parameters per run: a diverged run's NaN cotangent is zeroed
    # alone, the others still count.
    ctrl = jax.vmap(gradient_guard)(broadcast_batch(params, n_refs * n))
    traj = simulate_closed_loop_batch(
        truth,
        ctrl,
        refs,
        batch.sim,
        sensors=scenario_sensors(both),
        keys=both.key,
        devices=devices,
        controller_plant=nominal,
    )
    return jax.tree_util.tree_map(lambda x: x.reshape((n_refs, n) + x.shape[1:]), traj)


def _ok(traj: Trajectory, settings: RobustSettings) -> jnp.ndarray:
    """(...,) True where the force stayed finite and below the divergence threshold."""
    force = jnp.where(jnp.isfinite(traj.force_n), traj.force_n, jnp.inf)
    return jnp.all(jnp.abs(force) <= settings.divergence_force_n, axis=-1) & ~jnp.any(
        traj.diverged, axis=-1
    )


def spec_violations(
    traj: Trajectory, settings: RobustSettings
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Violations, raw ISE and divergence of an (R, n, K) robust trajectory: the overshoot
    and settling specs take the worst edge of the stepped runs (square, staircase), the sine
    spec the worst of the smooth ones (the sines).

    Returns:
        (violations (n, S) in ``settings.specs.active`` order, performance (R, n),
        diverged (n,)).
    """
    a = settings.amplitude_n
    specs = settings.specs
    ok2 = _ok(traj, settings)  # (R, n)
    okk = ok2[..., None]
    # Double where: a diverged run's samples are replaced before any arithmetic.
    force = jnp.where(okk, traj.force_n, 0.0)
    ref = jnp.where(okk, traj.force_ref_n, 0.0)
    err = (force - ref) / a
    performance = jnp.where(ok2, jnp.mean(err**2, axis=-1), (settings.divergence_force_n / a) ** 2)
    # Which runs are stepped (square, staircase) and which smooth (the sines): a stepped
    # reference changes at a few edges (at most a quarter of the samples even in a short
    # window), a sine at every sample.  From the references alone.
    k = traj.force_ref_n.shape[-1]
    stepped = jax.vmap(lambda r: 4 * jnp.sum(edges_of(r)) <= k)(traj.force_ref_n[:, 0, :])
    # Each sample's phase: the step it answers (stepped runs; garbage, masked, for sines).
    ph = jax.vmap(jax.vmap(phase_samples))(traj.t_s, traj.force_ref_n)  # (R, n, K)
    rel = (force - ref) / ph.step_size_n  # error in units of its phase's step
    judged = ph.judged & stepped[:, None, None]
    out = []
    for name in specs.active:
        limit = getattr(specs, name)
        if name == "overshoot_pct":
            beyond = jnp.where(judged, ph.direction * rel, -jnp.inf)
            peak = jnp.max(beyond, axis=(0, -1))  # the worst edge of every stepped run
            v = jnp.maximum(peak - limit / 100.0, 0.0) / max(limit / 100.0, 1e-3)
        elif name == "settling_time_s":
            after = judged & (ph.since_edge_s >= limit - 1e-9)
            excess = jnp.maximum(jnp.abs(rel) - SETTLING_BAND, 0.0) / SETTLING_BAND
            count = jnp.maximum(jnp.sum(after, axis=-1), 1)
            per_run = jnp.sum(jnp.where(after, excess, 0.0), axis=-1) / count  # (R, n)
            v = jnp.max(jnp.where(stepped[:, None], per_run, 0.0), axis=0)
        elif name == "sine_max_error_n":
            peak_err = jnp.max(jnp.abs(err), axis=-1)  # (R, n)
            worst = jnp.max(jnp.where(stepped[:, None], 0.0, peak_err), axis=0)  # smooth runs
            v = jnp.maximum(worst * a - limit, 0.0) / limit
        else:  # command_rms_ma, both runs
            u = jnp.where(okk, traj.u_ma, 0.0)
            rms = jnp.sqrt(jnp.mean(u**2, axis=-1) + 1e-30)  # + tiny: finite gradient at 0
            v = jnp.maximum(jnp.max(rms, axis=0) - limit, 0.0) / limit
        out.append(v)
    diverged = ~jnp.all(ok2, axis=0)
    n = diverged.shape[0]
    violations = jnp.stack(out, axis=-1) if out else jnp.zeros((n, 0), force.dtype)
    violations = jnp.where(diverged[:, None], DIVERGED_VIOLATION, violations)
    return violations, performance, diverged


def risk_of(per_scenario: jnp.ndarray, settings: RobustSettings) -> jnp.ndarray:
    """The risk measure of the per-rig losses (n,) (module docstring)."""
    n = per_scenario.shape[0]
    if settings.risk == "mean":
        return jnp.mean(per_scenario)
    if settings.risk == "soft_worst":
        t = settings.temperature
        return t * (jax.nn.logsumexp(per_scenario / t) - math.log(n))
    m = max(1, math.ceil(settings.cvar_alpha * n))
    return jnp.mean(jax.lax.top_k(per_scenario, m)[0])


def robust_terms(
    traj: Trajectory, scales: jnp.ndarray, settings: RobustSettings
) -> tuple[jnp.ndarray, RobustAux]:
    """J = log(risk) and its diagnostics from a (2, n, K) trajectory.

    Args:
        traj: :func:`simulate_robust`'s trajectories.
        scales: (R,) raw ISE of the start parameters for each reference
            (e.g. their mean over the validation rigs).
        settings: loss settings.
    """
    violations, performance, diverged = spec_violations(traj, settings)
    perf = jnp.mean(performance / scales[:, None], axis=0)  # (n,)
    per_scenario = settings.performance_weight * perf + settings.spec_weight * jnp.sum(
        violations, axis=-1
    )
    risk = risk_of(per_scenario, settings)
    j = jnp.log(jnp.maximum(risk, 1e-300))
    aux = RobustAux(risk, per_scenario, violations, performance, diverged, jnp.sum(diverged))
    return j, aux


def robust_objective(
    vector: jnp.ndarray,
    base: ControllerParams,
    batch: RobustBatch,
    scales: jnp.ndarray,
    spec: ParamSpec,
    settings: RobustSettings,
) -> tuple[jnp.ndarray, RobustAux]:
    """J(vector) = log(risk) over the batch's rigs (unjitted)."""
    params = from_unconstrained(vector, spec, base)
    traj = simulate_robust(params, batch, settings.devices)
    return robust_terms(traj, scales, settings)


@functools.partial(jax.jit, static_argnames=("spec", "settings"))
def _robust_value_and_grad(vector, base, batch, scales, *, spec, settings):
    return jax.value_and_grad(robust_objective, has_aux=True)(
        vector, base, batch, scales, spec, settings
    )


def robust_loss_and_grad(
    vector: jnp.ndarray,
    base: ControllerParams,
    batch: RobustBatch,
    scales: jnp.ndarray,
    *,
    spec: ParamSpec,
    settings: RobustSettings,
) -> tuple[tuple[jnp.ndarray, RobustAux], jnp.ndarray]:
    """Value and gradient of J over the batch's rigs (one compiled program per horizon
    and batch size; new rigs or parameter values reuse it)."""
    return _robust_value_and_grad(
        canonical(vector), canonical(base), batch, canonical(scales), spec=spec, settings=settings
    )


@functools.partial(jax.jit, static_argnames=("settings",))
def _evaluate(params, batch, scales, *, settings):
    traj = simulate_robust(params, batch, settings.devices)
    j, aux = robust_terms(traj, scales, settings)
    return j, aux


def robust_evaluate(
    params: ControllerParams, batch: RobustBatch, scales: jnp.ndarray, *, settings: RobustSettings
) -> tuple[jnp.ndarray, RobustAux]:
    """Forward evaluation of J and its diagnostics (validation)."""
    return _evaluate(canonical(params), batch, canonical(scales), settings=settings)


@functools.partial(jax.jit, static_argnames=("settings",))
def start_scales(params: ControllerParams, batch: RobustBatch, *, settings: RobustSettings):
    """(2,) mean raw ISE of square and sine over the batch's rigs that did not diverge:
    the ``scales`` that make the start parameters' performance term 1."""
    traj = simulate_robust(params, batch, settings.devices)
    _, performance, diverged = spec_violations(traj, settings)
    keep = ~diverged
    total = jnp.sum(jnp.where(keep[None, :], performance, 0.0), axis=-1)
    return total / jnp.maximum(jnp.sum(keep), 1)

"""The three force controllers behind one init/step interface (model.md §8-11).

Every controller runs the same front end each sample: the eq. (1) pipeline estimator turns
the measured valve-port pressures into chamber pressures (the "pipeline-model force"), and
the ESO estimates piston velocity and disturbance from the measured displacement.  Then:

* ``pi``:    u = kp e + ki int(e), e = F_d - F_hat (anti-windup);
* ``eabc``:  adaptive dynamic-surface backstepping with fixed k1, k2;
* ``efabc``: the same with k1, k2 scheduled by the fuzzy self-tuner (eq. 36).

EFABC with Delta_k = 0 is exactly EABC.  Configuration (kind, estimator options) is static;
gains are pytree leaves, so changing their values never recompiles.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass, static_field
from hydrajax.control import backstepping as bs
from hydrajax.control import estimator as est_mod
from hydrajax.control.backstepping import BacksteppingGains, BacksteppingState
from hydrajax.control.fuzzy import FuzzyParams, default_fuzzy_params, fuzzy_outputs
from hydrajax.control.model import (
    DEFAULT_ESTIMATOR_METHOD,
    ESTIMATOR_LINE_METHODS,
    ControllerModel,
)
from hydrajax.control.pi import PIGains, pi_command
from hydrajax.control.sensors import Measurement

CONTROLLER_KINDS: tuple[str, ...] = ("pi", "eabc", "efabc")
OPTIONAL_TERMS: tuple[str, ...] = (
    "dc_anchor_rad_per_s",
    "prefilter_tau_x_p_s",
    "prefilter_tau_p_s",
    "line_drop_weight",
    "line_drop_rad_per_s",
    "edge_shaping_tau_s",
)
"""The optional terms of ``ControllerParams`` beyond the paper's controller (each 0: off):
a gain file's ``frontend:`` keys and the robust job's front-end tunables, in this order."""


@pytree_dataclass
class GainSchedule:
    """EFABC gain scheduling k_if = k_i0 + u_i Delta_k_i kept in [k_min, k_max] (eq. 36).

    Attributes:
        delta_k1_per_s, delta_k2_per_s: scheduling steps Delta_k1, Delta_k2, 1/s.
        k1_min_per_s, k1_max_per_s, k2_min_per_s, k2_max_per_s: bounds (k_min > 0).
    """

    delta_k1_per_s: jnp.ndarray = 2.0
    delta_k2_per_s: jnp.ndarray = 100.0
    k1_min_per_s: jnp.ndarray = 1.0
    k1_max_per_s: jnp.ndarray = 60.0
    k2_min_per_s: jnp.ndarray = 100.0
    k2_max_per_s: jnp.ndarray = 1500.0


@pytree_dataclass
class ControllerParams:
    """Everything that defines one controller instance.

    Attributes:
        kind: "pi", "eabc" or "efabc" (static).
        w0_rad_per_s: ESO bandwidth (all controllers share the front end).
        pi: PI gains (used by ``pi``).
        backstepping: EABC gains (used by ``eabc`` and ``efabc``).
        fuzzy: fuzzy self-tuner (used by ``efabc``).
        schedule: EFABC gain scheduling (used by ``efabc``).
        dc_anchor_rad_per_s: corner of the DC anchor of the pipeline force, rad/s (0: off,
            the paper's front end).  The control law uses F_hat + c with c a first-order
            low-pass (this corner) of F_vp - F_hat, F_vp the valve-port force: at DC the
            lines carry no flow, so F_vp is the exact chamber force, while the pipeline
            model F_hat converges to it only as fast as the ESO's disturbance estimate
            settles through the line resistance (seconds when the load stiffness differs
            from the model's; README Findings).  Above the corner F_hat is used as is.
        line_drop_weight, line_drop_rad_per_s: the line-drop correction (either 0: off).
            The force fed back becomes F_hat + c - d, d a first-order low-pass (corner
            ``line_drop_rad_per_s``) of w R (A1 Q1 + A2 Q2), the share w in [0, 1] of the
            lines' modelled resistive drop (``backstepping.line_drop_force_n``; flows from
            the spool estimate).  Below the anchor's corner F_hat + c is the valve-port
            force, which reads the lines' drop R Q as force: at depth the cold, compressed
            oil makes the resistance 7x the surface value, 38 N of error on the nominal rig
            at 11,000 m on the 0.05 Hz sine (``tests/test_line_drop.py``), more with a
            softer load (more flow for the same force rate).  The low-pass is what keeps
            the loop stable: the drop follows the spool at once while the chamber force
            integrates the flow, so
            an unfiltered correction is positive feedback that grows with k1 R V / beta
            (unfiltered, it destabilises the loop on part of the stated rig); with a corner
            w_d the loop stays stable up to 1 + k1 / w_d times that gain.
        edge_shaping_tau_s: time constant tau of the reference's edge shaping, s (0: off,
            the reference itself).  A jump of the reference (what the sample-to-sample
            change has beyond its analytic rate) reaches the law as a first-order
            approach of time constant tau, with the approach's exact rate as feed-forward;
            a smooth reference passes without lag (``shape_reference``).
        prefilter_tau_x_p_s, prefilter_tau_p_s: first-order low-pass on the measured
            displacement and on both measured pressures before the front end, s (0: off).
        inflow_model: estimator chamber-inflow form (static), see ``estimator``.
        estimator_lines: modal method of the estimator's two lines (static): the paper's
            ``"jw"`` (default) or ``"fitted"`` (``control.model``).
        include_line_volume: add the line oil to V1, V2 in f1, f2 (static).
        adapt: run the adaptive laws (static; False freezes theta at its initial value).
    """

    kind: str = static_field(default="efabc")
    w0_rad_per_s: jnp.ndarray = 30.0
    pi: PIGains = PIGains()
    backstepping: BacksteppingGains = BacksteppingGains()
    fuzzy: FuzzyParams = default_fuzzy_params()
    schedule: GainSchedule = GainSchedule()
    dc_anchor_rad_per_s: jnp.ndarray = 0.0
    line_drop_weight: jnp.ndarray = 0.0
    line_drop_rad_per_s: jnp.ndarray = 0.0
    edge_shaping_tau_s: jnp.ndarray = 0.0
    prefilter_tau_x_p_s: jnp.ndarray = 0.0
    prefilter_tau_p_s: jnp.ndarray = 0.0
    inflow_model: str = static_field(default="velocity_compression")
    estimator_lines: str = static_field(default=DEFAULT_ESTIMATOR_METHOD)
    include_line_volume: bool = static_field(default=True)
    adapt: bool = static_field(default=True)

    def __post_init__(self):
        # Validate the static configuration once, when the object is built.
        if self.kind not in CONTROLLER_KINDS:
            raise ValueError(
                f"unknown controller kind {self.kind!r}; choose one of {CONTROLLER_KINDS}"
            )
        if self.estimator_lines not in ESTIMATOR_LINE_METHODS:
            raise ValueError(
                f"unknown estimator_lines {self.estimator_lines!r}; "
                f"choose one of {ESTIMATOR_LINE_METHODS}"
            )
        if self.inflow_model not in est_mod.INFLOW_MODELS:
            raise ValueError(
                f"unknown inflow_model {self.inflow_model!r}; choose one of {est_mod.INFLOW_MODELS}"
            )


class ControllerState(NamedTuple):
    """Controller memory between samples (plus the run-constant ESO matrices)."""

    frontend: est_mod.FrontEndState
    pi_integral_n_s: jnp.ndarray
    backstepping: BacksteppingState
    e3_prev_pa: jnp.ndarray
    first_sample: jnp.ndarray
    frontend_matrices: est_mod.FrontEndMatrices
    last_good: Measurement
    prefiltered: Measurement
    anchor_n: jnp.ndarray
    line_drop_n: jnp.ndarray
    edge: EdgeShapingState


class EdgeShapingState(NamedTuple):
    """Memory of the reference's edge shaping: the last reference and rate, and the part
    of the jumps not yet passed on."""

    ref_prev_n: jnp.ndarray
    rate_prev_n_per_s: jnp.ndarray
    residue_n: jnp.ndarray


def shape_reference(
    state: EdgeShapingState,
    force_ref_n: jnp.ndarray,
    force_ref_rate_n_per_s: jnp.ndarray,
    tau_s: jnp.ndarray,
    ts_s: jnp.ndarray,
    first_sample: jnp.ndarray,
) -> tuple[EdgeShapingState, jnp.ndarray, jnp.ndarray]:
    """The reference the law follows: (new state, shaped F_d, its rate).

    The jump of sample k is what the reference moved beyond its analytic rate,
    j_k = r_k - r_{k-1} - Ts (r'_k + r'_{k-1}) / 2 (trapezoidal: O(Ts^3 r''') on a smooth
    reference, 1e-5 N per sample on the stated sine); at the first sample, with no
    interval behind it, j_0 = r_0 - F_0, F_0 the force the rig holds.  The residue
    e_k = a (e_{k-1} + j_k), a = exp(-Ts / tau), is the part of the jumps still held
    back: the law follows r_k - e_k, with rate r'_k + e_k / tau (the residue decays at
    rate 1/tau).  A square's edge becomes a first-order approach of time constant tau
    with its exact rate as feed-forward; a smooth reference passes unchanged.  tau = 0:
    e stays exactly 0.

    Why: a step asks the loop for an infinite force rate.  On a stiff rig the loop's gain
    is up to twice the model's, and the step then overshoots; a shaped edge asks for a rate
    the loop can follow and excites the loop's resonance less.
    """
    on = tau_s > 0
    safe = jnp.where(on, tau_s, 1.0)
    decay = jnp.where(on, jnp.exp(-ts_s / safe), 0.0)
    predicted = jnp.where(
        first_sample, 0.0, 0.5 * ts_s * (force_ref_rate_n_per_s + state.rate_prev_n_per_s)
    )
    jump = force_ref_n - state.ref_prev_n - predicted
    residue = decay * (state.residue_n + jump)
    shaped = force_ref_n - residue
    shaped_rate = force_ref_rate_n_per_s + jnp.where(on, residue / safe, 0.0)
    new = EdgeShapingState(force_ref_n, force_ref_rate_n_per_s, residue)
    return new, shaped, shaped_rate


class ControllerDiagnostics(NamedTuple):
    """Per-sample internals worth plotting."""

    force_pipeline_n: jnp.ndarray
    force_valve_port_n: jnp.ndarray
    p1c_hat_pa: jnp.ndarray
    p2c_hat_pa: jnp.ndarray
    v_hat_m_per_s: jnp.ndarray
    d_hat_m_per_s2: jnp.ndarray
    u_raw_ma: jnp.ndarray
    k1f_per_s: jnp.ndarray
    k2f_per_s: jnp.ndarray
    theta4_hat: jnp.ndarray
    theta5_hat: jnp.ndarray
    saturated: jnp.ndarray
    measurement_held: jnp.ndarray


def _hold_bad_readings(
    meas: Measurement, last_good: Measurement
) -> tuple[Measurement, jnp.ndarray]:
    """Replace a non-finite reading by the last good one (a sensor drop-out must not reach u).

    Returns:
        (measurement to use, True if any reading was held).
    """
    ok = [jnp.isfinite(m) for m in meas]
    held = Measurement(*(jnp.where(k, m, g) for k, m, g in zip(ok, meas, last_good, strict=True)))
    return held, ~(ok[0] & ok[1] & ok[2])


def _lowpass_weight(tau_s: jnp.ndarray, ts_s: jnp.ndarray) -> jnp.ndarray:
    """a of y_k = y_{k-1} + a (m_k - y_{k-1}), the exact first-order hold-free discretisation
    of a lag tau; 1 (no filter) at tau = 0.  The double ``where`` keeps the gradient finite
    at tau = 0 (exp(-Ts / tau) would give 0 * inf there)."""
    on = tau_s > 0
    safe = jnp.where(on, tau_s, 1.0)
    return jnp.where(on, -jnp.expm1(-ts_s / safe), 1.0)


def _prefilter(
    previous: Measurement, meas: Measurement, params: ControllerParams, ts_s: jnp.ndarray
) -> Measurement:
    """The optional measurement pre-filter (off: the reading itself, to the bit)."""
    taus = (params.prefilter_tau_x_p_s, params.prefilter_tau_p_s, params.prefilter_tau_p_s)
    out = []
    for tau, y, m in zip(taus, previous, meas, strict=True):
        a = _lowpass_weight(jnp.asarray(tau), ts_s)
        out.append(jnp.where(jnp.asarray(tau) > 0, y + a * (m - y), m))
    return Measurement(*out)


def controller_init(
    params: ControllerParams, model: ControllerModel, meas: Measurement
) -> ControllerState:
    """Controller state at the first sample, with the rig at rest."""
    mats = est_mod.frontend_matrices(params.w0_rad_per_s, model, params.inflow_model)
    zero = jnp.zeros_like(meas.p1s_pa)
    return ControllerState(
        frontend=est_mod.frontend_init(mats, meas),
        pi_integral_n_s=zero,
        backstepping=bs.backstepping_init(params.backstepping),
        e3_prev_pa=zero,
        first_sample=jnp.asarray(True),
        frontend_matrices=mats,
        last_good=meas,
        prefiltered=meas,
        anchor_n=zero,
        line_drop_n=zero,
        # The rig starts at rest, holding the force its valve ports read: a reference
        # that starts elsewhere starts with a jump from there.
        edge=EdgeShapingState(est_mod.valve_port_force_n(meas, model), zero, zero),
    )


def scheduled_gains(
    e3_pa: jnp.ndarray, de3_pa_per_s: jnp.ndarray, params: ControllerParams
) -> tuple[jnp.ndarray, jnp.ndarray]:
    """k1f, k2f of eq. (36); fixed k1, k2 unless the controller is EFABC."""
    g = params.backstepping
    if params.kind != "efabc":
        return jnp.asarray(g.k1_per_s), jnp.asarray(g.k2_per_s)
    u1, u2 = fuzzy_outputs(e3_pa, de3_pa_per_s, params.fuzzy)
    s = params.schedule
    k1 = soft_bound(g.k1_per_s + u1 * s.delta_k1_per_s, s.k1_min_per_s, s.k1_max_per_s)
    k2 = soft_bound(g.k2_per_s + u2 * s.delta_k2_per_s, s.k2_min_per_s, s.k2_max_per_s)
    return k1, k2


SOFT_BOUND_FRACTION = 0.01
"""Width of :func:`soft_bound`'s knees, as a fraction of the bound interval: the scheduled
gain departs from the hard clip by at most 0.69 x 1 % of the interval (0.41 /s of k1's
1-60 /s, 9.7 /s of k2's 100-1500 /s)."""


def soft_bound(x: jnp.ndarray, lo: jnp.ndarray, hi: jnp.ndarray) -> jnp.ndarray:
    """x kept strictly inside (lo, hi) by two softplus knees of width w = 1 % of hi - lo:

        lo + w softplus((x - lo) / w) - w softplus((x - hi) / w).

    Eq. (36) clips the scheduled gain hard.  A hard clip has zero derivative wherever it is
    active, so a nominal gain or scheduling step that puts the gain beyond a bound on every
    sample gets no gradient at all, and the tuner can never bring it back.  The knees keep a
    derivative sigmoid(-d / w) at a distance d beyond a bound (tiny, but Adam's per-parameter
    normalisation turns a tiny consistent gradient into full steps) and leave the interior
    within exp(-d / w) of x.

    Evaluated as a soft max with lo, then a soft min with hi, not as the sum of the two
    knees: the sum's derivative sigmoid((x - lo) / w) - sigmoid((x - hi) / w) is 1 - 1 = 0
    exactly in float64 once x lies 37 knee widths beyond hi, while the composition's,
    sigmoid((x - lo) / w) sigmoid((hi - y) / w), keeps its tiny value.  The two forms
    differ by at most w exp(-(hi - lo) / w) = w e^-100."""
    w = SOFT_BOUND_FRACTION * (hi - lo)
    above_lo = lo + w * jax.nn.softplus((x - lo) / w)
    return hi - w * jax.nn.softplus((hi - above_lo) / w)


def controller_step(
    state: ControllerState,
    meas: Measurement,
    force_ref_n: jnp.ndarray,
    force_ref_rate_n_per_s: jnp.ndarray,
    params: ControllerParams,
    model: ControllerModel,
) -> tuple[ControllerState, jnp.ndarray, ControllerDiagnostics]:
    """One sample of the controller: measurement and reference in, saturated command out.

    Args:
        state: controller memory.
        meas: this sample's sensor readings.
        force_ref_n, force_ref_rate_n_per_s: desired force F_d and its analytic rate.
        params: controller parameters.
        model: the controller's nominal plant knowledge.

    Returns:
        (new state, command u in mA saturated at +-u_max, diagnostics).
    """
    edge, force_ref_n, force_ref_rate_n_per_s = shape_reference(
        state.edge,
        force_ref_n,
        force_ref_rate_n_per_s,
        jnp.asarray(params.edge_shaping_tau_s),
        model.ts_s,
        state.first_sample,
    )
    meas, measurement_held = _hold_bad_readings(meas, state.last_good)
    raw = meas
    meas = _prefilter(state.prefiltered, raw, params, model.ts_s)
    # Front end: pipeline estimator + ESO, one exactly discretised linear system.
    z, est = est_mod.frontend_step(state.frontend, meas, state.frontend_matrices, model)
    # DC anchor (ControllerParams.dc_anchor_rad_per_s): c_k = c_{k-1} + a (F_vp - F_hat - c);
    # with the anchor off a = 0 and c stays 0, so the force is F_hat to the bit.
    anchor_rate = jnp.asarray(params.dc_anchor_rad_per_s)
    a_anchor = -jnp.expm1(-anchor_rate * model.ts_s)
    anchor = state.anchor_n + a_anchor * (
        est_mod.valve_port_force_n(meas, model) - est.force_n - state.anchor_n
    )
    # Line-drop correction (ControllerParams.line_drop_weight): d_k = d_{k-1} + a (w D - d),
    # D the lines' modelled resistive drop.  Off (w = 0 or corner 0) d stays exactly 0.
    a_drop = -jnp.expm1(-jnp.asarray(params.line_drop_rad_per_s) * model.ts_s)
    drop_target = params.line_drop_weight * bs.line_drop_force_n(
        meas, state.backstepping.x4_hat_m, model
    )
    drop = state.line_drop_n + a_drop * (drop_target - state.line_drop_n)
    est = est._replace(force_n=est.force_n + anchor - drop)
    p_l_hat = est.force_n / model.a1_m2
    v_hat = est.v_hat_m_per_s

    # e3 = P_L_hat - P_Ld with P_Ld = F_d / A1 (eq. 26); its rate by backward difference.
    e3 = p_l_hat - force_ref_n / model.a1_m2
    de3 = jnp.where(state.first_sample, 0.0, (e3 - state.e3_prev_pa) / model.ts_s)
    k1f, k2f = scheduled_gains(e3, de3, params)

    bs_state = state.backstepping
    pi_integral = state.pi_integral_n_s
    if params.kind == "pi":
        pi_integral, u_raw = pi_command(
            state.pi_integral_n_s, force_ref_n - est.force_n, params.pi, model.ts_s, model.u_max_ma
        )
        u = jnp.clip(u_raw, -model.u_max_ma, model.u_max_ma)
        saturated = jnp.abs(u_raw) > model.u_max_ma
        # PI has no spool model of its own; the line-drop correction reads this one.
        bs_state = bs_state._replace(x4_hat_m=bs.spool_model_step(bs_state.x4_hat_m, u, model))
    else:
        out = bs.backstepping_command(
            bs_state,
            meas,
            e3,
            force_ref_rate_n_per_s / model.a1_m2,
            v_hat,
            k1f,
            k2f,
            params.backstepping,
            model,
            state.first_sample,
            params.include_line_volume,
        )
        u_raw = out.u_ma
        u = jnp.clip(u_raw, -model.u_max_ma, model.u_max_ma)
        saturated = jnp.abs(u_raw) > model.u_max_ma
        bs_state = bs.backstepping_update(
            bs_state,
            out,
            e3,
            v_hat,
            u,
            saturated,
            params.backstepping,
            model,
            state.first_sample,
            params.adapt,
        )

    new_state = ControllerState(
        frontend=z,
        pi_integral_n_s=pi_integral,
        backstepping=bs_state,
        e3_prev_pa=e3,
        first_sample=jnp.asarray(False),
        frontend_matrices=state.frontend_matrices,
        last_good=raw,
        prefiltered=meas,
        anchor_n=anchor,
        line_drop_n=drop,
        edge=edge,
    )
    diag = ControllerDiagnostics(
        force_pipeline_n=est.force_n,
        force_valve_port_n=est_mod.valve_port_force_n(meas, model),
        p1c_hat_pa=est.p1c_pa,
        p2c_hat_pa=est.p2c_pa,
        v_hat_m_per_s=v_hat,
        d_hat_m_per_s2=est.d_hat_m_per_s2,
        u_raw_ma=u_raw,
        k1f_per_s=k1f,
        k2f_per_s=k2f,
        theta4_hat=bs_state.theta4_hat,
        theta5_hat=bs_state.theta5_hat,
        saturated=saturated,
        measurement_held=measurement_held,
    )
    return new_state, u, diag

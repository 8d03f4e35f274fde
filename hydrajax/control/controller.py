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
    within exp(-d / w) of x."""
    w = SOFT_BOUND_FRACTION * (hi - lo)
    return lo + w * jax.nn.softplus((x - lo) / w) - w * jax.nn.softplus((x - hi) / w)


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
    est = est._replace(force_n=est.force_n + anchor)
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

"""The numbers the exported C controller is made of, evaluated by the JAX code itself.

Every constant that depends only on the gains and the rig (the DSC filter and spool poles
exp(-Ts/tau), the pre-filter and anchor weights, the f2 floor) is computed here with the
same JAX expressions ``hydrajax.control`` evaluates each sample, so the C code starts from
the same bits.  Only what depends on the state is computed in C: the measurement chain,
the front end's matrix products, f1/f2 with their square roots, the fuzzy memberships
(exp) and the soft bounds (log1p, exp), the adaptive laws.

Depth enters the controller only through the oil its line model assumes, and the oil
enters only the front-end matrices (``estimator.frontend_matrices``: the modal line
matrices and a matrix exponential).  Those are tabulated here at a grid of depths; the C
code interpolates them linearly (docs/deployment.md, *Depth*; the interpolation error
is measured by ``experiments/export_depth_table.py``).
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax.control import estimator as est_mod
from hydrajax.control.backstepping import BacksteppingGains
from hydrajax.control.controller import SOFT_BOUND_FRACTION, ControllerParams, GainSchedule
from hydrajax.control.fuzzy import INPUT_LIMIT, RULES_U1, RULES_U2, FuzzyParams
from hydrajax.control.model import ControllerModel, controller_model
from hydrajax.control.pi import PIGains
from hydrajax.faults import P_ATM_PA
from hydrajax.physics import fluid as fluid_mod

DEFAULT_DEPTHS_M = "0:11000:250"
"""The default depth grid of the front-end table, START:STOP:STEP in m (the step is the
measured choice of ``experiments/export_depth_table.py``)."""

P_MAX_SUPPLY_MULTIPLE = 3.0
"""A port-pressure reading above this multiple of the supply pressure is treated as a sensor
fault (the lines' water hammer at full valve flow, rho c v ~ 5 MPa, stays far below it)."""

# The parameter fields this exporter reproduces.  A field added to the controller's
# parameters (a new term of a control law) makes the export refuse, instead of writing C
# code that silently ignores it.
KNOWN_FIELDS: dict[type, frozenset[str]] = {
    ControllerParams: frozenset(
        {
            "kind",
            "w0_rad_per_s",
            "pi",
            "backstepping",
            "fuzzy",
            "schedule",
            "dc_anchor_rad_per_s",
            "line_drop_weight",
            "line_drop_rad_per_s",
            "edge_shaping_tau_s",
            "prefilter_tau_x_p_s",
            "prefilter_tau_p_s",
            "inflow_model",
            "estimator_lines",
            "include_line_volume",
            "adapt",
        }
    ),
    PIGains: frozenset({"kp_ma_per_n", "ki_ma_per_n_s"}),
    BacksteppingGains: frozenset(
        {
            "k1_per_s",
            "k2_per_s",
            "lambda1",
            "lambda2",
            "tau_s",
            "kappa",
            "gamma",
            "theta4_init",
            "theta4_min",
            "theta4_max",
            "theta5_init",
            "theta5_min",
            "theta5_max",
        }
    ),
    FuzzyParams: frozenset(
        {
            "scale_e3_per_pa",
            "scale_de3_s_per_pa",
            "centres_in",
            "widths_in",
            "centres_u1",
            "centres_u2",
            "firing",
        }
    ),
    GainSchedule: frozenset(
        {
            "delta_k1_per_s",
            "delta_k2_per_s",
            "k1_min_per_s",
            "k1_max_per_s",
            "k2_min_per_s",
            "k2_max_per_s",
        }
    ),
}


class UnknownParameterError(ValueError):
    """The controller has a parameter the exporter does not reproduce."""


def check_known_fields(params: ControllerParams) -> None:
    """Raise :class:`UnknownParameterError` if any parameter block has a field the C code
    does not implement (see ``KNOWN_FIELDS``)."""
    for obj in (params, params.pi, params.backstepping, params.fuzzy, params.schedule):
        names = {f.name for f in dataclasses.fields(obj)}
        extra = names - KNOWN_FIELDS[type(obj)]
        if extra:
            raise UnknownParameterError(
                f"{type(obj).__name__} has field(s) {sorted(extra)} that the C export does "
                "not implement; extend hydrajax/export before exporting"
            )


class ExportTables(NamedTuple):
    """Everything the generated constants header holds (plain NumPy / Python values).

    Attributes:
        kind, firing, adapt, include_line_volume, inflow_model, estimator_lines: static
            configuration.
        scalars: name -> float, the gains, the rig's nominal data and the derived poles.
        fuzzy: name -> array (centres, widths, rule consequent indices).
        depths_m: (N,) depth grid of the front-end table, m.
        phi, gamma_prev, gamma_now: (N, m, m), (N, m, 3), (N, m, 3) front-end matrices.
        line_resistance_pa_s_per_m3: (N,) DC resistance of one line in the assumed oil
            (the line-drop correction).
        p1c_rows, p2c_rows: state indices summed into the estimated chamber pressures.
    """

    kind: str
    firing: str
    adapt: bool
    include_line_volume: bool
    inflow_model: str
    estimator_lines: str
    scalars: dict[str, float]
    fuzzy: dict[str, np.ndarray]
    depths_m: np.ndarray
    phi: np.ndarray
    gamma_prev: np.ndarray
    gamma_now: np.ndarray
    line_resistance_pa_s_per_m3: np.ndarray
    p1c_rows: tuple[int, ...]
    p2c_rows: tuple[int, ...]


def model_at_depth(params: ControllerParams, rig, depth_m: float) -> ControllerModel:
    """The controller's model of ``rig`` (None: the paper's) at ``depth_m``, as the closed
    loop builds it (``closed_loop._prepare``: the rig's nominal data, its oil at the depth)."""
    from hydrajax.rig import Rig

    rig = Rig() if rig is None else rig
    plant = rig.plant_params(jnp.asarray(depth_m))
    return controller_model(plant, float(rig.ts_s), method=params.estimator_lines)


@jax.jit
def _matrices(params: ControllerParams, model: ControllerModel):
    m = est_mod.frontend_matrices(params.w0_rad_per_s, model, params.inflow_model)
    return m.phi, m.gamma_prev, m.gamma_now, m.c_p1c, m.c_p2c


def _edge_decay(tau_s: jnp.ndarray, ts_s: jnp.ndarray) -> jnp.ndarray:
    """controller.shape_reference's a = exp(-Ts / tau), 0 with the shaping off."""
    on = tau_s > 0
    return jnp.where(on, jnp.exp(-ts_s / jnp.where(on, tau_s, 1.0)), 0.0)


@jax.jit
def _derived(params: ControllerParams, model: ControllerModel) -> dict[str, jnp.ndarray]:
    """Parameter-only constants, with the expressions of ``hydrajax.control``."""
    from hydrajax.control.controller import _lowpass_weight

    ts = model.ts_s
    g = params.backstepping
    return {
        "a_dsc": jnp.exp(-ts / g.tau_s),  # backstepping_update: a_f
        "a_spool": jnp.exp(-ts / model.tau_v_s),  # backstepping_update: a_v
        "a_anchor": -jnp.expm1(-jnp.asarray(params.dc_anchor_rad_per_s) * ts),
        "edge_decay": _edge_decay(jnp.asarray(getattr(params, "edge_shaping_tau_s", 0.0)), ts),
        "a_line_drop": -jnp.expm1(-jnp.asarray(getattr(params, "line_drop_rad_per_s", 0.0)) * ts),
        "a_prefilter_x_p": _lowpass_weight(jnp.asarray(params.prefilter_tau_x_p_s), ts),
        "a_prefilter_p": _lowpass_weight(jnp.asarray(params.prefilter_tau_p_s), ts),
        "f2_floor": 0.01 * jnp.sqrt(model.p_supply_pa - model.p_return_pa) / model.v10_m3,
    }


def _line_resistance(model: ControllerModel) -> Any:
    """The model's line resistance; 0 where the controller has no line-drop correction."""
    return getattr(model, "line_resistance_pa_s_per_m3", 0.0)


def _f(x: Any) -> float:
    return float(np.asarray(x, dtype=np.float64))


def export_tables(params: ControllerParams, rig, depths_m: np.ndarray) -> ExportTables:
    """Evaluate every constant of the C controller for ``params`` on ``rig`` (None: the
    paper's) with the front end tabulated at ``depths_m`` (increasing, at least 2)."""
    check_known_fields(params)
    depths = np.asarray(depths_m, dtype=np.float64)
    if depths.ndim != 1 or depths.size < 2 or not np.all(np.diff(depths) > 0):
        raise ValueError("the depth grid needs at least 2 increasing depths")
    phis, gps, gns, res = [], [], [], []
    c1 = c2 = None
    model0 = None
    for d in depths:
        model = model_at_depth(params, rig, float(d))
        model0 = model if model0 is None else model0
        phi, gp, gn, c1, c2 = _matrices(params, model)
        phis.append(np.asarray(phi))
        gps.append(np.asarray(gp))
        gns.append(np.asarray(gn))
        res.append(_f(_line_resistance(model)))
    rows1 = tuple(int(i) for i in np.flatnonzero(np.asarray(c1)))
    rows2 = tuple(int(i) for i in np.flatnonzero(np.asarray(c2)))
    # The readout rows are sums of states with weight 1 (estimator.frontend_matrices).
    if not (
        np.all(np.asarray(c1)[list(rows1)] == 1.0) and np.all(np.asarray(c2)[list(rows2)] == 1.0)
    ):
        raise UnknownParameterError("the front end's pressure readout is no longer a plain sum")
    m = model0
    g, pi, s = params.backstepping, params.pi, params.schedule
    derived = {k: _f(v) for k, v in _derived(params, m).items()}
    p_amb_max = _f(fluid_mod.ambient_pressure_pa(fluid_mod.MAX_DEPTH_M))
    scalars = {
        "ts_s": _f(m.ts_s),
        "a1_m2": _f(m.a1_m2),
        "a2_m2": _f(m.a2_m2),
        "v10_m3": _f(m.v10_m3),
        "v20_m3": _f(m.v20_m3),
        "v_line_m3": _f(m.v_line_m3),
        "k_i_m_per_ma": _f(m.k_i_m_per_ma),
        "k_q": _f(m.k_q),
        "tau_v_s": _f(m.tau_v_s),
        "p_supply_pa": _f(m.p_supply_pa),
        "p_return_pa": _f(m.p_return_pa),
        "dp_transition_pa": _f(m.dp_transition_pa),
        "u_max_ma": _f(m.u_max_ma),
        "kp_ma_per_n": _f(pi.kp_ma_per_n),
        "ki_ma_per_n_s": _f(pi.ki_ma_per_n_s),
        "k1_per_s": _f(g.k1_per_s),
        "k2_per_s": _f(g.k2_per_s),
        "lambda1": _f(g.lambda1),
        "lambda2": _f(g.lambda2),
        "tau_dsc_s": _f(g.tau_s),
        "kappa": _f(g.kappa),
        "gamma": _f(g.gamma),
        "theta4_init": _f(g.theta4_init),
        "theta4_min": _f(g.theta4_min),
        "theta4_max": _f(g.theta4_max),
        "theta5_init": _f(g.theta5_init),
        "theta5_min": _f(g.theta5_min),
        "theta5_max": _f(g.theta5_max),
        "delta_k1_per_s": _f(s.delta_k1_per_s),
        "delta_k2_per_s": _f(s.delta_k2_per_s),
        "k1_min_per_s": _f(s.k1_min_per_s),
        "k1_max_per_s": _f(s.k1_max_per_s),
        "k2_min_per_s": _f(s.k2_min_per_s),
        "k2_max_per_s": _f(s.k2_max_per_s),
        "soft_bound_fraction": float(SOFT_BOUND_FRACTION),
        "scale_e3_per_pa": _f(params.fuzzy.scale_e3_per_pa),
        "scale_de3_s_per_pa": _f(params.fuzzy.scale_de3_s_per_pa),
        "fuzzy_input_limit": float(INPUT_LIMIT),
        "prefilter_tau_x_p_s": _f(params.prefilter_tau_x_p_s),
        "prefilter_tau_p_s": _f(params.prefilter_tau_p_s),
        "dc_anchor_rad_per_s": _f(params.dc_anchor_rad_per_s),
        "line_drop_weight": _f(getattr(params, "line_drop_weight", 0.0)),
        "line_drop_rad_per_s": _f(getattr(params, "line_drop_rad_per_s", 0.0)),
        "edge_shaping_tau_s": _f(getattr(params, "edge_shaping_tau_s", 0.0)),
        # Plausibility window of the readings (docs/deployment.md, *Bad input*): the
        # piston inside the cylinder (both chamber volumes > 0), a port pressure above
        # absolute vacuum at the deepest depth and below a multiple of the supply.
        "x_p_min_m": -_f(m.v10_m3) / _f(m.a1_m2),
        "x_p_max_m": _f(m.v20_m3) / _f(m.a2_m2),
        "p_min_pa": -(P_ATM_PA + p_amb_max),
        "p_max_pa": P_MAX_SUPPLY_MULTIPLE * _f(m.p_supply_pa),
        **derived,
    }
    fp = params.fuzzy
    fuzzy = {
        "centres_in": np.asarray(fp.centres_in, dtype=np.float64),
        "widths_in": np.asarray(fp.widths_in, dtype=np.float64),
        "centres_u1": np.asarray(fp.centres_u1, dtype=np.float64),
        "centres_u2": np.asarray(fp.centres_u2, dtype=np.float64),
        "rules_u1": np.asarray(RULES_U1),
        "rules_u2": np.asarray(RULES_U2),
    }
    return ExportTables(
        kind=params.kind,
        firing=fp.firing,
        adapt=bool(params.adapt),
        include_line_volume=bool(params.include_line_volume),
        inflow_model=params.inflow_model,
        estimator_lines=params.estimator_lines,
        scalars=scalars,
        fuzzy=fuzzy,
        depths_m=depths,
        phi=np.stack(phis),
        gamma_prev=np.stack(gps),
        gamma_now=np.stack(gns),
        line_resistance_pa_s_per_m3=np.asarray(res),
        p1c_rows=rows1,
        p2c_rows=rows2,
    )

"""The controller linearised at an operating point: discrete (A, B, C, D) at its period.

The controller is the discrete system x_{k+1} = f(x_k, w_k), y_k = g(x_k, w_k) of
``controller.controller_step`` with

* x: its memory, every leaf of ``ControllerState`` but the constant matrices and the
  first-sample flag (front-end states, previous readings, PI integral, adaptive
  estimates, DSC filter, spool model, previous e3, held and pre-filtered readings, DC
  anchor, ...; :func:`state_names`);
* w: ``INPUTS`` = (x_p_m, p1s_pa, p2s_pa, force_ref_n, force_ref_rate_n_per_s);
* y: ``OUTPUTS`` = (u_ma, force_pipeline_n, k1f_per_s, k2f_per_s).

The operating point is the rig at rest holding a force (``plant.equilibrium_state``), its
readings held constant, the controller run on them to its own steady state
(:func:`operating_point`); (A, B, C, D) are the exact derivatives (``jax.jacfwd``) of the
next sample there.  States that only store a reading
(the held and pre-filtered readings with the pre-filter off) are kept: their rows of A
are zero and their rows of B select an input, so the system is the controller as it
runs, not a minimal realisation of it.
"""

from __future__ import annotations

import json
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax.control.controller import (
    ControllerParams,
    ControllerState,
    controller_init,
    controller_step,
)
from hydrajax.control.sensors import Measurement

INPUTS = ("x_p_m", "p1s_pa", "p2s_pa", "force_ref_n", "force_ref_rate_n_per_s")
OUTPUTS = ("u_ma", "force_pipeline_n", "k1f_per_s", "k2f_per_s")
_READINGS = ("x_p_m", "p1s_pa", "p2s_pa")


_CONSTANT_FIELDS = ("frontend_matrices", "first_sample")  # not states of the linearisation


def _state_parts(c: ControllerState) -> list[tuple[str, jnp.ndarray]]:
    """(name, leaf) of every state of the controller's memory, in field order: whatever
    ``ControllerState`` holds (a term added to the controller adds its state here)."""
    parts = []
    for field in ControllerState._fields:
        if field in _CONSTANT_FIELDS:
            continue
        value = getattr(c, field)
        if hasattr(value, "_fields"):
            parts += [(f"{field}.{sub}", getattr(value, sub)) for sub in value._fields]
        else:
            parts.append((field, value))
    return parts


def state_names(c: ControllerState) -> tuple[str, ...]:
    """Names (with units) of the controller's states in the order of :func:`pack`."""
    names: list[str] = []
    for name, leaf in _state_parts(c):
        if name == "frontend.z":
            n_modes = (leaf.shape[0] - 3) // 4
            names += ["eso_x1_hat_m", "eso_x2_hat_m_per_s", "eso_d2_hat_m_per_s2"]
            names += [
                f"line_{side}_mode{i + 1}_{what}"
                for side in ("a", "b")
                for i in range(n_modes)
                for what in ("pressure_pa", "flow_m3_per_s")
            ]
        elif name == "frontend.w_prev":
            names += [f"w_prev_{r}" for r in _READINGS]
        else:
            names.append(
                name.split(".")[-1] if name.startswith("backstepping.") else name.replace(".", "_")
            )
    return tuple(names)


def pack(c: ControllerState) -> jnp.ndarray:
    """The controller's memory as one vector (order of :func:`state_names`)."""
    return jnp.concatenate([jnp.ravel(leaf) for _, leaf in _state_parts(c)])


def unpack(x: jnp.ndarray, like: ControllerState) -> ControllerState:
    """Inverse of :func:`pack`, with the constant parts (matrices, first-sample flag) of
    ``like``."""
    i = 0
    values: dict[str, object] = {}
    for name, leaf in _state_parts(like):
        size = int(np.size(leaf))
        piece = x[i : i + size].reshape(jnp.shape(leaf))
        i += size
        field, _, sub = name.partition(".")
        if sub:
            values.setdefault(field, {})[sub] = piece
        else:
            values[field] = piece
    updates = {
        field: getattr(like, field)._replace(**v) if isinstance(v, dict) else v
        for field, v in values.items()
    }
    return like._replace(**updates)


def step_function(params: ControllerParams, model, like: ControllerState):
    """(x, w) -> (x_next, y): one controller sample on packed vectors (not first sample)."""

    def f(x, w):
        c = unpack(x, like)
        meas = Measurement(w[0], w[1], w[2])
        c2, u, diag = controller_step(c, meas, w[3], w[4], params, model)
        y = jnp.stack([u, diag.force_pipeline_n, diag.k1f_per_s, diag.k2f_per_s])
        return pack(c2), y

    return f


class OperatingPoint(NamedTuple):
    state: ControllerState  # before the linearised sample (first_sample False)
    x: np.ndarray
    w: np.ndarray
    y: np.ndarray


@jax.jit
def _settle(params: ControllerParams, model, meas: Measurement, force_n, n: jnp.ndarray):
    """The controller run on constant readings and reference for ``n`` samples."""
    c0 = controller_init(params, model, meas)

    def body(k, c):
        return controller_step(c, meas, force_n, 0.0 * force_n, params, model)[0]

    return jax.lax.fori_loop(0, n, body, c0)


def operating_point(
    params: ControllerParams, rig, depth_m: float, force_n: float, settle_s: float
) -> tuple[OperatingPoint, object]:
    """The rig at rest holding ``force_n`` (``plant.equilibrium_state``: spool at null,
    no flow, P1 + P2 = P_s), its readings held constant and the reference at ``force_n``;
    the controller is run on them for ``settle_s`` to its own steady state.  Returns the
    state before the next sample with that sample's inputs, and the controller model."""
    from hydrajax.export.tables import model_at_depth
    from hydrajax.physics import plant as plant_mod
    from hydrajax.rig import Rig

    r = Rig() if rig is None else rig
    plant = plant_mod.build_plant(r.plant_params(jnp.asarray(depth_m)))
    y = plant_mod.outputs(plant_mod.equilibrium_state(plant, jnp.asarray(force_n)), plant)
    meas = Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)
    model = model_at_depth(params, rig, depth_m)
    n = max(int(round(settle_s / float(r.ts_s))), 1)
    c_last = _settle(params, model, meas, jnp.asarray(float(force_n)), jnp.asarray(n))
    w = jnp.stack([meas.x_p_m, meas.p1s_pa, meas.p2s_pa, jnp.asarray(float(force_n)), 0.0])
    x = pack(c_last)
    _, out = step_function(params, model, c_last)(x, w)
    return OperatingPoint(c_last, np.asarray(x), np.asarray(w), np.asarray(out)), model


class StateSpaceModel(NamedTuple):
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    dt_s: float
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    x_op: np.ndarray
    w_op: np.ndarray
    y_op: np.ndarray


def linearise(
    params: ControllerParams,
    rig=None,
    *,
    depth_m: float = 0.0,
    force_n: float = 0.0,
    settle_s: float = 5.0,
    at: tuple[OperatingPoint, object] | None = None,
) -> StateSpaceModel:
    """(A, B, C, D) of the controller at the operating point of :func:`operating_point`
    (``at``: one already computed, with its model)."""
    op, model = operating_point(params, rig, depth_m, force_n, settle_s) if at is None else at
    f = step_function(params, model, op.state)
    jac = jax.jit(jax.jacfwd(f, argnums=(0, 1)))
    (a, b), (c, d) = jac(jnp.asarray(op.x), jnp.asarray(op.w))
    return StateSpaceModel(
        a=np.asarray(a),
        b=np.asarray(b),
        c=np.asarray(c),
        d=np.asarray(d),
        dt_s=float(model.ts_s),
        states=state_names(op.state),
        inputs=INPUTS,
        outputs=OUTPUTS,
        x_op=op.x,
        w_op=op.w,
        y_op=op.y,
    )


def save_npz(path, ss: StateSpaceModel, provenance: dict | None = None) -> None:
    """Write the model as ``.npz`` (A, B, C, D, dt_s, names, operating point, provenance)."""
    np.savez(
        path,
        A=ss.a,
        B=ss.b,
        C=ss.c,
        D=ss.d,
        dt_s=np.float64(ss.dt_s),
        states=np.array(ss.states),
        inputs=np.array(ss.inputs),
        outputs=np.array(ss.outputs),
        x_op=ss.x_op,
        w_op=ss.w_op,
        y_op=ss.y_op,
        provenance=np.array(json.dumps(provenance or {})),
    )


def to_control(ss: StateSpaceModel):
    """The model as a python-control ``StateSpace`` (needs the optional ``control``
    package: ``pip install hydrajax[analysis]``)."""
    import control

    return control.ss(
        ss.a,
        ss.b,
        ss.c,
        ss.d,
        ss.dt_s,
        inputs=list(ss.inputs),
        outputs=list(ss.outputs),
        states=list(ss.states),
        name="hydrajax_controller",
    )


def load_npz(path) -> StateSpaceModel:
    """Read a model written by :func:`save_npz`."""
    with np.load(path) as data:
        return StateSpaceModel(
            a=data["A"],
            b=data["B"],
            c=data["C"],
            d=data["D"],
            dt_s=float(data["dt_s"]),
            states=tuple(str(s) for s in data["states"]),
            inputs=tuple(str(s) for s in data["inputs"]),
            outputs=tuple(str(s) for s in data["outputs"]),
            x_op=data["x_op"],
            w_op=data["w_op"],
            y_op=data["y_op"],
        )


def load_control(path):
    """A ``.npz`` of ``hydrajax export --format statespace`` as a python-control
    ``StateSpace`` (needs the optional ``control`` package)."""
    return to_control(load_npz(path))

"""The sampled closed loop linearised at an operating point (docs/margins.md).

The loop of ``closed_loop.simulate_closed_loop`` at Ts, with ideal sensors, differentiated
with ``jax.jacfwd`` at a rest point: the rig held at a force F0 (``plant.equilibrium_state``)
and the controller at rest on its readings.

* **Plant**: the period map of ``studies/floor.py`` (``linearise``: the simulator's own RK4
  period, states scaled, the conserved oil-volume mode dropped: at null spool both lines
  are closed, so one combination of the two oil volumes has eigenvalue 1 and no command
  moves it).  The critically lapped spool has a kink at null: ``edge`` picks the supply
  side (what ``jax.jacfwd`` takes at x_v = 0, the slope of a positive spool motion), the
  return side, or their mean (default; the describing function of a small symmetric
  spool motion, the right model of an oscillation that starts to grow).
* **Computation delay** (``SimConfig.command_delay_s`` = m Ts + delta): the period map of
  ``simulate.switched_period_step`` differentiated in the old and the new command, and
  m (+1) queue states for the commands waiting.
* **Controller**: ``controller_step`` differentiated in its memory, the three readings
  (x_p, P_1s, P_2s) and the reference.  States that nothing drives (they keep their rest
  value to first order) and states that nothing reads are dropped (``dropped_states``
  says which).  Among them are EFABC's and EABC's adaptive estimates theta4_hat,
  theta5_hat: their laws are products of e3 with the velocity estimate and with x4d, all
  zero at rest, so to first order the adaptation is frozen at its operating value.  The
  fuzzy scheduler is frozen at its rest gains too: it multiplies k1f(e3, de3) by e3 and
  k2f by e4, both zero at rest, so its slope never enters.  What that leaves out: the
  gain change with amplitude (the scheduler raises k1f, k2f as |e3| and |de3| grow) and the
  slow drift of theta under sustained excitation; the margins hold for small motions
  about the operating point.

Loop breaks (SISO, the other channels closed):

* ``valve_command``: at the plant input u (the servo-valve current, mA);
* ``force_measurement``: the measured valve-port force F_vp = A1 P_1s - A2 P_2s, the
  force the controller's pipeline model starts from.  The break replaces that coordinate
  of the pressure readings and keeps x_p and the orthogonal pressure combination
  A2 P_1s + A1 P_2s (a change dF of the reading moves P_1s, P_2s by the least-norm pair
  that changes F_vp by dF).

Each break's loop transfer L follows the negative-feedback convention of python-control
(the loop closes as 1 / (1 + L)).  Numpy only: python-control is needed for the margins
(``hydrajax.analysis.margins``), not here.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from jax.flatten_util import ravel_pytree

from hydrajax.control.controller import ControllerParams, controller_init, controller_step
from hydrajax.control.model import controller_model
from hydrajax.control.sensors import Measurement
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import PlantParams
from hydrajax.simulate import SimConfig, delay_split, switched_period_step
from hydrajax.studies import floor

BREAKS: tuple[str, ...] = ("valve_command", "force_measurement")
LOOP_INPUTS: tuple[str, ...] = ("force_ref_n", "valve_disturbance_ma", "force_meas_disturbance_n")
LOOP_OUTPUTS: tuple[str, ...] = ("force_n", "command_ma", "force_meas_n")

REST_TOL = 1e-6
"""The operating point must be a fixed point of the nonlinear loop: one controller step at
rest gives |u| below this many mA (a 1e-6 mA command is 6e-12 m of spool)."""

REST_MEMORY_TOL = 1e-9
"""... and moves the controller's memory by less than this times its largest entry (the
pressure states, ~1e7 Pa: rounding leaves ~1e-13 of it; a real imbalance is far more)."""

DRIVEN_TOL = 1e-12
"""A controller state whose Jacobian row of [A - I, B] is below this (relative to the
largest entry of the row's scale) is not driven: it keeps its rest value to first order."""

FROZEN: tuple[str, ...] = ("backstepping.theta4_hat", "backstepping.theta5_hat")
"""The adaptive estimates, held at their operating values (module docstring).  Their laws
are e3 times the velocity estimate and e3 times x4d: at rest both products are rounding
(e3 ~ 1e-6 Pa of 1e7), not zero, so the generic "not driven" test would keep them as
states with eigenvalue 1 and a coupling of rounding size."""


class StateSpace(NamedTuple):
    """x_{k+1} = a x_k + b w_k, z_k = c x_k + d w_k, sampled at ``ts_s``."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    ts_s: float
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]


class LinearLoop(NamedTuple):
    """The linearised closed loop and its loop transfers.

    Attributes:
        closed: inputs ``LOOP_INPUTS`` (the reference r, N; a disturbance added to the
            valve command, mA; one added to the measured force, N), outputs
            ``LOOP_OUTPUTS`` (the load-cell force F, N; the controller's command u, mA;
            the measured valve-port force, N); deviations from the operating point.
        loops: break name -> its SISO loop transfer L (``BREAKS``).
        force_n: the operating force F0, N.
        command_delay_s: the computation delay modelled, s.
        edge: the spool-edge linearisation ("mean", "supply" or "return").
        controller_states: names of the controller states kept.
        dropped_states: names of the controller states dropped, and why.
        rest_residual: (|u| at rest in mA, largest change of the controller's memory over
            one step at rest relative to its largest entry): the operating point's check.
        plant_dropped_singular_values: the conserved plant modes' singular values.
    """

    closed: StateSpace
    loops: dict[str, StateSpace]
    force_n: float
    command_delay_s: float
    edge: str
    controller_states: tuple[str, ...]
    dropped_states: tuple[str, ...]
    rest_residual: tuple[float, float]
    plant_dropped_singular_values: np.ndarray


NOT_MEMORY: tuple[str, ...] = ("frontend_matrices", "first_sample")
"""``ControllerState`` fields that are not sample-to-sample memory: the run-constant
front-end matrices and the first-sample flag (False at an operating point)."""


def _dynamic(c):
    """The controller memory that changes from sample to sample: every ``ControllerState``
    field but ``NOT_MEMORY`` (a field added to the state is linearised too)."""
    return {f: getattr(c, f) for f in c._fields if f not in NOT_MEMORY}


def _with_dynamic(c, dyn):
    return c._replace(**dyn)


def _leaf_names(tree) -> list[str]:
    """One name per scalar of ``ravel_pytree(tree)``, from the tree's paths."""
    names = []
    for path, leaf in jax.tree_util.tree_leaves_with_path(tree):
        base = "".join(
            f".{p.key}" if hasattr(p, "key") else f".{p.name}" if hasattr(p, "name") else str(p)
            for p in path
        ).lstrip(".")
        size = int(np.size(leaf))
        names += [base] if size == 1 else [f"{base}[{i}]" for i in range(size)]
    return names


@jax.jit
def _controller_jacobians(
    ctrl: ControllerParams, plant_params: PlantParams, force_n, ts_s, x4_hat0_m=0.0
):
    """Jacobians of one controller step at rest, and the step's residual there.

    ``x4_hat0_m``: the controller's spool model at rest; its sign picks the metering-edge
    roots of f2 (``backstepping.pressure_coefficients``), the controller's mirror of the
    valve's kink, so the same ``edge`` is taken on both sides of the loop."""
    plant = plant_mod.build_plant(plant_params)
    x0 = plant_mod.equilibrium_state(plant, force_n)
    y0 = plant_mod.outputs(x0, plant)
    model = controller_model(
        plant_params, ts_s, fluid=plant_params.fluid, method=ctrl.estimator_lines
    )
    m0 = Measurement(y0.x_p_m, y0.p1s_pa, y0.p2s_pa)
    c_op = controller_init(ctrl, model, m0)._replace(first_sample=jnp.asarray(False))
    c_op = c_op._replace(backstepping=c_op.backstepping._replace(x4_hat_m=x4_hat0_m))
    z0, unravel = ravel_pytree(_dynamic(c_op))
    w0 = jnp.stack([m0.x_p_m, m0.p1s_pa, m0.p2s_pa, force_n])

    def step(z, w):
        c = _with_dynamic(c_op, unravel(z))
        c1, u, _ = controller_step(c, Measurement(w[0], w[1], w[2]), w[3], 0.0, ctrl, model)
        return ravel_pytree(_dynamic(c1))[0], u

    (az, bz), (cz, dz) = jax.jacfwd(step, argnums=(0, 1))(z0, w0)
    z1, u1 = step(z0, w0)
    return az, bz, cz, dz, z0, z1, u1


def _reduce(a, b, c, d, names):
    """Drop the frozen adaptation, controller states nothing drives, then states nothing
    reads (repeatedly).

    A state whose row of [A - I, B] is zero stays at its rest value: its column acts on a
    zero deviation, so dropping it is exact.  A state no other state and no output reads
    is unobservable: dropping it leaves every transfer unchanged.
    """
    keep = np.array([n not in FROZEN for n in names])
    why = {i: "adaptation frozen" for i in np.flatnonzero(~keep)}
    scale_row = np.maximum(np.max(np.abs(np.hstack([a, b])), axis=1), 1e-300)
    while True:
        changed = False
        for i in np.flatnonzero(keep):
            row = np.concatenate([a[i, keep] - (np.arange(a.shape[0])[keep] == i), b[i]])
            if np.max(np.abs(row)) <= DRIVEN_TOL * max(scale_row[i], 1.0):
                keep[i], why[i], changed = False, "not driven", True
                continue
            others = keep.copy()
            others[i] = False
            col = np.concatenate([a[others, i], c[:, i]])
            if not np.any(col != 0.0):
                keep[i], why[i], changed = False, "read by nothing", True
        if not changed:
            break
    idx = np.flatnonzero(keep)
    dropped = tuple(f"{names[i]} ({why[i]})" for i in sorted(why))
    return a[np.ix_(idx, idx)], b[idx], c[:, idx], d, tuple(names[i] for i in idx), dropped


@jax.jit
def _switched_jacobians(params: PlantParams, force_n, config: SimConfig, x_v0_m, switch_s):
    """(A, B_old, B_new) of the delayed period map at the rest state, spool at ``x_v0_m``."""
    plant = plant_mod.build_plant(params)
    x0 = plant_mod.equilibrium_state(plant, force_n)
    z0, unravel = ravel_pytree(x0)
    cfg = dataclasses.replace(config, checkpoint_period=False)

    def phi(z, u_old, u_new):
        x = switched_period_step(unravel(z), u_old, u_new, switch_s, plant, cfg)
        return ravel_pytree(x)[0]

    z = z0.at[0].set(x_v0_m)
    return jax.jacfwd(phi, argnums=(0, 1, 2))(z, 0.0, 0.0)


def _delayed_plant(lin: floor.LinearPlant, params, force_n, config: SimConfig, edge: str):
    """(A, B, C_sensed, h_force) of the reduced plant with the command queue appended.

    States [zeta, q_1 .. q_n] with q_i = u_{k-i}; the input is the command u_k computed at
    t_k.  Without a delay this is ``lin`` itself.
    """
    d_s = float(config.command_delay_s)
    n = lin.a.shape[0]
    if d_s == 0.0:
        return lin.a, lin.b_per_ma, lin.c, lin.h_n
    m_arr, delta_arr = delay_split(d_s, config.ts_s)
    m, delta = int(m_arr), float(delta_arr)
    # The switch snaps to the substep grid within 1e-6 of a substep, as in the simulation.
    h = float(config.ts_s) / config.n_substeps
    if abs(delta / h - round(delta / h)) < 1e-6:
        delta = round(delta / h) * h
    if delta >= float(config.ts_s) * (1.0 - 1e-12):
        m, delta = m + 1, 0.0
    base = dataclasses.replace(config, command_delay_s=0.0)  # one program for every delay
    sides = {"supply": (0.0,), "return": (-floor.EDGE_PROBE_M,)}
    sides["mean"] = sides["supply"] + sides["return"]
    a_sum, bo_sum, bn_sum = 0.0, 0.0, 0.0
    for x_v0 in sides[edge]:
        a, b_old, b_new = _switched_jacobians(
            params, jnp.asarray(force_n, float), base, x_v0, delta
        )
        a_sum, bo_sum, bn_sum = (
            a_sum + np.asarray(a),
            bo_sum + np.asarray(b_old),
            bn_sum + np.asarray(b_new),
        )
    k = len(sides[edge])
    s = lin.scale
    to_red = lambda v: lin.basis.T @ (np.asarray(v) / k / s)  # noqa: E731
    a_red = lin.basis.T @ ((a_sum / k) * s[None, :] / s[:, None]) @ lin.basis
    b_old, b_new = to_red(bo_sum), to_red(bn_sum)
    n_q = m + 1 if delta > 0.0 or m > 0 else 0
    if delta == 0.0:
        # A whole number of periods: the "old" command holds for no time.
        b_old = np.zeros_like(b_old)
        n_q = m
    size = n + n_q
    a_d = np.zeros((size, size))
    b_d = np.zeros(size)
    a_d[:n, :n] = a_red
    # The queue shifts: q_1 <- u_k, q_{i+1} <- q_i.
    if n_q:
        b_d[n] = 1.0
        for i in range(1, n_q):
            a_d[n + i, n + i - 1] = 1.0
    # The new command u_{k-m} (the input itself when m = 0), the old one u_{k-m-1}.
    if m == 0:
        b_d[:n] += b_new
    else:
        a_d[:n, n + m - 1] += b_new
    if delta > 0.0:
        a_d[:n, n + m] += b_old
    c = np.hstack([lin.c, np.zeros((lin.c.shape[0], n_q))])
    h = np.concatenate([lin.h_n, np.zeros(n_q)])
    return a_d, b_d, c, h


def balance(a, b, c, iterations: int = 40):
    """Diagonal similarity (powers of 2, exact) that equalises the row and column norms
    of ``a`` (Osborne's iteration): the loop mixes Pa, m and mA, and a frequency
    response of the raw matrices loses digits to their 1e-12..1e12 spread."""
    a = np.array(a, float)
    s = np.ones(a.shape[0])
    for _ in range(iterations):
        done = True
        for i in range(a.shape[0]):
            col = np.sum(np.abs(a[:, i])) - abs(a[i, i])
            row = np.sum(np.abs(a[i, :])) - abs(a[i, i])
            if col == 0.0 or row == 0.0:
                continue
            f = 2.0 ** np.round(0.5 * np.log2(row / col))
            if f != 1.0:
                a[:, i] *= f
                a[i, :] /= f
                s[i] *= f
                done = False
        if done:
            break
    return a, b / s[:, None] if b.ndim == 2 else b / s, c * s[None, :]


def _ss(a, b, c, d, ts_s, inputs, outputs) -> StateSpace:
    b2 = np.atleast_2d(np.asarray(b, float).reshape(a.shape[0], -1))
    c2 = np.atleast_2d(np.asarray(c, float).reshape(-1, a.shape[0]))
    ab, bb, cb = balance(a, b2, c2)
    d2 = np.asarray(d, float).reshape(c2.shape[0], b2.shape[1])
    return StateSpace(ab, bb, cb, d2, float(ts_s), tuple(inputs), tuple(outputs))


class ControllerBlocks(NamedTuple):
    """The linearised controller: c+ = ac c + bc y + br r, u = cc c + dc y + dr r, with y
    the readings (x_p, P_1s, P_2s) and r the reference; states named ``kept``."""

    ac: np.ndarray
    bc: np.ndarray
    br: np.ndarray
    cc: np.ndarray
    dc: np.ndarray
    dr: float
    kept: tuple[str, ...]
    dropped: tuple[str, ...]
    rest_residual: tuple[float, float]


def controller_blocks(
    plant_params: PlantParams,
    ctrl: ControllerParams,
    force_n: float = 0.0,
    ts_s: float = 0.01,
    edge: str = "mean",
) -> ControllerBlocks:
    """:class:`ControllerBlocks` at the rest point under ``force_n`` (module docstring).

    Raises:
        ValueError: the rest point is not a fixed point of the controller.
    """
    probes = {"supply": (0.0,), "return": (-floor.EDGE_PROBE_M,)}
    probes["mean"] = probes["supply"] + probes["return"]
    parts = [
        [
            np.asarray(v)
            for v in _controller_jacobians(
                ctrl, plant_params, jnp.asarray(force_n, float), jnp.asarray(ts_s), x4
            )
        ]
        for x4 in probes[edge]
    ]
    az, bz, cz, dz, z0, z1, u1 = (sum(p[i] for p in parts) / len(parts) for i in range(7))
    rel = float(np.max(np.abs(z1 - z0)) / max(np.max(np.abs(z0)), 1.0))
    if abs(float(u1)) > REST_TOL or rel > REST_MEMORY_TOL:
        raise ValueError(
            f"the rest point at {force_n:g} N is not a fixed point of the loop "
            f"(|u| = {abs(float(u1)):.3g} mA, memory moves {rel:.3g} relative)"
        )
    names = _leaf_names(_dynamic_template(z0.size, ctrl, plant_params, ts_s))
    ac, bc_all, cc, dc_all, kept, dropped = _reduce(az, bz, cz[None, :], dz[None, :], names)
    return ControllerBlocks(
        ac=ac,
        bc=bc_all[:, :3],
        br=bc_all[:, 3],
        cc=cc[0],
        dc=dc_all[0, :3],
        dr=float(dc_all[0, 3]),
        kept=kept,
        dropped=dropped,
        rest_residual=(abs(float(u1)), rel),
    )


def linearise_loop(
    plant_params: PlantParams,
    ctrl: ControllerParams,
    force_n: float = 0.0,
    config: SimConfig = SimConfig(),
    edge: str = "mean",
    *,
    plant: floor.LinearPlant | None = None,
    controller: ControllerBlocks | None = None,
) -> LinearLoop:
    """The closed loop at Ts linearised at the rest point under ``force_n``.

    Args:
        plant_params: the rig (the true plant; the controller is built from it, as in
            ``simulate_closed_loop`` without ``controller_plant``).
        ctrl: the controller.
        force_n: the operating force F0, N (the rig at rest there, the reference F0).
        config: Ts, RK4 substeps and the computation delay.
        edge: the spool-edge side (module docstring).
        plant, controller: the delay-free plant (``floor.linearise``) and the controller
            blocks of the same point and edge, when already computed (a scan over delays
            needs only the delayed period map anew).

    Returns:
        :class:`LinearLoop`.

    Raises:
        ValueError: an unknown edge, or a rest point that is not a fixed point of the loop.
    """
    if edge not in floor.EDGES:
        raise ValueError(f"unknown edge {edge!r}; choose one of {floor.EDGES}")
    ts = float(config.ts_s)
    # The delay enters through the switched period map alone; the programs compiled for
    # the plant do not depend on it (it is a static field of SimConfig).
    base = dataclasses.replace(config, command_delay_s=0.0)
    lin = floor.linearise(plant_params, force_n, base, edge) if plant is None else plant
    ap, bp, cy, h = _delayed_plant(lin, plant_params, force_n, config, edge)
    blocks = (
        controller_blocks(plant_params, ctrl, force_n, ts, edge)
        if controller is None
        else controller
    )
    ac, bc, br, cc, dc, dr = blocks.ac, blocks.bc, blocks.br, blocks.cc, blocks.dc, blocks.dr
    kept, dropped = blocks.kept, blocks.dropped
    a1 = float(plant_params.cylinder.a1_m2)
    a2 = float(plant_params.cylinder.a2_m2)
    f_row = np.array([0.0, a1, -a2])  # F_vp = A1 P_1s - A2 P_2s
    g_col = f_row / (a1**2 + a2**2)  # least-norm readings change per N of F_vp

    n_p, n_c = ap.shape[0], ac.shape[0]
    zpc = np.zeros((n_p, n_c))
    # Closed loop: u = cc c + dc y_c + dr r; y_c = cy x + g dF; x+ = ap x + bp (u + du).
    a_cl = np.block([[ap + np.outer(bp, dc @ cy), np.outer(bp, cc)], [bc @ cy, ac]])
    b_cl = np.column_stack(
        [
            np.concatenate([bp * dr, br]),
            np.concatenate([bp, np.zeros(n_c)]),
            np.concatenate([bp * (dc @ g_col), bc @ g_col]),
        ]
    )
    c_cl = np.vstack(
        [
            np.concatenate([h, np.zeros(n_c)]),
            np.concatenate([dc @ cy, cc]),
            np.concatenate([f_row @ cy, np.zeros(n_c)]),
        ]
    )
    d_cl = np.array([[0.0, 0.0, 0.0], [dr, 0.0, dc @ g_col], [0.0, 0.0, 1.0]])
    closed = _ss(a_cl, b_cl, c_cl, d_cl, ts, LOOP_INPUTS, LOOP_OUTPUTS)

    # Valve-command break: v drives the plant, the controller's u comes back; L = -w/v.
    a_u = np.block([[ap, zpc], [bc @ cy, ac]])
    b_u = np.concatenate([bp, np.zeros(n_c)])
    c_u = -np.concatenate([dc @ cy, cc])
    # Force-measurement break: the F_vp coordinate of the readings is v.
    m_mat = (np.eye(3) - np.outer(g_col, f_row)) @ cy
    a_f = np.block([[ap + np.outer(bp, dc @ m_mat), np.outer(bp, cc)], [bc @ m_mat, ac]])
    b_f = np.concatenate([bp * (dc @ g_col), bc @ g_col])
    c_f = -np.concatenate([f_row @ cy, np.zeros(n_c)])
    loops = {
        "valve_command": _ss(a_u, b_u, c_u, 0.0, ts, ("u_in_ma",), ("u_out_ma",)),
        "force_measurement": _ss(a_f, b_f, c_f, 0.0, ts, ("f_in_n",), ("f_out_n",)),
    }
    return LinearLoop(
        closed=closed,
        loops=loops,
        force_n=float(force_n),
        command_delay_s=float(config.command_delay_s),
        edge=edge,
        controller_states=kept,
        dropped_states=dropped,
        rest_residual=blocks.rest_residual,
        plant_dropped_singular_values=lin.dropped_singular_values,
    )


def _dynamic_template(size: int, ctrl, plant_params, ts):
    """The controller's dynamic memory as a tree (for its state names), shapes only."""
    plant = plant_mod.build_plant(plant_params)
    y0 = plant_mod.outputs(plant_mod.equilibrium_state(plant), plant)
    model = controller_model(
        plant_params, ts, fluid=plant_params.fluid, method=ctrl.estimator_lines
    )
    tree = _dynamic(controller_init(ctrl, model, Measurement(y0.x_p_m, y0.p1s_pa, y0.p2s_pa)))
    assert ravel_pytree(tree)[0].size == size
    return tree


def spectral_radius(sys: StateSpace) -> float:
    """Largest |eigenvalue| of ``sys.a`` (< 1: the sampled loop is stable)."""
    return float(np.max(np.abs(np.linalg.eigvals(sys.a))))


def step_response(sys: StateSpace, n_samples: int, step: float = 1.0, input_index: int = 0):
    """(n_samples, outputs) response from rest to a step of ``step`` on one input at k = 0."""
    x = np.zeros(sys.a.shape[0])
    out = np.empty((n_samples, sys.c.shape[0]))
    w = np.zeros(sys.b.shape[1])
    w[input_index] = step
    for k in range(n_samples):
        out[k] = sys.c @ x + sys.d @ w
        x = sys.a @ x + sys.b @ w
    return out

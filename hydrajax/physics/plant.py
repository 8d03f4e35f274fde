"""Valve + two modal lines + cylinder + stiff load, composed into one plant (model.md §6).

Data flow inside ``rhs`` (one evaluation, no algebraic loop because line outputs are states):

    spool x_v --.
    line A modes -> P_1s --> valve flows Q_1s, Q_2s --> line inputs (P_c, +-Q_s)
    line B modes -> P_2s --'                             line outputs -> Q_1c, Q_2c
    chambers (Q_1c, Q_2c, piston velocity) -> P_1c', P_2c';  piston <- A1 P_1c - A2 P_2c

``build_plant`` evaluates everything that depends only on depth and parameters (fluid
properties, line constants, modal matrices including G) once, outside the time loop.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass, static_field
from hydrajax.physics import cylinder as cyl_mod
from hydrajax.physics import line as line_mod
from hydrajax.physics import valve as valve_mod
from hydrajax.physics.cylinder import CylinderParams
from hydrajax.physics.fluid import FluidProps, fluid_at_depth
from hydrajax.physics.line import LineGeometry, ModalLine
from hydrajax.physics.valve import ValveParams

DEFAULT_TRUTH_MODES = 6  # model.md §3: plant lines; n = 6 places the first peak within 1.3 %
DEFAULT_TRUTH_METHOD = "fitted"
"""The truth plant's line method.  ``fitted`` at n = 6 is within 1.2 % of
the exact (Bessel) line in all four eq. (1) entries at 44-298 cSt and passive; the paper's
``jw`` is 20-24 % off in two entries however many modes are used.  Inside the plant the
linearised chain is 0.2-0.3 % from the exact-line chain with ``fitted`` and 14-26 % with
``jw`` (experiments/results/line_chain_response.md).  Same state count, no feedthrough.
The estimator keeps ``jw`` n = 4 (control/model.py).  Stiffness and the Dn range the
sampled rigs reach: experiments/results/fitted_stiffness.md."""


@pytree_dataclass
class PlantParams:
    """Everything that defines one plant instance (one depth, one scenario).

    Attributes:
        fluid: oil properties (from ``fluid_at_depth`` or overridden).
        line: geometry shared by both lines.
        valve: servo-valve data.
        cylinder: cylinder, piston and load data.
        n_modes: modes per line (static: sets array shapes).
        modal_method: modal line method, ``"fitted"`` (default) or ``"jw"`` (static).
    """

    fluid: FluidProps
    line: LineGeometry = LineGeometry()
    valve: ValveParams = ValveParams()
    cylinder: CylinderParams = CylinderParams()
    n_modes: int = static_field(default=DEFAULT_TRUTH_MODES)
    modal_method: str = static_field(default=DEFAULT_TRUTH_METHOD)


def plant_params_at_depth(depth_m, temperature_c=2.0, **kwargs) -> PlantParams:
    """Default rig (Table 2) at a working depth; ``kwargs`` override PlantParams fields."""
    return PlantParams(fluid=fluid_at_depth(depth_m, temperature_c), **kwargs)


def plant_at(depth_m, template: PlantParams, beta_e_scale, temperature_c) -> PlantParams:
    """A rig's plant at ``depth_m``: the template's components with the depth model's oil at
    ``temperature_c``, its bulk modulus times ``beta_e_scale`` (a rig file's
    ``fluid.beta_e_scale``, ``hydrajax.rig``).  Traceable in every argument (pass the
    template through ``jit``/``vmap`` as a pytree)."""
    fluid = fluid_at_depth(depth_m, temperature_c)
    fluid = dataclasses.replace(fluid, beta_e_pa=fluid.beta_e_pa * beta_e_scale)
    return dataclasses.replace(template, fluid=fluid)


@pytree_dataclass
class Plant:
    """A plant ready to integrate: parameters plus the precomputed modal line matrices.

    Both lines have the same geometry and oil, so one eq. (2) matrix set serves both.
    """

    params: PlantParams
    line_eq2: ModalLine


def build_plant(params: PlantParams) -> Plant:
    """Precompute the depth-dependent line matrices (model.md §3, eq. 2 causality)."""
    const = line_mod.line_constants(params.fluid, params.line)
    lines = line_mod.modal_line_eq2(const, params.n_modes, params.modal_method)
    return Plant(params=params, line_eq2=lines)


class PlantState(NamedTuple):
    """Continuous plant state.

    Attributes:
        x_v_m: spool displacement, m.
        x_p_m: piston displacement, m.
        v_p_m_per_s: piston velocity, m/s.
        p1c_pa, p2c_pa: chamber pressures, Pa.
        line_a, line_b: (n, 2) modal states (P_ui in Pa, Q_di in m^3/s) of the two lines.
    """

    x_v_m: jnp.ndarray
    x_p_m: jnp.ndarray
    v_p_m_per_s: jnp.ndarray
    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    line_a: jnp.ndarray
    line_b: jnp.ndarray


class PlantOutputs(NamedTuple):
    """Physical outputs of the plant at one instant (all SI).

    ``p1s_pa``, ``p2s_pa`` and ``x_p_m`` are what the rig's sensors see; ``force_n`` is the
    load cell (validation only); the rest is ground truth for diagnostics.
    """

    x_p_m: jnp.ndarray
    v_p_m_per_s: jnp.ndarray
    p1s_pa: jnp.ndarray
    p2s_pa: jnp.ndarray
    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    force_n: jnp.ndarray
    x_v_m: jnp.ndarray
    q1c_m3_per_s: jnp.ndarray
    q2c_m3_per_s: jnp.ndarray


def _line_outputs(state: PlantState) -> tuple[jnp.ndarray, ...]:
    """Valve-port pressures and chamber-end flows from the modal states (eq. 2 outputs)."""
    p1s, q1c = line_mod.modal_output(state.line_a)
    p2s, minus_q2c = line_mod.modal_output(state.line_b)
    return p1s, q1c, p2s, -minus_q2c  # model.md §3: line B's flow output is -Q_2c


def outputs(state: PlantState, plant: Plant) -> PlantOutputs:
    """Evaluate the plant outputs at ``state``."""
    p1s, q1c, p2s, q2c = _line_outputs(state)
    force = cyl_mod.piston_force_n(state.p1c_pa, state.p2c_pa, plant.params.cylinder)
    return PlantOutputs(
        x_p_m=state.x_p_m,
        v_p_m_per_s=state.v_p_m_per_s,
        p1s_pa=p1s,
        p2s_pa=p2s,
        p1c_pa=state.p1c_pa,
        p2c_pa=state.p2c_pa,
        force_n=force,
        x_v_m=state.x_v_m,
        q1c_m3_per_s=q1c,
        q2c_m3_per_s=q2c,
    )


def rhs(state: PlantState, u_ma: jnp.ndarray, plant: Plant) -> PlantState:
    """Plant vector field: state_dot for valve command ``u_ma`` (mA, already saturated).

    Args:
        state: current plant state.
        u_ma: valve current, mA (scalar).
        plant: built plant.

    Returns:
        The time derivative, as a PlantState.
    """
    p = plant.params
    p1s, q1c, p2s, q2c = _line_outputs(state)
    q1s, q2s = valve_mod.valve_flows(state.x_v_m, p1s, p2s, p.valve)
    # model.md §3 flow signs: line A inputs [P_1c, Q_1s]; line B inputs [P_2c, -Q_2s].
    d_line_a = line_mod.modal_rhs(state.line_a, jnp.stack([state.p1c_pa, q1s]), plant.line_eq2)
    d_line_b = line_mod.modal_rhs(state.line_b, jnp.stack([state.p2c_pa, -q2s]), plant.line_eq2)
    dp1, dp2 = cyl_mod.chamber_pressure_rates(
        state.p1c_pa,
        state.p2c_pa,
        q1c,
        q2c,
        state.x_p_m,
        state.v_p_m_per_s,
        p.fluid.beta_e_pa,
        p.cylinder,
    )
    force = cyl_mod.piston_force_n(state.p1c_pa, state.p2c_pa, p.cylinder)
    acc = cyl_mod.piston_acceleration(force, state.x_p_m, state.v_p_m_per_s, p.cylinder)
    return PlantState(
        x_v_m=valve_mod.spool_rhs(state.x_v_m, u_ma, p.valve),
        x_p_m=state.v_p_m_per_s,
        v_p_m_per_s=acc,
        p1c_pa=dp1,
        p2c_pa=dp2,
        line_a=d_line_a,
        line_b=d_line_b,
    )


def equilibrium_state(plant: Plant, force_n: jnp.ndarray = 0.0) -> PlantState:
    """The rig at rest (model.md §6): static equilibrium at ``force_n`` with P1 + P2 = P_s.

    Equal metering-edge drops (P_s - P1 = P2 - P0 with P0 = 0) give P1 + P2 = P_s; with
    A1 P1 - A2 P2 = F this fixes both pressures.  The piston sits where the spring (and a
    constant external force) balance F; the spool is at null and each line is at its modal
    steady state for its chamber pressure with no flow.
    """
    p = plant.params
    cyl = p.cylinder
    p_sum = p.valve.p_supply_pa + p.valve.p_return_pa
    p1 = (force_n + cyl.a2_m2 * p_sum) / (cyl.a1_m2 + cyl.a2_m2)
    p2 = p_sum - p1
    x_p = (force_n - cyl.f_external_n) / cyl.stiffness_n_per_m
    zero = jnp.zeros_like(p1)
    line_a = line_mod.modal_steady_state(plant.line_eq2, jnp.stack([p1, zero]))
    line_b = line_mod.modal_steady_state(plant.line_eq2, jnp.stack([p2, zero]))
    return PlantState(
        x_v_m=zero,
        x_p_m=x_p + zero,
        v_p_m_per_s=zero,
        p1c_pa=p1,
        p2c_pa=p2,
        line_a=line_a,
        line_b=line_b,
    )


class RhsPoint(NamedTuple):
    """What the Jacobian of ``rhs`` depends on at a state: its five scalar leaves and the
    four line outputs.  The modal states enter ``rhs`` linearly (model.md §3, eq. 2), so the
    (n, 2) line leaves are not needed; the adjoint stores 9 numbers per RK4 stage instead
    of the 5 + 4n of a state and re-sums no modes (``hydrajax.adjoint``)."""

    x_v_m: jnp.ndarray
    x_p_m: jnp.ndarray
    v_p_m_per_s: jnp.ndarray
    p1c_pa: jnp.ndarray
    p2c_pa: jnp.ndarray
    p1s_pa: jnp.ndarray
    q1c_m3_per_s: jnp.ndarray
    p2s_pa: jnp.ndarray
    q2c_m3_per_s: jnp.ndarray


def rhs_point(state: PlantState) -> RhsPoint:
    """The linearisation point of ``rhs`` at ``state`` (see ``RhsPoint``)."""
    p1s, q1c, p2s, q2c = _line_outputs(state)
    return RhsPoint(
        state.x_v_m, state.x_p_m, state.v_p_m_per_s, state.p1c_pa, state.p2c_pa, p1s, q1c, p2s, q2c
    )


def rhs_vjp(
    state: PlantState, u_ma: jnp.ndarray, plant: Plant, state_dot_bar: PlantState
) -> tuple[PlantState, jnp.ndarray]:
    """Transpose of the Jacobian of ``rhs`` in (state, u): the adjoint's right-hand side.

    Given the cotangent of state_dot, returns (state_bar, u_bar); the plant parameters are
    not differentiated.  ``rhs_vjp_at`` of ``rhs_point(state)``; tests/test_adjoint.py
    checks it against ``jax.vjp(rhs)``.
    """
    return rhs_vjp_at(rhs_point(state), u_ma, plant, state_dot_bar)


def rhs_vjp_at(
    point: RhsPoint, u_ma: jnp.ndarray, plant: Plant, state_dot_bar: PlantState
) -> tuple[PlantState, jnp.ndarray]:
    """``rhs_vjp`` from the linearisation point (``rhs_point``) instead of the state.

    Written out by hand through the same data flow as ``rhs`` (``adjoint.py`` explains why).
    The line leaves of state_bar have the shape of ``state_dot_bar``'s.
    """
    p = plant.params
    lam = state_dot_bar
    s = point
    p1s, q1c, p2s, q2c = s.p1s_pa, s.q1c_m3_per_s, s.p2s_pa, s.q2c_m3_per_s
    # The line equations are linear in the valve flows: only the flows' cotangents enter.
    line_a_bar, (p1c_from_a, q1s_bar) = line_mod.modal_rhs_vjp(lam.line_a, plant.line_eq2)
    line_b_bar, (p2c_from_b, minus_q2s_bar) = line_mod.modal_rhs_vjp(lam.line_b, plant.line_eq2)
    x_v_bar, p1s_bar, p2s_bar = valve_mod.valve_flows_vjp(
        s.x_v_m, p1s, p2s, p.valve, q1s_bar, -minus_q2s_bar
    )
    p1c_bar, p2c_bar, q1c_bar, q2c_bar, x_p_bar, v_bar = cyl_mod.chamber_pressure_rates_vjp(
        s.p1c_pa,
        s.p2c_pa,
        q1c,
        q2c,
        s.x_p_m,
        s.v_p_m_per_s,
        p.fluid.beta_e_pa,
        p.cylinder,
        lam.p1c_pa,
        lam.p2c_pa,
    )
    force_bar, x_p_from_acc, v_from_acc = cyl_mod.piston_acceleration_vjp(
        s.x_p_m, s.v_p_m_per_s, p.cylinder, lam.v_p_m_per_s
    )
    valve = p.valve
    # Line outputs are sums over the modes: their cotangents reach every mode (model.md §3:
    # line B's flow output is -Q_2c).
    line_a_bar = line_a_bar + jnp.stack([p1s_bar, q1c_bar])[None]
    line_b_bar = line_b_bar + jnp.stack([p2s_bar, -q2c_bar])[None]
    state_bar = PlantState(
        x_v_m=x_v_bar - lam.x_v_m / valve.tau_v_s,
        x_p_m=x_p_bar + x_p_from_acc,
        v_p_m_per_s=lam.x_p_m + v_bar + v_from_acc,
        p1c_pa=p1c_bar + p1c_from_a + p.cylinder.a1_m2 * force_bar,
        p2c_pa=p2c_bar + p2c_from_b - p.cylinder.a2_m2 * force_bar,
        line_a=line_a_bar,
        line_b=line_b_bar,
    )
    return state_bar, lam.x_v_m * valve.k_i_m_per_ma / valve.tau_v_s

"""What the controller knows about the rig: nominal data and its own line model.

The controller does not see the plant's state or its true oil.  It is built from nominal
Table 2 data and an *assumed* fluid (by default the oil model at the working depth, which a
vehicle knows from its depth sensor).  Everything here is computed once per run, outside
the time loop.
"""

from __future__ import annotations

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass, static_field
from hydrajax.physics import line as line_mod
from hydrajax.physics.fluid import FluidProps
from hydrajax.physics.plant import PlantParams

DEFAULT_ESTIMATOR_MODES = 4  # see estimator.py: n = 2 leaves the fused observer unstable at 0 m
DEFAULT_ESTIMATOR_METHOD = "jw"
"""The estimator's line method: the paper's ``jw`` (kept after measuring ``fitted``).  At 4 modes
``fitted`` is closer to the exact line (3-4 % against 11-27 % in the linearised chain), but on
the realistic rig it changes little under the tuned gains and a retune with it is not better
for every controller (experiments/results/estimator_lines/estimator_lines.md); it is the
``ControllerParams.estimator_lines`` option."""
ESTIMATOR_LINE_METHODS = ("jw", "fitted")  # what ControllerParams.estimator_lines may name


@pytree_dataclass
class ControllerModel:
    """Nominal plant knowledge of the controller (SI), plus its discretised line model.

    Attributes:
        ts_s: sampling period Ts.
        a1_m2, a2_m2, v10_m3, v20_m3: cylinder areas and chamber volumes at x_p = 0.
        v_line_m3: oil volume of one line (pi d^2 l / 4), used by the optional f1/f2 form.
        mass_kg, damping_n_s_per_m, stiffness_n_per_m: load model of the ESO (theta1-3).
        k_q, tau_v_s, k_i_m_per_ma, p_supply_pa, p_return_pa, dp_transition_pa, u_max_ma:
            valve data.
        beta_e_pa: assumed effective bulk modulus (for the inflow-compression estimate).
        z0_pa_s_per_m3: line impedance constant of the assumed oil (unit balancing).
        line_resistance_pa_s_per_m3: laminar DC resistance 128 mu l / (pi d^4) of one line
            in the assumed oil (the line-drop correction of ``ControllerParams``).
        line_a, line_bg: (n, 2, 2) continuous eq. (1) modal matrices A_i and B_i G.
    """

    ts_s: jnp.ndarray
    a1_m2: jnp.ndarray
    a2_m2: jnp.ndarray
    v10_m3: jnp.ndarray
    v20_m3: jnp.ndarray
    v_line_m3: jnp.ndarray
    mass_kg: jnp.ndarray
    damping_n_s_per_m: jnp.ndarray
    stiffness_n_per_m: jnp.ndarray
    k_q: jnp.ndarray
    tau_v_s: jnp.ndarray
    k_i_m_per_ma: jnp.ndarray
    p_supply_pa: jnp.ndarray
    p_return_pa: jnp.ndarray
    dp_transition_pa: jnp.ndarray
    u_max_ma: jnp.ndarray
    beta_e_pa: jnp.ndarray
    z0_pa_s_per_m3: jnp.ndarray
    line_resistance_pa_s_per_m3: jnp.ndarray
    line_a: jnp.ndarray
    line_bg: jnp.ndarray
    n_modes: int = static_field(default=DEFAULT_ESTIMATOR_MODES)


def controller_model(
    plant: PlantParams,
    ts_s: float = 0.01,
    *,
    fluid: FluidProps | None = None,
    n_modes: int = DEFAULT_ESTIMATOR_MODES,
    method: str = DEFAULT_ESTIMATOR_METHOD,
) -> ControllerModel:
    """Build the controller's model from the rig's nominal data.

    Args:
        plant: nominal plant parameters (geometry, valve, load).  Only nominal data are
            read; the truth may differ (pass a different ``fluid`` to model a mismatch).
        ts_s: sampling period, s.
        fluid: oil the controller assumes; default ``plant.fluid``.
        n_modes: estimator modes per line.
        method: modal alpha/beta method of the estimator lines.
    """
    fluid = plant.fluid if fluid is None else fluid
    const = line_mod.line_constants(fluid, plant.line)
    est = line_mod.modal_line_eq1(const, n_modes, method)
    cyl, valve = plant.cylinder, plant.valve
    d = jnp.asarray(plant.line.diameter_m)
    return ControllerModel(
        ts_s=jnp.asarray(ts_s),
        a1_m2=cyl.a1_m2,
        a2_m2=cyl.a2_m2,
        v10_m3=cyl.v10_m3,
        v20_m3=cyl.v20_m3,
        v_line_m3=jnp.pi * d**2 / 4.0 * plant.line.length_m,
        mass_kg=cyl.mass_kg,
        damping_n_s_per_m=cyl.damping_n_s_per_m,
        stiffness_n_per_m=cyl.stiffness_n_per_m,
        k_q=valve.k_q,
        tau_v_s=valve.tau_v_s,
        k_i_m_per_ma=valve.k_i_m_per_ma,
        p_supply_pa=valve.p_supply_pa,
        p_return_pa=valve.p_return_pa,
        dp_transition_pa=valve.dp_transition_pa,
        u_max_ma=valve.u_max_ma,
        beta_e_pa=fluid.beta_e_pa,
        z0_pa_s_per_m3=const.z0_pa_s_per_m3,
        line_resistance_pa_s_per_m3=const.resistance_pa_s_per_m3,
        line_a=est.a,
        line_bg=est.bg,
        n_modes=n_modes,
    )

"""Independent reference: the JAX plant vs a numpy ODE integrated by scipy DOP853.

``tests/reference_plant.py`` re-implements model.md §2-6 from scratch in numpy (its own line
matrices, with scipy's Bessel functions for the `jw` factors) and integrates it with
adaptive DOP853 at rtol 1e-12, restarting at each ZOH command jump.  The reference knows only
the paper's `jw` lines, so this check pins ``modal_method="jw"`` (the truth plant's
default is `fitted`; its cross-check is the linearised plant against exact lines,
tests/test_linear_plant.py).
"""

import numpy as np
import pytest
from reference_plant import simulate_reference

from hydrajax.excitation import standard_command_ma
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.simulate import REFERENCE_SUBSTEPS, SimConfig, simulate_open_loop


# slow: 4,500 and 11,000 m (8 s each, a reference solve per depth); 0 m stays in the default
# suite.
@pytest.mark.parametrize(
    "depth_m",
    [
        0.0,
        pytest.param(4500.0, marks=pytest.mark.slow),
        pytest.param(11000.0, marks=pytest.mark.slow),
    ],
)
def test_jax_plant_matches_scipy_dop853(depth_m):
    params = plant_params_at_depth(depth_m, modal_method="jw")
    u = np.asarray(standard_command_ma(1.0, scale=3.0))  # 1 s, force swings of ~2 kN
    jax_run = simulate_open_loop(params, u, SimConfig(n_substeps=REFERENCE_SUBSTEPS))
    ref = simulate_reference(
        u,
        nu_m2_per_s=float(params.fluid.nu_m2_per_s),
        beta_e_pa=float(params.fluid.beta_e_pa),
        rho_kg_per_m3=float(params.fluid.rho_kg_per_m3),
        n_modes=params.n_modes,
        method=params.modal_method,
    )
    f_jax = np.asarray(jax_run.outputs.force_n)
    assert np.ptp(ref["force_n"]) > 1000.0  # the run really exercises the plant
    # Acceptance: 1e-6 * 4000 N.  RK4 at 160 substeps is ~1e-4 N (substep study) and DOP853
    # at rtol 1e-12 ~1e-6 N, so 4e-3 N leaves margin for both.
    np.testing.assert_allclose(f_jax, ref["force_n"], rtol=0, atol=1e-6 * 4000.0)
    # Valve-port pressures (what the sensors see) to 1e-6 of P_s: they carry the lightly
    # damped line modes, which RK4 resolves less well than the chamber-averaged force.
    np.testing.assert_allclose(jax_run.outputs.p1s_pa, ref["p1s_pa"], rtol=0, atol=15.0)
    np.testing.assert_allclose(jax_run.outputs.p2s_pa, ref["p2s_pa"], rtol=0, atol=15.0)

"""The assembled plant's lines against the exact (Bessel) line, in the whole chain.

``studies.line_chain`` linearises the JAX plant at rest (lines and all) and solves the same
linear chain with the exact eq. (1) line (``exact_transfer_eq1``, itself checked against an
independent Bessel implementation in test_line.py).  The lumped coefficients are shared, so
the difference is the line model alone.  The nonlinear jw plant against an independent scipy
plant is test_reference.py.  Responses are force rate per mA (s H): the force itself
integrates the valve flow.
"""

import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.excitation import standard_command_ma
from hydrajax.physics import plant as plant_mod
from hydrajax.simulate import DEFAULT_SUBSTEPS, SimConfig, simulate_open_loop
from hydrajax.studies import line_chain as lc

# The whole module is slow: linearised plants with 6-mode lines and the exact-line chain, 4000
# frequencies (40 s)
pytestmark = pytest.mark.slow

FREQ_HZ = np.linspace(0.5, 200.0, 4000)  # the band; 0.05 Hz steps resolve the peaks


@pytest.fixture(scope="module", params=[0.0, 11000.0], ids=["0m", "11000m"])
def responses(request):
    depth = request.param
    exact = lc.exact_chain_response(plant_mod.plant_params_at_depth(depth), FREQ_HZ)
    model = {
        method: lc.modal_chain_response(
            plant_mod.plant_params_at_depth(depth, n_modes=6, modal_method=method), FREQ_HZ
        )
        for method in ("fitted", "jw")
    }
    return depth, exact, model


def test_fitted_plant_matches_the_exact_line_chain(responses):
    depth, exact, model = responses
    fit = model["fitted"]
    # Measured 0.30 % (0 m) / 0.22 % (11 km) at n = 6; the lines alone are within
    # 0.45-1.2 % per entry (test_line.py), and the chain weights the entries.
    assert lc.normalised_error(fit, exact) < 0.01, depth
    # Pointwise too (measured <= 0.9 %): the low-frequency plateau is not hidden by the peak.
    assert np.max(np.abs(fit / exact - 1.0)) < 0.02, depth
    # The chain's first resonance within 0.5 % (the peak bound; grid step 0.1 %).
    f_exact = lc.resonance_peaks_hz(FREQ_HZ, exact)[0]
    f_fit = lc.resonance_peaks_hz(FREQ_HZ, fit)[0]
    assert abs(f_fit / f_exact - 1.0) < 0.005, (depth, f_fit, f_exact)


def test_fitted_plant_is_closer_to_the_exact_line_than_jw(responses):
    depth, exact, model = responses
    # Measured: jw 25.7 % (0 m) / 13.8 % (11 km) against fitted 0.3 / 0.2 %.
    assert 10 * lc.normalised_error(model["fitted"], exact) < lc.normalised_error(
        model["jw"], exact
    ), depth


def test_exact_chain_agrees_with_the_modal_chain_as_modes_are_added():
    # An independent check of the exact-chain solve itself: the fitted chain converges to it
    # (n = 2 -> 6 -> 16), so a sign or index slip in either assembly would show as a floor.
    params = plant_mod.plant_params_at_depth(4500.0)
    exact = lc.exact_chain_response(params, FREQ_HZ)
    errs = [
        lc.normalised_error(
            lc.modal_chain_response(
                plant_mod.plant_params_at_depth(4500.0, n_modes=n, modal_method="fitted"), FREQ_HZ
            ),
            exact,
        )
        for n in (2, 6, 16)
    ]
    assert errs[0] > errs[1] > errs[2], errs
    assert errs[2] < 1e-3, errs  # measured 0.05 % at 0 m, 0.02 % at 11 km


@pytest.mark.parametrize("depth_m", [0.0, 11000.0])
def test_fitted_lines_keep_the_default_substeps_accurate(depth_m):
    # The fitted realisation adds a real "friction" block per line (a fast
    # first-order pole at s l/c = -Dn j_{2,1}^2); the plant must stay explicit and the default
    # RK4 substep accurate.  model.md §6 budget: force within 1e-4 x 4000 N of a 4x finer run.
    params = plant_mod.plant_params_at_depth(depth_m, modal_method="fitted")
    u = standard_command_ma(20.0)
    coarse = simulate_open_loop(params, u, SimConfig(n_substeps=DEFAULT_SUBSTEPS))
    fine = simulate_open_loop(params, u, SimConfig(n_substeps=4 * DEFAULT_SUBSTEPS))
    assert float(jnp.max(jnp.abs(coarse.outputs.force_n - fine.outputs.force_n))) < 0.4

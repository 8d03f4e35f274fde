"""Property tests (hypothesis).

* Random valid plant / controller parameters inside their documented ranges give finite
  trajectories and finite gradients over 1 s.
* Random malformed gain YAML never raises anything but the loader's own GainsFileError.

The example counts are small because every closed-loop example is a compiled 1 s run; the
parameters enter as traced values, so all examples share one compilation per test.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydrajax import gains_io
from hydrajax._pytree import replace
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.physics import fluid
from hydrajax.physics.plant import PlantParams
from hydrajax.references import AMPLITUDE_N, make_reference
from hydrajax.tune.params import from_unconstrained, to_unconstrained

HORIZON_S = 1.0
REF = make_reference("sine", HORIZON_S)
EFABC = gains_io.load_preset("baseline", "efabc")
Z0, SPEC = to_unconstrained(EFABC, "efabc")
SETTINGS = settings(
    max_examples=8,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)


def _plant(depth_m, temperature_c, beta_scale, stiffness_scale, supply_pa):
    p = PlantParams(fluid=fluid.fluid_at_depth(depth_m, temperature_c))
    p = replace(p, fluid=replace(p.fluid, beta_e_pa=p.fluid.beta_e_pa * beta_scale))
    p = replace(
        p,
        cylinder=replace(
            p.cylinder, stiffness_n_per_m=p.cylinder.stiffness_n_per_m * stiffness_scale
        ),
    )
    return replace(p, valve=replace(p.valve, p_supply_pa=supply_pa))


@jax.jit
def _loss_and_grad(z, depth_m, temperature_c, beta_scale, stiffness_scale, supply_pa):
    plant = _plant(depth_m, temperature_c, beta_scale, stiffness_scale, supply_pa)

    def loss(z):
        ctrl = from_unconstrained(z, SPEC, EFABC)
        tr = simulate_closed_loop(plant, ctrl, REF)
        return jnp.mean(((tr.force_n - tr.force_ref_n) / AMPLITUDE_N) ** 2), tr

    (value, tr), grad = jax.value_and_grad(loss, has_aux=True)(z)
    return value, grad, tr


@SETTINGS
@given(
    depth_m=st.floats(0.0, fluid.MAX_DEPTH_M),
    temperature_c=st.floats(-2.0, 30.0),  # deep-sea water to a warm test bench
    beta_scale=st.floats(0.7, 1.3),  # +-30 % bulk-modulus uncertainty (air content)
    stiffness_scale=st.floats(0.5, 2.0),  # load stiffness around Table 2's 5e7 N/m
    supply_pa=st.floats(10e6, 21e6),  # rated range of the pump around P_s = 15 MPa
    gain_step=st.lists(st.floats(-0.7, 0.7), min_size=Z0.size, max_size=Z0.size),
)
# slow: hypothesis draws of closed-loop runs and gradients (28 s)
@pytest.mark.slow
def test_random_valid_parameters_give_finite_runs_and_gradients(
    depth_m, temperature_c, beta_scale, stiffness_scale, supply_pa, gain_step
):
    # Every tunable moved by up to a factor e^0.7 ~ 2 from the preset, in the tuner's own
    # coordinates (so centres stay ordered, kappa in (0, 1), everything positive).
    z = Z0 + jnp.asarray(gain_step)
    value, grad, tr = _loss_and_grad(
        z, depth_m, temperature_c, beta_scale, stiffness_scale, supply_pa
    )
    assert np.isfinite(float(value))
    assert np.all(np.isfinite(np.asarray(grad)))
    assert np.all(np.asarray(tr.finite)) and not np.any(np.asarray(tr.diverged))
    assert np.all(np.isfinite(np.asarray(tr.u_ma)))


VALID_TEXT = gains_io.dumps(gains_io.gains_to_dict(EFABC, {"source": "property test"}, {}))
YAML_NOISE = st.sampled_from(
    [
        ":",
        "- ",
        "{",
        "}",
        "[",
        "]",
        "!!python/object:os.system",
        "&a ",
        "*a",
        "\t",
        "\n",
        "nan",
        ".inf",
        "-1e999",
        "'",
        '"',
        "#",
        "? ",
        "|",
        ">",
        "\x00",
        "é",
        "0x1F",
        "~",
    ]
)


@st.composite
def malformed(draw):
    text = VALID_TEXT
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["cut", "delete", "insert", "swap-lines", "random"]))
        n = len(text)
        i = draw(st.integers(0, max(n - 1, 0)))
        if kind == "cut":
            text = text[:i]
        elif kind == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 40)) :]
        elif kind == "insert":
            text = text[:i] + draw(YAML_NOISE) + text[i:]
        elif kind == "swap-lines":
            lines = text.splitlines()
            if len(lines) > 2:
                a, b = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
                lines[a], lines[b] = lines[b], lines[a]
                text = "\n".join(lines)
        else:
            text = draw(st.text(max_size=200))
    return text


@settings(max_examples=300, deadline=None, derandomize=True)
@given(text=malformed())
def test_malformed_gain_yaml_raises_only_the_loaders_error(text):
    try:
        gains_io.loads(text, "fuzz.yaml")
    except gains_io.GainsFileError as e:
        assert "fuzz.yaml" in str(e)  # the message names the file

"""Closed-loop gradients w.r.t. every tunable: finite, and equal to finite differences."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax._pytree import broadcast_batch, replace
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference

PLANTS = jax.vmap(plant_params_at_depth)(jnp.asarray([0.0, 4500.0, 11000.0]))
REF = make_reference("sine", 2.0)


@jax.jit
def loss(ctrl: ControllerParams) -> jnp.ndarray:
    """Normalised ISE of the true force over 2 s, mean over the three depths.

    Through ``simulate_closed_loop_batch``, the path of the tuning loss (and its
    hand-written adjoint); it compiles in 36 s where a ``vmap`` of single runs took 52 s.
    """
    tr = simulate_closed_loop_batch(PLANTS, broadcast_batch(ctrl, 3), broadcast_batch(REF, 3))
    return jnp.mean(((tr.force_n - tr.force_ref_n) / 4000.0) ** 2)


grad_loss = jax.jit(jax.grad(loss))


@pytest.mark.parametrize("kind", CONTROLLER_KINDS)
# slow: a differentiated 1 s closed loop per controller kind (70-190 s each)
@pytest.mark.slow
def test_gradient_finite_for_every_tunable(kind):
    g = grad_loss(ControllerParams(kind=kind))
    leaves, _ = jax.tree_util.tree_flatten_with_path(g)
    for path, leaf in leaves:
        assert np.all(np.isfinite(np.asarray(leaf))), jax.tree_util.keystr(path)


def _set(ctrl, name, value):
    """Replace one scalar tunable, addressed by a short name."""
    if name == "k1":
        return replace(ctrl, backstepping=replace(ctrl.backstepping, k1_per_s=value))
    if name == "lambda2":
        return replace(ctrl, backstepping=replace(ctrl.backstepping, lambda2=value))
    if name == "w0":
        return replace(ctrl, w0_rad_per_s=value)
    if name == "centre":
        c = ctrl.fuzzy.centres_in.at[0, 2].set(value)
        return replace(ctrl, fuzzy=replace(ctrl.fuzzy, centres_in=c))
    raise KeyError(name)


def _get(g, name):
    return {
        "k1": lambda: g.backstepping.k1_per_s,
        "lambda2": lambda: g.backstepping.lambda2,
        "w0": lambda: g.w0_rad_per_s,
        "centre": lambda: g.fuzzy.centres_in[0, 2],
    }[name]()


@pytest.mark.parametrize("name", ["k1", "w0", "centre", "lambda2"])
def test_gradient_matches_central_differences(name):
    base = ControllerParams(kind="efabc")
    x0 = float(_get(base, name) if name != "centre" else base.fuzzy.centres_in[0, 2])
    g = float(_get(grad_loss(base), name))
    # The loss barely depends on w0 (a 1e-5 step moves it by 4e-7 of itself, where the
    # loop's own rounding noise sits), so w0 takes a larger step: truncation at 1e-2 x is
    # measured at 4e-5 relative (it converges from 1e-2 to 1e-3 to the AD value).
    h = (1e-2 if name == "w0" else 1e-5) * abs(x0)
    fd = (float(loss(_set(base, name, x0 + h))) - float(loss(_set(base, name, x0 - h)))) / (2 * h)
    assert np.isfinite(g) and g != 0.0
    # Acceptance rel 1e-4: the central-difference truncation at h = 1e-5 x is ~1e-10 and
    # rounding of the loss ~1e-12 / 1e-5, both below it.
    np.testing.assert_allclose(g, fd, rtol=1e-4)

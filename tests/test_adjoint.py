"""Hand-written discrete RK4 adjoint: the same derivative as JAX's autodiff."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import simulate as sim_mod
from hydrajax._pytree import broadcast_batch, replace
from hydrajax.adjoint import hold_period_adjoint
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.control.controller import ControllerParams
from hydrajax.integrate import hold_period
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.fluid import fluid_at_depth
from hydrajax.physics.plant import PlantParams, plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import SimConfig, batch_last


def _rough_plant(depth_m):
    """Default rig plus friction and leakage, so every term of rhs_vjp is exercised."""
    p = plant_params_at_depth(depth_m)
    cyl = replace(
        p.cylinder,
        f_coulomb_n=30.0,
        b_load_n_s_per_m=40.0,
        c_internal_m3_per_s_pa=1e-13,
        c_external_m3_per_s_pa=3e-14,
    )
    return plant_mod.build_plant(replace(p, cylinder=cyl))


def _perturbed_state(plant, x_v_m, seed):
    """A state off equilibrium: every leaf moved by ~5 %, the spool and piston moving."""
    rng = np.random.default_rng(seed)
    x = plant_mod.equilibrium_state(plant, 1500.0)
    x = jax.tree_util.tree_map(lambda a: a * (1.0 + 0.05 * rng.standard_normal(np.shape(a))), x)
    return x._replace(x_v_m=jnp.asarray(x_v_m), v_p_m_per_s=jnp.asarray(2e-3))


def _columns(tree):
    """Split line leaves into their pressure and flow columns: their scales differ ~1e12."""
    out = []
    for leaf in jax.tree_util.tree_leaves(tree):
        leaf = np.asarray(leaf)
        out += [leaf[:, 0], leaf[:, 1]] if leaf.ndim >= 2 else [leaf]
    return out


def _assert_trees_close(got, want, rtol):
    for g, w in zip(_columns(got), _columns(want), strict=True):
        scale = np.max(np.abs(w))
        np.testing.assert_allclose(g, w, rtol=0, atol=rtol * scale + 1e-300)


@pytest.mark.parametrize(("depth_m", "x_v_m"), [(0.0, 3e-5), (6000.0, -2e-5), (11000.0, 0.0)])
def test_rhs_vjp_equals_autodiff_transpose(depth_m, x_v_m):
    plant = _rough_plant(depth_m)
    x = _perturbed_state(plant, x_v_m, seed=1)
    rng = np.random.default_rng(2)
    ct = jax.tree_util.tree_map(lambda a: jnp.asarray(rng.standard_normal(np.shape(a))), x)
    want = jax.jit(lambda x, ct: jax.vjp(lambda s, u: plant_mod.rhs(s, u, plant), x, 2.0)[1](ct))(
        x, ct
    )
    got = jax.jit(lambda x, ct: plant_mod.rhs_vjp(x, 2.0, plant, ct))(x, ct)
    # Same products in another order: rounding, measured <= 8e-16 of each column's largest
    # entry; 1e-12 leaves room and still fails any wrong or missing term (>= 1e-6).
    _assert_trees_close(got, want, rtol=1e-12)


def _block(depths):
    """A batch-last block of plants and rest states, as the closed loop holds them."""
    plants = jax.vmap(plant_mod.build_plant)(jax.vmap(plant_params_at_depth)(jnp.asarray(depths)))
    x0 = jax.vmap(plant_mod.equilibrium_state)(plants)
    return batch_last(plants), batch_last(x0)


def _three_periods(period, x, u):
    """Three periods with the command changing sign: the spool crosses zero."""
    for k in range(3):
        x = period(x, u * (1.0 - k))
    return x


@pytest.mark.parametrize(("flatten", "store"), [(False, True), (True, False), (True, True)])
# slow: JAX autodiff of a plant period next to the adjoint (50 s cold, 24 s warm)
@pytest.mark.slow
def test_period_adjoint_equals_autodiff(flatten, store):
    plant, x0 = _block([0.0, 5000.0, 11000.0])
    u = jnp.asarray([3.0, -2.0, 0.5])

    # 2 ms periods of 8 substeps: the default 0.25 ms substep (RK4 is stable there).
    def autodiff(x, u):
        return hold_period(plant_mod.rhs, x, u, plant, 0.002, 8, flatten=flatten)

    def adjoint(x, u):
        return hold_period_adjoint(
            plant_mod.rhs,
            plant_mod.rhs_point,
            plant_mod.rhs_vjp_at,
            x,
            u,
            plant,
            0.002,
            8,
            flatten,
            store,
        )

    @jax.jit
    def value_and_pullback(x, u):
        y_ref, vjp_ref = jax.vjp(lambda x, u: _three_periods(autodiff, x, u), x, u)
        y, vjp = jax.vjp(lambda x, u: _three_periods(adjoint, x, u), x, u)
        ct = jax.tree_util.tree_map(lambda a: jnp.ones_like(a) / (jnp.abs(a) + 1.0), y_ref)
        return y, y_ref, vjp(ct), vjp_ref(ct)

    y, y_ref, (x_bar, u_bar), (x_bar_ref, u_bar_ref) = value_and_pullback(x0, u)
    # The forward pass is the same RK4 arithmetic in the same order; compiled in one
    # program XLA may contract a different a*b + c into an FMA: measured 1.5e-14.
    _assert_trees_close(y, y_ref, rtol=1e-12)
    # Both are the exact derivative of the same discrete steps, accumulated in another
    # order: measured 2.3e-15 (state) and 1.7e-14 (input) relative; 1e-11 is loose for
    # rounding and tight for any wrong term.
    _assert_trees_close(x_bar, x_bar_ref, rtol=1e-11)
    np.testing.assert_allclose(u_bar, u_bar_ref, rtol=1e-11)


def _open_loop_loss(adjoint):
    """Mean square force of a short open-loop run, as a function of the bulk modulus."""

    def loss(beta_e_pa):
        p = PlantParams(fluid=fluid_at_depth(4500.0, beta_e_pa=beta_e_pa))
        u = 2.0 * jnp.sin(jnp.arange(12) * 0.5)
        config = SimConfig(ts_s=0.002, n_substeps=8, adjoint=adjoint)  # 0.25 ms substeps
        res = sim_mod.simulate_open_loop(p, u, config)
        return jnp.mean((res.outputs.force_n / 1e3) ** 2)

    return loss


BETA_E_PA = 7.6e8


@pytest.fixture(scope="module")
def beta_gradients():
    """d loss / d beta_e through the discrete adjoint and through autodiff."""
    g_adj = jax.jit(jax.grad(_open_loop_loss("stored")))(BETA_E_PA)
    g_ref = jax.jit(jax.grad(_open_loop_loss("autodiff")))(BETA_E_PA)
    return float(g_adj), float(g_ref)


# slow: its fixture compiles plant-parameter gradients in both modes (63 s)
@pytest.mark.slow
def test_plant_parameter_gradient_falls_back_to_autodiff(beta_gradients):
    """With a plant parameter perturbed the backward pass must cover it too (jax.vjp path)."""
    g_adj, g_ref = beta_gradients
    assert np.isfinite(g_adj) and g_adj != 0.0
    # Same discrete derivative; measured 1.6e-15 relative.
    np.testing.assert_allclose(g_adj, g_ref, rtol=1e-10)


# slow: forward-mode closed loop (62 s)
@pytest.mark.slow
def test_forward_mode_needs_autodiff(beta_gradients):
    """jax.jvp is undefined for the custom VJP; adjoint="autodiff" is the escape hatch."""
    beta = BETA_E_PA
    _, tangent = jax.jit(lambda b: jax.jvp(_open_loop_loss("autodiff"), (b,), (1.0,)))(beta)
    # Forward- and reverse-mode derivative of the same program: measured 3.4e-15.
    np.testing.assert_allclose(tangent, beta_gradients[1], rtol=1e-10)
    with pytest.raises(TypeError):
        jax.jvp(_open_loop_loss("stored"), (beta,), (1.0,))


# slow: JAX's own reverse mode of the closed loop, compiled for the comparison (150 s)
@pytest.mark.slow
def test_closed_loop_gradient_equals_autodiff():
    depths = jnp.asarray([0.0, 4500.0, 11000.0])
    plants = jax.vmap(plant_params_at_depth)(depths)
    ref = broadcast_batch(make_reference("sine", 0.5), 3)

    def loss(w0, k1, adjoint):
        ctrl = ControllerParams(kind="efabc")
        ctrl = replace(ctrl, w0_rad_per_s=w0, backstepping=replace(ctrl.backstepping, k1_per_s=k1))
        config = SimConfig(adjoint=adjoint)
        tr = simulate_closed_loop_batch(plants, broadcast_batch(ctrl, 3), ref, config)
        return jnp.mean(((tr.force_n - tr.force_ref_n) / 4000.0) ** 2)

    args = (jnp.asarray(40.0), jnp.asarray(30.0))
    vg = jax.value_and_grad(loss, argnums=(0, 1))
    val, grad = jax.jit(lambda a, b: vg(a, b, "auto"))(*args)
    val_ref, grad_ref = jax.jit(lambda a, b: vg(a, b, "autodiff"))(*args)
    # The forward values are the same program: identical.
    assert float(val) == float(val_ref)
    # Different backward programs: rounding amplified by the adaptive law over 0.5 s,
    # as between sharded and single-device gradients (README Findings 5); measured
    # 1.1e-10 relative for w0 (a small gradient, -2.8e-9) and 3e-15 for k1 with the jw
    # truth lines, 1.6e-9 for w0 (-4.4e-10, 1e-3 of the k1 component) with fitted ones.
    # 1e-8 keeps a factor 6; a wrong adjoint term is off at 1e-3 or worse.
    np.testing.assert_allclose(np.asarray(grad), np.asarray(grad_ref), rtol=1e-8)


def test_auto_adjoint_stores_within_budget_only():
    one_run = jax.tree_util.tree_map(
        jnp.zeros_like,
        plant_mod.equilibrium_state(plant_mod.build_plant(plant_params_at_depth(0.0))),
    )
    block = jax.tree_util.tree_map(lambda a: jnp.zeros(a.shape + (128,)), one_run)
    block60 = jax.tree_util.tree_map(lambda a: jnp.zeros(a.shape + (60,)), one_run)
    auto = SimConfig()
    # 4 RK4 stages x 9 point numbers x 8 bytes per substep and run, 40 substeps per sample,
    # against the 512 MiB budget:
    assert sim_mod.stores_substeps(auto, 2000, one_run)  # one 20 s run: 23 MB
    assert not sim_mod.stores_substeps(auto, 2000, block)  # 128 x 20 s would be 2.9 GB
    assert sim_mod.stores_substeps(auto, 200, block)  # 128 x 2 s: 295 MB
    assert sim_mod.stores_substeps(auto, 400, block60)  # the main job's 60 runs x 4 s: 276 MB
    assert not sim_mod.stores_substeps(auto, 200, block, copies=2)  # 256 x 2 s: 590 MB
    assert sim_mod.stores_substeps(SimConfig(adjoint="stored"), 2000, block)
    assert not sim_mod.stores_substeps(SimConfig(adjoint="recompute"), 2000, one_run)
    with pytest.raises(ValueError, match="unknown adjoint"):
        SimConfig(adjoint="adjoint-ode")

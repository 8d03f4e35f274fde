"""Fuzzy self-tuner (eqs. 34-36, Table 1)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.control import fuzzy
from hydrajax.control.controller import ControllerParams, scheduled_gains

# Table 1 written out independently of fuzzy.TABLE_1: TABLE[de3][e3] = (u1, u2) terms,
# rows/columns NB, NM, NS, ZO, PS, PM, PB (the printed "MS" row is NS).
TABLE = [
    [
        ("PB", "NB"),
        ("PB", "NB"),
        ("PM", "NM"),
        ("PM", "NM"),
        ("PS", "NS"),
        ("ZO", "NS"),
        ("ZO", "ZO"),
    ],
    [
        ("PB", "NB"),
        ("PB", "NB"),
        ("PM", "NM"),
        ("PM", "NM"),
        ("PS", "NS"),
        ("ZO", "ZO"),
        ("ZO", "ZO"),
    ],
    [
        ("PM", "NM"),
        ("PM", "NM"),
        ("PM", "NS"),
        ("PS", "NS"),
        ("ZO", "ZO"),
        ("NS", "PS"),
        ("NM", "PS"),
    ],
    [
        ("PM", "NM"),
        ("PS", "NS"),
        ("PS", "NS"),
        ("ZO", "ZO"),
        ("NS", "PS"),
        ("NM", "PS"),
        ("NM", "PM"),
    ],
    [
        ("PS", "NS"),
        ("PS", "NS"),
        ("ZO", "ZO"),
        ("NS", "PS"),
        ("NS", "PS"),
        ("NM", "PM"),
        ("NM", "PM"),
    ],
    [
        ("ZO", "ZO"),
        ("ZO", "ZO"),
        ("NS", "PS"),
        ("NM", "PM"),
        ("NM", "PM"),
        ("NM", "PB"),
        ("NB", "PB"),
    ],
    [
        ("ZO", "ZO"),
        ("NS", "ZO"),
        ("NS", "PS"),
        ("NM", "PM"),
        ("NM", "PM"),
        ("NB", "PB"),
        ("NB", "PB"),
    ],
]
TERMS = ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"]


def test_rule_base_equals_table_1():
    for i in range(7):
        for j in range(7):
            u1, u2 = TABLE[i][j]
            assert fuzzy.RULES_U1[i, j] == TERMS.index(u1), (i, j)
            assert fuzzy.RULES_U2[i, j] == TERMS.index(u2), (i, j)


def test_default_memberships_cross_at_one_half():
    fp = fuzzy.default_fuzzy_params()
    mu = fuzzy.memberships(jnp.asarray(-5.0), fp.centres_in[0], fp.widths_in[0])
    # model.md §11 defaults: neighbours (2 apart) cross at 0.5 halfway between centres.
    np.testing.assert_allclose(mu[0], 0.5, rtol=1e-12)
    np.testing.assert_allclose(mu[1], 0.5, rtol=1e-12)


def test_rule_at_a_term_centre_picks_its_consequent():
    fp = fuzzy.default_fuzzy_params(scale_e3_per_pa=1.0, scale_de3_s_per_pa=1.0, firing="min")
    # e3 = PB (6), de3 = NB (-6): Table 1 says ZO/ZO; neighbours fire at 0.5^4 at most,
    # pulling the average by < 0.1 of a term spacing.
    u1, u2 = fuzzy.fuzzy_outputs(jnp.asarray(6.0), jnp.asarray(-6.0), fp)
    assert abs(float(u1)) < 0.5 and abs(float(u2)) < 0.2
    u1, u2 = fuzzy.fuzzy_outputs(jnp.asarray(-6.0), jnp.asarray(-6.0), fp)  # PB/NB
    assert float(u1) > 2.0 and float(u2) < -0.6


@pytest.mark.parametrize("firing", fuzzy.FIRING)
def test_outputs_and_gains_stay_in_their_domains(firing):
    fp = fuzzy.default_fuzzy_params(firing=firing)
    rng = np.random.default_rng(0)
    e3 = rng.normal(0, 3e6, 500)  # far beyond the universe: clipping must hold them
    de3 = rng.normal(0, 1e8, 500)
    u1, u2 = jax.vmap(lambda a, b: fuzzy.fuzzy_outputs(a, b, fp))(e3, de3)
    assert np.all(np.abs(u1) <= 3.0 + 1e-12) and np.all(np.abs(u2) <= 1.0 + 1e-12)
    params = ControllerParams(kind="efabc", fuzzy=fp)
    k1, k2 = jax.vmap(lambda a, b: scheduled_gains(a, b, params))(e3, de3)
    s = params.schedule
    assert np.all((k1 >= s.k1_min_per_s) & (k1 <= s.k1_max_per_s))
    assert np.all((k2 >= s.k2_min_per_s) & (k2 <= s.k2_max_per_s))


def test_product_firing_is_smooth_in_centres_and_scales():
    fp = fuzzy.default_fuzzy_params(firing="product")

    def u1_of(centre3, scale):
        centres = fp.centres_in.at[0, 3].set(centre3)
        p = fuzzy.FuzzyParams(
            scale,
            fp.scale_de3_s_per_pa,
            centres,
            fp.widths_in,
            fp.centres_u1,
            fp.centres_u2,
            "product",
        )
        return fuzzy.fuzzy_outputs(jnp.asarray(3e5), jnp.asarray(-2e6), p)[0]

    x = (0.1, 6e-6)
    g = jax.grad(u1_of, argnums=(0, 1))(*x)
    assert all(np.isfinite(gi) for gi in g)
    for i, h in enumerate((1e-6, 1e-12)):
        xp, xm = list(x), list(x)
        xp[i] += h
        xm[i] -= h
        fd = (u1_of(*xp) - u1_of(*xm)) / (2 * h)
        # Smooth composition of exp and ratios: central difference error ~h^2, rounding 1e-10.
        np.testing.assert_allclose(g[i], fd, rtol=1e-5)


def test_efabc_with_zero_delta_k_is_eabc():
    from hydrajax._pytree import replace

    p = ControllerParams(kind="efabc")
    p = replace(p, schedule=replace(p.schedule, delta_k1_per_s=0.0, delta_k2_per_s=0.0))
    k1, k2 = scheduled_gains(jnp.asarray(1e6), jnp.asarray(-3e7), p)
    # The smooth bounds leave an interior gain within w exp(-d / w) of itself (d: distance
    # to the nearer bound, w = 1 % of the interval): k1 = 10 in [1, 60] moves by
    # 0.59 exp(-9 / 0.59) = 1.4e-7 /s, k2 = 400 in [100, 1500] by 14 exp(-300 / 14) < 1e-8.
    np.testing.assert_allclose(float(k1), float(p.backstepping.k1_per_s), atol=2e-7)
    np.testing.assert_allclose(float(k2), float(p.backstepping.k2_per_s), atol=1e-8)


def test_soft_bound_stays_inside_and_keeps_a_gradient():
    from hydrajax.control.controller import SOFT_BOUND_FRACTION, soft_bound

    lo, hi = 100.0, 1500.0
    w = SOFT_BOUND_FRACTION * (hi - lo)
    x = jnp.linspace(-5000.0, 8000.0, 2001)
    y = soft_bound(x, lo, hi)
    # Inside the bounds: strictly in exact arithmetic; far beyond a knee the two softplus
    # terms cancel to the bound with the rounding of |x| <= 8000 (ulp 1e-12), so 1e-9 of
    # slack.  Never further than w ln 2 (the knee's value at the bound) from the hard clip.
    assert bool(jnp.all((y >= lo - 1e-9) & (y <= hi + 1e-9)))
    assert float(jnp.max(jnp.abs(y - jnp.clip(x, lo, hi)))) <= w * np.log(2.0) + 1e-9
    # The derivative is sigmoid(-d / w) beyond a bound: nonzero where a hard clip has 0.
    g = jax.grad(lambda v: soft_bound(v, lo, hi))(jnp.asarray(lo - 3 * w))
    np.testing.assert_allclose(float(g), 1.0 / (1.0 + np.exp(3.0)), rtol=1e-12)

"""Specifications and the verification statistics (model.md §14, §16)."""

import math

import numpy as np
import pytest
from scipy import special, stats

from hydrajax import specs as sp


def test_defaults_are_the_issue_specs():
    s = sp.Specs()
    assert (s.overshoot_pct, s.settling_time_s, s.sine_max_error_n) == (5.0, 0.3, 60.0)
    assert s.command_rms_ma is None and s.active == sp.SPEC_NAMES[:3]
    assert sp.specs_from_dict(sp.specs_to_dict(s)) == s
    assert sp.specs_from_dict({"command_rms_ma": 2.0, "sine_max_error_n": None}).active == (
        "overshoot_pct",
        "settling_time_s",
        "command_rms_ma",
    )


@pytest.mark.parametrize(
    ("block", "match"),
    [
        ({"overshot_pct": 5.0}, r"specs\.overshot_pct: unknown key \(did you mean 'overshoot_pct'"),
        ({"overshoot_pct": "5 %"}, r"specs\.overshoot_pct: expected a number"),
        ({"overshoot_pct": True}, r"specs\.overshoot_pct: expected a number"),
        ({"settling_time_s": float("nan")}, r"specs\.settling_time_s: expected a finite"),
        ({"settling_time_s": 0.0}, r"specs\.settling_time_s: 0\.0 is out of range: must be > 0"),
        ({"overshoot_pct": -1.0}, r"specs\.overshoot_pct: -1\.0 is out of range: must be >= 0"),
        ("all", r"specs: expected a mapping"),
    ],
)
def test_spec_block_errors_name_the_key(block, match):
    with pytest.raises(sp.SpecError, match=match):
        sp.specs_from_dict(block)


def test_margins_are_limit_minus_value_and_failures_are_minus_inf():
    s = sp.Specs(command_rms_ma=2.0)
    ok = {
        "overshoot_pct": 3.0,
        "settling_s": 0.2,
        "M_e_n": 70.0,
        "u_rms_ma": 1.5,
        "diverged": False,
        "never_settled": False,
    }
    m = sp.spec_margins(ok, s)
    # Differences of doubles: exact to rounding of the limit's magnitude.
    np.testing.assert_allclose(
        [m[n] for n in sp.SPEC_NAMES], [2.0, 0.1, -10.0, 0.5], rtol=0, atol=1e-12
    )
    # A phase that never settles (t_s = inf): that spec fails, the others are still read.
    late = sp.spec_margins({**ok, "settling_s": math.inf}, s)
    assert late["settling_time_s"] == -math.inf and late["overshoot_pct"] == 2.0
    # A run that never settles (or oscillates) or diverged violates every spec.
    for bad in ({"never_settled": True}, {"diverged": True}):
        assert all(v == -math.inf for v in sp.spec_margins({**ok, **bad}, s).values())


@pytest.mark.parametrize(("k", "n"), [(0, 299), (0, 10), (1, 299), (3, 100), (10, 473), (5, 5000)])
@pytest.mark.parametrize("beta", [0.05, 1e-3])
def test_violation_bound_is_the_exact_binomial_tail(k, n, beta):
    eps = sp.violation_bound(k, n, beta)
    # The tail at the bound is beta (bisection to one ulp of eps: the tail's relative
    # change over one ulp is ~ n ulp ~ 1e-12), and just below the bound it exceeds beta.
    np.testing.assert_allclose(stats.binom.cdf(k, n, eps), beta, rtol=1e-9)
    assert stats.binom.cdf(k, n, eps) <= beta * (1 + 1e-12)
    assert stats.binom.cdf(k, n, eps * (1 - 1e-6)) > beta
    # = the one-sided Clopper-Pearson upper limit, the Beta(k + 1, n - k) quantile.
    np.testing.assert_allclose(eps, special.betaincinv(k + 1, n - k, 1 - beta), rtol=1e-9)
    # Log-space sum: lgamma(n + 1) ~ n ln n = 4e4 at n = 5000 carries ~4e-12 absolute
    # rounding, the same relative error in the tail.
    np.testing.assert_allclose(sp.binomial_cdf(k, n, eps), stats.binom.cdf(k, n, eps), rtol=1e-10)


def test_zero_violations_closed_form_and_scenario_counts():
    assert sp.scenarios_needed(0.01, 0.05) == 299  # model.md §16
    # k = 0: (1 - eps)^n = beta, eps = 1 - beta^(1/n); 299 runs show < 1 %.
    np.testing.assert_allclose(sp.violation_bound(0, 299, 0.05), 1 - 0.05 ** (1 / 299), rtol=1e-12)
    assert sp.violation_bound(0, 299, 0.05) < 0.01 < sp.violation_bound(0, 298, 0.05)
    for k in (1, 2, 5):
        n = sp.scenarios_needed(0.01, 0.05, k)
        assert sp.violation_bound(k, n, 0.05) <= 0.01 < sp.violation_bound(k, n - 1, 0.05)
    assert sp.violation_bound(7, 7, 0.05) == 1.0  # all violate: nothing can be claimed


@pytest.mark.parametrize(
    "call",
    [
        lambda: sp.violation_bound(0, 0, 0.05),
        lambda: sp.violation_bound(4, 3, 0.05),
        lambda: sp.violation_bound(0, 10, 1.0),
        lambda: sp.scenarios_needed(0.0, 0.05),
        lambda: sp.scenarios_needed(0.01, 1.5),
    ],
)
def test_bad_statistics_arguments_are_rejected(call):
    with pytest.raises(ValueError):
        call()

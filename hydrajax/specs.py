"""Specifications an engineer signs off, and the statistics that verify them (model.md §14, §16).

A :class:`Specs` states limits on the whole-run indices (``hydrajax.metrics``) of the test
runs: the overshoot and settling time of every edge of the stepped references (square and
staircase, both directions; the worst edge counts), the sine's maximum error, optionally
the RMS valve command.  :func:`spec_margins` gives each spec's margin (limit - value, in
the spec's unit; positive = met).  A run that diverged has no indices (every one inf,
``metrics.indices``), so all its margins are -inf; a scenario with a run that never
settles (a phase that does not hold the band, or an oscillation or sustained saturation
named by the health verdict) violates every spec: its other indices describe a loop that
is not in control.

Verification is Monte-Carlo on independent scenarios (model.md §16): with k violations in N,
the violation probability is below ``violation_bound(k, N, beta)`` with confidence
1 - beta (the exact binomial tail, i.e. the one-sided Clopper-Pearson bound); with k = 0
that needs ``scenarios_needed(eps, beta)`` = ceil(ln(1/beta) / ln(1/(1 - eps))) runs,
299 for eps = 1 %, beta = 5 %.  Plain Python (``math``): no scipy at run time.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from hydrajax import schema


class SpecError(schema.SchemaError):
    """An invalid specification; the message names the key (``specs.overshoot_pct``)."""


@dataclasses.dataclass(frozen=True)
class Specs:
    """Limits on the test runs' whole-run indices; None switches a spec off.

    Attributes:
        overshoot_pct: every edge of the square and the staircase: the peak beyond the new
            level <= this, % of the step.
        settling_time_s: every edge: t_s into 5 % of the step, the band then held <= this, s.
        sine_max_error_n: sine: M_e = max |F - r| over the run <= this, N.
        command_rms_ma: RMS valve command of each run <= this, mA (default off).
    """

    overshoot_pct: float | None = 5.0  # model.md §14: square overshoot 5 %
    settling_time_s: float | None = 0.3  # model.md §14: t_s 0.3 s into the 5 % band of §13
    sine_max_error_n: float | None = 60.0  # model.md §14: sine M_e 60 N
    command_rms_ma: float | None = None  # model.md §14: optional, off by default

    def __post_init__(self):
        for name in SPEC_NAMES:
            object.__setattr__(self, name, _limit(getattr(self, name), name))

    @property
    def active(self) -> tuple[str, ...]:
        """The names of the specs that are on, in ``SPEC_NAMES`` order."""
        return tuple(n for n in SPEC_NAMES if getattr(self, n) is not None)


SPEC_NAMES: tuple[str, ...] = (
    "overshoot_pct",
    "settling_time_s",
    "sine_max_error_n",
    "command_rms_ma",
)

SPEC_INDEX: dict[str, str] = {
    "overshoot_pct": "overshoot_pct",
    "settling_time_s": "settling_s",
    "sine_max_error_n": "M_e_n",
    "command_rms_ma": "u_rms_ma",
}
"""The index each spec limits (``metrics.indices`` keys; ``u_rms_ma``: the RMS command)."""

SPEC_REFERENCE: dict[str, tuple[str, ...]] = {
    "overshoot_pct": ("square", "staircase"),
    "settling_time_s": ("square", "staircase"),
    "sine_max_error_n": ("sine",),
    "command_rms_ma": ("square", "staircase", "sine"),
}
"""The runs each spec is judged on (the worst of them counts)."""

VERIFY_REFERENCES: tuple[str, ...] = ("square", "staircase", "sine")
"""The test runs of every scenario."""

SPEC_UNITS: dict[str, str] = {
    "overshoot_pct": "%",
    "settling_time_s": "s",
    "sine_max_error_n": "N",
    "command_rms_ma": "mA",
}

DEFINITIONS: dict[str, str] = {
    "overshoot_pct": "every edge of the square and the staircase, both directions: peak beyond "
    "the new level <= limit, % of the step size",
    "settling_time_s": "every edge: time until |F - r| <= 5 % of the step for the rest of the "
    "phase (held >= 1 s) <= limit, s",
    "sine_max_error_n": "sine: M_e = max |F - r| over the run <= limit, N",
    "command_rms_ma": "RMS valve command of each run (square, staircase, sine) <= limit, mA",
    "never_settled": "always judged: a run with a phase that does not hold the band, or an "
    "oscillation, spectral peak or sustained saturation, violates every spec",
}


def _limit(value: Any, key: str, where: str = "") -> float | None:
    """A spec limit: None (off) or a finite number > 0 (>= 0 for the overshoot)."""
    if value is None:
        return None
    path = schema.join(where, key)
    x = schema.number(value, path, error=SpecError)
    if key == "overshoot_pct":
        if x < 0.0:
            raise SpecError(f"{x!r} is out of range: must be >= 0", path)
    elif not x > 0.0:
        raise SpecError(f"{x!r} is out of range: must be > 0", path)
    return x


def specs_from_dict(d: Any, where: str = "specs") -> Specs:
    """Specs from a YAML ``specs:`` block (missing keys keep the defaults; null = off).

    Raises:
        SpecError: unknown key (with a did-you-mean hint), wrong type, non-finite or
            out-of-range limit; the message names the key (``specs.overshoot_pct: ...``).
    """
    d = {} if d is None else schema.mapping(d, where, error=SpecError)
    schema.check_keys(d, where, (), SPEC_NAMES, error=SpecError)
    return dataclasses.replace(Specs(), **{k: _limit(v, k, where) for k, v in d.items()})


def specs_to_dict(s: Specs) -> dict[str, float | None]:
    """Plain data, the inverse of :func:`specs_from_dict`."""
    return {name: getattr(s, name) for name in SPEC_NAMES}


def spec_margins(values: Mapping[str, Any], specs: Specs = Specs()) -> dict[str, float]:
    """Margin of each active spec: limit - value in the spec's unit (positive = met).

    Args:
        values: one scenario's indices, each the worst over the runs its spec judges:
            ``overshoot_pct`` and ``settling_s`` of the stepped runs, ``M_e_n`` of the sine
            run, ``u_rms_ma`` (if the command spec is on); optionally ``diverged`` (a run
            diverged) and ``never_settled`` (a run never settled).  Indices of diverged
            runs are inf already (``metrics.indices``).
        specs: the limits.

    Returns:
        {spec name: margin}; -inf for every spec where a run diverged or never settled,
        or where the index is inf (a phase that never settles).
    """
    failed = bool(values.get("diverged", False)) or bool(values.get("never_settled", False))
    out = {}
    for name in specs.active:
        value = float(values[SPEC_INDEX[name]])
        margin = getattr(specs, name) - value
        if failed or math.isnan(margin) or math.isinf(value):
            margin = -math.inf
        out[name] = margin
    return out


# --------------------------------------------------------------------------------------
# Verification statistics
# --------------------------------------------------------------------------------------


def _check_probability(x: float, name: str) -> float:
    x = float(x)
    if not 0.0 < x < 1.0:
        raise ValueError(f"{name} must lie in (0, 1), got {x!r}")
    return x


def _check_counts(k: int, n: int) -> None:
    for name, v in (("k", k), ("n", n)):
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"{name} must be an integer, got {v!r}")
    if n < 1 or not 0 <= k <= n:
        raise ValueError(f"need n >= 1 and 0 <= k <= n, got k = {k}, n = {n}")


def binomial_cdf(k: int, n: int, eps: float) -> float:
    """P(X <= k) for X ~ Binomial(n, eps): sum_{i<=k} C(n, i) eps^i (1 - eps)^(n - i).

    Summed in log space (``lgamma``, log-sum-exp), so it stays exact to rounding for the
    tiny tails a verification needs (n in the thousands, eps ~ 1e-3).
    """
    _check_counts(k, n)
    if eps <= 0.0:
        return 1.0
    if eps >= 1.0:
        return 1.0 if k >= n else 0.0
    log_e, log_1e = math.log(eps), math.log1p(-eps)
    log_n = math.lgamma(n + 1)
    terms = [
        log_n - math.lgamma(i + 1) - math.lgamma(n - i + 1) + i * log_e + (n - i) * log_1e
        for i in range(k + 1)
    ]
    top = max(terms)
    return min(1.0, math.exp(top) * math.fsum(math.exp(t - top) for t in terms))


def violation_bound(k: int, n: int, beta: float) -> float:
    """Smallest eps with P(Binomial(n, eps) <= k) <= beta (one-sided Clopper-Pearson).

    With k violations in n independent scenarios, the violation probability is below this
    eps with confidence 1 - beta.  The tail is decreasing in eps; bisection in float64
    until the bracket is one ulp wide, and the upper end is returned (so the tail at the
    returned eps is <= beta: the bound errs on the safe side).

    Args:
        k: violations observed (0 <= k <= n).
        n: scenarios run (>= 1).
        beta: 1 - confidence, in (0, 1).

    Returns:
        eps in (0, 1]; 1.0 when k = n (nothing can be claimed).
    """
    _check_counts(k, n)
    beta = _check_probability(beta, "beta")
    if k == n:
        return 1.0
    lo, hi = 0.0, 1.0
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            return hi
        if binomial_cdf(k, n, mid) <= beta:
            hi = mid
        else:
            lo = mid


def scenarios_needed(eps: float, beta: float, k: int = 0) -> int:
    """Fewest independent scenarios that can show a violation probability below ``eps``
    with confidence 1 - ``beta`` when at most ``k`` of them violate.

    k = 0: ceil(ln(1/beta) / ln(1/(1 - eps))) (model.md §16; 299 for 1 % at 95 %); k > 0: the
    smallest n with ``violation_bound(k, n, beta) <= eps`` (search from the k = 0 count).
    """
    eps = _check_probability(eps, "eps")
    beta = _check_probability(beta, "beta")
    if isinstance(k, bool) or not isinstance(k, int) or k < 0:
        raise ValueError(f"k must be an integer >= 0, got {k!r}")
    n = math.ceil(math.log(1.0 / beta) / -math.log1p(-eps))
    if k == 0:
        return n
    # More violations need more scenarios: n - 1 fails even for k = 0.  Double to
    # bracket, then bisect on the integers (the bound falls with n).
    lo, hi = n - 1, max(n, k + 1)
    while violation_bound(k, hi, beta) > eps:
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if violation_bound(k, mid, beta) <= eps:
            hi = mid
        else:
            lo = mid
    return hi

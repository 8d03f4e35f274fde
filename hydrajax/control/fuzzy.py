"""Fuzzy self-tuner of the backstepping gains (eqs. 34-36, Table 1).

Inputs e3 and de3/dt are scaled by tunable factors and clipped to the universe [-6, 6];
each has 7 Gaussian terms NB..PB (eq. 34).  The 49 rules of Table 1 map each pair of terms
to consequent terms of u1 (in [-3, 3]) and u2 (in [-1, 1]); the output is the weighted
average of the consequent centres (eq. 35).  Firing strength: ``min`` (paper) or
``product`` (smooth everywhere, better for gradient tuning).
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

from hydrajax._pytree import pytree_dataclass, static_field

TERMS: tuple[str, ...] = ("NB", "NM", "NS", "ZO", "PS", "PM", "PB")
FIRING: tuple[str, ...] = ("min", "product")
INPUT_LIMIT = 6.0  # input universe [-6, 6]
U1_LIMIT = 3.0  # output universe of u1: [-3, 3]
U2_LIMIT = 1.0  # output universe of u2: [-1, 1]

# Table 1, rows de3/dt = NB..PB (the printed "MS" row is NS), columns e3 = NB..PB (the
# first column header is NB).  Entry "a/b": u1 = a, u2 = b.
TABLE_1: tuple[str, ...] = (
    "PB/NB PB/NB PM/NM PM/NM PS/NS ZO/NS ZO/ZO",
    "PB/NB PB/NB PM/NM PM/NM PS/NS ZO/ZO ZO/ZO",
    "PM/NM PM/NM PM/NS PS/NS ZO/ZO NS/PS NM/PS",
    "PM/NM PS/NS PS/NS ZO/ZO NS/PS NM/PS NM/PM",
    "PS/NS PS/NS ZO/ZO NS/PS NS/PS NM/PM NM/PM",
    "ZO/ZO ZO/ZO NS/PS NM/PM NM/PM NM/PB NB/PB",
    "ZO/ZO NS/ZO NS/PS NM/PM NM/PM NB/PB NB/PB",
)


def _rule_indices() -> tuple[np.ndarray, np.ndarray]:
    """Consequent term indices (7, 7) of u1 and u2, indexed [de3 term, e3 term]."""
    u1 = np.zeros((7, 7), dtype=np.int32)
    u2 = np.zeros((7, 7), dtype=np.int32)
    for i, row in enumerate(TABLE_1):
        for j, entry in enumerate(row.split()):
            a, b = entry.split("/")
            u1[i, j], u2[i, j] = TERMS.index(a), TERMS.index(b)
    return u1, u2


RULES_U1, RULES_U2 = _rule_indices()
# (7, 7, 7) one-hot: ONE_HOT_U1[i, j, k] = 1 where rule (i, j) has u1 term k.
ONE_HOT_U1, ONE_HOT_U2 = np.eye(7)[RULES_U1], np.eye(7)[RULES_U2]


def _rule_centres(centres: jnp.ndarray, one_hot: np.ndarray) -> jnp.ndarray:
    """(7, 7) consequent centre of every rule, ``centres[RULES]``, as a multiply-sum.

    Indexing would do the same forwards, but its reverse mode is a scatter-add, and a
    loop holding a scatter cannot be compiled as one function by XLA:CPU
    (``hydrajax.xla_flags``): this runs once per sample in the transposed time loop.
    """
    return jnp.sum(jnp.asarray(one_hot, centres.dtype) * centres[None, None, :], axis=-1)


_CROSS_HALF_SIGMA = 1.0 / np.sqrt(2.0 * np.log(2.0))  # neighbours 2 apart cross at 0.5


@pytree_dataclass
class FuzzyParams:
    """Tunable fuzzy self-tuner.

    Attributes:
        scale_e3_per_pa: input scale factor of e3 (maps Pa to the universe [-6, 6]).
        scale_de3_s_per_pa: input scale factor of de3/dt.
        centres_in: (2, 7) ordered centres of the e3 and de3 terms.
        widths_in: (2, 7) Gaussian widths sigma > 0.
        centres_u1: (7,) ordered consequent centres of u1 within [-3, 3].
        centres_u2: (7,) ordered consequent centres of u2 within [-1, 1].
        firing: "min" (paper) or "product" (static).
    """

    scale_e3_per_pa: jnp.ndarray
    scale_de3_s_per_pa: jnp.ndarray
    centres_in: jnp.ndarray
    widths_in: jnp.ndarray
    centres_u1: jnp.ndarray
    centres_u2: jnp.ndarray
    firing: str = static_field(default="product")


def default_fuzzy_params(
    scale_e3_per_pa: float = 6.0 / 1.0e6,
    scale_de3_s_per_pa: float = 6.0 / 2.0e7,
    firing: str = "product",
) -> FuzzyParams:
    """Defaults (model.md §11): centres -6, -4, .., 6; widths crossing at 0.5; even output centres.

    The default scales put |e3| = 1 MPa (about 2.4 kN of force error) and |de3/dt| =
    20 MPa/s at the edge of the universe.
    """
    if firing not in FIRING:
        raise ValueError(f"unknown firing {firing!r}; choose one of {FIRING}")
    centres = np.linspace(-INPUT_LIMIT, INPUT_LIMIT, 7)
    return FuzzyParams(
        scale_e3_per_pa=jnp.asarray(scale_e3_per_pa),
        scale_de3_s_per_pa=jnp.asarray(scale_de3_s_per_pa),
        centres_in=jnp.asarray(np.stack([centres, centres])),
        widths_in=jnp.full((2, 7), _CROSS_HALF_SIGMA),
        centres_u1=jnp.asarray(np.linspace(-U1_LIMIT, U1_LIMIT, 7)),
        centres_u2=jnp.asarray(np.linspace(-U2_LIMIT, U2_LIMIT, 7)),
        firing=firing,
    )


def memberships(x: jnp.ndarray, centres: jnp.ndarray, widths: jnp.ndarray) -> jnp.ndarray:
    """Gaussian membership grades exp(-(x - c)^2 / (2 sigma^2)) (eq. 34), shape (7,)."""
    return jnp.exp(-((x - centres) ** 2) / (2.0 * widths**2))


def fuzzy_outputs(e3_pa: jnp.ndarray, de3_pa_per_s: jnp.ndarray, fp: FuzzyParams):
    """Evaluate the self-tuner: (u1, u2), each inside its output universe.

    Returns:
        (u1, u2) scalars: weighted averages of consequent centres (eq. 35).
    """
    x_e = jnp.clip(e3_pa * fp.scale_e3_per_pa, -INPUT_LIMIT, INPUT_LIMIT)
    x_de = jnp.clip(de3_pa_per_s * fp.scale_de3_s_per_pa, -INPUT_LIMIT, INPUT_LIMIT)
    mu_e = memberships(x_e, fp.centres_in[0], fp.widths_in[0])
    mu_de = memberships(x_de, fp.centres_in[1], fp.widths_in[1])
    if fp.firing == "min":
        w = jnp.minimum(mu_de[:, None], mu_e[None, :])
    else:
        w = mu_de[:, None] * mu_e[None, :]
    # A floor keeps the average defined if every grade underflows (inputs far outside
    # the centres); 1e-300 cannot change any realistic result.
    total = jnp.sum(w) + 1e-300 if w.dtype == jnp.float64 else jnp.sum(w) + 1e-30
    u1 = jnp.sum(w * _rule_centres(fp.centres_u1, ONE_HOT_U1)) / total
    u2 = jnp.sum(w * _rule_centres(fp.centres_u2, ONE_HOT_U2)) / total
    return u1, u2

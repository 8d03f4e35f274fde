"""Tunable parameters as one unconstrained vector (model.md §11, *What is tunable*).

The optimiser works on a flat float vector ``z``; :func:`from_unconstrained` maps it to a
:class:`ControllerParams` with every constraint built in (no clipping):

============================  ===================  ========================================
name (YAML key)               transform            constraint
============================  ===================  ========================================
positive scalars              ``v = exp(z)``       v > 0 (gains, rates, weights, scales)
``kappa``                     ``v = sigmoid(z)``   0 < v < 1
``centres_e3/de3`` (7 each)   cumulative softplus  strictly increasing, unbounded
``widths_e3/de3`` (7 each)    ``exp``              > 0
``centres_u1/u2`` (6 each)    softplus gaps,       strictly increasing inside [c_NB, c_PB]
                              normalised
``k1_max/k2_max``             ``v = k_min + exp``  v > k_min (eq. 36 clip; k_min fixed)
============================  ===================  ========================================

Output centres: the end terms NB and PB stay where the start parameters put them (the
universe ends -3, 3 and -1, 1 for the presets); the 6 gaps between the 7 centres are
``(c_PB - c_NB) * softplus(z) / sum(softplus(z))``.  The overall output scale is
redundant with Delta_k (eq. 36), so fixing the ends loses nothing but keeps every centre
inside its universe, as the YAML loader demands.

``kappa`` = 0 or 1 exactly has an infinite logit: :func:`to_unconstrained` pulls it
``KAPPA_MARGIN`` inside (1 - 1e-4 for the presets' kappa = 1, a 0.01 % change of eq. (28)'s
velocity term).  Every other value round-trips to rounding error.

Pure ``jax.numpy``: :func:`from_unconstrained` is differentiable and jittable (the spec
and the base parameters are closed over or passed as pytrees).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax._pytree import replace
from hydrajax.control.controller import CONTROLLER_KINDS, OPTIONAL_TERMS, ControllerParams

KAPPA_MARGIN = 1e-4  # distance kept from kappa's ends, where the logit is infinite

# Per controller: (name, group, field, transform).  group is the ControllerParams
# attribute ("" for the top level); names are the gain-file keys.
# The optional front-end terms (ControllerParams: DC anchor, measurement pre-filters; 0 =
# off).  Last in every layout, and frozen by the nominal job's defaults
# (``tune.config.DEFAULT_FREEZE``), so vectors and checkpoints without them are unchanged.
FRONTEND_TUNABLES: tuple[str, ...] = OPTIONAL_TERMS
# The line-drop weight is a share in [0, 1] (logit); every other front-end term a positive
# rate or time constant (log).
_FRONTEND = tuple(
    (name, "", name, "logit" if name == "line_drop_weight" else "log") for name in FRONTEND_TUNABLES
)
FRONTEND_START: dict[str, float] = {
    "dc_anchor_rad_per_s": 10.0,  # a decade below the ESO's w0 = 30-100 rad/s
    "prefilter_tau_x_p_s": 0.002,  # 80 Hz corner: below Nyquist (50 Hz) x 1.6, little lag
    "prefilter_tau_p_s": 0.002,
    # The simulated lines show about 0.75 of the modelled drop at 11,000 m on the 0.05 Hz
    # sine (tests/test_line_drop.py), and a 1 rad/s corner lies well below the loop's k1
    # while passing the sine's 0.31 rad/s (ControllerParams.line_drop_weight).
    "line_drop_weight": 0.8,
    "line_drop_rad_per_s": 1.0,
    # 3 tau = 0.12 s to 95 % of an edge: inside the 0.3 s settling spec with room for the
    # loop's own lag.
    "edge_shaping_tau_s": 0.04,
}
"""Where a front-end term that is off (0) in the start gains starts when it is tuned: a log
coordinate cannot start at 0."""

_PI = (
    ("kp_ma_per_n", "pi", "kp_ma_per_n", "log"),
    ("ki_ma_per_n_s", "pi", "ki_ma_per_n_s", "log"),
    # PI reads the front end's force too, so its bandwidth is a PI tunable;
    # after kp, ki so that the nominal layout (w0 frozen) is the old one.
    ("w0_rad_per_s", "", "w0_rad_per_s", "log"),
)
_EABC_CORE = (
    ("k1_per_s", "backstepping", "k1_per_s", "log"),
    ("k2_per_s", "backstepping", "k2_per_s", "log"),
    ("w0_rad_per_s", "", "w0_rad_per_s", "log"),
    ("lambda1", "backstepping", "lambda1", "log"),
    ("lambda2", "backstepping", "lambda2", "log"),
    ("tau_s", "backstepping", "tau_s", "log"),
    ("gamma", "backstepping", "gamma", "log"),
    ("kappa", "backstepping", "kappa", "logit"),
)
_EFABC_CORE = _EABC_CORE + (
    ("scale_e3_per_pa", "fuzzy", "scale_e3_per_pa", "log"),
    ("scale_de3_s_per_pa", "fuzzy", "scale_de3_s_per_pa", "log"),
    ("centres_e3", "fuzzy", "centres_in[0]", "ordered"),
    ("centres_de3", "fuzzy", "centres_in[1]", "ordered"),
    ("widths_e3", "fuzzy", "widths_in[0]", "log"),
    ("widths_de3", "fuzzy", "widths_in[1]", "log"),
    ("centres_u1", "fuzzy", "centres_u1", "simplex"),
    ("centres_u2", "fuzzy", "centres_u2", "simplex"),
    ("delta_k1_per_s", "schedule", "delta_k1_per_s", "log"),
    ("delta_k2_per_s", "schedule", "delta_k2_per_s", "log"),
    # eq. (36)'s upper clip is tunable too: with it fixed, EFABC could not reach the gains
    # a tuned EABC uses (k1 = 147 1/s against the preset's k1_max = 60), so EFABC would not
    # contain EABC.  Kept above the (fixed) lower bound: k_max = k_min + exp(z).
    ("k1_max_per_s", "schedule", "k1_max_per_s", "above:k1_min_per_s"),
    ("k2_max_per_s", "schedule", "k2_max_per_s", "above:k2_min_per_s"),
)
_TABLE = {"pi": _PI + _FRONTEND, "eabc": _EABC_CORE + _FRONTEND, "efabc": _EFABC_CORE + _FRONTEND}
_N_TERMS = 7


def tunable_names(kind: str) -> tuple[str, ...]:
    """All tunable names of a controller kind, in vector order."""
    _check_kind(kind)
    return tuple(row[0] for row in _TABLE[kind])


@dataclasses.dataclass(frozen=True)
class ParamSpec:
    """Layout of the unconstrained vector (hashable: usable as a static jit argument).

    Attributes:
        kind: controller kind.
        names: tuned names, in vector order.
        slices: (start, stop) of each tuned name in the vector.
        frozen: names kept at the base value.
    """

    kind: str
    names: tuple[str, ...]
    slices: tuple[tuple[int, int], ...]
    frozen: tuple[str, ...]

    @property
    def size(self) -> int:
        """Length of the unconstrained vector."""
        return self.slices[-1][1] if self.slices else 0

    def labels(self) -> tuple[str, ...]:
        """One label per vector entry (``k1_per_s``, ``centres_e3[2]``, ...)."""
        out = []
        for name, (a, b) in zip(self.names, self.slices, strict=True):
            out += [name] if b - a == 1 else [f"{name}[{i}]" for i in range(b - a)]
        return tuple(out)

    def index(self, name: str, element: int = 0) -> int:
        """Vector index of ``name`` (element ``element`` of a vector-valued name)."""
        a, b = self.slices[self.names.index(name)]
        if not 0 <= element < b - a:
            raise IndexError(f"{name} has {b - a} entries, asked for {element}")
        return a + element


def make_spec(kind: str, freeze: Sequence[str] = ()) -> ParamSpec:
    """The vector layout of ``kind`` with the names in ``freeze`` held fixed.

    Raises:
        ValueError: unknown kind or a frozen name that ``kind`` does not tune.
    """
    _check_kind(kind)
    rows = _TABLE[kind]
    known = [r[0] for r in rows]
    for name in freeze:
        if name not in known:
            raise ValueError(
                f"cannot freeze {name!r}: not a tunable of {kind} (tunables: {', '.join(known)})"
            )
    names, slices, start = [], [], 0
    for name, _, _, transform in rows:
        if name in freeze:
            continue
        n = _size(transform, name)
        names.append(name)
        slices.append((start, start + n))
        start += n
    return ParamSpec(kind, tuple(names), tuple(slices), tuple(sorted(set(freeze))))


def _check_kind(kind: str) -> None:
    if kind not in CONTROLLER_KINDS:
        raise ValueError(f"unknown controller kind {kind!r}; choose one of {CONTROLLER_KINDS}")


def _size(transform: str, name: str) -> int:
    if transform in ("log", "logit") or transform.startswith("above:"):
        return 1 if not name.startswith(("centres", "widths")) else _N_TERMS
    if transform == "ordered":
        return _N_TERMS
    return _N_TERMS - 1  # simplex: the 6 gaps between 7 centres


def _row(name: str, kind: str) -> tuple[str, str, str, str]:
    return next(r for r in _TABLE[kind] if r[0] == name)


def _stored(params: ControllerParams, group: str, field: str) -> tuple[object, int | None]:
    """Where a tunable lives: the attribute's value and the row index (``centres_in[0]``,
    ``widths_in[1]``), or None for a whole field."""
    obj = params if not group else getattr(params, group)
    if field.endswith("]"):
        attr, i = field[:-1].split("[")
        return getattr(obj, attr), int(i)
    return getattr(obj, field), None


def _get(params: ControllerParams, group: str, field: str, xp=jnp) -> jnp.ndarray:
    """Current value of one tunable (a scalar or a (7,) row); ``xp=np`` reads it on the
    host (concrete values only, no device operation)."""
    value, i = _stored(params, group, field)
    value = xp.asarray(value)
    return value if i is None else value[i]


def _lower(params: ControllerParams, group: str, transform: str, xp=jnp) -> jnp.ndarray | None:
    """The bound an ``above:<field>`` tunable stays over (None for other transforms)."""
    if not transform.startswith("above:"):
        return None
    return _get(params, group, transform[len("above:") :], xp)


# --- elementary transforms -----------------------------------------------------------


def _softplus_inv(y: jnp.ndarray) -> jnp.ndarray:
    """Inverse of softplus, log(exp(y) - 1), accurate for small and large y."""
    return y + jnp.log(-jnp.expm1(-y))


def _forward(
    transform: str, z: jnp.ndarray, base_value: jnp.ndarray, lower: jnp.ndarray | None = None
) -> jnp.ndarray:
    if transform == "log":
        return jnp.exp(z)
    if transform.startswith("above:"):
        return lower + jnp.exp(z)
    if transform == "logit":
        return jax.nn.sigmoid(z)
    if transform == "ordered":
        # c_0 = z_0, c_k = c_{k-1} + softplus(z_k): strictly increasing.
        steps = jnp.concatenate([z[:1], jax.nn.softplus(z[1:])])
        return jnp.cumsum(steps)
    # simplex: ends fixed at the base's NB and PB centres, gaps a normalised softplus.
    lo, hi = base_value[0], base_value[-1]
    gaps = jax.nn.softplus(z)
    inner = lo + (hi - lo) * jnp.cumsum(gaps)[:-1] / jnp.sum(gaps)
    return jnp.concatenate([lo[None], inner, hi[None]])


def _check_inverse(
    transform: str, v: np.ndarray, name: str, lower: np.ndarray | None = None
) -> None:
    """Raise if ``v`` is outside the constraint of ``transform`` (no inverse exists)."""
    if transform.startswith("above:"):
        if not np.all(v - lower > 0):
            raise ValueError(f"{name} must be above {transform[6:]} ({lower}), got {v}")
    elif transform == "log":
        if not np.all(v > 0):
            raise ValueError(f"{name} must be > 0 to be tuned on a log scale, got {v}")
    elif transform != "logit" and not np.all(np.diff(v) > 0):
        raise ValueError(f"{name} must be strictly increasing, got {v}")


def _inverse(transform: str, v: jnp.ndarray, lower: jnp.ndarray | None = None) -> jnp.ndarray:
    if transform.startswith("above:"):
        return jnp.log(v - lower)
    if transform == "log":
        return jnp.log(v)
    if transform == "logit":
        k = jnp.clip(v, KAPPA_MARGIN, 1.0 - KAPPA_MARGIN)
        return jnp.log(k) - jnp.log1p(-k)
    gaps = jnp.diff(v)
    if transform == "ordered":
        return jnp.concatenate([v[:1], _softplus_inv(gaps)])
    # simplex: softplus(z) = gap makes the normalisation the identity.
    return _softplus_inv(gaps)


# One program for the whole vector: eager, its few dozen operations would each be a program
# to compile, or to load from the persistent cache in every later run.
@functools.partial(jax.jit, static_argnums=0)
def _vector_of(transforms: tuple[str, ...], values: list, lowers: list) -> jnp.ndarray:
    parts = [
        jnp.atleast_1d(_inverse(t, v, lo))
        for t, v, lo in zip(transforms, values, lowers, strict=True)
    ]
    return jnp.concatenate(parts) if parts else jnp.zeros((0,))


# --- public maps ---------------------------------------------------------------------


def off_frontend(params: ControllerParams, freeze: Sequence[str] = ()) -> tuple[str, ...]:
    """``freeze`` plus the front-end terms that are off (0) in ``params``: what a job holds
    fixed (a log coordinate cannot hold 0; the robust job moves them to ``FRONTEND_START``
    first)."""
    off = [n for n in FRONTEND_TUNABLES if float(np.asarray(getattr(params, n))) == 0.0]
    return (*freeze, *(n for n in off if n not in freeze))


def to_unconstrained(
    params: ControllerParams, kind: str | None = None, freeze: Sequence[str] | None = None
) -> tuple[jnp.ndarray, ParamSpec]:
    """Flatten the tunables of ``params`` into an unconstrained vector.

    Args:
        params: one (unbatched) controller.
        kind: controller kind (default ``params.kind``; must agree with it).
        freeze: names held at their value in ``params`` (not in the vector).  The
            front-end terms that are off (0) in ``params`` are always held too
            (:func:`off_frontend`: a log coordinate cannot hold 0; ``FRONTEND_START`` is
            where a tuned one starts).

    Returns:
        (vector z of shape (spec.size,), spec).

    Raises:
        ValueError: kind mismatch, unknown frozen name, or a value outside its
            constraint (non-positive gain, unordered centres).
    """
    kind = params.kind if kind is None else kind
    if kind != params.kind:
        raise ValueError(f"params are {params.kind!r}, asked to tune {kind!r}")
    freeze = off_frontend(params, () if freeze is None else tuple(freeze))
    spec = make_spec(kind, freeze)
    transforms, values, lowers = [], [], []
    for name in spec.names:
        _, group, field, transform = _row(name, kind)
        v, lower = _get(params, group, field, np), _lower(params, group, transform, np)
        _check_inverse(transform, v, name, lower)
        transforms.append(transform)
        values.append(jnp.asarray(v))
        lowers.append(None if lower is None else jnp.asarray(lower))
    return _vector_of(tuple(transforms), values, lowers), spec


def from_unconstrained(
    vector: jnp.ndarray, spec: ParamSpec, base: ControllerParams
) -> ControllerParams:
    """The controller of an unconstrained vector (differentiable).

    Args:
        vector: (spec.size,) unconstrained values.
        spec: layout from :func:`to_unconstrained` / :func:`make_spec`.
        base: supplies the frozen values, the static options and the output-centre ends.

    Returns:
        ``base`` with every tuned entry replaced.
    """
    if base.kind != spec.kind:
        raise ValueError(f"base params are {base.kind!r}, spec is for {spec.kind!r}")
    top: dict = {}
    groups: dict[str, dict] = {"pi": {}, "backstepping": {}, "fuzzy": {}, "schedule": {}}
    rows_in: dict[str, list] = {}  # centres_in / widths_in rows, assembled below
    for name, (a, b) in zip(spec.names, spec.slices, strict=True):
        _, group, field, transform = _row(name, spec.kind)
        z = vector[a:b]
        value = _forward(
            transform,
            z if b - a > 1 else z[0],
            _get(base, group, field),
            _lower(base, group, transform),
        )
        if field.endswith("]"):
            attr, i = field[:-1].split("[")
            rows_in.setdefault(attr, [None, None])[int(i)] = value
        elif group:
            groups[group][field] = value
        else:
            top[field] = value
    for attr, rows in rows_in.items():
        old = jnp.asarray(getattr(base.fuzzy, attr))
        groups["fuzzy"][attr] = jnp.stack([old[i] if r is None else r for i, r in enumerate(rows)])
    out = replace(base, **top)
    for group, fields in groups.items():
        if fields:
            out = replace(out, **{group: replace(getattr(out, group), **fields)})
    return out


def materialise(params: ControllerParams) -> ControllerParams:
    """Every array leaf as a concrete float64-or-default numpy-backed jax array.

    Used before writing a file or comparing: leaves computed under ``jit`` come back as
    device arrays already; Python floats in defaults become arrays too.
    """
    return jax.tree_util.tree_map(lambda x: jnp.asarray(np.asarray(x)), params)

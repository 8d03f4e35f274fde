"""The uncertain rig (model.md §15): scenarios drawn inside ``jit``, their plants, their runs.

A :class:`Scenario` is one rig the controller may meet: a working depth, the truth's
departures from the nominal rig (oil temperature, effective bulk modulus, load stiffness,
valve flow gain, supply pressure, line length, piston friction) and its sensors (noise,
low-pass, quantisation, and the PRNG key of the noise).  A batch of them is one
``Scenario`` whose leaves lead with the batch axis.

What the controller knows (model.md §15): its working depth (the vehicle's depth sensor), nothing
else.  It is built from the **nominal** rig at that depth: Table 2 geometry, valve and
load, 15 MPa supply, the 3.474 m lines and the model.md §1 oil at 2 C -- it does *not* know
the oil temperature, and it assumes the deep-sea 2 C of model.md §1.  ``scenario_plants`` returns
the truth and that nominal rig; ``simulate_closed_loop_batch(..., controller_plant=nominal)``
runs the controller built from the latter against the former.

:class:`UncertaintyRanges` holds the ranges (the YAML ``uncertainty:`` block); each
default cites where it comes from.  ``UncertaintyRanges.off()`` is the nominal rig with
ideal sensors at the drawn depths: its runs equal today's nominal runs to the bit
(tests/test_scenarios.py).  Any field may be fixed by giving one number instead of a
range.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from hydrajax import schema
from hydrajax._pytree import broadcast_batch, replace
from hydrajax.closed_loop import DEFAULT_CHUNK, Trajectory, simulate_closed_loop_batch
from hydrajax.control.controller import ControllerParams
from hydrajax.control.sensors import SensorParams
from hydrajax.faults import FaultScenario
from hydrajax.physics.cylinder import CylinderParams
from hydrajax.physics.fluid import MAX_DEPTH_M, T_REF_C, TEMPERATURE_RANGE_C
from hydrajax.physics.line import LineGeometry
from hydrajax.physics.plant import PlantParams, plant_at, plant_params_at_depth
from hydrajax.physics.valve import ValveParams
from hydrajax.references import Reference
from hydrajax.simulate import SimConfig

NOMINAL_LINE_LENGTH_M = float(LineGeometry().length_m)  # Table 2: 3.474 m
NOMINAL_SUPPLY_PA = float(ValveParams().p_supply_pa)  # Table 2: 15 MPa


COULOMB_SMOOTHING_S_PER_KG = 1e-5
"""v_s per newton of Coulomb friction in the sampled rigs, m/s/N: v_s = 1e-5 F_c (3 mm/s
at 300 N).  Why: below |v| ~ v_s the smoothed law F_c tanh(v / v_s) is a viscous damper of
F_c / v_s, and the piston against the stiff load lives there (a 4 kN step moves it 80 um).
With the cylinder's default v_s = 0.1 mm/s, 300 N gives F_c / (v_s m) = 1.7e5 1/s, far
beyond explicit RK4's stability limit of ~2.8 / h = 1.1e4 1/s at h = 0.25 ms: the integration
chatters, the loss becomes rough at every scale and finite differences of the gradient do
not converge (measured: -0.069 / -0.110 / -0.104 / -0.063 at h = 1e-3..1e-6 against an
adjoint -0.111).  1e-5 s/kg keeps F_c / (v_s m) h <= 1.4 for m = 17.8 kg (a factor 2 of
margin); below 10 N the default v_s stays."""


class UncertaintyError(schema.SchemaError):
    """An invalid uncertainty range; the message names the key (``uncertainty.beta_scale``)."""


# field -> (admissible low, admissible high, low end open): the physics, not the defaults.
_ADMISSIBLE: dict[str, tuple[float, float, bool]] = {
    "depth_m": (0.0, MAX_DEPTH_M, False),  # the ambient-pressure map's range (model.md §1)
    "temperature_c": (*TEMPERATURE_RANGE_C, False),  # where fluid.py's law holds
    "beta_scale": (0.0, math.inf, True),
    "stiffness_scale": (0.0, math.inf, True),
    "kq_scale": (0.0, math.inf, True),
    "p_supply_pa": (0.0, math.inf, True),
    "coulomb_n": (0.0, math.inf, False),
    "damping_scale": (0.0, math.inf, False),
    "noise_x_p_m": (0.0, math.inf, False),
    "noise_p_pa": (0.0, math.inf, False),
    "quant_x_p_m": (0.0, math.inf, False),
    "quant_p_pa": (0.0, math.inf, False),
    "filter_tau_x_p_s": (0.0, math.inf, False),
    "filter_tau_p_s": (0.0, math.inf, False),
}

RANGE_FIELDS: tuple[str, ...] = tuple(_ADMISSIBLE)
"""The fields of :class:`UncertaintyRanges` that are closed intervals (drawn uniformly)."""


@dataclasses.dataclass(frozen=True)
class UncertaintyRanges:
    """Ranges of a scenario's coordinates: uniform on [low, high] unless stated (model.md §15).

    Every field but ``line_lengths_m`` is a ``(low, high)`` pair; a single number fixes
    the field (low = high).  Hashable: it is a static argument of :func:`sample_scenarios`.

    Attributes:
        depth_m: working depth, m (stratified within a batch by default).
        temperature_c: true oil temperature, C.
        beta_scale: true effective bulk modulus / the model.md §1 value at that depth.
        stiffness_scale: true load (environment) stiffness / 5e7 N/m.
        kq_scale: true valve flow gain / 4.66e-4.
        p_supply_pa: true supply pressure, Pa.
        line_lengths_m: the line lengths drawn from (each equally likely), m.
        coulomb_n: Coulomb friction level F_c of F_c tanh(v / v_s), N.
        damping_scale: true viscous damping / 25 N s/m.
        noise_x_p_m, noise_p_pa: sensor noise standard deviations (the two pressure
            channels share theirs).
        quant_x_p_m, quant_p_pa: A/D quantisation steps.
        filter_tau_x_p_s, filter_tau_p_s: sensor low-pass time constants, s (0: off;
            ``hydrajax.control.sensors``).
    """

    depth_m: tuple[float, float] = (0.0, MAX_DEPTH_M)  # model.md §15: the whole working range
    temperature_c: tuple[float, float] = (0.0, 20.0)  # model.md §15: deep sea to a warm lab
    beta_scale: tuple[float, float] = (0.7, 1.3)  # model.md §15: entrained air, hoses (assumption)
    stiffness_scale: tuple[float, float] = (0.5, 2.0)  # model.md §15: contact stiffness least known
    kq_scale: tuple[float, float] = (0.9, 1.1)  # model.md §15: valve-to-valve flow gain spread
    p_supply_pa: tuple[float, float] = (14e6, 16e6)  # model.md §15: 15 MPa +- 1 MPa
    line_lengths_m: tuple[float, ...] = (3.474, 3.747)  # model.md §2, §15: the paper's two values
    coulomb_n: tuple[float, float] = (0.0, 300.0)  # model.md §15: ~1 % of stall force (assumption)
    damping_scale: tuple[float, float] = (0.5, 2.0)  # model.md §15
    noise_x_p_m: tuple[float, float] = (0.5e-6, 0.5e-6)  # model.md §15: 0.5 um
    noise_p_pa: tuple[float, float] = (1e4, 1e4)  # model.md §15: 10 kPa per channel
    quant_x_p_m: tuple[float, float] = (1e-6, 1e-6)  # model.md §15: 1 um (magnetostrictive)
    # Off in model.md §15 (assumption): a 16-bit A/D over a 40 MPa transducer steps 610 Pa, far
    # below the 10 kPa noise; 0 leaves the pressure channels unquantised.
    quant_p_pa: tuple[float, float] = (0.0, 0.0)
    filter_tau_x_p_s: tuple[float, float] = (0.0, 0.0)  # model.md §15: optional, off by default
    filter_tau_p_s: tuple[float, float] = (0.0, 0.0)  # model.md §15: optional, off by default

    def __post_init__(self):
        # Normalise (a number fixes a field; lists become tuples) and validate once.
        for name in RANGE_FIELDS:
            object.__setattr__(self, name, _range(getattr(self, name), name))
        object.__setattr__(self, "line_lengths_m", _lengths(self.line_lengths_m, "line_lengths_m"))

    @classmethod
    def off(cls, depth_m: float | tuple[float, float] = (0.0, MAX_DEPTH_M)) -> UncertaintyRanges:
        """Every uncertainty off: the nominal rig with ideal sensors, depths still drawn.

        The depth is a condition the controller knows, not an uncertainty, so it keeps
        its range (or the value given).
        """
        return cls(
            depth_m=depth_m,
            temperature_c=T_REF_C,
            beta_scale=1.0,
            stiffness_scale=1.0,
            kq_scale=1.0,
            p_supply_pa=NOMINAL_SUPPLY_PA,
            line_lengths_m=(NOMINAL_LINE_LENGTH_M,),
            coulomb_n=0.0,
            damping_scale=1.0,
            noise_x_p_m=0.0,
            noise_p_pa=0.0,
            quant_x_p_m=0.0,
            quant_p_pa=0.0,
            filter_tau_x_p_s=0.0,
            filter_tau_p_s=0.0,
        )


def _range(value: Any, key: str, where: str = "") -> tuple[float, float]:
    """A validated (low, high) of field ``key``; errors name ``where.key``."""
    lo, hi, open_low = _ADMISSIBLE[key]
    path = schema.join(where, key)
    low, high = schema.number_range(value, path, lo, hi, error=UncertaintyError)
    if open_low and low <= lo:
        raise UncertaintyError(f"{low!r} is out of range: must be > {lo:g}", path)
    return low, high


def _lengths(value: Any, key: str, where: str = "") -> tuple[float, ...]:
    path = schema.join(where, key)
    if schema.is_number(value):
        value = [value]
    if not isinstance(value, list | tuple) or not value:
        raise UncertaintyError(
            f"expected a non-empty list of lengths in m, got {schema.type_name(value)}", path
        )
    out = tuple(
        schema.number(v, schema.join(path, i), error=UncertaintyError) for i, v in enumerate(value)
    )
    for i, x in enumerate(out):
        if not x > 0.0:
            raise UncertaintyError(f"{x!r} is out of range: must be > 0", schema.join(path, i))
    return out


_FIELDS = tuple(f.name for f in dataclasses.fields(UncertaintyRanges))


def uncertainty_from_dict(
    d: Any, where: str = "uncertainty", template: PlantParams | None = None, temperature_c=None
) -> UncertaintyRanges:
    """Ranges from a YAML ``uncertainty:`` block (missing keys keep the model.md §15 defaults).

    Each key is a field of :class:`UncertaintyRanges`: ``[low, high]`` or one number (a
    fixed value); ``line_lengths_m`` a list of lengths.  ``all_off: true`` starts from
    ``UncertaintyRanges.off()`` instead of the defaults (the other keys then switch single
    uncertainties on).  With ``template`` (a rig file's components) and ``temperature_c``
    the defaults are :func:`ranges_around` that rig; the keys given stay absolute.

    Raises:
        UncertaintyError: unknown key (with a did-you-mean hint), wrong type, non-finite
            value, low > high, or a value outside its physical range; the message names
            the key (``uncertainty.beta_scale: ...``).
    """
    d = {} if d is None else schema.mapping(d, where, error=UncertaintyError)
    # Not ``off``: YAML 1.1 reads a bare off (the key too) as the boolean false.
    schema.check_keys(d, where, (), ("all_off", *_FIELDS), error=UncertaintyError)
    off = d.get("all_off", False)
    if not isinstance(off, bool):
        raise UncertaintyError(
            f"expected true or false, got {schema.type_name(off)} {off!r}",
            schema.join(where, "all_off"),
        )
    kwargs: dict[str, Any] = {}
    for k, v in d.items():
        if k == "all_off":
            continue
        kwargs[k] = _lengths(v, k, where) if k == "line_lengths_m" else _range(v, k, where)
    if template is None:
        base = UncertaintyRanges.off() if off else UncertaintyRanges()
    else:
        base = ranges_around(template, T_REF_C if temperature_c is None else temperature_c, off)
    return dataclasses.replace(base, **kwargs)


def ranges_around(
    template: PlantParams, temperature_c: float, off: bool = False
) -> UncertaintyRanges:
    """The default ranges of model.md §15 moved onto another rig (a rig file without its own block).

    The ranges that are ratios (bulk modulus, stiffness, valve gain, damping), the depth,
    the oil temperature and the sensors stay as they are.  The three absolute ones scale
    with the rig: supply pressure by p_s / 15 MPa (+-1/15 of it), the two line lengths by
    l / 3.474 m (the paper's 3.474 / 3.747 m spread), Coulomb friction by the stall force
    p_s A_1 over the paper's (the default 300 N is ~1 % of stall).  For Table 2 every factor is
    exactly 1, so these are the defaults to the bit.

    ``off``: every uncertainty off at the rig's own values (its temperature, supply, line
    length and friction), ideal sensors, the depth still drawn.
    """
    length = float(template.line.length_m)
    supply = float(template.valve.p_supply_pa)
    stall_ratio = (supply * float(template.cylinder.a1_m2)) / (
        NOMINAL_SUPPLY_PA * float(CylinderParams().a1_m2)
    )
    if off:
        return dataclasses.replace(
            UncertaintyRanges.off(),
            temperature_c=float(temperature_c),
            p_supply_pa=supply,
            line_lengths_m=(length,),
            coulomb_n=float(template.cylinder.f_coulomb_n),
        )
    d = UncertaintyRanges()
    return dataclasses.replace(
        d,
        p_supply_pa=tuple(x * (supply / NOMINAL_SUPPLY_PA) for x in d.p_supply_pa),
        line_lengths_m=tuple(x * (length / NOMINAL_LINE_LENGTH_M) for x in d.line_lengths_m),
        coulomb_n=tuple(x * stall_ratio for x in d.coulomb_n),
    )


def uncertainty_to_dict(r: UncertaintyRanges) -> dict[str, Any]:
    """Plain data (YAML/JSON-ready), the inverse of :func:`uncertainty_from_dict`."""
    return {name: [float(x) for x in getattr(r, name)] for name in _FIELDS}


# --------------------------------------------------------------------------------------
# Scenarios
# --------------------------------------------------------------------------------------


class Scenario(NamedTuple):
    """One rig (leaves ()) or a batch (leaves (n,); ``key`` (n, 2)).

    Attributes:
        depth_m: working depth, m (known to the controller).
        temperature_c: true oil temperature, C (the controller assumes 2 C).
        beta_scale, stiffness_scale, kq_scale, damping_scale: truth / nominal.
        p_supply_pa: true supply pressure, Pa.
        line_length_m: true length of both lines, m (one of the ranges' choices).
        coulomb_n: Coulomb friction level, N.
        noise_x_p_m, noise_p_pa, quant_x_p_m, quant_p_pa, filter_tau_x_p_s,
            filter_tau_p_s: the sensors (``SensorParams``).
        key: PRNG key of the sensor noise.
    """

    depth_m: jnp.ndarray
    temperature_c: jnp.ndarray
    beta_scale: jnp.ndarray
    stiffness_scale: jnp.ndarray
    kq_scale: jnp.ndarray
    p_supply_pa: jnp.ndarray
    line_length_m: jnp.ndarray
    coulomb_n: jnp.ndarray
    damping_scale: jnp.ndarray
    noise_x_p_m: jnp.ndarray
    noise_p_pa: jnp.ndarray
    quant_x_p_m: jnp.ndarray
    quant_p_pa: jnp.ndarray
    filter_tau_x_p_s: jnp.ndarray
    filter_tau_p_s: jnp.ndarray
    key: jax.Array


SCENARIO_FIELDS: tuple[str, ...] = Scenario._fields
"""Every leaf of a :class:`Scenario`, in order (a checkpoint stores them by name)."""

PLANT_COORDINATES: tuple[str, ...] = (
    "depth_m",
    "temperature_c",
    "beta_scale",
    "stiffness_scale",
    "kq_scale",
    "p_supply_pa",
    "coulomb_n",
    "damping_scale",
)
"""The continuous coordinates of the rig (what a worst-case search may move, inside the
ranges: :func:`clip_scenario`).  The line length is a discrete choice; the sensors are
the rest."""

SENSOR_FIELDS: tuple[str, ...] = (
    "noise_x_p_m",
    "noise_p_pa",
    "quant_x_p_m",
    "quant_p_pa",
    "filter_tau_x_p_s",
    "filter_tau_p_s",
)

# Each field draws from its own stream, key fold_in(key, index): adding a field later, or
# changing one range, leaves every other draw of the same key as it was.
_STREAM = {name: i for i, name in enumerate(Scenario._fields)}


@functools.partial(jax.jit, static_argnames=("n", "ranges", "stratified"))
def sample_scenarios(
    key: jax.Array,
    n: int,
    ranges: UncertaintyRanges = UncertaintyRanges(),
    *,
    stratified: bool = True,
) -> Scenario:
    """Draw ``n`` scenarios (deterministic for ``key``; common random numbers).

    Args:
        key: PRNG key; the same key and ``n`` give the same scenarios.
        n: batch size (static).
        ranges: the ranges (static).
        stratified: depth stratified within the batch: scenario i draws its depth
            uniformly from the i-th of n equal strata of the depth range (so the batch
            covers the range; depth rises with i).  False: i.i.d. uniform, as a
            Monte-Carlo verification's independence assumption wants.

    Returns:
        Scenario with (n,) leaves and ``key`` (n, 2): one sensor-noise key per scenario.
    """
    dtype = jnp.result_type(float)
    # One stream per field (fold_in(key, index)), drawn in one vmapped call: the same bits
    # as one call per field, compiled once instead of 14 times.
    streams = jnp.asarray([_STREAM[name] for name in RANGE_FIELDS])
    field_keys = jax.vmap(jax.random.fold_in, in_axes=(None, 0))(key, streams)
    u = jax.vmap(lambda k: jax.random.uniform(k, (n,), dtype))(field_keys)  # (fields, n)
    values = {}
    for i, name in enumerate(RANGE_FIELDS):
        low, high = getattr(ranges, name)
        u_i = u[i]
        if name == "depth_m" and stratified:
            u_i = (jnp.arange(n, dtype=dtype) + u_i) / n  # one draw per stratum
        values[name] = low + (high - low) * u_i  # low exactly when low = high
    lengths = jnp.asarray(ranges.line_lengths_m, dtype)
    pick = jax.random.randint(
        jax.random.fold_in(key, _STREAM["line_length_m"]), (n,), 0, len(ranges.line_lengths_m)
    )
    noise_keys = jax.random.split(jax.random.fold_in(key, _STREAM["key"]), n)
    return Scenario(**values, line_length_m=lengths[pick], key=noise_keys)


def nominal_scenarios(
    depths_m: Any, key: jax.Array | None = None, off: UncertaintyRanges | None = None
) -> Scenario:
    """The nominal rig with ideal sensors at each of ``depths_m`` (e.g. a depth grid).

    Args:
        depths_m: (n,) depths, m.
        key: base PRNG key of the (unused, noise-free) sensor keys; default PRNGKey(0).
        off: the all-off ranges of the rig (``ranges_around(..., off=True)``, a rig
            file's ``Rig.off_ranges()``); default: the paper rig's.
    """
    depths = jnp.asarray(depths_m, jnp.result_type(float))
    n = depths.shape[0]
    off = UncertaintyRanges.off() if off is None else off
    values = {name: jnp.full((n,), getattr(off, name)[0], depths.dtype) for name in RANGE_FIELDS}
    values["depth_m"] = depths
    key = jax.random.PRNGKey(0) if key is None else key
    return Scenario(
        **values,
        line_length_m=jnp.full((n,), off.line_lengths_m[0], depths.dtype),
        key=jax.random.split(key, n),
    )


def clip_scenario(s: Scenario, ranges: UncertaintyRanges) -> Scenario:
    """Project the continuous rig coordinates back into ``ranges`` (gradient-safe clip)."""
    return s._replace(
        **{name: jnp.clip(getattr(s, name), *getattr(ranges, name)) for name in PLANT_COORDINATES}
    )


class RigBase(NamedTuple):
    """The rig that scenarios are drawn around, when it is not the paper's (a pytree).

    Built by ``hydrajax.rig.Rig.base()`` from a rig file.  The scenario's
    mismatches then scale this rig's values (``beta_scale`` its bulk modulus,
    ``stiffness_scale`` its load stiffness, ...), and the controller's nominal model is
    this rig at the scenario's depth.

    Attributes:
        template: the rig's components (``Rig.template()``; its fluid is replaced).
        beta_e_scale: the rig's nominal bulk-modulus factor (``fluid.beta_e_scale``).
        temperature_c: the oil temperature the controller assumes, C.
    """

    template: PlantParams
    beta_e_scale: Any
    temperature_c: Any


def _rig_at(base: RigBase | None, depth_m, temperature_c) -> PlantParams:
    # The paper's rig keeps its own path (plant_params_at_depth), so every committed
    # number of the paper rig stays bit-for-bit what it was.
    if base is None:
        return plant_params_at_depth(depth_m, temperature_c)
    return plant_at(depth_m, base.template, base.beta_e_scale, temperature_c)


def truth_plant(s: Scenario, base: RigBase | None = None) -> PlantParams:
    """The true rig of one scenario (leaves ()): model.md §1 oil at its depth and temperature,
    then the mismatches: beta_e, stiffness, damping and k_q scaled, supply pressure, line
    length and Coulomb friction set.  ``base``: the rig they apply to (default: Table 2)."""
    p = _rig_at(base, s.depth_m, s.temperature_c)
    return replace(
        p,
        fluid=replace(p.fluid, beta_e_pa=p.fluid.beta_e_pa * s.beta_scale),
        line=replace(p.line, length_m=s.line_length_m),
        valve=replace(p.valve, k_q=p.valve.k_q * s.kq_scale, p_supply_pa=s.p_supply_pa),
        cylinder=replace(
            p.cylinder,
            stiffness_n_per_m=p.cylinder.stiffness_n_per_m * s.stiffness_scale,
            damping_n_s_per_m=p.cylinder.damping_n_s_per_m * s.damping_scale,
            f_coulomb_n=s.coulomb_n,
            v_coulomb_m_per_s=jnp.maximum(
                p.cylinder.v_coulomb_m_per_s, COULOMB_SMOOTHING_S_PER_KG * s.coulomb_n
            ),
        ),
    )


def nominal_plant(s: Scenario, base: RigBase | None = None) -> PlantParams:
    """What the controller is built from: the nominal rig (Table 2, model.md §1 oil at
    its 2 C; or ``base`` at its stated temperature) at the scenario's depth.  Nothing
    else of the scenario is read."""
    if base is None:
        return plant_params_at_depth(s.depth_m)
    return _rig_at(base, s.depth_m, base.temperature_c)


@jax.jit
def scenario_plants(s: Scenario, base: RigBase | None = None) -> tuple[PlantParams, PlantParams]:
    """(truth, nominal) plant batches of a scenario batch (leaves (n,)) around ``base``
    (default: the paper's rig)."""
    truth = jax.vmap(truth_plant, in_axes=(0, None))(s, base)
    return truth, jax.vmap(nominal_plant, in_axes=(0, None))(s, base)


def scenario_sensors(s: Scenario) -> SensorParams:
    """The sensors of each scenario, as per-run ``SensorParams`` (leaves (n,))."""
    return SensorParams(**{name: getattr(s, name) for name in SENSOR_FIELDS})


def simulate_scenarios(
    ctrl: ControllerParams,
    scenarios: Scenario,
    reference: Reference,
    config: SimConfig = SimConfig(),
    devices: int = 1,
    summary: Callable[[Trajectory], Any] | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    faults: FaultScenario | None = None,
    base: RigBase | None = None,
) -> Any:
    """Run one controller on every scenario of a batch (``simulate_closed_loop_batch``).

    The truth plant of each scenario is simulated, the controller is built from its
    nominal rig (``controller_plant``), its sensors are per-run ``SensorParams`` and the
    noise uses the scenario's key.  With ``UncertaintyRanges.off()`` scenarios the result
    equals ``simulate_closed_loop_batch`` of the nominal plants with ideal sensors to the
    bit (tests/test_scenarios.py).

    Args:
        ctrl: one controller (every scenario gets a copy).
        scenarios: n scenarios (leaves (n,)).
        reference: one reference (leaves (K,)) for all, or one per scenario ((n, K)).
        config, devices, summary, chunk_size, faults: as ``simulate_closed_loop_batch``.
        base: the rig the scenarios are drawn around (default: the paper's rig).

    Returns:
        Trajectory with (n, K) leaves, or ``summary`` of it.
    """
    n = scenarios.depth_m.shape[0]
    truth, nominal = scenario_plants(scenarios, base)
    if reference.force_n.ndim == 1:
        reference = broadcast_batch(reference, n)
    return simulate_closed_loop_batch(
        truth,
        broadcast_batch(ctrl, n),
        reference,
        config,
        sensors=scenario_sensors(scenarios),
        keys=scenarios.key,
        faults=faults,
        chunk_size=chunk_size,
        devices=devices,
        summary=summary,
        controller_plant=nominal,
    )


def scenario_table(s: Scenario) -> dict[str, list[float]]:
    """The coordinates of a batch as plain lists (reports, CSV); the key is left out."""
    return {name: [float(x) for x in jax.device_get(getattr(s, name))] for name in _table_fields()}


def _table_fields() -> tuple[str, ...]:
    return tuple(f for f in Scenario._fields if f != "key")


def scenario_at(s: Scenario, i: int) -> dict[str, float]:
    """Scenario ``i`` of a batch as {coordinate: value} (the key left out)."""
    return {name: float(getattr(s, name)[i]) for name in _table_fields()}

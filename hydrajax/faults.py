"""Plant and sensor faults as explicit scenarios.

A :class:`FaultScenario` is a pytree passed to ``simulate_closed_loop(..., faults=...)``;
its default has every fault switched off (all onset times +inf), and ``faults=None`` runs
the fault-free loop unchanged.  Every fault is an explicit, documented option:

=================  ==========================================================================
sensor dropout     from ``sensor_nan_from_s[c]`` channel c reads NaN (a broken wire / A/D
                   fault).  The controller holds the last good reading and flags
                   ``measurement_held``; a NaN never reaches the command.
sensor freeze      from ``sensor_freeze_from_s[c]`` channel c repeats its last reading before
                   the onset (a stuck transmitter).  Nothing can flag it from one channel.
sensor saturation  channel c is clipped to [``sensor_low[c]``, ``sensor_high[c]``] (the
                   transducer's full scale).
sensor drift       from ``sensor_drift_from_s[c]`` channel c gains a bias growing at
                   ``sensor_drift_per_s[c]`` (m/s for x_p, Pa/s for the pressures).
supply sag         from ``supply_sag_from_s`` the supply pressure decays exponentially with
                   time constant ``supply_sag_tau_s`` toward (1 - ``supply_sag_fraction``) P_s
                   (a failing pump or accumulator).  The controller still assumes nominal P_s.
sticking spool     during [``spool_stuck_from_s``, ``spool_stuck_until_s``) the spool does not
                   move, whatever the command (silt in the valve).
cavitation         with ``cavitation=True`` a chamber pressure cannot fall below the oil's
                   vapour pressure: after every RK4 substep each chamber pressure is projected
                   onto p >= p_vap - p_atm - p_amb (gauge, model.md §1).  The volume the oil would
                   have lost becomes vapour, which is not tracked (the clamp releases as soon
                   as the continuity equation raises the pressure again).
=================  ==========================================================================

Channels c are ordered like :class:`hydrajax.control.sensors.Measurement`:
0 = x_p, 1 = P_1s, 2 = P_2s.  Time-dependent plant faults (sag, stuck spool) are evaluated at
each sample instant t_k and held over the period, like the command (a 10 ms resolution).

:func:`parse_fault` turns the ``--fault`` strings of ``hydrajax simulate`` into a scenario.
"""

from __future__ import annotations

import math

import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass, replace, static_field
from hydrajax.integrate import hold_period
from hydrajax.physics import plant as plant_mod

CHANNELS = ("x_p", "p1s", "p2s")
"""Sensor channels in Measurement order."""

P_ATM_PA = 101_325.0
"""Atmospheric pressure: the gauge pressures of model.md §1 are relative to p_atm + p_amb."""

P_VAPOUR_PA = 2.0e3
"""Absolute vapour (gas-release) pressure of the mineral oil, Pa.  Air release of real oils
starts higher (a few 10 kPa); the exact value matters little next to 0.1 MPa at the surface."""

_INF3 = (math.inf, math.inf, math.inf)


@pytree_dataclass
class FaultScenario:
    """Which faults act, and when (see the module docstring for each model).

    Per-channel fields are 3-tuples (or (3,) arrays) in the order of :data:`CHANNELS`.
    Times are seconds from the start of the run; +inf means "never".
    """

    sensor_nan_from_s: tuple = _INF3
    sensor_freeze_from_s: tuple = _INF3
    sensor_low: tuple = (-math.inf, -math.inf, -math.inf)
    sensor_high: tuple = _INF3
    sensor_drift_per_s: tuple = (0.0, 0.0, 0.0)
    sensor_drift_from_s: tuple = (0.0, 0.0, 0.0)
    supply_sag_fraction: float = 0.0
    supply_sag_from_s: float = math.inf
    supply_sag_tau_s: float = 1.0
    spool_stuck_from_s: float = math.inf
    spool_stuck_until_s: float = math.inf
    p_vapour_pa: float = P_VAPOUR_PA
    cavitation: bool = static_field(default=False)


def fault_onsets_s(faults: FaultScenario) -> list[tuple[str, float]]:
    """(name, onset time in s) of every timed fault that is switched on (concrete values).

    Dropout, freeze and supply sag count when their onset is finite, drift when its rate
    is not 0, the stuck spool when its interval is; saturation and cavitation act from the
    start.  Callers check the onsets against a run's horizon (``hydrajax.api.run``).
    """
    out: list[tuple[str, float]] = []
    for c, channel in enumerate(CHANNELS):
        for name, field in (("dropout", "sensor_nan_from_s"), ("freeze", "sensor_freeze_from_s")):
            t = float(jnp.asarray(getattr(faults, field))[c])
            if math.isfinite(t):
                out.append((f"{name}:{channel}", t))
        if float(jnp.asarray(faults.sensor_drift_per_s)[c]) != 0.0:
            out.append((f"drift:{channel}", float(jnp.asarray(faults.sensor_drift_from_s)[c])))
    if float(faults.supply_sag_fraction) != 0.0 and math.isfinite(float(faults.supply_sag_from_s)):
        out.append(("supply-sag", float(faults.supply_sag_from_s)))
    if math.isfinite(float(faults.spool_stuck_from_s)):
        out.append(("spool-stuck", float(faults.spool_stuck_from_s)))
    return out


def _vec(x) -> jnp.ndarray:
    """A per-channel field (3-tuple or (3,) array) as one (3,) array."""
    return jnp.asarray(x)


def sensed(meas, frozen: jnp.ndarray, t_s, faults: FaultScenario):
    """Apply the sensor faults to one sample of clean readings.

    Args:
        meas: the readings the healthy sensors would give (noise included): a
            ``Measurement``-like NamedTuple (x_p_m, p1s_pa, p2s_pa).  Only its type is used
            to rebuild it, so this module needs nothing from ``control`` (it is a floor
            below it).
        frozen: (3,) the readings a frozen channel repeats (carried by the caller).
        t_s: sample instant.
        faults: the scenario.

    Returns:
        (faulty readings of the same type, new ``frozen`` carry: the clean reading while
        not yet frozen).
    """
    clean = jnp.stack([meas.x_p_m, meas.p1s_pa, meas.p2s_pa])
    # Before the onset the carry follows the clean reading; from it on it stays put.
    held = jnp.where(t_s >= _vec(faults.sensor_freeze_from_s), frozen, clean)
    # Drift: a bias growing linearly from its onset (max keeps it 0 before; with the onset
    # at +inf, t - inf = -inf and max gives 0: no inf * 0).
    age = jnp.maximum(t_s - _vec(faults.sensor_drift_from_s), 0.0)
    reading = held + _vec(faults.sensor_drift_per_s) * age
    reading = jnp.clip(reading, _vec(faults.sensor_low), _vec(faults.sensor_high))
    reading = jnp.where(t_s >= _vec(faults.sensor_nan_from_s), jnp.nan, reading)
    return type(meas)(reading[0], reading[1], reading[2]), held


def supply_pressure_pa(p_supply_pa, t_s, faults: FaultScenario):
    """Supply pressure at t: P_s (1 - f (1 - exp(-(t - t0)/tau))) after the sag onset t0."""
    age = jnp.maximum(t_s - faults.supply_sag_from_s, 0.0)
    return p_supply_pa * (
        1.0 - faults.supply_sag_fraction * (1.0 - jnp.exp(-age / faults.supply_sag_tau_s))
    )


def spool_stuck(t_s, faults: FaultScenario):
    """True while the spool is stuck."""
    return (t_s >= faults.spool_stuck_from_s) & (t_s < faults.spool_stuck_until_s)


def min_chamber_pressure_pa(plant: plant_mod.Plant, faults: FaultScenario):
    """Lowest gauge chamber pressure the cavitation clamp allows."""
    return faults.p_vapour_pa - P_ATM_PA - plant.params.fluid.p_amb_pa


def faulty_period_step(
    state,
    u_ma,
    plant: plant_mod.Plant,
    t_s,
    ts_s,
    n_substeps: int,
    faults,
    flatten: bool = False,
):
    """One sampling period of the plant with the plant faults acting (RK4 substeps).

    Sag and stuck spool are set from t_k for the whole period; the cavitation projection
    follows every substep (``hold_period``'s ``project``).
    """
    valve = replace(
        plant.params.valve,
        p_supply_pa=supply_pressure_pa(plant.params.valve.p_supply_pa, t_s, faults),
    )
    faulty_plant = replace(plant, params=replace(plant.params, valve=valve))
    moving = 1.0 - spool_stuck(t_s, faults).astype(float)

    def rhs(x, u, p):
        d = plant_mod.rhs(x, u, p)
        return d._replace(x_v_m=moving * d.x_v_m)

    project = None
    if faults.cavitation:
        p_min = min_chamber_pressure_pa(plant, faults)

        def project(x):
            return x._replace(
                p1c_pa=jnp.maximum(x.p1c_pa, p_min), p2c_pa=jnp.maximum(x.p2c_pa, p_min)
            )

    return hold_period(rhs, state, u_ma, faulty_plant, ts_s, n_substeps, project, flatten)


# ----------------------------------------------------------------------------------------
# --fault strings (CLI edge)
# ----------------------------------------------------------------------------------------

FAULT_SYNTAX = {
    "dropout": "dropout:CHANNEL:T_S (channel reads NaN from T_S)",
    "freeze": "freeze:CHANNEL:T_S (channel repeats its last reading from T_S)",
    "saturate": "saturate:CHANNEL:LOW:HIGH (reading clipped to [LOW, HIGH], SI)",
    "drift": "drift:CHANNEL:RATE_PER_S[:T_S] (bias growing at RATE from T_S, default 0)",
    "supply-sag": "supply-sag:FRACTION:T_S[:TAU_S] (P_s decays by FRACTION, tau default 1 s)",
    "spool-stuck": "spool-stuck:T0_S:T1_S (spool does not move during [T0, T1))",
    "cavitation": "cavitation (chamber pressures clamped at vapour pressure)",
}


class FaultSpecError(ValueError):
    """A --fault string that does not follow :data:`FAULT_SYNTAX`."""


def _number(
    text: str,
    what: str,
    spec: str,
    *,
    low: float = -math.inf,
    high: float = math.inf,
    allow_inf: bool = False,
) -> float:
    try:
        value = float(text)
    except ValueError:
        raise FaultSpecError(f"--fault {spec!r}: {what} must be a number, got {text!r}") from None
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        raise FaultSpecError(f"--fault {spec!r}: {what} must be finite, got {text!r}")
    if not low <= value <= high:
        raise FaultSpecError(
            f"--fault {spec!r}: {what} must be in [{low:g}, {high:g}], got {text!r}"
        )
    return value


def _set_channel(scenario: FaultScenario, field: str, channel: int, value: float):
    values = list(getattr(scenario, field))
    values[channel] = value
    return replace(scenario, **{field: tuple(values)})


def parse_fault(spec: str, scenario: FaultScenario | None = None) -> FaultScenario:
    """Add the fault described by ``spec`` (see :data:`FAULT_SYNTAX`) to ``scenario``.

    Raises:
        FaultSpecError: unknown fault, channel, wrong arity or out-of-range number; the
            message quotes the spec and the allowed form.
    """
    scenario = FaultScenario() if scenario is None else scenario
    name, *fields = spec.strip().split(":")
    if name not in FAULT_SYNTAX:
        raise FaultSpecError(
            f"--fault {spec!r}: unknown fault {name!r}; expected one of {', '.join(FAULT_SYNTAX)}"
        )
    form = FAULT_SYNTAX[name]
    arity = {
        "dropout": (2,),
        "freeze": (2,),
        "saturate": (3,),
        "drift": (2, 3),
        "supply-sag": (2, 3),
        "spool-stuck": (2,),
        "cavitation": (0,),
    }[name]
    if len(fields) not in arity:
        raise FaultSpecError(f"--fault {spec!r}: expected {form}")
    time = lambda text, what="T_S": _number(text, what, spec, low=0.0)  # noqa: E731
    channel = None
    if name in ("dropout", "freeze", "saturate", "drift"):
        if fields[0] not in CHANNELS:
            raise FaultSpecError(
                f"--fault {spec!r}: unknown channel {fields[0]!r}; expected one of "
                f"{', '.join(CHANNELS)}"
            )
        channel = CHANNELS.index(fields[0])
    if name == "dropout":
        return _set_channel(scenario, "sensor_nan_from_s", channel, time(fields[1]))
    if name == "freeze":
        return _set_channel(scenario, "sensor_freeze_from_s", channel, time(fields[1]))
    if name == "saturate":
        low = _number(fields[1], "LOW", spec, allow_inf=True)
        high = _number(fields[2], "HIGH", spec, allow_inf=True)
        if not low < high:
            raise FaultSpecError(
                f"--fault {spec!r}: LOW must be below HIGH, got {low:g} >= {high:g}"
            )
        scenario = _set_channel(scenario, "sensor_low", channel, low)
        return _set_channel(scenario, "sensor_high", channel, high)
    if name == "drift":
        scenario = _set_channel(
            scenario, "sensor_drift_per_s", channel, _number(fields[1], "RATE_PER_S", spec)
        )
        onset = time(fields[2]) if len(fields) == 3 else 0.0
        return _set_channel(scenario, "sensor_drift_from_s", channel, onset)
    if name == "supply-sag":
        fraction = _number(fields[0], "FRACTION", spec, low=0.0, high=1.0)
        tau = _number(fields[2], "TAU_S", spec, low=1e-6) if len(fields) == 3 else 1.0
        return replace(
            scenario,
            supply_sag_fraction=fraction,
            supply_sag_from_s=time(fields[1]),
            supply_sag_tau_s=tau,
        )
    if name == "spool-stuck":
        t0, t1 = time(fields[0], "T0_S"), time(fields[1], "T1_S")
        if not t0 < t1:
            raise FaultSpecError(
                f"--fault {spec!r}: T0_S must be before T1_S, got {t0:g} >= {t1:g}"
            )
        return replace(scenario, spool_stuck_from_s=t0, spool_stuck_until_s=t1)
    return replace(scenario, cavitation=True)

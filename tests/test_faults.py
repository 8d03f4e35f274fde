"""Plant and sensor faults: each scenario does what its documentation says, the
controller never turns a bad reading into a NaN command, and divergence is flagged."""

import json
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import cli, gains_io
from hydrajax.closed_loop import divergence_time_s, simulate_closed_loop
from hydrajax.control.sensors import Measurement
from hydrajax.faults import (
    FAULT_SYNTAX,
    FaultScenario,
    FaultSpecError,
    min_chamber_pressure_pa,
    parse_fault,
    sensed,
    supply_pressure_pa,
)
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import SimConfig, simulate_open_loop

EFABC = gains_io.load_preset("baseline", "efabc")
PI = gains_io.load_preset("baseline", "pi")
SURFACE = plant_params_at_depth(0.0)
TS = 0.01


# slow: (11 s); all-off = nominal bit for bit stays (test_scenarios.py)
@pytest.mark.slow
def test_default_scenario_is_the_healthy_rig_to_rounding():
    ref = make_reference("sine", 1.0)
    a = simulate_closed_loop(SURFACE, EFABC, ref)
    b = simulate_closed_loop(SURFACE, EFABC, ref, faults=FaultScenario())
    # Every fault is off (onsets +inf, clips +-inf, drift 0): the same arithmetic on the
    # same numbers.  The two are separate XLA programs, each time loop compiled as one
    # function (hydrajax.xla_flags), whose sums may round differently: measured 1.6e-12 N
    # on forces of ~1e2 N over 1 s, so 1e-11 of each channel's scale is rounding, while a
    # fault that were not off would move a channel by percent.  Flags must be equal.
    for name, x, y in zip(a._fields, a, b, strict=True):
        x, y = np.asarray(x), np.asarray(y)
        if x.dtype == bool:
            np.testing.assert_array_equal(x, y, err_msg=name)
        else:
            scale = max(float(np.max(np.abs(y))), 1e-300)
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-11 * scale, err_msg=name)


# slow: (14 s)
@pytest.mark.slow
def test_dropout_is_held_and_flagged_and_never_reaches_the_command():
    ref = make_reference("sine", 1.0)
    tr = simulate_closed_loop(SURFACE, EFABC, ref, faults=parse_fault("dropout:p1s:0.5"))
    t = np.asarray(tr.t_s)
    held = np.asarray(tr.measurement_held)
    # Samples at t >= 0.5 s read NaN; the 1e-9 s guard keeps 0.5 = 50 * 0.01 on the right side.
    np.testing.assert_array_equal(held, t >= 0.5 - 1e-9)
    assert np.all(np.isfinite(np.asarray(tr.u_ma)))
    assert np.all(np.asarray(tr.finite)) and not np.any(np.asarray(tr.diverged))


def test_sensor_freeze_saturation_and_drift_follow_their_definitions():
    clean = Measurement(jnp.asarray(1e-3), jnp.asarray(8e6), jnp.asarray(7e6))
    frozen = jnp.asarray([5e-4, 6e6, 6.5e6])
    f = FaultScenario(
        sensor_freeze_from_s=(1.0, math.inf, math.inf),
        sensor_high=(math.inf, 7.5e6, math.inf),
        sensor_drift_per_s=(0.0, 0.0, 2e5),
        sensor_drift_from_s=(0.0, 0.0, 0.5),
    )
    before, carry = sensed(clean, frozen, 0.9, f)
    after, carry_after = sensed(clean, carry, 1.2, f)
    # Freeze: before the onset the carry follows the clean reading; after it, it is repeated.
    assert float(before.x_p_m) == 1e-3 and float(carry[0]) == 1e-3
    assert float(after.x_p_m) == 1e-3 and float(carry_after[0]) == 1e-3
    frozen_read, _ = sensed(Measurement(jnp.asarray(2e-3), clean[1], clean[2]), carry, 1.3, f)
    assert float(frozen_read.x_p_m) == 1e-3
    # Saturation: P_1s clipped at its full scale.
    assert float(before.p1s_pa) == 7.5e6
    # Drift: bias rate x (t - onset), exact in float64 to a few ulps of 7 MPa.
    np.testing.assert_allclose(float(after.p2s_pa), 7e6 + 2e5 * 0.7, rtol=1e-15)
    np.testing.assert_allclose(float(before.p2s_pa), 7e6 + 2e5 * 0.4, rtol=1e-15)


# slow: (113 s)
@pytest.mark.slow
def test_supply_sag_law_and_its_effect_on_the_chambers():
    f = parse_fault("supply-sag:0.8:1:0.1")
    p_s = 15e6
    assert float(supply_pressure_pa(p_s, 0.5, f)) == p_s
    # One time constant after onset: 1 - e^-1 of the drop (exact formula, float64).
    np.testing.assert_allclose(
        float(supply_pressure_pa(p_s, 1.1, f)), p_s * (1 - 0.8 * (1 - math.exp(-1))), rtol=1e-12
    )
    ref = make_reference("sine", 5.0)
    healthy = simulate_closed_loop(SURFACE, EFABC, ref)
    sagged = simulate_closed_loop(SURFACE, EFABC, ref, faults=f)
    peak = lambda tr: np.maximum(np.asarray(tr.p1c_pa), np.asarray(tr.p2c_pa))[300:].max()  # noqa: E731
    # With 3 MPa supply left the chambers can no longer reach the 7.5 MPa of the healthy run
    # (measured 3.95 vs 7.51 MPa after 3 s: the pre-sag trapped pressure decays slowly
    # through the nearly closed valve, so the peak stays above the 3 MPa supply).
    assert peak(sagged) < 0.6 * peak(healthy)
    err = lambda tr: np.abs(np.asarray(tr.force_n - tr.force_ref_n))[300:].max()  # noqa: E731
    assert err(sagged) > 10 * err(healthy)  # measured 1014 vs 18 N
    assert np.all(np.isfinite(np.asarray(sagged.u_ma)))


# slow: (41 s)
@pytest.mark.slow
def test_stuck_spool_blocks_the_force_until_it_frees():
    ref = make_reference("square", 1.0)
    tr = simulate_closed_loop(SURFACE, PI, ref, faults=parse_fault("spool-stuck:0:0.3"))
    f = np.asarray(tr.force_n)
    t = np.asarray(tr.t_s)
    # Spool at null, no flow: the force stays at its initial 0 (rounding of the equilibrium,
    # ~1e-12 N) although the reference asks 4 kN ...
    assert np.max(np.abs(f[t < 0.3 - 1e-9])) < 1e-6
    # ... and the loop tracks again once the spool moves (within 5 % of A by 0.8 s).
    assert abs(f[80] - 4000.0) < 200.0


def _open_loop_minimum_pressure(faults):
    # u = -10 mA from rest at the surface: chamber 1 is emptied into the return through the
    # 3.5 m line, and its pressure undershoots (water hammer) below 0 gauge.
    u = jnp.full(40, -10.0)
    res = simulate_open_loop(SURFACE, u, faults=faults)
    return float(jnp.min(res.outputs.p1c_pa))


# slow: the projection path with JAX autodiff (96 s)
@pytest.mark.slow
def test_cavitation_clamp_keeps_chambers_at_or_above_vapour_pressure():
    plant = plant_mod.build_plant(SURFACE)
    f = parse_fault("cavitation")
    p_min = float(min_chamber_pressure_pa(plant, f))
    assert -101_325.0 < p_min < -99_000.0  # 2 kPa abs vapour pressure at 1 atm, 0 m
    unclamped = _open_loop_minimum_pressure(None)
    clamped = _open_loop_minimum_pressure(f)
    assert unclamped < p_min  # measured -104.1 kPa: the scenario does reach vapour pressure
    assert clamped >= p_min  # projection after every substep: exact, no tolerance

    # Gradients through the clamp stay finite (max() has a one-sided, finite derivative).
    def loss(k_q):
        p = plant_params_at_depth(0.0)
        from hydrajax._pytree import replace

        p = replace(p, valve=replace(p.valve, k_q=k_q))
        res = simulate_open_loop(p, jnp.full(20, -10.0), SimConfig(), faults=f)
        return jnp.sum(res.outputs.p1c_pa) * 1e-9

    g = jax.grad(loss)(jnp.asarray(4.66e-4))
    assert np.isfinite(float(g))


# slow: its own fault program (136 s)
@pytest.mark.slow
def test_numerical_blow_up_is_flagged_with_its_time_never_silent():
    # One RK4 step per 10 ms on lines whose modes are ~1e4 rad/s: explicitly unstable.
    tr = simulate_closed_loop(
        SURFACE, PI, make_reference("sine", 1.0), config=SimConfig(n_substeps=1)
    )
    t_div = float(divergence_time_s(tr))
    assert 0.0 < t_div < 0.1  # measured 0.03 s
    d = np.asarray(tr.diverged)
    # The flag latches: False before t_div, True from it on.
    np.testing.assert_array_equal(d, np.asarray(tr.t_s) >= t_div - 1e-12)
    healthy = simulate_closed_loop(SURFACE, PI, make_reference("sine", 1.0))
    assert math.isinf(float(divergence_time_s(healthy)))


@pytest.mark.parametrize(
    "spec, words",
    [
        ("leak:p1s:1", "unknown fault 'leak'"),
        ("dropout:p3s:1", "unknown channel 'p3s'"),
        ("dropout:p1s", "expected dropout:CHANNEL:T_S"),
        ("dropout:p1s:-1", "T_S must be in [0, inf]"),
        ("freeze:x_p:nan", "T_S must be finite"),
        ("saturate:p1s:9e6:1e6", "LOW must be below HIGH"),
        ("drift:p2s:fast", "RATE_PER_S must be a number"),
        ("supply-sag:1.5:1", "FRACTION must be in [0, 1]"),
        ("supply-sag:0.5:1:0", "TAU_S must be in"),
        ("spool-stuck:2:1", "T0_S must be before T1_S"),
        ("cavitation:yes", "expected cavitation"),
    ],
)
def test_bad_fault_specs_are_rejected_with_the_spec_and_the_rule(spec, words):
    with pytest.raises(FaultSpecError) as info:
        parse_fault(spec)
    assert repr(spec) in str(info.value) and words in str(info.value)


# One valid spec per documented fault kind, and the field it must change.
EXAMPLES = {
    "dropout": ("dropout:p1s:5", "sensor_nan_from_s"),
    "freeze": ("freeze:x_p:5", "sensor_freeze_from_s"),
    "saturate": ("saturate:p1s:0:12e6", "sensor_high"),
    "drift": ("drift:p2s:2e5:3", "sensor_drift_per_s"),
    "supply-sag": ("supply-sag:0.8:1:0.1", "supply_sag_fraction"),
    "spool-stuck": ("spool-stuck:0:0.3", "spool_stuck_from_s"),
    "cavitation": ("cavitation", "cavitation"),
}


@pytest.mark.parametrize("kind", sorted(FAULT_SYNTAX))
def test_every_documented_fault_parses_and_changes_its_field(kind):
    spec, field = EXAMPLES[kind]  # a KeyError here: a documented kind without an example
    default = FaultScenario()
    parsed = parse_fault(spec)
    assert getattr(parsed, field) != getattr(default, field), spec
    # Only that fault is switched on: every other field keeps its off value.
    others = {
        f for f in FaultScenario.__dataclass_fields__ if getattr(parsed, f) != getattr(default, f)
    }
    assert others <= {
        field,
        "sensor_low",
        "sensor_drift_from_s",
        "supply_sag_from_s",
        "supply_sag_tau_s",
        "spool_stuck_until_s",
    }, (spec, others)


# slow: (15 s)
@pytest.mark.slow
def test_simulate_cli_reports_faults_and_rejects_bad_ones(capsys):
    run = ["simulate", "--depth-m", "0", "--reference", "sine", "--duration-s", "1"]
    code = cli.main([*run, "--controller", "efabc", "--fault", "dropout:p2s:0.5", "--json"])
    out, _ = capsys.readouterr()
    report = json.loads(out)
    assert code == 0 and report["faults"] == ["dropout:p2s:0.5"]
    assert report["measurement_held_samples"] == 50 and report["diverged"] is False
    code = cli.main([*run, "--controller", "pi", "--fault", "dropout:q1:1"])
    _, err = capsys.readouterr()
    assert code == 2 and "argument --fault 'dropout:q1:1'" in err and err.count("\n") == 1

"""hydrajax.health: each criterion on synthetic runs, the 10 kN limit cycle, shipped gains."""

from __future__ import annotations

import math
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io, health
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import Trajectory, simulate_closed_loop_batch
from hydrajax.physics.cylinder import CylinderParams
from hydrajax.physics.line import LineGeometry
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.physics.valve import ValveParams
from hydrajax.references import make_reference

ROOT = pathlib.Path(__file__).resolve().parents[1]
TS = 0.01
A = 4000.0


def fake_run(duration_s=5.0, reference="sine", error=None, saturated=None, estimate_offset=0.0):
    """A Trajectory whose force is the reference plus ``error(t)`` (other leaves zero)."""
    ref = make_reference(reference, duration_s)
    t = jnp.arange(ref.force_n.shape[0]) * TS
    e = jnp.zeros_like(t) if error is None else error(t)
    zeros = jnp.zeros_like(t)
    tr = Trajectory(*([zeros] * len(Trajectory._fields)))
    sat = jnp.zeros(t.shape, bool) if saturated is None else saturated(t)
    return tr._replace(
        t_s=t,
        force_ref_n=ref.force_n,
        force_n=ref.force_n + e,
        force_pipeline_n=ref.force_n + e + estimate_offset,
        saturated=sat,
        diverged=jnp.zeros(t.shape, bool),
    )


def test_clean_tracking_is_healthy_and_judges_the_last_second():
    h = health.health(fake_run(error=lambda t: 5.0 * jnp.sin(2 * jnp.pi * 0.05 * t)))
    assert h.healthy and h.reasons == ()
    # Window [4, 5) s: exact sample times (multiples of Ts), compared to rounding.
    assert h.numbers["window_start_s"] == pytest.approx(4.0, abs=1e-12)
    assert h.numbers["window_end_s"] == pytest.approx(5.0, abs=1e-12)
    assert h.numbers["window_settled"]


def test_error_rms_above_2_5_percent_of_a_is_an_oscillation():
    # RMS of a sine of amplitude a is a / sqrt(2): 150 N -> 106 N > 100 N; 130 N -> 92 N.
    loud = health.health(fake_run(error=lambda t: 150.0 * jnp.sin(2 * jnp.pi * 1.0 * t)))
    quiet = health.health(fake_run(error=lambda t: 130.0 * jnp.sin(2 * jnp.pi * 1.0 * t)))
    assert loud.numbers["oscillating"] and not quiet.numbers["oscillating"]
    # 1 Hz is below the 3-cycles-per-window floor of the spectral check: only the RMS fires.
    assert not loud.numbers["spectral_peak"]
    assert any("error RMS" in r and "2.5 % of A" in r for r in loud.reasons)


def test_a_small_fast_oscillation_is_a_spectral_peak():
    # 50 N at 5 Hz: RMS 35 N (under the RMS threshold) but a line of 50 N > 40 N = 1 % of A.
    h = health.health(fake_run(error=lambda t: 50.0 * jnp.sin(2 * jnp.pi * 5.0 * t)))
    assert not h.healthy and h.numbers["spectral_peak"] and not h.numbers["oscillating"]
    assert h.numbers["peak_hz"] == pytest.approx(5.0, abs=1e-9)  # on the 1 Hz bin grid
    # Hann + trend removal: a bin-centred line is recovered to the trend fit's leakage, < 2 %.
    assert h.numbers["peak_amplitude_n"] == pytest.approx(50.0, rel=0.02)
    small = health.health(fake_run(error=lambda t: 30.0 * jnp.sin(2 * jnp.pi * 5.0 * t)))
    assert small.healthy


def test_a_line_near_the_reference_frequency_is_not_well_above_it():
    # 50 N at 0.3 Hz (< 10 x 0.05 Hz and < 3 cycles per window): no spectral reason.
    h = health.health(fake_run(error=lambda t: 50.0 * jnp.sin(2 * jnp.pi * 0.3 * t)))
    assert not h.numbers["spectral_peak"]


def test_saturation_over_20_percent_of_the_last_second():
    def sat(fraction):
        return lambda t: t >= 5.0 - fraction - 1e-9  # the last `fraction` s saturated

    over = health.health(fake_run(saturated=sat(0.25)))
    under = health.health(fake_run(saturated=sat(0.15)))
    assert over.numbers["saturating"] and not under.numbers["saturating"]
    # 25 of the window's 100 samples (the 1e-9 guard keeps 4.75 on the saturated side).
    assert over.numbers["saturated_fraction"] == pytest.approx(0.25, abs=1e-12)
    assert any("saturated 25 %" in r for r in over.reasons)


def test_estimated_force_departing_from_the_true_one():
    off = health.health(fake_run(estimate_offset=150.0))
    on = health.health(fake_run(estimate_offset=50.0))
    assert off.numbers["estimate_departs"] and not on.numbers["estimate_departs"]
    assert off.numbers["estimate_rms_n"] == pytest.approx(150.0, rel=1e-12)  # constant offset


def test_divergence_is_reported_with_its_time():
    tr = fake_run()
    tr = tr._replace(diverged=tr.t_s >= 2.5 - 1e-9)
    h = health.health(tr)
    assert not h.healthy and h.reasons == ("diverged at t = 2.50 s",)


def test_square_window_avoids_the_edge_transient():
    # 10.5 s square: the edge at 10 s lies inside the last second's grace, so the judged
    # window is the settled second before it, [9, 10) s.
    step_ring = lambda t: jnp.where(t >= 10.0, 3000.0 * jnp.exp(-(t - 10.0) / 0.1), 0.0)  # noqa: E731
    h = health.health(fake_run(10.5, "square", error=step_ring))
    assert h.healthy and h.numbers["window_settled"]
    assert h.numbers["window_start_s"] == pytest.approx(9.0, abs=1e-12)
    assert h.numbers["window_end_s"] == pytest.approx(10.0, abs=1e-12)


def test_short_run_is_judged_on_divergence_and_saturation_only():
    # 1.5 s: every second of it lies within 1 s of the start; a 500 N transient error is
    # not called an oscillation there, saturation still is.
    big = lambda t: 500.0 * jnp.exp(-t)  # noqa: E731
    h = health.health(fake_run(1.5, error=big))
    assert h.healthy and not h.numbers["window_settled"]
    h = health.health(fake_run(1.5, error=big, saturated=lambda t: t > 0.0))
    assert not h.healthy and h.numbers["saturating"] and not h.numbers["oscillating"]


# slow: (9 s)
@pytest.mark.slow
def test_health_arrays_vmap_equals_single_runs():
    runs = [
        fake_run(),
        fake_run(estimate_offset=150.0),
        fake_run(error=lambda t: 50.0 * jnp.sin(2 * jnp.pi * 5.0 * t)),
    ]
    batch = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *runs)
    many = health.verdicts(jax.vmap(health.health_arrays)(batch))
    for one, run in zip(many, runs, strict=True):
        single = health.health(run)
        assert one.healthy == single.healthy and one.reasons == single.reasons
        # vmap and the single jit: the same arithmetic, equal to rounding of a 100-point FFT.
        for k, v in single.numbers.items():
            assert one.numbers[k] == pytest.approx(v, rel=1e-12, abs=1e-9), k


# --- simulations: the issue's limit cycle and the shipped gains --------------------------

DEPTHS_M = (0.0, 4500.0, 11000.0)
HORIZON_S = 20.0  # the paper's run; the tuned EABC rings for ~3 s after a square edge


def issue_rig():
    """The issue's rig: 63 mm bore, the Table 2 rod ratio, 10 m lines, 21 MPa, at 0 m.

    a2 keeps Table 2's a2/a1 = 1.885/2.375 (the rod is not given; the same ratio keeps the
    cylinder's asymmetry); dead volumes and everything else are Table 2's.
    """
    a1 = math.pi * 0.0315**2
    c0 = CylinderParams()
    return plant_params_at_depth(
        0.0,
        cylinder=CylinderParams(a1_m2=a1, a2_m2=a1 * float(c0.a2_m2 / c0.a1_m2)),
        line=LineGeometry(length_m=10.0),
        valve=ValveParams(p_supply_pa=21e6),
    )


def _batch_runs(gain_sets, plants, refs):
    """Every gain set (one kind) x every (plant, reference) pair, in one batched call."""
    n = len(plants)
    stacked_plants = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *(plants * len(gain_sets)))
    ctrl = jax.tree_util.tree_map(
        lambda *x: jnp.concatenate(x),
        *(broadcast_batch(g, n) for g in gain_sets),
    )
    ref = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *(refs * len(gain_sets)))
    return jax.device_get(simulate_closed_loop_batch(stacked_plants, ctrl, ref))


def _paper_cases():
    plants, refs, names = [], [], []
    for reference in ("sine", "square"):
        for depth in DEPTHS_M:
            plants.append(plant_params_at_depth(depth))
            refs.append(make_reference(reference, HORIZON_S))
            names.append(f"{reference} {depth:g} m")
    return plants, refs, names


@pytest.fixture(scope="module")
def efabc_runs():
    """Baseline and tuned EFABC on the paper's rig (6 cases) and on the issue's rig: 14 runs.

    One compile: the issue's 5 s sine is the first 5 s of a 20 s run (the loop is causal).
    """
    plants, refs, names = _paper_cases()
    plants.append(issue_rig())
    refs.append(make_reference("sine", HORIZON_S))
    names.append("issue rig sine")
    sets = [
        gains_io.load_preset("baseline", "efabc"),
        gains_io.load_gains(ROOT / "tuning/results/nominal/tuned_efabc.yaml").params,
    ]
    return _batch_runs(sets, plants, refs), names


def _row(traj, i, n_samples=None):
    return jax.tree_util.tree_map(lambda x: x[i, :n_samples], traj)


# slow: 20 s EFABC runs (25 s)
@pytest.mark.slow
def test_issue_limit_cycle_is_unhealthy(efabc_runs):
    traj, names = efabc_runs
    i = len(names) + names.index("issue rig sine")  # the tuned set is the second block
    tr = _row(traj, i, 500)  # the issue's 5 s run
    h = health.health(tr)
    assert not h.healthy and not h.numbers["diverged"] and bool(np.all(tr.finite))
    # A limit cycle of ~10 kN: 10x any tracking error, saturated most of the last second.
    assert h.numbers["error_rms_n"] > 10 * health.ERROR_RMS_FRACTION * A
    assert h.numbers["saturating"] and h.numbers["oscillating"]
    assert any(r.startswith("error RMS") for r in h.reasons)
    # The baseline gains on the same rig track it (the issue: M_e 58 N).
    base = health.health(_row(traj, names.index("issue rig sine"), 500))
    assert base.healthy, base.reasons


# slow: shares them
@pytest.mark.slow
def test_shipped_efabc_gains_are_healthy_on_the_paper_rig(efabc_runs):
    traj, names = efabc_runs
    n = len(names)
    for block, label in enumerate(("baseline", "tuned")):
        for j, name in enumerate(names[:-1]):
            h = health.health(_row(traj, block * n + j))
            assert h.healthy, (label, name, h.reasons)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["pi", "eabc"])
def test_shipped_pi_and_eabc_gains_are_healthy_on_the_paper_rig(kind):
    plants, refs, names = _paper_cases()
    sets = [gains_io.load_preset("baseline", kind)]
    if kind == "eabc":
        sets.append(gains_io.load_gains(ROOT / "tuning/results/nominal/tuned_eabc.yaml").params)
    traj = _batch_runs(sets, plants, refs)
    for i in range(len(sets) * len(names)):
        h = health.health(_row(traj, i))
        assert h.healthy, (kind, i, h.reasons)

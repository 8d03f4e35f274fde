"""The linearised loop and its margins against the nonlinear loop (docs/margins.md)."""

from __future__ import annotations

import math
import pathlib
import sys

import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax.analysis import loop, nonlinear
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import Reference
from hydrajax.simulate import SimConfig

REPO = pathlib.Path(__file__).resolve().parents[1]


def _gains(kind: str):
    return gains_io.load_gains(REPO / "tuning" / "results" / f"tuned_{kind}.yaml").params


@pytest.fixture(scope="module")
def pi_0m():
    """The shipped PI at 0 m, linearised with each spool-edge choice."""
    plant, ctrl = plant_params_at_depth(0.0), _gains("pi")
    return plant, ctrl, {e: loop.linearise_loop(plant, ctrl, 0.0, edge=e) for e in loop.floor.EDGES}


def test_rest_point_is_a_fixed_point_and_the_adaptation_is_frozen():
    blocks = loop.controller_blocks(plant_params_at_depth(0.0), _gains("efabc"), 0.0)
    u_rest_ma, memory_move = blocks.rest_residual
    assert u_rest_ma < 1e-9  # rounding of a zero command: 1e-9 mA is 6e-15 m of spool
    assert memory_move < 1e-12  # ~1e-17 measured: rounding of 1e7 Pa states
    frozen = [s for s in blocks.dropped if "adaptation frozen" in s]
    assert len(frozen) == 2 and all("theta" in s for s in frozen)


def test_the_linear_loop_drops_only_the_conserved_oil_volume(pi_0m):
    _, _, lins = pi_0m
    lin = lins["mean"]
    # One mode, w'(A - I) = 0 and w'B = 0, with a singular value of rounding size.
    assert lin.plant_dropped_singular_values.size == 1
    assert lin.plant_dropped_singular_values[0] < 1e-12
    assert loop.spectral_radius(lin.closed) < 1.0  # the shipped loop is stable


@pytest.mark.parametrize(("step_n", "edge"), [(10.0, "supply"), (-10.0, "return")])
def test_small_step_matches_the_nonlinear_loop(pi_0m, step_n, edge):
    """A 10 N step from rest: the linear loop on the side the spool opens to matches the
    simulation to 1 % of the step at every sample (measured: 0.3 % up, 0.01 % down; the
    difference is the part of the response where the spool swings back across null, which
    the one-sided model gives the other edge's slope)."""
    plant, ctrl, lins = pi_0m
    n, k0 = 150, 10  # after 0.1 s at rest: the first sample's start-up is not linearised
    r = np.zeros(n)
    r[k0:] = step_n
    ref = Reference(force_n=jnp.asarray(r), rate_n_per_s=jnp.zeros(n))
    f_nl = np.asarray(simulate_closed_loop(plant, ctrl, ref).force_n)
    f_lin = loop.step_response(lins[edge].closed, n - k0, step_n)[:, 0]
    err = np.abs(f_nl[k0:] - f_lin) / abs(step_n)
    assert np.max(err) < 0.01
    assert abs(f_lin[-1] / step_n - 1.0) < 0.01  # and it settles on the step (integral action)


def test_margins_agree_with_the_exact_closed_loop(pi_0m):
    pytest.importorskip("control")
    from hydrajax.analysis import margins

    _, _, lins = pi_0m
    m = margins.loop_margins(lins["mean"])
    assert abs(m.dc_gain - 1.0) < 1e-9  # integral action: unit DC gain to rounding
    for b in m.breaks.values():
        # python-control's -180 degree crossing and the spectral radius of the loop closed
        # with k L are two computations of one number; 1e-6 is the crossing's interpolation
        # on the 3,000-point grid.
        assert abs(b.gain_margin / b.gain_margin_exact - 1.0) < 1e-6
        # A loop whose Nyquist curve stays 1 / max|S| away from -1 keeps at least these
        # margins (the classical bounds: GM >= Ms / (Ms - 1), PM >= 2 asin(1 / (2 Ms))).
        ms = b.peak_sensitivity
        assert b.gain_margin >= ms / (ms - 1.0) * (1.0 - 1e-9)
        assert b.phase_margin_deg >= math.degrees(2.0 * math.asin(0.5 / ms)) - 1e-9
        # The disk margin is a subset of what GM and PM allow one at a time.
        assert b.disk_gain_margin <= b.gain_margin * (1.0 + 1e-6)
        assert b.disk_phase_margin_deg <= b.phase_margin_deg + 1e-6
        assert b.delay_margin_s > 0.0


def test_margins_without_python_control_say_what_to_install(monkeypatch, capsys):
    from hydrajax.cli import main

    monkeypatch.setitem(sys.modules, "control", None)  # import control raises ImportError
    code = main(
        ["margins", "--gains", str(REPO / "tuning/results/tuned_pi.yaml"), "--depth-m", "0"]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and "pip install 'hydrajax[analysis]'" in err[0]


@pytest.mark.slow
def test_predicted_margins_match_the_nonlinear_instability_at_11000_m():
    """The shipped PI at 11,000 m, the thinnest loop of the nine: the exact linear gain
    margin within 10 % of the valve-gain factor that destabilises the simulation, and the
    sampled delay margin within one substep of the delay that does."""
    from hydrajax.analysis import margins

    plant, ctrl = plant_params_at_depth(11000.0), _gains("pi")
    config = SimConfig()
    lin = loop.linearise_loop(plant, ctrl, 0.0, config)
    gm = margins.exact_gain_margins(lin.loops["valve_command"])[1]
    measured = nonlinear.gain_instability(plant, ctrl, config, (0.8 * gm, 1.25 * gm))
    assert abs(gm / measured.mid - 1.0) < 0.10  # the acceptance bound (measured: 0.2 %)
    dm = margins.sampled_delay_margin(plant, ctrl, 0.0, config)
    delay = nonlinear.delay_instability(plant, ctrl, config, guess_s=dm)
    h = config.ts_s / config.n_substeps
    assert delay.stable - h <= dm <= delay.unstable + h  # within one substep of the bracket


@pytest.mark.slow
def test_margins_cli_json(capsys):
    import json

    from hydrajax.cli import main

    pytest.importorskip("control")
    gains = str(REPO / "tuning/results/tuned_efabc.yaml")
    code = main(["margins", "--gains", gains, "--depth-m", "4500", "--json", "--no-sampled-delay"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0
    b = report["margins"]["breaks"]["valve_command"]
    assert b["gain_margin"] > 1.0 and b["phase_margin_deg"] > 0.0  # the shipped loop is stable
    assert report["frozen"]  # the adaptation and the fuzzy gains are said to be frozen

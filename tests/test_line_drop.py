"""The line-drop correction of the fed-back force (ControllerParams.line_drop_weight).

At depth the lines' laminar resistance is 7x its surface value, and the valve-port force
that the DC anchor pulls the feedback towards reads the lines' pressure drop as force.
These tests check the drop model against the simulated lines, that the correction removes
most of that error, that it is off to the bit at either parameter 0, and that the tuner
gets a gradient for both of its parameters.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax.control import backstepping as bs
from hydrajax.control.model import controller_model
from hydrajax.control.sensors import Measurement
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.scenarios import nominal_scenarios, simulate_scenarios

SHIPPED = "tuning/results/tuned_efabc.yaml"
DURATION_S = 20.0  # the sine's force zero crossing at 10 s, where the line flow peaks


@pytest.fixture(scope="module")
def deep_runs():
    """Shipped EFABC on the noise-free nominal rig at 11,000 m, 0.05 Hz sine: the
    correction off, and on at w = 0.8, corner 1 rad/s."""
    base = gains_io.load_gains(SHIPPED).params
    base = dataclasses.replace(base, line_drop_weight=0.0, line_drop_rad_per_s=0.0)
    on = dataclasses.replace(base, line_drop_weight=0.8, line_drop_rad_per_s=1.0)
    rigs = nominal_scenarios([11000.0])
    ref = make_reference("sine", DURATION_S, 0.01)
    return {
        name: jax.tree_util.tree_map(lambda x: np.asarray(x[0]), simulate_scenarios(c, rigs, ref))
        for name, c in (("off", base), ("on", on))
    }


def _chamber_force(tr, plant):
    cyl = plant.cylinder
    return float(cyl.a1_m2) * tr.p1c_pa - float(cyl.a2_m2) * tr.p2c_pa


def test_drop_model_follows_the_simulated_lines(deep_runs):
    """With the true spool, R (A1 Q1 + A2 Q2) is the valve-port force minus the chamber
    force up to one factor: the quasi-static line is a resistor."""
    tr = deep_runs["off"]
    plant = plant_params_at_depth(11000.0)
    model = controller_model(plant)
    meas = Measurement(jnp.asarray(tr.x_p_m), jnp.asarray(tr.p1s_pa), jnp.asarray(tr.p2s_pa))
    d = np.asarray(bs.line_drop_force_n(meas, jnp.asarray(tr.x_v_m), model))
    drop = tr.force_valve_port_n - _chamber_force(tr, plant)
    k = slice(100, None)  # past the first second's start-up transient
    # 0.99: the two differ only by the lines' compressibility flow, a few % of the total.
    assert np.corrcoef(d[k], drop[k])[0, 1] > 0.99
    share = np.polyfit(d[k], drop[k], 1)[0]
    # The share of the modelled drop the lines show, 0.75 here (0.84 at half stiffness:
    # part of the valve flow compresses the line oil and never reaches the chamber).
    assert 0.6 < share < 1.0
    # The drop is the large error at this depth: tens of newtons against a 4 kN sine.
    assert 30.0 < np.max(np.abs(drop)) < 80.0


def test_correction_removes_most_of_the_deep_error(deep_runs):
    """Fed-back force against the true force, and the tracking error, at 11,000 m."""
    off, on = deep_runs["off"], deep_runs["on"]
    k = slice(100, None)
    bias_off = np.max(np.abs(off.force_pipeline_n - off.force_n)[k])
    bias_on = np.max(np.abs(on.force_pipeline_n - on.force_n)[k])
    # 38 N off, 15 N on (shipped gains: the anchor hands the law the valve-port force below
    # 197 rad/s): the residue is the share mismatch (0.8 against 0.75) and the 1 rad/s
    # corner's lag at the sine's 0.31 rad/s (17 degrees, 0.3 of the drop).
    assert bias_off > 30.0
    assert bias_on < 0.5 * bias_off
    # The tracking error past the start (the first second holds the start-up transient of
    # the sine's rate step, which the 1 rad/s corner is too slow to correct).
    m_off = np.max(np.abs(off.force_n - off.force_ref_n)[k])
    m_on = np.max(np.abs(on.force_n - on.force_ref_n)[k])
    assert m_on < 0.5 * m_off  # 47 N off, 14 N on: the drop was most of the error


def test_off_at_either_zero_is_the_uncorrected_loop():
    """w = 0 or corner 0 switches the correction off exactly (d stays 0)."""
    base = gains_io.load_gains(SHIPPED).params
    rigs = nominal_scenarios([11000.0])
    ref = make_reference("square", 2.0, 0.01)
    variants = [
        dataclasses.replace(base, line_drop_weight=0.0, line_drop_rad_per_s=0.0),
        dataclasses.replace(base, line_drop_weight=0.8, line_drop_rad_per_s=0.0),
        dataclasses.replace(base, line_drop_weight=0.0, line_drop_rad_per_s=1.0),
    ]
    runs = [np.asarray(simulate_scenarios(c, rigs, ref).u_ma) for c in variants]
    np.testing.assert_array_equal(runs[0], runs[1])  # bit for bit: d_k = 0 + 0 (...)
    np.testing.assert_array_equal(runs[0], runs[2])  # bit for bit: d_k = 0 + a (0 - 0)


def test_both_parameters_get_a_gradient():
    """The tuner sees both parameters: finite, nonzero derivatives of a tracking cost."""
    base = gains_io.load_gains(SHIPPED).params
    rigs = nominal_scenarios([11000.0])
    ref = make_reference("sine", 2.0, 0.01)

    def cost(theta):
        c = dataclasses.replace(base, line_drop_weight=theta[0], line_drop_rad_per_s=theta[1])
        tr = simulate_scenarios(c, rigs, ref)
        return jnp.mean((tr.force_n - tr.force_ref_n) ** 2)

    g = np.asarray(jax.grad(cost)(jnp.array([0.8, 1.0])))
    assert np.all(np.isfinite(g))
    # Nonzero: a clip or a dead branch would give exactly 0.
    assert np.all(np.abs(g) > 0.0)

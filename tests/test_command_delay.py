"""The computation delay of the closed loop (``SimConfig.command_delay_s``)."""

from __future__ import annotations

import dataclasses
import importlib.util
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax.analysis import nonlinear
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.integrate import hold_period
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.simulate import SimConfig, check_command_delay, delay_split, switched_period_step

DATA = pathlib.Path(__file__).resolve().parent / "data"
REPO = DATA.parents[1]


def _maker():
    spec = importlib.util.spec_from_file_location("mk", DATA / "make_command_delay_zero.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("bad", [-1e-3, 0.0401, float("nan"), float("inf"), "0.01", True])
def test_bad_delay_is_a_clear_error(bad):
    with pytest.raises(ValueError, match="command_delay_s"):
        SimConfig(command_delay_s=bad)


def test_delay_limit_follows_the_period():
    SimConfig(command_delay_s=0.04)  # 4 periods of 0.01 s: the limit itself is allowed
    with pytest.raises(ValueError, match="4 sampling periods"):
        SimConfig(ts_s=0.005, command_delay_s=0.021)
    check_command_delay(0.02, jnp.asarray(0.005))  # a concrete array period is checked too


def test_delay_split_counts_whole_periods_exactly():
    # 0.03 / 0.01 is 2.9999999999999996 in floating point: still 3 periods and no rest.
    m, rest = delay_split(0.03, 0.01)
    assert int(m) == 3 and float(rest) == 0.0
    m, rest = delay_split(0.0125, 0.01)
    assert int(m) == 1 and abs(float(rest) - 0.0025) < 1e-15  # rounding of 0.0125 - 0.01


def _plant_and_state():
    plant = plant_mod.build_plant(plant_params_at_depth(4500.0))
    return plant, plant_mod.equilibrium_state(plant, jnp.asarray(1000.0))


def _hold(x, u, plant, period_s, n):
    return hold_period(plant_mod.rhs, x, u, plant, period_s, n)


def _leaves(x):
    return np.concatenate([np.ravel(v) for v in jax.tree_util.tree_leaves(x)])


def test_switch_at_the_start_is_the_plain_period_to_the_bit():
    plant, x0 = _plant_and_state()
    cfg = SimConfig(checkpoint_period=False)
    a = switched_period_step(x0, 3.0, 1.5, jnp.asarray(0.0), plant, cfg)
    b = _hold(x0, 1.5, plant, cfg.ts_s, cfg.n_substeps)
    assert np.array_equal(_leaves(a), _leaves(b))  # same substeps, same order: same bits


def test_switch_on_a_substep_boundary_is_two_plain_segments():
    plant, x0 = _plant_and_state()
    cfg = SimConfig(checkpoint_period=False)
    h = cfg.ts_s / cfg.n_substeps
    a = switched_period_step(x0, 3.0, -1.5, jnp.asarray(10 * h), plant, cfg)
    b = _hold(_hold(x0, 3.0, plant, 10 * h, 10), -1.5, plant, 30 * h, 30)
    scale = np.maximum(np.abs(_leaves(b)), 1e-12)
    # The segments' substep lengths 10h/10 and 30h/30 round differently from Ts/40 in the
    # last bit; 1e-12 relative is a few hundred roundings of the period's arithmetic.
    assert np.max(np.abs(_leaves(a) - _leaves(b)) / scale) < 1e-12


def test_switch_inside_a_substep_lands_where_asked():
    """A switch at 2.5 substeps: as accurate as a switch on the grid, and not rounded to it.

    Reference: 16x finer substeps (the switch on their grid).  A 4.5 mA command swing in
    one period is the stiffest case the loop sees; 40 substeps are then off by ~3 % of the
    period's force change with the switch on the grid, and the split substep may not do
    worse (10 % slack: the split's two RK4 steps are shorter, not less accurate).  Its
    error must also be smaller than the distance to where a switch rounded to 2 or 3
    substeps ends up, or the split would be indistinguishable from rounding.
    """
    plant, x0 = _plant_and_state()
    cfg = SimConfig(checkpoint_period=False)
    ref_cfg = dataclasses.replace(cfg, n_substeps=16 * cfg.n_substeps)
    h = cfg.ts_s / cfg.n_substeps

    def force(c, substeps):
        x = switched_period_step(x0, 3.0, -1.5, jnp.asarray(substeps * h), plant, c)
        return float(plant_mod.outputs(x, plant).force_n)

    err = {s: abs(force(cfg, s) - force(ref_cfg, s)) for s in (2.0, 2.5, 3.0)}
    assert err[2.5] <= 1.1 * max(err[2.0], err[3.0])
    mid = force(ref_cfg, 2.5)
    assert err[2.5] < min(abs(mid - force(ref_cfg, 2.0)), abs(force(ref_cfg, 3.0) - mid))


def test_zero_delay_reproduces_the_loop_before_the_delay_to_the_bit():
    """Against ``tests/data/command_delay_zero.npz``, written by the commit before the
    delay existed (``make_command_delay_zero.py``): every sample, every bit."""
    want = np.load(DATA / "command_delay_zero.npz")
    got = _maker().runs(SimConfig(command_delay_s=0.0))
    for key in want.files:
        assert np.array_equal(got[key], want[key]), key


def test_one_sample_of_delay_destabilises_the_shipped_pi_at_11000_m():
    """One full sample of delay on the shipped PI at 11,000 m: a limit cycle.  The sampled
    linear delay margin there is 9.54 ms (docs/margins.md), the delay-free loop stable."""
    ctrl = gains_io.load_gains(REPO / "tuning" / "results" / "tuned_pi.yaml").params
    plant = plant_params_at_depth(11000.0)
    ref = nonlinear.step_reference()
    runs = {
        d: np.asarray(simulate_closed_loop(plant, ctrl, ref, SimConfig(command_delay_s=d)).force_n)
        for d in (0.0, 0.01)
    }
    assert not nonlinear.unstable(runs[0.0])
    assert nonlinear.unstable(runs[0.01])
    # Unstable means a limit cycle far above the 10 N step: the force swings by more than
    # 10x the step between samples (a stable run's changes are 1e-4 of it by then).
    assert np.max(np.abs(np.diff(runs[0.01]))[-100:]) > 10.0 * nonlinear.STEP_N


@pytest.mark.parametrize(
    ("extra", "named"),
    [
        (["--command-delay-ms", "-1"], "--command-delay-ms"),
        (["--command-delay-ms", "50"], "exceeds 4 sampling periods"),
        (["--command-delay-ms", "5", "--fault", "spool-stuck:0.1:0.2"], "not with --fault"),
    ],
)
def test_simulate_refuses_a_bad_delay_in_one_line(extra, named, capsys):
    from hydrajax.cli import main

    argv = ["simulate", "--controller", "pi", "--depth-m", "0", "--reference", "sine"]
    code = main(argv + extra)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and err[0].startswith("hydrajax: error:") and named in err[0]


def test_a_config_rebuilt_with_placeholder_leaves_is_accepted():
    """``jit(...).lower`` rebuilds a SimConfig with placeholders (ArgInfo) for its leaves:
    the delay's upper bound, which needs a number for Ts, is skipped there, not raised on
    (``hydrajax bench`` lowers the tuning loss this way)."""
    cfg = SimConfig(command_delay_s=0.005)
    leaves, tree = jax.tree_util.tree_flatten(cfg)
    rebuilt = jax.tree_util.tree_unflatten(tree, [object()] * len(leaves))
    assert rebuilt.command_delay_s == 0.005  # static, kept as given

"""The robust tuning loop: resume, worst-case search, validation rigs."""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import gains_io
from hydrajax.scenarios import PLANT_COORDINATES, UncertaintyRanges
from hydrajax.tune import Stage, TuneConfig, tune
from hydrajax.tune import robust_loop as rl
from hydrajax.tune.config import RobustConfig

HORIZON_S = 0.3

TINY = TuneConfig(
    controller="pi",
    robust=RobustConfig(
        scenarios=2, validation_scenarios=3, worst_case=2, worst_case_steps=1, validation_seed=5
    ),
    stages=(Stage(HORIZON_S, 4),),
    validation_horizon_s=HORIZON_S,
    checkpoint_every=3,  # the stop at 2 is not on a checkpoint boundary
    validate_every=2,
    warmup_iterations=1,
)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """An uninterrupted tiny robust run, and the same run stopped after 2 and resumed."""
    d = tmp_path_factory.mktemp("robust")
    full = rl.optimise_robust(TINY, d / "full.yaml", progress=None)
    first = rl.optimise_robust(TINY, d / "resumed.yaml", stop_after=2, progress=None)
    second = rl.optimise_robust(TINY, d / "resumed.yaml", resume=True, progress=None)
    return {"dir": d, "full": full, "first": first, "second": second}


# slow: three tiny robust jobs: value-and-grad, validation and worst-case programs (3 min)
@pytest.mark.slow
def test_resume_gives_the_same_parameters_bit_for_bit(runs):
    # The checkpoint holds the loop state and the worst-case rigs; the fresh rigs of
    # iteration i come from fold_in(key, i): a resumed run repeats the uninterrupted one.
    assert not runs["first"].completed and runs["second"].completed
    np.testing.assert_array_equal(runs["second"].best_vector, runs["full"].best_vector)
    np.testing.assert_array_equal(runs["second"].final_vector, runs["full"].final_vector)
    assert runs["second"].worst_case == runs["full"].worst_case


# slow: the rig-coordinate gradient's compile (60 s)
@pytest.mark.slow
def test_worst_case_rigs_are_recorded_inside_the_ranges(runs):
    found = runs["full"].worst_case
    assert len(found) == TINY.robust.worst_case  # one stage: one search
    ranges = TINY.robust.uncertainty
    for w in found:
        for name in PLANT_COORDINATES:
            lo, hi = getattr(ranges, name)
            assert lo - 1e-9 * max(1.0, abs(hi)) <= w["rig"][name] <= hi + 1e-9 * max(1.0, abs(hi))
        assert np.isfinite(w["loss_start"]) and np.isfinite(w["loss_found"])


# slow: shares the three tiny jobs above
@pytest.mark.slow
def test_front_end_terms_start_where_stated_and_are_tuned(runs):
    res = runs["full"]
    assert {"w0_rad_per_s", "dc_anchor_rad_per_s", "prefilter_tau_p_s"} <= set(res.spec.names)
    assert float(res.base.dc_anchor_rad_per_s) == 10.0  # FRONTEND_START
    assert not np.array_equal(res.best_vector, res.start_vector) or res.best_iteration == 0


def test_validation_uses_fixed_rigs_of_their_own_seed():
    a = rl.validation_scenarios(TINY)
    b = rl.validation_scenarios(TINY)
    np.testing.assert_array_equal(np.asarray(a.depth_m), np.asarray(b.depth_m))
    other = dataclasses.replace(TINY, robust=dataclasses.replace(TINY.robust, validation_seed=6))
    assert not np.array_equal(
        np.asarray(a.depth_m), np.asarray(rl.validation_scenarios(other).depth_m)
    )


# slow: the rig-coordinate gradient's compile (60 s)
@pytest.mark.slow
def test_worst_case_search_climbs_and_stays_inside_the_ranges():
    # Signed-gradient ascent on the rig coordinates: the per-rig loss of the rigs found
    # is at least that of their start (the step is small against the loss's curvature
    # here, and each coordinate moves by a tenth of its range), all inside the ranges.
    config = dataclasses.replace(TINY, robust=dataclasses.replace(TINY.robust, worst_case_steps=2))
    params = rl.robust_start_params(config)
    start = rl.validation_scenarios(config)
    settings = rl.robust_settings(config)
    scales = jnp.ones(3 if config.robust.falling_sine else 2)  # one per training reference
    found, l0, l1 = rl.worst_case_search(params, start, config, HORIZON_S, scales, settings)
    assert np.all(l1 >= l0 * (1 - 1e-9))
    clipped = jax.tree_util.tree_map(np.asarray, found)
    for name in PLANT_COORDINATES:
        lo, hi = getattr(config.robust.uncertainty, name)
        v = getattr(clipped, name)
        assert np.all((v >= lo) & (v <= hi))


def test_all_off_ranges_leave_nothing_to_search():
    # With every uncertainty off but the depth, only the depth can move.
    off = UncertaintyRanges.off()
    spans = rl._spans(
        dataclasses.replace(TINY, robust=dataclasses.replace(TINY.robust, uncertainty=off))
    )
    assert spans["depth_m"] > 0 and all(v == 0.0 for k, v in spans.items() if k != "depth_m")


# slow: a tiny robust job plus its report programs (2 min)
@pytest.mark.slow
def test_tune_writes_the_robust_report(tmp_path):
    rl._simulate_jit.clear_cache()
    rl._per_rig_loss_grad.clear_cache()
    res = tune(TINY, tmp_path / "t.yaml", progress=None)
    # One program each (test_compile_once.py): the start, every validation and the report
    # run the validation rigs through one trace, the one search its per-rig gradient.
    assert rl._simulate_jit._cache_size() == 1
    assert rl._per_rig_loss_grad._cache_size() == 1
    loaded = gains_io.load_gains(tmp_path / "t.yaml")
    summary = loaded.metrics["robust_validation"]
    assert summary["rigs"] == TINY.robust.validation_scenarios
    for name in TINY.robust.specs.active:
        s = summary["specs"][name]
        assert 0.0 <= s["pass_rate"] <= 1.0 and s["limit"] == getattr(TINY.robust.specs, name)
    text = (tmp_path / "t.md").read_text()
    assert "Specs on the 3 validation rigs" in text and "Worst-case search" in text
    # Every PI parameter acts on the loss: none may have a structurally zero gradient.
    assert summary["zero_gradient"]["parameters"] == {}
    assert "Parameters the loss cannot move" in text
    assert res.completed


# slow: two more tiny robust jobs (a second seed) next to the fixture's (60-90 s)
@pytest.mark.slow
def test_multi_start_keeps_the_best_start_and_each_start_is_a_plain_run(runs, tmp_path):
    from hydrajax.tune import _multi_start, start_path
    from hydrajax.tune import optimizer as opt_mod

    cfg = dataclasses.replace(TINY, robust=dataclasses.replace(TINY.robust, starts=2))
    out = tmp_path / "multi.yaml"
    best, rows = _multi_start(cfg, out, False, None, None, None, 1)
    assert [r["seed"] for r in rows] == [TINY.seed, TINY.seed + 1]
    # Start 0 is the plain job with the same seed, bit for bit (the fixture's run).
    np.testing.assert_array_equal(
        np.load(opt_mod.checkpoint_path(start_path(out, 0)))["best_vector"],
        runs["full"].best_vector,
    )
    # The kept start has the lowest validation loss of all, and its log is the job's log.
    losses = [r["validation_loss"] for r in rows]
    kept = [r["start"] for r in rows if r["kept"]]
    assert kept == [int(np.argmin(losses))] and best.best_loss == min(losses)
    assert (
        opt_mod.log_path(out).read_text() == opt_mod.log_path(start_path(out, kept[0])).read_text()
    )

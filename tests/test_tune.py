"""Gradient tuning: transforms, loss gradient vs finite differences, divergence,
resume, reproducible metrics in the gain file, the command line.

Compiles are shared: every test that runs the loss uses the same static settings and
shapes (efabc, depths 0 / 4500 / 11,000 m, square + sine, 2 s), so ``loss_and_grad`` is
compiled once for the module.
"""

import dataclasses
import math
import os
import pathlib
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import yaml

from hydrajax import gains_io
from hydrajax._pytree import replace
from hydrajax.control.controller import CONTROLLER_KINDS
from hydrajax.control.fuzzy import U1_LIMIT, U2_LIMIT
from hydrajax.specs import SPEC_NAMES, Specs
from hydrajax.tune import Stage, TuneConfig, optimizer, report, tune
from hydrajax.tune import config as cfg
from hydrajax.tune import loss as loss_mod
from hydrajax.tune.params import (
    FRONTEND_TUNABLES,
    KAPPA_MARGIN,
    from_unconstrained,
    make_spec,
    to_unconstrained,
    tunable_names,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEPTHS = (0.0, 4500.0, 11000.0)
REFS = ("square", "sine")
HORIZON_S = 2.0
SETTINGS = loss_mod.LossSettings()  # the default job's: worst case, T = 0.1


def _leaves(p):
    return [np.asarray(x) for x in jax.tree_util.tree_leaves(p)]


def _assert_params_close(a, b, rtol, skip=()):
    """Every leaf of two ControllerParams equal to rtol (relative, absolute at 0)."""
    paths = jax.tree_util.tree_flatten_with_path(a)[0]
    for (path, x), y in zip(paths, _leaves(b), strict=True):
        name = jax.tree_util.keystr(path)
        if any(s in name for s in skip):
            continue
        x = np.asarray(x)
        np.testing.assert_allclose(y, x, rtol=rtol, atol=rtol * np.max(np.abs(x)), err_msg=name)


# --- params ---------------------------------------------------------------------------


@pytest.mark.parametrize("kind", CONTROLLER_KINDS)
def test_round_trip_of_the_baseline(kind):
    base = gains_io.load_preset("baseline", kind)
    # kappa = 1 has an infinite logit (pulled KAPPA_MARGIN inside); use an interior value.
    base = replace(base, backstepping=replace(base.backstepping, kappa=jnp.asarray(0.8)))
    z, spec = to_unconstrained(base)
    assert z.shape == (spec.size,) and np.all(np.isfinite(np.asarray(z)))
    # 1e-12: exp/log, sigmoid/logit and softplus/inverse each lose a few ulps.
    _assert_params_close(base, from_unconstrained(z, spec, base), 1e-12)


def test_kappa_at_its_end_is_pulled_inside_by_the_margin():
    base = gains_io.load_preset("baseline", "eabc")  # kappa = 1
    z, spec = to_unconstrained(base)
    back = from_unconstrained(z, spec, base)
    np.testing.assert_allclose(float(back.backstepping.kappa), 1.0 - KAPPA_MARGIN, rtol=1e-12)
    _assert_params_close(base, back, 1e-12, skip=("kappa",))


def test_any_vector_gives_valid_gains_that_round_trip():
    base = gains_io.load_preset("baseline", "efabc")
    spec = make_spec("efabc")
    rng = np.random.default_rng(0)
    for _ in range(5):
        z = jnp.asarray(rng.normal(0.0, 2.0, spec.size))
        p = from_unconstrained(z, spec, base)
        fz = p.fuzzy
        for row in np.asarray(fz.centres_in):
            assert np.all(np.diff(row) > 0)
        for c, lim in ((fz.centres_u1, U1_LIMIT), (fz.centres_u2, U2_LIMIT)):
            c = np.asarray(c)
            assert np.all(np.diff(c) > 0) and c[0] == -lim and c[-1] == lim
        # The gain file accepts it (the schema validates ranges and ordering).
        gains_io.gains_to_dict(jax.tree_util.tree_map(lambda x: np.asarray(x), p))
        # Parameters -> vector -> parameters is the identity (the vector itself is not
        # unique: the output-centre gaps have a free scale).
        z2, _ = to_unconstrained(p)
        _assert_params_close(p, from_unconstrained(z2, spec, base), 1e-12)


def test_schedule_upper_bounds_are_tunable_and_stay_above_the_lower_bounds():
    # eq. (36)'s k_max must be free, or EFABC cannot reach the k1 a tuned EABC uses.
    base = gains_io.load_preset("baseline", "efabc")
    z, spec = to_unconstrained(base)
    i1, i2 = spec.index("k1_max_per_s"), spec.index("k2_max_per_s")
    back = from_unconstrained(z, spec, base)
    # exp(log(60 - 1)) + 1 round-trips to rounding error.
    np.testing.assert_allclose(float(back.schedule.k1_max_per_s), 60.0, rtol=1e-14)
    np.testing.assert_allclose(float(back.schedule.k2_max_per_s), 1500.0, rtol=1e-14)
    low = from_unconstrained(z.at[i1].set(-20.0).at[i2].set(-20.0), spec, base)
    # exp(-20) = 2e-9, well above float64 rounding of 1 and 100: just above k_min.
    assert float(low.schedule.k1_max_per_s) > float(base.schedule.k1_min_per_s)
    assert float(low.schedule.k2_max_per_s) > float(base.schedule.k2_min_per_s)
    high = from_unconstrained(z.at[i1].set(np.log(999.0)), spec, base)
    np.testing.assert_allclose(float(high.schedule.k1_max_per_s), 1000.0, rtol=1e-14)
    bad = replace(base, schedule=replace(base.schedule, k1_max_per_s=jnp.asarray(0.5)))
    with pytest.raises(ValueError, match="k1_max_per_s"):
        to_unconstrained(bad)


def test_efabc_with_zero_delta_k_and_open_bounds_is_eabc():
    # EFABC contains EABC: Delta_k -> 0 and k_max above k gives EABC's gains,
    # whatever the fuzzy outputs are.
    from hydrajax.control.controller import scheduled_gains

    base = gains_io.load_preset("baseline", "efabc")
    big = replace(base.backstepping, k1_per_s=jnp.asarray(147.0), k2_per_s=jnp.asarray(1375.0))
    sched = replace(
        base.schedule,
        delta_k1_per_s=jnp.asarray(0.0),
        delta_k2_per_s=jnp.asarray(0.0),
        k1_max_per_s=jnp.asarray(500.0),
        k2_max_per_s=jnp.asarray(5000.0),
    )
    p = replace(base, backstepping=big, schedule=sched)
    for e3, de3 in ((0.0, 0.0), (3e6, -1e7), (-2e5, 4e6)):
        k1, k2 = scheduled_gains(jnp.asarray(e3), jnp.asarray(de3), p)
        # 147 + 0 * u1, inside the smooth bounds: moved by w exp(-d / w) with w = 1 % of
        # the interval (4.99 /s, d = 146 /s: 1e-12 /s; k2: w = 49, d = 1275: 2e-10 /s).
        np.testing.assert_allclose(float(k1), 147.0, rtol=0, atol=1e-9)
        np.testing.assert_allclose(float(k2), 1375.0, rtol=0, atol=1e-8)


def test_freeze_keeps_values_and_rejects_unknown_names():
    base = gains_io.load_preset("baseline", "efabc")
    z, spec = to_unconstrained(base, freeze=("k1_per_s", "centres_u1"))
    # The front-end terms are off (0) in the preset, so they are held as well.
    full = make_spec("efabc", FRONTEND_TUNABLES).size
    assert "k1_per_s" not in spec.names and spec.size == full - 1 - 6
    assert not set(FRONTEND_TUNABLES) & set(spec.names)
    p = from_unconstrained(z + 0.3, spec, base)
    assert float(p.backstepping.k1_per_s) == float(base.backstepping.k1_per_s)
    np.testing.assert_array_equal(np.asarray(p.fuzzy.centres_u1), np.asarray(base.fuzzy.centres_u1))
    assert float(p.backstepping.k2_per_s) != float(base.backstepping.k2_per_s)
    with pytest.raises(ValueError, match="centres_e3"):
        make_spec("eabc", freeze=("centres_e3",))
    assert set(tunable_names("pi")) == {"kp_ma_per_n", "ki_ma_per_n_s", "w0_rad_per_s"} | set(
        FRONTEND_TUNABLES
    )


# --- loss -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def problem():
    """The default job's loss on a 2 s horizon, normalised by the start's terms."""
    base = gains_io.load_preset("baseline", "efabc")
    z0, spec = to_unconstrained(base)
    batch = loss_mod.make_batch(DEPTHS, REFS, HORIZON_S)
    key = jax.random.PRNGKey(0)
    ones = jnp.ones((len(REFS), len(DEPTHS)))
    (_, aux), _ = loss_mod.loss_and_grad(z0, base, batch, ones, key, spec=spec, settings=SETTINGS)
    scales = aux.terms

    def vg(z, b=batch):
        (j, aux), g = loss_mod.loss_and_grad(
            jnp.asarray(z), base, b, scales, key, spec=spec, settings=SETTINGS
        )
        return float(j), np.asarray(g), aux

    return {"base": base, "z0": np.asarray(z0), "spec": spec, "batch": batch, "vg": vg}


# (name, element, step h in the unconstrained coordinate).  Steps from a convergence study
# (AD vs central differences at h = 1e-3, 1e-4, 5e-5, 2.5e-5): at 1e-3 truncation shows
# (k1: 1.7e-4 relative), at 1e-4 and 5e-5 all six agree with AD to < 2e-6, below that the
# loop's rounding (~1e-13 of J, divided by h) starts to show.  (w0 is left out: J depends
# on it so weakly that rounding dominates every step, see test_closed_loop_grad.py.)
FD_PARAMS = [
    ("k1_per_s", 0, 1e-4),  # backstepping gain
    ("k2_per_s", 0, 1e-4),  # spool-loop gain
    ("centres_e3", 4, 1e-4),  # fuzzy input centre
    ("centres_u1", 2, 1e-4),  # fuzzy output centre (a gap of u1)
    ("lambda2", 0, 1e-4),  # adaptation rate of theta5
    ("delta_k1_per_s", 0, 1e-4),  # scheduling rate of k1
]


# slow: the default loss's value-and-grad plus finite differences (61 s); the closed loop's
# gradient against central differences stays (test_closed_loop_grad.py [k1])
@pytest.mark.slow
def test_loss_gradient_matches_central_differences(problem):
    vg, z0, spec = problem["vg"], problem["z0"], problem["spec"]
    j0, g, aux = vg(z0)
    assert abs(math.exp(j0) - 1.0) < 1e-3  # normalised by the start (kappa margin aside)
    assert int(aux.n_diverged) == 0
    for name, element, h in FD_PARAMS:
        i = spec.index(name, element)

        def fd(step, i=i):
            e = np.zeros_like(z0)
            e[i] = step
            return (vg(z0 + e)[0] - vg(z0 - e)[0]) / (2 * step)

        fd_h, fd_h2 = fd(h), fd(h / 2)
        assert g[i] != 0.0, name
        # Converged: halving h changes the estimate far less than the tolerance.
        assert abs(fd_h - fd_h2) <= 2e-5 * abs(g[i]), (name, fd_h, fd_h2)
        # Acceptance: rel 1e-4 (truncation ~h^2 ~ 1e-8, rounding ~1e-13 / h ~ 1e-9).
        np.testing.assert_allclose(g[i], fd_h2, rtol=1e-4, err_msg=name)


# slow: compiles the one-program value-and-grad next to the staged one (38-180 s)
@pytest.mark.slow
def test_staged_gradient_equals_one_program_autodiff(problem):
    # loss_and_grad runs as three programs and pulls back only the controller's start state
    # and the parameter copies (tune/loss.py); jax.value_and_grad of the one-program
    # objective differentiates through everything.  They must agree, w0 included (the ESO
    # bandwidth reaches J through the front-end matrices built in the start, and is the
    # one parameter the finite-difference test above cannot check).  Two XLA programs, so
    # rounding lifted by the loop (README Findings 5): measured on this 2 s problem J 3e-10,
    # the gradient 8e-9 and its w0 element 4e-8 relative (5e-12 / 5e-11 at 0.5 s), the size
    # of the loss's response to a 1e-15 change of its inputs.  With the fitted truth lines
    # the w0 element is -2.2e-5 (1.5e-5 of the gradient norm) and differs by
    # 2.7e-4 relative, while a 1e-15 relative change of z moves it by up to 1.1e-3 in either
    # program: rounding, again.  Asserted at 1e-8 of J, 1e-7 of the gradient norm and 1e-2
    # of w0's element (10x that sensitivity); a dropped dependency would be O(1).
    base, z0, spec, batch = problem["base"], problem["z0"], problem["spec"], problem["batch"]
    scales = jnp.ones((len(REFS), len(DEPTHS)))  # any fixed scales, the same for both
    key = jax.random.PRNGKey(0)
    (j_staged, _), g_staged = loss_mod.loss_and_grad(
        jnp.asarray(z0), base, batch, scales, key, spec=spec, settings=SETTINGS
    )
    fused = jax.jit(
        jax.value_and_grad(
            lambda z: loss_mod.objective(z, base, batch, scales, key, spec, SETTINGS)[0]
        )
    )
    j_fused, g_fused = fused(jnp.asarray(z0))
    g_staged, g_fused = np.asarray(g_staged), np.asarray(g_fused)
    assert abs(float(j_staged) - float(j_fused)) <= 1e-8 * abs(float(j_fused))
    assert np.linalg.norm(g_staged - g_fused) <= 1e-7 * np.linalg.norm(g_fused)
    i = spec.index("w0_rad_per_s", 0)
    assert g_fused[i] != 0.0
    np.testing.assert_allclose(g_staged[i], g_fused[i], rtol=1e-2)
    print(
        "rel dJ",
        abs(float(j_staged) / float(j_fused) - 1),
        "rel dgrad",
        np.linalg.norm(g_staged - g_fused) / np.linalg.norm(g_fused),
        "w0",
        g_staged[i],
        g_fused[i],
    )


# slow: shares that loss
@pytest.mark.slow
def test_divergence_gives_a_large_finite_loss_and_finite_gradients(problem):
    vg, z0, spec = problem["vg"], problem["z0"], problem["spec"]
    batch = problem["batch"]
    # A plant that RK4 cannot integrate (the piston mode at 7e6 rad/s, 0.25 ms steps):
    # its states overflow to inf/NaN inside the scan, at 0 m only.
    cyl = batch.plants.cylinder
    bad = replace(cyl, mass_kg=jnp.asarray(cyl.mass_kg).at[0].set(1e-6))
    broken = batch._replace(plants=replace(batch.plants, cylinder=bad))
    j, g, aux = vg(z0, broken)
    div = np.asarray(aux.diverged)
    assert div[:, 0].all() and not div[:, 1:].any() and int(aux.n_diverged) == 2
    assert math.isfinite(j) and j > 10.0  # the penalty dominates the soft worst case
    assert np.all(np.isfinite(g))
    assert np.all(np.isfinite(np.asarray(aux.terms)))
    # The healthy depths still contribute a gradient.
    assert np.any(g != 0.0)
    # A gain that makes the loop unstable (k1 x 1e4, saturating limit cycle) is costly
    # (measured: 2.6 x the start's loss) but finite, with finite gradients.
    z = z0.copy()
    z[spec.index("k1_per_s")] += math.log(1e4)
    j, g, aux = vg(z)
    assert math.isfinite(j) and j > math.log(1.5) and np.all(np.isfinite(g))


def test_reductions_bracket_the_mean_and_the_max():
    terms = jnp.asarray([[1.0, 2.0, 4.0], [1.0, 2.0, 4.0]])
    ones = jnp.ones_like(terms)
    mean = loss_mod.reduce_terms(terms, ones, dataclasses.replace(SETTINGS, reduction="mean"))[0]
    np.testing.assert_allclose(float(mean), math.log(7.0 / 3.0), rtol=1e-14)
    worst = float(loss_mod.reduce_terms(terms, ones, SETTINGS)[0])
    assert math.log(7.0 / 3.0) < worst <= math.log(4.0)
    cold = dataclasses.replace(SETTINGS, temperature=1e-3)
    # T -> 0: the max, less T log(D) (the soft max is normalised by the count).
    np.testing.assert_allclose(
        float(loss_mod.reduce_terms(terms, ones, cold)[0]),
        math.log(4.0) - 1e-3 * math.log(3),
        rtol=1e-6,
    )


# --- config ---------------------------------------------------------------------------


def test_robust_config_file_is_the_builtin_main_job():
    # `hydrajax tune` without --config runs default_config(); tuning/robust.yaml is it.
    assert cfg.load_config(ROOT / "tuning" / "robust.yaml") == cfg.default_config()
    c = cfg.default_config("pi")
    # the robust job tunes PI's w0 too; the line-drop terms stay off for PI (ROBUST_FREEZE)
    assert c.robust is not None and c.freeze == ("line_drop_weight", "line_drop_rad_per_s")
    assert cfg.config_from_dict(yaml.safe_load(cfg.dump_config(c))) == c


def test_efabc_main_job_trains_below_the_stated_bulk_modulus_and_nowhere_else():
    from hydrajax.scenarios import UncertaintyRanges

    stated = UncertaintyRanges()
    trained = cfg.default_config().robust.uncertainty
    # model.md §15's 0.7 lowered by the margin, exactly (the YAML says 0.62, not 0.6199...).
    assert trained.beta_scale == (0.62, stated.beta_scale[1])
    assert dataclasses.replace(trained, beta_scale=stated.beta_scale) == stated
    # EABC and PI keep the stated ranges (``experiments/beta_margin_study.py`` measured no
    # gain for EABC).
    for kind in ("eabc", "pi"):
        assert cfg.default_config(kind).robust.uncertainty == stated
    # A rig whose ratio starts low keeps a positive bound: at most half of it is taken off.
    low = dataclasses.replace(stated, beta_scale=(0.1, 1.0))
    assert cfg.training_ranges(low, "efabc").beta_scale == (0.05, 1.0)


@pytest.mark.parametrize(
    ("doc", "key"),
    [
        ({"robust": {"scenaros": 8}}, "robust.scenaros"),
        ({"robust": {"scenarios": 0}}, "robust.scenarios"),
        ({"robust": {"risk": "max"}}, "robust.risk"),
        ({"robust": {"cvar_alpha": 1.5}}, "robust.cvar_alpha"),
        ({"robust": {"specs": {"overshot_pct": 5}}}, "robust.specs.overshot_pct"),
        ({"robust": {"uncertainty": {"beta_scale": [1.3, 0.7]}}}, "robust.uncertainty.beta_scale"),
        ({"robust": {"specs": {n: None for n in SPEC_NAMES}}}, "robust.specs"),
    ],
)
def test_robust_config_errors_name_the_key(doc, key):
    with pytest.raises(cfg.ConfigError) as e:
        cfg.config_from_dict(doc)
    assert key in str(e.value), str(e.value)


def test_default_config_file_is_the_builtin_default():
    # tuning/three_depths.yaml is the nominal job (the ideal rig, three depths).
    assert cfg.load_config(ROOT / "tuning" / "three_depths.yaml") == TuneConfig()
    text = cfg.dump_config(TuneConfig())
    assert cfg.config_from_dict(yaml.safe_load(text)) == TuneConfig()


@pytest.mark.parametrize(
    ("doc", "key"),
    [
        ({"learnig_rate": 0.1}, "learnig_rate"),
        ({"depths_m": [0, "deep"]}, "depths_m[1]"),
        ({"stages": [{"horizon_s": 2.0, "iterations": 0}]}, "stages[0].iterations"),
        ({"stages": [{"horizon_s": 2.0, "iters": 3}]}, "stages[0].iters"),
        ({"reduction": "median"}, "reduction"),
        ({"references": ["sine"]}, "reference_weights"),
        ({"temperature": float("nan")}, "temperature"),
    ],
)
def test_config_errors_name_the_key(doc, key):
    with pytest.raises(cfg.ConfigError) as e:
        cfg.config_from_dict(doc, "x.yaml")
    assert e.value.key == key and key in str(e.value) and "x.yaml" in str(e.value)


def test_scale_iterations_keeps_proportions():
    c = cfg.scale_iterations(TuneConfig(), 49)
    assert c.total_iterations == 49 and all(s.iterations >= 1 for s in c.stages)
    assert [s.horizon_s for s in c.stages] == [s.horizon_s for s in TuneConfig().stages]


# --- loop: resume, files --------------------------------------------------------------

TINY = TuneConfig(
    stages=(Stage(HORIZON_S, 4),),
    validation_horizon_s=HORIZON_S,
    checkpoint_every=3,  # the stop at 2 is not on a checkpoint boundary
    validate_every=2,
    warmup_iterations=1,
)


@pytest.fixture(scope="module")
def resumed(tmp_path_factory, problem):
    """An uninterrupted tiny run, and the same run stopped after 2 iterations and resumed."""
    del problem  # shares its compiled loss
    d = tmp_path_factory.mktemp("tune")
    full = optimizer.optimise(TINY, d / "full.yaml", progress=None)
    first = tune(TINY, d / "resumed.yaml", stop_after=2, progress=None)
    interrupted = gains_io.load_gains(d / "resumed.yaml")
    second = tune(TINY, d / "resumed.yaml", resume=True, progress=None)
    return {"dir": d, "full": full, "first": first, "interrupted": interrupted, "second": second}


# slow: a tiny tuning job run whole and resumed (81 s)
@pytest.mark.slow
def test_resume_gives_the_same_parameters(resumed):
    full, first, second = resumed["full"], resumed["first"], resumed["second"]
    assert not first.completed and first.optimisation.iterations_done == 2
    # The interrupted run left its best-so-far as a partial gain file.
    assert resumed["interrupted"].partial and resumed["interrupted"].metrics == {}
    res = second.optimisation
    assert second.completed and res.iterations_done == 4
    # Bit-for-bit in practice; 1e-12 is the acceptance.
    np.testing.assert_allclose(res.final_vector, full.final_vector, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(res.best_vector, full.best_vector, rtol=1e-12, atol=1e-12)
    assert [h["loss"] for h in res.history] == pytest.approx([h["loss"] for h in full.history])
    rows = (resumed["dir"] / "resumed.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 and rows[0].startswith("iteration,stage,horizon_s,loss")
    assert not any("nan" in r.lower() for r in rows)
    # The loss went down, and the best validated point is what the file holds.
    assert res.best_loss < 1.0


# slow: shares it (4 s)
@pytest.mark.slow
def test_same_config_and_seed_give_bit_identical_results(resumed, tmp_path):
    # Determinism: the loop has no hidden state (the PRNG key and Adam moments are
    # in the checkpointed carry), so a second run on the same machine repeats every float.
    again = optimizer.optimise(TINY, tmp_path / "again.yaml", progress=None)
    full = resumed["full"]
    np.testing.assert_array_equal(again.best_vector, full.best_vector)
    np.testing.assert_array_equal(again.final_vector, full.final_vector)
    assert [h["loss"] for h in again.history] == [h["loss"] for h in full.history]
    assert [h["grad_norm"] for h in again.history] == [h["grad_norm"] for h in full.history]


def _interrupt_then_resume(resumed, monkeypatch, name, suffixes, target, attr, replacement):
    """Copy the finished run's files to ``name.*``, resume it with ``target.attr`` patched
    to ``replacement`` (which interrupts): the best gains must be on disk, marked partial,
    and a second --resume must finish with the uninterrupted run's gains."""
    import shutil

    d = resumed["dir"]
    for suffix in suffixes:
        shutil.copy(d / f"resumed{suffix}", d / f"{name}{suffix}")
    with monkeypatch.context() as m:
        m.setattr(target, attr, replacement)
        with pytest.raises(KeyboardInterrupt):
            tune(TINY, d / f"{name}.yaml", resume=True, progress=None)
    partial = gains_io.load_gains(d / f"{name}.yaml")
    assert partial.partial and partial.metrics == {}
    done = tune(TINY, d / f"{name}.yaml", resume=True, progress=None)
    assert done.completed and not gains_io.load_gains(d / f"{name}.yaml").partial
    np.testing.assert_array_equal(
        done.optimisation.best_vector, resumed["second"].optimisation.best_vector
    )


# slow: two interrupted copies of that job (19 s)
@pytest.mark.slow
def test_interrupt_while_writing_the_report_keeps_a_partial_file(resumed, monkeypatch):
    # SIGTERM after the last iteration (the report's 20 s metric runs take seconds): the
    # checkpoint is final, so the best gains must still land on disk, marked partial, and
    # --resume must then finish the report with the same gains.
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    _interrupt_then_resume(
        resumed,
        monkeypatch,
        "late",
        (".yaml", ".ckpt.npz", ".csv"),
        report,
        "write_report",
        interrupted,
    )


# slow: two interrupted copies of that job (19 s)
@pytest.mark.slow
def test_interrupt_during_the_final_checkpoint_keeps_a_partial_file(resumed, monkeypatch):
    # SIGTERM can land after the last iteration, while the loop writes its final checkpoint
    # (seen in CI once iterations got fast): the best gains must still reach the disk.  No
    # gain file is copied: the one on disk must be the handler's.
    real_save = optimizer.save_checkpoint
    calls = []

    def interrupted_once(*args, **kwargs):
        calls.append(1)
        if len(calls) == 1:
            raise KeyboardInterrupt
        return real_save(*args, **kwargs)

    _interrupt_then_resume(
        resumed,
        monkeypatch,
        "final",
        (".ckpt.npz", ".csv"),
        optimizer,
        "save_checkpoint",
        interrupted_once,
    )
    # The interrupted write, then the handler's (the finishing resume runs unpatched).
    assert len(calls) == 2


# slow: a tiny tuning job run whole and resumed (81 s)
@pytest.mark.slow
def test_resume_refuses_a_checkpoint_of_another_config(resumed):
    other = cfg.replace(TINY, learning_rate=0.01)
    with pytest.raises(ValueError, match="different config"):
        optimizer.optimise(other, resumed["dir"] / "resumed.yaml", resume=True, progress=None)


# slow: shares it (4 s)
@pytest.mark.slow
def test_gain_file_metrics_are_reproducible(resumed):
    path = resumed["dir"] / "resumed.yaml"
    loaded = gains_io.load_gains(path)
    assert not loaded.partial and loaded.params.kind == "efabc"
    prov = loaded.provenance
    assert prov["depths_m"] == list(DEPTHS) and prov["references"] == list(REFS)
    assert prov["iterations"] == 4 and prov["seed"] == 0 and "config" in prov
    assert math.isfinite(prov["loss_value"])
    recorded = loaded.metrics
    after, _ = report.depth_metrics(loaded.params, DEPTHS)
    before, _ = report.depth_metrics(gains_io.load_preset("baseline", "efabc"), DEPTHS)
    for depth in DEPTHS:
        key = report.depth_key(depth)
        for when, fresh in (("after", after), ("before", before)):
            for ref, indices in fresh[key].items():
                for name, value in indices.items():
                    rec = recorded[key][when][ref][name]
                    if isinstance(value, bool | str) or math.isinf(value):
                        assert rec == value, (key, when, ref, name)
                    else:
                        # Acceptance: 1e-9 relative (the same inputs give the same bits).
                        assert rec == pytest.approx(value, rel=1e-9, abs=1e-12), (key, ref, name)
    d = resumed["dir"]
    for f in ("resumed.md", "resumed_loss.png", "resumed_square.png", "resumed_sine.png"):
        assert (d / f).stat().st_size > 0
    assert "| 4500 m | after |" in (d / "resumed.md").read_text()


# --- command line ---------------------------------------------------------------------


def _tune_command() -> list[str]:
    """``hydrajax tune`` through the package entry point (the same path as the console script)."""
    return [sys.executable, "-m", "hydrajax", "tune"]


# slow: a `hydrajax tune --quick` subprocess: imports, 2-device compiles, report (95 s)
@pytest.mark.slow
def test_cli_quick_writes_a_loadable_gain_file(tmp_path):
    out = tmp_path / "quick.yaml"
    env = {**os.environ, "JAX_PLATFORMS": "cpu"}
    proc = subprocess.run(
        [*_tune_command(), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,  # a hang guard, not a speed check: cold compiles on 2 cores take minutes
        env=env,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "nan" not in (proc.stdout + proc.stderr).lower()
    loaded = gains_io.load_gains(out)
    assert loaded.params.kind == "efabc" and not loaded.partial
    # The robust main job: ideal-rig indices per depth plus each spec on validation rigs.
    assert set(loaded.metrics) == {report.depth_key(d) for d in DEPTHS} | {"robust_validation"}
    assert set(loaded.metrics["robust_validation"]["specs"]) == set(Specs().active)
    # The front end was tuned: the DC anchor and the pre-filters are on in the file.
    assert float(loaded.params.dc_anchor_rad_per_s) > 0


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller: efabc\nlearnig_rate: 0.1\n")
    proc = subprocess.run(
        [*_tune_command(), "--config", str(bad), "--out", str(tmp_path / "x.yaml")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "learnig_rate" in lines[0] and "error" in lines[0]


# slow: compiles the loss gradient at two depth counts (34 s)
@pytest.mark.slow
def test_new_parameter_values_and_depths_reuse_the_compiled_gradient(xla_compiles):
    # No retracing in the hot path.  The tuning loop calls loss_and_grad with a
    # new vector every iteration (and the CLI may pass other depths of the same count):
    # both are array values, so its three programs are traced and compiled once.
    base = loss_mod.canonical(gains_io.load_preset("baseline", "efabc"))
    z0, spec = to_unconstrained(base, "efabc")
    ones = jnp.ones((len(REFS), len(DEPTHS)))
    key = jax.random.PRNGKey(0)
    batch = loss_mod.make_batch(DEPTHS, REFS, 0.1)
    other = loss_mod.make_batch((1000.0, 2000.0, 3000.0), REFS, 0.1)
    vectors = (z0 + 0.01, z0 - 0.02)  # made before counting (each is one small program)
    loss_mod.loss_and_grad(z0, base, batch, ones, key, spec=spec, settings=SETTINGS)
    assert len(xla_compiles) >= 3  # the three stages compiled on the first call
    before = len(xla_compiles)
    for z, b in zip(vectors, (batch, other), strict=True):
        (_, aux), g = loss_mod.loss_and_grad(z, base, b, ones, key, spec=spec, settings=SETTINGS)
        assert np.all(np.isfinite(np.asarray(g)))
    assert len(xla_compiles) == before


def test_a_gain_file_given_as_config_is_named_as_such(capsys, tmp_path):
    gains = tmp_path / "gains.yaml"
    gains_io.save_gains(gains, gains_io.load_preset("baseline", "efabc"))
    from hydrajax import cli

    code = cli.main(["tune", "--config", str(gains), "--out", str(tmp_path / "x.yaml")])
    _, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1
    assert "this is a gain file" in err and "not a tuning config" in err and "gains.yaml" in err


def test_tune_lists_every_file_it_wrote(tmp_path):
    from hydrajax.cli.tune import written_files

    made = {n: tmp_path / n for n in ("t.yaml", "t.md", "t.csv", "a.png", "b.png", "c.png")}
    for p in made.values():
        p.write_text("x")
    paths = {
        "yaml": made["t.yaml"],
        "markdown": made["t.md"],
        "log": made["t.csv"],
        "checkpoint": tmp_path / "t.ckpt.npz",  # not written by a short job
        "plots": {"loss": made["a.png"], "square": made["b.png"], "sine": made["c.png"]},
    }
    assert written_files(paths) == [made[n] for n in ("t.yaml", "t.md", "t.csv")] + [
        made[n] for n in ("a.png", "b.png", "c.png")
    ]


_REPORT_DEVICES = """
import json, runpy, sys
import jax
import hydrajax.cli.tune as cli_tune

def report(args):  # instead of tuning: what the job would run on
    print(json.dumps({"local_devices": jax.local_device_count(), "devices": args.devices}))
    return 0

cli_tune.run_tune = report
if sys.argv[1] == "script":
    sys.argv = ["tuning/tune_efabc.py", "--quick"]
    sys.path.insert(0, "tuning")  # what `python tuning/tune_efabc.py` puts first
    runpy.run_path("tuning/tune_efabc.py", run_name="__main__")
else:
    from hydrajax.cli import main
    raise SystemExit(main(["tune", "--quick"]))
"""


def test_tuning_script_uses_the_same_devices_as_the_cli():
    # tuning/tune_efabc.py once went through cli_tune.main, which skipped the CLI's
    # one-host-device-per-core start, so it ran on one device where `hydrajax tune` used
    # two.  Both now enter through hydrajax.cli.main; the job itself is replaced by a
    # report of the devices it would get (no compile), in fresh interpreters (the device
    # count is fixed when JAX starts).
    env = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"}
    seen = {}
    for entry in ("script", "cli"):
        proc = subprocess.run(
            [sys.executable, "-c", _REPORT_DEVICES, entry],
            capture_output=True,
            text=True,
            timeout=300,
            cwd=ROOT,
            env=env,
        )
        assert proc.returncode == 0, proc.stderr[-2000:]
        seen[entry] = proc.stdout.strip().splitlines()[-1]
    assert seen["script"] == seen["cli"], seen
    cores = len(os.sched_getaffinity(0))
    assert f'"local_devices": {cores}' in seen["cli"], seen

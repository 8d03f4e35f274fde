"""Calibration from logs: the solver, the covariance, the command's contract."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from test_logs import BAD_LOGS

from hydrajax import cli, logs, rig
from hydrajax.simulate import SimConfig, simulate_open_loop
from hydrajax.studies import calibrate as cal


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_levenberg_marquardt_finds_an_exponential_decay_to_rounding():
    # y = a exp(-b t), noise-free: the minimum is the truth, residual 0 (Gauss-Newton's
    # quadratic convergence takes it to rounding within a handful of steps).
    t = np.linspace(0.0, 2.0, 40)
    a, b = 3.0, 1.7
    y = a * np.exp(-b * t)

    def residuals(z):
        return np.exp(z[0]) * np.exp(-np.exp(z[1]) * t) - y

    def jacobian(z):
        e = np.exp(-np.exp(z[1]) * t)
        return np.stack([np.exp(z[0]) * e, -np.exp(z[0]) * e * t * np.exp(z[1])], axis=1)

    z, steps = cal.levenberg_marquardt(residuals, jacobian, np.log([1.0, 0.5]))
    np.testing.assert_allclose(np.exp(z), [a, b], rtol=1e-10)  # rounding, not tolerance
    assert 0 < steps <= 50


def _ideal_log(truth: rig.Rig, u: np.ndarray, noise_pa: float, seed: int) -> logs.Log:
    plant = cal.plant_of(truth, (), (), 0.0)
    out = simulate_open_loop(plant, jnp.asarray(u), SimConfig()).outputs
    rng = np.random.default_rng(seed)
    n = u.shape[0]
    return logs.Log(
        t_s=np.arange(n) * 0.01,
        u_ma=u,
        x_p_m=np.asarray(out.x_p_m) + rng.normal(0.0, 0.5e-6, n),
        p1s_pa=np.asarray(out.p1s_pa) + rng.normal(0.0, noise_pa, n),
        p2s_pa=np.asarray(out.p2s_pa) + rng.normal(0.0, noise_pa, n),
    )


# slow: compiles the residual and Jacobian programs of a fit (~40 s); the solver, the argument
# and log refusals stay
@pytest.mark.slow
def test_calibration_recovers_two_parameters_within_three_standard_errors():
    # Valve steps on a rig with 15 % less bulk modulus and a 6 % stronger valve, 10 kPa
    # pressure noise, 2 s: both found to well under 5 %, the truth inside 3 s.e. (the
    # covariance is right only if the truth falls there ~99.7 % of the time).
    nominal = rig.Rig()
    truth = cal.with_values(
        nominal, {"fluid.beta_e_scale": 0.85, "valve.k_q": float(nominal.valve.k_q) * 1.06}
    )
    t = np.arange(200) * 0.01
    u = 0.1 * np.where(np.mod(t, 1.0) < 0.5, 1.0, -1.0)
    log = _ideal_log(truth, u, 1e4, seed=5)
    res = cal.calibrate(nominal, 0.0, [log], ["fluid.beta_e_scale", "valve.k_q"])
    for name in ("fluid.beta_e_scale", "valve.k_q"):
        true = cal.rig_value(truth, name)
        fit, se = res["fitted"][name], res["standard_error"][name]
        assert abs(fit - true) < 0.05 * true
        assert abs(fit - true) < 3.0 * se, (name, fit, true, se)
    # The fitted rig file holds the values, and the residual came down to the noise.
    assert res["rig"].beta_e_scale == res["fitted"]["fluid.beta_e_scale"]
    rms = res["residual_rms"]["p1s_pa"]
    assert rms[1] < rms[0] and rms[1] == pytest.approx(1e4, rel=0.2)  # 200 samples: ~10 %


# slow: another fit's programs (~30 s)
@pytest.mark.slow
def test_a_constant_command_is_reported_not_identifiable():
    # The rig at rest under u = 0: every sensitivity is exactly zero (the state never
    # leaves the equilibrium), so nothing may be "fitted".
    u = np.zeros(100)
    log = _ideal_log(rig.Rig(), u, 1e4, seed=6)
    res = cal.calibrate(rig.Rig(), 0.0, [log], ["fluid.beta_e_scale", "valve.k_q"])
    assert not any(res["identifiable"].values())
    assert any("valve.k_q" in p for p in res["problems"])
    assert res["fitted"]["valve.k_q"] == pytest.approx(float(rig.Rig().valve.k_q), rel=1e-12)


def _good_log(path):
    t = np.arange(20) * 0.01
    logs.write_log(
        path,
        logs.Log(t_s=t, u_ma=0 * t, x_p_m=0 * t, p1s_pa=0 * t + 7.5e6, p2s_pa=0 * t + 7.5e6),
    )


@pytest.mark.parametrize(("text", "expected"), BAD_LOGS.values(), ids=BAD_LOGS.keys())
def test_calibrate_refuses_a_bad_log_with_exit_2_naming_the_row(capsys, tmp_path, text, expected):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    rig.save_rig(tmp_path / "r.yaml", rig.Rig())
    code, _, err = run(
        capsys, "calibrate", "--rig", str(tmp_path / "r.yaml"), "--log", str(path),
        "--fit", "valve.k_q", "--out", str(tmp_path / "fit.yaml"),
    )  # fmt: skip
    assert code == 2 and err.count("\n") == 1 and expected in err, err


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ({"fit": "valve.kq"}, "did you mean 'valve.k_q'"),
        ({"fit": "valve.k_q,valve.k_q"}, "listed twice"),
        ({"fit": "cylinder.f_external_n"}, "cannot be fitted"),
        ({"out": "fit.txt"}, "--out"),
        ({"rig": "missing.yaml"}, "--rig"),
        ({"log": "missing.csv"}, "cannot read log"),
        ({"plot": "fit.jpg"}, "--plot"),
    ],
)
def test_calibrate_refuses_bad_arguments_in_one_line(capsys, tmp_path, change, named):
    rig.save_rig(tmp_path / "r.yaml", rig.Rig())
    _good_log(tmp_path / "ok.csv")
    args = {"rig": "r.yaml", "log": "ok.csv", "fit": "valve.k_q", "out": "fit.yaml"} | change
    argv = ["calibrate"]
    for key in ("rig", "log", "out"):
        argv += [f"--{key}", str(tmp_path / args[key])]
    argv += ["--fit", args["fit"]]
    if "plot" in args:
        argv += ["--plot", str(tmp_path / args["plot"])]
    code, _, err = run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and named in err, err


def test_a_zero_start_without_a_default_is_refused():
    r = dataclasses.replace(rig.Rig(), valve=dataclasses.replace(rig.Rig().valve, k_q=0.0))
    t = np.arange(5) * 0.01
    log = logs.Log(t_s=t, u_ma=0 * t, x_p_m=0 * t, p1s_pa=0 * t + 7e6, p2s_pa=0 * t + 8e6)
    with pytest.raises(cal.CalibrationError, match="positive start"):
        cal.calibrate(r, 0.0, [log], ["valve.k_q"])


def test_plant_of_sets_the_fitted_keys_and_nothing_else():
    names = ("fluid.beta_e_scale", "cylinder.f_coulomb_n", "line.length_m")
    p = cal.plant_of(rig.Rig(), names, jnp.asarray([0.9, 50.0, 4.0]), 0.0)
    ref = rig.Rig().plant_params(0.0)
    assert float(p.fluid.beta_e_pa) == pytest.approx(0.9 * float(ref.fluid.beta_e_pa), rel=1e-15)
    assert float(p.cylinder.f_coulomb_n) == 50.0 and float(p.line.length_m) == 4.0
    assert float(p.cylinder.a1_m2) == float(ref.cylinder.a1_m2)
    # with_values is plant_of's file-side twin: the same plant from the edited rig file.
    edited = cal.with_values(rig.Rig(), dict(zip(names, (0.9, 50.0, 4.0), strict=True)))
    q = edited.plant_params(0.0)
    leaves = zip(jax.tree_util.tree_leaves(p), jax.tree_util.tree_leaves(q), strict=True)
    assert all(np.allclose(a, b, rtol=1e-15, atol=0) for a, b in leaves)

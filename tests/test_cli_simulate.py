"""``hydrajax simulate``: JSON contract, agreement with the library, one-line errors."""

import json
import pathlib

import numpy as np
import pytest

from hydrajax import cli, gains_io, metrics
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference

ROOT = pathlib.Path(__file__).resolve().parents[1]


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# slow: a CLI subprocess (26 s)
@pytest.mark.slow
def test_simulate_json_matches_library(capsys, tmp_path):
    png = tmp_path / "run.png"
    code, out, _ = run(
        capsys,
        "simulate",
        "--controller",
        "pi",
        "--depth-m",
        "4500",
        "--reference",
        "sine",
        "--duration-s",
        "5",
        "--json",
        "--plot",
        str(png),
    )
    assert code == 0
    rep = json.loads(out)
    # The paper's Table 4 indices and the whole-run ones (metrics.names).
    assert set(rep["metrics"]) == {"M_e_n", "mu_n", "sigma_n", "never_settled"}
    assert set(rep["metrics_estimated"]) == set(rep["metrics"])
    tr = simulate_closed_loop(
        plant_params_at_depth(4500.0),
        gains_io.load_preset("baseline", "pi"),
        make_reference("sine", 5.0),
    )
    m = metrics.sine_metrics(tr.force_n, tr.force_ref_n)
    # Same jitted computation through the CLI: identical up to JSON float formatting.
    np.testing.assert_allclose(rep["metrics"]["M_e_n"], float(m.M_e_n), rtol=1e-15)
    assert png.stat().st_size > 1000


# slow: (22 s); the simulate command's argument and gain-file refusals stay
@pytest.mark.slow
def test_simulate_square_keys_and_gains_file(capsys, tmp_path):
    path = tmp_path / "g.yaml"
    gains_io.save_gains(path, gains_io.load_preset("baseline", "eabc"))
    code, out, _ = run(
        capsys,
        "simulate",
        "--gains",
        str(path),
        "--depth-m",
        "0",
        "--reference",
        "square",
        "--duration-s",
        "10",
        "--json",
    )
    assert code == 0
    rep = json.loads(out)
    assert rep["controller"] == "eabc"
    # Table 3's first-rising-phase indices, then the whole-run ones and where they were.
    from hydrajax import metrics

    assert list(rep["metrics"]) == list(metrics.names("square"))
    assert {"t_s_s", "e_s_pct", "delta_pct", "overshoot_pct", "never_settled"} <= set(
        rep["metrics"]
    )
    assert rep["metrics"]["n_edges"] == 1  # 10 s of the 0.05 Hz square: the rise alone


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--controller", "lqr", "--depth-m", "0", "--reference", "sine"],
        ["simulate", "--controller", "pi", "--depth-m", "-5", "--reference", "sine"],
        ["simulate", "--controller", "pi", "--depth-m", "0", "--reference", "ramp"],
        ["simulate", "--depth-m", "0", "--reference", "sine"],  # no controller, no gains
        ["simulate", "--gains", "/nonexistent/gains.yaml", "--depth-m", "0", "--reference", "sine"],
        [
            "simulate",
            "--controller",
            "pi",
            "--depth-m",
            "0",
            "--reference",
            "sine",
            "--duration-s",
            "0",
        ],
    ],
)
def test_simulate_bad_input_exits_2_with_one_line(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("hydrajax: error:") and "Traceback" not in err


def test_simulate_malformed_and_mismatched_gains(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: hydrajax.gains/v1\ncontroller: efabc\ngains: [1, 2\n")
    code, _, err = run(
        capsys, "simulate", "--gains", str(bad), "--depth-m", "0", "--reference", "sine"
    )
    assert code == 2 and "bad.yaml" in err and err.count("\n") == 1
    good = tmp_path / "pi.yaml"
    gains_io.save_gains(good, gains_io.load_preset("baseline", "pi"))
    code, _, err = run(
        capsys,
        "simulate",
        "--gains",
        str(good),
        "--controller",
        "efabc",
        "--depth-m",
        "0",
        "--reference",
        "sine",
    )
    assert code == 2 and "holds 'pi' gains" in err


# --- noise, reference options, log, health, definitions, errors -----------------

NOISY = [
    "simulate",
    "--gains",
    str(ROOT / "tuning/results/nominal/tuned_efabc.yaml"),
    "--depth-m",
    "4500",
    "--reference",
    "sine",
    "--duration-s",
    "5",
    "--pressure-noise-pa",
    "1e4",
    "--position-step-m",
    "1e-6",
    "--seed",
    "3",
]


@pytest.fixture(scope="module")
def noisy_run(tmp_path_factory):
    """The noisy CLI run (JSON and rig log) and the same run through the Python API.

    The noise-free run is ``sensors=SensorParams()`` (all zero: the same numbers as no
    sensors, documented in ``simulate_closed_loop_batch``), so all three share a compile.
    """
    import hydrajax

    log = tmp_path_factory.mktemp("log") / "run.csv"
    code = cli.main([*NOISY, "--json", "--log-out", str(log)])
    assert code == 0
    gains = ROOT / "tuning/results/nominal/tuned_efabc.yaml"
    kw = {"depth_m": 4500.0, "reference": "sine", "duration_s": 5.0, "gains": gains, "seed": 3}
    api = hydrajax.run(sensors=hydrajax.SensorParams(noise_p_pa=1e4, quant_x_p_m=1e-6), **kw)
    clean = hydrajax.run(sensors=hydrajax.SensorParams(), **kw)
    return {"log": log, "api": api, "clean": clean}


# slow: a noisy CLI run shared with the next (15 s)
@pytest.mark.slow
def test_noise_options_change_the_metrics(capsys, noisy_run):
    code, out, err = run(capsys, *NOISY, "--json")
    rep = json.loads(out)
    assert code == 0 and rep["sensors"]["noise_p_pa"] == 1e4 and rep["seed"] == 3
    noisy = rep["metrics"]
    clean = noisy_run["clean"].metrics
    # The same run through the API: the CLI calls it, so the numbers agree to the bit
    # (JSON prints floats with repr: exact).
    assert noisy == pytest.approx(noisy_run["api"].metrics, rel=1e-15, abs=0)
    # 10 kPa pressure noise and a 1 um position step move M_e by ~100 N (12 N clean).
    assert noisy["M_e_n"] > 2 * clean["M_e_n"] and noisy["sigma_n"] > 2 * clean["sigma_n"]


# slow: shares it
@pytest.mark.slow
def test_log_out_round_trips_through_the_log_reader(noisy_run):
    from hydrajax import logs

    log = logs.read_log(noisy_run["log"])
    tr = noisy_run["api"].trajectory
    assert noisy_run["log"].read_text().splitlines()[0] == "t_s,u_ma,x_p_m,p1s_pa,p2s_pa,force_n"
    assert log.t_s.shape == (500,)
    # What a rig logs: the sensed (noisy, quantised) signals, exact through repr.
    np.testing.assert_array_equal(log.x_p_m, np.asarray(tr.x_p_meas_m))
    np.testing.assert_array_equal(log.p1s_pa, np.asarray(tr.p1s_meas_pa))
    np.testing.assert_array_equal(log.u_ma, np.asarray(tr.u_ma))
    np.testing.assert_array_equal(log.force_n, np.asarray(tr.force_n))
    # The position is quantised to 1 um: every logged value is a multiple of it (rounding).
    np.testing.assert_allclose(log.x_p_m / 1e-6, np.round(log.x_p_m / 1e-6), atol=1e-6)
    assert not np.array_equal(log.p1s_pa, np.asarray(tr.p1s_pa))  # noise is on


# slow: (14 s)
@pytest.mark.slow
def test_json_reports_health_and_definitions(capsys):
    code, out, err = run(
        capsys,
        "simulate",
        "--controller",
        "pi",
        "--depth-m",
        "4500",
        "--reference",
        "sine",
        "--duration-s",
        "5",
        "--json",
    )
    rep = json.loads(out)
    assert code == 0 and rep["healthy"] is True and rep["health_reasons"] == []
    assert err == ""  # healthy: no warning
    assert set(metrics.INDEX_NAMES["sine"]) <= set(rep["definitions"])
    assert rep["definitions"]["M_e_n"] == metrics.DEFINITIONS["M_e_n"]
    assert rep["health"]["window_start_s"] == pytest.approx(4.0, abs=1e-12)  # sample times


# slow: (12 s)
@pytest.mark.slow
def test_unhealthy_run_warns_on_one_stderr_line(capsys):
    # The baseline gains with the noisy sensors: error RMS ~240 N over the last second.
    argv = [*NOISY]
    argv[argv.index("--gains") : argv.index("--gains") + 2] = ["--controller", "efabc"]
    code, out, err = run(capsys, *argv, "--json")
    rep = json.loads(out)
    assert code == 0 and rep["healthy"] is False and rep["health_reasons"]
    assert err.count("\n") == 1 and err.startswith("hydrajax: warning: unhealthy run: error RMS")


def test_help_explains_the_indices(capsys):
    code, out, _ = run(capsys, "simulate", "--help")
    assert code == 0
    for name, text in metrics.DEFINITIONS.items():
        assert name in out and text.split(",")[0] in " ".join(out.split())
    assert "--pressure-noise-pa" in out and "--log-out" in out and "health" in out


SIM = ["simulate", "--controller", "pi", "--depth-m", "0", "--reference", "sine"]
BAD_SIMULATE = {
    "duration below two samples": (
        [*SIM, "--duration-s", "0.004"],
        ["--duration-s", "0 sample(s)", "at least 2"],
    ),
    "fault after the horizon": (
        [*SIM, "--duration-s", "5", "--fault", "dropout:p1s:30"],
        ["--fault", "dropout:p1s starts at 30 s", "4.99 s"],
    ),
    "spool stuck after the horizon": (
        [*SIM, "--duration-s", "5", "--fault", "spool-stuck:6:7"],
        ["--fault", "spool-stuck starts at 6 s"],
    ),
    "negative noise": (
        [*SIM, "--pressure-noise-pa", "-1"],
        ["--pressure-noise-pa", "'-1'", ">= 0"],
    ),
    "nan position step": ([*SIM, "--position-step-m", "nan"], ["--position-step-m", "nan"]),
    "negative seed": ([*SIM, "--seed", "-2"], ["--seed", "'-2'"]),
    "fractional seed": ([*SIM, "--seed", "1.5"], ["--seed", "'1.5'"]),
    "zero amplitude": ([*SIM, "--amplitude-n", "0"], ["--amplitude-n", "'0'", "> 0"]),
    "frequency above nyquist": ([*SIM, "--frequency-hz", "60"], ["--frequency-hz", "Nyquist"]),
    "log not csv": ([*SIM, "--log-out", "run.txt"], ["--log-out", ".csv"]),
    "log folder missing": (
        [*SIM, "--log-out", "/nonexistent-hydrajax-folder/run.csv"],
        ["--log-out", "nonexistent-hydrajax-folder"],
    ),
}


@pytest.mark.parametrize(("argv", "named"), BAD_SIMULATE.values(), ids=BAD_SIMULATE.keys())
def test_new_bad_inputs_exit_2_with_one_line(capsys, argv, named):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("hydrajax: error:") and "Traceback" not in err
    for text in named:
        assert text in err, err


def test_value_error_from_the_library_exits_2(capsys, monkeypatch):
    # Any ValueError that reaches cli.main from an argument is bad input (exit 2, one line).
    from hydrajax import api

    def refuse(*args, **kwargs):
        raise ValueError("duration_s = 1e9 s is out of\nrange")

    monkeypatch.setattr(api, "run", refuse)
    code, out, err = run(capsys, *SIM, "--duration-s", "5")
    assert code == 2 and err == "hydrajax: error: duration_s = 1e9 s is out of range\n"

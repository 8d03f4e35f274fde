"""``hydrajax simulate``: JSON contract, agreement with the library, one-line errors."""

import json

import numpy as np
import pytest

from hydrajax import cli, gains_io, metrics
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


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
    assert set(rep["metrics"]) == {"M_e_n", "mu_n", "sigma_n"}
    assert set(rep["metrics_estimated"]) == {"M_e_n", "mu_n", "sigma_n"}
    tr = simulate_closed_loop(
        plant_params_at_depth(4500.0),
        gains_io.load_preset("baseline", "pi"),
        make_reference("sine", 5.0),
    )
    m = metrics.sine_metrics(tr.force_n, tr.force_ref_n)
    # Same jitted computation through the CLI: identical up to JSON float formatting.
    np.testing.assert_allclose(rep["metrics"]["M_e_n"], float(m.M_e_n), rtol=1e-15)
    assert png.stat().st_size > 1000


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
    assert set(rep["metrics"]) == {"t_s_s", "e_s_pct", "delta_pct"}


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

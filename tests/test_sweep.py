"""Depth sweep: one batched call equals a loop; 2-D grid; CLI contract."""

import csv
import io

import numpy as np
import pytest

from hydrajax import cli, gains_io, metrics
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.studies.sweep import sweep

CTRL = gains_io.load_preset("baseline", "efabc")


def test_batched_sweep_equals_loop_at_three_depths():
    depths = [0.0, 5500.0, 11000.0]
    # 1 s: the single runs then share test_closed_loop's compiled program (same shapes).
    res = sweep(CTRL, depths, references=("sine",), duration_s=1.0)
    for i, z in enumerate(depths):
        tr = simulate_closed_loop(plant_params_at_depth(z), CTRL, make_reference("sine", 1.0))
        m = metrics.sine_metrics(tr.force_n, tr.force_ref_n)
        # Batched vs single XLA programs: the plants agree to ~1e-16, and the closed loop of
        # the paper's baseline EFABC amplifies that rounding to a few 1e-9 relative on a
        # ~50 N index within 1 s (measured: up to 9.2e-9 with `jw` truth lines, 1.1e-8 with
        # `fitted`, at 0 m); 5e-8 keeps a factor ~4 over the worst, far below any real
        # difference between the batched and the single run (a wrong depth moves M_e by %).
        np.testing.assert_allclose(res["sine"]["M_e_n"][i, 0], float(m.M_e_n), rtol=5e-8)
        np.testing.assert_allclose(res["sine"]["sigma_n"][i, 0], float(m.sigma_n), rtol=5e-8)


# slow: (25 s)
@pytest.mark.slow
def test_second_parameter_grid_shape_and_effect():
    res = sweep(
        CTRL,
        [0.0, 11000.0],
        references=("sine",),
        second="stiffness_n_per_m",
        second_values=[2.5e7, 5e7],
        duration_s=2.0,
    )
    assert res["sine"]["M_e_n"].shape == (2, 2)
    assert np.all(res["sine"]["finite"])
    # A softer load changes the closed loop: the indices must differ between the columns.
    assert not np.allclose(res["sine"]["M_e_n"][:, 0], res["sine"]["M_e_n"][:, 1], rtol=1e-3)


# slow: (9 s); the library sweep stays
@pytest.mark.slow
def test_sweep_cli_writes_csv_and_png(capsys, tmp_path):
    code = cli.main(
        [
            "sweep",
            "--out",
            str(tmp_path),
            "--depths-m",
            "0,11000",
            "--reference",
            "sine",
            "--controller",
            "pi",
        ]
    )
    out, _ = capsys.readouterr()
    assert code == 0 and "2 points" in out
    lines = (tmp_path / "sweep.csv").read_text().splitlines()
    assert len(lines) == 3 and "sine_M_e_n" in lines[0]
    assert (tmp_path / "sweep.png").stat().st_size > 1000
    # The health verdict of every point: the baseline PI is healthy at both depths.
    rows = list(csv.DictReader(io.StringIO((tmp_path / "sweep.csv").read_text())))
    assert [r["sine_healthy"] for r in rows] == ["True", "True"]
    assert [r["sine_health_reasons"] for r in rows] == ["", ""]


# slow: (27 s)
@pytest.mark.slow
def test_sweep_with_sensor_noise_differs_and_reports_health():
    from hydrajax.control.sensors import SensorParams
    from hydrajax.studies import sweep as sweep_mod

    depths = [0.0, 11000.0]
    noisy = sweep(CTRL, depths, ("sine",), duration_s=2.0, sensors=SensorParams(noise_p_pa=1e4))
    clean = sweep(CTRL, depths, ("sine",), duration_s=2.0, sensors=SensorParams())
    # 10 kPa pressure noise on the baseline EFABC: a larger error at both depths.
    assert np.all(noisy["sine"]["sigma_n"] > 1.5 * clean["sine"]["sigma_n"])
    for i in range(len(depths)):
        assert sweep_mod.health_of(clean, "sine", i, 0).healthy


def test_sweep_cli_rejects_bad_ranges(capsys, tmp_path):
    for argv in (
        ["--depths-m", "0:11000:-5"],
        ["--depths-m", "0:12000:1000"],
        ["--vary", "viscosity:1:2:3"],
        ["--gains", str(tmp_path / "missing.yaml")],
    ):
        code = cli.main(["sweep", "--out", str(tmp_path), *argv])
        _, err = capsys.readouterr()
        assert code == 2 and err.startswith("hydrajax: error:") and err.count("\n") == 1, argv


# slow: (30 s); the batched sweep against a loop stays
@pytest.mark.slow
def test_sweep_interrupt_keeps_finished_calls_and_marks_partial(capsys, tmp_path, monkeypatch):
    import yaml

    from hydrajax.studies import sweep as sweep_mod

    real = sweep_mod.sweep
    calls = []

    def interrupted_on_second_call(*args, **kwargs):
        calls.append(args[2])
        if len(calls) == 2:
            raise KeyboardInterrupt  # what SIGINT / SIGTERM raise between XLA calls
        return real(*args, **kwargs)

    monkeypatch.setattr(sweep_mod, "sweep", interrupted_on_second_call)
    argv = ["sweep", "--out", str(tmp_path), "--depths-m", "0,11000", "--controller", "pi"]
    argv += ["--compare", "pi-baseline.yaml"]
    gains_io.save_gains(tmp_path / "pi-baseline.yaml", gains_io.load_preset("baseline", "pi"))
    argv[-1] = str(tmp_path / "pi-baseline.yaml")
    code = cli.main([*argv, "--reference", "sine"])
    _, err = capsys.readouterr()
    assert code == 130 and "interrupted after 1 of 2" in err
    status = yaml.safe_load((tmp_path / "sweep_status.yaml").read_text())
    assert status["partial"] is True and status["calls_requested"] == 2
    rows = (tmp_path / "sweep.csv").read_text().splitlines()
    # Only the finished gain set is in the CSV: header + its 2 depths.
    assert len(rows) == 3 and all(r.startswith("baseline pi,") for r in rows[1:])

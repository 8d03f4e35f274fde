"""``hydrajax verify``: bad inputs exit 2 before simulating; the statistics of a
verification; one tiny end-to-end run (slow)."""

import json
import math
import pathlib

import numpy as np
import pytest

from hydrajax import cli
from hydrajax.control.controller import ControllerParams
from hydrajax.specs import Specs, violation_bound
from hydrajax.studies import verify as v

ROOT = pathlib.Path(__file__).resolve().parents[1]
GAINS = str(ROOT / "tuning" / "results" / "nominal" / "tuned_efabc.yaml")
PI_BASELINE = str(ROOT / "hydrajax" / "presets" / "baseline_pi.yaml")


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if anything is simulated: bad input must be refused before."""

    def refuse(*args, **kwargs):
        raise AssertionError("simulated despite bad input")

    monkeypatch.setattr(v, "verify", refuse)
    monkeypatch.setattr(v, "run_rows", refuse)


def _bad(capsys, argv, words):
    rc = cli.main(["verify", *argv])
    out, err = capsys.readouterr()
    assert rc == 2, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hydrajax: error: "), err
    for w in words:
        assert w in lines[0], (w, lines[0])


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--spec", "overshot_pct=5"], ["unknown spec 'overshot_pct'", "did you mean"]),
        (["--spec", "overshoot_pct"], ["expected NAME=VALUE"]),
        (["--spec", "overshoot_pct=abc"], ["expected a number or 'off'"]),
        (["--spec", "settling_time_s=0"], ["settling_time_s", "must be > 0"]),
        (["--scenarios", "0"], ["--scenarios", "expected an integer >= 1"]),
        (["--scenarios", "-3"], ["--scenarios"]),
        (["--eps", "0"], ["--eps", "(0, 1)"]),
        (["--eps", "1.5"], ["--eps"]),
        (["--eps", "nan"], ["--eps"]),
        (["--beta", "1"], ["--beta", "(0, 1)"]),
        (["--seed", "-1"], ["--seed"]),
        (["--duration-s", "0"], ["--duration-s"]),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys, no_simulation, argv, words):
    _bad(capsys, ["--gains", GAINS, *argv], words)


def test_unreadable_or_malformed_gains_exit_2(capsys, no_simulation, tmp_path):
    _bad(capsys, ["--gains", str(tmp_path / "missing.yaml")], ["--gains", "cannot read"])
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: hydrajax.gains/v1\ncontroller: efabc\n", encoding="utf-8")
    _bad(capsys, ["--gains", str(bad)], ["--gains", "missing required key"])
    bad.write_text("{unclosed", encoding="utf-8")
    _bad(capsys, ["--gains", str(bad)], ["--gains"])


def test_bad_uncertainty_file_exits_2(capsys, no_simulation, tmp_path):
    f = tmp_path / "u.yaml"
    _bad(capsys, ["--gains", GAINS, "--uncertainty", str(f)], ["--uncertainty", "cannot read"])
    f.write_text("uncertainty: {beta_scal: [0.7, 1.3]}\n", encoding="utf-8")
    _bad(
        capsys,
        ["--gains", GAINS, "--uncertainty", str(f)],
        ["uncertainty.beta_scal", "did you mean 'beta_scale'"],
    )
    f.write_text("uncertainty: {coulomb_n: [300, 0]}\n", encoding="utf-8")
    _bad(capsys, ["--gains", GAINS, "--uncertainty", str(f)], ["uncertainty.coulomb_n", "above"])
    f.write_text("uncertainty: {}\nspecs: {overshoot_pct: -1.0}\n", encoding="utf-8")
    _bad(capsys, ["--gains", GAINS, "--uncertainty", str(f)], ["specs.overshoot_pct"])
    f.write_text("beta_scale: [0.7, 1.3\n", encoding="utf-8")
    _bad(capsys, ["--gains", GAINS, "--uncertainty", str(f)], ["invalid YAML"])


def test_bad_out_folder_exits_2(capsys, no_simulation, tmp_path):
    f = tmp_path / "a_file"
    f.write_text("", encoding="utf-8")
    _bad(capsys, ["--gains", GAINS, "--out", str(f)], ["--out", "not a folder"])
    _bad(capsys, ["--gains", GAINS, "--out", str(tmp_path / "no" / "such")], ["does not exist"])


# --- the statistics of a verification, on synthetic indices (nothing simulated) --------


def _fake_rows(n, g, square_bad=(), sine_bad=(), diverged=(), grid_never=(), never=()):
    """run_rows stand-in: every run well inside the specs except the listed ones.  Rows
    are ``v.REFERENCES`` blocks of the n scenarios (square, staircase, sine), then the
    same blocks of the g grid depths."""
    k = len(v.REFERENCES)
    sq, si = v.REFERENCES.index("square"), v.REFERENCES.index("sine")

    def run_rows(ctrl, rows, references, duration_s, **kwargs):
        r = len(references)
        assert r == k * (n + g)
        assert list(references[: k * n : n]) == list(v.REFERENCES)
        out = {
            "t_s_s": np.full(r, 0.1),
            "e_s_pct": np.full(r, 0.1),
            "delta_pct": np.full(r, 1.0),
            "overshoot_pct": np.full(r, 1.0),
            "settling_s": np.full(r, 0.1),
            "never_settled": np.zeros(r, bool),
            "health_never_settled": np.zeros(r, bool),
            "worst_overshoot_at_s": np.zeros(r),
            "M_e_n": np.full(r, 20.0),
            "mu_n": np.zeros(r),
            "sigma_n": np.full(r, 5.0),
            "diverged": np.zeros(r, bool),
            "finite": np.ones(r, bool),
            "diverged_at_s": np.full(r, np.inf),
            "u_rms_ma": np.full(r, 0.3),
        }
        for i, value in square_bad:
            out["overshoot_pct"][sq * n + i] = value
        for i, value in sine_bad:
            out["M_e_n"][si * n + i] = value
        for i in diverged:  # a diverged sine run: metrics.indices makes every index inf
            out["diverged"][si * n + i] = True
            for key in ("M_e_n", "mu_n", "sigma_n"):
                out[key][si * n + i] = np.inf
        for j in grid_never:
            out["never_settled"][k * n + sq * g + j] = True
            out["settling_s"][k * n + sq * g + j] = np.inf
        for i in never:
            out["never_settled"][sq * n + i] = True
            out["settling_s"][sq * n + i] = np.inf
        return out

    return run_rows


def test_verification_statistics_on_synthetic_runs(monkeypatch, tmp_path):
    n, g = 12, 2
    monkeypatch.setattr(
        v, "run_rows", _fake_rows(n, g, square_bad=[(3, 7.0), (5, 9.5)], sine_bad=[(8, 61.0)])
    )
    res = v.verify(ControllerParams(), n_scenarios=n, grid_depths_m=[0.0, 11000.0], eps=0.5)
    over = res["specs"]["overshoot_pct"]
    assert over["violations"] == 2 and over["worst_scenario"] == 5
    assert over["worst_value"] == 9.5 and math.isclose(over["worst_margin"], -4.5)
    assert over["violation_bound"] == violation_bound(2, n, 0.05)
    assert math.isclose(over["pass_rate"], 10 / 12)
    sine = res["specs"]["sine_max_error_n"]
    assert sine["violations"] == 1 and sine["worst_scenario"] == 8
    assert res["specs"]["settling_time_s"]["violations"] == 0
    assert res["joint"]["violations"] == 3
    # eps = 0.5: k = 2 in 12 bounds the probability by 0.47 < 0.5 (holds), and the worst
    # rig is reported with its coordinates.
    assert over["holds"] == (violation_bound(2, 12, 0.05) <= 0.5)
    assert set(over["worst_rig"]) >= {"depth_m", "beta_scale", "coulomb_n"}
    assert res["passed"] == all(r["holds"] for r in res["specs"].values())
    # Outputs: strict JSON (inf -> null), CSV rows, markdown with the statement, PNGs.
    text = json.dumps(v.report_json(res), allow_nan=False)
    paths = v.write_outputs(res, str(tmp_path), label="synthetic", json_text=text)
    assert {pathlib.Path(p).name for p in paths} == {
        "report.md",
        "verify.json",
        "scenarios.csv",
        "grid.csv",
        "metrics_vs_depth.png",
        "margins.png",
    }
    rows = (tmp_path / "scenarios.csv").read_text(encoding="utf-8").splitlines()
    assert len(rows) == n + 1
    assert "2 violations in 12 scenarios" in (tmp_path / "report.md").read_text(encoding="utf-8")


def test_report_states_the_truth_and_the_estimator_line_models(monkeypatch):
    # Every result says which line models made it; the estimator's is the gain
    # file's option, not the library default.
    monkeypatch.setattr(v, "run_rows", _fake_rows(2, 0))
    for method in ("jw", "fitted"):
        res = v.verify(ControllerParams(estimator_lines=method), n_scenarios=2, grid_depths_m=[])
        assert res["settings"]["truth_lines"] == "fitted, n = 6"  # the plant's default
        assert res["settings"]["estimator_lines"] == f"{method}, n = 4"
        assert f"the controller's estimator {method}, n = 4" in v.markdown(res)


def test_divergence_and_a_never_settled_grid_fail_the_verification(monkeypatch):
    n, g = 12, 2  # the same n as above: one compile of the sampler
    monkeypatch.setattr(v, "run_rows", _fake_rows(n, g, diverged=[2], grid_never=[1]))
    res = v.verify(ControllerParams(), n_scenarios=n, grid_depths_m=[0.0, 500.0], eps=0.9)
    assert res["diverged"] == 1 and res["grid_failures_m"] == [500.0]
    # A diverged run violates every spec (margins -inf), also the square's.
    for r in res["specs"].values():
        assert r["violations"] == 1 and r["worst_scenario"] == 2 and r["worst_margin"] == -math.inf
    assert not res["passed"]
    doc = v.report_json(res)
    assert doc["runs"][2]["M_e_n"] is None  # inf -> null in JSON
    json.dumps(doc, allow_nan=False)


def test_worst_case_among_never_settled_is_the_largest_overshoot(monkeypatch):
    n = 12
    rows = _fake_rows(n, 0, square_bad=[(1, 3.0), (3, 40.0)], never=[1, 3])
    monkeypatch.setattr(v, "run_rows", rows)
    res = v.verify(ControllerParams(), n_scenarios=n, grid_depths_m=[])
    over = res["specs"]["overshoot_pct"]
    # Both never settled (margin -inf); the one with 40 % overshoot is the worst rig.
    assert over["violations"] == 2 and over["worst_scenario"] == 3 and over["worst_value"] == 40.0
    assert res["never_settled"] == 2


def test_no_violation_in_enough_scenarios_passes(monkeypatch):
    monkeypatch.setattr(v, "run_rows", _fake_rows(299, 0))
    res = v.verify(ControllerParams(), grid_depths_m=[])
    assert res["passed"] and res["scenarios_needed_for_eps"] == 299
    assert all(r["violation_bound"] < 0.01 for r in res["specs"].values())


# --- end to end -------------------------------------------------------------------------


@pytest.mark.slow  # one compile of the scenario programs: ~40-90 s on 2 shared cores
def test_tiny_verify_end_to_end(capsys, tmp_path):
    loose = [
        "--gains",
        PI_BASELINE,
        "--scenarios",
        "3",
        "--duration-s",
        "0.5",
        "--grid-depths-m",
        "0",
        "--eps",
        "0.7",
        "--spec",
        "overshoot_pct=1000",
        "--spec",
        "settling_time_s=off",
        "--spec",
        "sine_max_error_n=1e5",
        "--json",
        "--quiet",
    ]
    # 1. The default uncertain rig: 0.5 s is too short for some noisy squares to settle,
    # and a square that never settles violates the overshoot spec too (specs.py).
    out = tmp_path / "v"
    rc = cli.main(["verify", *loose, "--out", str(out)])
    text, err = capsys.readouterr()
    doc = json.loads(text)
    assert rc == (0 if doc["passed"] else 1), err
    k = sum(1 for r in doc["runs"] if r["never_settled"] or r["diverged"])
    assert doc["specs"]["overshoot_pct"]["violations"] == k
    assert doc["specs"]["overshoot_pct"]["violation_bound"] == violation_bound(k, 3, 0.05)
    assert "settling_time_s" not in doc["specs"]
    assert (out / "report.md").exists() and (out / "margins.png").stat().st_size > 1000
    assert json.loads((out / "verify.json").read_text(encoding="utf-8")) == doc
    # 2. The same runs on the nominal rig (the same compiled programs): the PI baseline
    # settles (t_s ~0.2 s) and stays inside the loose limits everywhere, so k = 0 of 3
    # bounds the violation probability by 1 - 0.05^(1/3) = 0.63 < 0.7: exit status 0.
    off = tmp_path / "off.yaml"
    off.write_text("uncertainty: {all_off: true}\n", encoding="utf-8")
    rc = cli.main(["verify", *loose, "--uncertainty", str(off)])
    text, err = capsys.readouterr()
    nominal = json.loads(text)
    assert rc == 0, err
    assert nominal["passed"] and nominal["diverged"] == 0 and nominal["never_settled"] == 0
    bound = nominal["specs"]["overshoot_pct"]["violation_bound"]
    assert bound == pytest.approx(1 - 0.05 ** (1 / 3), rel=1e-12)
    # 3. The library at the default limits and eps: 3 scenarios cannot show 1 %.
    from hydrajax import gains_io

    params = gains_io.load_gains(PI_BASELINE).params
    res = v.verify(
        params,
        specs=Specs(),
        n_scenarios=3,
        duration_s=0.5,
        grid_depths_m=[0.0],
        devices=doc["devices"],
    )
    assert not res["passed"]
    # Same seed, same runs: the same bits as the CLI's first run.
    assert res["runs"][0]["M_e_n"] == doc["runs"][0]["M_e_n"]

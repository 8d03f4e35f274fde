"""hydrajax.studies.reproduce: the batched comparison equals separate runs; tables and files."""

from __future__ import annotations

import copy
import csv
import math
import re

import numpy as np
import pytest

from hydrajax import health, metrics
from hydrajax.closed_loop import simulate_closed_loop
from hydrajax.control.controller import ControllerParams
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.studies import reproduce

DEPTHS_M = (0.0, 11000.0)
DURATION_S = 2.0  # short horizon: the test checks batching and plumbing, not performance
REFERENCE = "square"
# Two kinds, so that the per-kind static dispatch is exercised with two compilations only.
KINDS = ("pi", "efabc")
# True plant outputs (no controller arithmetic between them and the initial state).
PLANT_FIELDS = ("t_s", "force_ref_n", "force_n", "x_p_m", "v_p_m_per_s", "p1c_pa", "p2c_pa")
PLANT_FIELDS += ("p1s_pa", "p2s_pa")
NAN = re.compile(r"\bnan\b", re.IGNORECASE)


@pytest.fixture(scope="module")
def result():
    sets = {k: ControllerParams(kind=k) for k in KINDS}
    return reproduce.run_comparison(
        sets, depths_m=DEPTHS_M, references=(REFERENCE,), duration_s=DURATION_S, progress=False
    )


def _scale(field: str, single: np.ndarray, plant) -> float:
    """Size of the terms a field is computed from (round-off is relative to that)."""
    cyl, valve = plant.cylinder, plant.valve
    own = max(1.0, float(np.max(np.abs(single))))
    if field.startswith("force_") and field != "force_ref_n":
        # F = A1 P1 - A2 P2 cancels two terms of size A1 P_s ~ 3.6e4 N near F = 0
        return max(own, float(cyl.a1_m2 * valve.p_supply_pa))
    if field == "d_hat_m_per_s2":
        # the ESO disturbance is the residual of acceleration terms of size A1 P_s / m
        return float(cyl.a1_m2 * valve.p_supply_pa / cyl.mass_kg)
    return own


# slow: the separate runs (25 s)
@pytest.mark.slow
def test_batched_equals_separate_runs(result):
    ref = make_reference(REFERENCE, DURATION_S)
    for kind in KINDS:
        batched = result["trajectories"][kind][REFERENCE]
        for d, depth in enumerate(DEPTHS_M):
            plant = plant_params_at_depth(depth)
            single = simulate_closed_loop(plant, ControllerParams(kind=kind), ref)
            for field, s in zip(single._fields, single, strict=True):
                s = np.asarray(s, dtype=float)
                b = np.asarray(getattr(batched, field)[d], dtype=float)
                assert b.shape == s.shape, field
                scale = _scale(field, s, plant)
                if field in PLANT_FIELDS:
                    # First sample of the plant (its equilibrium and line matrices, built
                    # inside the batched call): vmap = loop to 1e-12 of the field's scale.
                    np.testing.assert_allclose(
                        b[0], s[0], rtol=0.0, atol=1e-12 * scale, err_msg=field
                    )
                # Not bitwise: batched XLA kernels round differently (the 19x19 front-end
                # expm differs by ~1e-14 relative), and the controller's gains and the
                # closed loop amplify that (~5e-11 of scale after 2 s at 11,000 m); 1e-9
                # of scale over the whole run still catches any real batching error.
                np.testing.assert_allclose(b, s, rtol=0.0, atol=1e-9 * scale, err_msg=field)


# slow: the three-controller comparison (29 s) and the checks on it
@pytest.mark.slow
def test_metrics_match_metrics_module(result):
    for kind in KINDS:
        tr = result["trajectories"][kind][REFERENCE]
        got = result["metrics"][kind][REFERENCE]["estimated"]
        for d in range(len(DEPTHS_M)):
            m = metrics.square_metrics(tr.t_s[d], tr.force_pipeline_n[d], tr.force_ref_n[d])
            for name in reproduce.SQUARE_INDICES:
                want = float(getattr(m, name))
                # same function on the same data, batched vs not: equal to round-off; e_s is
                # NaN (undefined) here because the 2 s horizon misses the phase's last second
                assert math.isclose(float(got[name][d]), want, rel_tol=1e-12) or (
                    math.isnan(want) and math.isnan(float(got[name][d]))
                ), name


# slow: shares it
@pytest.mark.slow
def test_tables_have_no_nan(result):
    text = reproduce.table3_markdown(result) + reproduce.table3_markdown(result, on="estimated")
    text += reproduce.diagnostics_markdown(result, REFERENCE)
    assert not NAN.search(text)
    assert "PI" in text and "EFABC" in text and "11,000 m" in text
    assert "n/a" in text  # the undefined e_s of the 2 s horizon is shown as such
    sentence = reproduce.summary_sentence(result)
    assert not NAN.search(sentence) and sentence.startswith("0 m:")


def test_format_value_conventions():
    assert reproduce.format_value("t_s_s", math.inf, True, 10.0) == ">10"
    assert reproduce.format_value("M_e_n", math.inf, True) == "diverged"
    assert reproduce.format_value("t_s_s", 1.0, False) == "diverged"
    assert reproduce.format_value("mu_n", math.nan, True) == "n/a"


# slow: shares it (4 s)
@pytest.mark.slow
def test_write_report_writes_files(result, tmp_path):
    paths = reproduce.write_report(result, tmp_path / "out", "test", "a note")
    names = sorted(p.split("/")[-1] for p in paths)
    expected = ["table3.md", "table4.md", "metrics.csv", f"tracking_{REFERENCE}.png"]
    expected += ["velocity_estimate.png", "force_estimate.png"]
    for name in expected:
        assert name in names
        assert (tmp_path / "out" / name).stat().st_size > 0
    for p in paths:
        if p.endswith(".png"):
            assert (tmp_path / "out" / p.split("/")[-1]).stat().st_size < reproduce.MAX_PNG_BYTES
    # no temp files left behind by the atomic writes
    assert not [p for p in (tmp_path / "out").iterdir() if p.name.endswith(".tmp")]
    table3 = (tmp_path / "out" / "table3.md").read_text()
    assert not NAN.search(table3) and "a note" in table3
    with open(tmp_path / "out" / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    per_run = 2 * len(reproduce.SQUARE_INDICES) + len(reproduce.DIAGNOSTICS) + 1  # + healthy
    assert len(rows) == len(KINDS) * len(DEPTHS_M) * per_run
    assert {r["on"] for r in rows} == {"true", "estimated"}
    assert all(r["value"].lower() != "nan" for r in rows)
    assert {r["status"] for r in rows} <= {
        "ok",
        "not_settled",
        "diverged",
        "undefined",
        "unhealthy",
    }


def test_rejects_unknown_reference():
    with pytest.raises(ValueError, match="unknown reference"):
        reproduce.run_comparison({"pi": ControllerParams(kind="pi")}, references=("ramp",))


# slow: shares it
@pytest.mark.slow
def test_batched_call_is_one_compile_per_kind(result, xla_compiles):
    # A second comparison with other gain values of the same kinds compiles nothing new:
    # the batch's programs and the indices are reused (values are arguments, not constants).
    sets = {k: ControllerParams(kind=k, w0_rad_per_s=31.0) for k in KINDS}
    reproduce.run_comparison(
        sets, depths_m=DEPTHS_M, references=(REFERENCE,), duration_s=DURATION_S, progress=False
    )
    assert xla_compiles == []


# slow: shares it (4 s)
@pytest.mark.slow
def test_diverged_run_is_reported_not_nan(result, tmp_path):
    # Fake a divergence of EFABC at 11,000 m from sample 50 on (no new simulation needed).
    bad = copy.deepcopy(result)
    tr = bad["trajectories"]["efabc"][REFERENCE]
    for field in ("force_n", "force_pipeline_n", "force_valve_port_n", "v_p_m_per_s"):
        getattr(tr, field)[1, 50:] = np.nan
    bad["diagnostics"]["efabc"][REFERENCE] = {
        k: np.array([v[0], np.inf]) for k, v in bad["diagnostics"]["efabc"][REFERENCE].items()
    }
    for on in reproduce.ON:
        bad["finite"]["efabc"][REFERENCE][on] = np.array([True, False])
        m = bad["metrics"]["efabc"][REFERENCE][on]
        for k in m:
            m[k] = np.array([m[k][0], np.inf])
    bad["health"]["efabc"][REFERENCE][1] = health.Health(False, ("diverged at t = 0.50 s",), {})
    text = reproduce.table3_markdown(bad) + reproduce.diagnostics_markdown(bad, REFERENCE)
    assert "diverged" in text and not NAN.search(text)
    assert "EFABC (diverged)" in reproduce.summary_sentence(bad)
    reproduce.write_report(bad, tmp_path, "diverged", None)
    with open(tmp_path / "metrics.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["controller"] == "efabc"]
    at_11000 = [r for r in rows if r["depth_m"] == "11000"]
    assert {r["status"] for r in at_11000 if r["metric"] != "healthy"} == {"diverged"}
    assert [r["value"] for r in at_11000 if r["metric"] == "healthy"] == ["False"]
    assert "UNHEALTHY: diverged at t = 0.50 s" in text
    assert reproduce.unhealthy_runs(bad) == [f"EFABC {REFERENCE} 11,000 m: diverged at t = 0.50 s"]

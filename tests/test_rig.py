"""Rig files (schema hydrajax.rig/v1): round trips, derived quantities, bad files."""

import dataclasses
import json

import jax
import numpy as np
import pytest
import yaml

from hydrajax import cli, rig
from hydrajax.physics.fluid import fluid_at_depth
from hydrajax.physics.plant import plant_params_at_depth


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _leaves_equal(a, b):
    la, lb = jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b)
    return len(la) == len(lb) and all(
        np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(la, lb, strict=True)
    )


@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
def test_template_round_trip_gives_the_paper_plant_bit_for_bit(depth_m, tmp_path, capsys):
    code, _, _ = run(capsys, "rig", "template", "--out", str(tmp_path / "rig.yaml"))
    assert code == 0
    loaded = rig.load_rig(tmp_path / "rig.yaml")
    assert loaded == rig.Rig()
    # The template is the paper's rig: the same plant as the default builder, to the bit
    # (beta_e_scale 1 multiplies by exactly 1.0), statics included.
    a, b = loaded.plant_params(depth_m), plant_params_at_depth(depth_m)
    assert _leaves_equal(a, b)
    assert (a.n_modes, a.modal_method) == (b.n_modes, b.modal_method)


def test_modified_rig_round_trips_and_changes_the_plant(tmp_path):
    r = dataclasses.replace(
        rig.Rig(),
        name="my rig",
        beta_e_scale=0.8,
        line=dataclasses.replace(rig.Rig().line, length_m=10.0),
        cylinder=dataclasses.replace(rig.Rig().cylinder, a1_m2=3.117e-3, f_coulomb_n=120.0),
        modal_method="fitted",
        ts_s=0.005,
    )
    rig.save_rig(tmp_path / "r.yaml", r)
    back = rig.load_rig(tmp_path / "r.yaml")
    assert back == r
    assert rig.content_hash(back) == rig.content_hash(r) != rig.content_hash(rig.Rig())
    p = back.plant_params(0.0)
    # beta_e_scale multiplies the depth model's bulk modulus (exactly; model.md §1 oil otherwise).
    assert float(p.fluid.beta_e_pa) == 0.8 * float(plant_params_at_depth(0.0).fluid.beta_e_pa)
    assert float(p.line.length_m) == 10.0 and p.modal_method == "fitted"


def test_content_hash_ignores_formatting_and_key_order():
    d = rig.rig_to_dict(rig.Rig())
    shuffled = {k: d[k] for k in reversed(list(d))}
    text = "# a comment\n" + yaml.safe_dump(shuffled, default_flow_style=True)
    assert rig.content_hash(rig.loads(text)) == rig.content_hash(rig.Rig())


def test_a_partial_file_keeps_the_paper_values_elsewhere():
    r = rig.loads("schema: hydrajax.rig/v1\nvalve: {k_q: 5.0e-4}\n")
    assert r.valve.k_q == 5.0e-4
    assert r == dataclasses.replace(
        rig.Rig(), valve=dataclasses.replace(rig.Rig().valve, k_q=5.0e-4)
    )


def test_derived_quantities_follow_their_formulas():
    base = rig.Rig()
    long = dataclasses.replace(base, line=dataclasses.replace(base.line, length_m=10.0))
    d0, d1 = rig.derived_quantities(base, 0.0), rig.derived_quantities(long, 0.0)
    # Quarter-wave c / (4 l): exactly 1 / length.
    assert d1["line_quarter_wave_hz"] * 10.0 == pytest.approx(
        d0["line_quarter_wave_hz"] * 3.474, rel=1e-12
    )
    # The exact line's first resonance at 0 m is README's 57.41 Hz (depth model's oil).
    assert d0["line_first_peak_hz"] == pytest.approx(57.41, abs=0.01)
    # A longer line is more dissipative (Dn grows with l), so the viscous resonance falls
    # faster than 1 / l: measured 18.42 Hz at 10 m against 57.41 x 3.474 / 10 = 19.94 Hz.
    assert d1["line_first_peak_hz"] < d0["line_first_peak_hz"] * 3.474 / 10.0
    assert d1["line_dissipation_number"] == pytest.approx(
        d0["line_dissipation_number"] * 10.0 / 3.474, rel=1e-12
    )
    # Oil spring of the chambers: beta (A1^2 / V10 + A2^2 / V20).
    c = base.cylinder
    k_h = d0["oil_beta_e_pa"] * (c.a1_m2**2 / c.v10_m3 + c.a2_m2**2 / c.v20_m3)
    assert d0["hydraulic_stiffness_n_per_m"] == pytest.approx(k_h, rel=1e-12)
    # Full-spool flow of one edge at Ps / 2 (model.md §4 orifice law); 4.59 L/min on Table 2.
    assert d0["valve_flow_full_m3_per_s"] * 6e4 == pytest.approx(4.594, abs=1e-3)


def test_show_json_has_the_rig_its_hash_and_the_derived_numbers(capsys, tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text("schema: hydrajax.rig/v1\nline: {length_m: 10.0}\n")
    code, out, err = run(capsys, "rig", "show", str(path), "--depth-m", "4500", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["rig"]["line"]["length_m"] == 10.0
    assert doc["hash"] == rig.content_hash(rig.load_rig(path))
    assert doc["derived"]["depth_m"] == 4500.0


BAD_RIGS = [
    ("schema: hydrajax.rig/v2\n", "schema"),
    ("name: no schema\n", "schema"),
    ("schema: hydrajax.rig/v1\ncylinder: {a1_m3: 1.0e-3}\n", "cylinder.a1_m3"),
    ("schema: hydrajax.rig/v1\nvalves: {k_q: 1.0e-4}\n", "valves"),
    ("schema: hydrajax.rig/v1\nvalve: {k_q: -1.0e-4}\n", "valve.k_q"),
    ("schema: hydrajax.rig/v1\nvalve: {k_q: abc}\n", "valve.k_q"),
    ("schema: hydrajax.rig/v1\nvalve: {k_q: true}\n", "valve.k_q"),
    ("schema: hydrajax.rig/v1\nline: {length_m: .nan}\n", "line.length_m"),
    ("schema: hydrajax.rig/v1\nline: {length_m: .inf}\n", "line.length_m"),
    ("schema: hydrajax.rig/v1\nline: {n_modes: 0}\n", "line.n_modes"),
    ("schema: hydrajax.rig/v1\nline: {modal_method: bessel}\n", "line.modal_method"),
    ("schema: hydrajax.rig/v1\nline: {diameter_m: 5.0}\n", "line.diameter_m"),
    ("schema: hydrajax.rig/v1\nfluid: {temperature_c: 200.0}\n", "fluid.temperature_c"),
    ("schema: hydrajax.rig/v1\nfluid: {beta_e_scale: 0.0}\n", "fluid.beta_e_scale"),
    ("schema: hydrajax.rig/v1\ncylinder: {mass_kg: 0.0}\n", "cylinder.mass_kg"),
    ("schema: hydrajax.rig/v1\ncylinder: {f_coulomb_n: -5.0}\n", "cylinder.f_coulomb_n"),
    ("schema: hydrajax.rig/v1\nsensors: {noise_p_pa: -1.0}\n", "sensors.noise_p_pa"),
    ("schema: hydrajax.rig/v1\nsampling: {ts_s: 0.0}\n", "sampling.ts_s"),
    ("schema: hydrajax.rig/v1\nvalve: {p_return_pa: 2.0e+7}\n", "valve.p_return_pa"),
    ("schema: hydrajax.rig/v1\nvalve: {k_q: 1.0e-4, k_q: 2.0e-4}\n", "valve.k_q"),
    ("schema: hydrajax.rig/v1\nvalve: &v {k_q: 1.0e-4}\ncylinder: *v\n", "cylinder"),
    ("schema: hydrajax.rig/v1\nvalve: [1, 2]\n", "valve"),
    ("schema: hydrajax.rig/v1\nuncertainty: {beta_scale: [1.3, 0.7]}\n", "uncertainty.beta_scale"),
    ("schema: hydrajax.rig/v1\nline: {length_m: 1\n", "invalid YAML"),
]


@pytest.mark.parametrize(("text", "named"), BAD_RIGS)
def test_bad_rig_file_exits_2_with_one_line_naming_the_key(capsys, tmp_path, text, named):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    code, out, err = run(capsys, "rig", "show", str(path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("hydrajax: error:"), err
    assert named in err and str(path) in err, err


def test_missing_rig_file_and_bad_template_path_exit_2(capsys, tmp_path):
    code, _, err = run(capsys, "rig", "show", str(tmp_path / "nope.yaml"))
    assert code == 2 and "cannot read" in err and err.count("\n") == 1
    code, _, err = run(capsys, "rig", "template", "--out", str(tmp_path / "rig.txt"))
    assert code == 2 and "--out" in err and err.count("\n") == 1


# slow: three CLI runs (18 s); the rig's plant equals the default's bit for bit stays
@pytest.mark.slow
def test_simulate_with_the_template_rig_equals_the_default_and_a_10_m_line_differs(
    capsys, tmp_path
):
    run(capsys, "rig", "template", "--out", str(tmp_path / "paper.yaml"))
    (tmp_path / "long.yaml").write_text("schema: hydrajax.rig/v1\nline: {length_m: 10.0}\n")
    base = ["simulate", "--controller", "pi", "--depth-m", "0", "--reference", "sine"]
    base += ["--duration-s", "1", "--json"]
    outs = {}
    for name, extra in (
        ("default", []),
        ("paper", ["--rig", str(tmp_path / "paper.yaml")]),
        ("long", ["--rig", str(tmp_path / "long.yaml")]),
    ):
        code, out, _ = run(capsys, *base, *extra)
        assert code == 0
        outs[name] = json.loads(out)
    # The template is the paper's rig: the same run to the bit.
    assert outs["paper"]["metrics"] == outs["default"]["metrics"]
    assert outs["paper"]["rig"]["hash"] == rig.content_hash(rig.Rig())
    # A 10 m line (3x the lag and resistance) tracks worse with the same gains.
    assert outs["long"]["metrics"]["M_e_n"] > outs["default"]["metrics"]["M_e_n"] * 1.1


# slow: three 2-point sweep batches (30 s)
@pytest.mark.slow
def test_sweep_with_the_template_rig_equals_the_default_and_follows_a_changed_rig():
    from hydrajax import gains_io
    from hydrajax.studies import sweep

    ctrl = gains_io.load_preset("baseline", "pi")
    kw = {"references": ("sine",), "duration_s": 2.0}
    default = sweep.sweep(ctrl, [0.0, 11000.0], **kw)
    paper = sweep.sweep(ctrl, [0.0, 11000.0], rig=rig.Rig(), **kw)
    # The template's plant is the paper's to the bit, so is every index.
    assert np.array_equal(default["sine"]["M_e_n"], paper["sine"]["M_e_n"])
    long = dataclasses.replace(rig.Rig(), line=dataclasses.replace(rig.Rig().line, length_m=10.0))
    changed = sweep.sweep(ctrl, [0.0, 11000.0], rig=long, **kw)
    # Three times the line: more lag and resistance, worse tracking at both depths.
    assert np.all(changed["sine"]["M_e_n"] > default["sine"]["M_e_n"])


# --- rigs in the robust job, verification, reproduce and bench ------------


def _long_rig(**changes):
    base = rig.Rig()
    return dataclasses.replace(
        base,
        name="ten-metre lines",
        line=dataclasses.replace(base.line, length_m=10.0),
        valve=dataclasses.replace(base.valve, p_supply_pa=21e6),
        cylinder=dataclasses.replace(base.cylinder, a1_m2=2 * base.cylinder.a1_m2),
        **changes,
    )


def test_paper_rig_keeps_the_spec9_ranges_to_the_bit_and_another_rig_moves_them():
    from hydrajax import scenarios as sc

    # Every scale factor of the paper rig is exactly 1.0, so the defaults come back
    # unchanged (the committed robust results rest on them).
    assert rig.Rig().uncertainty_ranges() == sc.UncertaintyRanges()
    assert rig.Rig().off_ranges() == sc.UncertaintyRanges.off()
    r = _long_rig().uncertainty_ranges()
    d = sc.UncertaintyRanges()
    # The absolute ranges scale with the rig (scenarios.ranges_around), the ratios stay.
    assert r.line_lengths_m == pytest.approx([10.0, 10.0 * 3.747 / 3.474], rel=1e-15)
    assert r.p_supply_pa == pytest.approx([14e6 * 1.4, 16e6 * 1.4], rel=1e-15)
    stall_ratio = 1.4 * 2.0  # supply x1.4, bore area x2
    assert r.coulomb_n == pytest.approx([0.0, 300.0 * stall_ratio], rel=1e-14)
    assert (r.beta_scale, r.kq_scale, r.depth_m, r.noise_p_pa) == (
        d.beta_scale,
        d.kq_scale,
        d.depth_m,
        d.noise_p_pa,
    )
    # Keys given in a block stay absolute; the rest are the rig's.
    given = _long_rig().uncertainty_ranges({"coulomb_n": [0, 50]})
    assert given.coulomb_n == (0.0, 50.0) and given.line_lengths_m == r.line_lengths_m
    # A rig file that states its sensors replaces the noise of model.md §15 by them.
    noisy = _long_rig(sensors=dataclasses.replace(rig.Rig().sensors, noise_p_pa=5e4))
    assert noisy.uncertainty_ranges().noise_p_pa == (5e4, 5e4)


def test_scenario_plants_around_a_rig_use_its_components_and_the_mismatch():
    from hydrajax import scenarios as sc

    long = _long_rig(beta_e_scale=0.8, temperature_c=10.0)
    s = sc.sample_scenarios(jax.random.PRNGKey(3), 4, long.uncertainty_ranges())
    truth, nominal = sc.scenario_plants(s, long.base())
    # The rig at the drawn depths, as filed (jitted too: XLA's fused oil law rounds its
    # last bit differently from the op-by-op one).
    ref = jax.jit(jax.vmap(long.plant_params))(s.depth_m)
    # The controller's model is the rig at its stated temperature and bulk-modulus scale.
    assert _leaves_equal(nominal, ref)
    # The truth is the same rig with the drawn mismatch applied on top of its values.
    np.testing.assert_array_equal(truth.cylinder.a1_m2, ref.cylinder.a1_m2)
    np.testing.assert_array_equal(truth.line.length_m, s.line_length_m)
    # The drawn temperature moves the oil, then the rig's 0.8 and the drawn scale apply.
    oil = jax.vmap(fluid_at_depth)(s.depth_m, s.temperature_c)
    np.testing.assert_allclose(
        truth.fluid.beta_e_pa, oil.beta_e_pa * 0.8 * s.beta_scale, rtol=1e-15
    )  # the same three factors, rounded in another order: a few ulps
    np.testing.assert_allclose(
        truth.cylinder.stiffness_n_per_m, ref.cylinder.stiffness_n_per_m * s.stiffness_scale
    )
    # A rig that is the paper's takes the paper path (base None), to the bit.
    assert rig.Rig().base() is None
    paper_truth, _ = sc.scenario_plants(s)
    forced, _ = sc.scenario_plants(s, sc.RigBase(rig.Rig().template(), 1.0, 2.0))
    assert _leaves_equal(paper_truth, forced)


def test_tuning_config_carries_the_rig_and_its_ranges_through_yaml(tmp_path):
    from hydrajax.tune import config as cfg

    long = _long_rig()
    c = cfg.default_config("pi", long)
    # PI's main job trains on the rig's own ranges (no bulk-modulus margin: tune.config).
    assert c.rig == long and c.robust.uncertainty == long.uncertainty_ranges()
    back = cfg.config_from_dict(yaml.safe_load(cfg.dump_config(c)))
    assert back == c
    # ``rig:`` may name a rig file, relative to the config's folder.
    rig.save_rig(tmp_path / "long.yaml", long)
    (tmp_path / "job.yaml").write_text("controller: pi\nrig: long.yaml\nrobust: {}\n")
    job = cfg.load_config(tmp_path / "job.yaml")
    assert job.rig == long and job.robust.uncertainty.line_lengths_m[0] == 10.0
    # The paper rig's config writes no rig key (checkpoint keys of old jobs unchanged).
    assert "rig" not in cfg.default_config("pi").to_dict()
    (tmp_path / "bad.yaml").write_text(
        "controller: pi\nrig: {schema: hydrajax.rig/v1, cylinder: {a1_m2: -1}}\n"
    )
    with pytest.raises(cfg.ConfigError, match=r"rig\.cylinder\.a1_m2"):
        cfg.load_config(tmp_path / "bad.yaml")


def test_gains_from_another_rig_warn_in_one_line_and_the_same_rig_is_silent():
    long = _long_rig()
    assert rig.gains_rig_warning({"rig": rig.provenance(long)}, long, "g.yaml") is None
    # Files from before rig files record none: they were tuned on the paper's rig.
    assert rig.gains_rig_warning({}, None, "g.yaml") is None
    msg = rig.gains_rig_warning({}, long, "g.yaml")
    assert "g.yaml" in msg and "ten-metre lines" in msg and "\n" not in msg
    # A file tuned on the paper's rig with the paper's `jw` truth lines (before
    # `fitted` became the default) names the line model that differs.
    jw_paper = rig.provenance(rig.Rig(modal_method="jw"))
    msg = rig.gains_rig_warning({"rig": jw_paper}, None, "g.yaml")
    assert "truth lines jw, n = 6, here fitted, n = 6" in msg and "\n" not in msg


def test_tune_verify_reproduce_refuse_a_bad_rig_in_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: hydrajax.rig/v1\nvalve: {k_qq: 1}\n")
    gains = "tuning/results/tuned_pi.yaml"
    for argv in (
        ["tune", "--quick", "--rig", str(bad), "--out", str(tmp_path / "t.yaml")],
        ["verify", "--gains", gains, "--rig", str(bad)],
        ["reproduce", "--out", str(tmp_path / "r"), "--rig", str(bad)],
        ["bench", "--quick", "--rig", str(bad)],
    ):
        code, _, err = run(capsys, *argv)
        assert code == 2, argv
        assert err.count("\n") == 1 and "valve.k_qq" in err and "did you mean 'k_q'" in err, err


# slow: a quick robust tune, two verifications and a reproduce on a 10 m rig (6 min)
@pytest.mark.slow
def test_tune_verify_and_reproduce_run_on_a_modified_rig(capsys, tmp_path):
    long = _long_rig()
    rig.save_rig(tmp_path / "long.yaml", long)
    out = tmp_path / "tuned.yaml"
    code, _, err = run(
        capsys, "tune", "--quick", "--quiet", "--controller", "pi", "--rig",
        str(tmp_path / "long.yaml"), "--out", str(out), "--devices", "1",
    )  # fmt: skip
    assert code == 0, err
    from hydrajax import gains_io

    prov = gains_io.load_gains(out).provenance
    # The gain file records the rig it was tuned on, and the job's config holds it.
    assert prov["rig"] == rig.provenance(long)
    assert prov["config"]["rig"]["line"]["length_m"] == 10.0
    # Verification on the same rig is silent about rigs; on the paper's it warns.
    base = ["verify", "--gains", str(out), "--scenarios", "2", "--duration-s", "0.5"]
    base += ["--grid-depths-m", "0", "--json", "--quiet", "--devices", "1"]
    code, text, err = run(capsys, *base, "--rig", str(tmp_path / "long.yaml"))
    assert code in (0, 1) and "tuned on rig" not in err
    choices = np.array([10.0, 10.0 * 3.747 / 3.474])  # drawn around the rig
    for run_ in json.loads(text)["runs"]:
        assert np.min(np.abs(choices - run_["line_length_m"])) < 1e-12
    code, _, err = run(capsys, *base)
    assert code in (0, 1) and err.count("tuned on rig 'ten-metre lines'") == 1
    code, _, err = run(
        capsys, "reproduce", "--out", str(tmp_path / "rep"), "--duration-s", "0.5",
        "--rig", str(tmp_path / "long.yaml"), "--gains", str(out),
    )  # fmt: skip
    assert code == 0 and "tuned on rig" not in err
    # bench times the closed loop on the rig (its forward part; the full bench is minutes).
    from hydrajax.simulate import SimConfig
    from hydrajax.studies import bench

    fwd = bench.forward_throughput([2], 0.2, 1, SimConfig(ts_s=float(long.ts_s)), rig=long)
    assert fwd["2"]["traj_steps_per_s"] > 0.0


# Values no rig has: each is refused in one line naming the key, the unit slips with a hint.
IMPOSSIBLE_RIGS = [
    ("cylinder: {a2_m2: 3.0e-3}\n", "cylinder.a2_m2", "cannot exceed the bore side"),
    ("valve: {p_supply_pa: 21}\n", "valve.p_supply_pa", "21 is out of range 5e5-7e7 Pa"),
    ("valve: {p_supply_pa: 1.0e+9}\n", "valve.p_supply_pa", "did you mean 1e6?"),
    ("line: {length_m: 3474.0e+3}\n", "line.length_m", "did you mean 3.474?"),
    ("line: {diameter_m: 4}\n", "line.diameter_m", "(4 m: did you mean 4e-3?)"),
    ("cylinder: {mass_kg: 1.0e+9}\n", "cylinder.mass_kg", "out of range 1e-3-1e5 kg"),
    ("cylinder: {a1_m2: 2375.0}\n", "cylinder.a1_m2", "(2.375e3 m^2: did you mean 2.375e-3"),
    ("cylinder: {stiffness_n_per_m: 50}\n", "cylinder.stiffness_n_per_m", "did you mean 50e6?"),
    ("cylinder: {damping_n_s_per_m: 1.0e+9}\n", "cylinder.damping_n_s_per_m", "out of range"),
    ("cylinder: {v10_m3: 75.5}\n", "cylinder.v10_m3", "did you mean 75.5e-6?"),
    ("fluid: {beta_e_scale: 7.0}\n", "fluid.beta_e_scale", "out of range 0.01-2"),
    ("fluid: {temperature_c: -40.0}\n", "fluid.temperature_c", "out of range -5 to 60 C"),
    ("sampling: {ts_s: 10}\n", "sampling.ts_s", "did you mean 10e-3?"),
    ("sensors: {noise_p_pa: 1.0e+9}\n", "sensors.noise_p_pa", "out of range 0-1e7 Pa"),
    ("valve: {tau_v_s: 5.0}\n", "valve.tau_v_s", "did you mean 5e-3?"),
    ("valve: {k_q: '1.0e+3'}\n", "valve.k_q", "out of range"),
    ("valve: {k_q: 'nan'}\n", "valve.k_q", "expected a finite number"),
]


@pytest.mark.parametrize(("body", "named", "says"), IMPOSSIBLE_RIGS)
def test_impossible_values_exit_2_in_one_line(capsys, tmp_path, body, named, says):
    path = tmp_path / "bad.yaml"
    path.write_text("schema: hydrajax.rig/v1\n" + body)
    code, out, err = run(capsys, "rig", "show", str(path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("hydrajax: error:"), err
    assert f"{named}: " in err and says in err and str(path) in err, err


def test_a_double_rod_cylinder_and_every_rig_file_of_the_repository_load():
    a1 = rig.Rig().cylinder.a1_m2
    r = rig.loads(f"schema: hydrajax.rig/v1\ncylinder: {{a2_m2: {a1!r}}}\n")
    assert r.cylinder.a2_m2 == r.cylinder.a1_m2
    import pathlib

    root = pathlib.Path(__file__).resolve().parent.parent
    found = sorted((root / "experiments").rglob("*.yaml"))
    rigs = [p for p in found if "hydrajax.rig/v1" in p.read_text(encoding="utf-8")]
    assert rigs
    for p in rigs:
        rig.load_rig(p)
    assert rig.loads(rig.template()) == rig.Rig()


@pytest.mark.parametrize("text", ["21.0e6", "21e6", "2.1E+7", "'21.0e6'", '" 2.1e7 "'])
def test_numbers_written_as_text_read_as_numbers(capsys, tmp_path, text):
    path = tmp_path / "r.yaml"
    path.write_text(f"schema: hydrajax.rig/v1\nvalve: {{p_supply_pa: {text}}}\n")
    assert rig.load_rig(path).valve.p_supply_pa == 21e6
    code, out, err = run(capsys, "rig", "show", str(path), "--json")
    assert code == 0 and err == ""
    assert json.loads(out)["rig"]["valve"]["p_supply_pa"] == 21e6


def test_the_rig_warning_looks_at_the_physics_and_names_what_differs(capsys, tmp_path):
    from hydrajax.cli.rig import warn_if_gains_from_another_rig

    long = _long_rig()
    recorded = {"rig": rig.provenance(long), "config": {"rig": rig.rig_to_dict(long)}}
    # Renamed, another uncertainty block, a calibration record: the same physics, silent.
    same = dataclasses.replace(
        long, name="renamed", uncertainty={"depth_m": [0.0, 100.0]}, calibration={"a": 1}
    )
    assert rig.physics_hash(same) == rig.physics_hash(long)
    assert rig.content_hash(same) != rig.content_hash(long)
    assert rig.gains_rig_warning(recorded, same, "g.yaml") is None
    assert rig.gains_rig_warning({"rig": rig.provenance(long)}, same, "g.yaml") is None
    # Another physics: the keys that differ are named, with both values.
    other = dataclasses.replace(same, beta_e_scale=0.8)
    msg = rig.gains_rig_warning(recorded, other, "g.yaml")
    assert "fluid.beta_e_scale 1 there, 0.8 here" in msg and "\n" not in msg
    msg = rig.gains_rig_warning({}, long, "g.yaml")
    assert "line.length_m 3.474 there, 10 here" in msg
    assert "valve.p_supply_pa 1.5e7 there, 2.1e7 here" in msg
    # Through the CLI: a gain file tuned on the paper's rig, loaded onto a renamed paper rig
    # with its own uncertainty block, is silent; onto a longer line it warns in one line.
    gains = "tuning/results/tuned_pi.yaml"
    warn_if_gains_from_another_rig(gains, rig.Rig(name="mine", uncertainty={"depth_m": 0.0}))
    assert capsys.readouterr().err == ""
    warn_if_gains_from_another_rig(gains, long)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "tuned on rig" in err and "line.length_m" in err, err

"""Rig files (schema hydrajax.rig/v1, issue 16): round trips, derived quantities, bad files."""

import dataclasses
import json

import jax
import numpy as np
import pytest
import yaml

from hydrajax import cli, rig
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
    # beta_e_scale multiplies the depth model's bulk modulus (exactly; SPEC 1 oil otherwise).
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
    # Full-spool flow of one edge at Ps / 2 (SPEC 3 orifice law); 4.59 L/min on Table 2.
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

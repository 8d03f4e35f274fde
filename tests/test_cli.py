"""Command-line edge (hydrajax.cli): JSON against model.md §1-3, plot file, error contract."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from hydrajax import cli
from hydrajax.physics import fluid, line

# Reference line of the exact checks: nu 44e-6, beta_e 7e8, rho 850, default geometry (Table 2).
REF_FLUID = ["--nu", "44e-6", "--beta-e", "7e8", "--rho", "850"]
REF_LINE = ["line", *REF_FLUID, "--modes", "6", "--method", "jw", "--freq-hz", "10,57.88,100"]
FLUID_KEYS = {
    "p_amb_pa",
    "nu_m2_per_s",
    "beta_e_pa",
    "rho_kg_per_m3",
    "c_m_per_s",
    "dissipation_number",
}
LINE_KEYS = {"freq_hz", "exact", "modal", "first_peak_hz", "first_peak_gain", "dc_modal"}
ENTRY_KEYS = {"pd_pu", "pd_qd", "qu_pu", "qu_qd"}


def run_cli(capsys, argv):
    """main(argv) in-process; returns (exit status, stdout, stderr)."""
    rc = cli.main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def run_json(capsys, argv):
    """main(argv + --json); asserts success and a clean stderr, returns the parsed JSON."""
    rc, out, err = run_cli(capsys, [*argv, "--json"])
    assert rc == 0, err
    assert err == ""
    return json.loads(out)


def with_option(argv, option, value):
    """argv with ``option``'s value replaced (or the option appended when absent)."""
    argv = list(argv)
    if option in argv:
        argv[argv.index(option) + 1] = value
        return argv
    return [*argv, option, value]


def without_option(argv, option):
    """argv with ``option`` and its value removed."""
    argv = list(argv)
    k = argv.index(option)
    return argv[:k] + argv[k + 2 :]


def laminar_resistance(nu, rho, length=3.474, d=0.004):
    """R = 128 mu l / (pi d^4), the DC resistance of eq. (1) (model.md §2)."""
    return 128.0 * nu * rho * length / (math.pi * d**4)


# ----------------------------------------------------------------------------------------
# fluid
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("depth_m", "nu_cst", "beta_gpa", "rho"),
    [(0.0, 44.0, 0.70, 862.9), (4500.0, 93.0, 0.76, 883.1), (11000.0, 297.7, 0.82, 908.0)],
)
def test_fluid_json_matches_spec_table(capsys, depth_m, nu_cst, beta_gpa, rho):
    got = run_json(capsys, ["fluid", "--depth-m", f"{depth_m:g}"])
    assert set(got) == FLUID_KEYS
    # model.md §1 gives these to 3-4 significant figures; 1 % tolerance.
    np.testing.assert_allclose(got["nu_m2_per_s"] * 1e6, nu_cst, rtol=1e-2)
    np.testing.assert_allclose(got["beta_e_pa"] / 1e9, beta_gpa, rtol=1e-2)
    np.testing.assert_allclose(got["rho_kg_per_m3"], rho, rtol=1e-2)
    # The paper's depth map is exact at its three nodes: 0 / 45 / 115 MPa; rounding only.
    np.testing.assert_allclose(got["p_amb_pa"], {0.0: 0.0, 4500.0: 45e6, 11000.0: 115e6}[depth_m])
    # c = sqrt(beta_e / rho) and Dn of the default line are identities: float64 rounding only.
    np.testing.assert_allclose(got["c_m_per_s"], math.sqrt(got["beta_e_pa"] / got["rho_kg_per_m3"]))
    const = line.line_constants(fluid.fluid_at_depth(depth_m), line.LineGeometry())
    np.testing.assert_allclose(got["dissipation_number"], float(const.dissipation_number))


def test_fluid_table_uses_engineering_units(capsys):
    rc, out, err = run_cli(capsys, ["fluid", "--depth-m", "4500"])
    assert rc == 0 and err == ""
    for unit in ("MPa", "cSt", "GPa", "kg/m^3", "m/s"):
        assert unit in out
    # 45 MPa printed in MPa with 3 decimals: the SI value must have been converted.
    assert "45.000" in out


def test_temperature_changes_viscosity(capsys):
    cold = run_json(capsys, ["fluid", "--depth-m", "0"])
    warm = run_json(capsys, ["fluid", "--depth-m", "0", "--temperature-c", "20"])
    # Oil thins when warmed (fluid.VISCOSITY_TEMP_COEFF_PER_K > 0): the option is passed on.
    assert warm["nu_m2_per_s"] < cold["nu_m2_per_s"]


def test_extrapolated_depth_is_allowed_with_flag_and_noted(capsys):
    rc, out, err = run_cli(
        capsys, ["fluid", "--depth-m", "12000", "--allow-extrapolation", "--json"]
    )
    assert rc == 0
    assert json.loads(out)["p_amb_pa"] > 115e6  # beyond the map's last node
    assert err.startswith("hydrajax: warning:") and err.count("\n") == 1


def test_installed_module_runs_in_a_fresh_process():
    proc = subprocess.run(
        [sys.executable, "-m", "hydrajax", "fluid", "--depth-m", "0", "--json"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout)
    assert set(got) == FLUID_KEYS
    # Same 1 % tolerance as above; a fresh process sets float64 itself (CLI edge).
    np.testing.assert_allclose(got["beta_e_pa"], 0.70e9, rtol=1e-2)


# ----------------------------------------------------------------------------------------
# line
# ----------------------------------------------------------------------------------------


@pytest.fixture
def ref_report(capsys):
    return run_json(capsys, REF_LINE)


def test_line_json_layout(ref_report):
    assert set(ref_report) == LINE_KEYS
    assert ref_report["freq_hz"] == [10.0, 57.88, 100.0]
    for model in ("exact", "modal"):
        assert set(ref_report[model]) == ENTRY_KEYS
        for key in ENTRY_KEYS:
            pairs = ref_report[model][key]
            assert len(pairs) == 3  # one [re, im] per requested frequency
            assert all(len(p) == 2 and all(math.isfinite(x) for x in p) for p in pairs)
    assert (
        set(ref_report["first_peak_hz"])
        == set(ref_report["first_peak_gain"])
        == {
            "exact",
            "modal",
        }
    )


def test_line_reference_peak_matches_spec(ref_report):
    f_exact = ref_report["first_peak_hz"]["exact"]
    g_exact = ref_report["first_peak_gain"]["exact"]
    # The exact line's first peak is 57.88 Hz / 4.548 (4 figures); allow their rounding plus
    # the parabola refinement error.
    assert abs(f_exact - 57.88) <= 0.05
    assert abs(g_exact - 4.548) <= 0.01
    # Acceptance for jw with n >= 4 at nu <= 93e-6: first peak within 2.5 %.
    assert abs(ref_report["first_peak_hz"]["modal"] / f_exact - 1.0) <= 0.025


def test_line_response_at_peak_equals_peak_gain(ref_report):
    h11 = complex(*ref_report["exact"]["pd_pu"][1])  # requested 57.88 Hz, ~at the peak
    # |sech| is flat at its maximum: 0.005 Hz off the peak changes it by ~1e-5 relative.
    np.testing.assert_allclose(abs(h11), ref_report["first_peak_gain"]["exact"], rtol=1e-3)


def test_exact_response_is_reciprocal(ref_report):
    ex = {k: np.array([complex(*p) for p in v]) for k, v in ref_report["exact"].items()}
    # Exact line: H11 = H22 = sech(Gamma) and det H = sech^2 + tanh^2 = 1 (model.md §2);
    # the entries span 1e-11 .. 3e11, so rounding leaves ~1e-12 in the determinant.
    np.testing.assert_allclose(ex["pd_pu"], ex["qu_qd"], rtol=1e-12)
    det = ex["pd_pu"] * ex["qu_qd"] - ex["pd_qd"] * ex["qu_pu"]
    np.testing.assert_allclose(det, 1.0, atol=1e-9)


def test_line_dc_modal_is_laminar_resistance(ref_report):
    r = laminar_resistance(44e-6, 850.0)
    dc = np.array(ref_report["dc_modal"])
    assert dc.shape == (2, 2)
    # G makes the modal DC gain exact (model.md §3: to 1e-12); 1e-10 leaves room for rounding.
    np.testing.assert_allclose(dc[[0, 1, 0], [0, 1, 1]], [1.0, 1.0, -r], rtol=1e-10)
    # The zero entry, on the scale 1/R of a flow per pressure, to the same relative 1e-10.
    assert abs(dc[1, 0]) * r <= 1e-10


def test_first_peak_is_independent_of_requested_frequencies(capsys, ref_report):
    other = run_json(capsys, with_option(REF_LINE, "--freq-hz", "3"))
    # Both come from the same dense grid, so they must agree to the last bit.
    assert other["first_peak_hz"] == ref_report["first_peak_hz"]
    assert other["first_peak_gain"] == ref_report["first_peak_gain"]


def test_line_from_depth_and_override(capsys):
    base = ["line", "--depth-m", "0", "--modes", "4", "--method", "linear", "--freq-hz", "10"]
    props = fluid.fluid_at_depth(0.0)
    r_depth = laminar_resistance(float(props.nu_m2_per_s), float(props.rho_kg_per_m3))
    dc = run_json(capsys, base)["dc_modal"]
    # DC exact by construction of G (see above); here it checks which fluid was used.
    np.testing.assert_allclose(dc[0][1], -r_depth, rtol=1e-10)
    # --nu on top of --depth-m overrides only the viscosity (model.md §1: overridable).
    dc_nu = run_json(capsys, [*base, "--nu", "93e-6"])["dc_modal"]
    r_nu = laminar_resistance(93e-6, float(props.rho_kg_per_m3))
    np.testing.assert_allclose(dc_nu[0][1], -r_nu, rtol=1e-10)


def test_line_geometry_options_change_resistance(capsys):
    argv = with_option(with_option(REF_LINE, "--length-m", "2"), "--diameter-m", "0.005")
    dc = run_json(capsys, argv)["dc_modal"]
    # R = 128 mu l / (pi d^4) with the given l and d; G keeps it exact (1e-10 as above).
    np.testing.assert_allclose(dc[0][1], -laminar_resistance(44e-6, 850.0, 2.0, 0.005), rtol=1e-10)


def test_line_table_lists_every_frequency_and_the_peaks(capsys):
    rc, out, err = run_cli(capsys, REF_LINE)
    assert rc == 0 and err == ""
    assert "cSt" in out and "GPa" in out  # fluid shown in engineering units
    for f in ("10.000", "57.880", "100.000"):
        assert f in out
    assert "first peak of |Pd/Pu|, exact: 57.88 Hz" in out
    assert "first peak of |Pd/Pu|, modal:" in out


def test_plot_writes_png_atomically(capsys, tmp_path):
    target = tmp_path / "bode.png"
    rc, out, err = run_cli(capsys, [*REF_LINE, "--plot", str(target)])
    assert rc == 0, err
    data = target.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000
    # Atomic write: only the final file remains, no temp file beside it.
    assert [p.name for p in tmp_path.iterdir()] == ["bode.png"]
    assert f"plot written to {target}" in out


def test_plot_with_json_keeps_stdout_pure_json(capsys, tmp_path):
    target = tmp_path / "bode.png"
    rc, out, err = run_cli(capsys, [*REF_LINE, "--json", "--plot", str(target)])
    assert rc == 0 and err == ""
    assert set(json.loads(out)) == LINE_KEYS
    assert target.stat().st_size > 0


# ----------------------------------------------------------------------------------------
# help, debug
# ----------------------------------------------------------------------------------------


def test_line_runs_with_a_depth_alone_and_plots_magnitude_and_phase(capsys, tmp_path):
    # `hydrajax line --depth-m 6000 --plot F.png` needs no other option.
    target = tmp_path / "bode.png"
    rc, out, err = run_cli(capsys, ["line", "--depth-m", "6000", "--plot", str(target)])
    assert rc == 0 and err == "", err
    assert "n = 6 modes, method fitted" in out  # the plant's own lines are the default
    for f in ("1.000", "10.000", "50.000", "100.000"):  # the default table
        assert f in out
    assert target.stat().st_size > 10_000


def test_line_defaults_are_the_plants_lines():
    from hydrajax.cli import line as line_cli
    from hydrajax.physics.plant import DEFAULT_TRUTH_MODES, PlantParams

    method = PlantParams.__dataclass_fields__["modal_method"].default
    assert line_cli.DEFAULT_MODES == DEFAULT_TRUTH_MODES and method == line_cli.DEFAULT_METHOD


def test_freq_range_sets_the_plot_grid(ref_report):
    from hydrajax.cli import line as line_cli

    const = line.line_constants(fluid.fluid_at_depth(0.0), line.LineGeometry())
    grid = line_cli.plot_grid_hz(ref_report, const, (2.0, 500.0))
    # geomspace ends exactly on its bounds (to rounding of exp(log(x))).
    assert grid[0] == pytest.approx(2.0, rel=1e-12) and grid[-1] == pytest.approx(500.0, rel=1e-12)


def test_peak_legend_is_in_the_axis_unit(ref_report):
    from hydrajax.cli import line as line_cli

    label = line_cli._peak_label("exact", "exact", ref_report)
    gain = ref_report["first_peak_gain"]["exact"]
    assert f"{20 * math.log10(gain):.2f} dB" in label and f"x{gain:.4g}" in label


def test_command_stubs_carry_the_commands_own_help():
    # `hydrajax --help` lists one-line stubs (only the command asked for is imported):
    # their help must be the command modules' own.
    full = cli.build_parser()
    stubs = cli.build_parser(["fluid"])

    def helps(parser):
        action = next(a for a in parser._actions if a.dest == "command")
        return {a.dest: a.help for a in action._choices_actions}

    assert helps(full) == helps(stubs) == cli.COMMAND_HELP


def test_help_exits_zero(capsys):
    rc, out, _ = run_cli(capsys, ["line", "--help"])
    assert rc == 0 and "--freq-hz" in out


def test_debug_flag_reraises(capsys):
    with pytest.raises(cli.UsageError, match="--depth-m"):
        cli.main(["--debug", "fluid", "--depth-m", "-1"])


# ----------------------------------------------------------------------------------------
# bad input: exit 2, one stderr line naming the argument and the value
# ----------------------------------------------------------------------------------------

BASE = [*REF_LINE[:-1], "10"]  # the reference line at one frequency
BAD_INPUTS = {
    "negative depth": (["fluid", "--depth-m", "-5"], ["--depth-m", "-5"]),
    "depth beyond map": (["fluid", "--depth-m", "12000"], ["--depth-m", "12000", "extrapol"]),
    "depth nan": (["fluid", "--depth-m", "nan"], ["--depth-m", "nan"]),
    "depth inf": (["fluid", "--depth-m", "inf"], ["--depth-m", "inf"]),
    "depth text": (["fluid", "--depth-m", "deep"], ["--depth-m", "deep"]),
    "depth missing": (["fluid"], ["--depth-m"]),
    "temperature text": (["fluid", "--depth-m", "0", "--temperature-c", "x"], ["--temperature-c"]),
    "temperature out of range": (
        ["fluid", "--depth-m", "0", "--temperature-c", "3000"],
        ["--temperature-c", "3000", "135"],
    ),
    "line depth negative": (
        ["line", "--depth-m", "-1", "--modes", "2", "--method", "jw", "--freq-hz", "10"],
        ["--depth-m", "-1"],
    ),
    "line depth beyond": (
        ["line", "--depth-m", "20000", "--modes", "2", "--method", "jw", "--freq-hz", "10"],
        ["--depth-m", "20000"],
    ),
    "zero modes": (with_option(BASE, "--modes", "0"), ["--modes", "'0'", ">= 1"]),
    "fractional modes": (with_option(BASE, "--modes", "2.5"), ["--modes", "2.5"]),
    "unknown method": (with_option(BASE, "--method", "pade"), ["--method", "pade", "jw"]),
    "empty freq list": (with_option(BASE, "--freq-hz", ""), ["--freq-hz", "''"]),
    "text freq": (with_option(BASE, "--freq-hz", "10,abc"), ["--freq-hz", "abc"]),
    "empty freq entry": (with_option(BASE, "--freq-hz", "10,,20"), ["--freq-hz", "10,,20"]),
    "negative freq": (with_option(BASE, "--freq-hz", "10,-1"), ["--freq-hz", "-1", "> 0"]),
    "zero freq": (with_option(BASE, "--freq-hz", "0"), ["--freq-hz", "'0'"]),
    "nan freq": (with_option(BASE, "--freq-hz", "nan"), ["--freq-hz", "nan"]),
    "negative nu": (with_option(BASE, "--nu", "-1"), ["--nu", "-1", "> 0"]),
    "zero beta": (with_option(BASE, "--beta-e", "0"), ["--beta-e", "'0'"]),
    "negative rho": (with_option(BASE, "--rho", "-850"), ["--rho", "-850"]),
    "text nu": (with_option(BASE, "--nu", "thick"), ["--nu", "thick"]),
    "inf beta": (with_option(BASE, "--beta-e", "inf"), ["--beta-e", "inf"]),
    "zero length": (with_option(BASE, "--length-m", "0"), ["--length-m", "'0'"]),
    "negative diameter": (with_option(BASE, "--diameter-m", "-0.004"), ["--diameter-m", "-0.004"]),
    "absurd nu overflows": (with_option(BASE, "--nu", "1e300"), ["--nu 1e+300", "non-finite"]),
    "missing rho": (without_option(BASE, "--rho"), ["--rho", "--depth-m"]),
    "no fluid at all": (
        without_option(without_option(without_option(BASE, "--rho"), "--nu"), "--beta-e"),
        ["--depth-m", "--nu"],
    ),
    "temperature without depth": (
        with_option(BASE, "--temperature-c", "20"),
        ["--temperature-c", "20", "--depth-m"],
    ),
    "freq range reversed": (
        with_option(BASE, "--freq-range", "100:10"),
        ["--freq-range", "100:10"],
    ),
    "freq range text": (with_option(BASE, "--freq-range", "1-100"), ["--freq-range", "F1:F2"]),
    "freq range zero": (with_option(BASE, "--freq-range", "0:100"), ["--freq-range", "0 < F1"]),
    "plot not png": (with_option(BASE, "--plot", "bode.jpg"), ["--plot", "bode.jpg", ".png"]),
    "plot folder missing": (
        with_option(BASE, "--plot", "/nonexistent-hydrajax-folder/bode.png"),
        ["--plot", "nonexistent-hydrajax-folder"],
    ),
    "unknown option": ([*BASE, "--colour", "red"], ["--colour"]),
    "unknown command": (["frobnicate"], ["frobnicate", "fluid"]),
    "no command": ([], ["required"]),
    "tune arguments": (["tune", "--iterations", "0"], ["--iterations"]),
}


@pytest.mark.parametrize(("argv", "named"), BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_input_exits_2_with_one_line(capsys, argv, named):
    rc, out, err = run_cli(capsys, argv)
    assert rc == 2
    assert out == ""
    assert err.startswith("hydrajax: error: ")
    assert err.count("\n") == 1 and err.endswith("\n")  # exactly one line, no usage dump
    assert "Traceback" not in err
    for text in named:  # names the argument, the value and what is allowed
        assert text in err


def test_cpu_devices_come_with_long_collective_timeouts(monkeypatch):
    # A sharded job on a shared machine must not abort when one core is 40 s late (XLA's
    # default terminate timeout; it killed two robust jobs): the CLI raises the limits
    # together with the device count, and leaves the environment as it was.
    import os

    import jax

    from hydrajax.cli import common

    seen = {}
    monkeypatch.delenv("XLA_FLAGS", raising=False)
    monkeypatch.setattr(common.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    monkeypatch.setattr(jax, "devices", lambda: seen.setdefault("flags", os.environ["XLA_FLAGS"]))
    common.cpu_cores_as_devices()
    flags = seen["flags"].split()
    assert "--xla_force_host_platform_device_count=2" in flags
    assert set(common.COLLECTIVE_TIMEOUT_FLAGS) <= set(flags)
    assert "XLA_FLAGS" not in os.environ
    # A user's own timeout wins.
    mine = "--xla_cpu_collective_call_terminate_timeout_seconds=5"
    monkeypatch.setenv("XLA_FLAGS", mine)
    seen.clear()
    common.cpu_cores_as_devices()
    assert seen["flags"].split().count(mine) == 1
    assert "terminate_timeout_seconds=1800" not in seen["flags"]


def test_cpu_devices_come_with_spare_execute_threads(monkeypatch):
    # Against the 2-device hang (common.SPARE_EXECUTE_THREADS): with the devices the CLI
    # sizes XLA's execute pool to cores + 2 while the CPU client starts, then restores the
    # environment; a user's own PJRT_NPROC wins.
    import jax

    from hydrajax.cli import common

    seen = {}
    monkeypatch.delenv("XLA_FLAGS", raising=False)
    monkeypatch.delenv("PJRT_NPROC", raising=False)
    monkeypatch.delenv("NPROC", raising=False)
    monkeypatch.setattr(common.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    monkeypatch.setattr(jax, "devices", lambda: seen.setdefault("pool", os.environ["PJRT_NPROC"]))
    common.cpu_cores_as_devices()
    assert seen["pool"] == str(2 + common.SPARE_EXECUTE_THREADS)
    assert "PJRT_NPROC" not in os.environ
    monkeypatch.setenv("PJRT_NPROC", "7")
    seen.clear()
    common.cpu_cores_as_devices()
    assert seen["pool"] == "7" and os.environ["PJRT_NPROC"] == "7"


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads in /proc")
def test_xla_sizes_its_cpu_pools_from_pjrt_nproc():
    # The variable must reach XLA (xla::DefaultThreadPoolSize reads it when the CPU client
    # starts): its intra-op pool, named tf_XLAEigen, then has exactly that many threads.
    code = (
        "import os, jax; jax.devices()\n"
        "names = [open(f'/proc/self/task/{t}/comm').read().strip()"
        " for t in os.listdir('/proc/self/task')]\n"
        "print(names.count('tf_XLAEigen'))"
    )
    env = dict(os.environ, PJRT_NPROC="5", XLA_FLAGS="--xla_force_host_platform_device_count=2")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "5"

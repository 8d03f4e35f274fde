"""The exported C controller (``hydrajax export``, hydrajax/export/): warnings, parity with
the JAX controller (open-loop replay and in the loop), bad input, depth, provenance, CLI.

The default suite runs one representative case of each parity check; the full matrix (3
controllers x 3 depths x 3 references, and a modified rig) is marked slow.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from hydrajax import cli, gains_io
from hydrajax import rig as rig_mod
from hydrajax.export import codegen, parity, runtime
from hydrajax.export import tables as tables_mod

GAINS = {kind: f"tuning/results/tuned_{kind}.yaml" for kind in ("pi", "eabc", "efabc")}
# The parity depths are nodes of the test grid (the tabulated matrices are the JAX ones to
# the bit there); 5500 m is a node between them, so interpolation runs on both sides.
TEST_DEPTHS_M = np.array([0.0, 4500.0, 5500.0, 11000.0])

# Parity tolerance on every compared quantity, relative to its range (u_max for the
# command, A1 P_s for the force, k_max - k_min for a gain): the acceptance figure.  Float64
# rounding differences between XLA and the C code measure 1e-16..1e-12 of these ranges.
PARITY_TOL = 1e-9
# In-loop indices: relative agreement; the two loops differ only by rounding, which the
# plant does not amplify (measured ~1e-13).
INDEX_TOL = 1e-6

needs_cc = pytest.mark.skipif(
    runtime.compiler() is None, reason="no C compiler ($CC, gcc, cc) on this machine"
)


def _params(kind):
    return gains_io.load_gains(GAINS[kind]).params


def _modified_rig():
    """A rig unlike the paper's: longer, wider lines, 21 MPa supply, half the load
    stiffness, aerated oil, 5 ms sampling."""
    base = rig_mod.Rig()
    return dataclasses.replace(
        base,
        name="modified test rig",
        beta_e_scale=0.8,
        line=dataclasses.replace(base.line, length_m=5.0, diameter_m=0.005),
        cylinder=dataclasses.replace(base.cylinder, stiffness_n_per_m=0.5 * 2.0e7),
        valve=dataclasses.replace(base.valve, p_supply_pa=21e6),
        ts_s=0.005,
    )


_EXPORTS = {}


def _export(tmp_path_factory, kind, rig=None, params=None):
    """(CController, ExportTables, folder) of a controller, exported once per pytest run;
    ``kind`` may carry a ``_label`` naming a variant ``params`` of that kind."""
    key = (kind, None if rig is None else rig.name, params is None)
    kind = kind.split("_")[0]
    if key not in _EXPORTS:
        p = _params(kind) if params is None else params
        tables = tables_mod.export_tables(p, rig, TEST_DEPTHS_M)
        out = tmp_path_factory.mktemp(f"export_{kind}")
        codegen.write_c(out, tables, codegen.provenance(p, GAINS[kind], rig, None, TEST_DEPTHS_M))
        _EXPORTS[key] = (runtime.CController.build(out), tables, out)
    return _EXPORTS[key]


# ----------------------------------------------------------------------------------------
# Warnings
# ----------------------------------------------------------------------------------------


@needs_cc
@pytest.mark.parametrize("kind", ["pi", "efabc"])
def test_exported_code_compiles_warning_free_as_c99(tmp_path_factory, kind):
    _, _, out = _export(tmp_path_factory, kind)
    proc = runtime.compile_checked(out)
    # -Wall -Wextra -Werror -pedantic: any diagnostic fails the build, so stderr is empty.
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    # Dependency-free: the sources include only their own headers and <math.h>.
    for name in codegen.SOURCES:
        includes = [ln for ln in (out / name).read_text().splitlines() if ln.startswith("#include")]
        assert set(includes) <= {
            "#include <math.h>",
            '#include "hydrajax_ctrl.h"',
            '#include "hydrajax_ctrl_constants.h"',
        }
    assert "malloc" not in (out / "hydrajax_ctrl.c").read_text()


# ----------------------------------------------------------------------------------------
# Parity
# ----------------------------------------------------------------------------------------


def _assert_replay(errors):
    assert errors.u_rel <= PARITY_TOL, errors
    assert errors.force_rel <= PARITY_TOL, errors
    assert errors.k1_rel <= PARITY_TOL and errors.k2_rel <= PARITY_TOL, errors
    assert errors.theta4_rel <= PARITY_TOL and errors.theta5_rel <= PARITY_TOL, errors
    assert errors.held_equal and errors.saturated_mismatch == 0, errors
    # The streams stay inside the C code's plausibility window, so both controllers see
    # the same readings (the window is checked by the bad-input tests).
    assert errors.out_of_range == 0, errors


def _assert_indices(run, traj_c):
    diffs = parity.index_differences(run.trajectory, traj_c, run.reference_name, run.config.ts_s)
    assert max(diffs.values()) <= INDEX_TOL, diffs


_RUNS = {}


def _run(kind, depth_m, reference, rig=None):
    key = (kind, depth_m, reference, None if rig is None else rig.name)
    if key not in _RUNS:
        _RUNS[key] = parity.jax_run(
            _params(kind), rig, depth_m, reference, faults=parity.parity_faults()
        )
    return _RUNS[key]


@needs_cc
def test_replay_and_in_loop_parity_efabc_4500m_staircase_with_noise_and_faults(
    tmp_path_factory,
):
    ctrl, tables, _ = _export(tmp_path_factory, "efabc")
    run = _run("efabc", 4500.0, "staircase")
    errors = parity.replay_errors(ctrl, run, _params("efabc"), tables)
    _assert_replay(errors)
    # The dropout from 16 s is in the stream: 400 held samples, flagged alike by both.
    assert errors.held_samples == 400
    _assert_indices(run, parity.in_loop(ctrl, run))


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("reference", ["square", "sine", "staircase"])
@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
@pytest.mark.parametrize("kind", ["pi", "eabc", "efabc"])
def test_replay_parity_matrix(tmp_path_factory, kind, depth_m, reference):
    ctrl, tables, _ = _export(tmp_path_factory, kind)
    _assert_replay(
        parity.replay_errors(ctrl, _run(kind, depth_m, reference), _params(kind), tables)
    )


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
@pytest.mark.parametrize("kind", ["pi", "eabc", "efabc"])
def test_in_loop_parity_matrix(tmp_path_factory, kind, depth_m):
    ctrl, _, _ = _export(tmp_path_factory, kind)
    run = _run(kind, depth_m, "square")
    _assert_indices(run, parity.in_loop(ctrl, run))


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("depth_m", [0.0, 4500.0, 11000.0])
@pytest.mark.parametrize("kind", ["pi", "efabc"])
def test_parity_on_a_modified_rig(tmp_path_factory, kind, depth_m):
    rig = _modified_rig()
    ctrl, tables, _ = _export(tmp_path_factory, kind, rig)
    # The rig's own sampling period is exported and used by both loops.
    assert tables.scalars["ts_s"] == 0.005
    run = _run(kind, depth_m, "square", rig)
    _assert_replay(parity.replay_errors(ctrl, run, _params(kind), tables))
    _assert_indices(run, parity.in_loop(ctrl, run))


@needs_cc
@pytest.mark.slow
def test_parity_with_every_front_end_option_on(tmp_path_factory):
    """DC anchor, pre-filters, line-drop correction and reference edge shaping (where the
    controller has them), min firing: the branches the shipped gain files leave off."""
    p = _params("efabc")
    fuzzy = dataclasses.replace(p.fuzzy, firing="min")
    fields = {f.name for f in dataclasses.fields(p)}
    extra = {}
    if "line_drop_weight" in fields:
        # A light correction: heavier ones make the controller's own loop (command ->
        # spool model -> line drop -> force estimate -> command) grow rounding differences.
        extra.update(line_drop_weight=0.1, line_drop_rad_per_s=2.0)
    if "edge_shaping_tau_s" in fields:
        extra.update(edge_shaping_tau_s=0.05)
    p = dataclasses.replace(
        p,
        dc_anchor_rad_per_s=8.0,
        prefilter_tau_x_p_s=0.002,
        prefilter_tau_p_s=0.003,
        fuzzy=fuzzy,
        **extra,
    )
    ctrl, tables, _ = _export(tmp_path_factory, "efabc", params=p)
    from hydrajax.export import parity as par

    for reference in ("sine", "square"):
        run = par.jax_run(p, None, 11000.0, reference, faults=par.parity_faults())
        _assert_replay(par.replay_errors(ctrl, run, p, tables))


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("kind", ["eabc", "efabc"])
def test_parity_with_the_other_static_options(tmp_path_factory, kind):
    """Adaptation frozen, chamber volumes without the line oil, the fitted estimator lines:
    the static branches the shipped gain files do not take."""
    p = dataclasses.replace(
        _params(kind), adapt=False, include_line_volume=False, estimator_lines="fitted"
    )
    ctrl, tables, _ = _export(tmp_path_factory, f"{kind}_static", params=p)
    assert tables.adapt is False and tables.estimator_lines == "fitted"
    run = parity.jax_run(p, None, 4500.0, "square", faults=parity.parity_faults())
    errors = parity.replay_errors(ctrl, run, p, tables)
    _assert_replay(errors)
    assert errors.theta4_rel == 0.0  # frozen: both keep the initial value exactly


# ----------------------------------------------------------------------------------------
# Bad input: non-finite or implausible readings and references
# ----------------------------------------------------------------------------------------

REST = (0.0, 7.1e6, 7.9e6)  # readings near the rig's rest at 0 N (m, Pa, Pa)


def _steps(ctrl, readings, refs, depth_m=0.0):
    ctrl.init(depth_m, readings[0])
    return [ctrl.step(m, r, rd) for m, (r, rd) in zip(readings, refs, strict=True)]


@needs_cc
@pytest.mark.parametrize("channel", [0, 1, 2])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 1e12])
def test_a_bad_reading_is_held_flagged_and_never_reaches_the_valve(tmp_path_factory, channel, bad):
    ctrl, _, _ = _export(tmp_path_factory, "efabc")
    good = [REST, (1e-6, 7.3e6, 7.7e6), (2e-6, 7.5e6, 7.5e6)]
    broken = [list(m) for m in good]
    broken[2][channel] = bad
    held = [list(m) for m in good]
    held[2][channel] = good[1][channel]  # what the controller should use instead
    refs = [(1000.0, 100.0)] * 3
    clean = _steps(ctrl, [tuple(m) for m in held], refs)
    faulty = _steps(ctrl, [tuple(m) for m in broken], refs)
    u, diag = faulty[2]
    assert math.isfinite(u) and abs(u) <= 10.0
    # Documented behaviour: the bad reading (that channel only) is replaced by its last good
    # value, so the command is the one that reading gives, to the bit.
    assert u == clean[2][0]
    assert diag["flags"] & runtime.FLAG_HELD
    why = runtime.FLAG_NONFINITE if not math.isfinite(bad) else runtime.FLAG_OUT_OF_RANGE
    assert diag["flags"] & why


@needs_cc
@pytest.mark.parametrize("which", [0, 1])
def test_a_non_finite_reference_is_held_and_flagged(tmp_path_factory, which):
    ctrl, _, _ = _export(tmp_path_factory, "eabc")
    readings = [REST, REST, REST]
    good = [(1000.0, 100.0)] * 3
    bad = [list(r) for r in good]
    bad[2][which] = math.nan
    u_good = _steps(ctrl, readings, good)[2][0]
    u_bad, diag = _steps(ctrl, readings, [tuple(r) for r in bad])[2]
    assert u_bad == u_good  # the last good reference, to the bit
    assert diag["flags"] & runtime.FLAG_REF_HELD


@needs_cc
def test_no_good_first_reading_gives_zero_until_one_arrives(tmp_path_factory):
    ctrl, _, _ = _export(tmp_path_factory, "pi")
    assert ctrl.init(0.0, (math.nan, 7.1e6, 7.9e6)) == -2  # HJ_ERR_MEAS
    u, diag = ctrl.step((0.0, math.nan, 7.9e6), 1000.0, 0.0)
    assert u == 0.0 and diag["flags"] & runtime.FLAG_NOT_READY
    # The first complete reading starts the controller as hj_init would have.
    u_late, diag = ctrl.step(REST, 1000.0, 0.0)
    ctrl.init(0.0, REST)
    u_init, _ = ctrl.step(REST, 1000.0, 0.0)
    assert u_late == u_init and not diag["flags"] & runtime.FLAG_NOT_READY


# ----------------------------------------------------------------------------------------
# Depth
# ----------------------------------------------------------------------------------------


@needs_cc
def test_set_depth_interpolates_the_table_and_clamps_outside_it(tmp_path_factory):
    ctrl, tables, _ = _export(tmp_path_factory, "efabc")
    nz = tables.phi.shape[1]
    ctrl.init(0.0, REST)
    assert ctrl.set_depth(4500.0) == 0
    phi, g_prev, g_now = ctrl.front_end_matrices(nz)
    # At a tabulated depth: the JAX matrices to the bit.
    assert np.array_equal(phi, tables.phi[1]) and np.array_equal(g_now, tables.gamma_now[1])
    assert ctrl.set_depth(5000.0) == 0
    phi, g_prev, _ = ctrl.front_end_matrices(nz)
    t = (5000.0 - 4500.0) / (5500.0 - 4500.0)
    # Between two: (1 - t) a + t b, the same operations in NumPy give the same bits.
    assert np.array_equal(phi, (1.0 - t) * tables.phi[1] + t * tables.phi[2])
    assert np.array_equal(g_prev, (1.0 - t) * tables.gamma_prev[1] + t * tables.gamma_prev[2])
    assert ctrl.set_depth(12000.0) == 1  # HJ_DEPTH_CLAMPED: the table ends at 11,000 m
    assert np.array_equal(ctrl.front_end_matrices(nz)[0], tables.phi[-1])
    assert ctrl.set_depth(math.nan) == -1  # HJ_ERR_DEPTH: the old depth is kept
    assert np.array_equal(ctrl.front_end_matrices(nz)[0], tables.phi[-1])
    assert ctrl.init(-5.0, REST) == 1
    assert np.array_equal(ctrl.front_end_matrices(nz)[0], tables.phi[0])


@needs_cc
def test_a_mid_run_depth_change_keeps_the_command_finite_and_continuous(tmp_path_factory):
    ctrl, tables, _ = _export(tmp_path_factory, "eabc")
    ctrl.init(4000.0, REST)
    u = [ctrl.step(REST, 0.0, 0.0)[0] for _ in range(50)]
    ctrl.set_depth(4100.0)
    u_after = ctrl.step(REST, 0.0, 0.0)[0]
    # A 100 m move changes the oil by ~1 %: at rest the command moves by far less than
    # 1 % of u_max in one sample.
    assert math.isfinite(u_after) and abs(u_after - u[-1]) < 0.01 * tables.scalars["u_max_ma"]


# ----------------------------------------------------------------------------------------
# Provenance and the drift guard
# ----------------------------------------------------------------------------------------


def test_provenance_names_gains_rig_version_and_line_models(tmp_path_factory):
    p = _params("pi")
    tables = tables_mod.export_tables(p, None, TEST_DEPTHS_M)
    out = tmp_path_factory.mktemp("prov")
    codegen.write_c(out, tables, codegen.provenance(p, GAINS["pi"], None, None, TEST_DEPTHS_M))
    prov = json.loads((out / codegen.PROVENANCE).read_text())
    import hashlib

    import hydrajax

    with open(GAINS["pi"], "rb") as f:
        blob = f.read()
    assert prov["gains"]["sha256"] == hashlib.sha256(blob).hexdigest()
    assert prov["rig"]["hash"] == rig_mod.content_hash(rig_mod.Rig())
    assert prov["hydrajax_version"] == hydrajax.__version__
    assert prov["line_models"] == rig_mod.line_models(None, p.estimator_lines)
    assert prov["depth_table_m"] == {"start": 0.0, "stop": 11000.0, "count": 4}
    # The header carries the same record for whoever only has the C files.
    assert prov["rig"]["hash"] in (out / codegen.CONSTANTS).read_text()


def test_constants_are_exact_hexadecimal_doubles(tmp_path_factory):
    p = _params("efabc")
    tables = tables_mod.export_tables(p, None, TEST_DEPTHS_M)
    text = codegen.constants_header(tables, {})
    # float.hex round-trips every double exactly: the C code starts from the JAX bits.
    k1 = tables.scalars["k1_per_s"]
    assert f"#define HJ_K1_PER_S ({float.hex(k1)})" in text
    assert float.fromhex(float.hex(k1)) == k1


def test_export_refuses_a_controller_parameter_it_does_not_implement(monkeypatch):
    p = _params("eabc")
    known = dict(tables_mod.KNOWN_FIELDS)
    known[type(p.backstepping)] = known[type(p.backstepping)] - {"kappa"}
    monkeypatch.setattr(tables_mod, "KNOWN_FIELDS", known)
    with pytest.raises(tables_mod.UnknownParameterError, match="kappa"):
        tables_mod.export_tables(p, None, TEST_DEPTHS_M)


# ----------------------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------------------


def _cli(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@needs_cc
def test_cli_export_writes_code_that_builds(tmp_path, capsys):
    out = tmp_path / "exported" / "ctrl"  # created with its parent
    code, _, err = _cli(
        capsys, "export", "--gains", GAINS["pi"], "--out", str(out), "--depths-m", "0:11000:5500"
    )
    assert code == 0, err
    for name in (*codegen.SOURCES, codegen.CONSTANTS, codegen.PROVENANCE):
        assert (out / name).is_file()
    # 0, 5500, 11000 and the depth map's knee at 4500 m.
    assert "#define HJ_N_DEPTHS 4" in (out / codegen.CONSTANTS).read_text()
    ctrl = runtime.CController.build(out)
    ctrl.init(0.0, REST)
    assert math.isfinite(ctrl.step(REST, 1000.0, 0.0)[0])


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    ("extra", "named"),
    [
        (["--depths-m", "0:11000:0"], "--depths-m"),
        (["--depths-m", "5000:1000:100"], "--depths-m"),
        (["--depths-m", "0:12000:500"], "--depths-m"),
        (["--depths-m", "0:11000:333"], "--depths-m"),
        (["--depths-m", "a:b:c"], "--depths-m"),
        (["--depths-m", "0:nan:10"], "--depths-m"),
        (["--format", "statespace", "--depth-m", "-3"], "--depth-m"),
    ],
)
def test_cli_rejects_a_bad_depth_range_with_one_line_and_exit_2(tmp_path, capsys, extra, named):
    code, out, err = _cli(
        capsys, "export", "--gains", GAINS["pi"], "--out", str(tmp_path / "o"), *extra
    )
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("hydrajax: error:") and named in err
    assert not (tmp_path / "o").exists()


def test_cli_rejects_a_bad_gains_file_or_rig_with_one_line_and_exit_2(tmp_path, capsys):
    bad_gains = _write(tmp_path, "g.yaml", "schema: hydrajax.gains/v1\ncontroller: pid\n")
    bad_rig = _write(tmp_path, "r.yaml", "schema: hydrajax.rig/v1\nvalve: {p_supply_pa: 21}\n")
    cases = [
        (["--gains", str(tmp_path / "missing.yaml")], "--gains"),
        (["--gains", bad_gains], "--gains"),
        (["--gains", GAINS["pi"], "--rig", bad_rig], "--rig"),
        (["--gains", GAINS["pi"], "--rig", str(tmp_path / "none.yaml")], "--rig"),
    ]
    for args, named in cases:
        code, _, err = _cli(capsys, "export", *args, "--out", str(tmp_path / "o"))
        assert code == 2, (args, err)
        assert err.count("\n") == 1 and err.startswith("hydrajax: error:") and named in err
    assert not (tmp_path / "o").exists()
    # An --out that is a file, not a folder.
    code, _, err = _cli(capsys, "export", "--gains", GAINS["pi"], "--out", bad_gains)
    assert code == 2 and err.count("\n") == 1 and "--out" in err

"""Test configuration: float64 JAX, set exactly once for the whole suite (SPEC 0).

Also a persistent XLA compilation cache, outside the clone and shared with the
subprocesses the tests start (through the environment, set before JAX is imported): the
suite compiles the same closed-loop programs in many processes, and a second run of the
suite loads them instead of compiling (issue 13).  ``HYDRAJAX_TEST_CACHE=off`` disables it
(a cold run), ``HYDRAJAX_TEST_CACHE=/some/dir`` moves it.  The cache key is XLA's own (the
program, the flags, the jax/jaxlib version), so a changed program never loads a stale entry.
"""

import os
import pathlib
import sys

_CACHE = os.environ.get("HYDRAJAX_TEST_CACHE", "")
if _CACHE != "off":
    _base = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", _CACHE or str(_base / "hydrajax" / "xla"))
    # Programs that compile in under 0.2 s are cheaper to compile than to read back.
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0.2")
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES", "0")
    # Unbounded (a bound needs the ``filelock`` package): one suite writes a few hundred
    # MB; delete the folder to reclaim it.

# The CLI's compiler options (time loops compiled as one function, issue 15), so the suite
# tests the programs users run; set before JAX starts, inherited by subprocesses.
from hydrajax.xla_flags import use_fast_cpu_loops  # noqa: E402

use_fast_cpu_loops()

import jax  # noqa: E402
import pytest  # noqa: E402

# The event JAX records once per backend compilation (jax._src.dispatch).
BACKEND_COMPILE_EVENT = "/jax/core/compile/backend_compile_duration"

jax.config.update("jax_enable_x64", True)
# Silent rank promotion hides shape bugs in batched code (diffrax does the same).
jax.config.update("jax_numpy_rank_promotion", "raise")

# tests/ holds test-only helpers (the independent scipy reference plant).
sys.path.insert(0, str(pathlib.Path(__file__).parent))


@pytest.fixture
def xla_compiles():
    """A list that grows by one entry per XLA compilation while the test runs.

    Counts every program (staged jobs compile several), so "no recompilation" is
    asserted as "the list did not grow", whatever the program is called.
    """
    events: list[str] = []

    def listener(event: str, duration_s: float, **kwargs) -> None:
        if event == BACKEND_COMPILE_EVENT:
            events.append(event)

    jax.monitoring.register_event_duration_secs_listener(listener)
    try:
        yield events
    finally:
        jax.monitoring.unregister_event_duration_listener(listener)


def _map_limit() -> int:
    try:
        return int(pathlib.Path("/proc/sys/vm/max_map_count").read_text())
    except (OSError, ValueError):
        return 65530  # the Linux default


def _mapped_regions() -> int:
    try:
        with open("/proc/self/maps", "rb") as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


@pytest.fixture(autouse=True, scope="module")
def _release_compiled_programs():
    """Drop JAX's in-memory compiled programs after a test module once the process holds
    half the kernel's memory-map limit.

    Why: every compiled closed loop maps ~700-900 regions of JIT code into the process
    (measured: three ``hydrajax.run`` compiles took /proc/self/maps from 494 to 2905
    lines; ``jax.clear_caches()`` brought it back to 678).  Held for the whole slow stage
    they reach ``vm.max_map_count`` (65530 here and on CI; a monitored run of the slow
    stage crashed at 71 % with 62,560 regions mapped), and the next mmap fails inside XLA:
    CI's slow stage died there twice, once as a segfault in the persistent-cache read and
    once as an abort in its write.  Not after every module: clearing also drops the many
    small eager-op programs, which are not in the persistent cache (under its 0.2 s
    threshold), and the cold default suite took 10 min 25 s instead of ~8 min that way.
    """
    yield
    if _mapped_regions() > _map_limit() // 2:
        jax.clear_caches()


# Checks moved to the second stage (``pytest -m slow``; .ci/run runs it after the default
# suite) to keep the default suite under 8 minutes on 2 cores (issue 13).  Each entry is a
# test id prefix and why it is long (seconds on 2 cores, cold compilation cache, most of
# them measured while other jobs shared the cores).  They
# check the same things as before; nothing is skipped, only scheduled later.
SLOW_TESTS: dict[str, str] = {
    "test_interrupt.py::": "six `hydrajax tune` subprocesses with kills (300 s)",
    "test_cli_reproduce.py::test_reproduce_writes_tables_and_figures": (
        "the whole 3-controller comparison through the CLI (270 s); the library path is "
        "covered by test_reproduce.py"
    ),
    "test_closed_loop_grad.py::test_gradient_finite_for_every_tunable": (
        "a differentiated 1 s closed loop per controller kind (70-190 s each)"
    ),
    "test_adjoint.py::test_closed_loop_gradient_equals_autodiff": (
        "JAX's own reverse mode of the closed loop, compiled for the comparison (150 s)"
    ),
    "test_adjoint.py::test_plant_parameter_gradient_falls_back_to_autodiff": (
        "its fixture compiles plant-parameter gradients in both modes (63 s)"
    ),
    "test_adjoint.py::test_forward_mode_needs_autodiff": "forward-mode closed loop (62 s)",
    "test_faults.py::test_numerical_blow_up_is_flagged_with_its_time_never_silent": (
        "its own fault program (136 s)"
    ),
    "test_faults.py::test_supply_sag_law_and_its_effect_on_the_chambers": "(113 s)",
    "test_faults.py::test_cavitation_clamp_keeps_chambers_at_or_above_vapour_pressure": (
        "the projection path with JAX autodiff (96 s)"
    ),
    "test_faults.py::test_stuck_spool_blocks_the_force_until_it_frees": "(41 s)",
    "test_float32.py::": "a fresh float32 interpreter compiling the plant (114 s)",
    "test_tune.py::test_cli_quick_writes_a_loadable_gain_file": (
        "a `hydrajax tune --quick` subprocess: imports, 2-device compiles, report (95 s)"
    ),
    "test_tune.py::test_staged_gradient_equals_one_program_autodiff": (
        "compiles the one-program value-and-grad next to the staged one (38-180 s)"
    ),
    "test_closed_loop.py::test_changing_gain_values_does_not_recompile": (
        "compiles every controller kind's closed loop once more (81 s)"
    ),
    "test_closed_loop.py::test_adaptation_helps_against_a_stiffer_oil": "(50 s)",
    "test_closed_loop.py::test_batched_over_depths_equals_separate_calls[vmap]": (
        "the vmap layout's own compile (57 s); the batch-last case stays"
    ),
    "test_estimator.py::test_pipeline_estimate_beats_valve_port_pressure": (
        "an open-loop 5 Hz run per depth (56 s)"
    ),
    "test_plant.py::test_gradients_match_central_differences": (
        "differentiated plant runs (44 s); the closed-loop gradients are checked by "
        "test_tune.py and test_robust.py"
    ),
    "test_line.py::test_modal_matrices_differentiable_in_viscosity": "(58 s)",
    "test_sharding.py::test_sharded_": (
        "one 4-device interpreter compiling the loss, a 128-batch and a sweep (110 s cold, "
        "31 s warm)"
    ),
    "test_adjoint.py::test_period_adjoint_equals_autodiff": (
        "JAX autodiff of a plant period next to the adjoint (50 s cold, 24 s warm)"
    ),
    "test_robust.py::test_robust_gradient_matches_central_differences": (
        "the robust value-and-grad over rigs with noise and friction (2 min compile)"
    ),
    "test_robust_loop.py::test_resume_": (
        "three tiny robust jobs: value-and-grad, validation and worst-case programs (3 min)"
    ),
    "test_robust_loop.py::test_worst_case_": "the rig-coordinate gradient's compile (60 s)",
    "test_robust_loop.py::test_front_end_terms_": "shares the three tiny jobs above",
    "test_robust_loop.py::test_tune_writes_the_robust_report": (
        "a tiny robust job plus its report programs (2 min)"
    ),
    # --- moved in session 3 (cold default suite 17 min 36 s on 2 cores; each entry's cold
    # cost from that run's --durations).  Every area keeps a check in the default suite:
    # the tuner (round trips, config errors, devices), the closed loop (baseline stability
    # at all depths, front end, all-off = nominal), the plant (RK4 order, substeps, the
    # scipy reference at 0 m), the CLI (simulate, sweep, verify, line).
    "test_tune.py::test_resume_": "a tiny tuning job run whole and resumed (81 s)",
    "test_tune.py::test_same_config_and_seed_give_bit_identical_results": "shares it (4 s)",
    "test_tune.py::test_interrupt_": "two interrupted copies of that job (19 s)",
    "test_tune.py::test_resume_refuses_a_checkpoint_of_another_config": "shares it",
    "test_tune.py::test_gain_file_metrics_are_reproducible": "shares it (4 s)",
    "test_tune.py::test_loss_gradient_matches_central_differences": (
        "the default loss's value-and-grad plus finite differences (61 s); the closed "
        "loop's gradient against central differences stays (test_closed_loop_grad.py [k1])"
    ),
    "test_tune.py::test_divergence_gives_a_large_finite_loss": "shares that loss",
    "test_tune.py::test_new_parameter_values_and_depths_reuse_the_compiled_gradient": (
        "compiles the loss gradient at two depth counts (34 s)"
    ),
    "test_properties.py::test_random_valid_parameters_give_finite_runs_and_gradients": (
        "hypothesis draws of closed-loop runs and gradients (28 s)"
    ),
    "test_reproduce.py::test_batched_equals_separate_runs": "the separate runs (25 s)",
    "test_sweep.py::test_sweep_with_sensor_noise_differs_and_reports_health": "(27 s)",
    "test_sweep.py::test_second_parameter_grid_shape_and_effect": "(25 s)",
    "test_sweep.py::test_sweep_cli_writes_csv_and_png": "(9 s); the library sweep stays",
    "test_cli_simulate.py::test_simulate_json_matches_library": "a CLI subprocess (26 s)",
    "test_cli_simulate.py::test_noise_options_change_the_metrics": (
        "a noisy CLI run shared with the next (15 s)"
    ),
    "test_cli_simulate.py::test_log_out_round_trips_through_the_log_reader": "shares it",
    "test_closed_loop.py::test_batched_over_depths_equals_separate_calls": (
        "(27 s); batched against a loop stays for the sweep (test_sweep.py)"
    ),
    "test_closed_loop.py::test_nan_measurement_is_held_not_propagated": "(12 s)",
    "test_reference.py::test_jax_plant_matches_scipy_dop853[4500.0]": "(8 s); 0 m stays",
    "test_reference.py::test_jax_plant_matches_scipy_dop853[11000.0]": "(7 s)",
    "test_faults.py::test_simulate_cli_reports_faults_and_rejects_bad_ones": "(15 s)",
    "test_faults.py::test_default_scenario_is_the_healthy_rig_to_rounding": (
        "(11 s); all-off = nominal bit for bit stays (test_scenarios.py)"
    ),
    "test_health.py::test_issue_limit_cycle_is_unhealthy": "20 s EFABC runs (25 s)",
    "test_health.py::test_shipped_efabc_gains_are_healthy_on_the_paper_rig": "shares them",
    "test_health.py::test_health_arrays_vmap_equals_single_runs": "(9 s)",
    "test_plant.py::test_vmap_over_depth_equals_loop": "(13 s)",
    "test_plant.py::test_gradient_through_spool_zero_crossing_is_finite": "(13 s)",
    "test_observer.py::test_front_end_gradient_in_w0_finite": "(11 s)",
    "test_rig.py::test_sweep_with_the_template_rig": "three 2-point sweep batches (30 s)",
    # Second round (cold default suite 11 min 23 s after the first): the shared fixtures
    # of whole groups, so their compile does not just move to the next test.
    "test_closed_loop.py::test_baseline_gains_are_stable_at_all_depths": (
        "3 controllers x 2 references x 3 depths, 20 s (51 s)"
    ),
    "test_closed_loop.py::test_pipeline_force_tracks_true_force_in_closed_loop": "shares them",
    "test_scenarios.py::test_all_off_equals_the_nominal_run_bit_for_bit": (
        "four scenario batches, 20 s (36 s); the draws and ranges stay"
    ),
    "test_scenarios.py::test_realistic_rig_runs_and_differs": "shares them",
    "test_scenarios.py::test_controller_model_is_built_from_the_nominal_rig": "shares them",
    "test_scenarios.py::test_friction_dissipates_on_a_trajectory": "shares them",
    "test_scenarios.py::test_closed_loop_gradient_wrt_coulomb_is_finite": "shares them",
    "test_reproduce.py::test_metrics_match_metrics_module": (
        "the three-controller comparison (29 s) and the checks on it"
    ),
    "test_reproduce.py::test_tables_have_no_nan": "shares it",
    "test_reproduce.py::test_write_report_writes_files": "shares it (4 s)",
    "test_reproduce.py::test_batched_call_is_one_compile_per_kind": "shares it",
    "test_reproduce.py::test_diverged_run_is_reported_not_nan": "shares it (4 s)",
    "test_cli_simulate.py::test_json_reports_health_and_definitions": "(14 s)",
    "test_cli_simulate.py::test_unhealthy_run_warns_on_one_stderr_line": "(12 s)",
    "test_rig.py::test_simulate_with_the_template_rig": (
        "three CLI runs (18 s); the rig's plant equals the default's bit for bit stays"
    ),
    "test_estimator.py::test_estimate_exact_at_rest_and_finite": "(16 s)",
    "test_faults.py::test_dropout_is_held_and_flagged_and_never_reaches_the_command": "(14 s)",
    "test_frontend_options.py::test_dc_anchor_removes_the_slow_force_bias": (
        "stiff-rig closed loops (21 s); the pre-filter's exact lag stays"
    ),
    "test_frontend_options.py::test_anchor_off_is_the_paper_front_end": "shares them",
    "test_linear_plant.py::": (
        "linearised plants with 6-mode lines and the exact-line chain, 4000 frequencies (40 s)"
    ),
    # Issue 16 (session 4): rigs in tune / verify / reproduce; the rig-relative ranges,
    # scenario plants, config round trip and bad-rig refusals stay in the default suite.
    "test_rig.py::test_tune_verify_and_reproduce_run_on_a_modified_rig": (
        "a quick robust tune, two verifications and a reproduce on a 10 m rig (6 min)"
    ),
    "test_calibrate.py::test_calibration_recovers": (
        "compiles the residual and Jacobian programs of a fit (~40 s); the solver, the "
        "argument and log refusals stay"
    ),
    "test_calibrate.py::test_a_constant_command": "another fit's programs (~30 s)",
    # Third round (cold default suite 10 min 25 s with the rig and calibration tests and a
    # compiled-program release after every module; with the release conditional and the
    # first three moves 8 min 14 s, then two more):
    "test_sweep.py::test_sweep_interrupt_keeps_finished_calls_and_marks_partial": (
        "(30 s); the batched sweep against a loop stays"
    ),
    "test_estimator.py::test_inflow_forms_estimate_equally_well": (
        "(19 s); the estimator's accuracy against the port pressure is already slow, its "
        "rest state stays in test_observer"
    ),
    "test_cli_simulate.py::test_simulate_square_keys_and_gains_file": (
        "(22 s); the simulate command's argument and gain-file refusals stay"
    ),
    "test_observer.py::test_velocity_only_inflow_makes_the_fused_front_end_unstable": (
        "(8 s: the only user of the velocity-only front end); its stable twin stays"
    ),
    "test_readme.py::test_readme_python_example_matches_the_cli": (
        "(25 s): a 20 s closed loop through the Python API and the CLI; the API's own "
        "tests (test_api.py) stay"
    ),
}


def pytest_collection_modifyitems(config, items):
    for item in items:
        nodeid = item.nodeid.removeprefix("tests/")
        if any(nodeid.startswith(prefix) for prefix in SLOW_TESTS):
            item.add_marker(pytest.mark.slow)

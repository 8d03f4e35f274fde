"""SIGTERM in every phase of ``hydrajax tune``, then ``--resume``: the uninterrupted run's
gains and loss history, bit for bit.

The signal comes from the job itself, at a named phase (``HYDRAJAX_TEST_SIGTERM_AT``, read by
``hydrajax.interrupt.phase_reached``): during the compile before the first iteration, an
iteration, a validation, a worst-case search, a checkpoint write.  So each case interrupts
exactly where it says, on a fast machine or a slow one.  The CLI's handler only requests a
stop; the loop takes it at its next safe point, exits 130 and leaves a checkpoint that the
resumed run continues from as if nothing had happened.

The fast tests at the end check the handler itself in this process and in a tiny one.
"""

from __future__ import annotations

import gc
import os
import pathlib
import signal
import subprocess
import sys

import numpy as np
import pytest
import yaml

# The subprocess environment and the output checks of the SIGKILL / SIGTERM tests.
from test_interrupt import _assert_outputs_valid, _env

from hydrajax import gains_io, interrupt

TUNING = pathlib.Path(__file__).resolve().parents[1] / "tuning"


def _robust_config() -> dict:
    """The robust main job (tuning/robust.yaml) shrunk to seconds: PI, one depth for the
    report, two stages of 0.3 s windows (4 + 2 iterations: a search after iteration 4 and
    one after 6), 2 + 1 training rigs, 2 validation rigs validated after every iteration,
    a checkpoint after every iteration.  Learning rate 0.01: at the file's 0.1 (and at 0.03)
    no stage-1 iterate validated better than the start when this was written, and stage 1's
    search would have started from the start gains whatever the loop did before it."""
    d = yaml.safe_load((TUNING / "robust.yaml").read_text())
    d.update(
        controller="pi",
        freeze=[],  # the file's freeze names are EFABC tunables
        depths_m=[0.0],
        stages=[{"horizon_s": 0.3, "iterations": 4}, {"horizon_s": 0.3, "iterations": 2}],
        learning_rate=0.01,
        warmup_iterations=0,
        validation_horizon_s=0.3,
        validate_every=1,
        checkpoint_every=1,
    )
    # One start: the checkpoint and log paths these tests read are a single run's (the main
    # job's two starts keep one each; tests/test_robust_loop.py covers that path).
    d["robust"].update(
        scenarios=2, validation_scenarios=2, worst_case=1, worst_case_steps=1, starts=1
    )
    return d


def _nominal_config() -> dict:
    """The nominal job (tuning/three_depths.yaml) shrunk the same way: PI at two depths on
    the sine, 0.5 s windows, 1 s validation every 2 iterations, 4 iterations."""
    d = yaml.safe_load((TUNING / "three_depths.yaml").read_text())
    d.update(
        controller="pi",
        freeze=[],
        depths_m=[0.0, 11000.0],
        references=["sine"],
        reference_weights=[1.0],
        stages=[{"horizon_s": 0.5, "iterations": 4}],
        warmup_iterations=0,
        validation_horizon_s=1.0,
        validate_every=2,
        checkpoint_every=1,
    )
    return d


def _tune(config: pathlib.Path, out: pathlib.Path, *, resume: bool, at: str | None = None):
    """One ``hydrajax tune`` process; ``at``: the phase that sends it SIGTERM."""
    # One device: a fixed count is all that bit-for-bit needs, and a 2-device job on the
    # 2-core test machine has hung in its all-reduce before (README, Failure modes).
    argv = [sys.executable, "-m", "hydrajax", "tune", "--config", str(config)]
    argv += ["--out", str(out), "--devices", "1"] + (["--resume"] if resume else [])
    env = _env()
    env.pop(interrupt.TEST_SIGNAL_ENV, None)
    if at is not None:
        env[interrupt.TEST_SIGNAL_ENV] = at
    # A hang guard, not a speed check: a cold compile on 2 shared cores takes minutes.
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=900)


def _gain_file_text(path: pathlib.Path) -> list[str]:
    """The gain file's lines less the two that record when it was written (the creation
    time and the job's wall time differ between any two runs)."""
    lines = path.read_text().splitlines()
    return [line for line in lines if not line.startswith(("  created_utc: ", "  wall_s: "))]


def _log_rows(path: pathlib.Path) -> list[list[str]]:
    """The CSV log less its ``seconds`` column (each iteration's wall time, measured)."""
    rows = [line.split(",") for line in path.read_text().splitlines()]
    drop = rows[0].index("seconds")
    return [r[:drop] + r[drop + 1 :] for r in rows]


def _searches(stderr: str) -> list[str]:
    """The finished worst-case searches a run reported, by stage."""
    return [
        line.split(" worst-case")[0]
        for line in stderr.splitlines()
        if "worst-case search:" in line and "per-rig loss" in line
    ]


def _reference(tmp_path_factory, name: str, config_doc: dict) -> dict:
    """A config file and its uninterrupted run."""
    d = tmp_path_factory.mktemp(name)
    config = d / f"{name}.yaml"
    config.write_text(yaml.safe_dump(config_doc))
    ref = d / "ref" / "tuned.yaml"
    ref.parent.mkdir()
    proc = _tune(config, ref, resume=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return {"config": config, "ref": ref, "stderr": proc.stderr}


@pytest.fixture(scope="module")
def robust_job(tmp_path_factory):
    return _reference(tmp_path_factory, "robust", _robust_config())


@pytest.fixture(scope="module")
def nominal_job(tmp_path_factory):
    return _reference(tmp_path_factory, "nominal", _nominal_config())


def _interrupt_and_resume(job, tmp_path, at: str):
    """Interrupt a copy of ``job`` at ``at``, check what it left, resume it, compare."""
    out = tmp_path / "tuned.yaml"
    first = _tune(job["config"], out, resume=False, at=at)
    assert first.returncode == 130, first.stderr[-3000:]
    assert "interrupted; resume with --resume" in first.stderr
    # Nothing raised where it could be lost or tear anything down (a garbage-collection
    # callback, a compile): the loop left at a safe point.
    assert "Traceback" not in first.stderr and "Exception ignored" not in first.stderr
    present = _assert_outputs_valid(out)
    assert present.get("yaml") and present.get("ckpt"), present
    assert gains_io.load_gains(out).partial
    assert not [f.name for f in tmp_path.iterdir() if f.name.endswith(".tmp")]
    with np.load(out.with_suffix(".ckpt.npz")) as d:
        where = {k: int(d[k]) for k in ("iteration", "worst_case_stages_done") if k in d}
    second = _tune(job["config"], out, resume=True)
    assert second.returncode == 0, second.stderr[-3000:]
    assert not gains_io.load_gains(out).partial
    assert _gain_file_text(out) == _gain_file_text(job["ref"])
    assert _log_rows(out.with_suffix(".csv")) == _log_rows(job["ref"].with_suffix(".csv"))
    return first, second, where


# (phase, the iteration and the number of finished stage searches the checkpoint records)
# on the robust job: 4 + 2 iterations, searches after iterations 4 and 6.  Validations are
# counted from the start validation (1), one per iteration and one per search, so the 8th
# is the last iteration's; checkpoints are written after iterations 1, 2, 3, 4 (after its
# search) and 5.
ROBUST_PHASES = [
    pytest.param("compile", 0, 0, id="compile-before-the-first-iteration"),
    pytest.param("iteration:4", 4, 0, id="iteration-ending-stage-1"),
    pytest.param("validation:8", 6, 1, id="validation-of-the-last-iteration"),
    pytest.param("search:1", 4, 1, id="worst-case-search-of-stage-1"),
    pytest.param("search:2", 6, 2, id="worst-case-search-of-stage-2"),
    pytest.param("checkpoint:5", 5, 1, id="checkpoint-write"),
]


# Slow: two `hydrajax tune` subprocesses per case plus the uninterrupted reference, each
# importing JAX and loading or compiling its programs (~20 s a process with a warm
# compilation cache on 2 cores, minutes cold).
@pytest.mark.slow
@pytest.mark.parametrize("at, iteration, searched", ROBUST_PHASES)
def test_robust_job_resumes_exactly_after_sigterm_in_any_phase(
    robust_job, tmp_path, at, iteration, searched
):
    first, second, where = _interrupt_and_resume(robust_job, tmp_path, at)
    assert where == {"iteration": iteration, "worst_case_stages_done": searched}
    # Every search ran exactly once over the two processes, under its own stage: none
    # skipped by the resume, none repeated, none run late under the next stage's name.
    assert _searches(first.stderr + second.stderr) == _searches(robust_job["stderr"])
    assert _searches(robust_job["stderr"]) == ["stage 1", "stage 2"]


# Slow, for the same reason as the robust cases.
@pytest.mark.slow
@pytest.mark.parametrize(
    "at, iteration",
    [pytest.param("compile", 0, id="compile"), pytest.param("iteration:3", 3, id="iteration")],
)
def test_nominal_job_resumes_exactly_after_sigterm(nominal_job, tmp_path, at, iteration):
    _, _, where = _interrupt_and_resume(nominal_job, tmp_path, at)
    assert where == {"iteration": iteration}


# --- the handler (fast) ---------------------------------------------------------------


def _wait_for_request() -> int | None:
    # A signal sent to this process may land on another thread; the main thread runs the
    # Python handler at its next check, which a few bytecodes are enough for.
    for _ in range(1000):
        if interrupt.requested() is not None:
            break
    return interrupt.requested()


def test_a_signal_only_requests_a_stop_that_the_next_safe_point_takes():
    before = {s: signal.getsignal(s) for s in interrupt.SIGNALS}
    with interrupt.stop_at_safe_points():
        interrupt.check()  # nothing requested: nothing happens
        signal.raise_signal(signal.SIGTERM)  # would raise KeyboardInterrupt before
        assert _wait_for_request() == signal.SIGTERM
        # The next signal gets the operating system's default action (ends the process).
        assert all(signal.getsignal(s) == signal.SIG_DFL for s in interrupt.SIGNALS)
        with pytest.raises(KeyboardInterrupt):  # what the tuning loops' handlers catch
            interrupt.check()
    # Back as it was, and no request left over for the next job in this process.
    assert {s: signal.getsignal(s) for s in interrupt.SIGNALS} == before
    assert interrupt.requested() is None
    interrupt.check()


def test_a_signal_inside_a_gc_callback_is_not_lost():
    # The handler that raised KeyboardInterrupt lost a SIGTERM that arrived during a
    # garbage-collection callback ("Exception ignored in: <function _xla_gc_callback>"):
    # the interpreter drops exceptions from those callbacks, and the job ran on.
    def callback(phase: str, info: dict) -> None:
        if phase == "start":
            signal.raise_signal(signal.SIGINT)

    with interrupt.stop_at_safe_points():
        gc.callbacks.append(callback)
        try:
            gc.collect()
        finally:
            gc.callbacks.remove(callback)
        assert _wait_for_request() == signal.SIGINT
        with pytest.raises(interrupt.Interrupted):
            interrupt.check()


def test_a_second_signal_ends_the_process_at_once():
    code = (
        "import signal, sys\n"
        "from hydrajax import interrupt\n"
        "with interrupt.stop_at_safe_points():\n"
        "    signal.raise_signal(signal.SIGTERM)\n"
        "    print('first: stop requested', interrupt.requested(), flush=True)\n"
        "    signal.raise_signal(signal.SIGTERM)\n"
        "    print('second: still running', flush=True)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != interrupt.TEST_SIGNAL_ENV}
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env
    )
    assert proc.returncode == -signal.SIGTERM, proc.stderr
    assert proc.stdout == f"first: stop requested {int(signal.SIGTERM)}\n"


def test_without_the_cli_ctrl_c_is_pythons_own():
    # Library users keep KeyboardInterrupt wherever Ctrl-C lands; nothing is requested.
    assert interrupt.requested() is None
    with pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)
    interrupt.check()


def test_the_phase_hook_is_inert_unless_asked(monkeypatch):
    monkeypatch.setattr(interrupt, "_phase_counts", {})
    monkeypatch.delenv(interrupt.TEST_SIGNAL_ENV, raising=False)
    with interrupt.stop_at_safe_points():
        interrupt.phase_reached("validation")
        assert interrupt.requested() is None
        monkeypatch.setenv(interrupt.TEST_SIGNAL_ENV, "validation:2")
        interrupt.phase_reached("search")
        interrupt.phase_reached("validation")
        assert interrupt.requested() is None
        interrupt.phase_reached("validation")  # the 2nd validation: SIGTERM
        assert _wait_for_request() == signal.SIGTERM

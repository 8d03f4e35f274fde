"""Interruptions of ``hydrajax tune`` in real subprocesses.

* SIGKILL at random moments never leaves a truncated or invalid gain YAML, CSV log, report
  or checkpoint at the target paths (every write is temp file + ``os.replace``);
* SIGTERM writes a checkpoint and a valid ``partial: true`` best-so-far file and exits 130;
* ``--resume`` after all of that finishes with exactly the gains of an uninterrupted run.

The kills are triggered by the job's own events (its start-up, the n-th checkpoint write,
a checkpoint's temp file on disk) rather than by wall-clock sleeps, so a short job serves
on a fast or a slow machine alike.  The processes share the suite's persistent XLA
compilation cache (tests/conftest.py), so only the first one compiles.
"""

from __future__ import annotations

import csv
import os
import pathlib
import signal
import subprocess
import sys
import time

import jax
import numpy as np
import pytest
import yaml

from hydrajax import gains_io

# The whole module is slow: six `hydrajax tune` subprocesses with kills (300 s)
pytestmark = pytest.mark.slow

# A tiny job: PI at two depths, 0.5 s windows, a checkpoint after every iteration so that
# the kills land between, during and after checkpoint writes.  Every kill is triggered
# within the first ~10 checkpoints, so 40 iterations cannot finish before one.
CONFIG = {
    "controller": "pi",
    "depths_m": [0.0, 11000.0],
    "references": ["sine"],
    "reference_weights": [1.0],
    "stages": [{"horizon_s": 0.5, "iterations": 40}],
    "validation_horizon_s": 0.5,
    "checkpoint_every": 1,
    "validate_every": 5,
    "warmup_iterations": 0,
}
KILL_SEED = 20261216  # the random kill moments are reproducible


def _env() -> dict[str, str]:
    env = dict(os.environ)  # carries the suite's compilation cache (conftest)
    env.update(JAX_PLATFORMS="cpu", JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS="0")
    return env


def _start(config: pathlib.Path, out: pathlib.Path) -> subprocess.Popen:
    argv = [sys.executable, "-m", "hydrajax", "tune", "--config", str(config)]
    argv += ["--out", str(out), "--quiet", "--resume"]
    return subprocess.Popen(
        argv, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def _assert_outputs_valid(out: pathlib.Path) -> dict[str, bool]:
    """Every output that exists at its target path is complete and valid."""
    present = {}
    if out.exists():
        gains_io.load_gains(out)  # raises GainsFileError on a truncated / invalid file
        present["yaml"] = True
    log = out.with_suffix(".csv")
    if log.exists():
        rows = list(csv.reader(log.read_text().splitlines()))
        assert rows and all(len(r) == len(rows[0]) for r in rows), "ragged CSV log"
        present["csv"] = True
    ckpt = out.with_suffix(".ckpt.npz")
    if ckpt.exists():
        with np.load(ckpt) as d:  # a truncated zip raises here
            assert len(d.files) > 0
        present["ckpt"] = True
    md = out.with_suffix(".md")
    if md.exists():
        assert md.read_text().startswith("# Tuned"), "truncated report"
    return present


def _mtime(path: pathlib.Path) -> int:
    return path.stat().st_mtime_ns if path.exists() else 0


def _wait_for_checkpoints(p: subprocess.Popen, ckpt: pathlib.Path, n: int, timeout_s=120.0):
    """Block until ``ckpt`` has been rewritten ``n`` times by ``p`` (or ``p`` ended)."""
    seen, last = 0, _mtime(ckpt)
    deadline = time.monotonic() + timeout_s
    while seen < n and p.poll() is None and time.monotonic() < deadline:
        now = _mtime(ckpt)
        if now != last:
            seen, last = seen + 1, now
        time.sleep(0.002)
    return seen


def _wait_for_temp_file(p: subprocess.Popen, folder: pathlib.Path, timeout_s=120.0) -> bool:
    """Block until a checkpoint temp file is on disk (a write in progress), or time out."""
    deadline = time.monotonic() + timeout_s
    while p.poll() is None and time.monotonic() < deadline:
        if any(f.name.endswith(".tmp") for f in os.scandir(folder)):
            return True
    return False


@pytest.fixture(scope="module")
def job(tmp_path_factory):
    d = tmp_path_factory.mktemp("interrupt")
    config = d / "tiny.yaml"
    config.write_text(yaml.safe_dump(CONFIG))
    ref = d / "ref" / "tuned.yaml"
    ref.parent.mkdir()
    p = _start(config, ref)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    return {"dir": d, "config": config, "ref": ref}


def test_sigkill_sigterm_and_resume_give_the_uninterrupted_result(job):
    out = job["dir"] / "killed" / "tuned.yaml"
    out.parent.mkdir()
    ckpt = out.with_suffix(".ckpt.npz")
    rng = np.random.default_rng(KILL_SEED)
    # Three SIGKILLs: during start-up (before any checkpoint), while a checkpoint is being
    # written (its temp file is on disk), and between checkpoints after a random number of
    # iterations; after each, whatever is at the target paths must be valid.
    kills = ("start-up", "during a write", "between writes")
    for moment in kills:
        p = _start(job["config"], out)
        if moment == "start-up":
            time.sleep(float(rng.uniform(0.5, 2.0)))
        elif moment == "during a write":
            _wait_for_checkpoints(p, ckpt, int(rng.integers(1, 4)))
            _wait_for_temp_file(p, out.parent)
        else:
            _wait_for_checkpoints(p, ckpt, int(rng.integers(1, 6)))
            time.sleep(float(rng.uniform(0.0, 0.05)))
        # A run that ended on its own was not killed: the test would prove nothing.
        assert p.poll() is None, f"the job finished before SIGKILL ({moment})"
        p.send_signal(signal.SIGKILL)
        p.communicate(timeout=60)
        _assert_outputs_valid(out)
    # SIGTERM once the run is iterating (its checkpoint has been rewritten).
    p = _start(job["config"], out)
    _wait_for_checkpoints(p, ckpt, 2)
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    if p.returncode == 0:
        pytest.fail("the run finished before SIGTERM: lengthen CONFIG's stage")
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    present = _assert_outputs_valid(out)
    assert present.get("yaml") and present.get("ckpt")
    assert gains_io.load_gains(out).partial  # best-so-far, marked as such
    # Resume to the end: bit-for-bit the uninterrupted gains (same machine, same XLA).
    p = _start(job["config"], out)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    resumed, reference = gains_io.load_gains(out), gains_io.load_gains(job["ref"])
    assert not resumed.partial
    for a, b in zip(
        jax.tree_util.tree_leaves(resumed.params),
        jax.tree_util.tree_leaves(reference.params),
        strict=True,
    ):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert resumed.metrics == reference.metrics
    # No temp file is left behind by the processes that exited normally (SIGKILL may leave
    # a hidden '.tuned.yaml.*.tmp'; it is never at a target path).
    visible = [f.name for f in out.parent.iterdir() if not f.name.startswith(".")]
    assert not [n for n in visible if n.endswith(".tmp")]

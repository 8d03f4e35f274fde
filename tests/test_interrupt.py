"""Interruptions of ``hydrajax tune`` in real subprocesses (issue 6).

* SIGKILL at random moments never leaves a truncated or invalid gain YAML, CSV log, report
  or checkpoint at the target paths (every write is temp file + ``os.replace``);
* SIGTERM writes a checkpoint and a valid ``partial: true`` best-so-far file and exits 130;
* ``--resume`` after all of that finishes with exactly the gains of an uninterrupted run.

The processes share a persistent XLA compilation cache (in the test's tmp folder), so only
the first one compiles; the whole module takes about a minute on 2 cores.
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

# A tiny job: PI at two depths, 0.5 s windows, a checkpoint after every iteration so that
# the kills land between, during and after checkpoint writes.
CONFIG = {
    "controller": "pi",
    "depths_m": [0.0, 11000.0],
    "references": ["sine"],
    "reference_weights": [1.0],
    # Long enough that the three kills (<= 8 s each, ~4 s of it start-up) cannot finish it,
    # even together (each resumes the last): 60 iterations were not, once the gradient got
    # faster, and the SIGTERM then hit the job's final checkpoint write (now also handled).
    "stages": [{"horizon_s": 1.0, "iterations": 300}],
    "validation_horizon_s": 1.0,
    "checkpoint_every": 1,
    "validate_every": 5,
    "warmup_iterations": 0,
}
KILL_SEED = 20261216  # the random kill moments are reproducible


def _env(cache: pathlib.Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(
        JAX_COMPILATION_CACHE_DIR=str(cache),
        JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS="0",
        JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES="0",
        JAX_PLATFORMS="cpu",
    )
    return env


def _start(config: pathlib.Path, out: pathlib.Path, cache: pathlib.Path) -> subprocess.Popen:
    argv = [sys.executable, "-m", "hydrajax", "tune", "--config", str(config)]
    argv += ["--out", str(out), "--quiet", "--resume"]
    return subprocess.Popen(
        argv, env=_env(cache), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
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


@pytest.fixture(scope="module")
def job(tmp_path_factory):
    d = tmp_path_factory.mktemp("interrupt")
    config = d / "tiny.yaml"
    config.write_text(yaml.safe_dump(CONFIG))
    cache = d / "xla-cache"
    ref = d / "ref" / "tuned.yaml"
    ref.parent.mkdir()
    t0 = time.perf_counter()
    p = _start(config, ref, cache)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    return {
        "dir": d,
        "config": config,
        "cache": cache,
        "ref": ref,
        "ref_s": time.perf_counter() - t0,
    }


def test_sigkill_sigterm_and_resume_give_the_uninterrupted_result(job):
    out = job["dir"] / "killed" / "tuned.yaml"
    out.parent.mkdir()
    rng = np.random.default_rng(KILL_SEED)
    # Three SIGKILLs at random moments of a (cached-compile) run: from start-up to well into
    # the iterations; after each, whatever is on disk must be valid.
    for _ in range(3):
        p = _start(job["config"], out, job["cache"])
        time.sleep(float(rng.uniform(2.0, 8.0)))
        # A run that ended on its own was not killed: the test would prove nothing.
        assert p.poll() is None, "the job finished before SIGKILL: lengthen CONFIG's stage"
        p.send_signal(signal.SIGKILL)
        p.communicate(timeout=60)
        _assert_outputs_valid(out)
    # SIGTERM once the run is iterating (its checkpoint has been rewritten).
    ckpt = out.with_suffix(".ckpt.npz")
    before = ckpt.stat().st_mtime_ns if ckpt.exists() else 0
    p = _start(job["config"], out, job["cache"])
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and p.poll() is None:
        if ckpt.exists() and ckpt.stat().st_mtime_ns != before:
            break
        time.sleep(0.05)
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
    p = _start(job["config"], out, job["cache"])
    _, err = p.communicate(timeout=300)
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

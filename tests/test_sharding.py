"""Sharding the batch over devices: same results as one device, batch order kept.

Multi-device checks (loss and gradient, a batch of 128, the sweep) run in one fresh
interpreter with 4 forced host devices (the flag must be set before JAX starts).
"""

import json
import os
import subprocess
import sys

import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.sharding import check_devices, map_over_devices, pad_batch

# Every multi-device check runs in ONE fresh interpreter with 4 forced host devices (the
# flag must be set before JAX starts; one start-up and one import instead of three).  Each
# check prints one JSON line {"check": name, ...measured numbers, "ok": bool, "error": ...};
# the tests below assert on them.  A hang fails on the subprocess timeout.
FOUR_DEVICE_SCRIPT = """
import json, traceback
import jax, jax.numpy as jnp, numpy as np
jax.config.update("jax_enable_x64", True)
assert len(jax.devices()) == 4

def check(name):
    def wrap(fn):
        try:
            print(json.dumps({"check": name, "ok": True, **fn()}), flush=True)
        except Exception:
            print(json.dumps({"check": name, "ok": False, "error": traceback.format_exc()}),
                  flush=True)
    return wrap

@check("loss_and_grad")
def _():
    from hydrajax.tune import loss as L, optimizer as opt
    from hydrajax.tune.config import TuneConfig
    from hydrajax.tune.params import to_unconstrained

    config = TuneConfig()
    base = L.canonical(opt.start_params(config))
    z0, spec = to_unconstrained(base, config.controller, config.freeze)
    batch = L.make_batch(config.depths_m, config.references, 0.5)
    key, scales = jax.random.PRNGKey(0), jnp.ones((2, 3))
    res = {}
    for devices in (1, 4):
        settings = opt.loss_settings(config, devices)
        (j, aux), g = L.loss_and_grad(z0, base, batch, scales, key, spec=spec,
                                      settings=settings)
        res[devices] = (float(j), np.asarray(g), np.asarray(aux.terms))
    (j1, g1, t1), (j4, g4, t4) = res[1], res[4]
    return {
        "grad_norm": float(np.linalg.norm(g1)),
        "finite": bool(np.all(np.isfinite(g1))),
        "rel_dj": abs(j4 - j1) / abs(j1),
        "rel_dgrad": float(np.linalg.norm(g4 - g1) / np.linalg.norm(g1)),
        "max_rel_dterm": float(np.max(np.abs(t4 - t1) / np.abs(t1))),
    }

@check("batch_128")
def _():
    from hydrajax import gains_io
    from hydrajax._pytree import broadcast_batch
    from hydrajax.closed_loop import simulate_closed_loop_batch
    from hydrajax.physics.plant import plant_params_at_depth
    from hydrajax.references import make_reference

    n = 128
    ctrl = gains_io.load_preset("baseline", "efabc")
    ref = make_reference("sine", 0.2)
    plants = jax.vmap(plant_params_at_depth)(jnp.linspace(0.0, 11000.0, n))
    args = (plants, broadcast_batch(ctrl, n), broadcast_batch(ref, n))
    one = simulate_closed_loop_batch(*args)
    four = simulate_closed_loop_batch(*args, devices=4)
    worst = 0.0
    for a, b in zip(one, four):
        a, b = np.asarray(a, float), np.asarray(b, float)
        worst = max(worst, float(np.max(np.abs(b - a)) / max(np.max(np.abs(a)), 1e-300)))
    return {"worst_rel_leaf": worst}

@check("sweep")
def _():
    from hydrajax import gains_io
    from hydrajax.studies.sweep import sweep

    ctrl = gains_io.load_preset("baseline", "pi")
    z = [0.0, 2750.0, 5500.0, 8250.0, 11000.0]
    one = sweep(ctrl, z, ("sine",), duration_s=0.5)
    four = sweep(ctrl, z, ("sine",), duration_s=0.5, devices=4)
    rel = {}
    for k in ("M_e_n", "sigma_n", "mu_n"):
        a, b = np.asarray(one["sine"][k]), np.asarray(four["sine"][k])
        rel[k] = float(np.max(np.abs(b - a) / np.abs(a)))
    return {"rel": rel}
"""


@pytest.fixture(scope="module")
def four_devices() -> dict[str, dict]:
    env = {**os.environ, "XLA_FLAGS": "--xla_force_host_platform_device_count=4"}
    proc = subprocess.run(
        [sys.executable, "-c", FOUR_DEVICE_SCRIPT],
        capture_output=True,
        text=True,
        timeout=1200,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = {}
    for line in proc.stdout.splitlines():
        if line.startswith("{"):
            r = json.loads(line)
            results[r["check"]] = r
    return results


def _result(four_devices: dict, name: str) -> dict:
    r = four_devices[name]
    assert r["ok"], r.get("error")
    print(name, r)  # the measured differences, for the record (pytest -s)
    return r


def test_pad_batch_repeats_the_last_row_and_rejects_mixed_sizes():
    tree = {"a": jnp.arange(5.0), "b": jnp.ones((5, 2))}
    padded, b = pad_batch(tree, 4)
    assert b == 5 and padded["a"].shape == (8,) and padded["b"].shape == (8, 2)
    np.testing.assert_array_equal(padded["a"], [0, 1, 2, 3, 4, 4, 4, 4])  # exact copies
    with pytest.raises(ValueError, match="disagree on the batch size"):
        pad_batch({"a": jnp.ones(3), "b": jnp.ones(4)}, 2)


def test_device_count_is_checked():
    assert map_over_devices(lambda x: 2 * x, 1, jnp.ones(3)).shape == (3,)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="devices must be an integer"):
            check_devices(bad)
    with pytest.raises(ValueError, match="xla_force_host_platform_device_count"):
        check_devices(10_000)


# slow: one 4-device interpreter compiling the loss, a 128-batch and a sweep (110 s cold, 31 s
# warm)
@pytest.mark.slow
def test_sharded_loss_and_gradient_equal_one_device_to_the_bit(four_devices):
    # The default job's loss (3 depths x 2 references = 6 runs, padded to 8 = 2 per
    # device), 0.5 s horizon.  loss_and_grad builds every run's start in one program on one
    # device and shards only the time loops (hydrajax.closed_loop docstring), so 1, 2 and
    # 4 devices run the same arithmetic per trajectory: measured J equal to the bit,
    # gradient to 1.5e-17 (2 devices) and 0 (4).  Asserted at the 1e-12
    # (relative), on 4 devices.  Not a loose check:
    # when the start was built inside the sharded program, rounding lifted by the closed
    # loop gave 2.5e-9 (J) and 3.8e-8 (gradient) -- the size of the loss's response to a
    # 1e-15 relative change of the plant parameters on one device.
    r = _result(four_devices, "loss_and_grad")
    assert r["finite"] and r["grad_norm"] > 0
    assert r["rel_dj"] <= 1e-12 and r["rel_dgrad"] <= 1e-12
    assert r["max_rel_dterm"] <= 1e-12  # each run in its (reference, depth) place


# slow: one 4-device interpreter compiling the loss, a 128-batch and a sweep (110 s cold, 31 s
# warm)
@pytest.mark.slow
def test_sharded_batch_of_128_finishes_and_equals_one_device(four_devices):
    # Regression: building the start matrices of 14+ trajectories per device in one piece
    # deadlocked XLA on 2 CPU host devices (they share one thread pool); they are built in
    # blocks of 8.  32 per device here; a hang fails on the subprocess timeout.  Called at
    # the top level, the batch is two programs (start on one device, sharded time loops),
    # so the start is the same to the bit.  The time loop is not, quite, at this size:
    # XLA's CPU code for the vmapped controller over one block of 128 rows differs from
    # blocks of 32 or 64 (2 and 4 devices agree with each other to the bit) in the fuzzy
    # scheduler's gains at ~2e-14 from sample 0 in a few rows, which the loop lifts to
    # 6.4e-12 of the ESO velocity (6.3e-14 of the force) in 0.2 s (measured; the start
    # built inside the sharded program gave 1.7e-9 of the force).  Asserted per leaf at
    # 1e-10 of its largest magnitude; the default loss (6 runs) is exact (test above).
    assert _result(four_devices, "batch_128")["worst_rel_leaf"] <= 1e-10


# slow: one 4-device interpreter compiling the loss, a 128-batch and a sweep (110 s cold, 31 s
# warm)
@pytest.mark.slow
def test_sharded_sweep_over_four_host_devices_equals_one_device(four_devices):
    # The 5-point grid is padded to 8 and split 2 per device.  The sweep builds
    # every run's start in one program on one device and shards only the time loops
    # (hydrajax.closed_loop), so each run's arithmetic is the same: measured equal to the
    # bit (when the start was built inside the sharded program: 9.7e-10 relative on M_e).
    # Asserted at the 1e-12.
    rel = _result(four_devices, "sweep")["rel"]
    assert all(v <= 1e-12 for v in rel.values()), rel

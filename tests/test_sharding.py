"""Sharding the batch over devices (issue 5): same results as one device, batch order kept.

Multi-device checks run in a fresh interpreter with 4 forced host devices (the flag must be
set before JAX starts).  The sweep's sharded check is in ``test_sweep.py``.
"""

import os
import subprocess
import sys
import textwrap

import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax.sharding import check_devices, map_over_devices, pad_batch


def _run_with_four_devices(script: str) -> str:
    env = {**os.environ, "XLA_FLAGS": "--xla_force_host_platform_device_count=4"}
    proc = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(script)],
        capture_output=True,
        text=True,
        timeout=900,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout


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


def test_sharded_loss_and_gradient_over_four_devices_equal_one_device():
    # The default job's loss (3 depths x 2 references = 6 runs, padded to 8 = 2 per device),
    # 0.5 s horizon.  Measured: the sharded time loop is bit-identical given the same start
    # matrices (asserted below, exactly); the whole sharded program is not, because XLA
    # fuses the start computation (line matrices, front-end expm, rest-state solve) with
    # different neighbours and contracts other a*b + c into FMAs, and the front end's rest
    # solve (I - Phi)^-1 (condition ~1e4-1e7) and the adaptive loop lift those 1e-16
    # differences to 2.5e-9 of J and 3.8e-8 of the gradient norm (measured; issue 5 note).
    # Asserted at 1e-7 (J, terms) and 5e-7 (gradient): >10x the measured rounding, far
    # below any real error (a dropped or reordered run changes the loss at O(1)).
    out = _run_with_four_devices(
        """
        import dataclasses, functools, jax, jax.numpy as jnp, numpy as np
        jax.config.update("jax_enable_x64", True)
        assert len(jax.devices()) == 4
        from hydrajax import closed_loop as cl
        from hydrajax.tune import loss as L, optimizer as opt
        from hydrajax.tune.config import TuneConfig
        from hydrajax.tune.params import to_unconstrained
        from hydrajax.sharding import map_over_devices
        from hydrajax.simulate import SimConfig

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
        assert np.all(np.isfinite(g1)) and np.linalg.norm(g1) > 0
        assert abs(j4 - j1) <= 1e-7 * abs(j1), (j1, j4)
        assert np.linalg.norm(g4 - g1) <= 5e-7 * np.linalg.norm(g1), np.linalg.norm(g4 - g1)
        np.testing.assert_allclose(t4, t1, rtol=1e-7)  # each run in its (r, d) place

        # The time loop alone, from start matrices computed once: bit-identical.
        n = 6
        plants = jax.vmap(L.plant_params_at_depth)(jnp.asarray([0.0, 4500.0, 11000.0] * 2))
        ctrl = L.broadcast_batch(base, n)
        refs = jax.tree_util.tree_map(lambda x: jnp.repeat(x, 3, axis=0), batch.refs)
        keys = jax.random.split(key, n)
        start = jax.jit(lambda *a: cl._prepare(*a, SimConfig(), None, None))(
            plants, ctrl, refs, keys, None)
        loop = lambda s, c, r: cl._time_loop(s, c, r, SimConfig(), None, None)
        one = jax.jit(loop)(start, ctrl, refs)
        four = jax.jit(lambda *a: map_over_devices(loop, 4, *a))(start, ctrl, refs)
        for a, b in zip(one, four):
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
        print("rel dJ", abs(j4 - j1) / abs(j1), "rel dgrad",
              np.linalg.norm(g4 - g1) / np.linalg.norm(g1))
        print("ok")
        """
    )
    print(out.strip())  # the measured differences, for the record (pytest -s)
    assert out.strip().endswith("ok"), out


def test_sharded_batch_of_64_finishes_and_matches_one_device():
    # Regression: building the start matrices of 14+ trajectories per device in one piece
    # deadlocked XLA on 2 CPU host devices (they share one thread pool); they are now built
    # in blocks of 8.  32 per device here; a hang fails on the subprocess timeout.
    # Agreement: rounding of two XLA programs amplified by the loop (measured 6.8e-6 N =
    # 1.7e-9 A in 0.2 s, cf. test_closed_loop's 1e-10 A); asserted at 1e-8 A = 40 uN.
    out = _run_with_four_devices(
        """
        import jax, jax.numpy as jnp, numpy as np
        jax.config.update("jax_enable_x64", True)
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
        one = simulate_closed_loop_batch(*args).force_n
        four = simulate_closed_loop_batch(*args, devices=4).force_n
        np.testing.assert_allclose(np.asarray(four), np.asarray(one), rtol=0, atol=4e-5)
        print("ok")
        """
    )
    assert out.strip().endswith("ok"), out

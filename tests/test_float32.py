"""The library runs in float32 (JAX's default) without NaN for the default scenarios.

The suite itself runs in float64 (conftest), so this check runs in a fresh interpreter.
"""

import json
import os
import subprocess
import sys
import textwrap

import jax
import numpy as np
import pytest

# The whole module is slow: a fresh float32 interpreter compiling the plant (114 s)
pytestmark = pytest.mark.slow


def test_open_loop_runs_in_float32_without_nan():
    script = textwrap.dedent(
        """
        import jax, jax.numpy as jnp, numpy as np
        from hydrajax.physics.plant import plant_params_at_depth
        from hydrajax.simulate import simulate_open_loop
        from hydrajax.excitation import standard_command_ma
        assert not jax.config.jax_enable_x64
        for z in (0.0, 4500.0, 11000.0):
            sim = lambda s: simulate_open_loop(
                plant_params_at_depth(z), standard_command_ma(2.0, scale=s)).outputs.force_n
            f = sim(1.0)
            assert f.dtype == jnp.float32 and bool(jnp.all(jnp.isfinite(f))), z
            g = jax.grad(lambda s: jnp.mean((sim(s) / 1e3) ** 2))(1.0)
            assert bool(jnp.isfinite(g)), z
        print("ok")
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


_ROBUST_WORKER = textwrap.dedent(
    """
    import json, sys, jax, numpy as np
    assert not jax.config.jax_enable_x64
    from hydrajax.tune import robust as rb
    from hydrajax.tune.config import default_config
    from hydrajax.tune.robust_loop import training_problem
    p = training_problem(default_config("efabc"), float(sys.argv[1]))
    leaves, tree = jax.tree_util.tree_flatten(p.batch.scenarios)
    with np.load(sys.argv[2]) as saved:
        rigs = [jax.numpy.asarray(saved[f"arr_{i}"].astype(x.dtype)) for i, x in enumerate(leaves)]
    batch = p.batch._replace(scenarios=jax.tree_util.tree_unflatten(tree, rigs))
    (j, aux), g = rb.robust_loss_and_grad(
        p.vector, p.base, batch, p.scales, spec=p.spec, settings=p.settings
    )
    assert g.dtype == np.float32
    print(json.dumps({"J": float(j), "grad": np.asarray(g, np.float64).tolist(),
                      "diverged": int(aux.n_diverged)}))
    """
)


@pytest.mark.slow  # two compiles of the robust value-and-grad, one per dtype (~3 min)
def test_robust_loss_gradient_in_float32_is_finite_and_parallel_to_float64(tmp_path):
    """The float32 path on the main job's robust loss gives finite values and a
    gradient with cosine >= 0.99 against float64 (same sampled rigs, cast; the sensor
    noise drawn inside the loop differs between the dtypes, so the two are not the same
    sum: measured at 2 s windows, experiments/results/float32_robust.md)."""
    from hydrajax import files
    from hydrajax.tune import robust as rb
    from hydrajax.tune.config import default_config
    from hydrajax.tune.robust_loop import training_problem

    horizon_s = 0.5
    p = training_problem(default_config("efabc"), horizon_s)
    rigs = tmp_path / "rigs.npz"
    leaves = jax.tree_util.tree_leaves(p.batch.scenarios)
    files.write_npz(rigs, {f"arr_{i}": np.asarray(x) for i, x in enumerate(leaves)})
    (j64, _), g64 = rb.robust_loss_and_grad(
        p.vector, p.base, p.batch, p.scales, spec=p.spec, settings=p.settings
    )
    out = subprocess.run(
        [sys.executable, "-c", _ROBUST_WORKER, str(horizon_s), str(rigs)],
        capture_output=True,
        text=True,
        timeout=900,
        env={k: v for k, v in os.environ.items() if k != "JAX_ENABLE_X64"},
    )
    assert out.returncode == 0, out.stderr[-2000:]
    r = json.loads(out.stdout.strip().splitlines()[-1])
    g32, g64 = np.asarray(r["grad"]), np.asarray(g64)
    assert np.isfinite(r["J"]) and np.all(np.isfinite(g32)) and r["diverged"] == 0
    cosine = float(g32 @ g64 / (np.linalg.norm(g32) * np.linalg.norm(g64)))
    assert cosine >= 0.99, cosine

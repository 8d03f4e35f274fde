"""SPEC 0: the library runs in float32 (JAX's default) without NaN for the default scenarios.

The suite itself runs in float64 (conftest), so this check runs in a fresh interpreter.
"""

import subprocess
import sys
import textwrap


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

"""The CLI's XLA:CPU loop options (hydrajax.xla_flags): how they are added, and
that the compiled closed loop they produce is what they promise.

Their speed is measured in experiments/xla_flags.py, never asserted here.
"""

import os
import re

import jax
import jax.numpy as jnp

from hydrajax import gains_io, xla_flags
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import SimConfig


def test_flags_are_added_once_and_a_users_own_option_wins():
    both = xla_flags.with_fast_cpu_loops(None).split()
    assert both == list(xla_flags.FAST_CPU_LOOP_FLAGS)
    # Idempotent: applying twice adds nothing.
    assert xla_flags.with_fast_cpu_loops(" ".join(both)).split() == both
    # A user's own backend options (e.g. threshold 0 = hoisting off) are kept, not doubled.
    mine = "--xla_backend_extra_options=xla_cpu_small_while_loop_byte_threshold=0"
    out = xla_flags.with_fast_cpu_loops(f"--xla_force_host_platform_device_count=2 {mine}")
    assert out.split()[:2] == ["--xla_force_host_platform_device_count=2", mine]
    assert sum(f.startswith("--xla_backend_extra_options") for f in out.split()) == 1
    assert "--xla_cpu_experimental_ynn_fusion_type=" in out.split()


def test_use_fast_cpu_loops_sets_the_environment(monkeypatch):
    monkeypatch.setenv("XLA_FLAGS", "--xla_cpu_enable_fast_math=false")
    value = xla_flags.use_fast_cpu_loops()
    assert os.environ["XLA_FLAGS"] == value
    assert value.split()[0] == "--xla_cpu_enable_fast_math=false"
    assert set(xla_flags.FAST_CPU_LOOP_FLAGS) <= set(value.split())


def test_the_suite_runs_with_the_flags_and_the_whole_time_loop_is_one_function():
    """conftest applies the flags before JAX starts, so this process's compiler has them:
    the compiled closed loop then holds its sample loop (and the substep loop inside it)
    as one 'small call', and no YNNPACK fusion (a library call that would block it).
    A compiler change that stops honouring the options fails here, not silently slower."""
    assert set(xla_flags.FAST_CPU_LOOP_FLAGS) <= set(os.environ["XLA_FLAGS"].split())
    b = 4
    plants = jax.vmap(plant_params_at_depth)(jnp.linspace(0.0, 11000.0, b))
    ctrl = broadcast_batch(gains_io.load_preset("baseline", "efabc"), b)
    ref = broadcast_batch(make_reference("sine", 0.05), b)
    fn = jax.jit(lambda p, c, r: simulate_closed_loop_batch(p, c, r, SimConfig()).force_n)
    hlo = fn.lower(plants, ctrl, ref).compile().as_text()
    hoisted = [
        re.search(r'op_name="([^"]+)"', line).group(1)
        for line in hlo.splitlines()
        if 'xla_cpu_small_call="true"' in line
    ]
    # The sample loop of the time loop (run_from_start's scan) is hoisted whole.
    assert any(name.endswith("run_from_start)/while") for name in hoisted), hoisted
    assert "ynn" not in hlo


def test_rule_centres_multiply_sum_equals_indexing_exactly():
    """The one-hot multiply-sum that replaced ``centres[RULES]`` (so that reverse mode has
    no scatter) adds one centre and six exact zeros per rule: equal to the bit."""
    from hydrajax.control import fuzzy

    centres = jnp.asarray([-2.9, -1.7, -0.4, 0.05, 0.9, 2.2, 3.0])
    for one_hot, rules in ((fuzzy.ONE_HOT_U1, fuzzy.RULES_U1), (fuzzy.ONE_HOT_U2, fuzzy.RULES_U2)):
        got = fuzzy._rule_centres(centres, one_hot)
        assert jnp.array_equal(got, centres[rules])

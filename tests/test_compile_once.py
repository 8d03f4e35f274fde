"""One compiled program per shape: inputs that differ only in weak typing or in
an inherited sharding must not make ``jit`` trace and compile a second program.

A robust main job called its validation program first with the preset's Python floats
(weakly typed) and then with gains decoded from the optimiser's vector (strongly typed),
and its worst-case search fed the gradient's sharded rigs back in: each a second compile
of a large program (~20-45 s on 2 cores).  ``tune.loss.canonical`` (every leaf a
strongly typed, uncommitted array) now canonicalises those inputs too; these tests show
that the raw inputs *would* add a trace (so the tests can fail) and the canonical ones do
not.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from hydrajax.gains_io import load_preset
from hydrajax.tune.loss import canonical
from hydrajax.tune.params import from_unconstrained, off_frontend, to_unconstrained


def _traces(fn, *calls) -> int:
    fn.clear_cache()
    for args in calls:
        jax.block_until_ready(fn(*args))
    return fn._cache_size()


def test_preset_and_decoded_gains_share_one_program():
    f = jax.jit(lambda p: sum(jnp.sum(x) for x in jax.tree_util.tree_leaves(p)))
    preset = load_preset("baseline", "efabc")
    z, spec = to_unconstrained(preset, "efabc", off_frontend(preset, ()))
    # Counter-factual: the preset's own leaves and the decoded ones are two programs.
    decoded_raw = from_unconstrained(jnp.asarray(z), spec, preset)
    assert _traces(f, (preset,), (decoded_raw,)) == 2
    base = canonical(preset)
    decoded = from_unconstrained(jnp.asarray(z), spec, base)
    assert _traces(f, (base,), (decoded,)) == 1
    # Same values: strong typing changes no number (float64 in, float64 out).
    for a, b in zip(
        jax.tree_util.tree_leaves(preset), jax.tree_util.tree_leaves(base), strict=True
    ):
        assert np.asarray(a).dtype == np.asarray(b).dtype
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_an_inherited_sharding_is_dropped():
    f = jax.jit(lambda x: 2.0 * x)
    plain = jnp.arange(4.0)
    mesh = Mesh(np.array(jax.devices()[:1]), ("batch",))
    sharded = jax.device_put(plain, NamedSharding(mesh, PartitionSpec("batch")))
    assert _traces(f, (plain,), (sharded,)) == 2  # the raw output would recompile
    back = canonical(sharded)
    assert _traces(f, (plain,), (back,)) == 1
    np.testing.assert_array_equal(np.asarray(back), np.asarray(plain))


# --- host-side helpers: one program each, not one per operation ---------------------------
#
# A second ``hydrajax tune`` loads every program from the persistent cache, ~3 ms each
# however small: eager, the loop's host helpers were ~230 single-operation programs (0.6 s
# of a 4.0 s load, experiments/results/second_tune_compile.md).  Each is jitted now.

_BACKEND = "/jax/core/compile/backend_compile_duration"  # a compile, or a cache load


class _Compiles:
    """Counts the XLA programs compiled (or loaded) inside the ``with`` block."""

    def __enter__(self):
        self.n = 0
        jax.monitoring.register_event_duration_secs_listener(self._on)
        return self

    def _on(self, event, duration, **kwargs):
        self.n += event == _BACKEND

    def __exit__(self, *exc):
        jax.monitoring.unregister_event_duration_listener(self._on)


def _unique_run(k: int):
    """A trajectory-like run of k samples: a length no other test uses, so nothing is cached."""
    from hydrajax.closed_loop import Trajectory

    t = np.arange(k) * 0.01
    leaves = {f: jnp.asarray(np.sin(t + i)) for i, f in enumerate(Trajectory._fields)}
    leaves["t_s"] = jnp.asarray(t)
    leaves["diverged"] = jnp.asarray(np.zeros(k, bool))
    return Trajectory(**leaves)


def test_a_reference_is_one_program():
    from hydrajax.references import make_reference, sine_wave

    k = 1237  # 12.37 s at 10 ms: a length no other test builds
    with _Compiles() as eager:  # counter-factual: the same arithmetic op by op
        jax.block_until_ready(sine_wave(jnp.arange(k + 1) * 0.01, 4000.0, 0.05))
    assert eager.n >= 4
    with _Compiles() as c:
        ref = make_reference("sine", k * 0.01, 0.01)
        jax.block_until_ready(ref)
    assert c.n == 1
    # And bit for bit the eager samples (the numbers are arguments: nothing is folded).
    op_by_op = sine_wave(jnp.arange(k) * 0.01, 4000.0, 0.05)
    np.testing.assert_array_equal(np.asarray(ref.force_n), np.asarray(op_by_op.force_n))
    np.testing.assert_array_equal(np.asarray(ref.rate_n_per_s), np.asarray(op_by_op.rate_n_per_s))


def test_indices_of_a_run_are_one_program():
    from hydrajax import metrics

    run = _unique_run(1239)
    with _Compiles() as eager:
        jax.block_until_ready(metrics.indices.__wrapped__(run, "square"))
    assert eager.n >= 10
    other = _unique_run(1241)
    with _Compiles() as c:
        jax.block_until_ready(metrics.indices(other, "square"))
    assert c.n == 1


def test_the_start_vector_is_one_program():
    from hydrajax.tune import params as params_mod

    preset = load_preset("baseline", "eabc")
    params_mod._vector_of.clear_cache()  # so this call must compile (or load) its program
    with _Compiles() as c:
        z, spec = to_unconstrained(preset)
    assert c.n == 1  # that one program (eager operations cached by earlier tests would not
    # show here: the reference and indices tests above show the eager counter-factual)
    # The vector holds the inverse transforms: decoded and encoded again it comes back
    # (to a few ulp: log then exp, logit then sigmoid).
    again, _ = to_unconstrained(from_unconstrained(z, spec, preset))
    np.testing.assert_allclose(np.asarray(again), np.asarray(z), rtol=1e-12, atol=1e-12)

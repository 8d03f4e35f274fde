"""Shard a batch of independent trajectories over local devices ("scale out").

Every batched job in hydrajax (the tuning loss, a sweep) is a function of arrays that all
lead with one batch axis of independent closed loops.  :func:`map_over_devices` splits
that axis over N devices with ``jax.shard_map``: each device runs the unchanged batched
function on its block, nothing is communicated inside the time loop, and the blocks come
back in batch order.  The batch is padded to a multiple of N with copies of its last
element (results of the padding are dropped), so any batch size works.

``shard_map`` composes with ``jit`` and ``grad``: the gradient of a loss over a sharded
batch is computed per device and summed by the reduction after it.

On a CPU, ``XLA_FLAGS=--xla_force_host_platform_device_count=N`` (set before JAX starts)
makes N host devices; on a multi-host cluster call ``jax.distributed.initialize()`` first
(README, "Scaling out") and pass the global device count.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp

BATCH_AXIS = "batch"


def check_devices(devices: int) -> int:
    """Validate a device count against what JAX sees; returns it."""
    if isinstance(devices, bool) or not isinstance(devices, int) or devices < 1:
        raise ValueError(f"devices must be an integer >= 1, got {devices!r}")
    available = jax.device_count()
    if devices > available:
        raise ValueError(
            f"devices = {devices} but only {available} are available "
            "(on a CPU, XLA_FLAGS=--xla_force_host_platform_device_count=N makes N)"
        )
    return devices


def pad_batch(tree: Any, multiple: int) -> tuple[Any, int]:
    """Pad every leaf's leading axis to a multiple of ``multiple`` (copies of the last row).

    Returns:
        (padded tree, original batch size).
    """
    sizes = {x.shape[0] for x in jax.tree_util.tree_leaves(tree)}
    if len(sizes) != 1:
        raise ValueError(f"batched arguments disagree on the batch size: {sorted(sizes)}")
    (b,) = sizes
    pad = (-b) % multiple
    if pad == 0:
        return tree, b
    return (
        jax.tree_util.tree_map(
            lambda x: jnp.concatenate([x, jnp.repeat(x[-1:], pad, axis=0)], axis=0), tree
        ),
        b,
    )


def map_over_devices(fn: Callable[..., Any], devices: int, *args: Any) -> Any:
    """``fn(*args)`` with the leading batch axis of every leaf split over ``devices``.

    Args:
        fn: a function of batched pytrees whose outputs lead with the same batch axis and
            whose rows are independent of each other (true of every closed-loop batch).
        devices: number of local devices (1: ``fn`` is called directly).
        *args: pytrees whose leaves all lead with the batch axis B.

    Returns:
        ``fn(*args)``, batch order kept (B rows).
    """
    check_devices(devices)
    if devices == 1:
        return fn(*args)
    from jax.sharding import AxisType, PartitionSpec

    # The mesh needs explicit Auto axes, otherwise tracing fails (docs/performance.md).
    mesh = jax.make_mesh(
        (devices,), (BATCH_AXIS,), axis_types=(AxisType.Auto,), devices=jax.devices()[:devices]
    )
    padded, b = pad_batch(args, devices)
    spec = PartitionSpec(BATCH_AXIS)
    sharded = jax.shard_map(fn, mesh=mesh, in_specs=spec, out_specs=spec, check_vma=False)
    out = sharded(*padded)
    return jax.tree_util.tree_map(lambda x: x[:b], out)


def map_in_blocks(fn: Callable[..., Any], chunk_size: int, *args: Any) -> Any:
    """``fn(*args)`` over the leading batch axis in blocks of at most ``chunk_size`` rows
    (``lax.map``, one block after another; the last block padded with copies of the last
    row, whose results are dropped).  Rows must be independent, as in ``map_over_devices``."""
    b = jax.tree_util.tree_leaves(args)[0].shape[0]
    if b <= chunk_size:
        return fn(*args)
    n_blocks = -(-b // chunk_size)
    padded, _ = pad_batch(args, chunk_size)
    split = lambda x: x.reshape((n_blocks, chunk_size) + x.shape[1:])  # noqa: E731
    out = jax.lax.map(lambda a: fn(*a), jax.tree_util.tree_map(split, padded))
    return jax.tree_util.tree_map(lambda x: x.reshape((-1,) + x.shape[2:])[:b], out)

"""One pytree style for parameter objects (STYLE 2): frozen, registered dataclasses.

Fields are data leaves (tunable, differentiable, vmappable) unless declared with
``static_field()``, which makes them compile-time metadata (sizes, method names).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax


def static_field(**kwargs: Any) -> Any:
    """A dataclass field that is pytree metadata (hashable, part of the jit cache key)."""
    return dataclasses.field(metadata={"static": True}, **kwargs)


def pytree_dataclass(cls: type) -> type:
    """Make ``cls`` a frozen dataclass registered as a JAX pytree."""
    cls = dataclasses.dataclass(frozen=True)(cls)
    fields = dataclasses.fields(cls)
    meta = [f.name for f in fields if f.metadata.get("static", False)]
    data = [f.name for f in fields if not f.metadata.get("static", False)]
    return jax.tree_util.register_dataclass(cls, data_fields=data, meta_fields=meta)


def replace(obj: Any, **changes: Any) -> Any:
    """``dataclasses.replace`` re-exported so callers need one import for pytrees."""
    return dataclasses.replace(obj, **changes)


def broadcast_batch(tree: Any, n: int) -> Any:
    """Give every leaf a leading batch axis of size ``n`` (for ``vmap`` with in_axes=0)."""
    import jax.numpy as jnp

    return jax.tree_util.tree_map(lambda x: jnp.broadcast_to(x, (n,) + jnp.shape(x)), tree)

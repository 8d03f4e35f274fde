"""Test configuration: float64 JAX, set exactly once for the whole suite (SPEC 0)."""

import pathlib
import sys

import jax

jax.config.update("jax_enable_x64", True)
# Silent rank promotion hides shape bugs in batched code (diffrax does the same).
jax.config.update("jax_numpy_rank_promotion", "raise")

# tests/ holds test-only helpers (the independent scipy reference plant).
sys.path.insert(0, str(pathlib.Path(__file__).parent))

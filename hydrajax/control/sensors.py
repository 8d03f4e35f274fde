"""What the xPC target sees each sample (SPEC 4): x_p, P_1s, P_2s, with optional noise.

Velocity, chamber pressures, spool position and force are not measured.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp

from hydrajax._pytree import pytree_dataclass
from hydrajax.physics.plant import PlantOutputs


class Measurement(NamedTuple):
    """One sample of the rig's sensors (SI)."""

    x_p_m: jnp.ndarray
    p1s_pa: jnp.ndarray
    p2s_pa: jnp.ndarray


@pytree_dataclass
class SensorParams:
    """Gaussian noise (standard deviations) and quantisation steps; 0 disables each.

    Attributes:
        noise_x_p_m, noise_p_pa: noise standard deviation of the displacement and pressure
            sensors.
        quant_x_p_m, quant_p_pa: quantisation step of the A/D chain.
    """

    noise_x_p_m: jnp.ndarray = 0.0
    noise_p_pa: jnp.ndarray = 0.0
    quant_x_p_m: jnp.ndarray = 0.0
    quant_p_pa: jnp.ndarray = 0.0


def _quantise(x: jnp.ndarray, step: jnp.ndarray) -> jnp.ndarray:
    """Round to the A/D step; gradient passes straight through (the step is tiny).

    The step is replaced by 1 where it is 0 before dividing (double where), so a disabled
    quantiser never divides by zero, in values or in gradients.
    """
    on = step > 0.0
    safe = jnp.where(on, step, 1.0)
    rounded = x + jax.lax.stop_gradient(jnp.round(x / safe) * safe - x)
    return jnp.where(on, rounded, x)


def measure(y: PlantOutputs, key: jax.Array, sensors: SensorParams) -> Measurement:
    """Sample the sensors at one instant (explicit PRNG key; noise off by default)."""
    k_x, k_1, k_2 = jax.random.split(key, 3)
    dtype = y.p1s_pa.dtype
    x = y.x_p_m + sensors.noise_x_p_m * jax.random.normal(k_x, (), dtype)
    p1 = y.p1s_pa + sensors.noise_p_pa * jax.random.normal(k_1, (), dtype)
    p2 = y.p2s_pa + sensors.noise_p_pa * jax.random.normal(k_2, (), dtype)
    return Measurement(
        x_p_m=_quantise(x, sensors.quant_x_p_m),
        p1s_pa=_quantise(p1, sensors.quant_p_pa),
        p2s_pa=_quantise(p2, sensors.quant_p_pa),
    )

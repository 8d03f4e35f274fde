"""What the xPC target sees each sample (model.md §7, §15): x_p, P_1s, P_2s, with optional noise,
an optional first-order low-pass per channel and quantisation.

Velocity, chamber pressures, spool position and force are not measured.

The signal chain of one channel at sample t_k (``sense``)::

    true output y_k  ->  + Gaussian noise  ->  first-order low-pass  ->  quantiser  ->  m_k
                        (sigma, model.md §15) (tau; 0 = off)           (step; 0 = off)

The low-pass is the first-order filter 1 / (tau s + 1) discretised at the sample rate with
its pole mapped exactly, z_k = a z_{k-1} + (1 - a) s_k, a = exp(-Ts / tau) (unit DC gain,
no added delay; s_k the noisy sample).  It runs on the samples, so it attenuates the
sensor noise (variance x (1 - a) / (1 + a) for white noise) but, unlike an analogue
anti-aliasing filter ahead of the A/D, it cannot remove plant oscillations above the
Nyquist frequency that are already folded into the samples.  Its state starts at the
noise-free reading of the first sample (the rig has been at rest, the filter settled).
tau = 0 switches a channel's filter off and leaves its readings unchanged to the bit.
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
    """Gaussian noise (standard deviations), low-pass time constants and quantisation steps;
    0 disables each.

    Attributes:
        noise_x_p_m, noise_p_pa: noise standard deviation of the displacement and pressure
            sensors (the two pressure channels share their settings).
        quant_x_p_m, quant_p_pa: quantisation step of the A/D chain.
        filter_tau_x_p_s, filter_tau_p_s: time constant of the first-order low-pass on the
            displacement and pressure channels, s (module docstring; 0: no filter).
    """

    noise_x_p_m: jnp.ndarray = 0.0
    noise_p_pa: jnp.ndarray = 0.0
    quant_x_p_m: jnp.ndarray = 0.0
    quant_p_pa: jnp.ndarray = 0.0
    filter_tau_x_p_s: jnp.ndarray = 0.0
    filter_tau_p_s: jnp.ndarray = 0.0


def _quantise(x: jnp.ndarray, step: jnp.ndarray) -> jnp.ndarray:
    """Round to the A/D step; gradient passes straight through (the step is tiny).

    The step is replaced by 1 where it is 0 before dividing (double where), so a disabled
    quantiser never divides by zero, in values or in gradients.
    """
    on = step > 0.0
    safe = jnp.where(on, step, 1.0)
    rounded = x + jax.lax.stop_gradient(jnp.round(x / safe) * safe - x)
    return jnp.where(on, rounded, x)


def _noisy(y: PlantOutputs, key: jax.Array, sensors: SensorParams) -> Measurement:
    """The readings with sensor noise, before filter and quantiser."""
    k_x, k_1, k_2 = jax.random.split(key, 3)
    dtype = y.p1s_pa.dtype
    return Measurement(
        x_p_m=y.x_p_m + sensors.noise_x_p_m * jax.random.normal(k_x, (), dtype),
        p1s_pa=y.p1s_pa + sensors.noise_p_pa * jax.random.normal(k_1, (), dtype),
        p2s_pa=y.p2s_pa + sensors.noise_p_pa * jax.random.normal(k_2, (), dtype),
    )


def _quantised(m: Measurement, sensors: SensorParams) -> Measurement:
    return Measurement(
        x_p_m=_quantise(m.x_p_m, sensors.quant_x_p_m),
        p1s_pa=_quantise(m.p1s_pa, sensors.quant_p_pa),
        p2s_pa=_quantise(m.p2s_pa, sensors.quant_p_pa),
    )


def measure(y: PlantOutputs, key: jax.Array, sensors: SensorParams) -> Measurement:
    """Sample the sensors at one instant without the low-pass (explicit PRNG key).

    Noise off by default; the filter time constants are ignored here (see ``sense``).
    """
    return _quantised(_noisy(y, key, sensors), sensors)


def filter_pole(tau_s: jnp.ndarray, ts_s: jnp.ndarray) -> jnp.ndarray:
    """a = exp(-Ts / tau) of the sampled first-order low-pass; 0 (no memory) for tau = 0.

    Double where: tau = 0 never reaches the division, so neither value nor gradient
    sees -Ts/0 (d a / d tau = a Ts / tau^2 would be 0 * inf there).
    """
    on = tau_s > 0.0
    return jnp.where(on, jnp.exp(-ts_s / jnp.where(on, tau_s, 1.0)), 0.0)


def _low_pass(prev, s, tau_s, ts_s):
    """z = a z_prev + (1 - a) s where tau > 0; exactly s where the filter is off."""
    a = filter_pole(tau_s, ts_s)
    return jnp.where(tau_s > 0.0, a * prev + (1.0 - a) * s, s)


def filter_init(y: PlantOutputs) -> Measurement:
    """Low-pass state before the first sample: the noise-free readings at rest."""
    return Measurement(y.x_p_m, y.p1s_pa, y.p2s_pa)


def sense(
    y: PlantOutputs,
    key: jax.Array,
    sensors: SensorParams,
    state: Measurement,
    ts_s: jnp.ndarray,
) -> tuple[Measurement, Measurement]:
    """One sample through the whole chain: noise, low-pass, quantiser (module docstring).

    Args:
        y: plant outputs at the sample instant.
        key: PRNG key of this sample's noise.
        sensors: sensor settings.
        state: low-pass state (the filtered, unquantised readings of the previous sample,
            ``filter_init`` before the first).
        ts_s: sampling period Ts, s.

    Returns:
        (readings the controller gets, new low-pass state).  With both time constants 0
        the readings equal ``measure(y, key, sensors)`` to the bit.
    """
    s = _noisy(y, key, sensors)
    z = Measurement(
        x_p_m=_low_pass(state.x_p_m, s.x_p_m, sensors.filter_tau_x_p_s, ts_s),
        p1s_pa=_low_pass(state.p1s_pa, s.p1s_pa, sensors.filter_tau_p_s, ts_s),
        p2s_pa=_low_pass(state.p2s_pa, s.p2s_pa, sensors.filter_tau_p_s, ts_s),
    )
    return _quantised(z, sensors), z

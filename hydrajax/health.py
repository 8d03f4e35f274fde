"""Health verdict of a closed-loop run: is it tracking, or only "finite"?

``metrics.indices`` says how well a run tracked; a run can stay finite and below the
divergence force while sitting in a limit cycle (the shipped EFABC gains on a 63 mm bore,
10 m lines and 21 MPa supply: a 10 kN oscillation, saturated most of the time, and every
index a plain number).  :func:`health` judges a run on the criteria below, each with its
threshold stated here; a run is healthy when none fires.

All criteria but divergence look at one **judged window** of ``WINDOW_S`` = 1 s: the last
second of the run, unless that second starts less than ``GRACE_S`` after a jump of the
reference (a square edge) or after the start; then the second that ends at the jump (the
settled end of the phase before it), if that one is clear of the jump before it; else the
last second anyway, and then (``window_settled`` False: a short run, still in its start
or step transient) only divergence and saturation are judged, since a step response is
not an oscillation.

===================  =======================================================================
diverged             ``traj.diverged`` at any sample (a non-finite output or |F| beyond
                     ``closed_loop.DIVERGENCE_FORCE_N``).
oscillating          RMS of the tracking error F - r over the window above
                     ``ERROR_RMS_FRACTION`` = 2.5 % of A (100 N at A = 4 kN; the issue's
                     threshold).
spectral peak        a sustained oscillation too small for that: the error over the window,
                     linear trend removed and Hann-windowed, has a spectral line of
                     amplitude above ``PEAK_AMPLITUDE_FRACTION`` = 1 % of A (40 N) at a
                     frequency "well above" the reference's: at least
                     ``PEAK_MIN_HARMONIC`` = 10 times f_ref (a smooth nonlinearity's
                     harmonics of the reference die off long before the 10th) and at least
                     ``PEAK_MIN_CYCLES`` = 3 cycles per window (3 Hz: the Hann window's
                     main lobe is 2 bins wide each side, so the slow tracking error the
                     trend removal leaves, at 0-1 Hz, still shows in the 2 Hz bin).
saturating           the applied command saturated on more than ``SATURATION_FRACTION`` =
                     20 % of the window's samples (the issue's threshold): the loop is not
                     in control for a fifth of the time.
estimate departs     RMS of (pipeline-model force - true force) over the window above
                     ``ESTIMATE_RMS_FRACTION`` = 2.5 % of A: the controller regulates a force
                     that is not the load's by half the settling band (model.md §13: 5 % of A).
===================  =======================================================================

Measured (``tests/test_health.py``; 20 s runs of the shipped baseline PI / EABC / EFABC and
tuned EABC / EFABC gains, sine and square, 0 / 4500 / 11,000 m): the largest error RMS
9.5 N (0.24 % of A), spectral line 0.3 N, saturation 0, estimate RMS 1.3 N, i.e. 10x to
100x inside every threshold.  The 10 kN limit cycle of the issue: error RMS 10.0 kN, a
8.9 kN line at 21 Hz, 100 % saturated, estimate RMS 3.6e5 N.  One finding: the tuned EABC
rings at 46 Hz after a square edge at 0 m (77 N 1-2 s after it, decaying with a time
constant near 1.7 s, i.e. a damping ratio near 0.002), so a square run whose judged window
lies 1-3 s after an edge (a 2, 3 or 12 s horizon) is reported with a spectral peak; 20 s
runs, and 5 s ones, are clear of it.

Two forms: :func:`health_arrays` is pure ``jax.numpy`` (jit, vmap; the sweep computes it
inside its batched program), :func:`verdict` turns one run's arrays into a
:class:`Health` with reasons in words; :func:`health` does both for one run.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

WINDOW_S = 1.0  # the issue: "over the last second"
GRACE_S = 1.0  # after a reference jump or the start: the shipped gains settle in < 0.7 s
# |r_k - r_(k-1)| > A/10 is a jump: the staircase's smallest edge is A/2, while a sine moves
# at most 2 pi f A Ts = 0.003 A per sample.
JUMP_FRACTION = 0.1
ERROR_RMS_FRACTION = 0.025
PEAK_AMPLITUDE_FRACTION = 0.01
PEAK_MIN_HARMONIC = 10.0
PEAK_MIN_CYCLES = 3.0
SATURATION_FRACTION = 0.20
ESTIMATE_RMS_FRACTION = 0.025

CRITERIA: tuple[str, ...] = (
    "diverged",
    "oscillating",
    "spectral_peak",
    "saturating",
    "estimate_departs",
)
"""The criteria of a verdict, in the order reasons are given."""

DEFINITIONS: dict[str, str] = {
    "diverged": "a non-finite output or |F| > 1e6 N at any sample",
    "oscillating": f"RMS of F - r over the judged {WINDOW_S:g} s window > "
    f"{100 * ERROR_RMS_FRACTION:g} % of A",
    "spectral_peak": "a spectral line of F - r (detrended, Hann) > "
    f"{100 * PEAK_AMPLITUDE_FRACTION:g} % of A at >= {PEAK_MIN_HARMONIC:g} x f_ref and "
    f">= {PEAK_MIN_CYCLES:g} cycles per window",
    "saturating": f"command saturated on > {100 * SATURATION_FRACTION:g} % of the window's samples",
    "estimate_departs": "RMS of (pipeline-model force - true force) over the window > "
    f"{100 * ESTIMATE_RMS_FRACTION:g} % of A",
    "window": f"the last {WINDOW_S:g} s, or the {WINDOW_S:g} s before the last square edge when "
    f"that edge is less than {GRACE_S:g} s + {WINDOW_S:g} s before the end; a window within "
    f"{GRACE_S:g} s of the start is judged on divergence and saturation only",
}
"""One line per criterion (help texts, JSON ``definitions``)."""


class HealthArrays(NamedTuple):
    """The numbers behind a verdict (scalar arrays for one run; leading axes for a batch).

    Attributes:
        healthy: no criterion fired.
        diverged, oscillating, spectral_peak, saturating, estimate_departs: each criterion.
        diverged_at_s: first diverged sample time, s (+inf: never).
        window_start_s, window_end_s: the judged window [start, end), s.
        window_settled: the window is at least ``GRACE_S`` clear of a jump and the start.
        error_rms_n: RMS of F - r over the window, N.
        peak_hz, peak_amplitude_n: largest spectral line of the error at or above the
            lowest "well above" frequency (0, 0 when no line qualifies).
        saturated_fraction: fraction of the window's samples with a saturated command.
        estimate_rms_n: RMS of (pipeline-model force - true force) over the window, N.
    """

    healthy: jnp.ndarray
    diverged: jnp.ndarray
    oscillating: jnp.ndarray
    spectral_peak: jnp.ndarray
    saturating: jnp.ndarray
    estimate_departs: jnp.ndarray
    diverged_at_s: jnp.ndarray
    window_start_s: jnp.ndarray
    window_end_s: jnp.ndarray
    window_settled: jnp.ndarray
    error_rms_n: jnp.ndarray
    peak_hz: jnp.ndarray
    peak_amplitude_n: jnp.ndarray
    saturated_fraction: jnp.ndarray
    estimate_rms_n: jnp.ndarray


class Health(NamedTuple):
    """Verdict on one run, in plain Python values (see the module docstring).

    Attributes:
        healthy: True when no criterion fired.
        reasons: one phrase per criterion that fired, with its number and threshold.
        numbers: the ``HealthArrays`` numbers as floats / bools (JSON-ready; inf stays inf).
    """

    healthy: bool
    reasons: tuple[str, ...]
    numbers: dict[str, float | bool]


def window_samples(ts_s: float, n_samples: int) -> int:
    """Length of the judged window in samples: ``WINDOW_S`` / Ts, at most the run's length."""
    return max(1, min(n_samples, int(round(WINDOW_S / ts_s))))


def _rms(x: jnp.ndarray) -> jnp.ndarray:
    return jnp.sqrt(jnp.mean(x * x))


def _window_start(r: jnp.ndarray, amplitude_n: float, n: int, grace: int) -> tuple:
    """First index of the judged window and whether it is settled (module docstring)."""
    k = r.shape[-1]
    idx = jnp.arange(k)
    jump = jnp.concatenate([jnp.ones(1, bool), jnp.abs(jnp.diff(r)) > JUMP_FRACTION * amplitude_n])
    last = jnp.max(jnp.where(jump, idx, 0))  # index 0 (the start) always counts
    before = jnp.max(jnp.where(jump & (idx < last), idx, 0))
    end_start = k - n
    at_end_ok = end_start >= last + grace
    prior_start = last - n
    prior_ok = (last > 0) & (prior_start >= before + grace)
    start = jnp.where(at_end_ok | ~prior_ok, end_start, prior_start)
    return start, at_end_ok | prior_ok


def _spectral_peak(err: jnp.ndarray, ts_s: float, f_min_hz: jnp.ndarray) -> tuple:
    """(frequency, amplitude) of the largest line at >= f_min_hz of the detrended error."""
    n = err.shape[-1]
    t = jnp.arange(n, dtype=err.dtype)
    tc = t - jnp.mean(t)
    slope = jnp.sum(tc * (err - jnp.mean(err))) / jnp.maximum(jnp.sum(tc * tc), 1.0)
    detrended = err - jnp.mean(err) - slope * tc
    hann = 0.5 - 0.5 * jnp.cos(2.0 * jnp.pi * (t + 0.5) / n)
    # Amplitude of a sinusoid: 2 |X| / sum(window) (the Hann window's coherent gain).
    amp = 2.0 * jnp.abs(jnp.fft.rfft(detrended * hann)) / jnp.sum(hann)
    freqs = jnp.asarray(np.fft.rfftfreq(n, ts_s), err.dtype)
    eligible = freqs >= f_min_hz - 1e-9
    amp = jnp.where(eligible, amp, 0.0)
    i = jnp.argmax(amp)
    any_line = jnp.any(eligible)
    return jnp.where(any_line, freqs[i], 0.0), jnp.where(any_line, amp[i], 0.0)


def health_arrays(
    traj,
    amplitude_n: float = 4000.0,
    frequency_hz: float = 0.05,
    ts_s: float = 0.01,
) -> HealthArrays:
    """The health criteria of one run, as arrays (jit- and vmap-able).

    Args:
        traj: a ``closed_loop.Trajectory`` of one run (leaves (K,)); vmap for a batch.
        amplitude_n: the reference's amplitude A, N (the thresholds are fractions of it).
        frequency_hz: the reference's frequency, Hz ("well above" is relative to it).
        ts_s: sampling period, s (static: it sets the window's length in samples).

    Returns:
        :class:`HealthArrays` of scalar arrays.
    """
    k = traj.force_n.shape[-1]
    n = window_samples(ts_s, k)
    grace = int(round(GRACE_S / ts_s))
    start, settled = _window_start(traj.force_ref_n, amplitude_n, n, grace)
    take = lambda x: jax.lax.dynamic_slice_in_dim(x, start, n)  # noqa: E731
    force = take(traj.force_n)
    finite = jnp.isfinite(force)
    force = jnp.where(finite, force, 0.0)
    err = force - take(traj.force_ref_n)
    est = jnp.where(jnp.isfinite(take(traj.force_pipeline_n)), take(traj.force_pipeline_n), 0.0)
    f_min = jnp.maximum(PEAK_MIN_HARMONIC * frequency_hz, PEAK_MIN_CYCLES / (n * ts_s))
    peak_hz, peak_amp = _spectral_peak(err, ts_s, f_min)
    error_rms = _rms(err)
    saturated = jnp.mean(take(traj.saturated).astype(err.dtype))
    estimate_rms = _rms(est - force)
    t_div = jnp.min(jnp.where(traj.diverged, traj.t_s, jnp.inf))
    diverged = jnp.any(traj.diverged) | ~jnp.all(finite)
    flags = {
        "diverged": diverged,
        "oscillating": error_rms > ERROR_RMS_FRACTION * amplitude_n,
        "spectral_peak": peak_amp > PEAK_AMPLITUDE_FRACTION * amplitude_n,
        "saturating": saturated > SATURATION_FRACTION,
        "estimate_departs": estimate_rms > ESTIMATE_RMS_FRACTION * amplitude_n,
    }
    # A diverged run has no meaningful window: only divergence is reported for it.  A
    # window inside a transient (a short run) would read the step response as oscillation:
    # there only divergence and saturation are judged.
    transient_blind = ("oscillating", "spectral_peak", "estimate_departs")
    flags = {
        key: (
            value
            if key == "diverged"
            else value & ~diverged & (settled if key in transient_blind else True)
        )
        for key, value in flags.items()
    }
    unhealthy = _any(list(flags.values()))
    return HealthArrays(
        healthy=~unhealthy,
        **flags,
        diverged_at_s=t_div,
        window_start_s=traj.t_s[start],
        window_end_s=traj.t_s[start + n - 1] + ts_s,
        window_settled=settled,
        error_rms_n=error_rms,
        peak_hz=peak_hz,
        peak_amplitude_n=peak_amp,
        saturated_fraction=saturated,
        estimate_rms_n=estimate_rms,
    )


def _any(values: list[jnp.ndarray]) -> jnp.ndarray:
    """Elementwise OR of a list of boolean arrays."""
    out = values[0]
    for v in values[1:]:
        out = out | v
    return out


def _reasons(h: dict[str, float | bool], amplitude_n: float, frequency_hz: float) -> list[str]:
    window = f"over [{h['window_start_s']:.2f}, {h['window_end_s']:.2f}) s"
    out = []
    if h["diverged"]:
        at = h["diverged_at_s"]
        out.append(f"diverged at t = {at:.2f} s" if math.isfinite(at) else "force not finite")
    if h["oscillating"]:
        out.append(
            f"error RMS {h['error_rms_n']:.4g} N {window} > {ERROR_RMS_FRACTION * amplitude_n:.4g}"
            f" N ({100 * ERROR_RMS_FRACTION:g} % of A)"
        )
    if h["spectral_peak"]:
        out.append(
            f"oscillation of {h['peak_amplitude_n']:.4g} N at {h['peak_hz']:.3g} Hz {window} "
            f"(> {PEAK_AMPLITUDE_FRACTION * amplitude_n:.4g} N = "
            f"{100 * PEAK_AMPLITUDE_FRACTION:g} % of A, at >= {PEAK_MIN_HARMONIC:g} x "
            f"{frequency_hz:g} Hz)"
        )
    if h["saturating"]:
        out.append(
            f"command saturated {100 * h['saturated_fraction']:.0f} % of samples {window} "
            f"(> {100 * SATURATION_FRACTION:g} %)"
        )
    if h["estimate_departs"]:
        out.append(
            f"estimated force departs from the true one: RMS {h['estimate_rms_n']:.4g} N "
            f"{window} > {ESTIMATE_RMS_FRACTION * amplitude_n:.4g} N "
            f"({100 * ESTIMATE_RMS_FRACTION:g} % of A)"
        )
    return out


def verdict(
    arrays: HealthArrays, amplitude_n: float = 4000.0, frequency_hz: float = 0.05
) -> Health:
    """One run's :class:`HealthArrays` (scalars) as a :class:`Health` with reasons in words."""
    numbers: dict[str, float | bool] = {}
    for key, value in arrays._asdict().items():
        v = np.asarray(value)
        numbers[key] = bool(v) if v.dtype == bool else float(v)
    reasons = tuple(_reasons(numbers, amplitude_n, frequency_hz))
    return Health(healthy=bool(numbers["healthy"]), reasons=reasons, numbers=numbers)


def verdicts(
    arrays: HealthArrays, amplitude_n: float = 4000.0, frequency_hz: float = 0.05
) -> list[Health]:
    """:func:`verdict` of every run of a batch (arrays with one leading axis)."""
    host = jax.tree_util.tree_map(np.asarray, arrays)
    n = host.healthy.shape[0]
    return [
        verdict(jax.tree_util.tree_map(lambda x, i=i: x[i], host), amplitude_n, frequency_hz)
        for i in range(n)
    ]


def health(
    traj,
    amplitude_n: float = 4000.0,
    frequency_hz: float = 0.05,
    ts_s: float = 0.01,
) -> Health:
    """Health verdict of one closed-loop run (module docstring: criteria and thresholds).

    Args:
        traj: a ``closed_loop.Trajectory`` of one run (leaves (K,)).
        amplitude_n, frequency_hz: the reference's A and f.
        ts_s: sampling period, s.

    Returns:
        :class:`Health`: ``healthy``, ``reasons`` (empty when healthy), ``numbers``.
    """
    return verdict(_health_jit(traj, amplitude_n, frequency_hz, ts_s), amplitude_n, frequency_hz)


_health_jit = jax.jit(health_arrays, static_argnames=("ts_s",))


def reasons_text(h: Health) -> str:
    """The reasons on one line ("; "-separated), "" when healthy (CSV cells, gain files)."""
    return "; ".join(h.reasons)

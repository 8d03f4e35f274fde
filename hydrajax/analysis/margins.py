"""Stability margins of the linearised loop at each break (docs/margins.md), by python-control.

For each loop transfer L of ``loop.LinearLoop.loops`` (negative feedback, 1 / (1 + L)):

* **gain margin**: the factor on L, above 1, at which the loop goes unstable (and the one
  below 1, if the loop is only conditionally stable); python-control's crossing of -180
  degrees, checked against the exact one: the spectral radius of the loop closed with
  k L crossing 1 (bisection, ``exact_gain_margins``);
* **phase margin**: 180 degrees plus the phase of L where |L| = 1;
* **delay margin**: the smallest added delay that makes the loop unstable, phase margin
  over gain crossover (each crossover's, the least).  It models the delay as e^{-j w d}
  on L, exact for whole samples; ``sampled_delay_margin`` finds it on the sampled loop
  with the delay inside the period map (``SimConfig.command_delay_s``);
* **disk margin** (balanced, skew 0): the largest alpha such that every simultaneous gain
  and phase change of the disk (gains in [(2 - alpha) / (2 + alpha), (2 + alpha) /
  (2 - alpha)], phases within +-2 atan(alpha / 2)) keeps the loop stable; alpha =
  1 / max |(S - T) / 2|;
* the peaks of |S| = |1 / (1 + L)| and |T| = |L / (1 + L)| over 0 < w < pi / Ts.

And for the loop as a whole: the closed-loop bandwidth of the reference-to-force response
(-3 dB from its DC gain).  python-control (``pip install 'hydrajax[analysis]'``) is
imported by :func:`require_control`, with a one-line message when it is missing.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, NamedTuple

import numpy as np

from hydrajax.analysis.loop import (
    BREAKS,
    LinearLoop,
    StateSpace,
    controller_blocks,
    linearise_loop,
    spectral_radius,
)
from hydrajax.studies import floor

INSTALL_HINT = "pip install 'hydrajax[analysis]' (python-control >= 0.10)"

N_FREQUENCIES = 3000
"""Points of the log-spaced frequency grid from ``W_MIN_RAD_PER_S`` to just below Nyquist;
python-control interpolates the crossings between them."""

W_MIN_RAD_PER_S = 1e-2
NYQUIST_FRACTION = 0.9999  # the grid stops just short of pi / Ts, where z = -1

GAIN_SEARCH = (1e-3, 1e3)  # factors on L searched by the exact gain margin
BISECTIONS = 40  # 2^-40 of a decade in log10: far below any margin's meaning


class MissingControlError(ImportError):
    """python-control is not installed (the message says what to install)."""


def require_control():
    """The ``control`` module, or :class:`MissingControlError` with the install line."""
    try:
        import control
    except ImportError as exc:
        raise MissingControlError(f"margins and plots need python-control: {INSTALL_HINT}") from exc
    return control


def to_control(sys: StateSpace):
    """The python-control ``StateSpace`` of ``sys`` (sampled at ``sys.ts_s``, signals named)."""
    control = require_control()
    return control.ss(
        sys.a, sys.b, sys.c, sys.d, sys.ts_s, inputs=list(sys.inputs), outputs=list(sys.outputs)
    )


def frequency_grid(ts_s: float, n: int = N_FREQUENCIES) -> np.ndarray:
    """(n,) rad/s, log-spaced up to just below the Nyquist frequency pi / Ts."""
    return np.logspace(
        math.log10(W_MIN_RAD_PER_S), math.log10(NYQUIST_FRACTION * math.pi / ts_s), n
    )


def _closed_with_gain(sys: StateSpace, k: float) -> float:
    """Spectral radius of the SISO loop L (D = 0) closed with negative feedback k L."""
    return float(np.max(np.abs(np.linalg.eigvals(sys.a - k * np.outer(sys.b[:, 0], sys.c[0])))))


def exact_gain_margins(sys: StateSpace) -> tuple[float, float]:
    """(lower, upper): the factors on L nearest 1 at which the closed loop's spectral radius
    reaches 1 (0 and inf where none within ``GAIN_SEARCH``), by bisection in log10.

    Raises:
        ValueError: the loop closed with k = 1 is unstable (no margin to find).
    """
    if _closed_with_gain(sys, 1.0) >= 1.0:
        raise ValueError("the closed loop is unstable at the nominal gain")

    def edge(far: float) -> float:
        if _closed_with_gain(sys, far) < 1.0:
            return 0.0 if far < 1.0 else math.inf
        # The first unstable factor between 1 and ``far`` on a coarse log grid, then bisect.
        grid = np.logspace(0.0, math.log10(far), 61)[1:]
        prev = 0.0
        for g in grid:
            if _closed_with_gain(sys, g) >= 1.0:
                lo, hi = prev, math.log10(g)
                break
            prev = math.log10(g)
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _closed_with_gain(sys, 10.0**mid) < 1.0 else (lo, mid)
        return 10.0**lo

    return edge(GAIN_SEARCH[0]), edge(GAIN_SEARCH[1])


class BreakMargins(NamedTuple):
    """The margins at one loop break (module docstring); frequencies in rad/s.

    Attributes:
        gain_margin: upper gain margin, factor on L (inf: none below 1e3).
        gain_margin_lower: lower gain margin, factor (0: none above 1e-3).
        gain_margin_exact, gain_margin_lower_exact: the same from the closed loop's
            spectral radius (``exact_gain_margins``).
        phase_crossover_rad_per_s: where the upper gain margin is measured (nan: none).
        phase_margin_deg: phase margin, degrees (inf: |L| never crosses 1).
        gain_crossover_rad_per_s: where it is measured (nan: none).
        delay_margin_s: phase margin / gain crossover, the least over crossovers, s.
        disk_margin: balanced disk margin alpha.
        disk_gain_margin: the disk's gain factor (2 + alpha) / (2 - alpha) (inf for
            alpha >= 2).
        disk_phase_margin_deg: the disk's phase margin, degrees.
        peak_sensitivity: max |S|.
        peak_complementary: max |T|.
    """

    gain_margin: float
    gain_margin_lower: float
    gain_margin_exact: float
    gain_margin_lower_exact: float
    phase_crossover_rad_per_s: float
    phase_margin_deg: float
    gain_crossover_rad_per_s: float
    delay_margin_s: float
    disk_margin: float
    disk_gain_margin: float
    disk_phase_margin_deg: float
    peak_sensitivity: float
    peak_complementary: float


class LoopMargins(NamedTuple):
    """Margins of every break and the closed loop's own numbers.

    Attributes:
        breaks: break name -> :class:`BreakMargins`.
        spectral_radius: of the closed loop (< 1: stable).
        bandwidth_hz: -3 dB bandwidth of the reference-to-force response, Hz (nan: none
            below Nyquist).
        dc_gain: its DC gain (1 for a loop with integral action).
    """

    breaks: dict[str, BreakMargins]
    spectral_radius: float
    bandwidth_hz: float
    dc_gain: float


def break_margins(sys: StateSpace, omega: np.ndarray | None = None) -> BreakMargins:
    """:class:`BreakMargins` of one SISO loop transfer (python-control on a dense grid)."""
    control = require_control()
    omega = frequency_grid(sys.ts_s) if omega is None else omega
    lsys = to_control(sys)
    resp = control.frd(lsys, omega)
    gms, pms, _, wpcs, wgcs, _ = control.stability_margins(resp, returnall=True)
    gms, pms, wpcs, wgcs = (np.atleast_1d(np.asarray(v, float)) for v in (gms, pms, wpcs, wgcs))
    # A sampled loop often crosses -180 degrees exactly at z = -1 (L real there), the end
    # of the grid, where python-control's search for a phase crossing cannot see it.
    l_nyquist = complex(lsys(-1.0 + 0j))
    if l_nyquist.real < 0.0 and abs(l_nyquist.imag) <= 1e-9 * abs(l_nyquist):
        gms = np.append(gms, 1.0 / abs(l_nyquist))
        wpcs = np.append(wpcs, math.pi / sys.ts_s)
    upper = [(g, w) for g, w in zip(gms, wpcs, strict=True) if g > 1.0]
    lower = [(g, w) for g, w in zip(gms, wpcs, strict=True) if g < 1.0]
    gm, wpc = min(upper) if upper else (math.inf, math.nan)
    gm_low = max(g for g, _ in lower) if lower else 0.0
    if pms.size:
        i = int(np.argmin(np.abs(pms)))
        pm, wgc = float(pms[i]), float(wgcs[i])
        # Each crossover tolerates the delay that turns its phase margin to 0.
        delays = [math.radians(p % 360.0) / w for p, w in zip(pms, wgcs, strict=True) if w > 0]
        delay = min(delays) if delays else math.inf
        if np.any(pms < 0.0):
            delay = 0.0
    else:
        pm, wgc, delay = math.inf, math.nan, math.inf
    dm, dgm_db, dpm = control.disk_margins(lsys, omega, skew=0.0)
    l_resp = np.asarray(control.frequency_response(lsys, omega).complex).reshape(-1)
    s_resp = 1.0 / (1.0 + l_resp)
    low_exact, up_exact = exact_gain_margins(sys)
    return BreakMargins(
        gain_margin=float(gm),
        gain_margin_lower=float(gm_low),
        gain_margin_exact=up_exact,
        gain_margin_lower_exact=low_exact,
        phase_crossover_rad_per_s=float(wpc),
        phase_margin_deg=pm,
        gain_crossover_rad_per_s=wgc,
        delay_margin_s=float(delay),
        disk_margin=float(dm),
        disk_gain_margin=float(10.0 ** (float(dgm_db) / 20.0))
        if math.isfinite(dgm_db)
        else math.inf,
        disk_phase_margin_deg=float(dpm),
        peak_sensitivity=float(np.max(np.abs(s_resp))),
        peak_complementary=float(np.max(np.abs(l_resp * s_resp))),
    )


def reference_response(loop: LinearLoop):
    """The SISO closed loop from the reference r to the load-cell force F (python-control)."""
    closed = loop.closed
    sub = StateSpace(
        closed.a, closed.b[:, :1], closed.c[:1], closed.d[:1, :1], closed.ts_s, ("r",), ("F",)
    )
    return to_control(sub)


def closed_loop_bandwidth_hz(
    loop: LinearLoop, omega: np.ndarray | None = None
) -> tuple[float, float]:
    """(-3 dB bandwidth in Hz, DC gain) of the reference-to-force response."""
    control = require_control()
    omega = frequency_grid(loop.closed.ts_s) if omega is None else omega
    sys = reference_response(loop)
    dc = float(np.real(control.dcgain(sys)))
    mag = np.abs(np.asarray(control.frequency_response(sys, omega).complex).reshape(-1))
    below = np.flatnonzero(mag < abs(dc) / math.sqrt(2.0))
    if below.size == 0:
        return math.nan, dc
    i = int(below[0])
    if i == 0:
        return float(omega[0] / (2 * math.pi)), dc
    # Interpolate the crossing in log frequency between the two grid points.
    target = abs(dc) / math.sqrt(2.0)
    w0, w1, m0, m1 = math.log(omega[i - 1]), math.log(omega[i]), mag[i - 1], mag[i]
    w = math.exp(w0 + (w1 - w0) * (m0 - target) / (m0 - m1))
    return w / (2 * math.pi), dc


def loop_margins(loop: LinearLoop, omega: np.ndarray | None = None) -> LoopMargins:
    """:class:`LoopMargins` of a linearised loop."""
    omega = frequency_grid(loop.closed.ts_s) if omega is None else omega
    bw, dc = closed_loop_bandwidth_hz(loop, omega)
    return LoopMargins(
        breaks={name: break_margins(loop.loops[name], omega) for name in BREAKS},
        spectral_radius=spectral_radius(loop.closed),
        bandwidth_hz=bw,
        dc_gain=dc,
    )


def sampled_delay_margin(
    plant_params: Any,
    ctrl: Any,
    force_n: float = 0.0,
    config: Any = None,
    edge: str = "mean",
    resolution_s: float | None = None,
) -> float:
    """The smallest computation delay (``SimConfig.command_delay_s``) that makes the
    linearised sampled loop unstable, s (inf: none up to ``MAX_COMMAND_DELAY_SAMPLES``).

    The delay sits inside the period map, so the switch within the period is modelled
    exactly, not as e^{-j w d}.  Scanned on the substep grid, then bisected to
    ``resolution_s`` (default: 1/16 substep).
    """
    from hydrajax.simulate import MAX_COMMAND_DELAY_SAMPLES, SimConfig

    config = SimConfig() if config is None else config
    ts = float(config.ts_s)
    h = ts / config.n_substeps
    resolution_s = h / 16.0 if resolution_s is None else resolution_s

    base = dataclasses.replace(config, command_delay_s=0.0)
    plant = floor.linearise(plant_params, force_n, base, edge)
    blocks = controller_blocks(plant_params, ctrl, force_n, ts, edge)

    def stable(d_s: float) -> bool:
        cfg = dataclasses.replace(config, command_delay_s=float(d_s))
        lin = linearise_loop(plant_params, ctrl, force_n, cfg, edge, plant=plant, controller=blocks)
        return spectral_radius(lin.closed) < 1.0

    if not stable(float(config.command_delay_s)):
        return 0.0
    # Coarse scan: every 4 substeps (1 ms at the defaults), then bisect the first crossing.
    step = 4 * h
    lo, d = 0.0, step
    limit = MAX_COMMAND_DELAY_SAMPLES * ts
    while d <= limit + 1e-15:
        if not stable(d):
            hi = d
            while hi - lo > resolution_s:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if stable(mid) else (lo, mid)
            return 0.5 * (lo + hi)
        lo, d = d, d + step
    return math.inf


def as_dict(m: LoopMargins) -> dict[str, Any]:
    """The margins as plain JSON-ready values (SI; degrees for phases)."""
    return {
        "spectral_radius": m.spectral_radius,
        "bandwidth_hz": m.bandwidth_hz,
        "dc_gain": m.dc_gain,
        "breaks": {k: dict(v._asdict()) for k, v in m.breaks.items()},
    }

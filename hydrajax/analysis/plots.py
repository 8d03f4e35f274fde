"""Bode and Nyquist plots of the loop transfers, drawn by python-control (docs/margins.md)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hydrajax.analysis.loop import BREAKS, LinearLoop
from hydrajax.analysis.margins import frequency_grid, require_control, to_control

BREAK_LABELS = {"valve_command": "break at the valve command", "force_measurement": "break at F_vp"}


def bode_axes(fig: Any) -> Any:
    """(2, 1) magnitude / phase axes sharing the frequency axis."""
    return fig.subplots(2, 1, sharex=True, squeeze=False)


def draw_bode(loop: LinearLoop, ax: Any, label: str = "", breaks=BREAKS) -> None:
    """Bode plot of each break's L (rad/s up to Nyquist) on ``ax`` ((2, 1) axes)."""
    control = require_control()
    omega = frequency_grid(loop.closed.ts_s)
    for name in breaks:
        resp = control.frequency_response(to_control(loop.loops[name]), omega)
        text = f"{label}{BREAK_LABELS[name]}" if len(breaks) > 1 else (label or BREAK_LABELS[name])
        control.bode_plot(resp, ax=ax, label=text, dB=True, Hz=True, deg=True, wrap_phase=False)


def draw_nyquist(loop: LinearLoop, ax: Any, breaks=BREAKS) -> None:
    """Nyquist plot of each break's L on ``ax``, with the unit circle and -1."""
    control = require_control()
    omega = frequency_grid(loop.closed.ts_s)
    for name in breaks:
        resp = control.frequency_response(to_control(loop.loops[name]), omega)
        z = np.asarray(resp.complex).reshape(-1)
        # The integrator sends |L| to infinity at w -> 0: show the part near -1.
        near = np.abs(z) < 10.0
        (line,) = ax.plot(z.real[near], z.imag[near], lw=1.0, label=BREAK_LABELS[name])
        ax.plot(z.real[near], -z.imag[near], lw=0.6, ls="--", color=line.get_color())
    t = np.linspace(0.0, 2.0 * math.pi, 400)
    ax.plot(np.cos(t), np.sin(t), color="0.6", lw=0.6)
    ax.plot([-1.0], [0.0], "r+", ms=10)
    ax.set_xlim(-3.0, 2.0)
    ax.set_ylim(-2.5, 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")


def margins_figure(loop: LinearLoop, title: str, path: str) -> None:
    """One PNG: Bode of both breaks (left), Nyquist near -1 (right)."""
    from hydrajax import plotting

    fig = plotting.figure((12.0, 6.0))
    left, right = fig.subfigures(1, 2, width_ratios=[1.4, 1.0])
    draw_bode(loop, bode_axes(left))
    draw_nyquist(loop, right.subplots(1, 1))
    fig.suptitle(title, fontsize=10)
    plotting.save(fig, path, dpi=110)

"""Margins of the three shipped controllers at 0 / 4,500 / 11,000 m: the 9-row table.

    python experiments/margins_table.py [--out-dir DIR]

For each shipped gain file (``tuning/results/tuned_{pi,eabc,efabc}.yaml``) at each depth:
the sampled closed loop linearised at rest under F0 = 0 (``hydrajax.analysis.loop``, spool
edge mean, adaptation and fuzzy gains frozen, ideal sensors), its margins at the
valve-command and the force-measurement breaks (``hydrajax.analysis.margins``,
python-control), the sampled delay margin (the delay inside the period map), and the
small-step check: the largest difference, over 1.4 s, between the linear and the
nonlinear loop's response to a 10 N step up (supply-edge model) and down (return-edge
model), in % of the step.  What ``hydrajax margins`` prints, for all nine.

Writes ``margins.md``, ``margins.json`` and ``bode_efabc.png`` (EFABC's loop at the valve
command at the three depths) under ``experiments/results/margins``.  About 10 minutes on
2 cores.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)  # the study's numbers are float64

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from margins_common import DEPTHS_M, GAINS, KINDS, OUT_DIR, provenance, provenance_line  # noqa: E402

from hydrajax import gains_io, plotting  # noqa: E402
from hydrajax.analysis import loop, margins, plots  # noqa: E402
from hydrajax.closed_loop import simulate_closed_loop  # noqa: E402
from hydrajax.physics.plant import plant_params_at_depth  # noqa: E402
from hydrajax.references import Reference  # noqa: E402

STEP_N, K0, N_SAMPLES = 10.0, 10, 150


def step_error(plant, ctrl, lin: loop.LinearLoop, step_n: float) -> float:
    """max |F_nonlinear - F_linear| / |step| over the step response, %."""
    r = np.zeros(N_SAMPLES)
    r[K0:] = step_n
    ref = Reference(force_n=jnp.asarray(r), rate_n_per_s=jnp.zeros(N_SAMPLES))
    f_nl = np.asarray(simulate_closed_loop(plant, ctrl, ref).force_n)[K0:]
    f_lin = loop.step_response(lin.closed, N_SAMPLES - K0, step_n)[:, 0]
    return 100.0 * float(np.max(np.abs(f_nl - f_lin)) / abs(step_n))


def row(kind: str, depth_m: float) -> tuple[dict, loop.LinearLoop]:
    ctrl = gains_io.load_gains(GAINS[kind]).params
    plant = plant_params_at_depth(depth_m)
    t0 = time.perf_counter()
    lin = loop.linearise_loop(plant, ctrl, 0.0, edge="mean")
    m = margins.loop_margins(lin)
    sampled = margins.sampled_delay_margin(plant, ctrl, 0.0)
    up = step_error(plant, ctrl, loop.linearise_loop(plant, ctrl, 0.0, edge="supply"), STEP_N)
    down = step_error(plant, ctrl, loop.linearise_loop(plant, ctrl, 0.0, edge="return"), -STEP_N)
    out = {
        "controller": kind,
        "depth_m": depth_m,
        **margins.as_dict(m),
        "sampled_delay_margin_s": sampled,
        "step_error_up_pct": up,
        "step_error_down_pct": down,
        "controller_states": list(lin.controller_states),
        "dropped_states": list(lin.dropped_states),
        "wall_s": time.perf_counter() - t0,
    }
    return out, lin


def _g(x: float, fmt: str = ".3g") -> str:
    return "inf" if x is None or (isinstance(x, float) and math.isinf(x)) else format(x, fmt)


def table(rows: list[dict], brk: str) -> list[str]:
    lines = [
        "| controller | depth (m) | GM (x) | GM (dB) | PM (deg) | delay margin PM/w_c (ms) | "
        "delay margin sampled (ms) | disk margin alpha (gain x, phase deg) | peak abs S | "
        "peak abs T | bandwidth (Hz) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        b = r["breaks"][brk]
        gm = b["gain_margin"]
        gm_db = f"{20 * math.log10(gm):.1f}" if math.isfinite(gm) else "inf"
        sampled = r["sampled_delay_margin_s"] if brk == "valve_command" else None
        if sampled is None:
            shown = "-"
        else:
            shown = "> 40" if math.isinf(sampled) else f"{1e3 * sampled:.2f}"
        disk = f"{b['disk_margin']:.3f} ({b['disk_gain_margin']:.2f}, "
        disk += f"{b['disk_phase_margin_deg']:.1f})"
        lines.append(
            f"| {r['controller'].upper()} | {r['depth_m']:g} | {_g(gm)} | {gm_db} | "
            f"{b['phase_margin_deg']:.1f} | {1e3 * b['delay_margin_s']:.2f} | {shown} | "
            f"{disk} | {b['peak_sensitivity']:.2f} | {b['peak_complementary']:.2f} | "
            f"{r['bandwidth_hz']:.2f} |"
        )
    return lines


def markdown(rows: list[dict], prov: dict) -> str:
    lines = [
        "# Stability margins of the shipped controllers",
        "",
        provenance_line(prov),
        "",
        "The sampled loop (Ts = 0.01 s) linearised at rest under F0 = 0 with `jax.jacfwd` "
        "(spool edge: mean of the two sides; adaptation and fuzzy gains frozen at their rest "
        "values; ideal sensors); margins by python-control on 3,000 frequencies up to "
        "Nyquist (a -180 degree crossing at Nyquist itself included).  Delay margin PM/w_c: "
        "the phase margin over the gain crossover (e^{-j w d} on L); sampled: the smallest "
        "`command_delay_s` at which the linearised loop with the delay inside the period map "
        "is unstable.  Disk margin: balanced (skew 0), with the gain factor and phase it "
        "guarantees together.  Bandwidth: -3 dB of the reference-to-force response.",
        "",
        "## At the valve command",
        "",
        *table(rows, "valve_command"),
        "",
        "## At the force measurement (F_vp = A1 P_1s - A2 P_2s)",
        "",
        *table(rows, "force_measurement"),
        "",
        "## Small steps: linear against nonlinear",
        "",
        "Largest difference over 1.4 s between the simulation's and the linear loop's "
        "response to a 10 N step from rest, % of the step; up: supply-edge model, down: "
        "return-edge model (the side the spool opens to).",
        "",
        "| controller | depth (m) | step up (%) | step down (%) |",
        "|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['controller'].upper()} | {r['depth_m']:g} | {r['step_error_up_pct']:.2f} | "
            f"{r['step_error_down_pct']:.2f} |"
        )
    lines += ["", "Figure: `bode_efabc.png` (EFABC at the valve command, three depths).", ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=str(OUT_DIR))
    args = ap.parse_args(argv)
    prov = provenance("experiments/margins_table.py")
    rows, efabc = [], {}
    for kind in KINDS:
        for depth in DEPTHS_M:
            r, lin = row(kind, depth)
            rows.append(r)
            if kind == "efabc":
                efabc[depth] = lin
            print(json.dumps({k: v for k, v in r.items() if "states" not in k}), flush=True)
    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "margins.json").write_text(
        json.dumps({"provenance": prov, "rows": rows}, indent=1, default=str) + "\n"
    )
    (out / "margins.md").write_text(markdown(rows, prov))
    fig = plotting.figure((8.0, 6.5))
    ax = plots.bode_axes(fig)
    for depth, lin in efabc.items():
        plots.draw_bode(lin, ax, label=f"{depth:g} m", breaks=("valve_command",))
    fig.suptitle(
        "EFABC (tuning/results/tuned_efabc.yaml): loop transfer L at the valve command, "
        "linearised at rest, F0 = 0",
        fontsize=9,
    )
    plotting.save(fig, out / "bode_efabc.png", dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The linear margins against the nonlinear loop: where does the simulation go unstable?

    python experiments/margins_nonlinear.py [--kinds pi eabc efabc] [--depths-m 0 4500 11000]

For each shipped gain file (``tuning/results/tuned_{pi,eabc,efabc}.yaml``) at each depth,
ideal sensors, the rig at rest at F = 0:

* **gain**: the linear prediction is the valve-command break's exact gain margin (the
  spectral radius of the loop closed with k L, ``margins.exact_gain_margins``) for the
  edge mean and each one-sided edge; python-control's from the Bode crossing beside it.
  Measured: the factor on the true valve's spool gain k_i (the controller keeps its
  nominal model) at which ``simulate_closed_loop`` goes unstable under a 10 N step
  (``hydrajax.analysis.nonlinear``), bisected to 0.2 %.
* **delay**: predicted by python-control's phase margin over gain crossover (e^{-j w d} on
  L) and by the sampled loop with the delay inside the period map
  (``margins.sampled_delay_margin``); measured: the ``SimConfig.command_delay_s`` at which
  the simulation goes unstable, to one substep (0.25 ms), searched from the sampled
  prediction.

Writes ``nonlinear_checks.md`` and ``nonlinear_checks.json`` under
``experiments/results/margins``.  About 20-40 minutes on 2 shared cores (each delay is
its own compiled program).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)  # the study's numbers are float64

from margins_common import DEPTHS_M, GAINS, KINDS, OUT_DIR, provenance, provenance_line  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax.analysis import loop, margins, nonlinear  # noqa: E402
from hydrajax.physics.plant import plant_params_at_depth  # noqa: E402
from hydrajax.simulate import SimConfig  # noqa: E402

GAIN_TOL = 0.10  # the acceptance bound: linear gain margin within 10 % of the measured


def row(kind: str, depth_m: float) -> dict:
    """Predictions and measurements for one gain file at one depth."""
    ctrl = gains_io.load_gains(GAINS[kind]).params
    plant = plant_params_at_depth(depth_m)
    config = SimConfig()
    h = config.ts_s / config.n_substeps
    t0 = time.perf_counter()
    lin = {
        e: loop.linearise_loop(plant, ctrl, 0.0, config, e) for e in ("mean", "supply", "return")
    }
    gm_exact = {e: margins.exact_gain_margins(v.loops["valve_command"])[1] for e, v in lin.items()}
    bm = margins.break_margins(lin["mean"].loops["valve_command"])
    dm_sampled = margins.sampled_delay_margin(plant, ctrl, 0.0, config, "mean")
    gm_pred = gm_exact["mean"]
    bracket = (0.8 * gm_pred, 1.25 * gm_pred) if math.isfinite(gm_pred) else (1.0, 4.0)
    try:
        gain = nonlinear.gain_instability(plant, ctrl, config, bracket)
    except ValueError:
        gain = nonlinear.gain_instability(plant, ctrl, config, (1.0, bracket[1]))
    delay = nonlinear.delay_instability(plant, ctrl, config, guess_s=dm_sampled)
    gm_meas = gain.mid
    dm_meas = delay.mid if math.isfinite(delay.unstable) else math.inf
    if math.isfinite(dm_sampled) and math.isfinite(delay.unstable):
        # Distance of the prediction from the measured bracket, in substeps (0: inside).
        off = max(delay.stable - dm_sampled, dm_sampled - delay.unstable, 0.0) / h
    else:
        off = (
            0.0 if not math.isfinite(dm_sampled) and not math.isfinite(delay.unstable) else math.inf
        )
    extra = {}
    if ctrl.kind != "pi":
        # The linear loop freezes the adaptation; the same check with it frozen in the
        # simulation too separates the adaptation's share of a difference from the kink's.
        frozen = dataclasses.replace(ctrl, adapt=False)
        extra["gain_margin_measured_adapt_off"] = list(
            nonlinear.gain_instability(plant, frozen, config, bracket)
        )
        if off > 1.0:
            extra["delay_margin_measured_adapt_off_s"] = list(
                nonlinear.delay_instability(plant, frozen, config, guess_s=dm_sampled)
            )
    return {
        **extra,
        "controller": kind,
        "depth_m": depth_m,
        "gain_margin_pred_mean": gm_pred,
        "gain_margin_pred_supply": gm_exact["supply"],
        "gain_margin_pred_return": gm_exact["return"],
        "gain_margin_python_control": bm.gain_margin,
        "gain_margin_measured": [gain.stable, gain.unstable],
        "gain_margin_error": gm_pred / gm_meas - 1.0,
        "gain_within_10pct": abs(gm_pred / gm_meas - 1.0) <= GAIN_TOL,
        "delay_margin_pm_over_wc_s": bm.delay_margin_s,
        "delay_margin_sampled_s": dm_sampled,
        "delay_margin_measured_s": [delay.stable, delay.unstable],
        "delay_measured_mid_s": dm_meas,
        "delay_pred_outside_bracket_substeps": off,
        "delay_within_one_substep": off <= 1.0,
        "wall_s": time.perf_counter() - t0,
    }


def _f(x: float, fmt: str = ".3f") -> str:
    return "inf" if x == math.inf else format(x, fmt)


def _ms(x: float) -> str:
    return "> 40" if x == math.inf else f"{1e3 * x:.2f}"


def markdown(rows: list[dict], prov: dict) -> str:
    lines = [
        "# The linear margins against the nonlinear loop",
        "",
        provenance_line(prov),
        "",
        "Ideal sensors, the rig at rest at F = 0, the valve-command break.  Gain: the "
        "predicted factor on the loop at which the sampled linear loop goes unstable (edge "
        "mean; supply / return: the one-sided spool edges) against the factor on the true "
        "valve's spool gain at which `simulate_closed_loop` goes unstable under a 10 N step "
        "(bracket: stable / unstable).  Delay: python-control's phase margin over gain "
        "crossover, the sampled loop with the delay inside the period map, and the "
        "`command_delay_s` at which the simulation goes unstable (stable / unstable, one "
        "substep = 0.25 ms apart; > 40: stable at the 40 ms limit).",
        "",
        "| controller | depth (m) | GM linear, mean (supply / return) | GM python-control | "
        "GM nonlinear | GM error | GM nonlinear, adaptation off | delay PM/w_c (ms) | "
        "delay sampled (ms) | delay nonlinear (ms) | delay nonlinear, adaptation off (ms) | "
        "within bounds |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        g0, g1 = r["gain_margin_measured"]
        d0, d1 = r["delay_margin_measured_s"]
        ok = "yes" if r["gain_within_10pct"] and r["delay_within_one_substep"] else "no"
        ga = r.get("gain_margin_measured_adapt_off")
        ga = "-" if ga is None else f"{_f(ga[0])} / {_f(ga[1])}"
        da = r.get("delay_margin_measured_adapt_off_s")
        da = "-" if da is None else f"{_ms(da[0])} / {_ms(da[1])}"
        lines.append(
            f"| {r['controller'].upper()} | {r['depth_m']:g} | {_f(r['gain_margin_pred_mean'])} "
            f"({_f(r['gain_margin_pred_supply'])} / {_f(r['gain_margin_pred_return'])}) | "
            f"{_f(r['gain_margin_python_control'])} | {_f(g0)} / {_f(g1)} | "
            f"{100 * r['gain_margin_error']:+.1f} % | {ga} | "
            f"{_ms(r['delay_margin_pm_over_wc_s'])} | {_ms(r['delay_margin_sampled_s'])} | "
            f"{_ms(d0)} / {_ms(d1)} | {da} | {ok} |"
        )
    lines += [
        "",
        "Bounds: the linear gain margin within 10 % of the measured one; the sampled delay "
        "margin within one substep of the measured bracket.",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", nargs="+", default=list(KINDS), choices=KINDS)
    ap.add_argument("--depths-m", nargs="+", type=float, default=list(DEPTHS_M))
    ap.add_argument("--out-dir", default=str(OUT_DIR))
    args = ap.parse_args(argv)
    prov = provenance("experiments/margins_nonlinear.py")
    rows = []
    for kind in args.kinds:
        for depth in args.depths_m:
            rows.append(row(kind, depth))
            print(json.dumps(rows[-1]), flush=True)
    import pathlib

    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "nonlinear_checks.json").write_text(
        json.dumps({"provenance": prov, "rows": rows}, indent=1, default=str) + "\n"
    )
    (out / "nonlinear_checks.md").write_text(markdown(rows, prov))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``hydrajax calibrate``: fit rig-file parameters to logged runs.

    hydrajax calibrate --rig R --depth-m Z --log L1.csv [--log L2.csv ...]
                       --fit NAME[,NAME...] --out R_fit.yaml [--json] [--plot F.png]

NAME is a rig file's dotted key (``fluid.beta_e_scale``, ``valve.k_q``,
``cylinder.f_coulomb_n``, ...; ``hydrajax.studies.calibrate.FITTABLE``).  The open-loop
simulation driven by each log's command is fitted to its x_p, P_1s, P_2s (and force) by
Levenberg-Marquardt through the simulator; ``R_fit.yaml`` is a complete rig file with the
fitted values in place and a ``calibration:`` record (the logs' hashes, the fitted keys,
start / fitted / standard error, the correlation, cost before / after).  Standard errors
come from the Gauss-Newton covariance.  A key the logs cannot pin down (zero sensitivity,
or a standard error over half its value) is named on stderr, keeps its start value and is
marked in the record, and the command exits 1 (the file is still written); a pair with
|correlation| > 0.95 gets a warning line (the logs fix mainly their combination).
Bad input exits 2 with one line naming the key, the file or the row.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

import numpy as np

from hydrajax.cli import common as _cli


def add_calibrate_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``calibrate`` subcommand to ``sub``."""
    p = sub.add_parser(
        "calibrate",
        parents=parents,
        help="fit rig-file parameters to logged runs (writes a fitted rig file)",
        description="Fit rig-file parameters to logged runs by least squares through the "
        "simulator; writes the fitted rig file with standard errors and correlations.",
    )
    p.add_argument("--rig", required=True, metavar="FILE", help="rig file to start from")
    p.add_argument(
        "--depth-m",
        type=_cli.finite_number("m"),
        default=0.0,
        metavar="Z",
        help="working depth of the logs, m (default 0)",
    )
    p.add_argument(
        "--log",
        action="append",
        required=True,
        metavar="FILE.csv",
        help="a log (t_s,u_ma,x_p_m,p1s_pa,p2s_pa[,force_n]); repeat for several experiments",
    )
    p.add_argument(
        "--fit",
        required=True,
        metavar="NAME[,NAME...]",
        help="rig-file keys to fit, comma separated (e.g. fluid.beta_e_scale,valve.k_q)",
    )
    p.add_argument("--out", required=True, metavar="FILE.yaml", help="fitted rig file to write")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="logged vs simulated, before and after")
    p.add_argument(
        "--max-steps",
        type=_cli.positive_int,
        default=50,
        metavar="N",
        help="Levenberg-Marquardt steps per solve (default 50)",
    )
    p.add_argument(
        "--substeps",
        type=_cli.positive_int,
        metavar="N",
        help="RK4 substeps per sampling period of the fit (default 40, the plant's)",
    )
    p.add_argument(
        "--allow-extrapolation", action="store_true", help="allow depths beyond 11,000 m"
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(handler=run_calibrate)


def _record(result: dict[str, Any]) -> dict[str, Any]:
    """The fitted rig file's ``calibration:`` record (plain data)."""
    from hydrajax.schema import finite_or_none

    names = list(result["names"])
    corr = result["correlation"]
    return {
        "source": "hydrajax calibrate",
        "depth_m": result["depth_m"],
        "logs": [
            {"file": src, "hash": h}
            for src, h in zip(result["log_sources"], result["log_hashes"], strict=True)
        ],
        "fitted": {
            n: {
                "start": result["start"][n],
                "value": result["fitted"][n],
                "standard_error": finite_or_none(result["standard_error"][n]),
                "identifiable": bool(result["identifiable"][n]),
            }
            for n in names
        },
        "correlation": [[finite_or_none(x) for x in row] for row in np.asarray(corr)],
        "cost_before": result["cost_before"],
        "cost_after": result["cost_after"],
        "residual_rms": result["residual_rms"],
        "problems": list(result["problems"]),
        "warnings": list(result["warnings"]),
    }


def plot_fit(path: str, result: dict[str, Any], ts_s: float) -> None:
    """Logged vs simulated (before, after) per experiment and channel."""
    from hydrajax import plotting
    from hydrajax.studies.calibrate import CHANNELS

    scale = {"x_p_m": (1e6, "x_p [um]"), "p1s_pa": (1e-6, "P_1s [MPa]")}
    scale |= {"p2s_pa": (1e-6, "P_2s [MPa]"), "force_n": (1e-3, "F [kN]")}
    has = result["has"]
    chans = [c for c in range(len(CHANNELS)) if has[:, c].any()]
    n_exp = has.shape[0]
    fig = plotting.figure((4.2 * n_exp, 2.0 * len(chans) + 0.6))
    axes = np.atleast_2d(fig.subplots(len(chans), n_exp, squeeze=False))
    for e in range(n_exp):
        k = int(result["mask"][e].sum())
        t = np.arange(k) * ts_s
        for row, c in enumerate(chans):
            ax = axes[row, e]
            f, label = scale[CHANNELS[c]]
            if has[e, c]:
                ax.plot(t, result["measured"][e, c, :k] * f, color="0.6", lw=0.8, label="log")
                ax.plot(t, result["simulated_before"][e, c, :k] * f, "C1--", lw=0.9, label="start")
                ax.plot(t, result["simulated_after"][e, c, :k] * f, "C0", lw=0.9, label="fitted")
            ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"experiment {e + 1}", fontsize=9)
            if row == len(chans) - 1:
                ax.set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    plotting.save(fig, path)


def run_calibrate(args: argparse.Namespace) -> int:
    """Handler of ``hydrajax calibrate``: validate everything, fit, write, report."""
    from hydrajax import logs as logs_mod
    from hydrajax import rig as rig_mod
    from hydrajax.cli.rig import load_rig_argument
    from hydrajax.studies import calibrate as cal

    rig = load_rig_argument(args.rig)
    depth = _cli.checked_depth_m(args.depth_m, args.allow_extrapolation)
    names = [n.strip() for n in args.fit.split(",") if n.strip()]
    try:
        names = list(cal.check_names(names))
    except cal.CalibrationError as exc:
        raise _cli.UsageError(f"argument --fit: {exc}") from None
    out = _cli.checked_output_path(args.out, "--out", ".yaml")
    plot = _cli.checked_plot_path(args.plot)
    logs = []
    for path in args.log:
        try:
            logs.append(logs_mod.read_log(path, float(rig.ts_s), float(rig.valve.u_max_ma)))
        except logs_mod.LogError as exc:
            raise _cli.UsageError(f"argument --log: {exc}") from None
    progress = None if args.quiet else (lambda text: print(f"{_cli.PROG} {text}", file=sys.stderr))
    try:
        result = cal.calibrate(
            rig,
            depth,
            logs,
            names,
            max_steps=args.max_steps,
            n_substeps=args.substeps,
            progress=progress,
        )
    except cal.CalibrationError as exc:
        raise _cli.UsageError(f"argument --fit: {exc}") from None
    record = _record(result)
    fitted = dataclasses.replace(result["rig"], calibration=record)
    header = (
        f"Calibrated by hydrajax calibrate from {len(logs)} log(s) at {depth:g} m: "
        f"{', '.join(names)}.\nStart: {args.rig}.  The calibration: record holds the logs' "
        "hashes, standard errors, correlations and cost before / after."
    )
    rig_mod.save_rig(out, fitted, header)
    if plot:
        plot_fit(plot, result, float(rig.ts_s))
    for line in result["problems"] + result["warnings"]:
        print(f"{_cli.PROG}: warning: {line}", file=sys.stderr)
    if args.json:
        doc = {k: v for k, v in record.items() if k != "source"}
        doc |= {"out": out, "plot": plot, "wall_s": result["wall_s"], "steps": result["steps"]}
        doc["names"] = names
        print(_cli.to_json(doc))
    else:
        print(f"{'key':<30s} {'start':>12s} {'fitted':>12s} {'+- s.e.':>11s}")
        for n in names:
            se = result["standard_error"][n]
            flag = "" if result["identifiable"][n] else "  not identifiable"
            print(
                f"{n:<30s} {result['start'][n]:12.5g} {result['fitted'][n]:12.5g} {se:11.3g}{flag}"
            )
        print(
            f"cost {result['cost_before']:.4g} -> {result['cost_after']:.4g}; "
            f"{result['steps']} LM steps, {result['wall_s']:.1f} s; wrote {out}"
        )
    return _cli.EXIT_OK if not result["problems"] else _cli.EXIT_FAILURE

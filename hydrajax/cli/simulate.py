"""``hydrajax simulate``: one closed-loop run at one depth, metrics as text or JSON, a plot.

Registered by ``hydrajax.cli.build_parser``; shares its one-line error contract.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import jax.numpy as jnp
import numpy as np

from hydrajax import faults as faults_mod
from hydrajax import gains_io, metrics, plotting
from hydrajax.cli import common as _cli
from hydrajax.closed_loop import Trajectory, divergence_time_s, simulate_closed_loop
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import AMPLITUDE_N, REFERENCES, make_reference

MAX_DURATION_S = 600.0  # 60,000 samples; beyond that a single run is not what users want


def add_simulate_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``simulate`` subcommand to ``sub`` (an argparse subparsers action)."""
    p = sub.add_parser("simulate", parents=parents, help="closed-loop run at one depth")
    p.add_argument("--controller", choices=CONTROLLER_KINDS, help="pi, eabc or efabc")
    p.add_argument(
        "--depth-m",
        type=_cli.finite_number("m"),
        required=True,
        metavar="Z",
        help="working depth, m (0 to 11,000)",
    )
    p.add_argument("--allow-extrapolation", action="store_true", help="allow depth > 11,000 m")
    p.add_argument("--reference", choices=REFERENCES, required=True, help="square or sine")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--gains", metavar="FILE", help="gains YAML (schema hydrajax.gains/v1)")
    group.add_argument(
        "--preset", choices=gains_io.PRESETS, help="shipped gain set (default: baseline)"
    )
    p.add_argument(
        "--duration-s",
        type=_cli.positive_number("s"),
        default=20.0,
        metavar="T",
        help="horizon, s (default 20)",
    )
    p.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="SPEC",
        help="inject a fault (repeatable): "
        + "; ".join(faults_mod.FAULT_SYNTAX.values())
        + f"; CHANNEL is one of {', '.join(faults_mod.CHANNELS)}",
    )
    p.add_argument("--plot", metavar="FILE.png", help="write force tracking / error / command")
    p.add_argument("--json", action="store_true", help="print SI metrics as JSON")
    p.set_defaults(handler=run_simulate)


def _controller(args: argparse.Namespace) -> ControllerParams:
    """Gains from --gains, else the preset for --controller (errors become usage errors)."""
    if args.gains is not None:
        try:
            loaded = gains_io.load_gains(args.gains).params
        except gains_io.GainsFileError as exc:
            raise _cli.UsageError(f"argument --gains: {exc}") from exc
        if args.controller is not None and args.controller != loaded.kind:
            raise _cli.UsageError(
                f"argument --controller: {args.controller!r} but {args.gains} holds "
                f"{loaded.kind!r} gains"
            )
        return loaded
    if args.controller is None:
        raise _cli.UsageError("argument --controller is required unless --gains is given")
    return gains_io.load_preset(args.preset or "baseline", args.controller)


def _metrics_dict(tr: Trajectory, force: str, reference: str) -> dict[str, float | None]:
    """Table 3 (square) or Table 4 (sine) indices; inf (never settled) becomes null in JSON.

    A diverged run has no indices: every one is null (the report's ``diverged`` says why),
    never the small number an exploded-and-clipped trajectory could give.
    """
    m = metrics.indices(tr, reference, force=force)
    values = {k: float(m[k]) for k in metrics.INDEX_NAMES[reference]}
    return {k: (v if math.isfinite(v) else None) for k, v in values.items()}


def _text(report: dict[str, Any]) -> str:
    """Human-readable summary (SI, N and s; % where the paper uses %)."""
    lines = [
        f"{report['controller'].upper()} at {report['depth_m']:g} m, {report['reference']} "
        f"reference, {report['duration_s']:g} s ({report['gains_source']})",
        f"{'metric':<12}{'true force':>14}{'estimated':>14}",
    ]
    for key, value in report["metrics"].items():
        est = report["metrics_estimated"][key]
        fmt = lambda v: "never" if v is None else f"{v:.4g}"  # noqa: E731
        lines.append(f"{key:<12}{fmt(value):>14}{fmt(est):>14}")
    lines.append(f"finite: {report['finite']}, saturated samples: {report['saturated_samples']}")
    if report["diverged"]:
        lines.append(f"DIVERGED at t = {report['diverged_at_s']:g} s: the indices are undefined")
    if report["faults"]:
        lines.append(
            f"faults: {', '.join(report['faults'])}; readings held (non-finite): "
            f"{report['measurement_held_samples']} samples"
        )
    return "\n".join(lines)


def _plot(tr: Trajectory, report: dict[str, Any], path: str) -> None:
    t = np.asarray(tr.t_s)
    fig = plotting.figure((7.5, 6.5), layout="tight")
    axes = fig.subplots(3, 1, sharex=True)
    axes[0].plot(t, np.asarray(tr.force_ref_n) / 1e3, "k--", lw=1, label="reference")
    axes[0].plot(t, np.asarray(tr.force_n) / 1e3, lw=1.2, label="true force (load cell)")
    axes[0].plot(t, np.asarray(tr.force_pipeline_n) / 1e3, lw=0.8, label="pipeline-model force")
    axes[0].set_ylabel("force (kN)")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(t, np.asarray(tr.force_n - tr.force_ref_n), lw=1)
    axes[1].set_ylabel("error F - r (N)")
    axes[2].plot(t, np.asarray(tr.u_ma), lw=1)
    axes[2].set_ylabel("command u (mA)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"{report['controller'].upper()}, {report['depth_m']:g} m, {report['reference']} "
        f"({report['gains_source']})",
        fontsize=10,
    )
    plotting.save(fig, path, dpi=120)


def run_simulate(args: argparse.Namespace) -> int:
    """``hydrajax simulate``: validate, run one closed loop, report."""
    depth = _cli.checked_depth_m(args.depth_m, args.allow_extrapolation)
    _cli.warn_if_extrapolated(depth)
    plot_path = _cli.checked_plot_path(args.plot)
    if args.duration_s > MAX_DURATION_S:
        raise _cli.UsageError(
            f"argument --duration-s: {args.duration_s:g} s exceeds {MAX_DURATION_S:g} s"
        )
    scenario = None
    for spec in args.fault:
        try:
            scenario = faults_mod.parse_fault(spec, scenario)
        except faults_mod.FaultSpecError as exc:
            raise _cli.UsageError(f"argument {exc}") from exc
    ctrl = _controller(args)
    reference = make_reference(args.reference, args.duration_s)
    if args.reference == "square" and args.duration_s < 10.0:
        print(
            f"{_cli.PROG}: warning: the square metrics use the first rising phase [0, 10 s); "
            "it is cut short",
            file=sys.stderr,
        )
    tr = simulate_closed_loop(
        plant_params_at_depth(jnp.asarray(depth)), ctrl, reference, faults=scenario
    )
    t_div = float(divergence_time_s(tr))
    report = {
        "controller": ctrl.kind,
        "depth_m": depth,
        "reference": args.reference,
        "amplitude_n": AMPLITUDE_N,
        "duration_s": args.duration_s,
        "gains_source": args.gains or f"preset {args.preset or 'baseline'}",
        "metrics": _metrics_dict(tr, "force_n", args.reference),
        "metrics_estimated": _metrics_dict(tr, "force_pipeline_n", args.reference),
        "finite": bool(np.all(np.asarray(tr.finite))),
        "saturated_samples": int(np.sum(np.asarray(tr.saturated))),
        "diverged": math.isfinite(t_div),
        "diverged_at_s": t_div if math.isfinite(t_div) else None,
        "faults": list(args.fault),
        "measurement_held_samples": int(np.sum(np.asarray(tr.measurement_held))),
    }
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(_text(report))
    if plot_path is not None:
        _plot(tr, report, plot_path)
        if not args.json:
            print(f"plot written to {plot_path}")
    return _cli.EXIT_OK

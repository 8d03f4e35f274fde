"""``hydrajax simulate``: one closed-loop run at one depth, metrics as text or JSON, a plot.

Registered by ``hydrajax.cli.build_parser``; shares its one-line error contract.  The run
itself is :func:`hydrajax.api.run`, so the Python API gives the same numbers.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from hydrajax import faults as faults_mod
from hydrajax import health as health_mod
from hydrajax import metrics
from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument
from hydrajax.control.controller import CONTROLLER_KINDS
from hydrajax.gains_io import PRESETS
from hydrajax.references import REFERENCES
from hydrajax.schema import finite_or_none

MAX_DURATION_S = 600.0  # 60,000 samples; beyond that a single run is not what users want
JUMP = health_mod.JUMP_FRACTION  # a reference step larger than this x A is an edge


def _epilog() -> str:
    """The indices and health criteria, one line each (``simulate --help``)."""
    lines = [
        "indices (A = --amplitude-n, F = force, r = reference; the paper's Table 3/4 ones, "
        "then the whole-run ones that specs judge):"
    ]
    lines += [f"  {k:<21} {v}" for k, v in metrics.DEFINITIONS.items()]
    lines.append("health (healthy = none of these; a warning on stderr otherwise):")
    lines += [f"  {k:<16} {v}" for k, v in health_mod.DEFINITIONS.items()]
    return "\n".join(lines)


def add_simulate_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``simulate`` subcommand to ``sub`` (an argparse subparsers action)."""
    p = sub.add_parser(
        "simulate",
        parents=parents,
        help="closed-loop run at one depth",
        description="One closed-loop run at one depth: the paper's indices and the whole-run "
        "indices (every edge, both directions) on the true and the estimated force, a health "
        "verdict, optionally a plot and a rig-log CSV.",
        epilog=_epilog(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--controller", choices=CONTROLLER_KINDS, help="pi, eabc or efabc")
    p.add_argument(
        "--depth-m",
        type=_cli.finite_number("m"),
        required=True,
        metavar="Z",
        help="working depth, m (0 to 11,000)",
    )
    p.add_argument("--allow-extrapolation", action="store_true", help="allow depth > 11,000 m")
    add_rig_argument(p)
    p.add_argument(
        "--reference",
        choices=REFERENCES,
        required=True,
        help="square or sine (the paper's), or staircase (2, 4 and 8 kN edges at A = 4 kN, "
        "both directions)",
    )
    _cli.add_reference_arguments(p)
    group = p.add_mutually_exclusive_group()
    group.add_argument("--gains", metavar="FILE", help="gains YAML (schema hydrajax.gains/v1)")
    group.add_argument("--preset", choices=PRESETS, help="shipped gain set (default: baseline)")
    p.add_argument(
        "--duration-s",
        type=_cli.positive_number("s"),
        default=20.0,
        metavar="T",
        help="horizon, s (default 20; at least 0.02: two samples)",
    )
    _cli.add_sensor_arguments(p)
    p.add_argument(
        "--command-delay-ms",
        type=_cli.nonnegative_number("ms"),
        default=0.0,
        metavar="D",
        help="computation delay, ms: the command computed at t_k acts from t_k + D, the "
        "previous one holding until then (default 0; at most 4 sampling periods; not with "
        "--fault)",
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
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        help="write force and error, pressures, command / spool, position, with the indices",
    )
    p.add_argument(
        "--log-out",
        metavar="FILE.csv",
        help="write the run as a rig log: t_s,u_ma,x_p_m,p1s_pa,p2s_pa,force_n (the sensed "
        "x_p, P_1s, P_2s with their noise, the applied command, the true force)",
    )
    p.add_argument("--json", action="store_true", help="print SI metrics as JSON")
    p.set_defaults(handler=run_simulate)


def _indices(values: dict[str, Any]) -> dict[str, Any]:
    """inf (never settled, or diverged: the report's ``diverged`` says which) -> null."""
    return {k: finite_or_none(v) for k, v in values.items()}


def _text(report: dict[str, Any]) -> str:
    """Human-readable summary (SI, N and s; % where the paper uses %)."""
    lines = [
        f"{report['controller'].upper()} at {report['depth_m']:g} m, {report['reference']} "
        f"reference (A {report['amplitude_n']:g} N, f {report['frequency_hz']:g} Hz), "
        f"{report['duration_s']:g} s ({report['gains_source']})",
        f"{'metric':<21}{'true force':>14}{'estimated':>14}",
    ]
    for key, value in report["metrics"].items():
        est = report["metrics_estimated"][key]

        def fmt(v):
            if v is None:
                return "never"
            return str(v) if isinstance(v, bool | int) else f"{v:.4g}"

        lines.append(f"{key:<21}{fmt(value):>14}{fmt(est):>14}")
    lines.append(f"finite: {report['finite']}, saturated samples: {report['saturated_samples']}")
    if any(report["sensors"].values()):
        noise = ", ".join(f"{k} {v:g}" for k, v in report["sensors"].items() if v)
        lines.append(f"sensors: {noise} (seed {report['seed']})")
    if report.get("command_delay_s"):
        lines.append(f"computation delay: {1e3 * report['command_delay_s']:g} ms")
    if report["diverged"]:
        lines.append(f"DIVERGED at t = {report['diverged_at_s']:g} s: the indices are undefined")
    if report["faults"]:
        lines.append(
            f"faults: {', '.join(report['faults'])}; readings held (non-finite): "
            f"{report['measurement_held_samples']} samples"
        )
    h = report["health"]
    window = f"window [{h['window_start_s']:.2f}, {h['window_end_s']:.2f}) s"
    if not h["window_settled"]:
        window += ", in the start transient: divergence and saturation only"
    verdict = (
        "healthy" if report["healthy"] else "UNHEALTHY: " + "; ".join(report["health_reasons"])
    )
    lines.append(f"health: {verdict} ({window})")
    return "\n".join(lines)


def settled_mask(t, r, amplitude_n: float):
    """Samples at least ``health.GRACE_S`` after the start and after every reference jump.

    The error there is what tracking looks like; before, it is the step response.
    """
    import numpy as np

    jumps = np.concatenate([[0], 1 + np.flatnonzero(np.abs(np.diff(r)) > JUMP * amplitude_n)])
    latest = jumps[np.searchsorted(jumps, np.arange(t.size), side="right") - 1]
    return t - t[latest] >= health_mod.GRACE_S - 1e-9


def error_limits(err, mask, pad: float = 0.25) -> tuple[float, float]:
    """y-limits of the error axis: 0.5-99.5th percentile of the settled samples, padded.

    A start-up transient or a square edge (thousands of N for 0.5 s) would otherwise
    squash the settled error (a few N) into a line.  All samples when few are settled.
    """
    import numpy as np

    x = err[mask & np.isfinite(err)] if np.count_nonzero(mask) >= 10 else err[np.isfinite(err)]
    if x.size == 0:
        return -1.0, 1.0
    lo, hi = np.percentile(x, [0.5, 99.5])
    lo, hi = min(lo, 0.0), max(hi, 0.0)
    span = max(hi - lo, 1e-6)
    return float(lo - pad * span), float(hi + pad * span)


def _indices_text(report: dict[str, Any]) -> list[str]:
    """Lines for the figure: the indices, then the verdict and one line per reason."""
    units = {"t_s_s": "s", "e_s_pct": "%", "delta_pct": "%", "M_e_n": "N", "mu_n": "N"}
    units.update(sigma_n="N", overshoot_pct="%", settling_s="s")
    parts = []
    for key, value in report["metrics"].items():
        if key not in units and key != "never_settled":
            continue  # where the worst edge was: the JSON has it
        if key == "never_settled":
            shown = str(value)
        else:
            shown = "never" if value is None else f"{value:.4g} {units[key]}"
        parts.append(f"{key} = {shown}")
    lines = ["true force: " + ",  ".join(parts)]
    if report["healthy"]:
        return [*lines, "health: healthy"]
    return [*lines, "health: UNHEALTHY", *report["health_reasons"]]


def _plot(tr: Any, report: dict[str, Any], path: str) -> None:
    """Six panels an engineer reads: force, error, port and chamber pressures, u and x_v, x_p."""
    import textwrap

    import numpy as np

    from hydrajax import plotting

    t = np.asarray(tr.t_s)
    arr = lambda x: np.asarray(x, dtype=float)  # noqa: E731
    fig = plotting.figure((9.0, 12.5), layout="constrained")
    ax_f, ax_e, ax_ps, ax_pc, ax_u, ax_x = fig.subplots(6, 1, sharex=True)
    ax_f.plot(t, arr(tr.force_ref_n) / 1e3, "k--", lw=1.0, label="reference r")
    ax_f.plot(t, arr(tr.force_n) / 1e3, color="tab:blue", lw=1.2, label="true F (load cell)")
    ax_f.plot(
        t, arr(tr.force_pipeline_n) / 1e3, color="tab:orange", lw=0.8, ls=":", label="estimated F"
    )
    ax_f.set_ylabel("force (kN)")
    ax_f.legend(loc="upper right", fontsize=8, ncol=3)

    err = arr(tr.force_n) - arr(tr.force_ref_n)
    err_est = arr(tr.force_pipeline_n) - arr(tr.force_ref_n)
    ax_e.plot(t, err, color="tab:blue", lw=0.9, label="true F - r")
    ax_e.plot(t, err_est, color="tab:orange", lw=0.7, ls=":", label="estimated F - r")
    ax_e.axhline(0.0, color="k", lw=0.5)
    mask = settled_mask(t, arr(tr.force_ref_n), report["amplitude_n"])
    lo, hi = error_limits(err, mask)
    ax_e.set_ylim(lo, hi)
    title = f"tracking error (axis: samples >= {health_mod.GRACE_S:g} s after the start or an edge)"
    if np.any(np.isfinite(err) & ((err < lo) | (err > hi))):
        # The clipped transient, in full, in an inset.
        inset = ax_e.inset_axes([0.72, 0.40, 0.27, 0.52])
        inset.plot(t, err, color="tab:blue", lw=0.7)
        inset.text(0.03, 0.95, "full scale (N)", transform=inset.transAxes, fontsize=7, va="top")
        inset.tick_params(labelsize=6)
        inset.grid(alpha=0.3)
        title += f"; clipped: {np.nanmin(err):.4g} to {np.nanmax(err):.4g} N"
    ax_e.set_ylabel("error (N)")
    ax_e.set_title(title, fontsize=9)
    ax_e.legend(loc="upper left", fontsize=8, ncol=2)

    mpa = lambda x: arr(x) / 1e6  # noqa: E731
    ax_ps.plot(t, mpa(tr.p1s_pa), color="tab:red", lw=1.0, label="$P_{1s}$ true")
    ax_ps.plot(t, mpa(tr.p2s_pa), color="tab:purple", lw=1.0, label="$P_{2s}$ true")
    if any(report["sensors"].values()) or report["faults"]:
        ax_ps.plot(
            t, mpa(tr.p1s_meas_pa), color="tab:red", lw=0.5, alpha=0.5, label="$P_{1s}$ sensed"
        )
        ax_ps.plot(
            t, mpa(tr.p2s_meas_pa), color="tab:purple", lw=0.5, alpha=0.5, label="$P_{2s}$ sensed"
        )
    ax_ps.set_ylabel("valve ports (MPa)")
    ax_ps.legend(loc="best", fontsize=8, ncol=4)

    ax_pc.plot(t, mpa(tr.p1c_pa), color="tab:red", lw=1.0, label="$P_{1c}$ true")
    ax_pc.plot(t, mpa(tr.p1c_hat_pa), color="tab:red", lw=0.9, ls="--", label="$P_{1c}$ estimated")
    ax_pc.plot(t, mpa(tr.p2c_pa), color="tab:purple", lw=1.0, label="$P_{2c}$ true")
    ax_pc.plot(
        t, mpa(tr.p2c_hat_pa), color="tab:purple", lw=0.9, ls="--", label="$P_{2c}$ estimated"
    )
    ax_pc.set_ylabel("chambers (MPa)")
    ax_pc.legend(loc="best", fontsize=8, ncol=4)

    ax_u.plot(t, arr(tr.u_ma), color="tab:green", lw=0.9, label="command u (mA)")
    ax_u.set_ylabel("command u (mA)")
    ax_v = ax_u.twinx()
    ax_v.plot(t, arr(tr.x_v_m) * 1e6, color="tab:brown", lw=0.7, ls="--", label="spool $x_v$ (µm)")
    ax_v.set_ylabel("spool $x_v$ (µm)")
    handles = ax_u.get_legend_handles_labels()[0] + ax_v.get_legend_handles_labels()[0]
    ax_u.legend(handles, [h.get_label() for h in handles], loc="upper right", fontsize=8, ncol=2)

    ax_x.plot(t, arr(tr.x_p_m) * 1e6, color="tab:gray", lw=1.0, label="true")
    if any(report["sensors"].values()):
        ax_x.plot(t, arr(tr.x_p_meas_m) * 1e6, color="k", lw=0.4, alpha=0.5, label="sensed")
        ax_x.legend(loc="upper right", fontsize=8, ncol=2)
    ax_x.set_ylabel("piston $x_p$ (µm)")
    ax_x.set_xlabel("time t (s)")
    for ax in (ax_f, ax_e, ax_ps, ax_pc, ax_u, ax_x):
        ax.grid(alpha=0.3)
    title = (
        f"{report['controller'].upper()}, {report['depth_m']:g} m, {report['reference']} "
        f"A = {report['amplitude_n']:g} N, f = {report['frequency_hz']:g} Hz "
        f"({report['gains_source']})"
    )
    body = "\n".join(w for line in _indices_text(report) for w in textwrap.wrap(line, 130))
    fig.suptitle(f"{title}\n{body}", fontsize=9)
    plotting.save(fig, path, dpi=110)


def _scenario(specs: list[str]) -> Any:
    if not specs:
        return None
    scenario = None
    for spec in specs:
        try:
            scenario = faults_mod.parse_fault(spec, scenario)
        except faults_mod.FaultSpecError as exc:
            raise _cli.UsageError(f"argument {exc}") from exc
    return scenario


def run_simulate(args: argparse.Namespace) -> int:
    """``hydrajax simulate``: validate, run one closed loop, report."""
    import dataclasses

    import numpy as np

    from hydrajax import api, gains_io
    from hydrajax import rig as rig_mod
    from hydrajax.cli.rig import load_rig_argument, warn_if_gains_from_another_rig
    from hydrajax.simulate import SimConfig

    depth = _cli.checked_depth_m(args.depth_m, args.allow_extrapolation)
    _cli.warn_if_extrapolated(depth)
    rig = load_rig_argument(args.rig)
    ts_s = 0.01 if rig is None else rig.ts_s
    plot_path = _cli.checked_plot_path(args.plot)
    log_path = _cli.checked_output_path(args.log_out, "--log-out", ".csv")
    _cli.checked_reference(args)
    if args.duration_s > MAX_DURATION_S:
        raise _cli.UsageError(
            f"argument --duration-s: {args.duration_s:g} s exceeds {MAX_DURATION_S:g} s"
        )
    n_samples = int(round(args.duration_s / ts_s))
    if n_samples < api.MIN_SAMPLES:
        raise _cli.UsageError(
            f"argument --duration-s: {args.duration_s:g} s gives {n_samples} sample(s) at "
            f"Ts = {ts_s:g} s; a run needs at least {api.MIN_SAMPLES} "
            f"({api.MIN_SAMPLES * ts_s:g} s)"
        )
    scenario = _scenario(args.fault)
    delay_s = args.command_delay_ms * 1e-3
    if delay_s > 0.0 and scenario is not None:
        raise _cli.UsageError(
            "argument --command-delay-ms: not with --fault (faults run undelayed)"
        )
    try:
        config = SimConfig(ts_s=ts_s, command_delay_s=delay_s)
    except ValueError as exc:
        raise _cli.UsageError(f"argument --command-delay-ms: {exc}") from exc
    if scenario is not None:
        last = (n_samples - 1) * ts_s
        for name, onset in faults_mod.fault_onsets_s(scenario):
            if onset > last + 1e-9:
                raise _cli.UsageError(
                    f"argument --fault: {name} starts at {onset:g} s, after the last sample "
                    f"({last:g} s) of the {args.duration_s:g} s run: it would never act"
                )
    if args.gains is None and args.controller is None:
        raise _cli.UsageError("argument --controller is required unless --gains is given")
    try:
        ctrl = api.controller_params(
            None if args.gains else args.controller, args.gains, args.preset
        )
    except gains_io.GainsFileError as exc:
        raise _cli.UsageError(f"argument --gains: {exc}") from exc
    warn_if_gains_from_another_rig(args.gains, rig)
    if args.controller is not None and args.controller != ctrl.kind:
        raise _cli.UsageError(
            f"argument --controller: {args.controller!r} but {args.gains} holds {ctrl.kind!r} gains"
        )
    if args.reference == "square" and args.duration_s < 0.5 / args.frequency_hz:
        print(
            f"{_cli.PROG}: warning: the horizon ends before the square's falling edge at "
            f"{0.5 / args.frequency_hz:g} s: only the rising edge is judged, and Table 3's "
            "first rising phase is cut short",
            file=sys.stderr,
        )
    sensors = _cli.sensors_from_args(args)
    if rig is not None:
        sensors = rig.sensors_unless(sensors)
    result = api.run(
        controller=None,
        depth_m=None if rig is not None else depth,
        plant=None if rig is None else rig.plant_params(depth),
        reference=args.reference,
        gains=ctrl,
        sensors=sensors,
        seed=args.seed,
        amplitude_n=args.amplitude_n,
        frequency_hz=args.frequency_hz,
        duration_s=args.duration_s,
        faults=scenario,
        config=config,
        allow_extrapolation=args.allow_extrapolation,
    )
    tr = result.trajectory
    t_div = result.health.numbers["diverged_at_s"]
    names = metrics.names(args.reference)
    report = {
        "controller": ctrl.kind,
        "depth_m": depth,
        "reference": args.reference,
        "amplitude_n": args.amplitude_n,
        "frequency_hz": args.frequency_hz,
        "duration_s": args.duration_s,
        "gains_source": args.gains or f"preset {args.preset or 'baseline'}",
        "sensors": _cli.sensors_report(args)
        if rig is None or sensors is not rig.sensors
        else {k: float(v) for k, v in dataclasses.asdict(rig.sensors).items()},
        "rig": None if rig is None else {"file": args.rig, "hash": rig_mod.content_hash(rig)},
        "seed": args.seed,
        "command_delay_s": delay_s,
        "metrics": _indices(result.metrics),
        "metrics_estimated": _indices(result.metrics_estimated),
        "finite": bool(np.all(np.asarray(tr.finite))),
        "saturated_samples": int(np.sum(np.asarray(tr.saturated))),
        "diverged": math.isfinite(t_div),
        "diverged_at_s": t_div if math.isfinite(t_div) else None,
        "healthy": result.health.healthy,
        "health_reasons": list(result.health.reasons),
        "health": {k: finite_or_none(v) for k, v in result.health.numbers.items()},
        "faults": list(args.fault),
        "measurement_held_samples": int(np.sum(np.asarray(tr.measurement_held))),
        "definitions": {
            **{k: metrics.DEFINITIONS[k] for k in names},
            **{f"health.{k}": v for k, v in health_mod.DEFINITIONS.items()},
        },
    }
    if not result.health.healthy:
        print(
            f"{_cli.PROG}: warning: unhealthy run: {health_mod.reasons_text(result.health)}",
            file=sys.stderr,
        )
    print(_cli.to_json(report) if args.json else _text(report))
    if log_path is not None:
        from hydrajax import logs

        log = logs.log_from_trajectory(tr)
        logs.write_log(log_path, log)
        bad = int(np.sum(~np.isfinite(np.stack([log.x_p_m, log.p1s_pa, log.p2s_pa]))))
        if bad:
            print(
                f"{_cli.PROG}: warning: {log_path}: {bad} sensed values are NaN (sensor "
                "dropout); hydrajax.logs.read_log refuses such rows, as it would a rig's",
                file=sys.stderr,
            )
        if not args.json:
            print(f"log written to {log_path}")
    if plot_path is not None:
        _plot(tr, report, plot_path)
        if not args.json:
            print(f"plot written to {plot_path}")
    return _cli.EXIT_OK

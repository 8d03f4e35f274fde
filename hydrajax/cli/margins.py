"""``hydrajax margins``: stability margins of a gain file's linearised loop at one depth.

Registered by ``hydrajax.cli.build_parser``; shares its one-line error contract.  The loop
is ``hydrajax.analysis.loop.linearise_loop``, the margins ``hydrajax.analysis.margins``
(python-control, the optional extra ``hydrajax[analysis]``); without python-control only
``--npz`` (the linearised matrices) works, and the command says what to install.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument

EDGES = ("mean", "supply", "return")
MS = 1e-3


def add_margins_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``margins`` subcommand to ``sub`` (an argparse subparsers action)."""
    p = sub.add_parser(
        "margins",
        parents=parents,
        help="gain / phase / delay / disk margins of the linearised loop",
        description="Linearise the sampled closed loop of a gain file at one depth and "
        "force (jax.jacfwd of the plant period map and the controller step) and report, at "
        "the valve-command and the force-measurement breaks, the gain, phase, delay and "
        "disk margins and the peaks of |S| and |T|, with the closed-loop bandwidth "
        "(docs/margins.md).",
    )
    p.add_argument("--gains", metavar="FILE", required=True, help="gains YAML (hydrajax.gains/v1)")
    add_rig_argument(p)
    p.add_argument(
        "--depth-m",
        type=_cli.finite_number("m"),
        required=True,
        metavar="Z",
        help="working depth, m (0 to 11,000)",
    )
    p.add_argument("--allow-extrapolation", action="store_true", help="allow depth > 11,000 m")
    p.add_argument(
        "--force-n",
        type=_cli.finite_number("N"),
        default=0.0,
        metavar="F0",
        help="operating force, N: the rig at rest there, the reference F0 (default 0)",
    )
    p.add_argument(
        "--edge",
        choices=EDGES,
        default="mean",
        help="spool-edge linearisation at null: mean of the two sides (default; small "
        "symmetric motion), supply or return side",
    )
    p.add_argument(
        "--command-delay-ms",
        type=_cli.nonnegative_number("ms"),
        default=0.0,
        metavar="D",
        help="computation delay in the loop, ms (default 0; SimConfig.command_delay_s)",
    )
    p.add_argument(
        "--no-sampled-delay",
        action="store_true",
        help="skip the sampled delay margin (the delay inside the period map, ~20 linear "
        "models); the phase-margin / crossover estimate is always given",
    )
    p.add_argument("--plot", metavar="FILE.png", help="write Bode and Nyquist plots of L")
    p.add_argument(
        "--npz",
        metavar="FILE.npz",
        help="write the linearised loop: closed loop and both loop transfers as "
        "(A, B, C, D, dt) with signal names (needs no python-control)",
    )
    p.add_argument("--json", action="store_true", help="print the margins as JSON")
    p.set_defaults(handler=run_margins)


def _save_npz(path: str, lin: Any) -> None:
    import numpy as np

    arrays: dict[str, Any] = {}
    for name, sys_ in [("closed", lin.closed), *lin.loops.items()]:
        for part in ("a", "b", "c", "d"):
            arrays[f"{name}_{part}"] = getattr(sys_, part)
        arrays[f"{name}_inputs"] = np.asarray(sys_.inputs)
        arrays[f"{name}_outputs"] = np.asarray(sys_.outputs)
    arrays["dt_s"] = np.asarray(lin.closed.ts_s)
    arrays["force_n"] = np.asarray(lin.force_n)
    arrays["command_delay_s"] = np.asarray(lin.command_delay_s)
    arrays["edge"] = np.asarray(lin.edge)
    arrays["controller_states"] = np.asarray(lin.controller_states)
    arrays["dropped_states"] = np.asarray(lin.dropped_states)
    from hydrajax import files

    files.write_npz(path, arrays)


def _frozen(kind: str, dropped) -> list[str]:
    """What the linear loop holds at its operating value (PI has nothing to freeze)."""
    if kind == "pi":
        return []
    frozen = [s.split(" (")[0] for s in dropped if "adaptation frozen" in s]
    if kind == "efabc":
        frozen.append("fuzzy gains k1f, k2f (their rest values)")
    return frozen


def _fmt(x: float, scale: float = 1.0, digits: str = ".3g") -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return "inf" if math.isinf(x) else format(x / scale, digits)


def _text(report: dict[str, Any]) -> str:
    m = report["margins"]
    lines = [
        f"{report['controller'].upper()} at {report['depth_m']:g} m, F0 {report['force_n']:g} N, "
        f"edge {report['edge']}, delay {1e3 * report['command_delay_s']:g} ms "
        f"({report['gains']})",
        f"closed loop: spectral radius {m['spectral_radius']:.6f} "
        f"({'stable' if m['spectral_radius'] < 1 else 'UNSTABLE'}), bandwidth "
        f"{_fmt(m['bandwidth_hz'])} Hz (reference to force, -3 dB)",
        f"{'':<28}{'valve command':>16}{'force measurement':>20}",
    ]
    b = [m["breaks"]["valve_command"], m["breaks"]["force_measurement"]]
    rows = [
        ("gain margin (x)", "gain_margin", 1.0),
        ("  lower gain margin (x)", "gain_margin_lower", 1.0),
        ("  at (Hz)", "phase_crossover_rad_per_s", 2 * math.pi),
        ("phase margin (deg)", "phase_margin_deg", 1.0),
        ("  at (Hz)", "gain_crossover_rad_per_s", 2 * math.pi),
        ("delay margin PM/w_c (ms)", "delay_margin_s", MS),
        ("disk margin alpha", "disk_margin", 1.0),
        ("  disk gain margin (x)", "disk_gain_margin", 1.0),
        ("  disk phase margin (deg)", "disk_phase_margin_deg", 1.0),
        ("peak |S|", "peak_sensitivity", 1.0),
        ("peak |T|", "peak_complementary", 1.0),
    ]
    for label, key, scale in rows:
        shown = [_fmt(x[key], scale) for x in b]
        if key == "gain_margin_lower":
            shown = ["none" if x[key] == 0.0 else v for x, v in zip(b, shown, strict=True)]
        lines.append(f"{label:<28}{shown[0]:>16}{shown[1]:>20}")
    sampled = report.get("sampled_delay_margin_s")
    if sampled is not None or report.get("sampled_delay_skipped") is False:
        shown = "> 40" if sampled is None else f"{1e3 * sampled:.3g}"
        lines.append(
            f"{'delay margin, sampled (ms)':<28}{shown:>16}{'':>20}  (delay inside the period map)"
        )
    if report["frozen"]:
        lines.append(f"frozen at the operating point: {', '.join(report['frozen'])}")
    return "\n".join(lines)


def run_margins(args: argparse.Namespace) -> int:
    """``hydrajax margins``: validate, linearise, compute, report."""
    from hydrajax import api, gains_io
    from hydrajax.analysis import loop as loop_mod
    from hydrajax.analysis import margins as margins_mod
    from hydrajax.cli.rig import load_rig_argument, warn_if_gains_from_another_rig
    from hydrajax.physics.plant import plant_params_at_depth
    from hydrajax.schema import finite_or_none
    from hydrajax.simulate import MAX_COMMAND_DELAY_SAMPLES, SimConfig

    depth = _cli.checked_depth_m(args.depth_m, args.allow_extrapolation)
    _cli.warn_if_extrapolated(depth)
    plot_path = _cli.checked_plot_path(args.plot)
    npz_path = _cli.checked_output_path(args.npz, "--npz", ".npz")
    have_control = True
    try:
        margins_mod.require_control()
    except margins_mod.MissingControlError as exc:
        if npz_path is None:
            raise _cli.UsageError(str(exc)) from exc
        have_control = False
    rig = load_rig_argument(args.rig)
    ts_s = 0.01 if rig is None else rig.ts_s
    delay_s = args.command_delay_ms * MS
    limit_s = MAX_COMMAND_DELAY_SAMPLES * ts_s
    if delay_s > limit_s * (1.0 + 1e-12):
        raise _cli.UsageError(
            f"argument --command-delay-ms: {args.command_delay_ms:g} ms exceeds "
            f"{MAX_COMMAND_DELAY_SAMPLES} sampling periods ({1e3 * limit_s:g} ms)"
        )
    try:
        ctrl = api.controller_params(None, args.gains)
    except gains_io.GainsFileError as exc:
        raise _cli.UsageError(f"argument --gains: {exc}") from exc
    warn_if_gains_from_another_rig(args.gains, rig)
    plant = plant_params_at_depth(depth) if rig is None else rig.plant_params(depth)
    config = SimConfig(ts_s=ts_s, command_delay_s=delay_s)
    lin = loop_mod.linearise_loop(plant, ctrl, args.force_n, config, args.edge)
    if npz_path is not None:
        _save_npz(npz_path, lin)
    if not have_control:
        print(
            f"{_cli.PROG}: warning: wrote {npz_path}; the margins need python-control: "
            f"{margins_mod.INSTALL_HINT}",
            file=sys.stderr,
        )
        return _cli.EXIT_OK
    if loop_mod.spectral_radius(lin.closed) >= 1.0:
        raise _cli.UsageError(
            f"the linearised loop is unstable at {depth:g} m (spectral radius "
            f"{loop_mod.spectral_radius(lin.closed):.4f}): no margins to give"
        )
    m = margins_mod.loop_margins(lin)
    sampled = None
    if not args.no_sampled_delay:
        sampled = margins_mod.sampled_delay_margin(plant, ctrl, args.force_n, config, args.edge)
        if math.isfinite(sampled):
            sampled = max(sampled - delay_s, 0.0)  # the margin beyond the delay modelled

    def clean(d):
        return {k: clean(v) if isinstance(v, dict) else finite_or_none(v) for k, v in d.items()}

    report = {
        "controller": ctrl.kind,
        "gains": args.gains,
        "depth_m": depth,
        "force_n": args.force_n,
        "edge": args.edge,
        "command_delay_s": delay_s,
        "ts_s": ts_s,
        "rig": args.rig,
        "margins": clean(margins_mod.as_dict(m)),
        "sampled_delay_margin_s": None if sampled is None else finite_or_none(sampled),
        "sampled_delay_skipped": bool(args.no_sampled_delay),
        "controller_states": len(lin.controller_states),
        "frozen": _frozen(ctrl.kind, lin.dropped_states),
        "dropped_states": list(lin.dropped_states),
    }
    print(_cli.to_json(report) if args.json else _text(report))
    if plot_path is not None:
        from hydrajax.analysis import plots

        title = (
            f"{ctrl.kind.upper()} at {depth:g} m, F0 = {args.force_n:g} N, edge {args.edge}, "
            f"delay {args.command_delay_ms:g} ms ({args.gains})"
        )
        plots.margins_figure(lin, title, plot_path)
        if not args.json:
            print(f"plot written to {plot_path}")
    return _cli.EXIT_OK

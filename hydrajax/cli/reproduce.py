"""``hydrajax reproduce``: the paper's PI / EABC / EFABC comparison at three depths.

Runs every controller at 0 / 4500 / 11,000 m on the square and sine references (one batched
call per controller) and writes Table 3/4 analogues, a CSV and figures to ``--out``.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from hydrajax import gains_io
from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument, load_rig_argument, warn_if_gains_from_another_rig
from hydrajax.control.controller import CONTROLLER_KINDS
from hydrajax.simulate import SimConfig
from hydrajax.studies import reproduce


def add_reproduce_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``reproduce`` subcommand to ``sub`` (an argparse subparsers action)."""
    p = sub.add_parser("reproduce", parents=parents, help="paper comparison, Tables 3-4")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument(
        "--preset",
        choices=gains_io.PRESETS,
        default="baseline",
        help="gain set for the controllers not given by --gains (default baseline)",
    )
    p.add_argument(
        "--gains",
        action="append",
        default=[],
        metavar="FILE",
        help="gains YAML replacing its controller's preset (repeat for several)",
    )
    p.add_argument(
        "--duration-s",
        type=_cli.positive_number("s"),
        default=20.0,
        metavar="T",
        help="horizon, s (default 20: one period of the 0.05 Hz references)",
    )
    _cli.add_reference_arguments(p)
    _cli.add_sensor_arguments(p)
    add_rig_argument(p)
    p.set_defaults(handler=run_reproduce)


def run_reproduce(args: argparse.Namespace) -> int:
    """``hydrajax reproduce``: validate, run the batched comparison, write the report."""
    rig = load_rig_argument(args.rig)
    ts_s = 0.01 if rig is None else float(rig.ts_s)
    gain_sets = {k: gains_io.load_preset(args.preset, k) for k in CONTROLLER_KINDS}
    sources = {k: f"preset {args.preset}" for k in CONTROLLER_KINDS}
    for path in args.gains:
        try:
            params = gains_io.load_gains(path).params
        except gains_io.GainsFileError as exc:
            raise _cli.UsageError(f"argument --gains: {exc}") from exc
        if sources[params.kind] != f"preset {args.preset}":
            raise _cli.UsageError(f"argument --gains: two files for controller {params.kind!r}")
        gain_sets[params.kind] = params
        sources[params.kind] = os.path.basename(path)
        warn_if_gains_from_another_rig(path, rig)
    _cli.checked_reference(args)
    if int(round(args.duration_s / ts_s)) < 2:
        raise _cli.UsageError(
            f"argument --duration-s: {args.duration_s:g} s gives fewer than 2 samples at "
            f"Ts = {ts_s:g} s (at least {2 * ts_s:g} s)"
        )
    out = os.path.abspath(args.out)
    if os.path.exists(out) and not os.path.isdir(out):
        raise _cli.UsageError(f"argument --out: {args.out!r} exists and is not a folder")
    sensors = _cli.sensors_from_args(args)
    if rig is not None:
        sensors = rig.sensors_unless(sensors)
    result = reproduce.run_comparison(
        gain_sets,
        duration_s=args.duration_s,
        sensors=sensors,
        seed=args.seed,
        amplitude_n=args.amplitude_n,
        frequency_hz=args.frequency_hz,
        config=SimConfig(ts_s=ts_s),
        rig=rig,
    )
    title = ", ".join(f"{k.upper()}: {v}" for k, v in sources.items())
    paths = reproduce.write_report(result, out, title, None)
    print(reproduce.summary_sentence(result))
    sick = reproduce.unhealthy_runs(result)
    if sick:
        print(
            f"{_cli.PROG}: warning: {len(sick)} unhealthy runs (diagnostics.md): "
            + " | ".join(sick),
            file=sys.stderr,
        )
    print(f"wrote {len(paths)} files to {out}")
    return _cli.EXIT_OK

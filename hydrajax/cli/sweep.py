"""``hydrajax sweep``: one gain set (or two, compared) over many depths in one batched call."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

import numpy as np

from hydrajax import files, gains_io
from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument, load_rig_argument, warn_if_gains_from_another_rig
from hydrajax.control.controller import CONTROLLER_KINDS
from hydrajax.physics import fluid
from hydrajax.studies import sweep

MAX_POINTS = 4096  # one vmap call; beyond this a user wants chunks over several calls


def depth_range(text: str) -> np.ndarray:
    """'start:stop:step' in m (inclusive), or a comma list; checked against 0..11,000 m."""
    try:
        if ":" in text:
            start, stop, step = (float(x) for x in text.split(":"))
            if step <= 0 or stop < start:
                raise ValueError
            vals = np.arange(start, stop + 0.5 * step, step)
        else:
            vals = np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected START:STOP:STEP with STEP > 0 or a comma list of depths in m, got {text!r}"
        ) from None
    if vals.size == 0 or not np.all(np.isfinite(vals)):
        raise argparse.ArgumentTypeError(f"no finite depths in {text!r}")
    if vals.min() < 0 or vals.max() > fluid.MAX_DEPTH_M:
        raise argparse.ArgumentTypeError(
            f"depths must lie in [0, {fluid.MAX_DEPTH_M:g}] m, got {vals.min():g}..{vals.max():g}"
        )
    return vals


def vary_spec(text: str) -> tuple[str, np.ndarray]:
    """'NAME:START:STOP:N' for the second swept parameter."""
    parts = text.split(":")
    names = tuple(sweep.SECOND_PARAMETERS)
    if len(parts) != 4 or parts[0] not in names:
        raise argparse.ArgumentTypeError(
            f"expected NAME:START:STOP:N with NAME in {names}, got {text!r}"
        )
    try:
        start, stop, n = float(parts[1]), float(parts[2]), int(parts[3])
    except ValueError:
        raise argparse.ArgumentTypeError(f"bad numbers in {text!r}") from None
    if n < 1 or not (np.isfinite(start) and np.isfinite(stop)) or min(start, stop) <= 0:
        raise argparse.ArgumentTypeError(f"need N >= 1 and positive finite bounds, got {text!r}")
    return parts[0], np.linspace(start, stop, n)


def add_sweep_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("sweep", parents=parents, help="indices vs depth, one batched call")
    p.add_argument("--gains", metavar="FILE", help="gains YAML (default: baseline preset)")
    p.add_argument(
        "--controller",
        choices=CONTROLLER_KINDS,
        default="efabc",
        help="preset controller when no --gains (default efabc)",
    )
    p.add_argument("--compare", metavar="FILE2", help="second gains YAML, plotted alongside")
    add_rig_argument(p)
    p.add_argument(
        "--depths-m",
        type=depth_range,
        default=depth_range("0:11000:250"),
        metavar="A:B:STEP",
        help="depths (default 0:11000:250, 45 depths)",
    )
    p.add_argument("--reference", choices=("sine", "square", "both"), default="both")
    _cli.add_reference_arguments(p)
    _cli.add_sensor_arguments(p)
    p.add_argument(
        "--vary",
        type=vary_spec,
        metavar="NAME:START:STOP:N",
        help=f"second parameter, one of {', '.join(sweep.SECOND_PARAMETERS)}",
    )
    p.add_argument(
        "--devices",
        type=_cli.local_devices,
        metavar="N",
        help="shard the batch over N local devices (default: all; see README, Performance)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.set_defaults(handler=run_sweep)


def _load(path: str, flag: str):
    try:
        return gains_io.load_gains(path).params
    except gains_io.GainsFileError as exc:
        raise _cli.UsageError(f"argument {flag}: {exc}") from exc


def run_sweep(args: argparse.Namespace) -> int:
    sets = {}
    if args.gains:
        sets[args.gains] = _load(args.gains, "--gains")
    else:
        sets[f"baseline {args.controller}"] = gains_io.load_preset("baseline", args.controller)
    if args.compare:
        sets[args.compare] = _load(args.compare, "--compare")
    second, values = args.vary if args.vary else (None, None)
    n_points = len(args.depths_m) * (1 if values is None else len(values))
    if n_points > MAX_POINTS:
        raise _cli.UsageError(f"argument --depths-m/--vary: {n_points} points exceed {MAX_POINTS}")
    refs = ("sine", "square") if args.reference == "both" else (args.reference,)
    _cli.checked_reference(args)
    sensors = _cli.sensors_from_args(args)
    rig = load_rig_argument(args.rig)
    for path in (args.gains, args.compare):
        warn_if_gains_from_another_rig(path, rig)
    import jax

    devices = args.devices or min(jax.local_device_count(), n_points)
    results: dict[str, dict[str, Any]] = {}
    done: list[str] = []
    try:
        # One batched call per (gain set, reference): an interruption keeps finished calls.
        for label, params in sets.items():
            for ref in refs:
                t0 = time.perf_counter()
                res = sweep.sweep(
                    params,
                    args.depths_m,
                    (ref,),
                    second,
                    values,
                    devices=devices,
                    sensors=sensors,
                    seed=args.seed,
                    amplitude_n=args.amplitude_n,
                    frequency_hz=args.frequency_hz,
                    rig=rig,
                )
                results.setdefault(label, {k: v for k, v in res.items() if k not in refs})
                results[label][ref] = res[ref]
                done.append(f"{label}: {ref}")
                n_div = int(np.sum(res[ref]["diverged"]))
                n_sick = int(np.sum(~np.asarray(res[ref]["health.healthy"], bool)))
                notes = [f"{n_div} diverged"] if n_div else []
                notes += [f"{n_sick} unhealthy, reasons in sweep.csv"] if n_sick else []
                print(
                    f"{label}: {n_points} points, {ref}, in {time.perf_counter() - t0:.1f} s"
                    + (f" ({'; '.join(notes)})" if notes else "")
                )
                if n_sick:
                    print(
                        f"{_cli.PROG}: warning: {label}, {ref}: {n_sick} of {n_points} runs "
                        "unhealthy (sweep.csv: health_reasons)",
                        file=sys.stderr,
                    )
    except KeyboardInterrupt:
        # Keep what is complete: only gain sets with every reference done go to the CSV.
        complete = {k: v for k, v in results.items() if all(r in v for r in refs)}
        if complete:
            sweep.write_sweep(complete, args.out)
        _write_status(args.out, partial=True, done=done, requested=len(sets) * len(refs))
        print(
            f"{_cli.PROG}: interrupted after {len(done)} of {len(sets) * len(refs)} batched "
            f"calls; complete gain sets written to {args.out} (sweep_status.yaml: partial)",
            file=sys.stderr,
        )
        return _cli.EXIT_INTERRUPTED
    for path in sweep.write_sweep(results, args.out):
        print(f"wrote {path}")
    print(f"wrote {_write_status(args.out, partial=False, done=done, requested=len(done))}")
    return _cli.EXIT_OK


def _write_status(out_dir: str, *, partial: bool, done: list[str], requested: int) -> str:
    """``sweep_status.yaml``: whether the CSV/PNG beside it hold every requested call."""
    import os

    import yaml

    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "sweep_status.yaml")
    text = yaml.safe_dump({"partial": partial, "calls_done": done, "calls_requested": requested})
    files.write_text(path, text)
    return path

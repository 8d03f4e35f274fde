"""``hydrajax export``: the tuned controller as dependency-free C99, or linearised.

    hydrajax export --gains F [--rig R] --out DIR [--depths-m A:B:STEP]
    hydrajax export --gains F [--rig R] --out DIR --format statespace
                    [--depth-m Z] [--force-n F] [--settle-s T]

``--format c`` (default) writes ``hydrajax_ctrl.h``, ``hydrajax_ctrl.c``, the generated
``hydrajax_ctrl_constants.h`` and ``provenance.json`` (docs/deployment.md).
``--format statespace`` writes ``controller_ss.npz``: the controller's discrete (A, B, C, D)
at the rig's sampling period, linearised where the rig rests holding ``--force-n`` at
``--depth-m``, with named states, inputs and outputs;
``hydrajax.export.statespace.load_control`` reads it as a python-control ``StateSpace``
where that package is installed (``pip install hydrajax[analysis]``).  Bad input (gains file,
rig file, depth range, output folder) exits 2 with one line, before anything is computed.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import sys
from typing import Any

from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument

MAX_TABLE_DEPTHS = 1001  # more nodes only make the constants header large (see docs/deployment.md)


def depth_grid(text: str):
    """``--depths-m``: START:STOP:STEP in m, 0 <= START < STOP <= 11,000, STEP > 0 dividing
    STOP - START; the knee of the ambient-pressure map (4500 m) is added when inside."""
    import numpy as np

    from hydrajax.physics import fluid

    form = "expected START:STOP:STEP in m with 0 <= START < STOP <= 11000 and STEP > 0"
    try:
        start, stop, step = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{form}, got {text!r}") from None
    if not all(math.isfinite(v) for v in (start, stop, step)):
        raise argparse.ArgumentTypeError(f"{form}, got {text!r} (not finite)")
    if not (0.0 <= start < stop <= fluid.MAX_DEPTH_M and step > 0.0):
        raise argparse.ArgumentTypeError(f"{form}, got {text!r}")
    count = (stop - start) / step
    if abs(count - round(count)) > 1e-9 * max(1.0, count):
        raise argparse.ArgumentTypeError(
            f"STEP must divide STOP - START (the table must end at STOP), got {text!r}"
        )
    n = int(round(count)) + 1
    if n > MAX_TABLE_DEPTHS:
        raise argparse.ArgumentTypeError(
            f"{n} depths is more than {MAX_TABLE_DEPTHS}; use a larger STEP, got {text!r}"
        )
    grid = start + step * np.arange(n)
    grid[-1] = stop
    knee = 4500.0  # fluid.ambient_pressure_pa changes slope here
    if start < knee < stop and not np.any(grid == knee):
        grid = np.sort(np.append(grid, knee))
    return grid


def add_export_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``export`` subcommand (handler: :func:`run_export`)."""
    from hydrajax.export.tables import DEFAULT_DEPTHS_M

    p = sub.add_parser(
        "export",
        parents=parents,
        help="C code (or a linearised state-space model) of a tuned controller",
        description="Write the controller of a gain file as dependency-free C99 (a header, "
        "a source and a generated header of constants; docs/deployment.md), or, with "
        "--format statespace, its discrete linearisation (A, B, C, D) as .npz.",
    )
    p.add_argument("--gains", required=True, metavar="FILE", help="gains YAML to export")
    add_rig_argument(
        p,
        help="rig file (schema hydrajax.rig/v1) the controller's model is built from "
        "(default: the paper's rig)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the files (created)")
    p.add_argument(
        "--format", choices=("c", "statespace"), default="c", help="what to write (default c)"
    )
    p.add_argument(
        "--depths-m",
        type=depth_grid,
        default=None,
        metavar="A:B:STEP",
        help=f"depths of the front-end table, m (default {DEFAULT_DEPTHS_M}); the C code "
        "interpolates between them",
    )
    p.add_argument(
        "--depth-m",
        type=_cli.finite_number("m"),
        default=0.0,
        metavar="Z",
        help="statespace: working depth of the operating point, m (default 0)",
    )
    p.add_argument(
        "--force-n",
        type=_cli.finite_number("N"),
        default=0.0,
        metavar="F",
        help="statespace: force the rig holds at the operating point, N (default 0)",
    )
    p.add_argument(
        "--settle-s",
        type=_cli.positive_number("s"),
        default=5.0,
        metavar="T",
        help="statespace: time the controller runs at the operating point first, s (default 5)",
    )
    p.set_defaults(handler=run_export)


def _out_dir(path: str) -> pathlib.Path:
    """The output folder (created with its parents when written), checked before anything
    is computed: not a file, and its nearest existing folder writable."""
    out = pathlib.Path(path)
    if out.exists() and not out.is_dir():
        raise _cli.UsageError(f"argument --out: {path!r} exists and is not a folder")
    existing = out.resolve()
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise _cli.UsageError(f"argument --out: {str(existing)!r} is not a folder (path {path!r})")
    if not os.access(existing, os.W_OK):
        raise _cli.UsageError(f"argument --out: folder {str(existing)!r} is not writable")
    return out


def run_export(args: argparse.Namespace) -> int:
    from hydrajax import gains_io
    from hydrajax.cli.rig import load_rig_argument, warn_if_gains_from_another_rig

    try:
        loaded = gains_io.load_gains(args.gains)
    except gains_io.GainsFileError as exc:
        raise _cli.UsageError(f"argument --gains: {exc}") from exc
    except OSError as exc:
        raise _cli.UsageError(
            f"argument --gains: cannot read {args.gains!r} ({exc.strerror})"
        ) from None
    rig = load_rig_argument(args.rig)
    out = _out_dir(args.out)
    if loaded.partial:
        print(
            f"{_cli.PROG}: warning: {args.gains} holds an interrupted tuning run's "
            "best-so-far gains (partial: true)",
            file=sys.stderr,
        )
    warn_if_gains_from_another_rig(args.gains, rig)
    from hydrajax.export import codegen
    from hydrajax.export.tables import UnknownParameterError

    try:
        if args.format == "c":
            paths = codegen.export_c(
                loaded.params,
                out,
                rig=rig,
                depths_m=args.depths_m,
                gains_path=args.gains,
                rig_path=args.rig,
            )
        else:
            paths = _statespace(args, loaded.params, rig, out)
    except (UnknownParameterError, codegen.ExportError) as exc:
        raise _cli.UsageError(f"argument --gains: {exc}") from exc
    for path in paths:
        print(f"{_cli.PROG}: wrote {path}", file=sys.stderr)
    return _cli.EXIT_OK


def _statespace(args, params, rig, out: pathlib.Path) -> list[pathlib.Path]:
    from hydrajax.export import codegen, statespace

    depth = _cli.checked_depth_m(args.depth_m, False)
    ss = statespace.linearise(
        params, rig, depth_m=depth, force_n=args.force_n, settle_s=args.settle_s
    )
    prov = codegen.provenance(params, args.gains, rig, args.rig)
    prov["operating_point"] = {
        "depth_m": depth,
        "force_n": float(args.force_n),
        "settle_s": float(args.settle_s),
    }
    out.mkdir(parents=True, exist_ok=True)
    path = out / "controller_ss.npz"
    statespace.save_npz(path, ss, prov)
    return [path]

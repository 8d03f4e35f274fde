"""``hydrajax rig``: rig description files (schema ``hydrajax.rig/v1``).

    hydrajax rig template [--out F]           the paper's rig as a rig file
    hydrajax rig show F [--depth-m Z] [--json]  a rig file with derived quantities

``show`` validates the file as every command that reads one does (exit 2 with one line naming
the key) and prints the quantities an engineer checks it against: the oil at the depth, the
line's quarter-wave and exact first resonance, the chambers' hydraulic stiffness beside the
load's, the valve flow at full opening (``hydrajax.rig.derived_quantities``).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from hydrajax.cli.common import (
    EXIT_OK,
    PROG,
    UsageError,
    checked_depth_m,
    checked_output_path,
    finite_number,
    to_json,
)


def add_rig_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``rig`` subcommand and its two actions (handler: :func:`run_rig`)."""
    p = sub.add_parser(
        "rig",
        parents=parents,
        help="rig description files: template, show (schema hydrajax.rig/v1)",
    )
    actions = p.add_subparsers(dest="rig_action", required=True, metavar="{template,show}")
    t = actions.add_parser("template", parents=parents, help="write the paper's rig as a file")
    t.add_argument("--out", help="rig file to write (.yaml); default: print it")
    s = actions.add_parser("show", parents=parents, help="a rig file with derived quantities")
    s.add_argument("file", help="rig file (.yaml)")
    s.add_argument(
        "--depth-m",
        type=finite_number("m"),
        default=0.0,
        metavar="Z",
        help="working depth of the derived quantities, m (default 0)",
    )
    s.add_argument(
        "--allow-extrapolation", action="store_true", help="allow depths beyond 11,000 m"
    )
    s.add_argument("--json", action="store_true", help="print SI values as JSON")
    p.set_defaults(handler=run_rig)


RIG_HELP = (
    "rig file (schema hydrajax.rig/v1, `hydrajax rig template`): plant, sensors and "
    "sampling period of your rig (default: the paper's); sensor options given here "
    "replace the file's sensors"
)


def add_rig_argument(parser: argparse.ArgumentParser, help: str = RIG_HELP) -> None:
    """The ``--rig FILE`` option of the commands that build a plant (``help``: what the
    rig does for this command)."""
    parser.add_argument("--rig", metavar="FILE", help=help)


def warn_if_gains_from_another_rig(gains_path: str | None, rig) -> None:
    """One stderr line when ``--gains`` was tuned on another rig than ``rig`` (None: the
    paper's); a warning, never a refusal.  A gain file that cannot be read is
    left to the command's own loading, which reports it."""
    if gains_path is None:
        return
    from hydrajax import gains_io
    from hydrajax import rig as rig_mod

    try:
        prov = gains_io.load_gains(gains_path).provenance
    except (gains_io.GainsFileError, OSError):
        return
    message = rig_mod.gains_rig_warning(prov, rig, str(gains_path))
    if message:
        print(f"{PROG}: {message}", file=sys.stderr)


def load_rig_argument(path: str | None):
    """The ``--rig`` option of the commands that build a plant: a Rig, or None."""
    if path is None:
        return None
    from hydrajax import rig

    try:
        return rig.load_rig(path)
    except rig.RigFileError as e:
        raise UsageError(f"argument --rig: {e}") from None


_ROWS = (
    ("oil_beta_e_pa", "oil effective bulk modulus", 1e-9, "GPa"),
    ("oil_nu_m2_per_s", "oil kinematic viscosity", 1e6, "cSt"),
    ("oil_rho_kg_per_m3", "oil density", 1.0, "kg/m^3"),
    ("sound_speed_m_per_s", "sound speed in the line", 1.0, "m/s"),
    ("line_quarter_wave_hz", "line quarter-wave frequency c/(4l)", 1.0, "Hz"),
    ("line_first_peak_hz", "line first resonance (exact |P_d/P_u|)", 1.0, "Hz"),
    ("line_dissipation_number", "line dissipation number Dn", 1.0, ""),
    ("hydraulic_stiffness_n_per_m", "hydraulic stiffness of the chambers", 1e-6, "N/um"),
    ("load_stiffness_n_per_m", "load stiffness", 1e-6, "N/um"),
    ("valve_flow_full_m3_per_s", "valve flow, full spool, Ps/2 per edge", 6e4, "L/min"),
    ("max_force_n", "stall force A1 Ps", 1e-3, "kN"),
    ("ts_s", "sampling period", 1e3, "ms"),
)


def run_rig(args: argparse.Namespace) -> int:
    from hydrajax import rig

    if args.rig_action == "template":
        out = checked_output_path(args.out, "--out", ".yaml")
        if out is None:
            sys.stdout.write(rig.template())
        else:
            rig.save_rig(out, rig.Rig(), rig.TEMPLATE_HEADER)
            print(f"{PROG}: wrote {out}", file=sys.stderr)
        return EXIT_OK
    try:
        r = rig.load_rig(args.file)
    except rig.RigFileError as e:
        raise UsageError(str(e)) from None
    depth = checked_depth_m(args.depth_m, args.allow_extrapolation)
    derived = rig.derived_quantities(r, depth)
    if args.json:
        print(to_json({"rig": rig.rig_to_dict(r), "hash": rig.content_hash(r), "derived": derived}))
        return EXIT_OK
    sys.stdout.write(rig.dumps(r))
    print(f"# content hash {rig.content_hash(r)}")
    print(f"# derived at {depth:g} m:")
    for key, label, scale, unit in _ROWS:
        print(f"#   {label:<42s} {derived[key] * scale:12.5g} {unit}")
    return EXIT_OK

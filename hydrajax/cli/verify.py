"""``hydrajax verify``: Monte-Carlo verification of a gain file against specs.

    hydrajax verify --gains F [--uncertainty FILE] [--scenarios N] [--seed S] [--out DIR]
                    [--json] [--eps E] [--beta B] [--spec NAME=VALUE ...] [--devices N]
                    [--duration-s D] [--grid-depths-m A:B:STEP|none] [--stratified]

N fresh scenarios of the uncertain rig x {square, staircase, sine} plus the nominal depth
grid (``hydrajax.studies.verify``), judged on the whole run: every edge, both directions.
Exit 0 when every spec holds at the stated level (violation probability below E with
confidence 1 - B, and no grid run diverged or failed to settle), 1 when not, 2 on bad
input (before anything is simulated) with one line ``hydrajax: error: ...``.
"""

from __future__ import annotations

import argparse
import difflib
import math
import os
import pathlib
import sys
from typing import Any

import numpy as np

from hydrajax.cli import common as _cli
from hydrajax.cli.rig import add_rig_argument

DEFAULT_GRID = "0:11000:500"


def probability(text: str) -> float:
    """argparse type of ``--eps`` / ``--beta``: a number strictly between 0 and 1."""
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not 0.0 < x < 1.0:  # NaN fails too
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}")
    return x


def seed(text: str) -> int:
    """argparse type of ``--seed``: an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return value


def grid_depths(text: str) -> np.ndarray:
    """``--grid-depths-m``: START:STOP:STEP, a comma list, or ``none`` (no grid)."""
    if text.strip().lower() == "none":
        return np.zeros(0)
    from hydrajax.cli.sweep import depth_range

    return depth_range(text)


def add_verify_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``verify`` subcommand (handler: :func:`run_verify`)."""
    from hydrajax.studies import verify as v

    p = sub.add_parser(
        "verify",
        parents=parents,
        help="Monte-Carlo verification of a gain file against specs (exit 0 = specs hold)",
        description="Run the gains on N independent scenarios of the uncertain rig "
        "x {square, staircase, sine} plus the nominal depth grid; per spec: pass rate, worst "
        "case and its rig, and the a-posteriori bound on the violation probability.  "
        "Overshoot and settling time are judged on every edge of the square and the "
        "staircase, both directions, and the worst edge counts: overshoot = peak beyond the "
        "new level in % of the step size; t_s = time until |F - r| <= 5 % of the step for "
        "the rest of the phase, the band then held for 1 s; a run with a phase that never "
        "settles, or an oscillation or sustained saturation (the health verdict), violates "
        "every spec.",
    )
    p.add_argument("--gains", required=True, metavar="FILE", help="gains YAML to verify")
    p.add_argument(
        "--uncertainty",
        metavar="FILE",
        help="YAML with an 'uncertainty:' block (a tuning config may be given; its other "
        "keys are not read; a 'specs:' block there sets the specs) or the block itself "
        "(default: the model.md §15 ranges)",
    )
    p.add_argument(
        "--scenarios",
        type=_cli.positive_int,
        default=v.DEFAULT_SCENARIOS,
        metavar="N",
        help=f"independent scenarios (default {v.DEFAULT_SCENARIOS}: k = 0 shows 1 %% at 95 %%)",
    )
    p.add_argument(
        "--seed",
        type=seed,
        default=v.DEFAULT_SEED,
        metavar="S",
        help=f"PRNG seed of the scenarios and their noise (default {v.DEFAULT_SEED})",
    )
    p.add_argument("--out", metavar="DIR", help="write report.md, JSON, CSVs and PNGs here")
    p.add_argument("--json", action="store_true", help="print the JSON result on stdout")
    p.add_argument(
        "--eps",
        type=probability,
        default=v.DEFAULT_EPS,
        metavar="E",
        help=f"stated violation probability (default {v.DEFAULT_EPS:g})",
    )
    p.add_argument(
        "--beta",
        type=probability,
        default=v.DEFAULT_BETA,
        metavar="B",
        help=f"1 - confidence (default {v.DEFAULT_BETA:g})",
    )
    p.add_argument(
        "--spec",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a spec limit (VALUE 'off' disables it); names: overshoot_pct, "
        "settling_time_s, sine_max_error_n, command_rms_ma",
    )
    p.add_argument(
        "--duration-s",
        type=_cli.positive_number("s"),
        default=20.0,
        metavar="D",
        help="horizon of each run (default 20 s; below 20 s the sine M_e covers part of its "
        "period and the square's falling edge at 10 s and the staircase's later edges are "
        "cut short or missing)",
    )
    p.add_argument(
        "--grid-depths-m",
        type=grid_depths,
        default=grid_depths(DEFAULT_GRID),
        metavar="A:B:STEP",
        help=f"nominal noise-free depth grid (default {DEFAULT_GRID}; 'none': no grid)",
    )
    p.add_argument(
        "--stratified",
        action="store_true",
        help="stratify the scenario depths (not i.i.d.; the default draws them i.i.d.)",
    )
    p.add_argument(
        "--chunk",
        type=_cli.positive_int,
        default=v.DEFAULT_CHUNK,
        metavar="C",
        help=f"runs per batched call (default {v.DEFAULT_CHUNK})",
    )
    p.add_argument(
        "--devices",
        type=_cli.local_devices,
        metavar="N",
        help="shard each batched call over N local devices (default: all)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_rig_argument(
        p,
        help="rig file (schema hydrajax.rig/v1): verify on rigs drawn around yours (its "
        "sensors, if set, replace model.md §15's; an --uncertainty block's keys stay absolute)",
    )
    p.set_defaults(handler=run_verify)


def _specs(base, overrides: list[str]):
    """Apply ``--spec NAME=VALUE`` overrides to ``base`` (UsageError on any problem)."""
    import dataclasses

    from hydrajax import specs as sp

    changes: dict[str, Any] = {}
    for item in overrides:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise _cli.UsageError(f"argument --spec: expected NAME=VALUE, got {item!r}")
        if name not in sp.SPEC_NAMES:
            close = difflib.get_close_matches(name, sp.SPEC_NAMES, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise _cli.UsageError(
                f"argument --spec: unknown spec {name!r}{hint}; choose from "
                f"{', '.join(sp.SPEC_NAMES)}"
            )
        if value.strip().lower() in ("off", "none", "null"):
            changes[name] = None
            continue
        try:
            number = float(value)
        except ValueError:
            raise _cli.UsageError(
                f"argument --spec: expected a number or 'off' for {name}, got {value!r}"
            ) from None
        try:
            changes[name] = getattr(sp.specs_from_dict({name: number}, where=""), name)
        except sp.SpecError as exc:
            raise _cli.UsageError(f"argument --spec: {exc}") from exc
    return dataclasses.replace(base, **changes)


def _uncertainty(path: str | None, rig=None):
    """(UncertaintyRanges, Specs or None) from ``--uncertainty`` (UsageError on problems);
    around ``rig`` (``--rig``) when given: its defaults, keys given stay absolute."""
    import yaml

    from hydrajax import rig as rig_mod
    from hydrajax import scenarios as sc
    from hydrajax import specs as sp

    def ranges_of(block, where):
        if rig is None:
            return sc.uncertainty_from_dict(block, where)
        return rig.uncertainty_ranges(block, where)

    if path is None:
        return (sc.UncertaintyRanges() if rig is None else rig.uncertainty_ranges()), None
    flag = f"argument --uncertainty: {path}"
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise _cli.UsageError(f"{flag}: cannot read ({reason})") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise _cli.UsageError(f"{flag}: invalid YAML ({' '.join(str(exc).split())})") from None
    try:
        if isinstance(doc, dict) and isinstance(doc.get("robust"), dict):
            # a robust tuning config: its robust: block holds both (tuning/robust.yaml)
            block = doc["robust"]
            ranges = ranges_of(block.get("uncertainty"), "robust.uncertainty")
            specs = sp.specs_from_dict(block["specs"], "robust.specs") if "specs" in block else None
        elif isinstance(doc, dict) and "uncertainty" in doc:
            ranges = ranges_of(doc["uncertainty"], "uncertainty")
            specs = sp.specs_from_dict(doc["specs"], "specs") if "specs" in doc else None
        else:
            ranges, specs = ranges_of(doc, ""), None
    except (sc.UncertaintyError, sp.SpecError, rig_mod.RigFileError) as exc:
        raise _cli.UsageError(f"{flag}: {exc}") from exc
    return ranges, specs


def _checked_out(path: str | None) -> str | None:
    """Refuse an --out that cannot become a writable folder, before simulating."""
    if path is None:
        return None
    if os.path.exists(path):
        if not os.path.isdir(path):
            raise _cli.UsageError(f"argument --out: {path!r} exists and is not a folder")
        folder = path
    else:
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            raise _cli.UsageError(f"argument --out: parent folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise _cli.UsageError(f"argument --out: folder {folder!r} is not writable")
    return path


def run_verify(args: argparse.Namespace) -> int:
    """Handler of ``hydrajax verify``: validate everything, then simulate, then report."""
    from hydrajax import gains_io
    from hydrajax import specs as sp

    # Every input is checked before the first compile.
    try:
        loaded = gains_io.load_gains(args.gains)
    except gains_io.GainsFileError as exc:
        raise _cli.UsageError(f"argument --gains: {exc}") from exc
    if loaded.partial:
        print(
            f"{_cli.PROG}: warning: {args.gains} holds an interrupted tuning run's "
            "best-so-far gains (partial: true)",
            file=sys.stderr,
        )
    from hydrajax.cli.rig import load_rig_argument, warn_if_gains_from_another_rig

    rig = load_rig_argument(args.rig)
    warn_if_gains_from_another_rig(args.gains, rig)
    ranges, file_specs = _uncertainty(args.uncertainty, rig)
    specs = _specs(file_specs or sp.Specs(), args.spec)
    if not specs.active:
        raise _cli.UsageError("argument --spec: every spec is off; nothing to verify")
    out_dir = _checked_out(args.out)

    import jax

    import hydrajax
    from hydrajax.simulate import SimConfig
    from hydrajax.studies import verify as v

    n_rows = len(v.REFERENCES) * (args.scenarios + len(args.grid_depths_m))
    devices = args.devices or min(jax.local_device_count(), min(args.chunk, n_rows))

    def progress(done: int, total: int, seconds: float) -> None:
        if not args.quiet:
            print(f"{_cli.PROG} verify: {done}/{total} runs, {seconds:.1f} s", file=sys.stderr)

    result = v.verify(
        loaded.params,
        ranges=ranges,
        specs=specs,
        n_scenarios=args.scenarios,
        seed=args.seed,
        duration_s=args.duration_s,
        eps=args.eps,
        beta=args.beta,
        grid_depths_m=[float(z) for z in args.grid_depths_m],
        stratified=args.stratified,
        chunk=args.chunk,
        devices=devices,
        progress=progress,
        rig=rig,
        **({} if rig is None else {"config": SimConfig(ts_s=float(rig.ts_s))}),
    )
    doc = v.report_json(
        result,
        gains=str(args.gains),
        controller=loaded.params.kind,
        hydrajax_version=hydrajax.__version__,
        jax_version=jax.__version__,
        devices=devices,
    )
    text = _cli.to_json(doc)
    written = (
        []
        if out_dir is None
        else v.write_outputs(result, out_dir, label=args.gains, json_text=text)
    )
    if args.json:
        print(text)
    else:
        _print_summary(result)
        for path in written:
            print(f"wrote {path}")
    return _cli.EXIT_OK if result["passed"] else _cli.EXIT_FAILURE


def _print_summary(result: dict[str, Any]) -> None:
    from hydrajax.studies import verify as v

    s = result["settings"]
    print(
        f"{'PASSED' if result['passed'] else 'FAILED'}: {s['n_scenarios']} scenarios "
        f"(seed {s['seed']}), eps {s['eps']:g}, confidence {1 - s['beta']:g}, "
        f"{s['duration_s']:g} s runs"
    )
    for name, r in result["specs"].items():
        print(
            f"  {name} <= {r['limit']:g} {r['unit']}: {100 * r['pass_rate']:.1f} % met, "
            f"worst {r['worst_value']:.4g} (scenario #{r['worst_scenario']}); "
            f"{v.statement(result, name)}"
        )
    bad = result["grid_failures_m"]
    print(
        f"  grid: {len(result['grid'])} depths, "
        + (
            f"diverged or never settled at {', '.join(f'{z:g}' for z in bad)} m"
            if bad
            else "all settled"
        )
    )
    t = result["timing"]
    print(f"  wall {t['wall_s']:.1f} s, {t['seconds_per_scenario']:.3g} s per scenario")

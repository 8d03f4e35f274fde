"""``hydrajax tune``: the main job from the command line.

    hydrajax tune [--config FILE] [--controller pi|eabc|efabc] [--out FILE.yaml]
                  [--iterations N] [--resume] [--quick] [--devices N]

Without options it runs the robust main job: EFABC from the ``robust_start``
preset, tuned against the training specs (overshoot 3 %, t_s 0.3 s, sine M_e 60 N) over
rigs drawn from the default uncertainty with the bulk-modulus margin
(``tune.config.training_ranges``; the built-in config, = ``tuning/robust.yaml``),
and writes ``tuning/results/tuned_<controller>.yaml`` with its report, plots, CSV log and
checkpoint.  ``--config tuning/three_depths.yaml`` is the earlier nominal job (ideal rig,
three depths).
Bad input exits 2 with one line ``hydrajax: error: ...``.  Ctrl-C or SIGTERM requests a
stop (``hydrajax.interrupt``): at the loop's next safe point (after the iteration, the
validation, the worst-case search or the checkpoint write in progress; a compile in
progress is finished first) it writes a checkpoint and the best-so-far gains
(``partial: true``) and exits 130, and ``--resume`` then ends with exactly the uninterrupted
run's gains and log.  A second signal ends the process at once, by that signal.  A signal
during the report (after the last iteration) lets the report finish: the job ends complete.

``hydrajax.cli`` wires it in with :func:`add_tune_parser`; ``tuning/*.py`` and
``python -m hydrajax tune`` come in through :func:`hydrajax.cli.main` like every command.
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import sys
from collections.abc import Sequence

from hydrajax.cli.common import (
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    PROG,
    local_devices,
    positive_int,
    report_error,
)
from hydrajax.cli.rig import add_rig_argument


def add_tune_parser(subparsers, parents: Sequence[argparse.ArgumentParser] = ()):
    """Add the ``tune`` subcommand to ``subparsers`` (handler: :func:`run_tune`)."""
    p = subparsers.add_parser(
        "tune",
        parents=list(parents),
        help="gradient-tune a controller across depths (writes a gain YAML)",
        description="Gradient-tune a controller across depths; writes the gain YAML "
        "(schema hydrajax.gains/v1) with before/after metrics, a markdown report and plots next "
        "to it.",
    )
    p.add_argument("--config", metavar="FILE", help="tuning config YAML (default: built-in)")
    p.add_argument(
        "--controller", choices=("pi", "eabc", "efabc"), help="controller to tune (default efabc)"
    )
    p.add_argument(
        "--out",
        metavar="FILE.yaml",
        help="gain file to write (default tuning/results/tuned_<controller>.yaml)",
    )
    p.add_argument(
        "--iterations",
        type=positive_int,
        metavar="N",
        help="total iterations, spread over the stages in the config's proportions",
    )
    p.add_argument("--resume", action="store_true", help="continue from the checkpoint")
    p.add_argument(
        "--quick",
        action="store_true",
        help="tiny budget (one 0.5 s stage, 3 iterations; robust jobs: 2 + 1 rigs, 4 "
        "validation rigs over 1 s) for smoke tests",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--devices",
        type=local_devices,
        metavar="N",
        help="shard each loss evaluation's runs over N local devices (default: all of them, "
        "at most one per run; README, Performance)",
    )
    add_rig_argument(
        p,
        help="rig file (schema hydrajax.rig/v1): tune for your rig; the default uncertainty "
        "ranges move onto it (supply, line lengths, friction scale with the rig), a "
        "config's or the file's own uncertainty block wins (replaces the config's rig:)",
    )
    p.set_defaults(handler=run_tune)
    return p


def build_config(args: argparse.Namespace):
    """The TuneConfig of the command line (raises ConfigError / ValueError)."""
    from hydrajax.cli.rig import load_rig_argument
    from hydrajax.tune import config as cfg

    rig = load_rig_argument(getattr(args, "rig", None))
    if args.config:
        c = cfg.load_config(args.config, rig=rig)
    else:
        c = cfg.default_config(args.controller or "efabc", rig)
    if args.controller and args.controller != c.controller:
        from hydrajax.tune.params import tunable_names

        # The config's freeze list was written for its own controller: names the other
        # controller does not have (the EFABC clips for EABC or PI) are dropped, and said so.
        names = set(tunable_names(args.controller))
        dropped = [n for n in c.freeze if n not in names]
        if dropped:
            print(
                f"{PROG}: note: --controller {args.controller}: freeze entries "
                f"{', '.join(dropped)} are not {args.controller} tunables; not applied",
                file=sys.stderr,
            )
        c = cfg.replace(
            c, controller=args.controller, freeze=tuple(n for n in c.freeze if n in names)
        )
    if args.quick:
        quick: dict = {}
        if c.robust is not None:
            # A handful of rigs, a short validation and one start: a smoke test of every
            # piece (the multi-start path is the same loop run again).
            quick["robust"] = dataclasses.replace(
                c.robust,
                scenarios=2,
                validation_scenarios=4,
                worst_case=1,
                worst_case_steps=1,
                starts=1,
            )
            quick["validation_horizon_s"] = 1.0
        c = cfg.replace(
            c,
            stages=(cfg.Stage(0.5, 3),),
            checkpoint_every=1,
            validate_every=3,
            warmup_iterations=0,
            **quick,
        )
    if args.iterations:
        if args.iterations < len(c.stages):
            raise ValueError(
                f"argument --iterations: needs at least {len(c.stages)} (one per stage), "
                f"got {args.iterations}"
            )
        c = cfg.scale_iterations(c, args.iterations)
    return c


def run_tune(args: argparse.Namespace) -> int:
    """``hydrajax tune``: run the job; 0 on success, 2 on bad input, 130 on Ctrl-C."""
    import jax

    # The edge chooses the precision (STYLE 5); hydrajax.cli.main has set it already.
    jax.config.update("jax_enable_x64", True)
    from hydrajax.gains_io import GainsFileError
    from hydrajax.tune import tune
    from hydrajax.tune.config import ConfigError

    try:
        config = build_config(args)
    except (ConfigError, ValueError) as e:
        return report_error(str(e))
    out = pathlib.Path(args.out or f"tuning/results/tuned_{config.controller}.yaml")
    if out.suffix not in (".yaml", ".yml"):
        return report_error(f"argument --out: expected a .yaml file, got {str(out)!r}")
    if not out.parent.exists():
        try:
            out.parent.mkdir(parents=True)
        except OSError as e:
            return report_error(f"argument --out: cannot create {str(out.parent)!r} ({e.strerror})")
    progress = None if args.quiet else sys.stderr
    from hydrajax import interrupt

    try:
        # SIGINT / SIGTERM only request a stop; the loop takes it at its next safe point
        # (hydrajax.interrupt), so the checkpoint it writes resumes exactly.
        with interrupt.stop_at_safe_points():
            result = tune(config, out, resume=args.resume, progress=progress, devices=args.devices)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; resume with --resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ConfigError, GainsFileError) as e:
        if getattr(args, "debug", False):
            raise
        return report_error(str(e))
    except ValueError as e:  # e.g. a checkpoint from another config, a bad freeze name
        if getattr(args, "debug", False):
            raise
        return report_error(str(e))
    except OSError as e:  # the results could not be written (disk full, permissions)
        if getattr(args, "debug", False):
            raise
        print(f"{PROG}: error: {' '.join(str(e).split())}", file=sys.stderr)
        return EXIT_FAILURE
    for path in written_files(result.paths):
        print(f"wrote {path}")
    return EXIT_OK


def written_files(paths: dict) -> list[pathlib.Path]:
    """Every file a tuning job wrote (``TuneResult.paths``, plots flattened), gain file first.

    Only those that exist: the checkpoint, for one, is written every few iterations and
    a job shorter than that has none.
    """
    flat: list[pathlib.Path] = []
    for key in ("yaml", "markdown", "log", "checkpoint", "plots"):
        value = paths.get(key)
        values = value.values() if isinstance(value, dict) else [value]
        flat += [pathlib.Path(v) for v in values if v is not None]
    return [p for p in flat if p.is_file()]

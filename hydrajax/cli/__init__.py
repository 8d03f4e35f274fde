"""Command-line edge of hydrajax (``hydrajax --help`` and ``hydrajax <command> --help``).

Commands, one module each: ``fluid``, ``line``, ``simulate``, ``reproduce``, ``sweep``,
``tune``, ``verify``, ``bench``; what they share (error contract, converters, devices,
signals) is in :mod:`hydrajax.cli.common`.  Nothing outside this package imports it;
``python -m hydrajax`` and the ``tuning/*.py`` scripts come in through :func:`main`.

This package is the edge: it alone turns on float64 (inside ``main``, never at import time)
and starts JAX's CPU backend with one host device per core.  Bad input exits with status 2
after printing exactly one line ``hydrajax: error: ...`` to stderr; ``--debug`` shows the
traceback instead.  Command modules are imported by the parser only, so a command does not
pay for the imports of the others.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Sequence

from hydrajax.cli.common import (
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_USAGE,
    PROG,
    CliParser,
    UsageError,
    cpu_cores_as_devices,
    one_line,
    report_error,
    terminate_like_interrupt,
)

COMMANDS = ("fluid", "line", "simulate", "reproduce", "sweep", "tune", "verify", "bench")


def build_parser() -> CliParser:
    """The ``hydrajax`` argument parser with its subcommands."""
    # --debug is accepted before or after the subcommand; SUPPRESS keeps a subparser's
    # default from overwriting a --debug given before it.
    debug_flag = argparse.ArgumentParser(add_help=False)
    debug_flag.add_argument(
        "--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
    )
    parser = CliParser(prog=PROG, description="Deep-sea hydraulic cylinder with long lines.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(
        dest="command", required=True, metavar="{" + ",".join(COMMANDS) + "}"
    )
    from hydrajax.cli.bench import add_bench_parser
    from hydrajax.cli.fluid import add_fluid_parser
    from hydrajax.cli.line import add_line_parser
    from hydrajax.cli.reproduce import add_reproduce_parser
    from hydrajax.cli.simulate import add_simulate_parser
    from hydrajax.cli.sweep import add_sweep_parser
    from hydrajax.cli.tune import add_tune_parser
    from hydrajax.cli.verify import add_verify_parser

    for add in (
        add_fluid_parser,
        add_line_parser,
        add_simulate_parser,
        add_reproduce_parser,
        add_sweep_parser,
        add_tune_parser,
        add_verify_parser,
        add_bench_parser,
    ):
        add(sub, [debug_flag])
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``hydrajax``.

    Args:
        argv: arguments without the program name; ``None`` reads ``sys.argv[1:]``.

    Returns:
        Exit status: 0 success, 1 runtime failure (e.g. plot not writable), 2 bad input;
        ``tune`` also returns 130 when interrupted (a partial result is written).
    """
    cpu_cores_as_devices()
    import jax

    # The edge chooses the precision (STYLE 5): float64 before any array is made.
    jax.config.update("jax_enable_x64", True)
    terminate_like_interrupt()
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error already printed (2)
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    try:
        return args.handler(args)
    except UsageError as exc:
        if args.debug:
            raise
        return report_error(str(exc))
    except KeyboardInterrupt:  # commands without a partial result (tune, sweep handle theirs)
        print(f"{PROG}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # `hydrajax ... | head`: the reader left; stop quietly like other Unix tools do, and
        # point stdout at devnull so the interpreter's final flush does not complain.
        with contextlib.suppress(OSError, ValueError):  # stdout may have no file descriptor
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FAILURE
    except OSError as exc:
        if args.debug:
            raise
        print(f"{PROG}: error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_FAILURE
    except Exception as exc:  # a bug, not bad input: one line, and how to see the traceback
        if args.debug:
            raise
        print(
            f"{PROG}: internal error in {args.command}: {type(exc).__name__}: "
            f"{one_line(str(exc))} (rerun with --debug for the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAILURE

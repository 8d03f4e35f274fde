"""Command-line edge of hydrajax (``hydrajax --help`` and ``hydrajax <command> --help``).

Commands, one module each: ``fluid``, ``line``, ``simulate``, ``reproduce``, ``sweep``,
``tune``, ``verify``, ``bench``, ``rig``, ``calibrate``, ``export``; what they share (error
contract, converters, devices, signals) is in :mod:`hydrajax.cli.common`.  Nothing outside this
package imports it; ``python -m hydrajax`` and the ``tuning/*.py`` scripts come in through
:func:`main`.

This package is the edge: it alone turns on float64 (inside ``main``, never at import time)
and starts JAX's CPU backend with one host device per core.  Bad input exits with status 2
after printing exactly one line ``hydrajax: error: ...`` to stderr; ``--debug`` shows the
traceback instead; a ``ValueError`` from the library (an argument out of its range that no
check here caught) is reported the same way.  ``build_parser`` imports only the module of
the command asked for, so a command does not pay for the imports of the others
(``experiments/startup_time.py``).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
from collections.abc import Sequence
from typing import Any

from hydrajax.cli.common import (
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_USAGE,
    PROG,
    CliParser,
    UsageError,
    cpu_cores_as_devices,
    one_line,
    persistent_compilation_cache,
    report_error,
    terminate_like_interrupt,
)

COMMANDS = (
    "fluid",
    "line",
    "simulate",
    "reproduce",
    "sweep",
    "tune",
    "verify",
    "bench",
    "rig",
    "calibrate",
    "export",
    "margins",
)
COMMAND_HELP: dict[str, str] = {
    "fluid": "oil properties at a depth",
    "line": "exact vs modal line response",
    "simulate": "closed-loop run at one depth",
    "reproduce": "paper comparison, Tables 3-4",
    "sweep": "indices vs depth, one batched call",
    "tune": "gradient-tune a controller across depths (writes a gain YAML)",
    "verify": "Monte-Carlo verification of a gain file against specs (exit 0 = specs hold)",
    "bench": "speed / memory benchmark of the closed loop and the tuning gradient",
    "rig": "rig description files: template, show (schema hydrajax.rig/v1)",
    "calibrate": "fit rig-file parameters to logged runs (writes a fitted rig file)",
    "export": "C code (or a linearised state-space model) of a tuned controller",
    "margins": "gain / phase / delay / disk margins of the linearised loop",
}
"""One line per command for ``hydrajax --help`` (each module's parser uses the same)."""


def _add_command(sub: Any, name: str, parents: list[argparse.ArgumentParser]) -> None:
    """Import command ``name``'s module and add its full subparser."""
    module = importlib.import_module(f"hydrajax.cli.{name}")
    getattr(module, f"add_{name}_parser")(sub, parents)


def command_of(argv: Sequence[str]) -> str | None:
    """The command an argument list asks for: its first word that names one, or None."""
    return next((a for a in argv if a in COMMANDS), None)


def build_parser(argv: Sequence[str] | None = None) -> CliParser:
    """The ``hydrajax`` argument parser with its subcommands.

    Args:
        argv: the arguments it will parse.  Only the command they name gets its full
            subparser, so only that command's module (and what it imports: JAX, the
            closed loop, matplotlib, ...) is imported; the others are one-line stubs
            that ``hydrajax --help`` lists.  None: every command in full.
    """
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
    wanted = None if argv is None else command_of(argv)
    for name in COMMANDS:
        if argv is None or name == wanted:
            _add_command(sub, name, [debug_flag])
        else:
            sub.add_parser(name, help=COMMAND_HELP[name], parents=[debug_flag])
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
    persistent_compilation_cache()
    terminate_like_interrupt()
    try:
        words = sys.argv[1:] if argv is None else list(argv)
        args = build_parser(words).parse_args(words)
    except SystemExit as exc:  # argparse: --help (0) or a usage error already printed (2)
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    try:
        return args.handler(args)
    except UsageError as exc:
        if args.debug:
            raise
        return report_error(str(exc))
    except ValueError as exc:
        # The library raises ValueError for a value out of its range (a depth, a duration,
        # a file's content...): input reached it unchecked here, so it is bad input too.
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

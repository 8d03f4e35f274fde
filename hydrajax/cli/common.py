"""What every ``hydrajax`` command shares: the error contract, converters, devices, signals.

Bad input exits with status 2 after printing exactly one line ``hydrajax: error: ...`` to
stderr (``UsageError`` raised anywhere in a command, or argparse's own errors through
``CliParser``); ``--debug`` shows the traceback instead.  SI values are converted to
engineering units (MPa, cSt, GPa, L/min) only here, at the edge, for people; JSON stays SI.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections.abc import Callable
from typing import Any, NoReturn

import numpy as np

from hydrajax.physics import fluid

PROG = "hydrajax"

EXIT_OK = 0
EXIT_FAILURE = 1  # the input was valid but something failed (e.g. the plot file not written)
EXIT_USAGE = 2  # bad command line; same status as argparse's own errors
EXIT_INTERRUPTED = 130  # 128 + SIGINT, what shells report for Ctrl-C (SIGTERM too, see below)

# Engineering units, used only for human-readable output and plots (STYLE 1).
PA_PER_MPA = 1e6
PA_PER_GPA = 1e9
M2_PER_S_PER_CST = 1e-6
M_PER_MM = 1e-3
M3_PER_S_PER_L_PER_MIN = 1e-3 / 60.0

# Oil temperatures accepted (``fluid.TEMPERATURE_RANGE_C``: the MIL-H-5606 service range).
TEMPERATURE_RANGE_C = fluid.TEMPERATURE_RANGE_C


class UsageError(Exception):
    """Bad command-line input found after argparse has run (reported like argparse's own)."""


class CliParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit status 2, no usage dump.

    Subparsers created by ``add_subparsers`` inherit this class, so unknown choices and
    missing arguments of every subcommand are reported the same way.
    """

    def error(self, message: str) -> NoReturn:
        """Print ``hydrajax: error: <message>`` on one line and exit with status 2."""
        self.exit(EXIT_USAGE, f"{PROG}: error: {one_line(message)}\n")


# ----------------------------------------------------------------------------------------
# Validation of single values (argparse ``type=`` converters)
# ----------------------------------------------------------------------------------------


def one_line(message: str) -> str:
    """Collapse a message onto one line (the error contract is exactly one stderr line)."""
    return " ".join(message.split())


def _parse_finite(text: str, meaning: str) -> float:
    """Parse a finite float or raise ArgumentTypeError naming the value and what is allowed."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {meaning}, got {text!r}") from None
    # float() accepts 'nan' and 'inf'; no physical quantity here may be either.
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected {meaning}, got {text!r} (not finite)")
    return value


def finite_number(unit: str) -> Callable[[str], float]:
    """Converter for a finite number in ``unit`` (e.g. a depth, checked further later)."""

    def convert(text: str) -> float:
        return _parse_finite(text, f"a finite number in {unit}")

    return convert


def positive_number(unit: str) -> Callable[[str], float]:
    """Converter for a finite number > 0 in ``unit`` (viscosity, modulus, lengths...)."""

    def convert(text: str) -> float:
        meaning = f"a finite number > 0 in {unit}"
        value = _parse_finite(text, meaning)
        if value <= 0.0:
            raise argparse.ArgumentTypeError(f"expected {meaning}, got {text!r}")
        return value

    return convert


def temperature_c(text: str) -> float:
    """Converter for an oil temperature in degrees C, inside ``TEMPERATURE_RANGE_C``."""
    low, high = TEMPERATURE_RANGE_C
    meaning = f"a temperature from {low:g} to {high:g} degrees C (MIL-H-5606 oil range)"
    value = _parse_finite(text, meaning)
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"expected {meaning}, got {text!r}")
    return value


def mode_count(text: str) -> int:
    """Converter for the number of modal sections n (an integer >= 1)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def frequency_list(text: str) -> tuple[float, ...]:
    """Converter for a comma-separated list of frequencies in Hz, each finite and > 0."""
    allowed = "a comma-separated list of finite frequencies > 0 in Hz, e.g. 10,57.88,100"
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected {allowed}, got {text!r}")
    freqs = []
    for item in text.split(","):
        try:
            value = float(item)
        except ValueError:  # also catches '' from '10,,20' or a trailing comma
            value = math.nan
        if not (math.isfinite(value) and value > 0.0):
            raise argparse.ArgumentTypeError(f"expected {allowed}, got {text!r} (entry {item!r})")
        freqs.append(value)
    return tuple(freqs)


def nonnegative_number(unit: str) -> Callable[[str], float]:
    """Converter for a finite number >= 0 in ``unit`` (noise levels, quantisation steps)."""

    def convert(text: str) -> float:
        meaning = f"a finite number >= 0 in {unit}"
        value = _parse_finite(text, meaning)
        if value < 0.0:
            raise argparse.ArgumentTypeError(f"expected {meaning}, got {text!r}")
        return value

    return convert


def seed_number(text: str) -> int:
    """Converter for a PRNG seed (an integer >= 0)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return value


def positive_int(text: str) -> int:
    """Converter for a count (an integer >= 1): iterations, scenarios, devices."""
    return mode_count(text)


def local_devices(text: str) -> int:
    """argparse type of ``--devices``: an integer from 1 to the local device count."""
    import jax

    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    available = len(jax.devices())
    if not 1 <= n <= available:
        raise argparse.ArgumentTypeError(
            f"expected 1 to {available} (the local devices), got {text!r}; on a CPU, "
            "XLA_FLAGS=--xla_force_host_platform_device_count=N makes N devices"
        )
    return n


# ----------------------------------------------------------------------------------------
# Validation of combinations (after argparse)
# ----------------------------------------------------------------------------------------


def checked_depth_m(depth_m: float, allow_extrapolation: bool) -> float:
    """Depth range check of ``fluid.validate_depth``, re-worded as an error on --depth-m."""
    try:
        return fluid.validate_depth(depth_m, allow_extrapolation=allow_extrapolation)
    except ValueError as exc:
        raise UsageError(f"argument --depth-m: {exc}") from exc


def warn_if_extrapolated(depth_m: float) -> None:
    """One stderr note when the ambient-pressure map is extrapolated (stdout stays clean)."""
    if depth_m > fluid.MAX_DEPTH_M:
        print(
            f"{PROG}: warning: depth {depth_m:g} m is beyond {fluid.MAX_DEPTH_M:g} m; "
            "the ambient-pressure map is extrapolated",
            file=sys.stderr,
        )


def checked_output_path(path: str | None, flag: str, suffix: str) -> str | None:
    """Refuse an output file that cannot be written (wrong suffix, no folder), before computing."""
    if path is None:
        return None
    if not path.lower().endswith(suffix):
        raise UsageError(f"argument {flag}: expected a file name ending in {suffix}, got {path!r}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise UsageError(f"argument {flag}: folder {folder!r} does not exist (path {path!r})")
    # The temp file of the atomic write is created in that folder, so it must be writable.
    if not os.access(folder, os.W_OK):
        raise UsageError(f"argument {flag}: folder {folder!r} is not writable (path {path!r})")
    return path


def checked_plot_path(path: str | None) -> str | None:
    """Refuse a --plot target that cannot be a PNG in an existing folder, before computing."""
    return checked_output_path(path, "--plot", ".png")


# ----------------------------------------------------------------------------------------
# Options shared by the closed-loop commands (simulate, sweep, reproduce)
# ----------------------------------------------------------------------------------------

SENSOR_OPTIONS: dict[str, tuple[str, str, str]] = {
    # option -> (SensorParams field, unit, what it is)
    "--pressure-noise-pa": ("noise_p_pa", "Pa", "std of the port-pressure sensor noise"),
    "--pressure-step-pa": ("quant_p_pa", "Pa", "quantisation step of the pressure A/D"),
    "--position-noise-m": ("noise_x_p_m", "m", "std of the displacement sensor noise"),
    "--position-step-m": ("quant_x_p_m", "m", "quantisation step of the displacement A/D"),
}


def add_sensor_arguments(parser: argparse.ArgumentParser) -> None:
    """Sensor noise / quantisation (``SensorParams``) and the noise seed."""
    for flag, (_field, unit, what) in SENSOR_OPTIONS.items():
        parser.add_argument(
            flag,
            type=nonnegative_number(unit),
            default=0.0,
            metavar="X",
            help=f"{what}, {unit} (default 0: off)",
        )
    parser.add_argument(
        "--seed",
        type=seed_number,
        default=0,
        metavar="N",
        help="seed of the sensor noise (default 0; the same noise sequence for every run)",
    )


def sensors_from_args(args: argparse.Namespace) -> Any:
    """``SensorParams`` of the sensor options, or None when all are 0 (ideal sensors)."""
    values = {
        field: getattr(args, flag[2:].replace("-", "_"))
        for flag, (field, _unit, _what) in SENSOR_OPTIONS.items()
    }
    if not any(values.values()):
        return None
    from hydrajax.control.sensors import SensorParams

    return SensorParams(**values)


def sensors_report(args: argparse.Namespace) -> dict[str, float]:
    """The sensor options as SensorParams field -> value (JSON)."""
    return {
        field: getattr(args, flag[2:].replace("-", "_"))
        for flag, (field, _unit, _what) in SENSOR_OPTIONS.items()
    }


def add_reference_arguments(parser: argparse.ArgumentParser) -> None:
    """--amplitude-n and --frequency-hz of the model.md §12 references (defaults: Tables 3-4)."""
    parser.add_argument(
        "--amplitude-n",
        type=positive_number("N"),
        default=4000.0,
        metavar="A",
        help="reference amplitude A, N (default 4000, Tables 3-4)",
    )
    parser.add_argument(
        "--frequency-hz",
        type=positive_number("Hz"),
        default=0.05,
        metavar="F",
        help="reference frequency, Hz (default 0.05; below 50 Hz, the Nyquist frequency)",
    )


NYQUIST_HZ = 50.0  # of the rig's Ts = 0.01 s


def checked_reference(args: argparse.Namespace) -> None:
    """Refuse a reference frequency the 0.01 s sampling cannot represent."""
    if args.frequency_hz >= NYQUIST_HZ:
        raise UsageError(
            f"argument --frequency-hz: {args.frequency_hz:g} Hz is not below the Nyquist "
            f"frequency {NYQUIST_HZ:g} Hz of Ts = 0.01 s"
        )


def require_finite_results(report: dict[str, Any], inputs: str) -> None:
    """Refuse a report with inf/NaN numbers: accepted but absurd inputs (e.g. nu = 1e300).

    Each input is checked for sign and finiteness alone; only the computation shows whether
    a combination leaves float64's range.  Peaks that were not found are None, not NaN.
    """
    values = np.array(_numbers(report), dtype=float)
    if not np.all(np.isfinite(values)):
        raise UsageError(
            f"{inputs} give non-finite results; check the values and their SI units "
            "(nu in m^2/s, beta_e in Pa, rho in kg/m^3, lengths in m)"
        )


def _numbers(tree: Any) -> list[float]:
    """All numbers in a nested dict/list report, None skipped."""
    if isinstance(tree, dict):
        return [x for v in tree.values() for x in _numbers(v)]
    if isinstance(tree, list | tuple):
        return [x for v in tree for x in _numbers(v)]
    return [] if tree is None else [float(tree)]


def to_json(report: dict[str, Any]) -> str:
    """Strict JSON (no NaN), indented, with each innermost number list kept on one line."""
    text = json.dumps(report, indent=2, allow_nan=False)
    # Innermost lists hold only numbers ([re, im] pairs, matrix rows): join their lines, or
    # a 3-frequency response would take 60 lines.
    return _INNER_LIST.sub(lambda m: "[" + " ".join(m.group(1).split()) + "]", text)


_INNER_LIST = re.compile(r"\[([^\[\]{}\"]*)\]")


def add_depth_arguments(parser: argparse.ArgumentParser, *, required: bool) -> None:
    """--depth-m, --temperature-c, --allow-extrapolation (shared by fluid and line)."""
    parser.add_argument(
        "--depth-m",
        type=finite_number("m"),
        required=required,
        metavar="Z",
        help=f"working depth below the surface, m (0 to {fluid.MAX_DEPTH_M:g})",
    )
    parser.add_argument(
        "--temperature-c",
        type=temperature_c,
        default=fluid.T_REF_C if required else None,
        metavar="T",
        help=f"oil temperature, degrees C (default {fluid.T_REF_C:g})",
    )
    parser.add_argument(
        "--allow-extrapolation",
        action="store_true",
        help=f"allow depths beyond {fluid.MAX_DEPTH_M:g} m (extrapolated pressure map)",
    )


def report_error(message: str) -> int:
    """Print the one-line error contract to stderr and return the usage status."""
    print(f"{PROG}: error: {one_line(message)}", file=sys.stderr)
    return EXIT_USAGE


def persistent_compilation_cache() -> str | None:
    """Keep compiled programs on disk between runs (a second ``hydrajax tune`` loads its
    programs instead of compiling them).

    ``HYDRAJAX_CACHE=off`` disables it, ``HYDRAJAX_CACHE=DIR`` moves it; JAX's own
    ``JAX_COMPILATION_CACHE_DIR`` wins if set.  Default ``~/.cache/hydrajax/xla`` (or under
    ``XDG_CACHE_HOME``), the folder the test suite uses too.  The key is XLA's (program,
    flags, versions), so a changed program never loads a stale entry.  Returns the folder
    (None: off).  Call after JAX is imported, before anything compiles.
    """
    import jax

    choice = os.environ.get("HYDRAJAX_CACHE", "")
    if choice == "off":
        return None
    folder = os.environ.get("JAX_COMPILATION_CACHE_DIR") or choice
    if not folder:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        folder = os.path.join(base, "hydrajax", "xla")
    jax.config.update("jax_compilation_cache_dir", folder)
    # Every program, however small: a quick robust tune compiles 357 programs, 344 of them
    # under 0.5 s, and with a 0.5 s threshold its second run still spent 34.9 s compiling
    # those (experiments/second_tune_compile.py).
    if "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS" not in os.environ:
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    return folder


COLLECTIVE_TIMEOUT_FLAGS: tuple[str, ...] = (
    "--xla_cpu_collective_call_warn_stuck_timeout_seconds=60",
    "--xla_cpu_collective_call_terminate_timeout_seconds=1800",
)
"""XLA's CPU collectives (the all-reduce of a sharded loss) abort the whole process when one
device thread is 40 s late (defaults 20 s warn / 40 s terminate).  On a shared machine a
starved core is late that long: it killed a robust PI job at iteration ~110 (three heavy
processes on 2 cores) and a robust EABC job at iteration 89 (two), "Termination timeout
for all reduce ... of 40 seconds exceeded".  The CLI raises both limits: a late thread then
costs time, not the job.  Set either flag in XLA_FLAGS to choose your own."""


SPARE_EXECUTE_THREADS = 2
"""Threads beyond one per device in XLA's CPU execute pool when the CLI adds devices
(``PJRT_NPROC``, read by ``xla::DefaultThreadPoolSize``; by default the pool has one thread
per core, i.e. exactly one per device here).  2-device main jobs hung at 0 % CPU four
times (three with nothing else of ours running); the native stacks of two of
them (gdb) showed both pool threads blocked: one running device 0's half of a
sharded program, which sat in its all-reduce waiting for device 1's half, the other
launching the next program and waiting for a slot of device 1's in-flight limit (32),
whose holders were queued for a pool thread.  With spare threads the queued work still
runs.  Only a mitigation: the hang never reproduced on demand (a 2-device stress script
ran 220 iterations without it)."""


def cpu_cores_as_devices() -> None:
    """Start JAX's CPU backend with one host device per usable core and with the fast-loop
    compiler options (the CLI's default).

    ``tune`` and ``sweep`` shard their independent runs over the local devices
    (``--devices``, default: as many as useful), so on a CPU each core runs its share of
    the trajectories: measured 2.5x on the main job's value-and-grad on 2 cores
    (``experiments/main_job_speedup.py``).  No device flag is added if XLA_FLAGS already
    sets ``--xla_force_host_platform_device_count`` (``=1`` turns this off) or on a
    one-core machine.  With the devices come :data:`COLLECTIVE_TIMEOUT_FLAGS` (unless
    XLA_FLAGS sets them), so a starved core does not abort a sharded job, and an execute
    pool of cores + :data:`SPARE_EXECUTE_THREADS` threads (unless ``PJRT_NPROC`` or
    ``NPROC`` is set), against the hang described there.  Always added
    (unless XLA_FLAGS sets the same options): ``hydrajax.xla_flags.FAST_CPU_LOOP_FLAGS``,
    which compile each time loop as one function.  Nothing changes if a backend
    has already started (the flags are read once, when JAX creates its CPU client); other
    platforms (GPU) ignore them.
    """
    from hydrajax.xla_flags import with_fast_cpu_loops

    flags = os.environ.get("XLA_FLAGS")
    added: list[str] = []
    pool = None
    if "xla_force_host_platform_device_count" not in (flags or ""):
        try:
            cores = len(os.sched_getaffinity(0))
        except AttributeError:  # not on Linux
            cores = os.cpu_count() or 1
        if cores > 1:
            added = [f"--xla_force_host_platform_device_count={cores}"]
            added += [f for f in COLLECTIVE_TIMEOUT_FLAGS if f.split("=")[0] not in (flags or "")]
            if "PJRT_NPROC" not in os.environ and "NPROC" not in os.environ:
                pool = str(cores + SPARE_EXECUTE_THREADS)
    os.environ["XLA_FLAGS"] = with_fast_cpu_loops(" ".join([flags or "", *added]).strip())
    if pool is not None:
        os.environ["PJRT_NPROC"] = pool
    try:
        import jax

        jax.devices()  # the CPU client reads XLA_FLAGS and PJRT_NPROC once, when it starts
    finally:
        # Leave the environment as it was: a process this one starts (a test's subprocess
        # after an in-process ``main``, a benchmark worker) chooses its own devices.
        if flags is None:
            del os.environ["XLA_FLAGS"]
        else:
            os.environ["XLA_FLAGS"] = flags
        if pool is not None:
            del os.environ["PJRT_NPROC"]


def _raise_interrupt(signum: int, frame: Any) -> NoReturn:
    raise KeyboardInterrupt(f"signal {signum}")


def terminate_like_interrupt() -> None:
    """Make SIGTERM (a batch system's stop, ``kill PID``) act like Ctrl-C.

    ``sweep`` then writes its finished part and exits 130.  Python runs the handler between
    bytecodes, so a signal that arrives inside one compiled XLA call takes effect when that
    call returns.  ``tune`` replaces this for its run with ``hydrajax.interrupt``'s handlers,
    which only request a stop: a ``KeyboardInterrupt`` raised wherever Python happens to be
    can be dropped (inside a garbage-collection callback) or tear down a compile, and a
    tuning job must checkpoint a point it can resume exactly.  Only the main thread may
    install handlers; elsewhere (an embedding application) the default is kept.
    """
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise_interrupt)

"""Command-line edge of hydrajax: oil properties and pipeline frequency responses.

Subcommands (``hydrajax --help`` and ``hydrajax <command> --help`` list every option):

* ``fluid``: oil properties at a working depth (SPEC 1) and the dissipation number of the
  default line (SPEC 2, Table 2);
* ``line``: exact vs modal frequency response of one line in the eq. (1) causality
  [P_d, Q_u] = H [P_u, Q_d], its first resonance and the modal DC gain, optionally a Bode plot;
* ``simulate``, ``reproduce``, ``sweep``, ``tune``: closed-loop commands, each in its own
  module (``cli_simulate``, ``cli_reproduce``, ``cli_sweep``, ``cli_tune``).

This module is the edge of the package: it alone turns on float64 (inside ``main``, never at
import time) and it alone converts SI values to engineering units (MPa, cSt, GPa, L/min) for
people.  JSON output stays in SI.  Bad input exits with status 2 after printing exactly one
line ``hydrajax: error: ...`` to stderr; ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

import jax
import numpy as np

from hydrajax.physics import fluid, line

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

# Oil temperatures accepted: the MIL-H-5606 service range of the 10# oil class that
# fluid.py's temperature law is fitted to; far outside it the exponential fit is meaningless.
TEMPERATURE_RANGE_C = (-54.0, 135.0)

# Dense grid used to locate the first resonance: the same 6001 points as tests/test_line.py,
# so the reported peak does not depend on which frequencies the user asked for.
PEAK_GRID_POINTS = 6001
PEAK_GRID_START_HZ = 1.0
# Bode plot: log grid from 0.5 Hz to a few times the first resonance.
PLOT_START_HZ = 0.5
PLOT_PEAK_MULTIPLE = 4.0

# Entries of the eq. (1) matrix [P_d, Q_u] = H [P_u, Q_d], by JSON key.
TRANSFER_ENTRIES: dict[str, tuple[int, int]] = {
    "pd_pu": (0, 0),
    "pd_qd": (0, 1),
    "qu_pu": (1, 0),
    "qu_qd": (1, 1),
}


class UsageError(Exception):
    """Bad command-line input found after argparse has run (reported like argparse's own)."""


class CliParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit status 2, no usage dump.

    Subparsers created by ``add_subparsers`` inherit this class, so unknown choices and
    missing arguments of every subcommand are reported the same way.
    """

    def error(self, message: str) -> NoReturn:
        """Print ``hydrajax: error: <message>`` on one line and exit with status 2."""
        self.exit(EXIT_USAGE, f"{PROG}: error: {_one_line(message)}\n")


# ----------------------------------------------------------------------------------------
# Validation of single values (argparse ``type=`` converters)
# ----------------------------------------------------------------------------------------


def _one_line(message: str) -> str:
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


def checked_plot_path(path: str | None) -> str | None:
    """Refuse a --plot target that cannot be a PNG in an existing folder, before computing."""
    if path is None:
        return None
    if not path.lower().endswith(".png"):
        raise UsageError(f"argument --plot: expected a file name ending in .png, got {path!r}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise UsageError(f"argument --plot: folder {folder!r} does not exist (path {path!r})")
    # The temp file of the atomic write is created in that folder, so it must be writable.
    if not os.access(folder, os.W_OK):
        raise UsageError(f"argument --plot: folder {folder!r} is not writable (path {path!r})")
    return path


@dataclass(frozen=True)
class FluidChoice:
    """The fluid a ``line`` run uses and where it came from.

    Attributes:
        props: the fluid properties (SI).
        depth_m: working depth, m, or None when all properties were given directly.
        temperature_c: oil temperature, degrees C (None with the direct properties).
        overrides: the property options given on top of a depth, e.g. ("--nu",).
    """

    props: fluid.FluidProps
    depth_m: float | None = None
    temperature_c: float | None = None
    overrides: tuple[str, ...] = ()

    def source(self, degree_c: str = "degC") -> str:
        """'depth 4500 m, 2 degC' or 'given properties' (``degree_c`` lets plots use °C)."""
        if self.depth_m is None:
            return "given properties"
        note = f", {' '.join(self.overrides)} given" if self.overrides else ""
        # Keep the extrapolation visible wherever the run is described, not only on stderr.
        if self.depth_m > fluid.MAX_DEPTH_M:
            note += ", extrapolated"
        return f"depth {self.depth_m:g} m, {self.temperature_c:g} {degree_c}{note}"


def line_fluid(args: argparse.Namespace) -> FluidChoice:
    """Fluid of ``hydrajax line``: from --depth-m (any of --nu/--beta-e/--rho override it)
    or else given directly by all three of --nu, --beta-e, --rho.

    Raises:
        UsageError: depth out of range, or neither a depth nor all three properties.
    """
    direct = {"--nu": args.nu, "--beta-e": args.beta_e, "--rho": args.rho}
    if args.depth_m is not None:
        depth = checked_depth_m(args.depth_m, args.allow_extrapolation)
        warn_if_extrapolated(depth)
        temp = fluid.T_REF_C if args.temperature_c is None else args.temperature_c
        # SPEC 1: every property may be overridden directly, also on top of a depth.
        props = fluid.fluid_at_depth(
            depth, temp, nu_m2_per_s=args.nu, beta_e_pa=args.beta_e, rho_kg_per_m3=args.rho
        )
        overridden = tuple(name for name, value in direct.items() if value is not None)
        return FluidChoice(props, depth, temp, overridden)
    missing = [name for name, value in direct.items() if value is None]
    if missing:
        given = [name for name in direct if name not in missing]
        got = f"got only {' '.join(given)}" if given else "got neither"
        raise UsageError(
            f"argument {missing[0] if given else '--depth-m'}: required ({got}); "
            "give --depth-m Z, or all three of --nu N --beta-e B --rho R"
        )
    # Temperature only enters through the depth model: refuse it rather than ignore it.
    if args.temperature_c is not None:
        raise UsageError(
            f"argument --temperature-c: {args.temperature_c:g} degC has no effect with --nu "
            "--beta-e --rho given directly; use it with --depth-m"
        )
    props = fluid.fluid_at_depth(
        0.0, nu_m2_per_s=args.nu, beta_e_pa=args.beta_e, rho_kg_per_m3=args.rho
    )
    return FluidChoice(props)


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


# ----------------------------------------------------------------------------------------
# Computations (SI in, plain Python / numpy out)
# ----------------------------------------------------------------------------------------


def fluid_report(props: fluid.FluidProps) -> dict[str, float]:
    """Fluid properties and the default line's Dn, SI, with the JSON keys of ``fluid``."""
    const = line.line_constants(props, line.LineGeometry())
    return {
        "p_amb_pa": float(props.p_amb_pa),
        "nu_m2_per_s": float(props.nu_m2_per_s),
        "beta_e_pa": float(props.beta_e_pa),
        "rho_kg_per_m3": float(props.rho_kg_per_m3),
        "c_m_per_s": float(props.c_m_per_s),
        "dissipation_number": float(const.dissipation_number),
    }


def transfer_pair(
    freq_hz: np.ndarray, const: line.LineConstants, modal: line.ModalLine
) -> tuple[np.ndarray, np.ndarray]:
    """Exact and modal eq. (1) matrices at s = j 2 pi f, each complex (len(f), 2, 2)."""
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    return np.asarray(line.exact_transfer_eq1(s, const)), np.asarray(line.modal_transfer(s, modal))


def peak_grid_hz(const: line.LineConstants) -> np.ndarray:
    """Uniform grid up to c/(2 l), the first anti-resonance of the lossless line.

    The first resonance (lossless c/(4 l), lower with friction) lies below it.  The grid must be
    uniform because ``line.first_peak`` refines with a parabola of the local spacing.
    """
    f_end = float(const.c_m_per_s / (2.0 * const.length_m))
    # A very long line would put c/(2 l) under 1 Hz: start lower then, never past the end.
    return np.linspace(min(PEAK_GRID_START_HZ, 0.01 * f_end), f_end, PEAK_GRID_POINTS)


def _pairs(values: np.ndarray) -> list[list[float]]:
    """Complex vector -> JSON-friendly [[re, im], ...]."""
    return [[float(v.real), float(v.imag)] for v in values]


def _finite_or_none(value: float) -> float | None:
    """NaN (no peak found) becomes JSON null, so the output stays strict JSON."""
    return value if math.isfinite(value) else None


def line_report(
    const: line.LineConstants, modal: line.ModalLine, freq_hz: Sequence[float]
) -> dict[str, Any]:
    """Everything ``hydrajax line --json`` prints.

    Args:
        const: line constants (fluid + geometry).
        modal: eq. (1) modal line built from ``const``.
        freq_hz: requested frequencies, Hz.

    Returns:
        dict with ``freq_hz``; ``exact``/``modal`` (entry key -> [[re, im]] per frequency);
        ``first_peak_hz``/``first_peak_gain`` of |P_d/P_u| (dense grid; None if no peak);
        ``dc_modal`` (2x2 nested list, SI).
    """
    freqs = np.asarray(freq_hz, dtype=float)
    grid = peak_grid_hz(const)
    # One evaluation per model for both the requested points and the peak grid.
    exact_all, modal_all = transfer_pair(np.concatenate([freqs, grid]), const, modal)
    report: dict[str, Any] = {"freq_hz": [float(f) for f in freqs]}
    for name, h in (("exact", exact_all), ("modal", modal_all)):
        report[name] = {
            key: _pairs(h[: freqs.size, i, j]) for key, (i, j) in TRANSFER_ENTRIES.items()
        }
    peaks = {
        name: line.first_peak(grid, np.abs(h[freqs.size :, 0, 0]))
        for name, h in (("exact", exact_all), ("modal", modal_all))
    }
    report["first_peak_hz"] = {name: _finite_or_none(p[0]) for name, p in peaks.items()}
    report["first_peak_gain"] = {name: _finite_or_none(p[1]) for name, p in peaks.items()}
    # + 0.0 turns the -0.0 of the exact zero entry into 0.0 for people reading it.
    report["dc_modal"] = (np.asarray(line.modal_dc_gain(modal), dtype=float) + 0.0).tolist()
    return report


def to_json(report: dict[str, Any]) -> str:
    """Strict JSON (no NaN), indented, with each innermost number list kept on one line."""
    text = json.dumps(report, indent=2, allow_nan=False)
    # Innermost lists hold only numbers ([re, im] pairs, matrix rows): join their lines, or
    # a 3-frequency response would take 60 lines.
    return _INNER_LIST.sub(lambda m: "[" + " ".join(m.group(1).split()) + "]", text)


_INNER_LIST = re.compile(r"\[([^\[\]{}\"]*)\]")


# ----------------------------------------------------------------------------------------
# Human-readable output (engineering units)
# ----------------------------------------------------------------------------------------


def format_fluid(report: dict[str, float], header: str) -> str:
    """Aligned table of a ``fluid_report`` in MPa, cSt, GPa, kg/m^3, m/s."""
    geom = line.LineGeometry()
    rows = [
        ("ambient pressure", "p_amb", report["p_amb_pa"] / PA_PER_MPA, ".3f", "MPa"),
        ("kinematic viscosity", "nu", report["nu_m2_per_s"] / M2_PER_S_PER_CST, ".2f", "cSt"),
        ("effective bulk modulus", "beta_e", report["beta_e_pa"] / PA_PER_GPA, ".4f", "GPa"),
        ("density", "rho", report["rho_kg_per_m3"], ".1f", "kg/m^3"),
        ("speed of sound", "c", report["c_m_per_s"], ".1f", "m/s"),
        ("dissipation number", "Dn", report["dissipation_number"], ".5f", ""),
    ]
    lines = [header]
    for label, symbol, value, fmt, unit in rows:
        lines.append(f"  {label:<24}{symbol:<8}{value:>12{fmt}}  {unit}".rstrip())
    d_mm = float(geom.diameter_m) / M_PER_MM
    lines.append(f"  (Dn of the default line: d = {d_mm:g} mm, l = {float(geom.length_m):g} m)")
    return "\n".join(lines)


def describe_line(
    choice: FluidChoice, const: line.LineConstants, geometry: line.LineGeometry
) -> str:
    """One-line summary of fluid and geometry in engineering units (tables, plot titles)."""
    p = choice.props
    return (
        f"{choice.source()}: nu {float(p.nu_m2_per_s) / M2_PER_S_PER_CST:.1f} cSt, "
        f"beta_e {float(p.beta_e_pa) / PA_PER_GPA:.3f} GPa, "
        f"rho {float(p.rho_kg_per_m3):.1f} kg/m^3; "
        f"d {float(geometry.diameter_m) / M_PER_MM:g} mm, l {float(geometry.length_m):g} m, "
        f"Dn {float(const.dissipation_number):.4f}"
    )


def _peak_text(freq: float | None, gain: float | None) -> str:
    """'57.88 Hz, gain 4.548' or a note that the grid held no interior maximum."""
    if freq is None or gain is None:
        return "no resonance below c/(2 l)"
    return f"{freq:.2f} Hz, gain {gain:.4g}"


def format_line(report: dict[str, Any], summary: str, n_modes: int, method: str) -> str:
    """Table of |P_d/P_u| exact vs modal at the requested frequencies, then peaks and DC."""
    lines = [summary, f"modal model: n = {n_modes} modes, method {method}", ""]
    lines.append(
        f"{'f (Hz)':>10}  {'|Pd/Pu| exact':>14}  {'|Pd/Pu| modal':>14}  {'modal/exact-1':>14}"
    )
    for k, f in enumerate(report["freq_hz"]):
        ex = abs(complex(*report["exact"]["pd_pu"][k]))
        mo = abs(complex(*report["modal"]["pd_pu"][k]))
        rel = f"{100.0 * (mo / ex - 1.0):+.2f} %" if ex > 0.0 else "n/a"
        lines.append(f"{f:>10.3f}  {ex:>14.4f}  {mo:>14.4f}  {rel:>14}")
    peak_f, peak_g = report["first_peak_hz"], report["first_peak_gain"]
    lines.append("")
    lines.append(f"first peak of |Pd/Pu|, exact: {_peak_text(peak_f['exact'], peak_g['exact'])}")
    modal_line = f"first peak of |Pd/Pu|, modal: {_peak_text(peak_f['modal'], peak_g['modal'])}"
    # The relative peak shift is the figure of merit of SPEC 2 (2.5 % for jw, n >= 4).
    if peak_f["exact"] is not None and peak_f["modal"] is not None:
        modal_line += f" (frequency {100.0 * (peak_f['modal'] / peak_f['exact'] - 1.0):+.2f} %)"
    lines.append(modal_line)
    dc = report["dc_modal"]
    lines.append(
        f"modal DC matrix: [[{dc[0][0]:.6g}, {dc[0][1]:.6g} Pa s/m^3], "
        f"[{dc[1][0]:.6g} m^3/(Pa s), {dc[1][1]:.6g}]]"
    )
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------
# Plot
# ----------------------------------------------------------------------------------------


def plot_grid_hz(report: dict[str, Any], const: line.LineConstants) -> np.ndarray:
    """Log grid from 0.5 Hz to a few times the first resonance, covering every requested f.

    It has as many points as ``line_report`` evaluated (requested + peak grid): JAX compiles
    each eager operation once per shape, so the same length reuses those ~130 compilations
    (about 1.5 s on a laptop-class CPU) instead of repeating them.
    """
    peak = report["first_peak_hz"]["exact"]
    # Without a resonance, show up to c/l (twice the peak grid) instead.
    top = PLOT_PEAK_MULTIPLE * peak if peak is not None else float(const.c_m_per_s / const.length_m)
    freqs = report["freq_hz"]
    start = min(PLOT_START_HZ, 0.8 * min(freqs))
    stop = max(top, 1.25 * max(freqs))
    return np.geomspace(start, stop, len(freqs) + PEAK_GRID_POINTS)


def save_figure_atomically(fig: Any, path: str) -> None:
    """Write a PNG to a temp file in the target folder, then rename it over ``path``.

    A reader never sees a half-written file, and a failure leaves any old file intact.
    """
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".hydrajax-", suffix=".png", dir=folder)
    try:
        with os.fdopen(fd, "wb") as handle:
            fig.savefig(handle, format="png", dpi=120)
        # mkstemp creates the file 0600; give it the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def plot_title(
    choice: FluidChoice,
    const: line.LineConstants,
    geometry: line.LineGeometry,
    method: str,
    n_modes: int,
) -> str:
    """Two-line figure title: the fluid, then the line and the model compared."""
    p = choice.props
    fluid_text = (
        f"{choice.source('°C')}:  $\\nu$ = {float(p.nu_m2_per_s) / M2_PER_S_PER_CST:.1f} cSt,  "
        f"$\\beta_e$ = {float(p.beta_e_pa) / PA_PER_GPA:.3f} GPa,  "
        f"$\\rho$ = {float(p.rho_kg_per_m3):.1f} kg/m$^3$"
    )
    line_text = (
        f"line d = {float(geometry.diameter_m) / M_PER_MM:g} mm, l = {float(geometry.length_m):g} m"
        f" (Dn = {float(const.dissipation_number):.4f}):  exact vs modal, n = {n_modes} modes"
        f" ({method})"
    )
    return f"{fluid_text}\n{line_text}"


def _peak_label(name: str, shown: str, report: dict[str, Any]) -> str:
    """Legend text with the first resonance, e.g. 'exact: first peak 57.88 Hz, 4.548'.

    Args:
        name: model key in the report ("exact" or "modal").
        shown: how the legend names the model.
        report: output of ``line_report``.
    """
    freq, gain = report["first_peak_hz"][name], report["first_peak_gain"][name]
    if freq is None or gain is None:
        return f"{shown}: no resonance below c/(2 l)"
    return f"{shown}: first peak {freq:.2f} Hz, {gain:.4g}"


def plot_line(
    path: str,
    report: dict[str, Any],
    const: line.LineConstants,
    modal: line.ModalLine,
    title: str,
) -> None:
    """Bode magnitude of exact vs modal |P_d/P_u| (dB) and |Q_u/P_u| ((L/min)/MPa).

    Args:
        path: PNG file to write (atomically).
        report: output of ``line_report`` (requested points and peaks are taken from it).
        const: line constants.
        modal: the modal line of the report.
        title: figure title (see ``plot_title``).
    """
    # Figure + Agg canvas directly: no pyplot global state, no display needed.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    grid = plot_grid_hz(report, const)
    curves = dict(zip(("exact", "modal"), transfer_pair(grid, const, modal), strict=True))
    asked = np.asarray(report["freq_hz"])
    # SI m^3/(s Pa) -> (L/min)/MPa: the Q/P gain of this line is then of order 1.
    q_scale = PA_PER_MPA / M3_PER_S_PER_L_PER_MIN

    fig = Figure(figsize=(8.5, 7.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax_p, ax_q = fig.subplots(2, 1, sharex=True)
    styles = {"exact": ("black", "-", "o"), "modal": ("tab:orange", "--", "s")}
    for name, h in curves.items():
        color, dash, marker = styles[name]
        shown = name if name == "exact" else f"modal (n = {modal.n_modes})"
        label = _peak_label(name, shown, report)
        ax_p.semilogx(grid, 20 * np.log10(np.abs(h[:, 0, 0])), dash, color=color, label=label)
        ax_q.loglog(grid, q_scale * np.abs(h[:, 1, 0]), dash, color=color, label=name)
        # Markers at the requested frequencies, taken from the report (the plot shows what
        # was printed); hollow so that both models stay visible where they agree.
        pd_pu = np.array([complex(*v) for v in report[name]["pd_pu"]])
        qu_pu = np.array([complex(*v) for v in report[name]["qu_pu"]])
        marks = {"linestyle": "none", "marker": marker, "mfc": "none", "mec": color, "ms": 7}
        ax_p.semilogx(asked, 20 * np.log10(np.abs(pd_pu)), label=f"{name} at requested f", **marks)
        ax_q.loglog(asked, q_scale * np.abs(qu_pu), **marks)
        peak = report["first_peak_hz"][name]
        if peak is not None:
            for ax in (ax_p, ax_q):
                ax.axvline(peak, color=color, lw=0.8, ls=":")
    ax_p.set_ylabel(r"$|P_d\,/\,P_u|$  (dB)")
    ax_q.set_ylabel(r"$|Q_u\,/\,P_u|$  ((L/min)/MPa)")
    ax_q.set_xlabel("frequency  f  (Hz)")
    ax_p.set_title(r"blocked-end pressure ratio $P_d/P_u$ (eq. 1, $Q_d$ = 0)", fontsize=10)
    ax_q.set_title(r"inlet flow per inlet pressure $Q_u/P_u$ ($Q_d$ = 0)", fontsize=10)
    for ax in (ax_p, ax_q):
        ax.grid(True, which="major", alpha=0.5)
        ax.grid(True, which="minor", alpha=0.15)
        ax.set_xlim(grid[0], grid[-1])
    # "best": a fixed corner hides the markers when the resonance is weak (high viscosity).
    ax_p.legend(loc="best", fontsize=9)
    ax_q.legend(loc="best", fontsize=9)
    fig.suptitle(title, fontsize=10)
    save_figure_atomically(fig, path)


# ----------------------------------------------------------------------------------------
# Subcommands
# ----------------------------------------------------------------------------------------


def run_fluid(args: argparse.Namespace) -> int:
    """``hydrajax fluid``: oil properties at a depth (SPEC 1)."""
    depth = checked_depth_m(args.depth_m, args.allow_extrapolation)
    warn_if_extrapolated(depth)
    props = fluid.fluid_at_depth(depth, args.temperature_c)
    report = fluid_report(props)
    require_finite_results(report, f"--depth-m {depth:g} --temperature-c {args.temperature_c:g}")
    if args.json:
        print(to_json(report))
    else:
        header = f"{PROG} fluid at depth {depth:g} m, {args.temperature_c:g} degC"
        print(format_fluid(report, header))
    return EXIT_OK


def run_line(args: argparse.Namespace) -> int:
    """``hydrajax line``: exact vs modal eq. (1) response, first resonance, modal DC gain."""
    # All input checks first, so a bad --plot path fails before any computation.
    plot_path = checked_plot_path(args.plot)
    choice = line_fluid(args)
    geometry = line.LineGeometry(diameter_m=args.diameter_m, length_m=args.length_m)
    const = line.line_constants(choice.props, geometry)
    modal = line.modal_line_eq1(const, args.modes, args.method)
    report = line_report(const, modal, args.freq_hz)
    p = choice.props
    require_finite_results(
        report,
        f"--nu {float(p.nu_m2_per_s):g} --beta-e {float(p.beta_e_pa):g} "
        f"--rho {float(p.rho_kg_per_m3):g} --length-m {args.length_m:g} "
        f"--diameter-m {args.diameter_m:g}",
    )
    summary = describe_line(choice, const, geometry)
    if args.json:
        print(to_json(report))
    else:
        print(format_line(report, summary, args.modes, args.method))
    if plot_path is not None:
        title = plot_title(choice, const, geometry, args.method, args.modes)
        try:
            plot_line(plot_path, report, const, modal, title)
        except OSError as exc:  # disk full, folder removed meanwhile...: name the target
            raise OSError(f"argument --plot: cannot write {plot_path!r}: {exc}") from exc
        # Keep stdout pure JSON under --json; otherwise say where the figure went.
        if not args.json:
            print(f"plot written to {plot_path}")
    return EXIT_OK


# ----------------------------------------------------------------------------------------
# Parser and entry point
# ----------------------------------------------------------------------------------------


def _add_depth_arguments(parser: argparse.ArgumentParser, *, required: bool) -> None:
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
        dest="command", required=True, metavar="{fluid,line,simulate,reproduce,sweep,tune,bench}"
    )

    p_fluid = sub.add_parser("fluid", parents=[debug_flag], help="oil properties at a depth")
    _add_depth_arguments(p_fluid, required=True)
    p_fluid.add_argument("--json", action="store_true", help="print SI values as JSON")
    p_fluid.set_defaults(handler=run_fluid)

    geom = line.LineGeometry()
    p_line = sub.add_parser("line", parents=[debug_flag], help="exact vs modal line response")
    _add_depth_arguments(p_line, required=False)
    p_line.add_argument(
        "--nu", type=positive_number("m^2/s"), metavar="N", help="kinematic viscosity, m^2/s"
    )
    p_line.add_argument(
        "--beta-e", type=positive_number("Pa"), metavar="B", help="effective bulk modulus, Pa"
    )
    p_line.add_argument(
        "--rho", type=positive_number("kg/m^3"), metavar="R", help="density, kg/m^3"
    )
    p_line.add_argument(
        "--length-m",
        type=positive_number("m"),
        default=float(geom.length_m),
        metavar="L",
        help=f"line length, m (default {float(geom.length_m):g})",
    )
    p_line.add_argument(
        "--diameter-m",
        type=positive_number("m"),
        default=float(geom.diameter_m),
        metavar="D",
        help=f"inner diameter, m (default {float(geom.diameter_m):g})",
    )
    p_line.add_argument(
        "--modes", type=mode_count, required=True, metavar="n", help="modal sections n >= 1"
    )
    p_line.add_argument(
        "--method", choices=line.MODAL_METHODS, required=True, help="alpha/beta method (SPEC 2)"
    )
    p_line.add_argument(
        "--freq-hz", type=frequency_list, required=True, metavar="F1,F2,...", help="frequencies, Hz"
    )
    p_line.add_argument("--json", action="store_true", help="print SI values as JSON")
    p_line.add_argument("--plot", metavar="FILE.png", help="write a Bode magnitude plot")
    p_line.set_defaults(handler=run_line)

    # Closed-loop commands live in their own modules (imported here: they import this one).
    from hydrajax.cli_reproduce import add_reproduce_parser
    from hydrajax.cli_simulate import add_simulate_parser
    from hydrajax.cli_sweep import add_sweep_parser

    add_simulate_parser(sub, [debug_flag])
    add_reproduce_parser(sub, [debug_flag])
    add_sweep_parser(sub, [debug_flag])
    from hydrajax.cli_tune import add_tune_parser

    add_tune_parser(sub, [debug_flag])
    from hydrajax.cli_bench import add_bench_parser

    add_bench_parser(sub, [debug_flag])
    return parser


def report_error(message: str) -> int:
    """Print the one-line error contract to stderr and return the usage status."""
    print(f"{PROG}: error: {_one_line(message)}", file=sys.stderr)
    return EXIT_USAGE


def cpu_cores_as_devices() -> None:
    """Let JAX's CPU backend start with one host device per usable core (the CLI's default).

    ``tune`` and ``sweep`` shard their independent runs over the local devices
    (``--devices``, default: as many as useful), so on a CPU each core runs its share of
    the trajectories: measured 2.5x on the main job's value-and-grad on 2 cores
    (``experiments/main_job_speedup.py``).  Nothing changes if XLA_FLAGS already sets
    ``--xla_force_host_platform_device_count`` (``=1`` turns this off) or if a backend
    has already started (the flag is read once, when JAX creates its CPU client).  Other
    platforms (GPU) ignore the flag.
    """
    flags = os.environ.get("XLA_FLAGS", "")
    if "xla_force_host_platform_device_count" in flags:
        return
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    if cores > 1:
        flag = f"--xla_force_host_platform_device_count={cores}"
        os.environ["XLA_FLAGS"] = f"{flags} {flag}".strip()


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``hydrajax``.

    Args:
        argv: arguments without the program name; ``None`` reads ``sys.argv[1:]``.

    Returns:
        Exit status: 0 success, 1 runtime failure (e.g. plot not writable), 2 bad input;
        ``tune`` also returns 130 when interrupted (a partial result is written).
    """
    cpu_cores_as_devices()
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
        print(f"{PROG}: error: {_one_line(str(exc))}", file=sys.stderr)
        return EXIT_FAILURE
    except Exception as exc:  # a bug, not bad input: one line, and how to see the traceback
        if args.debug:
            raise
        print(
            f"{PROG}: internal error in {args.command}: {type(exc).__name__}: "
            f"{_one_line(str(exc))} (rerun with --debug for the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAILURE


def _raise_interrupt(signum: int, frame: Any) -> NoReturn:
    raise KeyboardInterrupt(f"signal {signum}")


def terminate_like_interrupt() -> None:
    """Make SIGTERM (a batch system's stop, ``kill PID``) act like Ctrl-C.

    ``tune`` and ``sweep`` then write their checkpoint / finished part and exit 130.  Python
    runs the handler between bytecodes, so a signal that arrives inside one compiled XLA call
    takes effect when that call returns (one tuning iteration: seconds).  Only the main thread
    may install handlers; elsewhere (an embedding application) the default is kept.
    """
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise_interrupt)


if __name__ == "__main__":
    raise SystemExit(main())

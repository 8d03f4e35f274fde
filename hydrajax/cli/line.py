"""``hydrajax line``: exact vs modal response of one line (eq. 1), first resonance, DC gain.

The eq. (1) causality [P_d, Q_u] = H [P_u, Q_d]; optionally a Bode plot.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hydrajax import plotting
from hydrajax.cli.common import (
    EXIT_OK,
    M2_PER_S_PER_CST,
    M3_PER_S_PER_L_PER_MIN,
    M_PER_MM,
    PA_PER_GPA,
    PA_PER_MPA,
    UsageError,
    add_depth_arguments,
    checked_depth_m,
    checked_plot_path,
    frequency_list,
    mode_count,
    positive_number,
    require_finite_results,
    to_json,
    warn_if_extrapolated,
)
from hydrajax.physics import fluid, line
from hydrajax.physics.plant import DEFAULT_TRUTH_METHOD, DEFAULT_TRUTH_MODES
from hydrajax.schema import finite_or_none

# Dense grid used to locate the first resonance: the same 6001 points as tests/test_line.py,
# so the reported peak does not depend on which frequencies the user asked for.
PEAK_GRID_POINTS = 6001
PEAK_GRID_START_HZ = 1.0
# Defaults: the plant's own lines (plant.DEFAULT_TRUTH_MODES, PlantParams.modal_method) and a
# table around the first resonance (~36-58 Hz at 0-11,000 m).
DEFAULT_MODES = DEFAULT_TRUTH_MODES
DEFAULT_METHOD = DEFAULT_TRUTH_METHOD  # = PlantParams.modal_method (tests/test_cli.py)
DEFAULT_FREQ_HZ = "1,10,50,100"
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


def frequency_range(text: str) -> tuple[float, float]:
    """argparse type of ``--freq-range``: 'F1:F2' in Hz, 0 < F1 < F2, both finite."""
    allowed = "F1:F2 in Hz with 0 < F1 < F2, e.g. 1:500"
    parts = text.split(":")
    try:
        low, high = (float(x) for x in parts) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        low = high = math.nan
    if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
        raise argparse.ArgumentTypeError(f"expected {allowed}, got {text!r}")
    return low, high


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
        # model.md §1: every property may be overridden directly, also on top of a depth.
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
    # NaN (no peak found) becomes JSON null, so the output stays strict JSON.
    report["first_peak_hz"] = {name: finite_or_none(p[0]) for name, p in peaks.items()}
    report["first_peak_gain"] = {name: finite_or_none(p[1]) for name, p in peaks.items()}
    # + 0.0 turns the -0.0 of the exact zero entry into 0.0 for people reading it.
    report["dc_modal"] = (np.asarray(line.modal_dc_gain(modal), dtype=float) + 0.0).tolist()
    return report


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
    # The relative peak shift is the figure of merit for the modal lines (model.md §3; 2.5 %
    # asked of jw at n >= 4).
    if peak_f["exact"] is not None and peak_f["modal"] is not None:
        modal_line += f" (frequency {100.0 * (peak_f['modal'] / peak_f['exact'] - 1.0):+.2f} %)"
    lines.append(modal_line)
    dc = report["dc_modal"]
    lines.append(
        f"modal DC matrix: [[{dc[0][0]:.6g}, {dc[0][1]:.6g} Pa s/m^3], "
        f"[{dc[1][0]:.6g} m^3/(Pa s), {dc[1][1]:.6g}]]"
    )
    return "\n".join(lines)


def plot_grid_hz(
    report: dict[str, Any],
    const: line.LineConstants,
    freq_range: tuple[float, float] | None = None,
) -> np.ndarray:
    """Log grid from 0.5 Hz to a few times the first resonance, covering every requested f.

    ``freq_range`` (Hz, from ``--freq-range``) replaces those bounds.

    It has as many points as ``line_report`` evaluated (requested + peak grid): JAX compiles
    each eager operation once per shape, so the same length reuses those ~130 compilations
    (about 1.5 s on a laptop-class CPU) instead of repeating them.
    """
    peak = report["first_peak_hz"]["exact"]
    # Without a resonance, show up to c/l (twice the peak grid) instead.
    top = PLOT_PEAK_MULTIPLE * peak if peak is not None else float(const.c_m_per_s / const.length_m)
    freqs = report["freq_hz"]
    if freq_range is not None:
        start, stop = freq_range
    else:
        start = min(PLOT_START_HZ, 0.8 * min(freqs))
        stop = max(top, 1.25 * max(freqs))
    return np.geomspace(start, stop, len(freqs) + PEAK_GRID_POINTS)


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
    """Legend text with the first resonance in the axis' unit, e.g. 'exact: first peak
    57.88 Hz, 13.16 dB (x4.548)'.

    Args:
        name: model key in the report ("exact" or "modal").
        shown: how the legend names the model.
        report: output of ``line_report``.
    """
    freq, gain = report["first_peak_hz"][name], report["first_peak_gain"][name]
    if freq is None or gain is None:
        return f"{shown}: no resonance below c/(2 l)"
    return f"{shown}: first peak {freq:.2f} Hz, {20.0 * math.log10(gain):.2f} dB (x{gain:.4g})"


def plot_line(
    path: str,
    report: dict[str, Any],
    const: line.LineConstants,
    modal: line.ModalLine,
    title: str,
    freq_range: tuple[float, float] | None = None,
) -> None:
    """Bode plot of exact vs modal P_d/P_u (magnitude in dB, phase in degrees) and
    |Q_u/P_u| ((L/min)/MPa).

    Args:
        path: PNG file to write (atomically).
        report: output of ``line_report`` (requested points and peaks are taken from it).
        const: line constants.
        modal: the modal line of the report.
        title: figure title (see ``plot_title``).
        freq_range: (low, high) Hz of the plot; None: 0.5 Hz to 4x the first resonance.
    """
    grid = plot_grid_hz(report, const, freq_range)
    curves = dict(zip(("exact", "modal"), transfer_pair(grid, const, modal), strict=True))
    asked = np.asarray(report["freq_hz"])
    # SI m^3/(s Pa) -> (L/min)/MPa: the Q/P gain of this line is then of order 1.
    q_scale = PA_PER_MPA / M3_PER_S_PER_L_PER_MIN

    fig = plotting.figure((8.5, 9.5))
    ax_p, ax_ph, ax_q = fig.subplots(3, 1, sharex=True)
    styles = {"exact": ("black", "-", "o"), "modal": ("tab:orange", "--", "s")}
    for name, h in curves.items():
        color, dash, marker = styles[name]
        shown = name if name == "exact" else f"modal (n = {modal.n_modes})"
        label = _peak_label(name, shown, report)
        ax_p.semilogx(grid, 20 * np.log10(np.abs(h[:, 0, 0])), dash, color=color, label=label)
        phase = np.degrees(np.unwrap(np.angle(h[:, 0, 0])))
        ax_ph.semilogx(grid, phase, dash, color=color, label=shown)
        ax_q.loglog(grid, q_scale * np.abs(h[:, 1, 0]), dash, color=color, label=name)
        # Markers at the requested frequencies, taken from the report (the plot shows what
        # was printed); hollow so that both models stay visible where they agree.
        pd_pu = np.array([complex(*v) for v in report[name]["pd_pu"]])
        qu_pu = np.array([complex(*v) for v in report[name]["qu_pu"]])
        marks = {"linestyle": "none", "marker": marker, "mfc": "none", "mec": color, "ms": 7}
        ax_p.semilogx(asked, 20 * np.log10(np.abs(pd_pu)), label=f"{name} at requested f", **marks)
        # The requested points on the unwrapped curve: the curve's phase at those f.
        ax_ph.semilogx(asked, np.interp(np.log(asked), np.log(grid), phase), **marks)
        ax_q.loglog(asked, q_scale * np.abs(qu_pu), **marks)
        peak = report["first_peak_hz"][name]
        if peak is not None:
            for ax in (ax_p, ax_ph, ax_q):
                ax.axvline(peak, color=color, lw=0.8, ls=":")
    ax_p.set_ylabel(r"$|P_d\,/\,P_u|$  (dB)")
    ax_ph.set_ylabel(r"$\angle P_d\,/\,P_u$  (deg)")
    ax_ph.set_title(r"phase of $P_d/P_u$ (unwrapped)", fontsize=10)
    ax_q.set_ylabel(r"$|Q_u\,/\,P_u|$  ((L/min)/MPa)")
    ax_q.set_xlabel("frequency  f  (Hz)")
    ax_p.set_title(r"blocked-end pressure ratio $P_d/P_u$ (eq. 1, $Q_d$ = 0)", fontsize=10)
    ax_q.set_title(r"inlet flow per inlet pressure $Q_u/P_u$ ($Q_d$ = 0)", fontsize=10)
    for ax in (ax_p, ax_ph, ax_q):
        ax.grid(True, which="major", alpha=0.5)
        ax.grid(True, which="minor", alpha=0.15)
        ax.set_xlim(grid[0], grid[-1])
    # "best": a fixed corner hides the markers when the resonance is weak (high viscosity).
    ax_p.legend(loc="best", fontsize=9)
    ax_ph.legend(loc="best", fontsize=9)
    ax_q.legend(loc="best", fontsize=9)
    fig.suptitle(title, fontsize=10)
    plotting.save(fig, path, dpi=120)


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
            plot_line(plot_path, report, const, modal, title, args.freq_range)
        except OSError as exc:  # disk full, folder removed meanwhile...: name the target
            raise OSError(f"argument --plot: cannot write {plot_path!r}: {exc}") from exc
        # Keep stdout pure JSON under --json; otherwise say where the figure went.
        if not args.json:
            print(f"plot written to {plot_path}")
    return EXIT_OK


def add_line_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``line`` subcommand (handler: :func:`run_line`)."""
    geom = line.LineGeometry()
    p_line = sub.add_parser("line", parents=parents, help="exact vs modal line response")
    add_depth_arguments(p_line, required=False)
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
        "--modes",
        type=mode_count,
        default=DEFAULT_MODES,
        metavar="n",
        help=f"modal sections n >= 1 (default {DEFAULT_MODES}, the plant's)",
    )
    p_line.add_argument(
        "--method",
        choices=line.MODAL_METHODS,
        default=DEFAULT_METHOD,
        help=f"alpha/beta method (model.md §3; default {DEFAULT_METHOD}, the plant's)",
    )
    p_line.add_argument(
        "--freq-hz",
        type=frequency_list,
        default=frequency_list(DEFAULT_FREQ_HZ),
        metavar="F1,F2,...",
        help=f"frequencies of the table, Hz (default {DEFAULT_FREQ_HZ})",
    )
    p_line.add_argument(
        "--freq-range",
        type=frequency_range,
        metavar="F1:F2",
        help="frequency range of the plot, Hz (default 0.5 Hz to 4x the first resonance)",
    )
    p_line.add_argument("--json", action="store_true", help="print SI values as JSON")
    p_line.add_argument(
        "--plot", metavar="FILE.png", help="write a Bode plot (magnitude, phase, inlet flow)"
    )
    p_line.set_defaults(handler=run_line)

"""``hydrajax fluid``: oil properties at a working depth (model.md §1) and the default line's Dn."""

from __future__ import annotations

import argparse
from typing import Any

from hydrajax.cli.common import (
    EXIT_OK,
    M2_PER_S_PER_CST,
    M_PER_MM,
    PA_PER_GPA,
    PA_PER_MPA,
    PROG,
    add_depth_arguments,
    checked_depth_m,
    require_finite_results,
    to_json,
    warn_if_extrapolated,
)
from hydrajax.physics import fluid, line


def add_fluid_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``fluid`` subcommand (handler: :func:`run_fluid`)."""
    p_fluid = sub.add_parser("fluid", parents=parents, help="oil properties at a depth")
    add_depth_arguments(p_fluid, required=True)
    p_fluid.add_argument("--json", action="store_true", help="print SI values as JSON")
    p_fluid.set_defaults(handler=run_fluid)


REPORT_KEYS = (
    "p_amb_pa",
    "nu_m2_per_s",
    "beta_e_pa",
    "rho_kg_per_m3",
    "c_m_per_s",
    "dissipation_number",
)


def _report_arrays(props: fluid.FluidProps) -> dict[str, Any]:
    const = line.line_constants(props, line.LineGeometry())
    values = (
        props.p_amb_pa,
        props.nu_m2_per_s,
        props.beta_e_pa,
        props.rho_kg_per_m3,
        props.c_m_per_s,
        const.dissipation_number,
    )
    return dict(zip(REPORT_KEYS, values, strict=True))


def fluid_report(props: fluid.FluidProps) -> dict[str, float]:
    """Fluid properties and the default line's Dn, SI, with the JSON keys of ``fluid``."""
    return {k: float(v) for k, v in _report_arrays(props).items()}


def _depth_report(depth_m: Any, temperature_c: Any) -> dict[str, Any]:
    return _report_arrays(fluid.fluid_at_depth(depth_m, temperature_c))


def depth_report(depth_m: float, temperature_c: float) -> dict[str, float]:
    """``fluid_report`` at a depth, as one compiled program.

    The same arithmetic as the eager ``fluid_report(fluid_at_depth(...))``, but JAX
    compiles one small program instead of one per operation: measured 2.6 s -> ~0.1 s
    of a cold ``hydrajax fluid`` (``experiments/startup_time.py``).
    """
    import jax

    values = jax.jit(_depth_report)(depth_m, temperature_c)
    # jit returns the dict with sorted keys: keep the report's order (the JSON's).
    return {k: float(values[k]) for k in REPORT_KEYS}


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


def run_fluid(args: argparse.Namespace) -> int:
    """``hydrajax fluid``: oil properties at a depth (model.md §1)."""
    depth = checked_depth_m(args.depth_m, args.allow_extrapolation)
    warn_if_extrapolated(depth)
    report = depth_report(depth, args.temperature_c)
    require_finite_results(report, f"--depth-m {depth:g} --temperature-c {args.temperature_c:g}")
    if args.json:
        print(to_json(report))
    else:
        header = f"{PROG} fluid at depth {depth:g} m, {args.temperature_c:g} degC"
        print(format_fluid(report, header))
    return EXIT_OK

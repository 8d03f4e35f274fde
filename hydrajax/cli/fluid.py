"""``hydrajax fluid``: oil properties at a working depth (SPEC 1) and the default line's Dn."""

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

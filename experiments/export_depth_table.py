"""Depth in the exported C controller: tabulate the front end, or compute it in C?

Depth enters the controller only through the assumed oil, and the oil only through the
front-end matrices (Phi, Gamma_prev, Gamma_now of ``estimator.frontend_matrices``) and
the lines' DC resistance.  Computing them in C means porting the line model (complex
Bessel-function ratios by series and Hankel expansions, the modal fit) and a matrix
exponential of the 27 x 27 augmented system (Pade with scaling and squaring): a second
implementation of the most delicate code in hydrajax.  Tabulating them over depth and
interpolating linearly needs none of it; this script measures what the interpolation
costs in accuracy and memory, for grid steps of 1000, 500, 250 and 125 m (4500 m, where
the ambient-pressure map changes slope, is always a node):

1. the matrices: at every segment midpoint (the worst place for linear interpolation),
   max |M_interp - M_exact| / max |M_exact| per matrix (per input column for the Gammas);
2. the command: JAX closed-loop runs (sine, sensor noise) at three midpoints per grid, each
   replayed through the exported C code built with that grid: max |u_C - u_JAX| / u_max
   and max |F_C - F_JAX| / (A1 P_s), the C code interpolating, the JAX controller exact.

Writes experiments/results/export/depth_table.md and .json.

    python experiments/export_depth_table.py [--controllers efabc,eabc,pi]
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import tempfile

from hydrajax.xla_flags import use_fast_cpu_loops

use_fast_cpu_loops()

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))

from export_provenance import stamp, stamp_lines  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax.cli.export import depth_grid  # noqa: E402
from hydrajax.export import codegen, parity, runtime  # noqa: E402
from hydrajax.export import tables as tables_mod  # noqa: E402

OUT = ROOT / "experiments" / "results" / "export"
STEPS_M = (1000, 500, 250, 125)
PROBE_NEAR_M = (1000.0, 6000.0, 10000.0)  # the replayed midpoints: shallow, deep, deepest


def _interp(table: np.ndarray, grid: np.ndarray, depth: float) -> np.ndarray:
    i = min(int(np.searchsorted(grid, depth, side="right")) - 1, grid.size - 2)
    t = (depth - grid[i]) / (grid[i + 1] - grid[i])
    return (1.0 - t) * table[i] + t * table[i + 1]


def _rel(approx: np.ndarray, exact: np.ndarray, per_column: bool) -> float:
    if per_column:
        return float(np.max(np.max(np.abs(approx - exact), axis=0) / np.max(np.abs(exact), axis=0)))
    return float(np.max(np.abs(approx - exact)) / np.max(np.abs(exact)))


def matrix_errors(params, grid: np.ndarray, tables) -> dict[str, float]:
    mids = 0.5 * (grid[:-1] + grid[1:])
    worst = {"phi": 0.0, "gamma_prev": 0.0, "gamma_now": 0.0, "line_resistance": 0.0}
    where = dict.fromkeys(worst, 0.0)
    for d in mids:
        model = tables_mod.model_at_depth(params, None, float(d))
        phi, gp, gn, _, _ = tables_mod._matrices(params, model)
        res = float(tables_mod._line_resistance(model))
        errs = {
            "phi": _rel(_interp(tables.phi, grid, d), np.asarray(phi), False),
            "gamma_prev": _rel(_interp(tables.gamma_prev, grid, d), np.asarray(gp), True),
            "gamma_now": _rel(_interp(tables.gamma_now, grid, d), np.asarray(gn), True),
            "line_resistance": (
                abs(_interp(tables.line_resistance_pa_s_per_m3, grid, d) - res) / res
                if res
                else 0.0
            ),
        }
        for k, v in errs.items():
            if v > worst[k]:
                worst[k], where[k] = v, float(d)
    return {
        **{f"{k}_rel": v for k, v in worst.items()},
        **{f"{k}_at_m": v for k, v in where.items()},
    }


def command_errors(params, grid: np.ndarray, tables) -> list[dict[str, float]]:
    mids = 0.5 * (grid[:-1] + grid[1:])
    probes = sorted({float(mids[np.argmin(np.abs(mids - p))]) for p in PROBE_NEAR_M})
    with tempfile.TemporaryDirectory() as tmp:
        codegen.write_c(tmp, tables, codegen.provenance(params, None, None, None, grid))
        ctrl = runtime.CController.build(tmp)
        out = []
        for d in probes:
            run = parity.jax_run(params, None, d, "sine")
            e = parity.replay_errors(ctrl, run, params, tables)
            out.append({"depth_m": d, "u_rel": e.u_rel, "force_rel": e.force_rel})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--controllers", default="efabc,eabc,pi")
    args = ap.parse_args()
    info = stamp("experiments/export_depth_table.py")
    results = []
    for step in STEPS_M:
        grid = depth_grid(f"0:11000:{step}")
        row = {"step_m": step, "nodes": int(grid.size)}
        for kind in args.controllers.split(","):
            params = gains_io.load_gains(ROOT / f"tuning/results/tuned_{kind}.yaml").params
            tables = tables_mod.export_tables(params, None, grid)
            nz = tables.phi.shape[1]
            row["table_bytes"] = int(grid.size * (nz * nz + 6 * nz + 1) * 8)
            row[kind] = {
                "matrices": matrix_errors(params, grid, tables),
                "commands": command_errors(params, grid, tables),
            }
            worst_u = max(c["u_rel"] for c in row[kind]["commands"])
            print(f"step {step} m, {kind}: worst u error {worst_u:.3g} u_max", flush=True)
        results.append(row)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "depth_table.json").write_text(
        json.dumps({"stamp": info, "results": results}, indent=2) + "\n"
    )
    kinds = args.controllers.split(",")
    lines = ["# Exported controller: the front-end table over depth", "", *stamp_lines(info)]
    lines += [
        "Linear interpolation of the front-end matrices between tabulated depths, against",
        "the matrices computed at the depth itself (`hydrajax.export.tables`).  Matrix",
        "errors: worst segment midpoint, max |M_interp - M_exact| / max |M_exact| (per input",
        "column for the Gammas).  Command errors: JAX closed-loop sine runs with sensor noise",
        "at three midpoints, replayed through the C code built with that grid.",
        "",
        "| step (m) | nodes | table (kB) | controller | Phi | Gamma_prev | Gamma_now | "
        "line R | max abs(u_C - u_JAX) / u_max | max abs(F_C - F_JAX) / (A1 P_s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in results:
        for kind in kinds:
            m, c = row[kind]["matrices"], row[kind]["commands"]
            lines.append(
                f"| {row['step_m']} | {row['nodes']} | {row['table_bytes'] / 1024:.0f} | {kind} | "
                f"{m['phi_rel']:.2e} | {m['gamma_prev_rel']:.2e} | {m['gamma_now_rel']:.2e} | "
                f"{m['line_resistance_rel']:.2e} | {max(x['u_rel'] for x in c):.2e} | "
                f"{max(x['force_rel'] for x in c):.2e} |"
            )
    probes = [
        f"{row['step_m']} m grid: "
        + ", ".join(f"{x['depth_m']:g}" for x in row[kinds[0]]["commands"])
        for row in results
    ]
    lines += ["", "Replayed midpoints (m): " + "; ".join(probes), ""]
    (OUT / "depth_table.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT / 'depth_table.md'}")


if __name__ == "__main__":
    main()

"""How many RK4 substeps per 10 ms period does the plant need?  (model.md §6)

For each depth (0, 4500, 11,000 m) and each candidate substep count n, the 20 s standard
open-loop command is simulated at n and at 4n substeps; the maximum force difference over
the sampled trajectory is the error estimate of the n-substep run.  The targets (model.md §6):
default <= 1e-4 * 4000 N = 0.4 N, "reference" <= 1e-6 * 4000 N = 4 mN.

Writes experiments/results/substep_study.{csv,md}.
Run:  python experiments/substep_study.py
"""

from __future__ import annotations

import csv
import io
import pathlib

import jax
import numpy as np

jax.config.update("jax_enable_x64", True)

from hydrajax import files  # noqa: E402
from hydrajax.excitation import standard_command_ma  # noqa: E402
from hydrajax.physics.plant import (  # noqa: E402
    DEFAULT_TRUTH_METHOD,
    DEFAULT_TRUTH_MODES,
    plant_params_at_depth,
)
from hydrajax.simulate import (  # noqa: E402
    DEFAULT_SUBSTEPS,
    REFERENCE_SUBSTEPS,
    SimConfig,
    simulate_open_loop,
)

DEPTHS_M = (0.0, 4500.0, 11000.0)
CANDIDATES = (20, 25, 30, 32, 35, 40, 60, 80, 120, 160)
OUT = pathlib.Path(__file__).parent / "results"


def force_error_n(depth_m: float, n_substeps: int) -> float:
    params = plant_params_at_depth(depth_m)
    u = standard_command_ma(20.0)
    coarse = simulate_open_loop(params, u, SimConfig(n_substeps=n_substeps))
    fine = simulate_open_loop(params, u, SimConfig(n_substeps=4 * n_substeps))
    return float(np.max(np.abs(np.asarray(coarse.outputs.force_n - fine.outputs.force_n))))


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    rows = []
    for n in CANDIDATES:
        errs = [force_error_n(z, n) for z in DEPTHS_M]
        rows.append((n, 0.01 / n * 1e3, *errs))
        print(
            f"n={n:4d} dt={0.01 / n * 1e3:.4f} ms  max|dF| = " + "  ".join(f"{e:.3e}" for e in errs)
        )
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(["n_substeps", "dt_ms", *[f"max_force_err_n_{int(z)}m" for z in DEPTHS_M]])
    w.writerows(rows)
    files.write_text(OUT / "substep_study.csv", buf.getvalue())
    lines = [
        "| substeps per 10 ms | dt (ms) | "
        + " | ".join(f"max dF vs 4x finer, {int(z)} m (N)" for z in DEPTHS_M)
        + " |",
        "|---|---|" + "---|" * len(DEPTHS_M),
    ]
    for n, dt, *errs in rows:
        mark = (
            " (default)"
            if n == DEFAULT_SUBSTEPS
            else " (reference)"
            if n == REFERENCE_SUBSTEPS
            else ""
        )
        lines.append(f"| {n}{mark} | {dt:.4f} | " + " | ".join(f"{e:.2e}" for e in errs) + " |")
    text = (
        f"20 s standard open-loop command, {DEFAULT_TRUTH_MODES}-mode "
        f"`{DEFAULT_TRUTH_METHOD}` lines "
        "(the truth plant's default), float64. Targets: default <= 0.4 N, "
        "reference <= 4e-3 N.\n\n" + "\n".join(lines) + "\n"
    )
    files.write_text(OUT / "substep_study.md", text)
    print(text)


if __name__ == "__main__":
    main()

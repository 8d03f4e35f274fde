"""Depth sweep of the shipped and tuned EFABC gains: 45 depths, sine and square, batched.

Compares the `baseline` preset with the tuned gains of the main job (if present) over
0..11,000 m in 250 m steps, plus a beta_e mismatch grid for the baseline.

Writes experiments/results/depth_sweep/{sweep.csv,sweep.png} and
experiments/results/depth_sweep_beta/{sweep.csv,sweep.png}.
Run:  python experiments/depth_sweep.py
"""

from __future__ import annotations

import pathlib
import time

import jax
import numpy as np

jax.config.update("jax_enable_x64", True)

from hydrajax import gains_io  # noqa: E402
from hydrajax.studies import sweep  # noqa: E402

HERE = pathlib.Path(__file__).parent
TUNED = HERE.parent / "tuning" / "results" / "nominal" / "tuned_efabc.yaml"
DEPTHS_M = np.arange(0.0, 11000.0 + 1.0, 250.0)


def main() -> None:
    sets = {"baseline efabc": gains_io.load_preset("baseline", "efabc")}
    if TUNED.exists():
        sets["tuned efabc"] = gains_io.load_gains(TUNED).params
    results = {}
    for label, params in sets.items():
        t0 = time.perf_counter()
        results[label] = sweep.sweep(params, DEPTHS_M)
        print(f"{label}: {len(DEPTHS_M)} depths x 2 references in {time.perf_counter() - t0:.1f} s")
    for p in sweep.write_sweep(results, str(HERE / "results" / "depth_sweep")):
        print("wrote", p)
    t0 = time.perf_counter()
    beta = sweep.sweep(
        sets["baseline efabc"], DEPTHS_M[::4], ("sine",), "beta_scale", [0.8, 1.0, 1.25]
    )
    print(f"beta grid: {len(DEPTHS_M[::4])} x 3 in {time.perf_counter() - t0:.1f} s")
    for p in sweep.write_sweep(
        {"baseline efabc": beta}, str(HERE / "results" / "depth_sweep_beta")
    ):
        print("wrote", p)


if __name__ == "__main__":
    main()

"""The numbers behind hydrajax.health's thresholds.

    python experiments/health_thresholds.py

1. The issue's rig (63 mm bore, Table 2's rod ratio, 10 m lines, 21 MPa, 0 m): the tuned
   and the baseline EFABC on a 5 s sine, one run each (``hydrajax.run(plant=...)``).
2. The shipped gains on the paper's rig: baseline PI / EABC / EFABC and tuned EABC /
   EFABC at 0 / 4500 / 11,000 m, sine and square, 20 s, one batched call per kind; the
   largest value of each health number over these 30 runs (how far inside the thresholds
   healthy runs are), and the verdicts of the same runs cut to shorter horizons (a run of
   horizon T is the first T seconds of the 20 s run: the loop is causal).

Writes ``experiments/results/health_thresholds.md``.
"""

from __future__ import annotations

import math
import pathlib
import sys

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

import hydrajax  # noqa: E402
from hydrajax import files, gains_io, health  # noqa: E402
from hydrajax._pytree import broadcast_batch  # noqa: E402
from hydrajax.physics.cylinder import CylinderParams  # noqa: E402
from hydrajax.physics.line import LineGeometry  # noqa: E402
from hydrajax.physics.valve import ValveParams  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "experiments" / "results" / "health_thresholds.md"
TUNED = {k: ROOT / f"tuning/results/nominal/tuned_{k}.yaml" for k in ("eabc", "efabc")}
DEPTHS_M = (0.0, 4500.0, 11000.0)
HORIZONS_S = (2.0, 3.0, 5.0, 10.0, 11.0, 12.0, 20.0)
NUMBERS = ("error_rms_n", "peak_amplitude_n", "saturated_fraction", "estimate_rms_n")


def issue_rig() -> hydrajax.PlantParams:
    a1 = math.pi * 0.0315**2
    ratio = float(CylinderParams().a2_m2 / CylinderParams().a1_m2)
    return hydrajax.plant_params_at_depth(
        0.0,
        cylinder=CylinderParams(a1_m2=a1, a2_m2=a1 * ratio),
        line=LineGeometry(length_m=10.0),
        valve=ValveParams(p_supply_pa=21e6),
    )


def issue_section() -> list[str]:
    lines = [
        "## The issue's rig, 5 s sine (0 m)",
        "",
        "| gains | M_e (N) | saturated samples | error RMS 4-5 s (N) | line (N at Hz) | "
        "estimate RMS (N) | healthy | reasons |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, kw in (
        ("tuned EFABC", {"gains": TUNED["efabc"]}),
        ("baseline EFABC", {"controller": "efabc"}),
    ):
        r = hydrajax.run(plant=issue_rig(), reference="sine", duration_s=5.0, **kw)
        n = r.health.numbers
        lines.append(
            f"| {label} | {r.metrics['M_e_n']:.1f} | {int(np.sum(r.trajectory.saturated))} of "
            f"{r.trajectory.t_s.shape[0]} | {n['error_rms_n']:.4g} | "
            f"{n['peak_amplitude_n']:.4g} at {n['peak_hz']:g} | {n['estimate_rms_n']:.4g} | "
            f"{r.health.healthy} | {'; '.join(r.health.reasons) or '-'} |"
        )
    return lines


def shipped_runs() -> dict[str, object]:
    refs = [hydrajax.make_reference(r, 20.0) for r in ("sine", "square") for _ in DEPTHS_M]
    ref = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *refs)
    plants = jax.vmap(hydrajax.plant_params_at_depth)(jnp.asarray(DEPTHS_M * 2))
    sets = {f"baseline {k}": gains_io.load_preset("baseline", k) for k in ("pi", "eabc", "efabc")}
    sets.update({f"tuned {k}": gains_io.load_gains(p).params for k, p in TUNED.items()})
    out = {}
    for name, ctrl in sets.items():
        out[name] = jax.device_get(
            hydrajax.simulate_closed_loop_batch(plants, broadcast_batch(ctrl, 6), ref)
        )
        print(f"{name}: done", file=sys.stderr, flush=True)
    return out


def shipped_section(runs: dict[str, object]) -> list[str]:
    cases = [f"{r} {d:g} m" for r in ("sine", "square") for d in DEPTHS_M]
    worst = {k: 0.0 for k in NUMBERS}
    lines = ["## Shipped gains on the paper's rig, 20 s", ""]
    for traj in runs.values():
        for h in health.verdicts(jax.vmap(health.health_arrays)(traj)):
            for k in NUMBERS:
                worst[k] = max(worst[k], h.numbers[k])
    lines.append(
        "Largest over the 30 runs: "
        + ", ".join(f"{k} {v:.3g}" for k, v in worst.items())
        + " (thresholds at A = 4 kN: 100 N, 40 N, 0.2, 100 N)."
    )
    lines += [
        "",
        "## The same runs cut to shorter horizons: the unhealthy ones",
        "",
        "| horizon (s) | unhealthy runs |",
        "|---|---|",
    ]
    for horizon in HORIZONS_S:
        k = int(round(horizon / 0.01))
        sick = []
        for name, traj in runs.items():
            cut = jax.tree_util.tree_map(lambda x, k=k: x[:, :k], traj)
            verdicts = health.verdicts(jax.vmap(health.health_arrays)(cut))
            for case, h in zip(cases, verdicts, strict=True):
                if not h.healthy:
                    sick.append(f"{name} {case}: {'; '.join(h.reasons)}")
        lines.append(f"| {horizon:g} | {'<br>'.join(sick) or 'none'} |")
    return lines


def main() -> int:
    lines = [
        "# Health thresholds against runs (`python experiments/health_thresholds.py`)",
        "",
        *issue_section(),
        "",
        *shipped_section(shipped_runs()),
        "",
        "Horizons of 1.5 s or less are judged on divergence and saturation only (the judged "
        "window lies within 1 s of the start); none saturates.",
        "",
    ]
    files.write_text(OUT, "\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())

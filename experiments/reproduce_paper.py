"""Reproduce the paper's comparison (section 5.4, Tables 3-4) with two gain sets.

* ``baseline``: the hydrajax working gains (the dataclass defaults, chosen by
  experiments/baseline_gains.py);
* ``paper_literal``: the gains printed in section 5.4 (PI kp = 0.002 mA/N, ki = 0.005;
  EABC / EFABC k1 = 5e5, k2 = 1.1e5, w0 = 10 rad/s, full velocity term kappa = 1), which
  are expected to limit-cycle at Ts = 0.01 s (model.md §9-10).  What they actually do is
  measured here.

Each set runs PI, EABC and EFABC at 0 / 4500 / 11,000 m on the square and sine references
(one jitted, vmapped call per controller, ``hydrajax.studies.reproduce.run_comparison``) and writes
tables, a CSV and figures to ``<out>/<set>/``; with both sets (the default) a top-level
``<out>/README.md`` embeds their Table 3/4 analogues and the limit-cycle diagnostics.

Run:  python experiments/reproduce_paper.py [--out experiments/results/reproduce]
                                            [--gains-set baseline|paper_literal]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import time

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402

from hydrajax import files  # noqa: E402
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams  # noqa: E402
from hydrajax.gains_io import load_preset  # noqa: E402
from hydrajax.physics.plant import DEFAULT_TRUTH_METHOD, DEFAULT_TRUTH_MODES  # noqa: E402
from hydrajax.studies import reproduce  # noqa: E402

GAIN_SETS = ("baseline", "paper_literal")
DEFAULT_OUT = pathlib.Path(__file__).parent / "results" / "reproduce"
DEPTHS_M = reproduce.PAPER_DEPTHS_M
# A run counts as oscillating if the sine error std over its last 5 s exceeds 5 % of A
# (the settling band), as in the figures of hydrajax.studies.reproduce.
OSCILLATION_SIGMA_N = reproduce.OSCILLATION_SIGMA_N


def load_gain_sets(name: str) -> tuple[dict[str, ControllerParams], str]:
    """The shipped YAML preset ``name`` for every controller kind.

    Returns:
        (gain set by kind, where it came from).
    """
    if name not in GAIN_SETS:
        raise ValueError(f"unknown gain set {name!r}; choose one of {GAIN_SETS}")
    loaded = {k: load_preset(name, k) for k in CONTROLLER_KINDS}
    return loaded, f"hydrajax/presets/{name}_<kind>.yaml via hydrajax.gains_io.load_preset"


def _k_range(result: dict, name: str, field: str) -> tuple[float, float]:
    vals = [
        np.asarray(getattr(result["trajectories"][name][ref], field))
        for ref in result["references"]
    ]
    v = np.concatenate([x.ravel() for x in vals])
    v = v[np.isfinite(v)]
    return float(v.min()), float(v.max())


def _falling_overshoot_pct(result: dict, name: str, d: int) -> float:
    """Overshoot after the square's falling edge, (-min F - A)/A in % over the second phase.

    Table 3 looks only at the first (rising) phase; the falling edge is a 2 A step.
    """
    tr = result["trajectories"][name]["square"]
    second = tr.t_s[d] >= reproduce.square_phase_s(result["duration_s"])
    if not np.any(second):
        return float("nan")
    return float((-np.min(tr.force_n[d][second]) - reproduce.AMPLITUDE_N) / reproduce.AMPLITUDE_N)


def behaviour_notes(result: dict) -> list[str]:
    """Measured statements about each controller (oscillation, saturation, gains in use)."""
    notes = []
    phase = reproduce.square_phase_s(result["duration_s"])
    tail = reproduce.TAIL_S
    for name in reproduce.ordered_names(result):
        label = reproduce.controller_label(name)
        parts = []
        for d, depth in enumerate(result["depths_m"]):
            diag = result["diagnostics"][name]["sine"]
            if not bool(result["finite"][name]["sine"]["true"][d]):
                parts.append(f"{depth:,.0f} m: diverged")
                continue
            sig = float(diag["tail_sigma_n"][d])
            sat = 100.0 * float(diag["saturated_frac"][d])
            sat_sq = 100.0 * float(result["diagnostics"][name]["square"]["saturated_frac"][d])
            t_s = reproduce.format_value(
                "t_s_s", result["metrics"][name]["square"]["true"]["t_s_s"][d], True, phase
            )
            fall = 100.0 * _falling_overshoot_pct(result, name, d)
            if sig > OSCILLATION_SIGMA_N:
                what = (
                    f"**oscillates** (sine error std over the last {tail:g} s {sig:.0f} N at "
                    f"{float(diag['tail_dominant_hz'][d]):.1f} Hz, command std "
                    f"{float(diag['u_tail_sigma_ma'][d]):.2f} mA"
                )
            else:
                what = f"no sustained oscillation (sine error std over the last {tail:g} s "
                what += f"{sig:.1f} N"
            parts.append(
                f"{depth:,.0f} m: {what}; saturated {sat:.0f} % (sine) / {sat_sq:.0f} % "
                f"(square) of samples; square t_s {t_s} s, overshoot after the falling edge "
                f"{fall:+.0f} %)"
            )
        notes.append(f"- **{label}**: " + "; ".join(parts) + ".")
        if name == "efabc":
            k1 = _k_range(result, name, "k1f_per_s")
            k2 = _k_range(result, name, "k2f_per_s")
            g = result["gain_sets"][name]
            notes.append(
                f"  EFABC gains actually used (eq. 36 after the [k_min, k_max] clip): "
                f"k1f in [{k1[0]:.3g}, {k1[1]:.3g}] 1/s, k2f in [{k2[0]:.3g}, {k2[1]:.3g}] 1/s "
                f"(k1 = {float(g.backstepping.k1_per_s):.3g}, k2 = "
                f"{float(g.backstepping.k2_per_s):.3g} 1/s configured)."
            )
    return notes


def readme_text(results: dict[str, dict], sources: dict[str, str], walls: dict) -> str:
    """Top-level README: both gain sets' Table 3/4 analogues and measured behaviour."""
    lines = [
        "# Reproduction of the paper's controller comparison (section 5.4, Tables 3-4)",
        "",
        "Generated by `python experiments/reproduce_paper.py`; do not edit by hand.",
        f"Simulation of the plant ({DEFAULT_TRUTH_MODES}-mode `{DEFAULT_TRUTH_METHOD}` lines, "
        "Ts = 0.01 s, RK4 substeps) at 0 / 4500 /",
        "11,000 m; the paper emulated the depths with lab oils 10#, 32#, 150#. Indices on the",
        "true (load-cell) force; the per-set `table3.md` / `table4.md` also give them on the",
        "pipeline-model estimate and list the paper's values. `>10`: never settled in the",
        "10 s phase. Per set: `metrics.csv`, `diagnostics.md` and four figures.",
        "",
        f"Wall time on the machine that wrote this ({os.cpu_count()} CPU cores, incl. "
        "compilation): " + ", ".join(f"{k} {v:.0f} s" for k, v in walls.items()) + ".",
        "",
    ]
    for set_name, result in results.items():
        lines += [
            f"## Gain set `{set_name}`",
            "",
            f"Source: {sources[set_name]}.",
            "",
            "Ordering (smaller is better): " + reproduce.summary_sentence(result),
            "",
            "### Square reference (Table 3 analogue)",
            "",
            reproduce.table3_markdown(result),
            "### Sine reference (Table 4 analogue)",
            "",
            reproduce.table4_markdown(result),
            "### Measured behaviour",
            "",
            *behaviour_notes(result),
            "",
            f"Figures: [tracking, square]({set_name}/tracking_square.png), "
            f"[tracking, sine]({set_name}/tracking_sine.png), "
            f"[ESO velocity]({set_name}/velocity_estimate.png), "
            f"[force estimates]({set_name}/force_estimate.png).",
            "",
        ]
    if "paper_literal" in results:
        lines += paper_literal_verdict(results["paper_literal"])
    return "\n".join(lines) + "\n"


def paper_literal_verdict(result: dict) -> list[str]:
    """What the paper's gains do here, from the numbers (model.md §9-10 expects a limit cycle)."""
    osc, calm = [], []
    for name in reproduce.ordered_names(result):
        for d, depth in enumerate(result["depths_m"]):
            sig = float(result["diagnostics"][name]["sine"]["tail_sigma_n"][d])
            fin = bool(result["finite"][name]["sine"]["true"][d])
            tag = f"{reproduce.controller_label(name)} at {depth:,.0f} m"
            (osc if (not fin or sig > OSCILLATION_SIGMA_N) else calm).append(tag)
    out = ["## What `paper_literal` does", ""]
    out.append(
        f"Criterion: a run oscillates if the sine tracking error std over its last "
        f"{reproduce.TAIL_S:g} s exceeds {OSCILLATION_SIGMA_N:g} N (5 % of A) or it diverges."
    )
    out.append("")
    out.append("- Oscillating / diverged: " + (", ".join(osc) if osc else "none") + ".")
    odd = []
    for name in reproduce.ordered_names(result):
        for d, depth in enumerate(result["depths_m"]):
            t_s = float(result["metrics"][name]["square"]["true"]["t_s_s"][d])
            sig = float(result["diagnostics"][name]["square"]["tail_sigma_n"][d])
            if np.isfinite(t_s) and sig > OSCILLATION_SIGMA_N:
                odd.append(f"{reproduce.controller_label(name)} at {depth:,.0f} m ({t_s:.2f} s)")
    if odd:
        out.append(
            "- A finite square t_s of an oscillating run (" + ", ".join(odd) + ") is not "
            "settling: under the definition of model.md §13 the limit cycle merely passes "
            "through the ±5 % band at the phase's last samples. Read it as >10."
        )
    out.append("- Not oscillating: " + (", ".join(calm) if calm else "none") + ".")
    out.append(
        "- EFABC's gain schedule keeps k1f, k2f inside the GainSchedule bounds "
        "(default [1, 60] and [100, 1500] 1/s; the paper prints none), so EFABC does not "
        "run the paper's k1 = 5e5, k2 = 1.1e5: see the gains used above."
    )
    out.append("")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=DEFAULT_OUT, help="output folder")
    parser.add_argument(
        "--gains-set", choices=GAIN_SETS, default=None, help="run one set (default: both)"
    )
    args = parser.parse_args(argv)
    names = GAIN_SETS if args.gains_set is None else (args.gains_set,)

    t_all = time.perf_counter()
    results, sources, walls = {}, {}, {}
    for name in names:
        t0 = time.perf_counter()
        sets, sources[name] = load_gain_sets(name)
        print(f"{name}: gains from {sources[name]}")
        result = reproduce.run_comparison(sets, depths_m=DEPTHS_M)
        note = (
            f"Gain set `{name}` ({sources[name]}). Simulation, not the rig: compare the "
            "ordering and magnitudes with the paper, not the digits."
        )
        paths = reproduce.write_report(result, args.out / name, f"hydrajax {name}", note)
        walls[name] = time.perf_counter() - t0
        print(f"{name}: {reproduce.summary_sentence(result)}")
        for p in paths:
            print(f"  wrote {os.path.relpath(p)}")
        results[name] = result
    if len(results) == len(GAIN_SETS):
        readme = args.out / "README.md"
        files.write_text(os.fspath(readme), readme_text(results, sources, walls))
        print(f"wrote {os.path.relpath(readme)}")
    else:
        print("README.md not updated (it needs both gain sets: run without --gains-set)")
    print(f"total wall time {time.perf_counter() - t_all:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

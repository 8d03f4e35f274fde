"""Tables 3 and 4 of the paper for the three *tuned* controllers at the three tuning depths.

Reads the gain files the main job wrote (``tuning/results/nominal/tuned_{pi,eabc,efabc}.yaml``;
each was tuned by the same job, config ``tuning/three_depths.yaml``, same iteration budget)
and tabulates the before / after indices recorded in them (true force, 20 s, Ts = 0.01 s).
The recorded metrics are reproducible to 1e-9 (tests/test_tune.py); with ``--recompute``
this script simulates them again and checks that.

Writes ``experiments/results/controller_comparison.{md,png}``.

Run:  python experiments/controller_comparison.py [--recompute]
"""

from __future__ import annotations

import argparse
import math
import pathlib

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402

from hydrajax import files, gains_io, plotting  # noqa: E402
from hydrajax.tune import report  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
TUNED = ROOT / "tuning" / "results" / "nominal"
OUT = ROOT / "experiments" / "results"
KINDS = ("pi", "eabc", "efabc")
SQUARE = (("t_s_s", "t_s (s)", ".2f"), ("e_s_pct", "e_s (%)", ".3f"), ("delta_pct", "δ (%)", ".1f"))
SINE = (("M_e_n", "M_e (N)", ".1f"), ("mu_n", "μ (N)", ".3f"), ("sigma_n", "σ (N)", ".2f"))


def _fmt(x: float, spec: str) -> str:
    return "never" if not math.isfinite(x) else format(x, spec)


def load() -> dict:
    gainfiles = {}
    for kind in KINDS:
        path = TUNED / f"tuned_{kind}.yaml"
        loaded = gains_io.load_gains(path)
        gainfiles[kind] = {"path": path, "loaded": loaded}
    return gainfiles


def table(gainfiles: dict, reference: str, columns) -> list[str]:
    depths = gainfiles["efabc"]["loaded"].provenance["depths_m"]
    head = "| depth | controller | " + " | ".join(c[1] for c in columns) + " |"
    lines = [head, "|" + "---|" * (2 + len(columns))]
    for z in depths:
        key = report.depth_key(z)
        for kind in KINDS:
            m = gainfiles[kind]["loaded"].metrics[key]
            for when in ("before", "after"):
                row = m[when][reference]
                label = f"{kind.upper()} {'baseline' if when == 'before' else 'tuned'}"
                cells = [_fmt(float(row[c[0]]), c[2]) for c in columns]
                if when == "after":
                    label, cells = f"**{label}**", [f"**{c}**" for c in cells]
                lines.append(f"| {z:g} m | {label} | " + " | ".join(cells) + " |")
    return lines


def common_losses(gainfiles: dict) -> dict:
    """The main job's validation loss of all six gain sets, normalised by ONE start (baseline
    EFABC), so that PI, EABC and EFABC are compared on the same yardstick."""
    import jax.numpy as jnp

    from hydrajax.tune import loss as loss_mod
    from hydrajax.tune import optimizer as opt_mod
    from hydrajax.tune.config import TuneConfig

    config = TuneConfig()
    settings = opt_mod.loss_settings(config)
    batch = loss_mod.make_batch(config.depths_m, config.references, config.validation_horizon_s)
    key = jax.random.PRNGKey(config.seed)
    u_max = batch.plants.valve.u_max_ma[None, :]
    start = gains_io.load_preset("baseline", "efabc")
    scales, _, _ = loss_mod.evaluate(start, batch, key, settings=settings)
    out = {}
    for kind in KINDS:
        for when, params in (
            ("baseline", gains_io.load_preset("baseline", kind)),
            ("tuned", gainfiles[kind]["loaded"].params),
        ):
            terms, _, _ = loss_mod.evaluate(params, batch, key, settings=settings)
            j, per_depth = loss_mod.reduce_terms(terms, jnp.asarray(scales), settings)
            out[(kind, when)] = (float(np.exp(float(j))), np.asarray(per_depth))
            print(f"{kind} {when}: loss {out[(kind, when)][0]:.4f}")
    del u_max
    return out


def recompute(gainfiles: dict) -> float:
    """Largest relative difference between recorded and re-simulated indices."""
    worst = 0.0
    for kind, f in gainfiles.items():
        loaded = f["loaded"]
        depths = loaded.provenance["depths_m"]
        again, _ = report.depth_metrics(loaded.params, depths)
        for key, rec in loaded.metrics.items():
            for ref, values in rec["after"].items():
                for name, v in values.items():
                    if isinstance(v, bool | str):  # finite, healthy, health_reasons
                        continue
                    w = again[key][ref][name]
                    if math.isfinite(v) or math.isfinite(w):
                        worst = max(worst, abs(w - v) / max(abs(v), 1e-300))
        print(f"{kind}: recomputed")
    return worst


def plot(gainfiles: dict, path: pathlib.Path) -> None:
    depths = gainfiles["efabc"]["loaded"].provenance["depths_m"]
    panels = (
        ("sine", "M_e_n", "sine M_e (N)"),
        ("square", "t_s_s", "square t_s (s)"),
        ("square", "delta_pct", "square overshoot δ (%)"),
    )
    fig = plotting.figure((11, 3.3), layout="tight")
    axes = fig.subplots(1, 3)
    x = np.arange(len(depths))
    width = 0.13
    for ax, (ref, key, label) in zip(axes, panels, strict=True):
        i = 0
        for kind in KINDS:
            for when, hatch in (("before", "//"), ("after", "")):
                vals = [
                    float(gainfiles[kind]["loaded"].metrics[report.depth_key(z)][when][ref][key])
                    for z in depths
                ]
                ax.bar(
                    x + (i - 2.5) * width,
                    vals,
                    width,
                    hatch=hatch,
                    color=f"C{KINDS.index(kind)}",
                    alpha=0.45 if when == "before" else 1.0,
                    label=f"{kind.upper()} {'baseline' if when == 'before' else 'tuned'}",
                )
                i += 1
        ax.set_xticks(x, [f"{z:g} m" for z in depths])
        ax.set_title(label, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle("baseline vs tuned (same job, same budget), true force, 20 s", fontsize=10)
    plotting.save(fig, path, dpi=80)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--recompute", action="store_true", help="re-simulate and compare")
    args = ap.parse_args()
    gainfiles = load()
    OUT.mkdir(parents=True, exist_ok=True)
    losses = {k: f["loaded"].provenance["loss_value"] for k, f in gainfiles.items()}
    common = common_losses(gainfiles)
    depths = gainfiles["efabc"]["loaded"].provenance["depths_m"]
    common_rows = [
        "| gain set | loss (1 = baseline EFABC) | " + " | ".join(f"{z:g} m" for z in depths) + " |",
        "|---|---|" + "---|" * len(depths),
    ]
    for (kind, when), (value, per_depth) in common.items():
        common_rows.append(
            f"| {kind.upper()} {when} | {value:.4f} | "
            + " | ".join(f"{v:.4f}" for v in per_depth)
            + " |"
        )
    lines = [
        "# Tuned PI vs tuned EABC vs tuned EFABC (Tables 3 and 4 analogue)",
        "",
        "Generated by `python experiments/controller_comparison.py` from the gain files of the",
        "nominal job (`tuning/results/nominal/tuned_<kind>.yaml`: same config",
        "`tuning/three_depths.yaml`,",
        "same stages and iterations for all three).  Indices of the true force, 20 s runs,",
        "Ts = 0.01 s; 'baseline' is the `baseline` preset each run started from.",
        "",
        "Validation loss recorded by each run (20 s, 1 = that controller's own start): "
        + ", ".join(f"{k.upper()} {losses[k]:.4f}" for k in KINDS)
        + ".  On one yardstick (the main job's loss, every set normalised by the baseline"
        " EFABC; per-depth columns before the soft worst case):",
        "",
        *common_rows,
        "",
        "## Table 3 analogue: square wave, first rising phase [0, 10 s)",
        "",
        *table(gainfiles, "square", SQUARE),
        "",
        "## Table 4 analogue: sine wave, whole 20 s",
        "",
        *table(gainfiles, "sine", SINE),
        "",
        "Figure: `controller_comparison.png`.",
    ]
    if args.recompute:
        worst = recompute(gainfiles)
        lines += [
            "",
            f"Re-simulated: largest relative difference to the recorded indices {worst:.1e}.",
        ]
    text = "\n".join(lines) + "\n"
    files.write_text(OUT / "controller_comparison.md", text)
    plot(gainfiles, OUT / "controller_comparison.png")
    print(text)


if __name__ == "__main__":
    main()

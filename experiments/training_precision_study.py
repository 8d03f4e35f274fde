"""Does training on the float32 plant change the tuned result?  Seeds x precisions, verified.

    python experiments/training_precision_study.py [--seeds 0 1 2] [--work DIR]
        [--out DIR] [--summary-only] [--timeout S]

The rule: float32 by default "only where the tuned result is unchanged within
validation noise".  The noise of a tuned result is what the job's arbitrary choices move:
its training seed (which rigs each iteration draws).  So this runs the robust main job
(``tuning/robust.yaml``, EFABC) for every seed with ``robust.training_plant_precision``
``default`` (float64) and ``float32``, alternating (seed 0 float64, seed 0 float32, seed 1
float64, ...), each in a fresh interpreter with an empty compilation cache, and verifies
every tuned gain file on the same 299 rigs as README's table (``hydrajax verify``, seed
914014, the model.md §15 ranges, 20 s, float64).

The rule, fixed before the runs: the float32-trained result is *unchanged within
validation noise* when, for every headline number below, the float32 seeds' mean lies
inside the float64 seeds' range (min..max) or within one float64 seed standard deviation of
the float64 mean; and no float32 run diverges or never settles where the float64 runs do
not.  Headline numbers: the verify pass rates of overshoot <= 5 % and t_s <= 0.3 s
together and of sine M_e <= 80 N (the acceptance target), the sine M_e median and 95th
percentile, the worst overshoot, and the job's best validation loss.

Writes ``--out`` (default experiments/results/training_precision/): ``summary.md`` (the
table, the rule's verdict per number, each run's failing rigs, the job wall times and
their same-seed ratios),
``summary.json``, ``per_rig.csv`` (each rig's depth, stiffness and beta scale, and each
run's sine M_e, overshoot and never-settled flag on it),
``me_per_rig.png`` (sine M_e and overshoot over the rigs) and each run's gain file, tune
report and verify report.  The full tune and verify outputs stay in ``--work`` (default a
temporary folder, removed).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import verify_table  # experiments/verify_table.py: README's pass/fail rules
import yaml

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "training_precision"
PRECISIONS = ("default", "float32")
LABEL = {"default": "float64", "float32": "float32"}


def _run(cmd: list[str], cache: pathlib.Path, timeout_s: float) -> float:
    """Wall seconds of one ``hydrajax`` subprocess with its own empty XLA cache."""
    env = dict(os.environ, HYDRAJAX_CACHE=str(cache))
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "hydrajax", *cmd],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout_s,
    )
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 1):  # verify exits 1 when a spec fails: a result, not an error
        raise RuntimeError(f"hydrajax {' '.join(cmd)} failed:\n{proc.stderr[-3000:]}")
    return wall


def _config(seed: int, precision: str, path: pathlib.Path) -> None:
    cfg = yaml.safe_load((REPO / "tuning" / "robust.yaml").read_text())
    cfg["seed"] = seed
    cfg["robust"]["training_plant_precision"] = precision
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))


def _shown(path: pathlib.Path) -> str:
    path = path.resolve()
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)


def _verify_numbers(verify_json: pathlib.Path) -> dict:
    v = verify_table.scenario_numbers(verify_json)  # pass/fail exactly as README's table
    ok, me, ov = v["ok"], v["me_n"], v["overshoot_pct"]
    return {
        "square_pass_pct": 100.0 * float(np.mean(ok["overshoot_pct"] & ok["settling_time_s"])),
        "me_80_pass_pct": 100.0 * float(np.mean(me <= verify_table.ME_ASKED_N)),
        "me_60_pass_pct": 100.0 * float(np.mean(ok["sine_max_error_n"])),
        "me_median_n": float(np.median(me)),
        "me_p95_n": float(np.percentile(me, 95)),
        "me_worst_n": float(me.max()),
        "overshoot_worst_pct": float(ov.max()),
        "diverged": int(v["diverged"]),
        "never_settled": int(v["never_settled"]),
        "_me": me.tolist(),
        "_ov": ov.tolist(),
        "_rig": v["rig"],
    }


HEADLINE = (
    # (key, label, digits)
    ("square_pass_pct", "overshoot & t_s pass (%)", 1),
    ("me_80_pass_pct", "M_e <= 80 N pass (%)", 1),
    ("me_median_n", "M_e median (N)", 1),
    ("me_p95_n", "M_e 95 % (N)", 1),
    ("overshoot_worst_pct", "overshoot worst (%)", 2),
    ("validation_loss", "best validation loss", 3),
)
EXTRA = (
    ("me_60_pass_pct", "M_e <= 60 N pass (%)", 1),
    ("me_worst_n", "M_e worst (N)", 1),
    ("best_iteration", "best iteration", 0),
    ("wall_s", "job wall (s)", 0),
)


def _verdict(v64: list[float], v32: list[float]) -> tuple[bool, str]:
    m64, m32 = statistics.mean(v64), statistics.mean(v32)
    sd64 = statistics.stdev(v64) if len(v64) > 1 else 0.0
    inside = min(v64) <= m32 <= max(v64)
    near = abs(m32 - m64) <= sd64
    why = (
        f"float32 mean {m32:.4g} vs float64 mean {m64:.4g} (range {min(v64):.4g}..{max(v64):.4g},"
        f" sd {sd64:.3g})"
    )
    return inside or near, why


def _failures(runs: list[dict]) -> list[str]:
    """One line per run: its square failures with the rigs' depth, stiffness and beta."""
    lines = []
    for r in runs:
        rig, ov = r["_rig"], np.asarray(r["_ov"])
        bad = np.flatnonzero((ov > 5.0) | rig["never_settled"])
        where = "; ".join(
            f"#{i} {rig['depth_m'][i]:.0f} m, k x{rig['stiffness_scale'][i]:.2f}, "
            f"beta x{rig['beta_scale'][i]:.2f}: "
            + ("never settled" if rig["never_settled"][i] else f"{ov[i]:.2f} %")
            for i in bad
        )
        lines.append(f"- seed {r['seed']} {LABEL[r['precision']]}: {where or 'none'}")
    return lines


def _spearman(a: list[float], b: list[float]) -> float:
    """Rank correlation (no ties expected among these losses)."""
    ra, rb = (np.argsort(np.argsort(np.asarray(x))).astype(float) for x in (a, b))
    return float(np.corrcoef(ra, rb)[0, 1])


def _rank_agreement(runs: list[dict]) -> float:
    return _spearman([r["validation_loss"] for r in runs], [r["me_median_n"] for r in runs])


def _plot(runs: list[dict], path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6))
    colours = {s: f"C{i}" for i, s in enumerate(sorted({r["seed"] for r in runs}))}
    for r in runs:
        style = "-" if r["precision"] == "default" else "--"
        label = f"seed {r['seed']}, {LABEL[r['precision']]}"
        for ax, key in zip(axes, ("_me", "_ov"), strict=True):
            v = np.sort(np.asarray(r[key]))
            frac = np.arange(1, v.size + 1) / v.size
            ax.plot(v, frac, style, color=colours[r["seed"]], label=label)
    axes[0].axvline(verify_table.ME_ASKED_N, color="k", lw=0.8)
    axes[0].set_xlabel("sine M_e on a verify rig (N)")
    axes[0].set_ylabel("fraction of the 299 rigs")
    axes[1].axvline(5.0, color="k", lw=0.8)
    axes[1].set_xlabel("square overshoot on a verify rig (%)")
    axes[1].set_ylim(0.9, 1.002)  # the tail: the spec is about the last few rigs
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Robust EFABC trained on the float64 (solid) / float32 (dashed) plant")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument(
        "--work",
        help="keep the full outputs here (default: a temporary folder); runs already finished "
        "there are reused, not rerun",
    )
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument(
        "--summary-only",
        action="store_true",
        help="write the summary, CSV and plot but not each run's gain file and reports",
    )
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds per job (1800)")
    args = ap.parse_args()
    if len(args.seeds) < 2:
        ap.error("the rule needs a seed spread: give at least two seeds")
    work = pathlib.Path(args.work or tempfile.mkdtemp(prefix="hydrajax-precision-"))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs = []
    try:
        for seed in args.seeds:
            for precision in PRECISIONS:
                name = f"seed{seed}_{LABEL[precision]}"
                d = work / name
                d.mkdir(parents=True, exist_ok=True)
                _config(seed, precision, d / "config.yaml")
                gains = d / "tuned_efabc.yaml"
                wall_file = d / "wall_s.json"
                if not (wall_file.exists() and (d / "verify" / "verify.json").exists()):
                    print(f"{name}: tune", flush=True)
                    wall = _run(["tune", "--quiet", "--config", str(d / "config.yaml"),
                                 "--out", str(gains)], d / "xla-cache", args.timeout)  # fmt: skip
                    print(f"{name}: {wall:.0f} s; verify", flush=True)
                    _run(["verify", "--quiet", "--gains", str(gains), "--out",
                          str(d / "verify")], d / "xla-cache-verify", args.timeout)  # fmt: skip
                    wall_file.write_text(json.dumps(wall))
                else:  # a --work folder of an earlier call: its finished runs are reused
                    print(f"{name}: reusing {d}", flush=True)
                wall = json.loads(wall_file.read_text())
                prov = yaml.safe_load(gains.read_text())["provenance"]
                r = {
                    "seed": seed,
                    "precision": precision,
                    "wall_s": wall,
                    "validation_loss": float(prov["loss_value"]),
                    "best_iteration": int(prov["best_iteration"]),
                    **_verify_numbers(d / "verify" / "verify.json"),
                }
                runs.append(r)
                print(f"  {json.dumps({k: v for k, v in r.items() if k[0] != '_'})}", flush=True)
                if not args.summary_only:
                    keep = out / name
                    keep.mkdir(exist_ok=True)
                    for f in ("tuned_efabc.yaml", "tuned_efabc.md"):
                        shutil.copy(d / f, keep / f)
                    shutil.copy(d / "verify" / "report.md", keep / "verify_report.md")
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)

    by = {p: [r for r in runs if r["precision"] == p] for p in PRECISIONS}
    verdicts = {}
    for key, _label, _ in HEADLINE:
        verdicts[key] = _verdict([r[key] for r in by["default"]], [r[key] for r in by["float32"]])
    bad_runs = any(r["diverged"] or r["never_settled"] for r in by["float32"]) and not any(
        r["diverged"] or r["never_settled"] for r in by["default"]
    )
    unchanged = all(ok for ok, _ in verdicts.values()) and not bad_runs
    ratios = [a["wall_s"] / b["wall_s"] for a, b in zip(by["default"], by["float32"], strict=True)]

    cols = [f"seed {r['seed']} {LABEL[r['precision']]}" for r in runs]
    lines = [
        "# Training on the float32 plant: is the tuned result unchanged?",
        "",
        f"Generated by `python experiments/training_precision_study.py --seeds "
        f"{' '.join(map(str, args.seeds))}"
        + (f" --out {_shown(out)} --summary-only" if args.summary_only else "")
        + "`: the robust main job (`tuning/robust.yaml`, EFABC) "
        "per seed with `robust.training_plant_precision` float64 (`default`) and `float32`, "
        "alternating, fresh interpreters and empty compilation caches; each gain file "
        "verified on README's 299 rigs (`hydrajax verify`, seed 914014, 20 s, float64).",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}.",
        "",
        "| number | " + " | ".join(cols) + " |",
        "|---|" + "---|" * len(cols),
    ]
    for key, label, digits in HEADLINE + EXTRA:
        lines.append(f"| {label} | " + " | ".join(f"{r[key]:.{digits}f}" for r in runs) + " |")
    lines.append(
        "| diverged / never settled | "
        + " | ".join(f"{r['diverged']} / {r['never_settled']}" for r in runs)
        + " |"
    )
    lines += [
        "",
        "Rule (fixed before the runs): unchanged within validation noise when, for each "
        "headline number, the float32 seeds' mean lies inside the float64 seeds' range or "
        "within one float64 seed standard deviation of their mean, and no float32 run "
        "diverges or never settles where no float64 run does.",
        "",
    ]
    for key, label, _ in HEADLINE:
        ok, why = verdicts[key]
        lines.append(f"- {label}: {'inside' if ok else '**outside**'}: {why}")
    lines += [
        "",
        f"Verdict: **{'unchanged within validation noise' if unchanged else 'changed'}**.",
        "",
        "Job wall time float64 / float32, same seed: "
        + ", ".join(f"{x:.2f}x" for x in ratios)
        + f" (median **{statistics.median(ratios):.2f}x**; compile included, 2 cores shared "
        "by nothing else).",
        "",
        "Rigs where a run fails the square (overshoot > 5 % or never settled; the same 299 "
        "rigs for every run):",
        "",
        *_failures(runs),
        "",
        "Does the job's validation (32 rigs, seed 7001) rank the runs as verify does?  Spearman "
        "rank correlation of the best validation loss with the verify M_e median over the "
        + ", ".join(f"{len(v)} {LABEL[p]} runs: {_rank_agreement(v):.2f}" for p, v in by.items())
        + f"; all {len(runs)}: {_rank_agreement(runs):.2f}.",
        "",
        "![sine M_e over the 299 rigs](me_per_rig.png)",
        "",
    ]
    text = "\n".join(lines)
    (out / "summary.md").write_text(text)
    public = [{k: v for k, v in r.items() if k[0] != "_"} for r in runs]
    (out / "summary.json").write_text(
        json.dumps(
            {
                "runs": public,
                "unchanged": unchanged,
                "wall_ratio_median": statistics.median(ratios),
                "verdicts": {k: {"inside": ok, "why": why} for k, (ok, why) in verdicts.items()},
            },
            indent=1,
        )
    )
    coords = ("depth_m", "stiffness_scale", "beta_scale")
    rig0 = runs[0]["_rig"]
    for r in runs[1:]:  # every run is verified on the same rigs (verify seed 914014)
        if not all(np.array_equal(r["_rig"][k], rig0[k]) for k in coords):
            raise RuntimeError("the runs were verified on different rigs")
    per_run = ("me_n", "overshoot_pct", "never_settled")
    header = ["rig", *coords] + [f"{n}_{c.replace(' ', '_')}" for c in cols for n in per_run]
    rows = [",".join(header)]
    for i in range(len(runs[0]["_me"])):
        vals = [str(i)] + [f"{rig0[k][i]:.6g}" for k in coords]
        for r in runs:
            vals += [
                f"{r['_me'][i]:.4f}",
                f"{r['_ov'][i]:.4f}",
                str(bool(r["_rig"]["never_settled"][i])),
            ]
        rows.append(",".join(vals))
    (out / "per_rig.csv").write_text("\n".join(rows) + "\n")
    _plot(runs, out / "me_per_rig.png")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Training below the stated bulk modulus: does it remove the 50 Hz limit cycle?  Seeds x
training ranges, each verified on fresh rigs.

    python experiments/beta_margin_study.py [--controller efabc|eabc|pi] [--seeds 0 1 2]
        [--sets whole readme soft stiff] [--work DIR] [--out DIR] [--reuse]

``hydrajax verify`` of the robust EFABC committed before the margin (trained on model.md
§15's bulk-modulus ratio 0.7-1.3) on 1,000 fresh rigs
(``hydrajax verify --scenarios 1000 --seed 20261222``): on two,
both at a ratio of 0.72 with a soft load (x0.58-0.75), the square's +4 kN phase sat in a
50 Hz limit cycle (the 0.01 s sampling's Nyquist rate; t_s 9.99 s, sine M_e up to 220 N).
This script compares, for each
training seed, the main job trained on ``beta_scale`` 0.7-1.3 (the config before the margin) and
on 0.62-1.3 (``tune.config.TRAINING_BETA_MARGIN``, now the main job): it writes both
configs (``tuning/robust.yaml`` with ``seed`` and ``robust.uncertainty.beta_scale`` set),
runs ``hydrajax tune`` for each (or, with ``--reuse``, takes the gain files already in
``--out``), and verifies every gain file in one process (``hydrajax.studies.verify``,
float64, 20 s, no depth grid) on verify seeds used by no tuning and no earlier report:

* ``whole``: 1,000 rigs of the stated model.md §15 ranges (seed 31337);
* ``readme``: README's 299 rigs (seed 914014, the verification table's; no grid);
* ``soft``: 299 rigs of ``experiments/uncertainty/soft_compliant_corner.yaml`` (bulk modulus
  x0.7-0.8, load stiffness x0.5-0.8; seed 4242), where the limit cycles were;
* ``stiff``: 299 rigs of ``experiments/uncertainty/shallow_stiff_corner.yaml`` (seed 5151),
  where overshoot failures gather.

A limit cycle is counted as a square run whose t_s exceeds 1 s (settled runs take < 0.4 s;
the two found take 9.99 s, the whole phase).  It also plots, for the two diagnosis rigs
(#328 and #780 of verify seed 20261222), the square's force under the seed-0 gains of both
configs (``limit_cycle.png``).

``--controller eabc`` (or ``pi``) runs the same comparison for that controller's main job
(its own freeze list; no figure); ``--sets`` picks the verify sets.  Writes ``--out``
(default ``experiments/results/beta_margin/``, ``beta_margin_<kind>/`` for the others):
``summary.md``, ``summary.json``, ``limit_cycle.png`` and each run's gain file and tune
report.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import yaml

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "beta_margin"
UNCERTAINTY = REPO / "experiments" / "uncertainty"
CONFIGS = {"beta 0.70-1.3": 0.7, "beta 0.62-1.3": 0.62}
SETS = (
    ("whole", None, 1000, 31337),
    ("readme", None, 299, 914014),
    ("soft", UNCERTAINTY / "soft_compliant_corner.yaml", 299, 4242),
    ("stiff", UNCERTAINTY / "shallow_stiff_corner.yaml", 299, 5151),
)
DIAGNOSIS_SEED, DIAGNOSIS_RIGS = 20261222, (328, 780)
LIMIT_CYCLE_T_S = 1.0
ME_ASKED_N = 80.0  # the acceptance target for the sine M_e


def _rel(path: pathlib.Path) -> str:
    return str(path.relative_to(REPO))


def _tag(beta_low: float, seed: int) -> str:
    return f"seed{seed}_beta{round(100 * beta_low):03d}"


def _train(
    kind: str, beta_low: float, seed: int, out_dir: pathlib.Path, work: pathlib.Path
) -> None:
    from hydrajax.tune.config import default_config

    cfg = yaml.safe_load((REPO / "tuning" / "robust.yaml").read_text())
    cfg["seed"] = seed
    cfg["controller"] = kind
    cfg["freeze"] = list(default_config(kind).freeze)  # the controller's own freeze list
    cfg["robust"]["uncertainty"]["beta_scale"] = [beta_low, 1.3]
    path = work / f"{_tag(beta_low, seed)}.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    gains = work / _tag(beta_low, seed) / f"tuned_{kind}.yaml"
    cmd = [sys.executable, "-m", "hydrajax", "tune", "--config", str(path), "--out", str(gains)]
    print(" ".join(cmd[2:]), file=sys.stderr, flush=True)
    subprocess.run([*cmd, "--quiet"], cwd=REPO, check=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    for suffix in (".yaml", ".md"):
        shutil.copy(gains.with_suffix(suffix), out_dir / f"tuned_{kind}{suffix}")


def _validation_loss(report: pathlib.Path) -> float | None:
    for line in report.read_text().splitlines():
        if "best validation loss" in line:
            return float(line.split("**")[1])
    return None


def _numbers(result: dict) -> dict:
    runs = result["runs"]
    me = np.array([r["M_e_n"] for r in runs], float)
    t_s = np.array([r["t_s_s"] for r in runs], float)
    ov = np.array([r["delta_pct"] for r in runs], float)
    specs = result["specs"]
    return {
        "n": len(runs),
        "overshoot_violations": specs["overshoot_pct"]["violations"],
        "overshoot_worst_pct": float(np.max(ov)),
        "settling_violations": specs["settling_time_s"]["violations"],
        "limit_cycles": int(np.sum(~(t_s <= LIMIT_CYCLE_T_S))),
        "me_80_pass_pct": 100.0 * float(np.mean(me <= ME_ASKED_N)),
        "me_median_n": float(np.median(me)),
        "me_p95_n": float(np.percentile(me, 95)),
        "me_worst_n": float(np.max(me)),
        "diverged": result["diverged"],
        "never_settled": result["never_settled"],
    }


def _verify_all(gain_files: dict[str, pathlib.Path], sets: list[str]) -> dict:
    import jax

    from hydrajax import gains_io
    from hydrajax.scenarios import UncertaintyRanges, uncertainty_from_dict
    from hydrajax.studies.verify import verify

    devices = jax.local_device_count()
    out = {}
    for name, gains in gain_files.items():
        ctrl = gains_io.load_gains(gains).params
        out[name] = {}
        for set_name, path, n, seed in SETS:
            if set_name not in sets:
                continue
            ranges = (
                UncertaintyRanges()
                if path is None
                else uncertainty_from_dict(yaml.safe_load(path.read_text())["uncertainty"])
            )
            res = verify(
                ctrl, ranges=ranges, n_scenarios=n, seed=seed, grid_depths_m=[], devices=devices
            )
            out[name][set_name] = _numbers(res)
            print(f"{name} {set_name}: {out[name][set_name]}", file=sys.stderr, flush=True)
    return out


def _plot(gain_files: dict[str, pathlib.Path], path: pathlib.Path) -> None:
    import jax
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hydrajax import gains_io
    from hydrajax.references import make_reference
    from hydrajax.scenarios import (
        UncertaintyRanges,
        sample_scenarios,
        scenario_at,
        simulate_scenarios,
    )

    scen = sample_scenarios(
        jax.random.PRNGKey(DIAGNOSIS_SEED), 1000, UncertaintyRanges(), stratified=False
    )
    pick = np.asarray(DIAGNOSIS_RIGS)
    rigs = jax.tree_util.tree_map(lambda x: x[pick], scen)
    ref = make_reference("square", 20.0, 0.01)
    t = np.arange(ref.force_n.shape[0]) * 0.01
    window = (t >= 4.0) & (t < 4.3)
    fig, axes = plt.subplots(1, len(pick), figsize=(5.2 * len(pick), 3.4), squeeze=False)
    for label, gains in gain_files.items():
        force = np.asarray(simulate_scenarios(gains_io.load_gains(gains).params, rigs, ref).force_n)
        for j, ax in enumerate(axes[0]):
            ax.plot(t[window], force[j, window] / 1e3, lw=0.9, label=label)
    for j, ax in enumerate(axes[0]):
        r = scenario_at(scen, int(pick[j]))
        ax.plot(t[window], np.asarray(ref.force_n)[window] / 1e3, "k--", lw=0.7, label="reference")
        ax.set_title(
            f"rig #{pick[j]} (verify seed {DIAGNOSIS_SEED}): {r['depth_m']:.0f} m, "
            f"beta x{r['beta_scale']:.2f}, k x{r['stiffness_scale']:.2f}",
            fontsize=8,
        )
        ax.set_xlabel("t (s), square's +4 kN phase")
        ax.set_ylabel("force (kN)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def _render(data: dict, args_shown: str) -> str:
    lines = [
        f"# Training below the stated bulk modulus: {data['controller'].upper()}",
        "",
        f"Generated by `python experiments/beta_margin_study.py{args_shown}` (module "
        "docstring).  Each gain file verified on `whole` = 1,000 rigs of the stated ranges "
        "(seed 31337), `readme` = README's 299 rigs (seed 914014), `soft` = 299 rigs with "
        "bulk modulus x0.7-0.8 and load stiffness "
        "x0.5-0.8 (seed 4242), `stiff` = 299 rigs at 0-3,500 m with stiffness x1.1-2.0 (seed "
        "5151); 20 s, float64.  Limit cycle: a square run with t_s > 1 s.",
        "",
        "| training seed, ranges | validation loss | set | overshoot > 5 % (worst) | t_s > 0.3 s "
        "| limit cycles | M_e <= 80 N | M_e median / 95 % / worst | diverged / never settled |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, sets in data["verify"].items():
        loss = data["validation_loss"].get(name)
        for set_name, v in sets.items():
            lines.append(
                f"| {name} | {'' if loss is None else f'{loss:.3f}'} | {set_name} "
                f"({v['n']}) | {v['overshoot_violations']} ({v['overshoot_worst_pct']:.2f} %) "
                f"| {v['settling_violations']} | {v['limit_cycles']} | "
                f"{v['me_80_pass_pct']:.1f} % | {v['me_median_n']:.1f} / {v['me_p95_n']:.1f} / "
                f"{v['me_worst_n']:.1f} N | {v['diverged']} / {v['never_settled']} |"
            )
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controller", choices=("efabc", "eabc", "pi"), default="efabc")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--sets", nargs="+", choices=[s[0] for s in SETS], default=[s[0] for s in SETS])
    ap.add_argument("--out", type=pathlib.Path, default=None, help=f"default {_rel(OUT)}[_KIND]")
    ap.add_argument("--work", type=pathlib.Path, default=None, help="tune outputs (default: temp)")
    ap.add_argument("--reuse", action="store_true", help="verify the gain files in --out")
    args = ap.parse_args()
    kind = args.controller
    if args.out is None:
        args.out = OUT if kind == "efabc" else OUT.with_name(f"{OUT.name}_{kind}")
    from hydrajax.xla_flags import use_fast_cpu_loops

    use_fast_cpu_loops()
    import jax

    jax.config.update("jax_enable_x64", True)
    gain_files, losses = {}, {}
    with tempfile.TemporaryDirectory(prefix="hydrajax-beta-") as tmp:
        work = args.work or pathlib.Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        for seed in args.seeds:
            for label, beta_low in CONFIGS.items():
                out_dir = args.out / _tag(beta_low, seed)
                if not args.reuse:
                    _train(kind, beta_low, seed, out_dir, work)
                gains = out_dir / f"tuned_{kind}.yaml"
                if not gains.exists():
                    ap.error(f"--reuse: no gain file {gains}")
                name = f"{seed}, {label}"
                gain_files[name] = gains
                losses[name] = _validation_loss(out_dir / f"tuned_{kind}.md")
    data = {"controller": kind, "verify": _verify_all(gain_files, args.sets)}
    data["validation_loss"] = losses
    data["gains"] = {k: _rel(v) for k, v in gain_files.items()}
    if 0 in args.seeds and kind == "efabc":
        _plot(
            {k: v for k, v in gain_files.items() if k.startswith("0,")},
            args.out / "limit_cycle.png",
        )
    shown = "".join(" " + a for a in sys.argv[1:])
    text = _render(data, shown)
    (args.out / "summary.md").write_text(text)
    (args.out / "summary.json").write_text(json.dumps(data, indent=1) + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

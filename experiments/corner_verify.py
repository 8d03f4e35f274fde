"""How much margin do the tuned gains keep in a corner of the uncertainty?  Verify there.

    python experiments/corner_verify.py [--gains F.yaml ...] [--corner FILE.yaml]
        [--scenarios 299] [--seed S] [--out FILE.md]

The training-precision study (``experiments/training_precision_study.py``) found every
overshoot failure of its verify runs at 240-3,240 m with load stiffness x1.1-2.0.  Each
gain file here is verified (``hydrajax verify``, float64, 20 s, no depth grid) on
``--scenarios`` rigs drawn from that corner only
(``experiments/uncertainty/shallow_stiff_corner.yaml``: depth 0-3,500 m, stiffness
x1.1-2.0, every other range the default), with a seed no other run uses.  A corner-only
failure rate p_c means a whole-range rate of about f x p_c, f = the corner's share of the
default draws (19.1 %), set beside the stated 1 %.

Default gains: the committed ``tuning/results/tuned_efabc.yaml``, the earlier one
(trained without the bulk-modulus margin, ``experiments/results/beta_margin/seed0_beta070/``)
and the study's six runs (seeds 0-2, trained on the float64 and the float32 plant, without
the margin).  Writes
``experiments/results/corner_verify.md`` and ``.json``.

``--corner`` verifies in another corner (an ``--uncertainty`` file of ``hydrajax verify``
whose ranges lie inside the default ones; its file name names it in the report),
e.g. ``experiments/uncertainty/soft_compliant_corner.yaml`` (where the EFABC
trained without the margin limit-cycled at 50 Hz: low bulk modulus and a soft load).  The implied
whole-range rate is given for overshoot and for t_s.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
import verify_table  # experiments/verify_table.py: README's pass/fail rules
import yaml

from hydrajax import files

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "corner_verify.md"
CORNER = REPO / "experiments" / "uncertainty" / "shallow_stiff_corner.yaml"
STUDY = REPO / "experiments" / "results" / "training_precision"
DEFAULT_GAINS = [
    REPO / "tuning" / "results" / "tuned_efabc.yaml",
    REPO / "experiments" / "results" / "beta_margin" / "seed0_beta070" / "tuned_efabc.yaml",
] + [STUDY / f"seed{s}_{p}" / "tuned_efabc.yaml" for s in (0, 1, 2) for p in ("float64", "float32")]
SEED = 20261222  # used by no other verify run


def corner_share(path: pathlib.Path = CORNER) -> float:
    """The corner's probability under the default uniform draws (model.md §15 ranges)."""
    from hydrajax.scenarios import UncertaintyRanges

    default, corner = UncertaintyRanges(), yaml.safe_load(path.read_text())["uncertainty"]
    share = 1.0
    for name, (lo, hi) in corner.items():
        d_lo, d_hi = getattr(default, name)
        if not d_lo <= lo <= hi <= d_hi:
            raise ValueError(f"{path}: {name} [{lo}, {hi}] is not inside [{d_lo}, {d_hi}]")
        share *= (hi - lo) / (d_hi - d_lo)
    return share


def corner_title(path: pathlib.Path) -> str:
    """The corner's name, from its file name (``soft_compliant_corner`` -> "soft compliant")."""
    return path.stem.removesuffix("_corner").replace("_", " ")


def _ranges_text(path: pathlib.Path) -> str:
    corner = yaml.safe_load(path.read_text())["uncertainty"]
    return ", ".join(f"{k} {lo:g}-{hi:g}" for k, (lo, hi) in corner.items())


def _rel(path: pathlib.Path) -> str:
    path = path.resolve()
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", nargs="+", type=pathlib.Path, default=DEFAULT_GAINS)
    ap.add_argument("--corner", type=pathlib.Path, default=CORNER, help="uncertainty file")
    ap.add_argument("--scenarios", type=int, default=299)
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args()
    missing = [str(g) for g in args.gains if not g.exists()]
    if missing:
        ap.error(f"no such gain file: {', '.join(missing)}")
    if not args.corner.exists():
        ap.error(f"no such corner file: {args.corner}")
    share = corner_share(args.corner)
    rows = []
    with tempfile.TemporaryDirectory(prefix="hydrajax-corner-") as work:
        for i, gains in enumerate(args.gains):
            out_dir = pathlib.Path(work) / str(i)
            cmd = [sys.executable, "-m", "hydrajax", "verify", "--quiet", "--gains", str(gains),
                   "--uncertainty", str(args.corner), "--scenarios", str(args.scenarios), "--seed",
                   str(args.seed), "--grid-depths-m", "none", "--out", str(out_dir)]  # fmt: skip
            print(f"verify {_rel(gains)}", file=sys.stderr, flush=True)
            proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
            if proc.returncode not in (0, 1):  # 1: a spec fails, a result
                raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr[-3000:]}")
            v = verify_table.scenario_numbers(out_dir / "verify.json")
            ok, ov, me = v["ok"], v["overshoot_pct"], v["me_n"]
            n_over = int(np.sum(~ok["overshoot_pct"]))
            n_settle = int(np.sum(~ok["settling_time_s"]))
            rows.append({
                "gains": _rel(gains),
                "overshoot_violations": n_over,
                "settling_violations": n_settle,
                "overshoot_worst_pct": float(ov.max()),
                "overshoot_p99_pct": float(np.percentile(ov, 99)),
                "me_80_pass_pct": 100.0 * float(np.mean(me <= verify_table.ME_ASKED_N)),
                "me_median_n": float(np.median(me)),
                "diverged": int(v["diverged"]),
                "never_settled": int(v["never_settled"]),
                "whole_range_overshoot_rate_pct": 100.0 * share * n_over / me.size,
                "whole_range_settling_rate_pct": 100.0 * share * n_settle / me.size,
                "me_worst_n": float(me.max()),
            })  # fmt: skip
    n = args.scenarios
    shown_args = "".join(" " + a for a in sys.argv[1:])
    lines = [
        f"# Verification in the {corner_title(args.corner)} corner",
        "",
        f"Generated by `python experiments/corner_verify.py{shown_args}`"
        f" ({n} rigs per gain file, "
        f"verify seed {args.seed}, `{_rel(args.corner)}`: {_ranges_text(args.corner)}, the "
        "other ranges the default; 20 s, float64, no depth grid).  The corner is "
        f"{100 * share:.1f} % of the default draws; the last columns are that share times the "
        "corner's overshoot and t_s failure rates: the whole-range rates these failures "
        "imply, against the stated 1 %.",
        "",
        "| gains | overshoot > 5 % | t_s > 0.3 s | overshoot worst / 99 % | M_e <= 80 N | M_e "
        "median / worst | diverged / never settled | implied whole-range rate, overshoot / "
        "t_s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| `{r['gains']}` | {r['overshoot_violations']} of {n} | "
            f"{r['settling_violations']} | {r['overshoot_worst_pct']:.2f} / "
            f"{r['overshoot_p99_pct']:.2f} % | {r['me_80_pass_pct']:.1f} % | "
            f"{r['me_median_n']:.1f} / {r['me_worst_n']:.1f} N | {r['diverged']} / "
            f"{r['never_settled']} | {r['whole_range_overshoot_rate_pct']:.2f} / "
            f"{r['whole_range_settling_rate_pct']:.2f} % |"
        )
    text = "\n".join(lines) + "\n"
    files.write_text(args.out, text)
    files.write_text(
        args.out.with_suffix(".json"),
        json.dumps(
            {"scenarios": n, "seed": args.seed, "corner_share": share, "rows": rows}, indent=1
        )
        + "\n",  # fmt: skip
    )
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Which line method should the controller's estimator use?

The truth plant's lines are ``fitted`` (``plant.DEFAULT_TRUTH_METHOD``).  The controller's
estimator has 4 modes per line (``control.model.DEFAULT_ESTIMATOR_MODES``); inside the
linearised plant chain, 4 ``jw`` modes are 11-27 % from the exact-line chain and 4 ``fitted``
modes 3.1-4.4 % (experiments/results/line_chain_response.md), and the fused front end is
stable with either (experiments/results/frontend_study.md).  What counts is the closed loop
on the realistic rig, so for each controller:

1. **swap**: the committed robust gains (``tuning/results/tuned_<kind>.yaml``, tuned with a
   ``jw`` estimator), with ``options.estimator_lines: fitted`` and nothing else changed;
2. **retuned**: the robust main job (``tuning/robust.yaml``, same budget and seed) started
   from ``robust_start`` with a ``fitted`` estimator;

each verified on the same 299 fresh rigs as the committed gains (``hydrajax verify``, seed
914014, plus the noise-free grid 0:11000:500 m) and set beside the committed gains'
verification (``experiments/results/verify_robust_<kind>.json``).

Writes experiments/results/estimator_lines/: the gain files, their verification directories
and JSON, and ``estimator_lines.md``.  Steps whose output exists are skipped (``--force``
redoes them).

    python experiments/estimator_lines.py [--controllers efabc,eabc,pi] [--force]
"""

from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys

import jax
import yaml

# Gain files hold float64; loading one in JAX's float32 default would round every gain.
jax.config.update("jax_enable_x64", True)

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))

from verify_table import summary_header, summary_row  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax._pytree import replace  # noqa: E402

OUT = ROOT / "experiments" / "results" / "estimator_lines"
SEED = 914014
SCENARIOS = 299


def _run(argv: list[str], stdout: pathlib.Path | None = None) -> None:
    """Run a hydrajax CLI command from the repository root; stop on failure."""
    print("$", " ".join(argv), flush=True)
    if stdout is None:
        rc = subprocess.run(argv, cwd=ROOT).returncode
    else:
        with open(stdout, "w") as out:
            rc = subprocess.run(argv, cwd=ROOT, stdout=out).returncode
    # verify exits 1 when a spec does not hold at the stated level: that is a result.
    if rc not in (0, 1):
        raise SystemExit(f"{argv[:2]} failed with exit code {rc}")


def _with_fitted_estimator(src: pathlib.Path, dst: pathlib.Path, note: str) -> None:
    """Copy a gain file with ``options.estimator_lines: fitted``, gains untouched."""
    g = gains_io.load_gains(src)
    params = replace(g.params, estimator_lines="fitted")
    prov = {**g.provenance, "estimator_lines_experiment": note}
    gains_io.save_gains(dst, params, prov, g.metrics)


def _verify(gains: pathlib.Path, name: str, force: bool, devices: list[str]) -> pathlib.Path:
    target = OUT / f"verify_{name}.json"
    if force or not target.exists():
        _run(
            [
                "hydrajax", "verify", "--gains", str(gains.relative_to(ROOT)),
                "--scenarios", str(SCENARIOS), "--seed", str(SEED),
                "--out", str((OUT / f"verify_{name}").relative_to(ROOT)), "--json", *devices,
            ],
            stdout=target,
        )  # fmt: skip
    return target


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--controllers", default="efabc,eabc,pi")
    ap.add_argument("--force", action="store_true", help="redo steps whose output exists")
    ap.add_argument("--devices", type=int, default=None, help="passed to tune and verify")
    args = ap.parse_args()
    kinds = [k.strip() for k in args.controllers.split(",") if k.strip()]
    devices = [] if args.devices is None else ["--devices", str(args.devices)]
    OUT.mkdir(parents=True, exist_ok=True)
    rows: list[str] = []
    for kind in kinds:
        committed = ROOT / "tuning" / "results" / f"tuned_{kind}.yaml"
        # 1. swap: the committed gains with a fitted estimator.
        swap = OUT / f"swap_{kind}.yaml"
        if args.force or not swap.exists():
            _with_fitted_estimator(committed, swap, "swap: committed gains, fitted estimator")
        # 2. retuned: the main job from robust_start with a fitted estimator.
        start = OUT / f"robust_start_{kind}_fitted_estimator.yaml"
        config = OUT / f"robust_{kind}_fitted_estimator_config.yaml"
        tuned = OUT / f"tuned_{kind}_fitted_estimator.yaml"
        if args.force or not tuned.exists():
            preset = gains_io.load_preset("robust_start", kind)
            gains_io.save_gains(
                start,
                replace(preset, estimator_lines="fitted"),
                {"source": "robust_start preset, options.estimator_lines: fitted"},
            )
            cfg = yaml.safe_load((ROOT / "tuning" / "robust.yaml").read_text())
            # The file keeps its controller (efabc): `--controller` below switches it and
            # drops the freeze entries that are not the other controller's tunables (CLI).
            cfg["start"] = str(start.relative_to(ROOT))
            config.write_text(
                "# tuning/robust.yaml with the start gains' estimator on fitted lines "
                "(experiments/estimator_lines.py)\n" + yaml.safe_dump(cfg, sort_keys=False)
            )
            _run(
                [
                    "hydrajax", "tune", "--config", str(config.relative_to(ROOT)),
                    "--controller", kind, "--out", str(tuned.relative_to(ROOT)), "--quiet",
                    *devices,
                ]
            )  # fmt: skip
        base = ROOT / "experiments" / "results" / f"verify_robust_{kind}.json"
        rows.append(summary_row(f"{kind}, committed (estimator jw)", base))
        swapped = _verify(swap, f"swap_{kind}", args.force, devices)
        retuned = _verify(tuned, f"tuned_{kind}", args.force, devices)
        rows.append(summary_row(f"{kind}, swap (same gains, estimator fitted)", swapped))
        rows.append(summary_row(f"{kind}, retuned with estimator fitted", retuned))
    lines = [
        "# The controller's estimator on jw or fitted lines",
        "",
        "Generated by `python experiments/estimator_lines.py`.  Truth plant lines fitted n = 6;",
        "estimator n = 4 per line.  Each row: `hydrajax verify` on the same "
        f"{SCENARIOS} rigs (seed {SEED}) x (square, sine), 20 s, plus the noise-free grid",
        "0:11000:500 m.  committed = `tuning/results/tuned_<kind>.yaml`; swap = those gains with",
        "`options.estimator_lines: fitted`; retuned = the robust main job (same config, budget,",
        "seed) from `robust_start` with a fitted estimator.",
        "",
        summary_header(),
        *rows,
        "",
        "Wall times: each retuned job's report (`tuned_<kind>_fitted_estimator.md`).",
    ]
    text = "\n".join(lines) + "\n"
    (OUT / "estimator_lines.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()

"""Forward closed-loop speed of an old commit against the current tree, in one call.

    python experiments/forward_speedup.py [--old COMMIT] [--new COMMIT] [--rounds N]

Both versions time the same forward run: EFABC ``baseline`` gains on a 2 s sine, batch 64
depths 0-11,000 m, ``simulate_closed_loop_batch`` sharded over 2 CPU devices (and on 1),
from their own ``git worktree`` in fresh interpreters (``PYTHONPATH`` points at the
worktree; the worker checks which ``hydrajax`` it imported), each with the XLA options its
own CLI uses (``hydrajax.xla_flags`` where the version has it; the table says which).  Each
worker reports the median of 5 timed calls after a warm-up; the versions alternate (old,
new, old, new, ...) for ``--rounds`` rounds, and the ratio is of the medians over rounds,
so that both are measured under the same machine conditions.  Writes
``experiments/results/forward_speedup.md``.

The target is >= 2x at batch 64 on 2 cores against the commit before the float32/XLA-option
work, the default old commit (6d6efd0).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile

from hydrajax import files

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "forward_speedup.md"

# Only functions every version with the batched closed loop has
# (simulate_closed_loop_batch with devices).
_WORKER = """
import importlib.util, json, os, statistics, sys, time
os.environ["XLA_FLAGS"] = "--xla_force_host_platform_device_count=2"
# The compiler options the version's CLI runs with, if it has them.  Checked by
# file: an editable install of another checkout would otherwise supply the module.
spec = importlib.util.find_spec("hydrajax.xla_flags")
if spec is not None and spec.origin.startswith(sys.argv[1]):
    importlib.import_module("hydrajax.xla_flags").use_fast_cpu_loops()
import jax, jax.numpy as jnp
jax.config.update("jax_enable_x64", True)
import hydrajax
assert hydrajax.__file__.startswith(sys.argv[1]), hydrajax.__file__
from hydrajax import gains_io
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
b, horizon = 64, 2.0
plants = jax.vmap(plant_params_at_depth)(jnp.linspace(0.0, 11000.0, b))
ctrl = broadcast_batch(gains_io.load_preset("baseline", "efabc"), b)
ref = broadcast_batch(make_reference("sine", horizon), b)
def median_s(devices, **kw):
    run = lambda: simulate_closed_loop_batch(plants, ctrl, ref, devices=devices, **kw).force_n
    jax.block_until_ready(run())
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        jax.block_until_ready(run())
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
out = {str(devices): median_s(devices) for devices in (2, 1)}
# A version with SimConfig.plant_precision also runs its float32 plant, 2 devices.
import dataclasses
from hydrajax.simulate import SimConfig
if "plant_precision" in {f.name for f in dataclasses.fields(SimConfig)}:
    out["2 float32 plant"] = median_s(2, config=SimConfig(plant_precision="float32"))
out["xla_flags"] = os.environ["XLA_FLAGS"]
print("RESULT " + json.dumps(out))
"""


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=REPO, check=True, capture_output=True, text=True
    ).stdout.strip()


def _time(tree: pathlib.Path) -> dict[str, float]:
    env = {"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin", "HOME": str(pathlib.Path.home())}
    proc = subprocess.run(
        [sys.executable, "-c", _WORKER, str(tree)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"forward run in {tree} failed:\n{proc.stderr[-2000:]}")
    line = [x for x in proc.stdout.splitlines() if x.startswith("RESULT ")][-1]
    return json.loads(line.removeprefix("RESULT "))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", default="6d6efd0", help="baseline commit (default 6d6efd0)")
    ap.add_argument("--new", default="HEAD", help="commit to compare (default HEAD)")
    ap.add_argument("--rounds", type=int, default=3, help="alternations (default 3)")
    args = ap.parse_args()
    if args.rounds < 1:
        ap.error("--rounds must be >= 1")
    old, new = _git("rev-parse", "--short", args.old), _git("rev-parse", "--short", args.new)
    work = pathlib.Path(tempfile.mkdtemp(prefix="hydrajax-forward-"))
    trees = {}
    try:
        for name, rev in (("old", old), ("new", new)):
            trees[name] = work / name
            _git("worktree", "add", "--detach", str(trees[name]), rev)
        times: dict[str, list[dict[str, float]]] = {"old": [], "new": []}
        for r in range(args.rounds):
            for name in ("old", "new"):
                times[name].append(_time(trees[name]))
                print(f"round {r + 1}: {name} {times[name][-1]}", file=sys.stderr, flush=True)
    finally:
        for tree in trees.values():
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=REPO)
        shutil.rmtree(work, ignore_errors=True)
    keys = ("2", "1", "2 float32 plant")
    med = {
        name: {d: statistics.median(t[d] for t in runs) for d in keys if d in runs[0]}
        for name, runs in times.items()
    }
    steps = 64 * 200 * 40  # trajectory-steps per call: 64 runs x 200 samples x 40 substeps
    lines = [
        "# Forward closed loop: old commit against new, same call",
        "",
        "Generated by `python experiments/forward_speedup.py` (EFABC baseline, 2 s sine, "
        f"batch 64; {args.rounds} alternating rounds of fresh interpreters, each the median of "
        "5 calls after a warm-up).",
        "",
        f"Machine: {platform.machine()}, {platform.platform()}, "
        f"Python {platform.python_version()}.",
        "",
        "| version | commit | devices | median (s) | M trajectory-steps/s |",
        "|---|---|---|---|---|",
    ]
    for name, rev in (("old", old), ("new", new)):
        for d, m in med[name].items():
            shown = d.replace(" float32 plant", ' (`plant_precision="float32"`)')
            lines.append(f"| {name} | {rev} | {shown} | {m:.3f} | {steps / m / 1e6:.2f} |")
    lines += [""]
    for name, rev in (("old", old), ("new", new)):
        lines.append(f"XLA_FLAGS of {name} ({rev}): `{times[name][0]['xla_flags']}`.")
    lines += [
        "",
        f"Speed-up old / new: **{med['old']['2'] / med['new']['2']:.2f}x** on 2 devices, "
        f"{med['old']['1'] / med['new']['1']:.2f}x on 1 (the target is >= 2x on 2).",
    ]
    if "2 float32 plant" in med["new"]:
        lines.append(
            "With the new version's float32 plant (controller and trajectory in float64; "
            "`experiments/results/plant_float32.md` for its accuracy): "
            f"**{med['old']['2'] / med['new']['2 float32 plant']:.2f}x** on 2 devices."
        )
    text = "\n".join(lines) + "\n"
    print(text)
    files.write_text(OUT, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

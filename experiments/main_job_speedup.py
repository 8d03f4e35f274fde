"""Wall time of the default main job, an old commit against the current tree, one run each.

    python experiments/main_job_speedup.py [--old COMMIT] [--new COMMIT] [--runs N]
        [--out FILE.md] [--title TEXT]

Both versions run ``hydrajax tune`` (the built-in default job: the robust EFABC job now,
the three-depth one before) in the same call of
this script on the same machine, one after the other (old, new, old, new, ...), each from
its own ``git worktree`` in a fresh interpreter (``PYTHONPATH`` points at the worktree; the
script checks which ``hydrajax`` was imported).  Writes
``experiments/results/main_job_speedup.md`` with the wall times, their ratio and the
validation losses, and leaves the new run's outputs in ``--keep`` if given.  Every run gets
its own empty persistent-cache folder (``HYDRAJAX_CACHE``), so each is a first run: the
versions share no compiled programs, and neither loads what the other left.

The target is >= 2x; the default old commit is the last one before the batched
performance work (46176fd).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import yaml

from hydrajax import files

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "main_job_speedup.md"

_RUN = """
import sys, time, hydrajax
assert hydrajax.__file__.startswith(sys.argv[1]), hydrajax.__file__
from hydrajax.cli import main
t0 = time.perf_counter()
code = main(["tune", "--quiet", "--out", sys.argv[2]])
print("WALL", time.perf_counter() - t0)
raise SystemExit(code)
"""


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=REPO, check=True, capture_output=True, text=True
    ).stdout.strip()


def _run_job(tree: pathlib.Path, out_yaml: pathlib.Path, timeout_s: float) -> tuple[float, float]:
    """(wall seconds of the whole process, validation loss of the gain file).  A run past
    ``timeout_s`` is killed and reported (the 2-device hang of README "Failure modes" must
    not stall the comparison for ever)."""
    env = {
        "PYTHONPATH": str(tree),
        "PATH": "/usr/bin:/bin",
        "HOME": str(pathlib.Path.home()),
        "HYDRAJAX_CACHE": str(out_yaml.parent / "xla-cache"),  # empty: a first run
    }
    # XLA's execute-pool size, if set here, for both versions alike: a commit from before
    # the CLI's spare threads (cli.common.SPARE_EXECUTE_THREADS) can hang on 2 devices.
    for name in ("PJRT_NPROC", "NPROC"):
        if name in os.environ:
            env[name] = os.environ[name]
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            [sys.executable, "-c", _RUN, str(tree), str(out_yaml)],
            cwd=tree,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout_s,
        )
    except subprocess.TimeoutExpired as exc:
        raise RuntimeError(
            f"main job in {tree} still running after {timeout_s:.0f} s (killed); its last "
            f"output:\n{(exc.stderr or b'')[-2000:]!r}"
        ) from None
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"main job in {tree} failed:\n{proc.stderr[-2000:]}")
    doc = yaml.safe_load(out_yaml.read_text())
    return wall, float(doc["provenance"]["loss_value"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", default="46176fd", help="baseline commit (default 46176fd)")
    ap.add_argument("--new", default="HEAD", help="commit to compare (default HEAD)")
    ap.add_argument("--runs", type=int, default=1, help="runs of each version (default 1)")
    ap.add_argument(
        "--timeout", type=float, default=3600.0, help="seconds before a run is killed (3600)"
    )
    ap.add_argument("--keep", metavar="DIR", help="copy the last new run's outputs here")
    ap.add_argument("--out", default=str(OUT), help=f"markdown file (default {OUT.name})")
    ap.add_argument(
        "--title", default="before and after the performance work", help="what the two versions are"
    )
    args = ap.parse_args()
    old, new = _git("rev-parse", "--short", args.old), _git("rev-parse", "--short", args.new)
    work = pathlib.Path(tempfile.mkdtemp(prefix="hydrajax-speedup-"))
    trees = {}
    try:
        for label, commit in (("old", old), ("new", new)):
            trees[label] = work / label
            _git("worktree", "add", "--detach", str(trees[label]), commit)
        walls: dict[str, list[float]] = {"old": [], "new": []}
        losses: dict[str, float] = {}
        for i in range(args.runs):
            for label in ("old", "new"):
                out_yaml = work / f"{label}-{i}" / "tuned_efabc.yaml"
                out_yaml.parent.mkdir()
                print(f"run {i + 1}/{args.runs}: {label} ({trees[label].name})", flush=True)
                wall, loss = _run_job(trees[label], out_yaml, args.timeout)
                walls[label].append(wall)
                losses[label] = loss
                print(f"  {wall:.1f} s, validation loss {loss:.4f}", flush=True)
        if args.keep:
            src = work / f"new-{args.runs - 1}"
            shutil.copytree(src, args.keep, dirs_exist_ok=True)
    finally:
        for tree in trees.values():
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=REPO)
        shutil.rmtree(work, ignore_errors=True)
    med = {k: statistics.median(v) for k, v in walls.items()}
    lines = [
        f"# Main job wall time: {args.title}",
        "",
        f"Generated by `python experiments/main_job_speedup.py --old {old} --new {new} "
        f"--runs {args.runs}` (the default `hydrajax tune`, both versions in the same call, "
        "alternating, fresh interpreters, each run with an empty compilation cache).",
        "",
        f"Machine: {platform.machine()}, {platform.platform()}, Python "
        f"{platform.python_version()}.",
        "",
        "| version | commit | wall times (s) | median (s) | validation loss |",
        "|---|---|---|---|---|",
    ]
    for label, commit in (("old", old), ("new", new)):
        times = ", ".join(f"{w:.0f}" for w in walls[label])
        lines.append(f"| {label} | {commit} | {times} | {med[label]:.0f} | {losses[label]:.4f} |")
    lines += ["", f"Speed-up (median old / median new): **{med['old'] / med['new']:.2f}x**.", ""]
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    files.write_text(out, "\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

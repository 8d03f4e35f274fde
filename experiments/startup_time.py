"""Start-up time of ``hydrajax fluid --depth-m 0``: a git revision against this tree.

    python experiments/startup_time.py [--before 7905350] [--runs 5]

The "before" package is ``git archive``-d into a temporary folder; both are run as
``python -m hydrajax fluid --depth-m 0`` with ``PYTHONPATH`` pointing at their tree,
alternately (so a change of machine load hits both alike), ``--runs`` times each; the
median wall time is reported.  Also listed: which heavy libraries each imports for that
command (read from ``sys.modules`` after ``cli.main``), and the hydrajax module count.
Writes ``experiments/results/startup_time.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

from hydrajax import files

ROOT = pathlib.Path(__file__).resolve().parents[1]
RESULT = ROOT / "experiments" / "results" / "startup_time.md"
COMMAND = ["-m", "hydrajax", "fluid", "--depth-m", "0"]
HEAVY = ("jax", "numpy", "scipy", "matplotlib", "optax", "yaml")
PROBE = (
    "import sys, json\n"
    "from hydrajax import cli\n"
    "import contextlib, io\n"
    "with contextlib.redirect_stdout(io.StringIO()):\n"
    "    cli.main(['fluid', '--depth-m', '0'])\n"
    f"heavy = [m for m in {HEAVY!r} if m in sys.modules]\n"
    "own = sorted(m for m in sys.modules if m == 'hydrajax' or m.startswith('hydrajax.'))\n"
    "print(json.dumps({'heavy': heavy, 'hydrajax_modules': own}))\n"
)


def _env(tree: pathlib.Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(tree), "JAX_PLATFORMS": "cpu"}


def _time_once(tree: pathlib.Path) -> float:
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, *COMMAND], env=_env(tree), check=True, capture_output=True, cwd=tree
    )
    return time.perf_counter() - t0


def _probe(tree: pathlib.Path) -> dict:
    # cwd = the tree: `python -c` puts the working folder first on sys.path.
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        env=_env(tree),
        check=True,
        capture_output=True,
        text=True,
        cwd=tree,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="7905350", help="git revision to compare with")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        before = pathlib.Path(tmp)
        archive = subprocess.run(
            ["git", "archive", args.before, "hydrajax"], cwd=ROOT, check=True, capture_output=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(before)], input=archive, check=True)
        trees = {f"before ({args.before})": before, "after (this tree)": ROOT}
        for tree in trees.values():  # warm the file cache and __pycache__ once
            _time_once(tree)
        times: dict[str, list[float]] = {k: [] for k in trees}
        for _ in range(args.runs):
            for name, tree in trees.items():
                times[name].append(_time_once(tree))
        probes = {name: _probe(tree) for name, tree in trees.items()}
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines = [
        "# Start-up time of `hydrajax fluid --depth-m 0`",
        "",
        f"`python experiments/startup_time.py --before {args.before} --runs {args.runs}`: "
        f"wall time of the whole process, {args.runs} alternating runs each, median; "
        f"{os.cpu_count()} CPUs, 1-minute load average {load:.1f} at the end (a shared "
        "machine: compare the two rows, not the absolute numbers).",
        "",
        "| tree | median (s) | runs (s) | heavy libraries imported | hydrajax modules |",
        "|---|---|---|---|---|",
    ]
    for name in trees:
        runs = ", ".join(f"{t:.2f}" for t in times[name])
        p = probes[name]
        lines.append(
            f"| {name} | {statistics.median(times[name]):.2f} | {runs} | "
            f"{', '.join(p['heavy'])} | {len(p['hydrajax_modules'])} |"
        )
    after_modules = probes["after (this tree)"]["hydrajax_modules"]
    lines += ["", f"hydrajax modules imported after: {', '.join(after_modules)}", ""]
    RESULT.parent.mkdir(parents=True, exist_ok=True)
    files.write_text(RESULT, "\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Compile time of a second ``hydrajax tune`` on one machine, one run after another.

The CLI keeps compiled programs in a persistent XLA cache (``hydrajax.cli.common.
persistent_compilation_cache``), so a second run of the same job should load its programs
instead of compiling them.  This runs the same ``hydrajax tune`` twice, each in a fresh
interpreter, with a fresh cache folder, and sums JAX's own monitoring events in each:

* ``backend_compile_duration``: XLA compilation, or the load from the persistent cache
  when it hits (JAX times both under this event);
* ``jaxpr_trace_duration`` + ``jaxpr_to_mlir_module_duration``: tracing and lowering
  (Python work that no cache can skip);
* the persistent cache's hits and the compile time they saved;
* per program name, the backend time of the second run (``jax_log_compiles`` names each
  compile just before its event), to show which programs the load time is spent on.

Default job: ``hydrajax tune --quick`` (the built-in robust main job, shortened); pass
other ``hydrajax tune`` arguments after ``--`` (e.g. ``-- --iterations 4``).  ``--old REV``
also measures commit REV in the same call, from its own ``git worktree`` and cache folder,
alternating (REV's pair, this tree's pair; ``--pairs N`` times), so the two can be compared
on one machine state.  Writes experiments/results/second_tune_compile.md (+ .json).
Run:  python experiments/second_tune_compile.py [--old REV [--pairs N]] [--from-json]
      [-- tune arguments]
(``--from-json``: re-render the markdown from the committed JSON, no measuring.)
"""

from __future__ import annotations

import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile

OUT = pathlib.Path(__file__).resolve().parent / "results" / "second_tune_compile.md"
TOP_PROGRAMS = 8

DRIVER = r"""
import json, logging, sys, time
import jax
from jax import monitoring
durations, counts, names, loads = {}, {}, [], []
class _Names(logging.Handler):
    # jax_log_compiles logs "Compiling <name> ..." just before each backend compile (or cache
    # load), so the n-th name belongs to the n-th backend_compile_duration event.
    def emit(self, record):
        message = record.getMessage()
        if message.startswith("Compiling "):
            names.append(message.split(" ")[1])
def on_duration(event, duration, **kwargs):
    durations[event] = durations.get(event, 0.0) + duration
    if event == "/jax/core/compile/backend_compile_duration":
        loads.append(duration)
def on_event(event, **kwargs):
    counts[event] = counts.get(event, 0) + 1
jax.config.update("jax_log_compiles", True)
logger = logging.getLogger("jax._src.interpreters.pxla")
logger.addHandler(_Names())
logger.propagate = False  # keep the log lines off stderr
monitoring.register_event_duration_secs_listener(on_duration)
monitoring.register_event_listener(on_event)
from hydrajax import cli
t0 = time.perf_counter()
code = cli.main(sys.argv[2:])
wall = time.perf_counter() - t0
per_program = {}
for name, d in zip(names, loads):
    n, total = per_program.get(name, (0, 0.0))
    per_program[name] = (n + 1, total + d)
with open(sys.argv[1], "w") as f:
    json.dump({"exit": code, "wall_s": wall, "durations": durations, "counts": counts,
               "paired": len(names) == len(loads), "per_program": per_program,
               "hydrajax": cli.__file__}, f)
"""

EVENTS = {
    "backend_s": "/jax/core/compile/backend_compile_duration",
    "trace_s": "/jax/core/compile/jaxpr_trace_duration",
    "lower_s": "/jax/core/compile/jaxpr_to_mlir_module_duration",
    "saved_s": "/jax/compilation_cache/compile_time_saved_sec",
}


REPO = pathlib.Path(__file__).resolve().parents[1]


def run_twice(tune_args: list[str], tree: pathlib.Path | None = None) -> list[dict]:
    """Two runs of ``hydrajax tune`` with one fresh cache folder; ``tree``: import
    ``hydrajax`` from that checkout (``PYTHONPATH``) instead of the installed one."""
    with tempfile.TemporaryDirectory(prefix="hydrajax-second-tune-") as tmp:
        env = dict(os.environ, HYDRAJAX_CACHE=os.path.join(tmp, "cache"))
        env.pop("JAX_COMPILATION_CACHE_DIR", None)  # JAX's own variable would win
        if tree is not None:
            env["PYTHONPATH"] = str(tree)
        runs = []
        for i in (1, 2):
            report = os.path.join(tmp, f"run{i}.json")
            out = os.path.join(tmp, f"run{i}", "tuned.yaml")
            args = ["tune", *tune_args, "--out", out]
            print(f"run {i}: hydrajax {' '.join(args)}", file=sys.stderr, flush=True)
            subprocess.run(
                [sys.executable, "-c", DRIVER, report, *args],
                env=env,
                check=True,
                stdout=subprocess.DEVNULL,
                cwd=tmp,  # not this checkout: an old tree's PYTHONPATH must win
            )
            r = json.loads(pathlib.Path(report).read_text())
            if tree is not None and not r["hydrajax"].startswith(str(tree)):
                raise RuntimeError(f"imported {r['hydrajax']}, not the tree at {tree}")
            d, c = r["durations"], r["counts"]
            runs.append(
                {
                    "wall_s": r["wall_s"],
                    "exit": r["exit"],
                    **{k: d.get(v, 0.0) for k, v in EVENTS.items()},
                    "programs": c.get("/jax/compilation_cache/compile_requests_use_cache", 0),
                    "cache_hits": c.get("/jax/compilation_cache/cache_hits", 0),
                    "per_program": r["per_program"] if r["paired"] else None,
                }
            )
        return runs


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=REPO, check=True, capture_output=True, text=True
    ).stdout.strip()


def compare_with(old: str, tune_args: list[str], pairs: int) -> dict:
    """``pairs`` x (old commit's two runs, this tree's two runs), alternating."""
    rev = _git("rev-parse", "--short", old)
    work = pathlib.Path(tempfile.mkdtemp(prefix="hydrajax-second-tune-old-"))
    tree = work / rev
    _git("worktree", "add", "--detach", str(tree), rev)
    out: dict = {"old": rev, "new": _git("rev-parse", "--short", "HEAD"), "pairs": []}
    try:
        for i in range(pairs):
            print(f"pair {i + 1}/{pairs}: {rev}", file=sys.stderr, flush=True)
            old_runs = run_twice(tune_args, tree)
            print(f"pair {i + 1}/{pairs}: this tree", file=sys.stderr, flush=True)
            out["pairs"].append({"old": old_runs, "new": run_twice(tune_args)})
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=REPO)
    return out


def _comparison_lines(cmp: dict) -> list[str]:
    lines = [
        "",
        f"Against {cmp['old']} in the same call (`--old {cmp['old']}`; this tree was "
        f"{cmp['new']} plus any uncommitted change; alternating, each version its own fresh "
        "cache folder), second run:",
        "",
        "| pair | version | XLA compile or cache load (s) | trace + lower (s) | programs | "
        "wall (s) |",
        "|---|---|---|---|---|---|",
    ]
    for i, pair in enumerate(cmp["pairs"], 1):
        for label in ("old", "new"):
            r = pair[label][1]
            name = cmp["old"] if label == "old" else "this tree"
            lines.append(
                f"| {i} | {name} | {r['backend_s']:.2f} | {r['trace_s'] + r['lower_s']:.1f} | "
                f"{r['programs']} | {r['wall_s']:.1f} |"
            )
    med = {k: statistics.median(p[k][1]["backend_s"] for p in cmp["pairs"]) for k in ("old", "new")}
    lines += [
        "",
        f"Median second-run load: {med['old']:.2f} s ({cmp['old']}) against {med['new']:.2f} s "
        f"(this tree), {med['old'] / med['new']:.2f}x.",
    ]
    return lines


def main() -> None:
    from hydrajax import files

    argv = sys.argv[1:]
    tune_args = argv[argv.index("--") + 1 :] if "--" in argv else ["--quick"]
    own = argv[: argv.index("--") if "--" in argv else len(argv)]
    old = own[own.index("--old") + 1] if "--old" in own else None
    pairs = int(own[own.index("--pairs") + 1]) if "--pairs" in own else 1
    cmp_path = OUT.with_name("second_tune_compile_vs_old.json")
    cmp = None
    if "--from-json" in own:
        runs = json.loads(OUT.with_suffix(".json").read_text())  # re-render, no measuring
        cmp = json.loads(cmp_path.read_text()) if cmp_path.exists() else None
    elif old is not None:
        cmp = compare_with(old, tune_args, pairs)
        runs = cmp["pairs"][-1]["new"]  # this tree's last pair is the main table
    else:
        runs = run_twice(tune_args)
    lines = [
        "# Compile time of a second `hydrajax tune`",
        "",
        f"Generated by `python experiments/second_tune_compile.py` (`hydrajax tune "
        f"{' '.join(tune_args)}`, twice, fresh interpreters, one fresh cache folder).",
        "",
        "| run | wall (s) | XLA compile or cache load (s) | trace (s) | lower (s) | "
        "programs | persistent-cache hits | compile time saved (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for i, r in enumerate(runs, 1):
        lines.append(
            f"| {i} | {r['wall_s']:.1f} | {r['backend_s']:.1f} | {r['trace_s']:.1f} | "
            f"{r['lower_s']:.1f} | {r['programs']} | {r['cache_hits']} | {r['saved_s']:.1f} |"
        )
    second = runs[1]
    lines += [
        "",
        f"Second run: {second['backend_s']:.1f} s in XLA compile / cache load (the target is "
        f"< 5 s compiling), {second['trace_s'] + second['lower_s']:.1f} s tracing and "
        "lowering (Python, never cached).",
    ]
    before_path = OUT.with_name("second_tune_compile_threshold_0.5s.json")
    if before_path.exists():  # an earlier run of this script, before the CLI cached everything
        b1, b2 = json.loads(before_path.read_text())
        lines += [
            "",
            "Before (the CLI's threshold then, `jax_persistent_cache_min_compile_time_secs` = "
            f"0.5 s; this script's earlier run, raw numbers in `{before_path.name}`): "
            f"run 1 {b1['wall_s']:.1f} s wall, {b1['backend_s']:.1f} s compile; run 2 "
            f"{b2['wall_s']:.1f} s wall, {b2['backend_s']:.1f} s compile or load, "
            f"{b2['cache_hits']} of {b2['programs']} programs from the cache.  Now every "
            "program is cached (the table above).",
        ]
    per = second.get("per_program")
    if per:
        ranked = sorted(per.items(), key=lambda kv: -kv[1][1])
        top, rest = ranked[:TOP_PROGRAMS], ranked[TOP_PROGRAMS:]
        lines += [
            "",
            f"Second run, where the XLA compile / cache-load time goes (the {TOP_PROGRAMS} "
            "programs that take longest; a name can cover several shapes):",
            "",
            "| program | programs | load (s) |",
            "|---|---|---|",
        ]
        for name, (n, t) in top:
            lines.append(f"| `{name}` | {n} | {t:.2f} |")
        lines.append(
            f"| all {sum(n for _, (n, _) in rest)} others (mostly single eager operations) "
            f"| {sum(n for _, (n, _) in rest)} | {sum(t for _, (_, t) in rest):.2f} |"
        )
    if cmp is not None:
        lines += _comparison_lines(cmp)
    text = "\n".join(lines) + "\n"
    print(text)
    files.write_text(OUT, text)
    files.write_text(OUT.with_suffix(".json"), json.dumps(runs, indent=1) + "\n")
    if cmp is not None and "--from-json" not in own:
        files.write_text(cmp_path, json.dumps(cmp, indent=1) + "\n")


if __name__ == "__main__":
    main()

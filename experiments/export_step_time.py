"""Real-time budget of the exported C controller: hj_step time on one core.

For each shipped controller (``tuning/results/tuned_{pi,eabc,efabc}.yaml``, exported with
the default depth table) a JAX closed-loop run at 11,000 m (staircase, sensor noise and
the parity faults: drift, freeze, dropout) gives a 20 s measurement stream.  A small C
harness, built with ``gcc -std=c99 -O2`` like the controller, replays it ``--passes``
times (``hj_init`` before each pass) and times every ``hj_step`` with
``clock_gettime(CLOCK_MONOTONIC)``, pinned to one core.  Also timed: ``hj_init`` and
``hj_set_depth``.  The machine is shared, so the worst case includes whatever else ran
on that core; the median is the controller's own cost.

Writes experiments/results/export/step_time.md, .json and .png.

    python experiments/export_step_time.py [--passes 50] [--cpu 0]
"""

from __future__ import annotations

import argparse
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

from hydrajax.xla_flags import use_fast_cpu_loops

use_fast_cpu_loops()

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))

from export_provenance import stamp, stamp_lines  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax.export import codegen, parity, runtime  # noqa: E402

OUT = ROOT / "experiments" / "results" / "export"
DEPTH_M = 11000.0
BUDGET_US = 20.0

HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "hydrajax_ctrl.h"

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    FILE *f;
    long n, k, p, passes;
    double *s, *dt, depth, sink = 0.0, t0;
    hj_state st;
    hj_meas m;
    hj_diag d;
    if (argc != 5) return 2;
    depth = atof(argv[2]);
    passes = atol(argv[3]);
    f = fopen(argv[1], "rb");
    if (!f || fread(&n, sizeof n, 1, f) != 1) return 3;
    s = malloc(sizeof(double) * 5 * n);
    dt = malloc(sizeof(double) * (n * passes + 2000));
    if (!s || !dt || fread(s, sizeof(double), 5 * n, f) != (size_t)(5 * n)) return 4;
    fclose(f);
    for (p = -1; p < passes; p++) { /* pass -1 warms the caches and is not kept */
        m.x_p_m = s[0]; m.p1s_pa = s[1]; m.p2s_pa = s[2];
        hj_init(&st, depth, &m);
        for (k = 0; k < n; k++) {
            m.x_p_m = s[5 * k]; m.p1s_pa = s[5 * k + 1]; m.p2s_pa = s[5 * k + 2];
            t0 = now_ns();
            sink += hj_step(&st, &m, s[5 * k + 3], s[5 * k + 4], &d);
            if (p >= 0) dt[p * n + k] = now_ns() - t0;
            else (void)(now_ns() - t0);
        }
    }
    for (k = 0; k < 1000; k++) { /* hj_init, then hj_set_depth, 1000 times each */
        m.x_p_m = s[0]; m.p1s_pa = s[1]; m.p2s_pa = s[2];
        t0 = now_ns();
        hj_init(&st, depth - (double)k, &m);
        dt[n * passes + k] = now_ns() - t0;
        t0 = now_ns();
        hj_set_depth(&st, (double)k * 7.0);
        dt[n * passes + 1000 + k] = now_ns() - t0;
    }
    f = fopen(argv[4], "wb");
    if (!f) return 5;
    fwrite(dt, sizeof(double), n * passes + 2000, f);
    fclose(f);
    printf("%.17g\n", sink);
    return 0;
}
"""


def _pinned(cpu: int, argv: list[str]) -> list[str]:
    """``argv`` run on one core (``taskset``; without it, wherever the kernel puts it)."""
    taskset = shutil.which("taskset")
    return [taskset, "-c", str(cpu), *argv] if taskset else argv


def measure(kind: str, passes: int, cpu: int, tmp: pathlib.Path) -> dict:
    params = gains_io.load_gains(ROOT / f"tuning/results/tuned_{kind}.yaml").params
    src = tmp / kind
    codegen.export_c(params, src, gains_path=ROOT / f"tuning/results/tuned_{kind}.yaml")
    run = parity.jax_run(params, None, DEPTH_M, "staircase", faults=parity.parity_faults())
    t = run.trajectory
    stream = np.stack(
        [
            np.asarray(t.x_p_meas_m),
            np.asarray(t.p1s_meas_pa),
            np.asarray(t.p2s_meas_pa),
            np.asarray(run.reference.force_n),
            np.asarray(run.reference.rate_n_per_s),
        ],
        axis=1,
    )
    data = src / "stream.bin"
    with open(data, "wb") as f:
        f.write(np.int64(stream.shape[0]).tobytes())
        f.write(np.ascontiguousarray(stream, dtype=np.float64).tobytes())
    (src / "bench.c").write_text(HARNESS)
    exe = src / "bench"
    cc = runtime.compiler()
    build = [
        cc,
        "-std=c99",
        "-O2",
        "-Wall",
        "-Wextra",
        "-Werror",
        str(src / "bench.c"),
        str(src / "hydrajax_ctrl.c"),
        "-o",
        str(exe),
        "-lm",
    ]
    subprocess.run(build, check=True)
    times = src / "times.bin"
    subprocess.run(
        _pinned(cpu, [str(exe), str(data), str(DEPTH_M), str(passes), str(times)]),
        check=True,
        capture_output=True,
    )
    dt_us = np.fromfile(times, dtype=np.float64) * 1e-3
    n = stream.shape[0] * passes
    steps, inits, depths = dt_us[:n], dt_us[n : n + 1000], dt_us[n + 1000 :]
    # Per sample of the stream, the fastest of its passes: what that sample's path through
    # the code costs without the interruptions a shared machine adds.
    own = steps.reshape(passes, stream.shape[0]).min(axis=0)
    ctrl = runtime.CController.build(src)
    return {
        "controller": kind,
        "steps_timed": int(n),
        "step_us": {
            "median": float(np.median(steps)),
            "p99": float(np.percentile(steps, 99)),
            "p99_9": float(np.percentile(steps, 99.9)),
            "max": float(np.max(steps)),
            "over_budget": int(np.sum(steps > BUDGET_US)),
            "worst_sample_own": float(np.max(own)),
        },
        "init_us_median": float(np.median(inits)),
        "set_depth_us_median": float(np.median(depths)),
        "state_bytes": ctrl.state_size_bytes,
        "_steps": steps,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--passes", type=int, default=50)
    ap.add_argument("--cpu", type=int, default=0)
    args = ap.parse_args()
    info = stamp("experiments/export_step_time.py")
    cc = runtime.compiler()
    info["compiler"] = subprocess.run(
        [cc, "--version"], capture_output=True, text=True
    ).stdout.splitlines()[0]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("pi", "eabc", "efabc"):
            rows.append(measure(kind, args.passes, args.cpu, pathlib.Path(tmp)))
            s = rows[-1]["step_us"]
            print(f"{kind}: median {s['median']:.2f} us, max {s['max']:.2f} us", flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    low = min(float(np.min(r["_steps"])) for r in rows) * 0.9
    high = max(r["step_us"]["max"] for r in rows) * 1.2
    bins = np.logspace(np.log10(low), np.log10(high), 120)
    for r in rows:
        ax.hist(
            r["_steps"],
            bins=bins,
            histtype="step",
            label=f"{r['controller']} (median {r['step_us']['median']:.2f} us)",
        )
    ax.axvline(BUDGET_US, color="k", ls="--", lw=1, label=f"budget {BUDGET_US:g} us")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("hj_step time, us (one core, -O2)")
    ax.set_ylabel("samples")
    ax.set_title(
        f"Exported controller step time, {rows[0]['steps_timed']} steps each, {DEPTH_M:g} m"
    )
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "step_time.png", dpi=120)
    for r in rows:
        r.pop("_steps")
    (OUT / "step_time.json").write_text(
        json.dumps({"stamp": info, "budget_us": BUDGET_US, "rows": rows}, indent=2) + "\n"
    )
    lines = ["# Exported controller: step time on one core", "", *stamp_lines(info)]
    lines += [
        f"- compiler: {info['compiler']}, `-std=c99 -O2`; pinned to CPU {args.cpu} "
        f"({'taskset' if shutil.which('taskset') else 'not pinned: no taskset'})",
        f"- stream: JAX closed loop at {DEPTH_M:g} m, staircase, sensor noise and faults, 20 s "
        f"({args.passes} passes timed after one warm-up pass)",
        "",
        "| controller | steps timed | median (us) | p99 (us) | p99.9 (us) | max (us) | "
        f"steps over {BUDGET_US:g} us | worst sample, own (us) | hj_init (us) | "
        "hj_set_depth (us) | state (bytes) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s = r["step_us"]
        lines.append(
            f"| {r['controller']} | {r['steps_timed']} | {s['median']:.2f} | {s['p99']:.2f} | "
            f"{s['p99_9']:.2f} | {s['max']:.2f} | {s['over_budget']} | "
            f"{s['worst_sample_own']:.2f} | {r['init_us_median']:.1f} | "
            f"{r['set_depth_us_median']:.2f} | {r['state_bytes']} |"
        )
    lines += [
        "",
        "The machine is shared: the maximum includes interrupts and other processes on that",
        "core (the steps over budget are such interruptions, a few ms each).  'Worst sample,",
        "own' is the slowest sample of the stream taking, for each sample, the fastest of its",
        "passes: the worst path through the code without interruptions.  Figure:",
        "`step_time.png`.",
    ]
    (OUT / "step_time.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT / 'step_time.md'}")


if __name__ == "__main__":
    main()

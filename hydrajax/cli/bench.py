"""``hydrajax bench [--json] [--quick]``: the issue-5 benchmark (see ``hydrajax.studies.bench``).

Registered by ``hydrajax.cli.build_parser``.  Prints a summary table, or the full result as
JSON (SI seconds, MB) with ``--json``; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from hydrajax.cli.rig import add_rig_argument


def add_bench_parser(sub: Any, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``bench`` subcommand to ``sub``."""
    p = sub.add_parser(
        "bench",
        parents=parents,
        help="speed / memory benchmark of the closed loop and the tuning gradient",
    )
    p.add_argument("--json", action="store_true", help="print the full result as JSON")
    p.add_argument(
        "--quick", action="store_true", help="small batches and horizons (about a minute)"
    )
    add_rig_argument(
        p,
        help="rig file (schema hydrajax.rig/v1): time the forward loop and the tuning loss on "
        "your rig (the other parts stay on the paper's; the JSON's rig_applies_to)",
    )
    p.set_defaults(handler=run_bench)


def summary(r: dict[str, Any]) -> str:
    """Human-readable table of a ``run_benchmark`` result."""
    fmt = lambda x, spec: "n/a" if x is None else format(x, spec)  # noqa: E731
    lines = [f"hydrajax bench ({'quick' if r['quick'] else 'full'}, median of {r['repeats']})"]
    if r.get("rig_applies_to") not in (None, "all"):
        lines.append(
            f"rig {r['rig']['name']!r} ({r['rig']['hash'][:19]}) for: "
            + ", ".join(r["rig_applies_to"])
            + "; the rest on the paper's rig"
        )
    for b, v in r["forward"].items():
        lines.append(
            f"forward batch {b:>5}: {v['traj_steps_per_s'] / 1e6:7.2f} M traj-steps/s, "
            f"{v['sim_s_per_wall_s']:8.1f} sim s / wall s, compile {v['compile_s']:.1f} s"
        )
    rl = r.get("robust_loss")
    if rl:
        lines.append(
            f"robust loss ({rl['runs']} runs x {rl['horizon_s']:g} s, {rl['devices']} devices): "
            f"forward {rl['forward_s']:.3f} s, value-and-grad {rl['value_and_grad_s']:.3f} s, "
            f"grad_over_forward {rl['grad_over_forward']:.2f}"
        )
    t = r["tuning_loss"]
    lines += [
        f"nominal loss ({t['batch']} runs x {t['horizon_s']:g} s, {t['parameters']} params): "
        f"forward {t['forward_s']:.3f} s, value-and-grad {t['value_and_grad_s']:.3f} s, "
        f"grad_over_forward {t['grad_over_forward']:.2f}",
        f"compile value-and-grad {t['compile_value_and_grad_s']:.1f} s; XLA temp "
        f"{fmt(t['xla_temp_mb'], '.0f')} MB; peak RSS {r['peak_rss_mb']:.0f} MB "
        f"(one tuning iteration alone: {fmt(r['tuning_iteration_peak_rss_mb'], '.0f')} MB)",
        f"float32 / float64 at batch 64: {fmt(r['float32_speedup_batch64'], '.2f')}x",
    ]
    sh = r.get("sharded")
    if sh:
        lines.append(
            f"sharded over {sh['devices']} devices: tuning value-and-grad "
            f"{sh['tuning_loss']['value_and_grad_s']:.3f} s"
        )
    lines += [
        f"speedup vs numpy RK4 loop: {fmt(r['speedup_vs_numpy'], '.0f')}x, "
        f"vs scipy solve_ivp: {fmt(r['speedup_vs_scipy'], '.0f')}x (per trajectory, batch 64)",
    ]
    vs = r.get("vs_numba")
    if vs:
        lines.append(
            "JAX open-loop plant / numba prange per trajectory-step: "
            + ", ".join(f"batch {b} {v:.2f}" for b, v in vs.items())
        )
    else:
        lines.append('vs numba: n/a (pip install -e ".[bench]")')
    return "\n".join(lines)


def run_bench(args: argparse.Namespace) -> int:
    from hydrajax.cli.rig import load_rig_argument
    from hydrajax.studies.bench import run_benchmark

    rig = load_rig_argument(getattr(args, "rig", None))
    result = run_benchmark(quick=args.quick, progress=sys.stderr, rig=rig)
    print(json.dumps(result, indent=2) if args.json else summary(result))
    return 0

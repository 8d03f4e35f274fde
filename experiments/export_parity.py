"""Parity of the exported C controller with the JAX controller, measured.

1. Open-loop replay: the measurement streams of JAX closed-loop runs (sensor noise and the
   parity faults: P_1s drift from 5 s, x_p frozen from 14 s, P_2s NaN from 16 s) at 0,
   4500 and 11,000 m, for the three shipped controllers, on square, sine and staircase
   references, 20 s each, fed to the C code sample by sample: the largest differences of
   the command, the estimated force, the scheduled gains and the adaptive estimates.
2. In the loop: the JAX plant closed around the C controller against the JAX closed loop,
   the indices of ``metrics.indices`` (square reference, same noise and faults).
3. The same on a modified rig (longer and wider lines, 21 MPa, half the load stiffness,
   aerated oil, Ts = 5 ms).
4. libm against XLA: exp, log1p and tanh (tanh is not used by the controller) on the
   argument ranges the controller meets, as ulps of difference.

Writes experiments/results/export/parity.md and .json.

    python experiments/export_parity.py
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import subprocess
import sys
import tempfile

from hydrajax.xla_flags import use_fast_cpu_loops

use_fast_cpu_loops()

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import ctypes  # noqa: E402

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))

from export_provenance import stamp, stamp_lines  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax import rig as rig_mod  # noqa: E402
from hydrajax.export import codegen, parity, runtime  # noqa: E402
from hydrajax.export import tables as tables_mod  # noqa: E402

OUT = ROOT / "experiments" / "results" / "export"
KINDS = ("pi", "eabc", "efabc")
DEPTHS_M = (0.0, 4500.0, 11000.0)
REFERENCES = ("square", "sine", "staircase")
GRID = np.array([0.0, 4500.0, 5500.0, 11000.0])
HEADER = (
    "| controller | depth (m) | reference | u | at sample | u after the first | force | k1 | k2 "
    "| theta4 | theta5 | held samples | index (in loop) |"
)


def modified_rig() -> rig_mod.Rig:
    base = rig_mod.Rig()
    return dataclasses.replace(
        base,
        name="modified rig (parity)",
        beta_e_scale=0.8,
        line=dataclasses.replace(base.line, length_m=5.0, diameter_m=0.005),
        cylinder=dataclasses.replace(base.cylinder, stiffness_n_per_m=0.5 * 2.0e7),
        valve=dataclasses.replace(base.valve, p_supply_pa=21e6),
        ts_s=0.005,
    )


LIBM = r"""
#include <math.h>
void apply(int which, const double *x, double *y, long n)
{
    long i;
    for (i = 0; i < n; i++) {
        y[i] = which == 0 ? exp(x[i]) : (which == 1 ? log1p(x[i]) : tanh(x[i]));
    }
}
"""


def libm_vs_xla(tmp: pathlib.Path) -> list[dict]:
    (tmp / "libm.c").write_text(LIBM)
    lib = tmp / "libm_apply.so"
    subprocess.run(
        [runtime.compiler(), "-O2", "-fPIC", "-shared", str(tmp / "libm.c"), "-o", str(lib), "-lm"],
        check=True,
    )
    c = ctypes.CDLL(str(lib))
    c.apply.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_long]
    rng = np.random.default_rng(0)
    n = 1_000_000
    cases = [
        (
            "exp",
            0,
            jnp.exp,
            rng.uniform(-100.0, 0.0, n),
            "fuzzy memberships, soft bounds: [-100, 0]",
        ),
        (
            "log1p",
            1,
            jnp.log1p,
            rng.uniform(0.0, 1.0, n),
            "soft bounds, log1p(exp(-abs x)): [0, 1]",
        ),
        ("tanh", 2, jnp.tanh, rng.uniform(-20.0, 20.0, n), "not used by the controller: [-20, 20]"),
    ]
    out = []
    for name, which, fn, x, where in cases:
        y_c = np.empty(n)
        c.apply(which, x.ctypes.data, y_c.ctypes.data, n)
        y_x = np.asarray(jax.jit(fn)(jnp.asarray(x)))
        ulp = np.abs(y_c - y_x) / np.spacing(np.abs(y_x))
        rel = np.abs(y_c - y_x) / np.abs(y_x)
        out.append(
            {
                "function": name,
                "arguments": where,
                "samples": n,
                "differ_fraction": float(np.mean(y_c != y_x)),
                "max_ulp": float(np.max(ulp)),
                "max_rel": float(np.max(rel)),
            }
        )
        print(f"{name}: {out[-1]}", flush=True)
    return out


def _export(params, rig, tmp: pathlib.Path, label: str):
    tables = tables_mod.export_tables(params, rig, GRID)
    d = tmp / label
    codegen.write_c(d, tables, codegen.provenance(params, None, rig, None, GRID))
    return runtime.CController.build(d), tables


def main() -> None:
    info = stamp("experiments/export_parity.py")
    replay, rig_rows = [], []
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = pathlib.Path(tmp_name)
        functions = libm_vs_xla(tmp)
        for rig in (None, modified_rig()):
            for kind in KINDS:
                params = gains_io.load_gains(ROOT / f"tuning/results/tuned_{kind}.yaml").params
                ctrl, tables = _export(
                    params, rig, tmp, f"{kind}_{'paper' if rig is None else 'mod'}"
                )
                for depth in DEPTHS_M:
                    refs = REFERENCES if rig is None else ("square",)
                    for ref in refs:
                        run = parity.jax_run(params, rig, depth, ref, faults=parity.parity_faults())
                        e = parity.replay_errors(ctrl, run, params, tables)._asdict()
                        row = {"controller": kind, "depth_m": depth, "reference": ref, **e}
                        if ref == "square":
                            traj_c = parity.in_loop(ctrl, run)
                            diffs = parity.index_differences(
                                run.trajectory, traj_c, ref, run.config.ts_s
                            )
                            row["index_rel_max"] = max(diffs.values())
                            row["index_rel"] = diffs
                        (replay if rig is None else rig_rows).append(row)
                        print(
                            f"{'paper' if rig is None else 'modified'} {kind} {depth:g} m {ref}: "
                            f"u {e['u_rel']:.2e}, F {e['force_rel']:.2e}, "
                            f"index {row.get('index_rel_max', float('nan')):.2e}",
                            flush=True,
                        )
    OUT.mkdir(parents=True, exist_ok=True)
    data = {"stamp": info, "replay": replay, "modified_rig": rig_rows, "libm_vs_xla": functions}
    (OUT / "parity.json").write_text(json.dumps(data, indent=2, default=float) + "\n")

    def worst(rows, key):
        return max(r[key] for r in rows)

    lines = ["# Exported controller: parity with the JAX controller", "", *stamp_lines(info)]
    lines += [
        "Streams: JAX closed loop, 20 s, sensor noise (0.1 um, 20 kPa, 100 Pa A/D step) and",
        f"faults {', '.join(parity.PARITY_FAULTS)}; C code built with `-std=c99 -O2`.",
        "Errors are maxima over every sample, relative to the range: u_max for the command,",
        "A1 P_s for the force, k_max - k_min for the gains, theta_max - theta_min for the",
        "adaptive estimates.  Index: max over the indices of |I_C - I_JAX| / max(|I|).",
        "The first sample carries the rest-state solve (Gaussian elimination in C, LAPACK's",
        "LU in JAX); 'u after the first' is the command difference over the other samples.",
        "",
        "## Open-loop replay and in the loop, paper rig",
        "",
        HEADER,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]

    def table(rows):
        out = []
        for r in rows:
            idx = f"{r['index_rel_max']:.1e}" if "index_rel_max" in r else ""
            out.append(
                f"| {r['controller']} | {r['depth_m']:g} | {r['reference']} | {r['u_rel']:.1e} | "
                f"{r['u_worst_sample']} | {r['u_rel_after_first']:.1e} | {r['force_rel']:.1e} | "
                f"{r['k1_rel']:.1e} | {r['k2_rel']:.1e} | "
                f"{r['theta4_rel']:.1e} | {r['theta5_rel']:.1e} | {r['held_samples']} | {idx} |"
            )
        return out

    lines += table(replay)
    lines += [
        "",
        "## Modified rig: 5 m x 5 mm lines, 21 MPa, half the load stiffness, beta_e x 0.8, "
        "Ts = 5 ms",
        "",
        HEADER,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += table(rig_rows)
    lines += [
        "",
        "## Worst case per controller",
        "",
        "| controller | u | force | k1, k2 | index |",
        "|---|---|---|---|---|",
    ]
    for kind in KINDS:
        rows = [r for r in replay + rig_rows if r["controller"] == kind]
        looped = [r for r in rows if "index_rel_max" in r]
        lines.append(
            f"| {kind} | {worst(rows, 'u_rel'):.1e} | {worst(rows, 'force_rel'):.1e} | "
            f"{max(worst(rows, 'k1_rel'), worst(rows, 'k2_rel')):.1e} | "
            f"{worst(looped, 'index_rel_max'):.1e} |"
        )
    lines += [
        "",
        "## libm (C) against XLA (JAX), 10^6 arguments each",
        "",
        "| function | arguments | differing | max ulp | max relative |",
        "|---|---|---|---|---|",
    ]
    for f in functions:
        lines.append(
            f"| {f['function']} | {f['arguments']} | {100 * f['differ_fraction']:.2f} % | "
            f"{f['max_ulp']:.0f} | {f['max_rel']:.1e} |"
        )
    rows = replay + rig_rows
    flags_agree = all(r["held_equal"] and not r["saturated_mismatch"] for r in rows)
    outside = sum(r["out_of_range"] for r in rows)
    lines += [
        "",
        f"Held and saturated flags agree at every sample of every run: "
        f"{'yes' if flags_agree else 'no'}.  Samples outside the C code's plausibility "
        f"window: {outside}.",
    ]
    (OUT / "parity.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT / 'parity.md'}")


if __name__ == "__main__":
    main()

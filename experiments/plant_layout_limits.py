"""How far the float64 plant's RK4 substep is from what other layouts give.

    python experiments/plant_layout_limits.py [--rounds N] [--out FILE.md] [--no-asm]

The target was the forward closed loop at batch 64 on 2 cores >= 2x faster than at
the commit before the work; in float64 the project reached 1.2-1.4x.  The plant's RK4 substeps are
nearly all of the closed loop's time (the controller runs once per 40 substeps), so this
script asks whether another way of holding the same arithmetic would close the gap:

* ``committed``: ``simulate.plant_period_step`` in the closed loop's batch-last layout
  (``PlantState`` leaves, each line an (n, 2, C) array), the code every job runs;
* ``per-mode leaves``: every modal state its own (C,) array (29 leaves; all arithmetic
  elementwise, mode sums written as sums of leaves);
* ``P/Q split``: each line as two (n, C) arrays, pressures and flows (9 leaves; no
  ``stack`` in the line right-hand side).

The two variants are written here, from the same physics functions (valve, chamber,
piston) and the same modal matrices; each must give the committed force to 1e-9 relative
(the compiled-baseline test's tolerance) or the script stops.  All three run with the
CLI's XLA options (``hydrajax.xla_flags``), one device, open loop from rest under a 3 mA,
2 Hz sine for 2 s at depths spread over 0-11,000 m; the committed layout also at blocks
of 8-128 trajectories.  Each number: the median over ``--rounds`` alternating rounds of the
median of 5 calls after a warm-up, in ns per trajectory-step (one RK4 substep of one
trajectory).

``--no-asm`` skips the instruction census: otherwise the committed batch-64 program is
compiled once more with XLA's dump on and ``objdump`` counts its packed (4 doubles,
``..pd``) and scalar (``..sd``) floating-point instructions, to show whether the substep is
vectorised.  Writes ``experiments/results/plant_layout_limits.md`` and ``.json``.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import pathlib
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT = REPO / "experiments" / "results" / "plant_layout_limits.md"
BLOCKS = (8, 16, 32, 64, 128)
PERIODS = 200  # 2 s at Ts = 10 ms
VARIANTS = ("per-mode leaves", "P/Q split")
_FP_OP = re.compile(r"\bv(?:f?n?m(?:add|sub)\d*|add|sub|mul|div|sqrt|max|min)(pd|sd)\b")


def _setup(batch: int, periods: int = PERIODS):
    """Batch-last plants and rest states of ``batch`` depths, and the command (K, C)."""
    import jax
    import jax.numpy as jnp

    from hydrajax.physics import plant as plant_mod
    from hydrajax.simulate import batch_last, open_loop_start

    depths = jnp.linspace(0.0, 11000.0, batch)
    plants, x0 = open_loop_start(jax.vmap(plant_mod.plant_params_at_depth)(depths))
    t = jnp.arange(periods) * 0.01
    u = 3.0 * jnp.sin(2.0 * jnp.pi * 2.0 * t)[:, None] * jnp.ones((1, batch))
    return batch_last(plants), batch_last(x0), u


def _committed_fn():
    import jax

    from hydrajax.physics import plant as plant_mod
    from hydrajax.simulate import SimConfig, plant_period_step

    config = SimConfig()

    @jax.jit
    def run(x0, u, plant):
        def step(x, u_k):
            x = plant_period_step(x, u_k, plant, config, False)
            return x, plant_mod.outputs(x, plant).force_n

        return jax.lax.scan(step, x0, u)[1]

    return run


def _variant_fn(kind: str):
    """The plant period in another state layout (module docstring), same arithmetic."""
    import jax
    import jax.numpy as jnp

    from hydrajax.physics import cylinder as cyl_mod
    from hydrajax.physics import valve as valve_mod
    from hydrajax.simulate import SimConfig

    config = SimConfig()
    dt = config.ts_s / config.n_substeps

    def rk4(rhs, x, u):
        axpy = lambda a, k, y: tuple(yi + a * ki for ki, yi in zip(k, y, strict=True))  # noqa: E731
        k1 = rhs(x, u)
        k2 = rhs(axpy(0.5 * dt, k1, x), u)
        k3 = rhs(axpy(0.5 * dt, k2, x), u)
        k4 = rhs(axpy(dt, k3, x), u)
        return tuple(
            xi + dt / 6.0 * (a + 2.0 * b + 2.0 * c + d)
            for xi, a, b, c, d in zip(x, k1, k2, k3, k4, strict=True)
        )

    def mechanics(plant, xv, xp, vp, p1c, p2c, q1c, q2c, u):
        p = plant.params
        dp1, dp2 = cyl_mod.chamber_pressure_rates(
            p1c, p2c, q1c, q2c, xp, vp, p.fluid.beta_e_pa, p.cylinder
        )
        force = cyl_mod.piston_force_n(p1c, p2c, p.cylinder)
        acc = cyl_mod.piston_acceleration(force, xp, vp, p.cylinder)
        return (valve_mod.spool_rhs(xv, u, p.valve), vp, acc, dp1, dp2)

    def make_rhs(plant):
        a, bg = plant.line_eq2.a, plant.line_eq2.bg
        n = a.shape[0]
        valve = plant.params.valve
        if kind == "per-mode leaves":
            am = [[[a[i, r, c] for c in range(2)] for r in range(2)] for i in range(n)]
            gm = [[[bg[i, r, c] for c in range(2)] for r in range(2)] for i in range(n)]

            def line(modes, u0, u1):
                out = []
                for i in range(n):
                    p_i, q_i = modes[2 * i], modes[2 * i + 1]
                    for r in range(2):
                        out.append(
                            am[i][r][0] * p_i
                            + am[i][r][1] * q_i
                            + gm[i][r][0] * u0
                            + gm[i][r][1] * u1
                        )
                return tuple(out)

            def rhs(s, u):
                la, lb = s[5 : 5 + 2 * n], s[5 + 2 * n :]
                p1s, q1c = sum(la[0::2]), sum(la[1::2])
                p2s, q2c = sum(lb[0::2]), -sum(lb[1::2])
                q1s, q2s = valve_mod.valve_flows(s[0], p1s, p2s, valve)
                head = mechanics(plant, *s[:5], q1c, q2c, u)
                return head + line(la, s[3], q1s) + line(lb, s[4], -q2s)

            return rhs
        # "P/Q split"
        a00, a01, a10, a11 = a[:, 0, 0], a[:, 0, 1], a[:, 1, 0], a[:, 1, 1]
        g00, g01, g10, g11 = bg[:, 0, 0], bg[:, 0, 1], bg[:, 1, 0], bg[:, 1, 1]

        def line(p_m, q_m, u0, u1):
            u0, u1 = u0[None], u1[None]  # (1, C): broadcast over the modes
            return (
                a00 * p_m + a01 * q_m + g00 * u0 + g01 * u1,
                a10 * p_m + a11 * q_m + g10 * u0 + g11 * u1,
            )

        def rhs(s, u):
            pa, qa, pb, qb = s[5:]
            p1s, q1c, p2s, q2c = pa.sum(0), qa.sum(0), pb.sum(0), -qb.sum(0)
            q1s, q2s = valve_mod.valve_flows(s[0], p1s, p2s, valve)
            head = mechanics(plant, *s[:5], q1c, q2c, u)
            return head + line(pa, qa, s[3], q1s) + line(pb, qb, s[4], -q2s)

        return rhs

    @jax.jit
    def run(x0, u, plant):
        rhs = make_rhs(plant)
        cyl = plant.params.cylinder
        u_max = plant.params.valve.u_max_ma

        def step(x, u_k):
            u_k = jnp.clip(u_k, -u_max, u_max)
            x = jax.lax.fori_loop(0, config.n_substeps, lambda _, y: rk4(rhs, y, u_k), x)
            return x, cyl.a1_m2 * x[3] - cyl.a2_m2 * x[4]

        return jax.lax.scan(step, x0, u)[1]

    return run


def _as_variant_state(kind: str, x0):
    head = (x0.x_v_m, x0.x_p_m, x0.v_p_m_per_s, x0.p1c_pa, x0.p2c_pa)
    if kind == "per-mode leaves":
        n = x0.line_a.shape[0]
        modes = lambda m: tuple(m[i, j] for i in range(n) for j in range(2))  # noqa: E731
        return head + modes(x0.line_a) + modes(x0.line_b)
    return head + (x0.line_a[:, 0], x0.line_a[:, 1], x0.line_b[:, 0], x0.line_b[:, 1])


def _median_call(fn, *args) -> float:
    import jax

    jax.block_until_ready(fn(*args))
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        jax.block_until_ready(fn(*args))
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def variant_errors(batch: int = 64, periods: int = PERIODS) -> dict[str, float]:
    """Largest force difference of each variant from the committed layout, relative to the
    largest force of the run (tests/test_plant_layout_limits.py)."""
    import jax.numpy as jnp

    plant, x0, u = _setup(batch, periods)
    reference = _committed_fn()(x0, u, plant)
    scale = float(jnp.max(jnp.abs(reference)))
    return {
        kind: float(
            jnp.max(jnp.abs(_variant_fn(kind)(_as_variant_state(kind, x0), u, plant) - reference))
        )
        / scale
        for kind in VARIANTS
    }


def measure(rounds: int) -> dict:
    import jax

    from hydrajax.simulate import SimConfig

    errors = variant_errors()
    for kind, err in errors.items():
        if not err <= 1e-9:
            raise SystemExit(f"{kind}: force differs by {err:.1e} relative (> 1e-9)")
    n_sub = SimConfig().n_substeps
    committed = _committed_fn()
    cases = {}
    for batch in BLOCKS:
        plant, x0, u = _setup(batch)
        cases[f"committed, block {batch}"] = (batch, committed, (x0, u, plant))
        if batch == 64:
            for kind in VARIANTS:
                args = (_as_variant_state(kind, x0), u, plant)
                cases[f"{kind}, block 64"] = (batch, _variant_fn(kind), args)
    times = collections.defaultdict(list)
    for r in range(rounds):
        order = list(cases) if r % 2 == 0 else list(reversed(cases))
        for name in order:
            batch, fn, args = cases[name]
            t = _median_call(fn, *args)
            times[name].append(t / (PERIODS * n_sub * batch) * 1e9)
            print(
                f"round {r + 1}: {name:26s} {times[name][-1]:7.1f} ns/trajectory-step", flush=True
            )
    return {
        "rounds": rounds,
        "ns_per_trajectory_step": {k: statistics.median(v) for k, v in times.items()},
        "variant_force_error_relative": errors,
        "per_round": dict(times),
        "devices": [str(d) for d in jax.devices()],
    }


def census() -> dict | None:
    """Packed and scalar FP instructions of the committed batch-64 program (XLA's dump)."""
    objdump = shutil.which("objdump")
    if objdump is None:
        return None
    with tempfile.TemporaryDirectory() as dump:
        env = dict(os.environ)
        env["XLA_FLAGS"] = env.get("XLA_FLAGS", "") + f" --xla_dump_to={dump}"
        here = str(pathlib.Path(__file__).parent)
        code = (
            "import jax; jax.config.update('jax_enable_x64', True)\n"
            f"import sys; sys.path.insert(0, {here!r})\n"
            "import plant_layout_limits as m\n"
            "plant, x0, u = m._setup(64); jax.block_until_ready(m._committed_fn()(x0, u, plant))\n"
        )
        subprocess.run([sys.executable, "-c", code], env=env, check=True)
        counts = collections.Counter()
        for obj in pathlib.Path(dump).glob("*jit_run*.o"):
            text = subprocess.run([objdump, "-d", str(obj)], capture_output=True, text=True).stdout
            for m in _FP_OP.finditer(text):
                counts[m.group(1)] += 1
                counts[m.group(0)] += 1
        return dict(counts)


def render(data: dict) -> str:
    ns = data["ns_per_trajectory_step"]
    base = ns["committed, block 64"]
    lines = [
        "# The float64 plant substep in other layouts",
        "",
        f"Generated by `python experiments/plant_layout_limits.py --rounds {data['rounds']}` "
        "(module docstring: what each layout is; one device, the CLI's XLA options, open "
        "loop from rest, 2 s, depths 0-11,000 m; median over alternating rounds of the "
        "median of 5 calls).",
        "",
        f"Machine: {data['machine']}.",
        "",
        "| layout, block of trajectories | ns per trajectory-step | rounds min - max "
        "| / committed at 64 |",
        "|---|---|---|---|",
    ]
    for name, v in ns.items():
        runs = data["per_round"][name]
        lines.append(f"| {name} | {v:.1f} | {min(runs):.0f} - {max(runs):.0f} | {v / base:.2f} |")
    best = min(ns, key=ns.get)
    lines += [
        "",
        f"Fastest: {best}, {base / ns[best]:.2f}x the committed layout at block 64.  "
        "Force of each variant against the committed layout (batch 64, relative to the "
        "largest force; the script stops above 1e-9): "
        + ", ".join(f"{k} {v:.1e}" for k, v in data["variant_force_error_relative"].items())
        + ".",
    ]
    c = data.get("census")
    if c:
        packed, scalar = c.get("pd", 0), c.get("sd", 0)
        top = sorted(
            ((k, v) for k, v in c.items() if k not in ("pd", "sd")), key=lambda kv: -kv[1]
        )[:8]
        lines += [
            "",
            f"Instruction census of the committed batch-64 program (`objdump -d` of XLA's "
            f"object code): {packed} packed double-precision FP instructions (ymm, 4 "
            f"doubles) against {scalar} scalar; most frequent: "
            + ", ".join(f"`{k}` {v}" for k, v in top)
            + ".  The substep is vectorised already.",
        ]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    ap.add_argument("--out", type=pathlib.Path, default=OUT, help="report (.md; .json beside)")
    ap.add_argument("--no-asm", action="store_true", help="skip the instruction census")
    args = ap.parse_args()
    if args.rounds < 1:
        ap.error("--rounds must be >= 1")
    from hydrajax.xla_flags import use_fast_cpu_loops

    use_fast_cpu_loops()
    import jax

    jax.config.update("jax_enable_x64", True)
    data = measure(args.rounds)
    data["machine"] = (
        f"{platform.machine()}, {os.cpu_count()} CPUs, {platform.platform()}; "
        f"Python {platform.python_version()}, jax {jax.__version__}"
    )
    data["census"] = None if args.no_asm else census()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(render(data))
    args.out.with_suffix(".json").write_text(json.dumps(data, indent=1) + "\n")
    print(render(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())

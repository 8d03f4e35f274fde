"""Gradient tuning against a gradient-free baseline (CMA-ES) at an equal trajectory budget.

The question: is the gradient is worth its price, i.e. does Adam on the jitted
value-and-grad reach CMA-ES's final loss with at most half the simulated trajectories?

Both optimisers minimise the *same* function: the main job's loss (hydrajax.tune.loss;
worst case over 0 / 4500 / 11,000 m of the square + sine terms, 1 = the start gains) on one
fixed horizon, in the same unconstrained coordinates (hydrajax.tune.params), from the same
start (the ``baseline`` preset).

* gradient: ``hydrajax.tune.optimizer.optimise`` with one stage at that horizon (Adam,
  clipping, cosine schedule, rejected steps -- the main job's loop without the curriculum).
  One iteration = one value-and-grad of the batch = D x R trajectories.
* CMA-ES: the ``cmaes`` package (optional extra ``pip install -e '.[cmaes]'``), default
  population 4 + 3 ln n, step size ``--sigma0`` in the unconstrained coordinates.  One
  generation = one batched forward of population x D x R trajectories (``vmap`` over the
  population, so CMA-ES gets the same batching advantage as the gradient).

Budget: CMA-ES gets ``--budget`` trajectories; the gradient run gets half of them (the
acceptance point is about reaching CMA-ES's final loss within that half).  Counting
trajectories ignores that a reverse-mode trajectory costs several forward ones: wall time
is recorded and plotted too.  The curves are best-so-far losses (the loss of the best point
seen), each point is exact (no noise: the sensors are noise-free by default).

Writes ``experiments/results/compare_optimizers.{md,csv,png}``.

Run:  python experiments/compare_optimizers.py [--controller efabc eabc] [--horizon-s 2]
      [--budget 4800] [--sigma0 0.3] [--seed 0]
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import pathlib
import sys
import tempfile
import time

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from hydrajax import files, plotting  # noqa: E402
from hydrajax.tune import loss as loss_mod  # noqa: E402
from hydrajax.tune import optimizer as opt_mod  # noqa: E402
from hydrajax.tune.config import Stage, TuneConfig, replace  # noqa: E402
from hydrajax.tune.params import to_unconstrained  # noqa: E402

HERE = pathlib.Path(__file__).parent
OUT = HERE / "results"


def _require_cmaes():
    try:
        import cmaes
    except ImportError:
        sys.exit(
            "compare_optimizers.py needs the optional CMA-ES package: "
            "pip install -e '.[cmaes]'  (or: pip install cmaes)"
        )
    return cmaes


def gradient_run(config: TuneConfig, budget: int) -> dict:
    """The main job's loop on one horizon for budget / (D R) iterations; best-so-far curve."""
    per_it = len(config.depths_m) * len(config.references)
    iterations = max(2, budget // per_it)
    h = config.stages[-1].horizon_s
    job = replace(
        config,
        stages=(Stage(h, iterations),),
        validation_horizon_s=h,
        validate_every=max(iterations, 1),
        checkpoint_every=max(iterations, 1),
    )
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = opt_mod.optimise(job, pathlib.Path(tmp) / "g.yaml", progress=sys.stderr)
        wall = time.perf_counter() - t0
    traj, best, walls, t = [], [], [], 0.0
    running = 1.0  # the start point's loss (normalised)
    for row in res.history:
        t += row["seconds"]
        if row["accepted"] and row["loss"] is not None:
            running = min(running, row["loss"])
        traj.append(row["iteration"] * per_it)
        best.append(running)
        walls.append(t)
    return {
        "trajectories": traj,
        "best_loss": best,
        "wall_s": walls,
        "total_wall_s": wall,
        "iterations": iterations,
        "rejected": res.n_rejected,
        "size": res.spec.size,
    }


def cmaes_run(config: TuneConfig, budget: int, sigma0: float, seed: int) -> dict:
    """CMA-ES on the same loss and coordinates, one batched forward per generation."""
    cmaes = _require_cmaes()
    settings = opt_mod.loss_settings(config)
    base = opt_mod.start_params(config)
    z0, spec = to_unconstrained(base, config.controller, config.freeze)
    h = config.stages[-1].horizon_s
    batch = loss_mod.make_batch(config.depths_m, config.references, h)
    key = jax.random.PRNGKey(config.seed)
    scales, _, _ = loss_mod.evaluate(base, batch, key, settings=settings)
    base_c, scales_c = loss_mod.canonical(base), loss_mod.canonical(scales)

    @jax.jit
    def population_loss(zs):
        def one(z):
            j, aux = loss_mod.objective(z, base_c, batch, scales_c, key, spec, settings)
            return j, aux.n_diverged

        return jax.vmap(one)(zs)

    opt = cmaes.CMA(mean=np.asarray(z0, dtype=np.float64), sigma=sigma0, seed=seed, bounds=None)
    pop = opt.population_size
    per_candidate = len(config.depths_m) * len(config.references)
    generations = max(1, budget // (pop * per_candidate))
    traj, best, walls = [], [], []
    running, used, t, n_div = 1.0, 0, 0.0, 0
    for g in range(generations):
        xs = [opt.ask() for _ in range(pop)]
        t0 = time.perf_counter()
        j, div = population_loss(jnp.asarray(np.stack(xs)))
        j, div = np.asarray(j), np.asarray(div)
        dt = time.perf_counter() - t0
        # A diverged run already carries the loss module's finite penalty term.
        opt.tell([(x, float(v)) for x, v in zip(xs, j, strict=True)])
        used += pop * per_candidate
        t += dt
        n_div += int(np.sum(div > 0))
        running = min(running, float(np.exp(np.min(j))))
        traj.append(used)
        best.append(running)
        walls.append(t)
        print(
            f"cma-es gen {g + 1}/{generations}  best {running:.4f}  "
            f"gen min {float(np.exp(np.min(j))):.4f}  {dt:.2f} s",
            file=sys.stderr,
        )
    return {
        "trajectories": traj,
        "best_loss": best,
        "wall_s": walls,
        "total_wall_s": t,
        "generations": generations,
        "population": pop,
        "diverged_candidates": n_div,
        "size": spec.size,
    }


def first_reaching(curve: dict, level: float) -> float:
    """Trajectories the curve needed to reach ``level`` (inf if it never did)."""
    for n, v in zip(curve["trajectories"], curve["best_loss"], strict=True):
        if v <= level:
            return float(n)
    return math.inf


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--controller", nargs="+", default=["efabc", "eabc"])
    ap.add_argument("--horizon-s", type=float, default=2.0)
    ap.add_argument("--budget", type=int, default=4800, help="CMA-ES trajectories")
    ap.add_argument("--sigma0", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    _require_cmaes()
    if not args.horizon_s > 0 or args.budget < 1 or not args.sigma0 > 0:
        ap.error("--horizon-s and --sigma0 must be > 0, --budget >= 1")
    args.out.mkdir(parents=True, exist_ok=True)

    rows, summary = [], []
    curves = {}
    for kind in args.controller:
        config = TuneConfig(
            controller=kind,
            stages=(Stage(args.horizon_s, 1),),
            validation_horizon_s=args.horizon_s,
            seed=args.seed,
        )
        print(f"== {kind}: CMA-ES, budget {args.budget} trajectories", file=sys.stderr)
        cma = cmaes_run(config, args.budget, args.sigma0, args.seed)
        print(f"== {kind}: gradient, budget {args.budget // 2} trajectories", file=sys.stderr)
        grad = gradient_run(config, args.budget // 2)
        curves[kind] = {"CMA-ES": cma, "gradient (Adam)": grad}
        cma_final = cma["best_loss"][-1]
        need = first_reaching(grad, cma_final)
        summary.append(
            {
                "controller": kind,
                "parameters": cma["size"],
                "cma_final": cma_final,
                "cma_trajectories": cma["trajectories"][-1],
                "cma_wall_s": cma["total_wall_s"],
                "cma_pop": cma["population"],
                "cma_diverged": cma["diverged_candidates"],
                "grad_final": grad["best_loss"][-1],
                "grad_trajectories": grad["trajectories"][-1],
                "grad_wall_s": grad["wall_s"][-1],
                "grad_to_cma": need,
                "grad_wall_to_cma": next(
                    (
                        w
                        for w, v in zip(grad["wall_s"], grad["best_loss"], strict=True)
                        if v <= cma_final
                    ),
                    math.inf,
                ),
            }
        )
        for name, c in curves[kind].items():
            for n, v, w in zip(c["trajectories"], c["best_loss"], c["wall_s"], strict=True):
                rows.append([kind, name, n, f"{v:.6g}", f"{w:.3f}"])

    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(["controller", "optimiser", "trajectories", "best_loss", "wall_s"])
    w.writerows(rows)
    files.write_text(args.out / "compare_optimizers.csv", buf.getvalue())
    _plot(curves, args.out / "compare_optimizers.png")
    text = _markdown(summary, args)
    files.write_text(args.out / "compare_optimizers.md", text)
    print(text)


def _markdown(summary: list[dict], args: argparse.Namespace) -> str:
    lines = [
        "# Gradient tuning vs CMA-ES at an equal trajectory budget",
        "",
        "Generated by `python experiments/compare_optimizers.py "
        f"--controller {' '.join(args.controller)} --horizon-s {args.horizon_s:g} "
        f"--budget {args.budget} --sigma0 {args.sigma0:g} --seed {args.seed}`.",
        "",
        f"Same loss for both: the main job's (0 / 4500 / 11,000 m, square + sine, worst case,"
        f" 1 = `baseline`) on a {args.horizon_s:g} s horizon, same unconstrained coordinates,"
        " same start.  CMA-ES (`cmaes` package) gets the whole budget, the gradient run half"
        " of it.  A trajectory is one (depth, reference) run of the horizon; a gradient"
        " trajectory also pays for its reverse pass (see the wall-time columns).  Curves:"
        " `compare_optimizers.png`, data: `compare_optimizers.csv`.",
        "",
        "| controller | parameters | CMA-ES final loss | CMA-ES trajectories (pop) "
        "| CMA-ES wall (s) "
        "| gradient final loss | gradient trajectories | gradient wall (s) "
        "| gradient trajectories to reach CMA-ES final | ratio to CMA-ES budget "
        "| gradient wall to reach it (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summary:
        ratio = s["grad_to_cma"] / s["cma_trajectories"]
        lines.append(
            f"| {s['controller']} | {s['parameters']} | {s['cma_final']:.4f} "
            f"| {s['cma_trajectories']} ({s['cma_pop']}) | {s['cma_wall_s']:.0f} "
            f"| {s['grad_final']:.4f} | {s['grad_trajectories']} | {s['grad_wall_s']:.0f} "
            f"| {s['grad_to_cma']:g} | {ratio:.3f} | {s['grad_wall_to_cma']:.0f} |"
        )
    lines += [
        "",
        "Diverged CMA-ES candidates (scored with the loss's finite penalty): "
        + ", ".join(f"{s['controller']} {s['cma_diverged']}" for s in summary)
        + ".",
        "",
        "Verdict (ratio <= 0.5 is the issue's bar): "
        + "; ".join(
            f"{s['controller']}: "
            + (
                f"gradient reaches CMA-ES's final loss with "
                f"{s['grad_to_cma'] / s['cma_trajectories']:.1%} of its trajectories"
                if math.isfinite(s["grad_to_cma"])
                else "gradient does NOT reach CMA-ES's final loss within half the budget"
            )
            for s in summary
        )
        + ".",
    ]
    return "\n".join(lines) + "\n"


def _plot(curves: dict, path: pathlib.Path) -> None:
    fig = plotting.figure((9, 3.2 * len(curves)), layout="tight")
    axes = fig.subplots(len(curves), 2, squeeze=False)
    for row, (kind, cs) in zip(axes, curves.items(), strict=True):
        for name, c in cs.items():
            row[0].semilogy(c["trajectories"], c["best_loss"], label=name)
            row[1].semilogy(c["wall_s"], c["best_loss"], label=name)
        row[0].set_xlabel("simulated trajectories")
        row[1].set_xlabel("wall time of the evaluations (s)")
        for ax in row:
            ax.set_ylabel(f"{kind}: best loss (1 = start)")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend()
    plotting.save(fig, path, dpi=80)


if __name__ == "__main__":
    main()

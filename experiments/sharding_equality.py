"""Why sharded runs need the same programs, and what the staged batch costs.

Three measurements on the default tuning loss (3 depths x 2 references, 0.5 s) and a sweep-like
forward batch, with 4 forced CPU host devices:

1. Rounding sensitivity, one device, one program: every plant parameter (or the gain vector)
   times (1 + 1e-15 n), n standard normal; the relative change of J and of its gradient.
2. ``loss_and_grad`` on 1, 2 and 4 devices (start on one device, sharded time loops).
3. 64 runs x 2 s forward: as one fused program (a caller's ``jit``), staged with the whole
   trajectory returned, and staged with ``summary=`` (what sweeps run); medians, interleaved.

Writes experiments/results/sharding_equality.md.   Run:  python experiments/sharding_equality.py
"""

from __future__ import annotations

import os

os.environ["XLA_FLAGS"] = (
    os.environ.get("XLA_FLAGS", "") + " --xla_force_host_platform_device_count=4"
).strip()

import pathlib  # noqa: E402

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

jax.config.update("jax_enable_x64", True)

from hydrajax import files, gains_io  # noqa: E402
from hydrajax._pytree import broadcast_batch  # noqa: E402
from hydrajax.closed_loop import simulate_closed_loop_batch  # noqa: E402
from hydrajax.physics.plant import plant_params_at_depth  # noqa: E402
from hydrajax.references import make_reference  # noqa: E402
from hydrajax.studies import bench  # noqa: E402
from hydrajax.tune import loss as loss_mod  # noqa: E402
from hydrajax.tune import optimizer as opt_mod  # noqa: E402
from hydrajax.tune.config import TuneConfig  # noqa: E402
from hydrajax.tune.params import to_unconstrained  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent / "results" / "sharding_equality.md"
HORIZON_S = 0.5
TRIALS = 3


def _rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def _perturbed(tree, rng):
    def one(x):
        if not jnp.issubdtype(x.dtype, jnp.floating):
            return x
        return x * (1.0 + 1e-15 * rng.standard_normal(x.shape))

    return jax.tree_util.tree_map(one, tree)


def loss_measurements() -> list[str]:
    config = TuneConfig()
    base = loss_mod.canonical(opt_mod.start_params(config))
    z0, spec = to_unconstrained(base, config.controller, config.freeze)
    batch = loss_mod.make_batch(config.depths_m, config.references, HORIZON_S)
    key, scales = jax.random.PRNGKey(0), jnp.ones((2, 3))

    def run(z, b, devices):
        settings = opt_mod.loss_settings(config, devices)
        (j, _), g = loss_mod.loss_and_grad(z, base, b, scales, key, spec=spec, settings=settings)
        return float(j), np.asarray(g)

    j0, g0 = run(z0, batch, 1)
    rng = np.random.default_rng(1)
    lines = [
        "## 1. Rounding sensitivity (one device, one program)",
        "",
        "| perturbation (x (1 + 1e-15 n)) | relative change of J | relative change of dJ/dz |",
        "|---|---|---|",
    ]
    for trial in range(TRIALS):
        j, g = run(z0, batch._replace(plants=_perturbed(batch.plants, rng)), 1)
        lines.append(
            f"| every plant parameter, draw {trial + 1} | {abs(j - j0) / abs(j0):.1e} | "
            f"{_rel(g, g0):.1e} |"
        )
    j, g = run(jnp.asarray(_perturbed(np.asarray(z0), rng)), batch, 1)
    lines.append(f"| the gain vector | {abs(j - j0) / abs(j0):.1e} | {_rel(g, g0):.1e} |")
    lines += [
        "",
        "## 2. `loss_and_grad` on several devices against one",
        "",
        "| devices | relative difference of J | of dJ/dz |",
        "|---|---|---|",
    ]
    for devices in (2, 4):
        j, g = run(z0, batch, devices)
        lines.append(f"| {devices} | {abs(j - j0) / abs(j0):.1e} | {_rel(g, g0):.1e} |")
    return lines


def forward_measurements(b: int = 64, horizon_s: float = 2.0, repeats: int = 11) -> list[str]:
    ctrl = gains_io.load_preset("baseline", "efabc")
    ref = make_reference("sine", horizon_s)
    depths = jnp.linspace(0.0, 11000.0, b)
    plants = jax.jit(jax.vmap(plant_params_at_depth))(depths)
    ctrls, refs = broadcast_batch(ctrl, b), broadcast_batch(ref, b)

    def worst(tr):
        return jnp.max(jnp.abs(tr.force_n - tr.force_ref_n), axis=-1)

    fused = jax.jit(lambda p, c, r: worst(simulate_closed_loop_batch(p, c, r)))
    reduce_after = jax.jit(worst)
    fns = [
        lambda: fused(plants, ctrls, refs),
        lambda: reduce_after(simulate_closed_loop_batch(plants, ctrls, refs)),
        lambda: simulate_closed_loop_batch(plants, ctrls, refs, summary=worst),
    ]
    (_, t_fused), (_, t_full), (_, t_summary) = bench._timed_interleaved(fns, repeats)
    return [
        "",
        f"## 3. Forward, {b} runs x {horizon_s:g} s, one device (median of {repeats}, interleaved)",
        "",
        "| how | seconds |",
        "|---|---|",
        f"| one fused program (a caller's `jit` around the batch) | {t_fused:.3f} |",
        f"| two programs, the whole trajectory returned | {t_full:.3f} |",
        f"| two programs, `summary=` inside the loop's program (sweeps) | {t_summary:.3f} |",
    ]


def main() -> None:
    assert jax.device_count() >= 4, "needs 4 host devices (set before JAX starts)"
    lines = [
        "# Sharded against one device: rounding sensitivity and the staged batch",
        "",
        "Generated by `python experiments/sharding_equality.py` (4 forced CPU host devices, "
        f"float64).  Default tuning loss, 3 depths x 2 references, {HORIZON_S:g} s.",
        "",
        *loss_measurements(),
        *forward_measurements(),
        "",
    ]
    files.write_text(OUT, "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""Benchmark of the real closed loop: ``hydrajax bench [--json] [--quick]``.

Every timing is the median of ``repeats`` runs after one warm-up call, each ended with
``block_until_ready``; compile time is the first call minus that median.  The tuning loss's
forward and value-and-grad calls alternate, so that their ratio is taken under the same
machine conditions.  Measured:

* forward throughput of EFABC (``baseline`` preset, default modes and substeps) on a sine,
  batched over depths with ``simulate_closed_loop_batch``: trajectory-steps/s (one
  trajectory-step = one RK4 substep of one trajectory, 0.25 ms of simulated time) and
  simulated seconds per wall second, at batch 1, 3, 64 and 1024;
* the default main job's robust loss (16 + 4 sampled rigs x square, sine, falling sine,
  on the first stage's 2 s windows, all local devices) forward and value-and-grad: its
  ratio is ``grad_over_forward``; the nominal loss (3 depths x 2 references,
  the main job before the robust one) beside it, with the XLA temp memory of its gradient;
* peak RSS: of the whole benchmark process, and of a fresh process that runs one tuning
  iteration (compile + one ``loss_and_grad``, what ``hydrajax tune`` does per step);
* the two performance defaults against their alternatives: the state layout of the RK4
  substeps ("leaves" / "flat") at batch 6 and 64, and the loss's value-and-grad with the
  other reverse modes of ``ADJOINT_ALTERNATIVES`` (time, XLA temp, peak RSS);
* float32 against float64 at batch 64 (float32 runs in a fresh interpreter: x64 is global);
* baselines a user would otherwise write, driven by the same (jitted) controller: the
  independent numpy plant of ``tests/reference_plant.py`` with a plain fixed-step RK4 loop
  (same 0.25 ms step), and ``scipy.integrate.solve_ivp`` (RK45 at rtol 1e-6 and 1e-4 with
  per-state atol, restarted every 10 ms period; the faster counts), as per-trajectory speed
  ratios against batch 64.
  They need the repository checkout (``tests/``) and scipy; otherwise they are null;
* the compiled yardstick: the JAX open-loop plant in the closed loop's
  batch-last layout against the same rhs and RK4 hand-written in numba
  (``compiled_baseline``), per trajectory-step at batch 1, 64 (and 1024), on one core and
  on all; ``vs_numba`` (null without the ``bench`` extra).

Only ``run_benchmark`` does work; ``hydrajax.cli.bench`` is the command-line edge and
``experiments/benchmark.py`` writes BENCHMARKS.md from the same numbers.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import os
import pathlib
import platform
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import gains_io
from hydrajax._pytree import broadcast_batch
from hydrajax.closed_loop import simulate_closed_loop_batch
from hydrajax.physics.plant import plant_params_at_depth
from hydrajax.references import make_reference
from hydrajax.simulate import DEFAULT_SUBSTEPS, FLAT_STATE_MAX_BLOCK, SimConfig
from hydrajax.xla_flags import with_fast_cpu_loops

TS_S = SimConfig().ts_s  # the rig's sampling period; every run here uses the defaults
REPO = pathlib.Path(__file__).resolve().parents[2]  # hydrajax/studies/bench.py -> the checkout


def _timed_interleaved(fns: list[Callable[[], Any]], repeats: int) -> list[tuple[float, float]]:
    """(first-call seconds, median of ``repeats`` later calls) of each function.

    The timed calls alternate (a, b, a, b, ...): for a ratio of two functions, on a shared
    machine whose speed drifts by tens of percent within minutes, this puts both medians
    under the same conditions.
    """
    firsts = []
    for fn in fns:
        t0 = time.perf_counter()
        jax.block_until_ready(fn())
        firsts.append(time.perf_counter() - t0)
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for fn, out in zip(fns, times, strict=True):
            t0 = time.perf_counter()
            jax.block_until_ready(fn())
            out.append(time.perf_counter() - t0)
    return [(f, statistics.median(t)) for f, t in zip(firsts, times, strict=True)]


def _timed(fn: Callable[[], Any], repeats: int) -> tuple[float, float]:
    """(first-call seconds, median of ``repeats`` later calls)."""
    return _timed_interleaved([fn], repeats)[0]


def _plants_at(rig: Any = None):
    """Jitted depths -> plant batch of the paper's rig or of a rig file's ``Rig``."""
    if rig is None or rig.is_paper():
        return jax.jit(jax.vmap(plant_params_at_depth))
    return jax.jit(jax.vmap(rig.plant_params))


def _forward_fn(horizon_s: float, sim: SimConfig = SimConfig(), devices: int = 1, rig: Any = None):
    ctrl = gains_io.load_preset("baseline", "efabc")
    ref = make_reference("sine", horizon_s, float(sim.ts_s))
    plants_at = _plants_at(rig)
    copies = jax.jit(broadcast_batch, static_argnums=1)  # one dispatch, not one per leaf
    worst_error = lambda tr: jnp.max(jnp.abs(tr.force_n - tr.force_ref_n), axis=-1)  # noqa: E731

    def run(depths):
        # As a sweep runs it: the batch at the top level, i.e. simulate_closed_loop_batch's
        # two programs (start on one device, sharded time loops), reduced in the loop's.
        b = depths.shape[0]
        return simulate_closed_loop_batch(
            plants_at(depths),
            copies(ctrl, b),
            copies(ref, b),
            config=sim,
            devices=devices,
            summary=worst_error,
        )

    return run


def forward_throughput(
    batches,
    horizon_s: float,
    repeats: int,
    sim: SimConfig = SimConfig(),
    devices: int = 1,
    rig: Any = None,
) -> dict[str, Any]:
    """Closed-loop forward runs per batch size (``simulate_closed_loop_batch``); on a rig
    file's ``Rig`` if given (``sim`` should carry its sampling period)."""
    run = _forward_fn(horizon_s, sim, devices, rig)
    steps = round(horizon_s / float(sim.ts_s)) * int(sim.n_substeps)
    out = {}
    for b in batches:
        depths = jnp.linspace(0.0, 11000.0, b)
        first, med = _timed(lambda d=depths: run(d), repeats)
        out[str(b)] = {
            "median_s": med,
            "compile_s": max(first - med, 0.0),
            "traj_steps_per_s": b * steps / med,
            "sim_s_per_wall_s": b * horizon_s / med,
        }
    return out


def tuning_loss(
    horizon_s: float,
    repeats: int,
    sim: SimConfig = SimConfig(),
    devices: int = 1,
    rig: Any = None,
) -> dict[str, Any]:
    """Forward and value-and-grad of the main job's loss (3 depths x 2 references); on a
    rig file's ``Rig`` if given."""
    from hydrajax.tune import loss as loss_mod
    from hydrajax.tune import optimizer as opt_mod
    from hydrajax.tune.config import TuneConfig
    from hydrajax.tune.params import off_frontend, to_unconstrained

    config = TuneConfig()
    settings = opt_mod.loss_settings(config, devices)
    base = loss_mod.canonical(opt_mod.start_params(config))
    z0, spec = to_unconstrained(base, config.controller, off_frontend(base, config.freeze))
    if rig is not None:
        sim = dataclasses.replace(sim, ts_s=float(rig.ts_s))
    batch = loss_mod.make_batch(config.depths_m, config.references, horizon_s, sim=sim, rig=rig)
    key = jax.random.PRNGKey(0)
    scales = jnp.ones((len(config.references), len(config.depths_m)))

    forward = jax.jit(lambda z: loss_mod.objective(z, base, batch, scales, key, spec, settings)[0])

    def value_and_grad():
        # What the tuner calls: three programs (start + its pullback, sharded time loops
        # with J and cotangents, pullback to the vector; ``loss_mod.loss_and_grad``).
        (j, _), g = loss_mod.loss_and_grad(
            z0, base, batch, scales, key, spec=spec, settings=settings
        )
        return j, g

    (f_first, f_med), (g_first, g_med) = _timed_interleaved(
        [lambda: forward(z0), value_and_grad], repeats
    )
    temp_mb = _loss_and_grad_temp_mb(z0, base, batch, scales, key, spec, settings)
    return {
        "horizon_s": horizon_s,
        "batch": len(config.depths_m) * len(config.references),
        "parameters": int(z0.size),
        "forward_s": f_med,
        "value_and_grad_s": g_med,
        "grad_over_forward": g_med / f_med,
        "compile_forward_s": max(f_first - f_med, 0.0),
        "compile_value_and_grad_s": max(g_first - g_med, 0.0),
        "xla_temp_mb": temp_mb,
    }


def robust_tuning_loss(
    horizon_s: float, repeats: int, devices: int = 1, sim: SimConfig | None = None
) -> dict[str, Any]:
    """Forward and value-and-grad of the default main job's robust loss
    (16 fresh + 4 worst-case rigs x square, sine, falling sine on ``horizon_s`` windows, at
    the start gains; ``robust_loop.training_problem``), alternating as :func:`tuning_loss`.
    ``sim`` replaces the batch's integration settings (e.g. fewer substeps)."""
    from hydrajax.tune import robust as rb
    from hydrajax.tune.config import default_config
    from hydrajax.tune.robust_loop import training_problem

    p = training_problem(default_config("efabc"), horizon_s, devices)
    batch = p.batch if sim is None else p.batch._replace(sim=sim)
    forward = jax.jit(
        lambda z: rb.robust_objective(z, p.base, batch, p.scales, p.spec, p.settings)[0]
    )

    def value_and_grad():
        (j, _), g = rb.robust_loss_and_grad(
            p.vector, p.base, batch, p.scales, spec=p.spec, settings=p.settings
        )
        return j, g

    (f_first, f_med), (g_first, g_med) = _timed_interleaved(
        [lambda: forward(p.vector), value_and_grad], repeats
    )
    runs = int(batch.scenarios.depth_m.shape[0]) * int(batch.refs.force_n.shape[0])
    return {
        "loss": "robust (default main job: 16 + 4 rigs x square, sine, falling sine)",
        "horizon_s": horizon_s,
        "runs": runs,
        "devices": devices,
        "n_substeps": int(batch.sim.n_substeps),
        "parameters": int(p.vector.size),
        "forward_s": f_med,
        "value_and_grad_s": g_med,
        "grad_over_forward": g_med / f_med,
        "compile_forward_s": max(f_first - f_med, 0.0),
        "compile_value_and_grad_s": max(g_first - g_med, 0.0),
    }


def _loss_and_grad_temp_mb(z0, base, batch, scales, key, spec, settings) -> float | None:
    """XLA temp memory of ``loss_and_grad``'s three programs, summed (MB; None if unknown)."""
    from hydrajax.tune import loss as loss_mod

    lowered = loss_mod.loss_and_grad_programs(
        z0, base, batch, scales, key, spec=spec, settings=settings
    )
    try:
        sizes = [low.compile().memory_analysis().temp_size_in_bytes for low in lowered]
    except (AttributeError, NotImplementedError):  # not every backend reports it
        return None
    return float(sum(sizes)) / 2**20


_FLOAT32_WORKER = """
import json, sys, jax
assert not jax.config.jax_enable_x64
from hydrajax.studies.bench import forward_throughput
print(json.dumps(forward_throughput([int(sys.argv[1])], float(sys.argv[2]), int(sys.argv[3]))))
"""

_RSS_WORKER = """
import json, sys, jax
jax.config.update("jax_enable_x64", True)
from hydrajax.studies.bench import one_tuning_iteration, peak_rss_mb
one_tuning_iteration(float(sys.argv[1]), sys.argv[2], sys.argv[3] == "1")
print(json.dumps({"peak_rss_mb": peak_rss_mb()}))
"""


def peak_rss_mb() -> float:
    """Peak resident set size of this process, MB.

    Linux: VmHWM of /proc/self/status, which starts afresh at exec; ``ru_maxrss`` does not
    (a subprocess started from a 1.4 GB parent reports at least 1.4 GB).  Elsewhere:
    ``ru_maxrss``.
    """
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def one_tuning_iteration(
    horizon_s: float, adjoint: str = "auto", checkpoint_period: bool = True
) -> None:
    """What one iteration of ``hydrajax tune`` runs: compile + one ``loss_and_grad``."""
    from hydrajax.tune import loss as loss_mod
    from hydrajax.tune import optimizer as opt_mod
    from hydrajax.tune.config import TuneConfig
    from hydrajax.tune.params import off_frontend, to_unconstrained

    config = TuneConfig()
    base = loss_mod.canonical(opt_mod.start_params(config))
    z0, spec = to_unconstrained(base, config.controller, off_frontend(base, config.freeze))
    sim = SimConfig(adjoint=adjoint, checkpoint_period=checkpoint_period)
    batch = loss_mod.make_batch(config.depths_m, config.references, horizon_s, sim=sim)
    scales = jnp.ones((len(config.references), len(config.depths_m)))
    _, grad = loss_mod.loss_and_grad(
        z0,
        base,
        batch,
        scales,
        jax.random.PRNGKey(0),
        spec=spec,
        settings=opt_mod.loss_settings(config),
    )
    jax.block_until_ready(grad)


def _in_fresh_interpreter(code: str, *args: Any) -> tuple[dict[str, Any] | None, str]:
    """Run ``code`` in a new Python (x64 off unless it turns it on); (its JSON, stderr tail).

    It gets the CLI's compiler options (``hydrajax.xla_flags``), which this process's
    backend started with and does not leave in the environment (``cli.common``)."""
    env = {k: v for k, v in os.environ.items() if k != "JAX_ENABLE_X64"}
    env["XLA_FLAGS"] = with_fast_cpu_loops(env.get("XLA_FLAGS"))
    proc = subprocess.run(
        [sys.executable, "-c", code, *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=1200,
    )
    if proc.returncode != 0:
        return None, (proc.stderr.strip().splitlines() or ["failed"])[-1]
    return json.loads(proc.stdout.strip().splitlines()[-1]), ""


def float32_throughput(batch: int, horizon_s: float, repeats: int) -> dict[str, Any]:
    """Forward throughput in float32, measured in a fresh interpreter (x64 is global)."""
    out, err = _in_fresh_interpreter(_FLOAT32_WORKER, batch, horizon_s, repeats)
    return {"error": err} if out is None else out[str(batch)]


def tuning_iteration_rss_mb(
    horizon_s: float, adjoint: str = "auto", checkpoint_period: bool = True
) -> float | None:
    """Peak RSS of a fresh process that runs :func:`one_tuning_iteration` (MB).

    This is what one tuning iteration needs (imports, compile, one value-and-grad),
    without the other measurements of the benchmark in the same process.
    """
    out, _ = _in_fresh_interpreter(_RSS_WORKER, horizon_s, adjoint, int(checkpoint_period))
    return None if out is None else float(out["peak_rss_mb"])


def _reference_plant():
    """tests/reference_plant.py of the checkout (independent numpy plant), or None."""
    path = REPO / "tests" / "reference_plant.py"
    if not path.exists() or importlib.util.find_spec("scipy") is None:
        return None
    spec = importlib.util.spec_from_file_location("hydrajax_reference_plant", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def baselines(horizon_s: float) -> dict[str, Any] | None:
    """Seconds per simulated trajectory-second of the numpy-RK4 and scipy loops (depth 0)."""
    ref_mod = _reference_plant()
    if ref_mod is None:
        return None
    from scipy.integrate import solve_ivp

    from hydrajax.control.controller import controller_init, controller_step
    from hydrajax.control.model import controller_model
    from hydrajax.control.sensors import Measurement

    plant_params = plant_params_at_depth(0.0)
    fl = plant_params.fluid
    rhs = ref_mod.make_rhs(float(fl.nu_m2_per_s), float(fl.beta_e_pa), float(fl.rho_kg_per_m3))
    ctrl = gains_io.load_preset("baseline", "efabc")
    model = controller_model(plant_params, TS_S)
    step = jax.jit(lambda c, m, r, rd: controller_step(c, m, r, rd, ctrl, model))
    ref = make_reference("sine", horizon_s)
    r, rd = np.asarray(ref.force_n), np.asarray(ref.rate_n_per_s)
    n_mech, nz = ref_mod.N_MECH, 12

    def sensors(y):
        return Measurement(
            jnp.asarray(y[0]),
            jnp.asarray(y[n_mech : n_mech + nz : 2].sum()),
            jnp.asarray(y[n_mech + nz :: 2].sum()),
        )

    def run(integrate):
        y = ref_mod.initial_state(6)
        c = controller_init(ctrl, model, sensors(y))
        t0 = time.perf_counter()
        for k in range(r.shape[0]):
            c, u, _ = step(c, sensors(y), r[k], rd[k])
            y = integrate(y, float(u), k * TS_S)
        return time.perf_counter() - t0

    dt = TS_S / DEFAULT_SUBSTEPS

    def rk4(y, u, t):
        for i in range(DEFAULT_SUBSTEPS):
            s = t + i * dt
            k1 = rhs(s, y, u)
            k2 = rhs(s, y + 0.5 * dt * k1, u)
            k3 = rhs(s, y + 0.5 * dt * k2, u)
            k4 = rhs(s, y + dt * k3, u)
            y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        return y

    def scipy_period(tol):
        atol = tol * ref_mod.state_scale(6)

        def integrate(y, u, t):
            sol = solve_ivp(rhs, (t, t + TS_S), y, method="RK45", rtol=tol, atol=atol, args=(u,))
            return sol.y[:, -1]

        return integrate

    run(rk4)  # warm the jitted controller
    numpy_s = run(rk4)
    # Two tolerances: 1e-6 is tighter than hydrajax's default (force within 1e-4 A of a
    # 4x finer run), 1e-4 about as loose; RK45's step is bounded by the stiff line modes'
    # stability, not accuracy, so the cost barely moves.  The ratio uses the faster one.
    scipy = {tol: run(scipy_period(tol)) / horizon_s for tol in (1e-6, 1e-4)}
    return {
        "horizon_s": horizon_s,
        "numpy_rk4_s_per_traj_s": numpy_s / horizon_s,
        "scipy_rk45_s_per_traj_s_by_rtol": {f"{k:g}": v for k, v in scipy.items()},
        "scipy_rk45_s_per_traj_s": min(scipy.values()),
        "scipy_setting": "solve_ivp RK45, rtol = atol/state scale = 1e-6 and 1e-4, restarted "
        "every 10 ms period; the faster of the two",
    }


ADJOINT_ALTERNATIVES: tuple[tuple[str, str, bool], ...] = (
    ("discrete adjoint, substeps recomputed", "recompute", True),
    ("JAX autodiff, checkpoint per period (before)", "autodiff", True),
    ("JAX autodiff, no checkpoint", "autodiff", False),
)
"""The reverse-mode alternatives to the default (``adjoint="auto"``: the discrete adjoint
with the RK4 stage points kept), measured on the tuning loss by :func:`layout_and_adjoint`."""


def layout_and_adjoint(
    fwd_h: float, loss_h: float, repeats: int, batches=(6, 64)
) -> dict[str, Any]:
    """The measurements behind two defaults: state layout by block size, and the adjoint.

    * forward throughput with ``state_layout`` "leaves" and "flat" at each batch;
    * the tuning loss's value-and-grad with each of ``ADJOINT_ALTERNATIVES`` (the default's
      numbers are the main ``tuning_loss`` entry): time, XLA temp memory, and peak RSS of
      one tuning iteration in a fresh interpreter.
    """
    layout = {}
    for name in ("leaves", "flat"):
        sim = SimConfig(state_layout=name)
        layout[name] = {
            b: v["traj_steps_per_s"]
            for b, v in forward_throughput(batches, fwd_h, repeats, sim).items()
        }
    alternatives = []
    for label, adjoint, checkpoint in ADJOINT_ALTERNATIVES:
        r = tuning_loss(loss_h, repeats, SimConfig(adjoint=adjoint, checkpoint_period=checkpoint))
        alternatives.append(
            {
                "label": label,
                "adjoint": adjoint,
                "checkpoint_period": checkpoint,
                "value_and_grad_s": r["value_and_grad_s"],
                "forward_s": r["forward_s"],
                "grad_over_forward": r["grad_over_forward"],
                "xla_temp_mb": r["xla_temp_mb"],
                "tuning_iteration_peak_rss_mb": tuning_iteration_rss_mb(
                    loss_h, adjoint, checkpoint
                ),
            }
        )
    return {
        "forward_traj_steps_per_s_by_layout": layout,
        "adjoint_alternatives": alternatives,
        "flat_state_max_block": FLAT_STATE_MAX_BLOCK,  # the "auto" layout of this run
    }


def _open_loop_commands(b: int, horizon_s: float) -> np.ndarray:
    """(B, K) valve commands of the compiled-baseline comparison: a 5 Hz, 3 mA sine with a
    +-1 mA step (both metering edges), a different phase per trajectory."""
    t = np.arange(round(horizon_s / TS_S)) * TS_S
    phase = np.linspace(0.0, np.pi, b)[:, None]
    return 3.0 * np.sin(2 * np.pi * 5.0 * t[None] + phase) + np.where(t > horizon_s / 2, 1.0, -1.0)


def versus_numba(batches, horizon_s: float, repeats: int, sim: SimConfig = SimConfig()):
    """JAX open-loop plant batch against the numba plant, per trajectory-step.

    JAX: ``open_loop_from_start`` (the time loops of ``simulate_open_loop_batch``, the
    closed loop's batch-last layout) on one device and sharded over all local devices (at
    most one per trajectory); the start (line matrices, rest state) is built once, outside
    the timing, as it is for numba.  numba
    (``compiled_baseline``): ``run_one`` trajectory after trajectory on one core, and
    ``run_batch`` (``prange``) on all of numba's threads.  Every time is a median of
    ``repeats`` after a warm-up; JAX and numba alternate, so that each ratio is taken
    under the same machine conditions.  ``vs_numba[b]`` = JAX all cores / numba prange
    (lower is better; < 1: JAX faster).  None if numba is not installed.
    """
    from hydrajax.simulate import open_loop_from_start, open_loop_start
    from hydrajax.studies import compiled_baseline

    if not compiled_baseline.numba_available():
        return None
    import numba

    n_dev = jax.local_device_count()
    steps = round(horizon_s / float(sim.ts_s)) * int(sim.n_substeps)
    per_batch = {}
    for b in batches:
        params = jax.vmap(plant_params_at_depth)(jnp.linspace(0.0, 11000.0, b))
        u = _open_loop_commands(b, horizon_s)
        u_jax = jnp.asarray(u)
        start = open_loop_start(params)  # line matrices and rest states: not timed
        arrays = compiled_baseline.plant_arrays(params)
        dev_all = min(n_dev, b)

        def jax_run(devices, start=start, u_jax=u_jax):
            return lambda: open_loop_from_start(*start, u_jax, sim, devices=devices).force_n

        def numba_run(parallel, arrays=arrays, u=u):
            return lambda: compiled_baseline.simulate_force(
                arrays, u, float(sim.ts_s), int(sim.n_substeps), parallel=parallel
            )

        timed = _timed_interleaved(
            [jax_run(1), jax_run(dev_all), numba_run(False), numba_run(True)], repeats
        )
        ns = [1e9 * med / (b * steps) for _, med in timed]
        per_batch[str(b)] = {
            "jax_one_device_ns_per_traj_step": ns[0],
            "jax_all_devices_ns_per_traj_step": ns[1],
            "jax_devices": dev_all,
            "numba_one_core_ns_per_traj_step": ns[2],
            "numba_prange_ns_per_traj_step": ns[3],
            "jax_compile_s": max(timed[1][0] - timed[1][1], 0.0),
            "one_core_ratio": ns[0] / ns[2],
            "all_cores_ratio": ns[1] / ns[3],
        }
    return {
        "horizon_s": horizon_s,
        "numba": numba.__version__,
        "numba_threads": numba.get_num_threads(),
        "what": "open-loop plant from rest, RK4 with the default substeps, sine+step command",
        "by_batch": per_batch,
        "vs_numba": {b: v["all_cores_ratio"] for b, v in per_batch.items()},
    }


def machine_info() -> dict[str, Any]:
    return {
        "python": platform.python_version(),
        "jax": jax.__version__,
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "devices": [str(d) for d in jax.devices()],
        "x64": bool(jax.config.jax_enable_x64),
    }


def run_benchmark(quick: bool = False, progress=sys.stderr, rig: Any = None) -> dict[str, Any]:
    """Every measurement of the module docstring; ``quick`` shrinks batches and horizons.

    ``rig`` (a rig file's ``Rig``): the forward closed loop (one device and
    sharded) and the tuning loss run on it, at its sampling period; the fresh-interpreter
    parts (one iteration's RSS, float32), the layout study and the numpy / scipy
    baselines stay on the paper's rig (the JSON's ``rig_applies_to`` says which).
    """
    rig_sim = SimConfig() if rig is None else SimConfig(ts_s=float(rig.ts_s))
    repeats = 3 if quick else 5
    batches = (1, 3, 64) if quick else (1, 3, 64, 1024)
    fwd_h = 0.5 if quick else 2.0
    loss_h = 2.0 if quick else 20.0

    def say(text):
        if progress is not None:
            print(f"bench: {text}", file=progress, flush=True)

    say(f"forward closed loop, batches {batches}, {fwd_h:g} s sine")
    fwd = forward_throughput(batches, fwd_h, repeats, rig_sim, rig=rig)
    say(f"tuning loss value-and-grad, {loss_h:g} s")
    loss = tuning_loss(loss_h, repeats, rig=rig)
    n_dev = jax.local_device_count()
    robust_h = 0.5 if quick else 2.0
    say(f"robust main-job loss value-and-grad, {robust_h:g} s windows, {n_dev} device(s)")
    robust = robust_tuning_loss(robust_h, repeats, devices=n_dev)
    process_peak_rss_mb = peak_rss_mb()
    say("peak RSS of one tuning iteration (fresh interpreter)")
    iteration_rss = tuning_iteration_rss_mb(loss_h)
    say("float32 forward at batch 64 (fresh interpreter)")
    f32 = float32_throughput(64, fwd_h, repeats)
    say("state layouts and reverse-mode alternatives")
    policy = layout_and_adjoint(fwd_h, loss_h, repeats)
    sharded = None
    if n_dev > 1:
        say(f"forward and tuning loss sharded over the {n_dev} local devices")
        sharded = {
            "devices": n_dev,
            "forward": forward_throughput(
                [b for b in batches if b >= 64], fwd_h, repeats, rig_sim, devices=n_dev, rig=rig
            ),
            "tuning_loss": tuning_loss(loss_h, repeats, devices=min(n_dev, loss["batch"]), rig=rig),
        }
    say("numpy / scipy baselines")
    base = baselines(0.2 if quick else 0.5)
    say("JAX open-loop plant against the compiled (numba) plant")
    numba_cmp = versus_numba((1, 64) if quick else (1, 64, 1024), fwd_h, repeats)
    per64 = fwd["64"]["median_s"] / (64 * fwd_h)  # wall s per simulated trajectory-second
    big = fwd.get("1024")
    from hydrajax import rig as rig_mod

    result = {
        "machine": machine_info(),
        "quick": quick,
        "rig": rig_mod.provenance(rig),
        "rig_applies_to": ["forward", "tuning_loss", "sharded"] if rig is not None else "all",
        "repeats": repeats,
        "forward": fwd,
        "forward_traj_steps_per_s": {b: v["traj_steps_per_s"] for b, v in fwd.items()},
        "batch1024_cost_over_batch64": (
            fwd["64"]["traj_steps_per_s"] / big["traj_steps_per_s"] if big else None
        ),
        "tuning_loss": loss,
        "robust_loss": robust,
        # grad_over_forward is the default tuning loss's, the robust one; the nominal
        # 6-run loss's stays beside it.
        "grad_over_forward": robust["grad_over_forward"],
        "grad_over_forward_loss": robust["loss"] + f", {robust['horizon_s']:g} s windows",
        "grad_over_forward_nominal": loss["grad_over_forward"],
        "compile_s": {
            "forward_batch64": fwd["64"]["compile_s"],
            "tuning_value_and_grad": loss["compile_value_and_grad_s"],
            "robust_value_and_grad": robust["compile_value_and_grad_s"],
        },
        "peak_rss_mb": process_peak_rss_mb,
        "tuning_iteration_peak_rss_mb": iteration_rss,
        "float32_batch64": f32,
        "float32_speedup_batch64": (
            f32["traj_steps_per_s"] / fwd["64"]["traj_steps_per_s"]
            if f32 and "traj_steps_per_s" in f32
            else None
        ),
        "policy": policy,
        "sharded": sharded,
        "baselines": base,
        "speedup_vs_numpy": base["numpy_rk4_s_per_traj_s"] / per64 if base else None,
        "speedup_vs_scipy": base["scipy_rk45_s_per_traj_s"] / per64 if base else None,
        "compiled_baseline": numba_cmp,
        "vs_numba": None if numba_cmp is None else numba_cmp["vs_numba"],
    }
    return result

"""The physical floor of the sine error M_e on the uncertain rig, beside the shipped gains.

    python experiments/floor_study.py [--depths-m 0 4500 11000] [--seeds 4]
        [--mc-runs 4000] [--settle-s 0.3] [--out-dir DIR]

M_e = max |F - r| over the 20 s, 0.05 Hz, 4 kN sine (model.md §13; the default spec is 60 N).  For
each rig (the nominal one and the model.md §15 corners: bulk modulus x0.7 and x1.3, load
stiffness x0.5 and x2, every rig with model.md §15's sensors, whose default ranges fix the noise
at its stated value) at each depth, ``hydrajax.studies.floor`` linearises the true plant's
sampled period map at rest under F0 = 0 and 4 kN, designs the LQG loop that knows that
rig exactly and just meets the 0.3 s settling spec, and gives its force-error sigma and
the expected maximum of |error| over the run's 2,000 samples (Monte Carlo of the linear
loop).  The shipped gain files (``tuning/results/tuned_{pi,eabc,efabc}.yaml``) run the same
sine on the same rigs with the same sensors (``scenarios.simulate_scenarios``: the truth
is the corner, the controller is built from the nominal rig at its depth), ``--seeds``
sensor-noise seeds per rig; their M_e is the mean over the seeds.

Also tabled, at the nominal 0 m rig, F0 = 0: the floor as a function of the command weight
rho and of the disturbance variance W around the chosen pair, and as a function of the
settling requirement.  Writes ``floor.md`` and ``floor.json`` under ``--out-dir``
(default ``experiments/results/floor``).  Float64; 4-6 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import math
import pathlib
import platform
import subprocess
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)  # the study's numbers are float64

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from hydrajax import gains_io  # noqa: E402
from hydrajax import scenarios as sc  # noqa: E402
from hydrajax.control.sensors import SensorParams  # noqa: E402
from hydrajax.references import make_reference  # noqa: E402
from hydrajax.specs import Specs  # noqa: E402
from hydrajax.studies import floor as fl  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
OUT_DIR = REPO / "experiments" / "results" / "floor"
GAINS = {k: REPO / "tuning" / "results" / f"tuned_{k}.yaml" for k in ("pi", "eabc", "efabc")}
FORCES_N = (0.0, 4000.0)  # the held levels: the sine's centre and its crest
SEED = 20270101  # sensor noise of the shipped runs; used by no other study
RANGES = sc.UncertaintyRanges()
# (label, scenario fields): model.md §15's corners, one coordinate at a time; the sensors of
# every rig at the high end of the default ranges (which fix them: 0.5 um, 1 um, 10 kPa).
BETA, STIFF = RANGES.beta_scale, RANGES.stiffness_scale
RIGS: tuple[tuple[str, dict[str, float]], ...] = (
    ("nominal rig, model.md §15 sensors", {}),
    (f"bulk modulus x{BETA[0]:g}", {"beta_scale": BETA[0]}),
    (f"bulk modulus x{BETA[1]:g}", {"beta_scale": BETA[1]}),
    (f"load stiffness x{STIFF[0]:g}", {"stiffness_scale": STIFF[0]}),
    (f"load stiffness x{STIFF[1]:g}", {"stiffness_scale": STIFF[1]}),
)
SENSOR_FIELDS = {
    "noise_x_p_m": RANGES.noise_x_p_m[1],
    "noise_p_pa": RANGES.noise_p_pa[1],
    "quant_x_p_m": RANGES.quant_x_p_m[1],
    "quant_p_pa": RANGES.quant_p_pa[1],
}
RHO_FACTORS = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 2.0)  # around the chosen rho (x2: misses t_s)
W_FACTORS = (1e4, 1e3, 1e2, 1e1, 1.0, 0.5)  # around the chosen W (x0.5: misses t_s)
SETTLE_GRID_S = (0.1, 0.2, 0.3, 0.5, 1.0)
NL_SKIP = 100  # samples dropped before the nonlinear check's sigma (the loop's 1 s onset)


def _git(*args: str) -> str:
    out = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, check=False)
    return out.stdout.strip()


def _sha256(path: pathlib.Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16]


def _rel(path: pathlib.Path) -> str:
    path = path.resolve()
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)


def rig_scenarios(depths_m, seeds: int, seed: int) -> tuple[sc.Scenario, list[dict]]:
    """Every (depth, rig) ``seeds`` times with model.md §15's sensors (one noise key each), then
    once with ideal sensors: leaves (depths x rigs x (seeds + 1),)."""
    rows = [(d, label, fields) for d in depths_m for label, fields in RIGS]
    per = seeds + 1
    base = sc.nominal_scenarios(jnp.repeat(jnp.asarray([r[0] for r in rows]), per),
                                key=jax.random.PRNGKey(seed))  # fmt: skip
    values = {name: np.asarray(getattr(base, name)).copy() for name in sc.SCENARIO_FIELDS}
    for i, (_, _, fields) in enumerate(rows):
        for name, v in fields.items():
            values[name][i * per : (i + 1) * per] = v
        for name, v in SENSOR_FIELDS.items():  # the last of the block keeps ideal sensors
            values[name][i * per : i * per + seeds] = v
    s = sc.Scenario(**{k: jnp.asarray(v) for k, v in values.items()})
    assert s.depth_m.shape == (len(rows) * per,)
    return s, [{"depth_m": float(d), "rig": label, **fields} for d, label, fields in rows]


def _sine_error(traj):
    """The sine's error and divergence flag, all the runs return (a static summary)."""
    return traj.force_n - traj.force_ref_n, traj.diverged[..., -1]


def shipped_me(scen: sc.Scenario, seeds: int) -> dict[str, dict[str, np.ndarray]]:
    """M_e of each gain file per row: over the noisy seeds ("mean", "min", "max") and with
    ideal sensors ("noise_free"), N."""
    ref = make_reference("sine", 20.0, 0.01)
    out = {}
    for kind, path in GAINS.items():
        t0 = time.perf_counter()
        ctrl = gains_io.load_gains(path).params
        err, diverged = sc.simulate_scenarios(ctrl, scen, ref, summary=_sine_error)
        me = np.where(np.asarray(diverged), np.inf, np.max(np.abs(np.asarray(err)), axis=1))
        me = me.reshape(-1, seeds + 1)
        noisy = me[:, :seeds]
        out[kind] = {"mean": noisy.mean(axis=1), "min": noisy.min(axis=1),
                     "max": noisy.max(axis=1), "noise_free": me[:, seeds]}  # fmt: skip
        print(f"  {kind}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
    return out


def floors(
    scen: sc.Scenario, seeds: int, settle_s: float, mc_runs: int, nl_seeds: int
) -> list[dict]:
    """The floor at each row (the first scenario of its block: the rig is the same)."""
    out = []
    sensors = SensorParams(**SENSOR_FIELDS)
    for i in range(0, scen.depth_m.shape[0], seeds + 1):
        one = jax.tree_util.tree_map(lambda x, i=i: x[i], scen)
        truth = sc.truth_plant(one)
        at = {}
        for f0 in FORCES_N:
            # The Monte Carlo only where it is needed: at the level with the lower sigma.
            at[f0] = fl.floor_at(truth, sensors, f0, settle_s=settle_s, n_runs=0)
        best = min(FORCES_N, key=lambda f: at[f].sigma_e_n)
        at[best] = fl.floor_at(truth, sensors, best, settle_s=settle_s, n_runs=mc_runs, seed=i)
        # The same loop on the nonlinear plant with the real quantiser: the linear model's
        # check (its sigma estimate has a ~2 % standard error at 8 x 1,900 samples).
        lin, design, _ = fl.floor_design(truth, sensors, best, settle_s=settle_s)
        err = [
            fl.simulate_nonlinear_hold(truth, lin, design, sensors, fl.RUN_SAMPLES, key)
            for key in jax.random.split(jax.random.PRNGKey(i), nl_seeds)
        ]
        nl = np.stack(err)[:, NL_SKIP:]
        out.append({
            "by_force": {f"{f:g}": at[f]._asdict() for f in FORCES_N},
            "lowest": best,
            "nonlinear_sigma_e_n": float(np.std(nl)),
            "nonlinear_max_abs_n": float(np.mean(np.max(np.abs(np.stack(err)), axis=1))),
        })  # fmt: skip
    return out


def weight_tables(settle_s: float, mc_runs: int) -> dict:
    """The floor around the chosen weights and against the settling spec (nominal 0 m)."""
    truth = sc.truth_plant(jax.tree_util.tree_map(lambda x: x[0], sc.nominal_scenarios([0.0])))
    var = fl.noise_variances(SensorParams(**SENSOR_FIELDS))
    lin = fl.linearise(truth, 0.0)
    rho, w = fl.choose_weights(lin, var, settle_s)

    def row(r, wd):
        d = fl.lqg_design(lin, var, r, wd)
        nf = fl.noise_floor(fl.closed_loop(lin, d))
        t_step, u_pk = fl.step_response(lin, d.k)
        return {
            "rho_n2_per_ma2": r,
            "disturbance_var_ma2": wd,
            "sigma_e_n": nf.sigma_e_n,
            "sigma_u_ma": nf.sigma_u_ma,
            "step_settling_s": t_step,
            "step_peak_ma": u_pk,
            "disturbance_settling_s": fl.disturbance_settling_s(lin, d.m, var),
        }

    settle = []
    for t in SETTLE_GRID_S:
        r = fl.floor_at(truth, SensorParams(**SENSOR_FIELDS), 0.0, settle_s=t, n_runs=mc_runs)
        settle.append({"settle_s": t, **r._asdict()})
    return {
        "rho_n2_per_ma2": rho,
        "disturbance_var_ma2": w,
        "rho_sweep": [row(rho * f, w) for f in RHO_FACTORS],
        "w_sweep": [row(rho, w * f) for f in W_FACTORS],
        "settle_sweep": settle,
        "noise_var": var.tolist(),
        "n_states": int(lin.a.shape[0]),
        "dropped_singular_values": lin.dropped_singular_values.tolist(),
    }


def _fmt_s(t: float) -> str:
    return "never" if not math.isfinite(t) else f"{t:.2f}"


def write_report(out_dir: pathlib.Path, doc: dict) -> None:
    """floor.md (tables and what they say) and floor.json (every number)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "floor.json").write_text(json.dumps(doc, indent=1, default=float) + "\n")
    p = doc["provenance"]
    spec_n = doc["me_spec_n"]
    lines = [
        "# The sensor-noise floor of the sine error M_e",
        "",
        f"Generated by `{p['command']}` at commit `{p['git_head']}` "
        f"({p['tracked_files_modified']} tracked files modified in the working tree), "
        f"{p['date_utc']}, on {p['machine']} ({p['platform']}), Python {p['python']}, "
        f"JAX {p['jax']}; float64.  Gain files: "
        + ", ".join(f"`{k}` sha256 {v}" for k, v in p["gains_sha256"].items())
        + ".",
        "",
        "## What the floor is",
        "",
        "The floor is the force error that sensor noise leaves to the LQG loop which knows the "
        "true rig exactly (the row's corner) and meets the settling spec with the least "
        "feedback speed (`hydrajax/studies/floor.py` has the derivation).  The plant of model.md "
        "has no process noise; without it, a controller that knew the rig would track the sine by "
        "feedforward and never use a sensor, and the floor would be 0.  Feedback is needed "
        "because the controller does not know the rig (model.md §15): the model carries an unknown "
        "input disturbance at the valve command (a random walk of variance W per sample), "
        "and the command weight rho and W are set by the 0.3 s settling spec: rho is the "
        "largest whose regulator settles a 4 kN step into the 5 % band within "
        f"{doc['settle_s']:g} s (with |u| <= 10 mA), W the smallest whose estimator finds an "
        f"unknown step of the disturbance within 5 % in {doc['settle_s']:g} s.  Sensors: "
        "x_p, P_1s, P_2s with model.md §15's noise, the position quantiser as q^2/12 of white "
        "noise.  sigma is the stationary force-error standard deviation of that loop under "
        "the sensor noise alone (discrete Lyapunov); the implied M_e floor is the mean over "
        f"{doc['mc_runs']} Monte-Carlo runs of the linear loop of max |error| over the run's "
        "2,000 samples from rest (p99: its 99th percentile over runs).  The floor is taken at "
        "the held level (0 or 4 kN) with the lower sigma; over the table the two differ by "
        f"at most {100 * _force_spread(doc['rows']):.2f} %.",
        "",
        "Nonlinear check: the same LQG loop run on the nonlinear plant (the simulator's "
        "period step) with the simulator's sensor chain (Gaussian noise, then the real 1 um "
        f"quantiser), holding the floor's level, {doc['nl_seeds']} runs of 2,000 samples, "
        f"the first {NL_SKIP} dropped: it tests the linearisation, the edge mean and the "
        "q^2/12 model together.",
        "",
        f"Shipped: M_e of the committed gain files on the same rig and sensors (truth = the "
        f"corner, controller built from the nominal rig at that depth), mean over "
        f"{doc['seeds']} noise seeds (min-max in the JSON); `x floor`: shipped M_e over the "
        "implied M_e floor; noise-free: the same run with ideal sensors, the shipped gains' "
        "deterministic error alone.",
        "",
        "| depth (m) | rig | floor sigma (N), 0 / 4 kN | nonlinear check sigma (N) "
        "| implied M_e floor (N) | p99 (N) | PI M_e (N) | EABC M_e (N) | EFABC M_e (N) "
        "| x floor PI / EABC / EFABC | noise-free M_e PI / EABC / EFABC (N) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in doc["rows"]:
        f = r["floor"]
        lo = f["by_force"][f"{f['lowest']:g}"]
        sig = " / ".join(f"{f['by_force'][f'{x:g}']['sigma_e_n']:.2f}" for x in FORCES_N)
        sh = r["shipped_me_n"]
        ratio = " / ".join(f"{sh[k]['mean'] / lo['me_floor_n']:.1f}" for k in GAINS)
        clean = " / ".join(f"{sh[k]['noise_free']:.1f}" for k in GAINS)
        lines.append(
            f"| {r['depth_m']:.0f} | {r['rig']} | {sig} | {f['nonlinear_sigma_e_n']:.2f} "
            f"| {lo['me_floor_n']:.1f} "
            f"| {lo['me_floor_p99_n']:.1f} | {sh['pi']['mean']:.1f} | {sh['eabc']['mean']:.1f} "
            f"| {sh['efabc']['mean']:.1f} | {ratio} | {clean} |"
        )
    worst = max(doc["rows"], key=lambda r: _lowest(r)["me_floor_n"])
    worst_p99 = max(_lowest(r)["me_floor_p99_n"] for r in doc["rows"])
    below = [r for r in doc["rows"] if _lowest(r)["me_floor_n"] >= spec_n]
    lines += [
        "",
        f"**Is the {spec_n:g} N default below the floor anywhere?**  "
        + (
            "Yes, at " + ", ".join(f"{r['depth_m']:.0f} m {r['rig']}" for r in below) + "."
            if below
            else f"No.  The highest implied M_e floor is {_lowest(worst)['me_floor_n']:.1f} N "
            f"({worst['depth_m']:.0f} m, {worst['rig']}) and the highest 99th percentile "
            f"{worst_p99:.1f} N: a controller with these sensors could meet {spec_n:g} N on "
            "every rig of the table with room to spare.  "
        )
        + _shipped_sentence(doc["rows"], spec_n),
        "",
        "## The floor against its weights (nominal rig, 0 m, F0 = 0)",
        "",
        f"Chosen: rho = {doc['weights']['rho_n2_per_ma2']:.4g} N^2/mA^2, W = "
        f"{doc['weights']['disturbance_var_ma2']:.4g} mA^2 per sample; reduced model "
        f"{doc['weights']['n_states']} states (one conserved oil-volume mode dropped, "
        f"singular value {doc['weights']['dropped_singular_values'][0]:.1e}).  "
        + _weight_sentence(doc["weights"], doc["settle_s"]),
        "",
        "| rho (N^2/mA^2) | step t_s (s) | step peak u (mA) | sigma (N) | RMS u (mA) |",
        "|---|---|---|---|---|",
    ]
    for r in doc["weights"]["rho_sweep"]:
        lines.append(
            f"| {r['rho_n2_per_ma2']:.3g} | {_fmt_s(r['step_settling_s'])} "
            f"| {r['step_peak_ma']:.3f} | {r['sigma_e_n']:.2f} | {r['sigma_u_ma']:.5f} |"
        )
    lines += [
        "",
        "| W (mA^2/sample) | disturbance t_s (s) | sigma (N) | RMS u (mA) |",
        "|---|---|---|---|",
    ]
    for r in doc["weights"]["w_sweep"]:
        lines.append(
            f"| {r['disturbance_var_ma2']:.3g} | {_fmt_s(r['disturbance_settling_s'])} "
            f"| {r['sigma_e_n']:.2f} | {r['sigma_u_ma']:.5f} |"
        )
    lines += [
        "",
        "The floor against the settling requirement (both weights re-chosen for each):",
        "",
        "| settling spec (s) | rho (N^2/mA^2) | W (mA^2/sample) | sigma (N) | implied M_e "
        "floor (N) | i.i.d. reference (N) |",
        "|---|---|---|---|---|---|",
    ]
    for r in doc["weights"]["settle_sweep"]:
        lines.append(
            f"| {r['settle_s']:g} | {r['rho_n2_per_ma2']:.3g} | {r['disturbance_var_ma2']:.3g} "
            f"| {r['sigma_e_n']:.2f} | {r['me_floor_n']:.1f} | {r['me_iid_n']:.1f} |"
        )
    lines += [
        "",
        "The i.i.d. reference is E[max of 2,000 independent |N(0, sigma^2)|]; the loop's "
        "errors are correlated (fewer independent draws), so the Monte-Carlo value is lower.",
        "",
    ]
    (out_dir / "floor.md").write_text("\n".join(lines))


def _shipped_sentence(rows: list[dict], spec_n: float) -> str:
    """How the shipped gains stand against the spec and the floor, read from the rows."""
    names = {"pi": "PI", "eabc": "EABC", "efabc": "EFABC"}
    over = ", ".join(
        f"{names[k]} on {sum(r['shipped_me_n'][k]['mean'] > spec_n for r in rows)}" for k in GAINS
    )
    clean = [r["shipped_me_n"][k]["noise_free"] for r in rows for k in GAINS]
    top = max(rows, key=lambda r: max(r["shipped_me_n"][k]["noise_free"] for k in GAINS))
    return (
        f"The shipped gains' mean M_e is above {spec_n:g} N for {over} of the {len(rows)} rows; "
        f"with ideal sensors their M_e is {min(clean):.1f}-{max(clean):.1f} N (highest at "
        f"{top['depth_m']:.0f} m, {top['rig']}).  The gap to the floor is in the controllers "
        "(how much sensor noise they pass, and their deterministic error where it is large), "
        "not in the sensors."
    )


def _force_spread(rows: list[dict]) -> float:
    """Largest relative difference of sigma between the held levels, over the rows."""
    out = 0.0
    for r in rows:
        sig = [r["floor"]["by_force"][f"{f:g}"]["sigma_e_n"] for f in FORCES_N]
        out = max(out, (max(sig) - min(sig)) / min(sig))
    return out


def _weight_sentence(w: dict, settle_s: float) -> str:
    """What the sweeps show about the bounds, read from them."""
    heavier = [r for r in w["rho_sweep"] if r["rho_n2_per_ma2"] > w["rho_n2_per_ma2"]]
    smaller = [r for r in w["w_sweep"] if r["disturbance_var_ma2"] < w["disturbance_var_ma2"]]
    binds = all(r["step_settling_s"] > settle_s for r in heavier) and all(
        r["disturbance_settling_s"] > settle_s for r in smaller
    )
    peak = max(r["step_peak_ma"] for r in w["rho_sweep"])
    rms = max(r["sigma_u_ma"] for r in w["rho_sweep"] + w["w_sweep"])
    sig_rho = [r["sigma_e_n"] for r in w["rho_sweep"]]
    sig_w = [r["sigma_e_n"] for r in w["w_sweep"]]
    return (
        (
            "A heavier rho or a smaller W than chosen misses "
            if binds
            else "Not every heavier rho or smaller W misses "
        )
        + f"{settle_s:g} s in the sweeps below.  Across them the "
        f"floor sigma moves {min(sig_rho):.2f}-{max(sig_rho):.2f} N with rho (four decades) and "
        f"{min(sig_w):.2f}-{max(sig_w):.2f} N with W: the estimator's bound is the one that "
        f"sets the floor.  The largest RMS command in the sweeps is {rms:.2g} mA and the "
        f"largest 4 kN-step peak {peak:.2f} mA, against the valve's +-10 mA: the valve range "
        "does not bind at 0.3 s; the settling spec does."
    )


def _lowest(row: dict) -> dict:
    f = row["floor"]
    return f["by_force"][f"{f['lowest']:g}"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depths-m", nargs="+", type=float, default=[0.0, 4500.0, 11000.0])
    ap.add_argument("--seeds", type=int, default=4, help="noise seeds per rig (shipped runs)")
    ap.add_argument("--mc-runs", type=int, default=4000, help="Monte-Carlo runs per floor")
    ap.add_argument("--nl-seeds", type=int, default=8, help="nonlinear-check runs per floor")
    ap.add_argument("--settle-s", type=float, default=Specs().settling_time_s)
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--out-dir", type=pathlib.Path, default=OUT_DIR)
    args = ap.parse_args()
    if args.seeds < 1 or args.mc_runs < 2 or args.nl_seeds < 1:
        ap.error("--seeds and --nl-seeds must be >= 1 and --mc-runs >= 2")
    t0 = time.perf_counter()
    scen, rows = rig_scenarios(args.depths_m, args.seeds, args.seed)
    print("floors", file=sys.stderr, flush=True)
    fl_rows = floors(scen, args.seeds, args.settle_s, args.mc_runs, args.nl_seeds)
    print("weight tables", file=sys.stderr, flush=True)
    weights = weight_tables(args.settle_s, args.mc_runs)
    print("shipped gains", file=sys.stderr, flush=True)
    shipped = shipped_me(scen, args.seeds)
    for i, r in enumerate(rows):
        r["floor"] = fl_rows[i]
        r["shipped_me_n"] = {k: {s: float(v[s][i]) for s in v} for k, v in shipped.items()}
    shown = " ".join(["python", "experiments/floor_study.py", *sys.argv[1:]])
    doc = {
        "provenance": {
            "command": shown,
            "git_head": _git("rev-parse", "HEAD"),
            "tracked_files_modified": len(_git("status", "--porcelain", "-uno").splitlines()),
            "date_utc": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "machine": platform.machine(),
            "platform": platform.platform(),
            "python": platform.python_version(),
            "jax": jax.__version__,
            "gains_sha256": {_rel(p): _sha256(p) for p in GAINS.values()},
            "wall_s": None,
        },
        "settle_s": args.settle_s,
        "me_spec_n": Specs().sine_max_error_n,
        "seeds": args.seeds,
        "mc_runs": args.mc_runs,
        "nl_seeds": args.nl_seeds,
        "sensors": SENSOR_FIELDS,
        "rows": rows,
        "weights": weights,
    }
    doc["provenance"]["wall_s"] = round(time.perf_counter() - t0, 1)
    write_report(args.out_dir, doc)
    print(f"wrote {_rel(args.out_dir / 'floor.md')} ({doc['provenance']['wall_s']} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

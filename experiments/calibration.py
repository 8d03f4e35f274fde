"""Worked example of ``hydrajax calibrate``: recover a perturbed rig from its logs.

A "true" rig differs from the nominal rig file in four numbers nobody knows well: the
effective bulk modulus (entrained air, x0.8), the valve flow gain (+7 %), Coulomb friction
(120 N against 0 in the file) and the load stiffness (+20 %).  Three open-loop experiments
of 5 s at 0 m are simulated on it and logged as a rig would log them -- pressure noise
10 kPa per port, position noise 0.5 um then 1 um quantisation, load-cell noise 5 N
(model.md §15's sensors) -- and written as CSV (``hydrajax.logs``): a square of valve steps, a
0.5-40 Hz chirp, the standard zero-mean test command.  Then

    hydrajax calibrate --rig nominal.yaml --depth-m 0 --log steps.csv --log chirp.csv
        --log mixed.csv --fit fluid.beta_e_scale,valve.k_q,cylinder.f_coulomb_n,
        cylinder.stiffness_n_per_m --out fitted.yaml --json --plot fit.png

starts from the nominal file and must find the truth.  A second call on a badly exciting
log (the command held at 0 for 5 s: the rig stays at rest, the log is noise) must say that
nothing is identifiable instead of inventing numbers.

Both rig files state ``cylinder.v_coulomb_m_per_s = 3 mm/s``: the Coulomb law's
smoothing speed, which calibration holds fixed (``hydrajax.studies.calibrate``).

Writes experiments/results/calibration/{calibration.md, fit.png, nominal.yaml,
fitted.yaml, *.csv}.

Run:  python experiments/calibration.py [--substeps N]
"""

from __future__ import annotations

import contextlib
import io
import json
import pathlib
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from hydrajax import cli, files, logs, rig  # noqa: E402
from hydrajax.excitation import standard_command_ma  # noqa: E402
from hydrajax.simulate import SimConfig, simulate_open_loop  # noqa: E402
from hydrajax.studies import calibrate as cal  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent / "results" / "calibration"
TS_S = 0.01
DURATION_S = 5.0
SEED = 20261217
FIT = ("fluid.beta_e_scale", "valve.k_q", "cylinder.f_coulomb_n", "cylinder.stiffness_n_per_m")

NOMINAL = cal.with_values(
    rig.Rig(name="nominal rig (Table 2, v_s 3 mm/s)"), {"cylinder.v_coulomb_m_per_s": 3e-3}
)
TRUTH = cal.with_values(
    rig.Rig(name="true rig"),
    {
        "cylinder.v_coulomb_m_per_s": 3e-3,
        "fluid.beta_e_scale": 0.8,
        "valve.k_q": float(NOMINAL.valve.k_q) * 1.07,
        "cylinder.f_coulomb_n": 120.0,
        "cylinder.stiffness_n_per_m": float(NOMINAL.cylinder.stiffness_n_per_m) * 1.2,
    },
)


def commands() -> dict[str, np.ndarray]:
    """The three experiments' valve commands, mA (zero mean: the plant integrates flow)."""
    t = np.arange(int(round(DURATION_S / TS_S))) * TS_S
    f0, f1 = 0.5, 40.0
    phase = 2 * np.pi * (f0 * t + (f1 - f0) * t**2 / (2 * DURATION_S))
    return {
        "steps": 0.1 * np.where(np.mod(t, 1.0) < 0.5, 1.0, -1.0),
        "chirp": 0.08 * np.sin(phase),
        "mixed": np.asarray(standard_command_ma(DURATION_S, TS_S, scale=1.5)),
    }


def logged(u_ma: np.ndarray, rng: np.random.Generator) -> logs.Log:
    """What the rig's sensors log of the true rig under ``u_ma`` (model.md §15's sensors)."""
    plant = cal.plant_of(TRUTH, (), (), 0.0)
    out = simulate_open_loop(plant, jnp.asarray(u_ma), SimConfig(ts_s=TS_S)).outputs
    n = u_ma.shape[0]
    x = np.asarray(out.x_p_m) + rng.normal(0.0, 0.5e-6, n)
    return logs.Log(
        t_s=np.arange(n) * TS_S,
        u_ma=np.asarray(u_ma),
        x_p_m=np.round(x / 1e-6) * 1e-6,
        p1s_pa=np.asarray(out.p1s_pa) + rng.normal(0.0, 1e4, n),
        p2s_pa=np.asarray(out.p2s_pa) + rng.normal(0.0, 1e4, n),
        force_n=np.asarray(out.force_n) + rng.normal(0.0, 5.0, n),
    )


def run_cli(*argv: str) -> tuple[int, dict, str, float]:
    """``hydrajax calibrate`` in this process: (exit code, its JSON, stderr, wall s)."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(argv))
    wall = time.perf_counter() - t0
    return code, json.loads(out.getvalue()), err.getvalue(), wall


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(SEED)
    rig.save_rig(OUT / "nominal.yaml", NOMINAL, "Nominal rig of experiments/calibration.py.")
    paths = []
    for name, u in commands().items():
        path = OUT / f"{name}.csv"
        logs.write_log(path, logged(u, rng))
        paths.append(path)
    flat = OUT / "constant.csv"
    logs.write_log(flat, logged(np.zeros(int(round(DURATION_S / TS_S))), rng))

    common = ["calibrate", "--rig", str(OUT / "nominal.yaml"), "--depth-m", "0", "--json"]
    common += ["--fit", ",".join(FIT), "--quiet"]
    substeps = sys.argv[sys.argv.index("--substeps") + 1] if "--substeps" in sys.argv else None
    if substeps is not None:
        common += ["--substeps", substeps]
    code, good, err, wall = run_cli(
        *common,
        *[a for p in paths for a in ("--log", str(p))],
        "--out",
        str(OUT / "fitted.yaml"),
        "--plot",
        str(OUT / "fit.png"),
    )
    print(err, file=sys.stderr, end="")
    code_flat, bad, err_flat, wall_flat = run_cli(
        *common, "--log", str(flat), "--out", str(OUT / "constant_fitted.yaml")
    )
    print(err_flat, file=sys.stderr, end="")

    rows = [
        "| key | true | start (rig file) | fitted +- s.e. | error | error / s.e. |",
        "|---|---|---|---|---|---|",
    ]
    worst_sigmas = 0.0
    for n in FIT:
        f = good["fitted"][n]
        true = cal.rig_value(TRUTH, n)
        err_v = f["value"] - true
        k = abs(err_v) / f["standard_error"]
        worst_sigmas = max(worst_sigmas, k)
        rel = f"{100 * err_v / true:+.2f} %" if n != "cylinder.f_coulomb_n" else f"{err_v:+.1f} N"
        rows.append(
            f"| `{n}` | {true:.5g} | {f['start']:.5g} | {f['value']:.5g} +- "
            f"{f['standard_error']:.2g} | {rel} | {k:.2f} |"
        )
    names = list(FIT)
    corr = np.asarray(good["correlation"], dtype=float)
    corr_rows = ["| | " + " | ".join(f"`{n.split('.')[1]}`" for n in names) + " |"]
    corr_rows.append("|---" * (len(names) + 1) + "|")
    for i, n in enumerate(names):
        corr_rows.append(
            f"| `{n.split('.')[1]}` | "
            + " | ".join(f"{corr[i, j]:+.3f}" for j in range(len(names)))
            + " |"
        )
    rms = good["residual_rms"]
    scale = {"x_p_m": (1e6, "um"), "p1s_pa": (1e-3, "kPa"), "p2s_pa": (1e-3, "kPa")}
    scale["force_n"] = (1.0, "N")
    rms_rows = ["| channel | start | fitted | sensor noise |", "|---|---|---|---|"]
    noise = {"x_p_m": "0.5 um + 1 um steps", "p1s_pa": "10 kPa", "p2s_pa": "10 kPa"}
    noise["force_n"] = "5 N"
    for c, (b, a) in rms.items():
        f, unit = scale[c]
        rms_rows.append(f"| {c} | {b * f:.3g} {unit} | {a * f:.3g} {unit} | {noise[c]} |")
    kept = "\n".join(
        f"- `{n}`: {bad['fitted'][n]['value']:.5g} (start {bad['fitted'][n]['start']:.5g}), "
        f"identifiable {bad['fitted'][n]['identifiable']}"
        for n in FIT
    )
    text = f"""# Calibration from logs: worked example

Written by `experiments/calibration.py` (seed {SEED}).  True rig: bulk modulus x0.8,
k_q +7 %, Coulomb friction 120 N, load stiffness +20 % against the nominal rig file
(`nominal.yaml`; both with v_s = 3 mm/s).  Three open-loop logs of {DURATION_S:g} s at
0 m (`steps.csv`, `chirp.csv`, `mixed.csv`) with model.md §15's sensor noise (pressure 10 kPa,
position 0.5 um + 1 um quantisation) and 5 N on the load cell.

`hydrajax calibrate` exit {code}, **{wall:.0f} s wall** on this machine (2 cores; the whole
command: loading, compiling the residual and Jacobian programs, {good["steps"]} LM steps
over the re-weighted solves, covariance), {len(paths)} experiments x {DURATION_S:g} s,
{len(FIT)} parameters, {substeps or cal.CALIBRATION_SUBSTEPS} RK4 substeps per period in the
fit (the logs were made with the plant's default {SimConfig().n_substeps}).

{chr(10).join(rows)}

Every truth lies within {worst_sigmas:.2f} standard errors of its estimate.
Cost (mean squared weighted residual) {good["cost_before"]:.4g} -> {good["cost_after"]:.4g}.

Residual RMS per channel, start and fitted (the fitted residual is the sensor noise; x_p
is compared with each log's mean removed, a displacement sensor's zero being arbitrary):

{chr(10).join(rms_rows)}

Correlation of the estimates (log coordinates):

{chr(10).join(corr_rows)}

Problems reported: {"; ".join(good["problems"]) or "none"}.

![logged vs simulated](fit.png)

## A log that excites nothing

The command held at 0 for {DURATION_S:g} s (`constant.csv`): the rig stays at rest and the
log is sensor noise.  `hydrajax calibrate` exit {code_flat} ({wall_flat:.0f} s), and says:

{chr(10).join("- " + p for p in bad["problems"])}

What the written rig file holds for each key (a key not identifiable keeps its start):

{kept}
"""
    files.write_text(OUT / "calibration.md", text)
    print(text)


if __name__ == "__main__":
    main()

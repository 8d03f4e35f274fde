"""README's verification tables, rendered from the committed ``hydrajax verify`` JSON files.

Each row reads one ``verify --json`` result, judged on the whole run (every edge of the
square and the staircase, both directions; ``hydrajax.metrics``): the scenario rows give the
pass rates of verify's specs (overshoot <= 5 %, t_s <= 0.3 s, both, sine M_e <= 60 N: each
run's margin >= 0; a run that never settles fails all) and of sine M_e <= 80 N, the M_e
median / 95th percentile / worst, the worst whole-run overshoot beside the worst of Table 3's
first rising phase, and the diverged / never-settled counts; the grid rows (noise-free,
ideal sensors) give the worst overshoot and t_s and the M_e range over depth.  Every row
states the truth plant's and the estimator's line models that the JSON records.

Writes experiments/results/verify_table.md.    python experiments/verify_table.py
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
RESULTS = ROOT / "experiments" / "results"

# (label, JSON) of README's realistic-rig table, in its order: the shipped gains on README's
# 299 rigs (seed 914014), then on two fresh seeds.
ROWS = (
    ("robust EFABC (`tuned_efabc.yaml`)", "verify_robust_efabc.json"),
    ("robust EABC (`tuned_eabc.yaml`)", "verify_robust_eabc.json"),
    ("robust PI (`tuned_pi.yaml`)", "verify_robust_pi.json"),
    ("robust EFABC, fresh seed 31337", "verify_robust_efabc_seed31337.json"),
    ("robust EFABC, fresh seed 20261222", "verify_robust_efabc_seed20261222.json"),
)
GRID_ROWS = ROWS[:3]

ME_ASKED_N = 80.0  # the acceptance target; the other columns are verify's own specs
# The limits the header names; a file judged against others would be mislabelled.
HEADER_SPECS = {"overshoot_pct": 5.0, "settling_time_s": 0.3, "sine_max_error_n": 60.0}


def _lines(settings: dict) -> str:
    truth = settings.get("truth_lines", "jw, n = 6")
    est = settings.get("estimator_lines", "jw, n = 4")
    return f"{truth} / {est}"


def _value(x) -> float:
    """JSON numbers; never-settled t_s and diverged indices are written as null or strings."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.inf
    return v if math.isfinite(v) else math.inf


def summary_header() -> str:
    cols = (
        "gains", "truth / estimator lines", "overshoot <= 5 %", "t_s <= 0.3 s", "both",
        "sine M_e <= 60 N", "sine M_e <= 80 N", "M_e median / 95 % / worst (N)",
        "overshoot worst (whole run / Table 3)", "diverged / never settled",
    )  # fmt: skip
    return "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols)


def scenario_numbers(path: pathlib.Path | str) -> dict:
    """Pass masks and per-rig values of one ``verify --json`` file's scenario runs.

    ``ok``: spec name -> pass per rig, as verify judges it (its margins; a never-settled
    square fails overshoot too, since its overshoot is not measured within the settling
    window); ``overshoot_pct``, ``me_n``: per rig (inf where not measured); ``rig``: the
    coordinates that say where a rig lies in the uncertainty (depth, stiffness and
    bulk-modulus scale) and its never-settled flag, per rig; ``settings``, ``diverged``,
    ``never_settled`` (counts) as in the file.
    """
    d = json.loads(pathlib.Path(path).read_text())
    runs = d["runs"]
    ok = {
        n: np.array([r["margins"][n] is not None and r["margins"][n] >= 0.0 for r in runs])
        for n in runs[0]["margins"]
    }  # None: -inf (never settled or diverged), a violation
    return {
        "ok": ok,
        # Files written before the whole-run indices hold Table 3's first-phase overshoot
        # alone (``delta_pct``); the studies that reuse them read that.
        "overshoot_pct": np.array([_value(r.get("overshoot_pct", r["delta_pct"])) for r in runs]),
        "delta_pct": np.array([_value(r["delta_pct"]) for r in runs]),
        "me_n": np.array([_value(r["M_e_n"]) for r in runs]),
        "rig": {
            k: np.array([r[k] for r in runs])
            for k in ("depth_m", "stiffness_scale", "beta_scale", "never_settled")
        },
        "settings": d["settings"],
        "diverged": d["diverged"],
        "never_settled": d["never_settled"],
    }


def summary_row(label: str, path: pathlib.Path | str) -> str:
    """One realistic-rig row from a ``verify --json`` file."""
    v = scenario_numbers(path)
    limits = {k: v["settings"]["specs"][k] for k in HEADER_SPECS}
    if limits != HEADER_SPECS:
        raise ValueError(f"{path}: judged against {limits}, the table's header says {HEADER_SPECS}")
    ok, ov, me, d3 = v["ok"], v["overshoot_pct"], v["me_n"], v["delta_pct"]
    pct = lambda m: f"{100.0 * np.mean(m):.1f} %"  # noqa: E731
    return (
        f"| {label} | {_lines(v['settings'])} | {pct(ok['overshoot_pct'])} | "
        f"{pct(ok['settling_time_s'])} | {pct(ok['overshoot_pct'] & ok['settling_time_s'])} | "
        f"{pct(ok['sine_max_error_n'])} | {pct(me <= ME_ASKED_N)} | "
        f"{np.median(me):.1f} / {np.percentile(me, 95):.1f} / {me.max():.1f} | "
        f"{ov.max():.1f} % / {d3.max():.1f} % | {v['diverged']} / {v['never_settled']} |"
    )


def grid_row(label: str, path: pathlib.Path | str) -> str:
    """One noise-free depth-grid row from a ``verify --json`` file."""
    d = json.loads(pathlib.Path(path).read_text())
    g = d["grid"]
    ov = max(_value(r["overshoot_pct"]) for r in g)
    ts = max(_value(r["settling_s"]) for r in g)
    me = [_value(r["M_e_n"]) for r in g]
    return (
        f"| {label} | {_lines(d['settings'])} | {ov:.2f} % | {ts:.2f} s | "
        f"{min(me):.1f}-{max(me):.1f} N |"
    )


def main() -> None:
    lines = [
        "# Verification tables (README, *Whole-run verdicts*)",
        "",
        "Generated by `python experiments/verify_table.py` from the committed `hydrajax verify",
        "--json` files under experiments/results/.  299 rigs x (square, staircase, sine), 20 s,",
        "judged on every edge (both directions).",
        "",
        summary_header(),
        *(summary_row(label, RESULTS / rel) for label, rel in ROWS),
        "",
        "Noise-free depth grid 0:11000:500 m (ideal sensors, nominal rig):",
        "",
        "| gains | truth / estimator lines | overshoot worst | t_s worst "
        "| sine M_e over the grid |",
        "|---|---|---|---|---|",
        *(grid_row(label, RESULTS / rel) for label, rel in GRID_ROWS),
    ]
    text = "\n".join(lines) + "\n"
    (RESULTS / "verify_table.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()

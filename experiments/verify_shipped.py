"""Verify the shipped gains with ``hydrajax verify`` at its defaults and render README's table.

What it answers: do the committed ``tuning/results/tuned_<kind>.yaml`` pass the project's own
verification, judged on the whole run (every edge, both directions), on README's 299 rigs
(verify's default seed) and, for EFABC, on two fresh seeds?

Writes, per row, ``experiments/results/verify_robust_<name>/`` (report, CSVs, plots) and
``experiments/results/verify_robust_<name>.json``, then runs ``verify_table.py``, which
writes ``experiments/results/verify_table.md``.

    python experiments/verify_shipped.py [--only efabc,eabc,pi,efabc_seed31337,...]
"""

from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
RESULTS = ROOT / "experiments" / "results"

# name -> (gains file, extra verify arguments)
RUNS: dict[str, tuple[str, list[str]]] = {
    "efabc": ("tuning/results/tuned_efabc.yaml", []),
    "eabc": ("tuning/results/tuned_eabc.yaml", []),
    "pi": ("tuning/results/tuned_pi.yaml", []),
    "efabc_seed31337": ("tuning/results/tuned_efabc.yaml", ["--seed", "31337"]),
    "efabc_seed20261222": ("tuning/results/tuned_efabc.yaml", ["--seed", "20261222"]),
}


def verify(name: str) -> int:
    gains, extra = RUNS[name]
    out = RESULTS / f"verify_robust_{name}"
    cmd = [sys.executable, "-m", "hydrajax", "verify", "--gains", gains, "--json", "--quiet"]
    cmd += ["--out", str(out.relative_to(ROOT)), *extra]
    print("+", " ".join(cmd[2:]), file=sys.stderr)
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    if done.returncode not in (0, 1):  # 1: a spec does not hold, a verdict, not an error
        sys.stderr.write(done.stderr)
        raise SystemExit(f"verify {name} failed with exit {done.returncode}")
    (RESULTS / f"verify_robust_{name}.json").write_text(done.stdout)
    return done.returncode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=",".join(RUNS), help="comma list of " + ", ".join(RUNS))
    args = parser.parse_args()
    names = [n.strip() for n in args.only.split(",") if n.strip()]
    unknown = sorted(set(names) - set(RUNS))
    if unknown:
        parser.error(f"unknown run(s) {unknown}; choose from {list(RUNS)}")
    for name in names:
        rc = verify(name)
        print(f"{name}: verify exit {rc} ({'passed' if rc == 0 else 'a spec does not hold'})")
    subprocess.run([sys.executable, str(ROOT / "experiments" / "verify_table.py")], check=True)


if __name__ == "__main__":
    main()

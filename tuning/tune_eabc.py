"""Tune EABC (adaptive dynamic-surface backstepping, fixed k1, k2) -- same job, same budget.

Gradient tuning through the whole closed loop at 0, 4500 and 11,000 m on the square and
sine references of Tables 3-4, starting from the ``baseline`` preset, with the config in
``tuning/three_depths.yaml`` (the built-in default of ``hydrajax tune``).  Writes
``tuning/results/tuned_eabc.yaml`` (gain file, schema hydrajax.gains/v1, with provenance
and before/after metrics), ``tuned_eabc.md`` (report), ``tuned_eabc_*.png`` (plots),
``tuned_eabc.csv`` (per-iteration log) and ``tuned_eabc.ckpt.npz`` (checkpoint).

Run from the repository root::

    python tuning/tune_eabc.py              # the full job (< 15 min on 2 cores)
    python tuning/tune_eabc.py --resume     # continue an interrupted run
    python tuning/tune_eabc.py --quick      # smoke test (a few iterations)

Extra options are those of ``hydrajax tune`` (``--iterations N``, ``--out FILE``, ...);
this script is the same as::

    hydrajax tune --config tuning/three_depths.yaml --controller eabc \\
        --out tuning/results/tuned_eabc.yaml
"""

from _entry import run

if __name__ == "__main__":
    raise SystemExit(run("eabc"))

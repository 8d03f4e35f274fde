"""Tune EFABC (adaptive backstepping + fuzzy gain scheduling) -- the main job of issue 4.

Gradient tuning through the whole closed loop at 0, 4500 and 11,000 m on the square and
sine references of Tables 3-4, starting from the ``baseline`` preset, with the config in
``tuning/three_depths.yaml`` (the built-in default of ``hydrajax tune``).  Writes
``tuning/results/tuned_efabc.yaml`` (gain file, schema hydrajax.gains/v1, with provenance
and before/after metrics), ``tuned_efabc.md`` (report), ``tuned_efabc_*.png`` (plots),
``tuned_efabc.csv`` (per-iteration log) and ``tuned_efabc.ckpt.npz`` (checkpoint).

Run from the repository root::

    python tuning/tune_efabc.py              # the full job (< 15 min on 2 cores)
    python tuning/tune_efabc.py --resume     # continue an interrupted run
    python tuning/tune_efabc.py --quick      # smoke test (a few iterations)

Extra options are those of ``hydrajax tune`` (``--iterations N``, ``--out FILE``, ...);
this script is the same as::

    hydrajax tune --config tuning/three_depths.yaml --controller efabc \\
        --out tuning/results/tuned_efabc.yaml
"""

from _entry import run

if __name__ == "__main__":
    raise SystemExit(run("efabc"))

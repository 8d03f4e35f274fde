"""Tune EFABC robustly (the main job) -- same job, same budget for every controller.

Robust gradient tuning through the whole closed loop against the default specs (square
overshoot <= 5 %, t_s <= 0.3 s, sine M_e <= 60 N) over rigs drawn from the default
uncertainty (depth 0-11,000 m, sensor noise, bulk-modulus / stiffness / valve / supply
mismatch, friction; model.md §15), starting from the ``baseline`` preset, with the config in
``tuning/robust.yaml`` (the built-in default of ``hydrajax tune``).  Writes
``tuning/results/tuned_efabc.yaml`` (gain file with provenance, ideal-rig metrics and the
validation rigs' spec table), ``tuned_efabc.md`` (report), ``tuned_efabc_*.png`` (plots),
``tuned_efabc.csv`` (per-iteration log) and ``tuned_efabc.ckpt.npz`` (checkpoint).

Run from the repository root::

    python tuning/tune_efabc.py              # the full job (< 15 min on 2 cores)
    python tuning/tune_efabc.py --resume     # continue an interrupted run
    python tuning/tune_efabc.py --quick      # smoke test (a few iterations)

Extra options are those of ``hydrajax tune`` (``--iterations N``, ``--out FILE``,
``--config tuning/three_depths.yaml`` for the earlier nominal job); this script is the
same as::

    hydrajax tune --controller efabc --out tuning/results/tuned_efabc.yaml
"""

from _entry import run

if __name__ == "__main__":
    raise SystemExit(run("efabc"))

"""Write ``command_delay_zero.npz``: closed-loop runs of the loop as it was without a delay.

    git archive HEAD | tar -x -C /tmp/pre                 # today's controller and plant,
    git show fe94e60:hydrajax/simulate.py > /tmp/pre/hydrajax/simulate.py      # the loop
    git show fe94e60:hydrajax/closed_loop.py > /tmp/pre/hydrajax/closed_loop.py  # before
    cd /tmp/pre && PYTHONPATH=/tmp/pre python tests/data/make_command_delay_zero.py
    cp /tmp/pre/tests/data/command_delay_zero.npz tests/data/

(fe94e60: the last commit whose loop had no delay.)  ``tests/test_command_delay.py`` runs
the same cases with ``SimConfig(command_delay_s=0)`` and asserts every sample equal to the
bit.  With the compiler options of the CLI and the test suite
(``xla_flags.use_fast_cpu_loops``, set before JAX starts): they change the generated code,
and with it the last bits.  A change of the controller or the plant that moves the last
bits (1e-11 N is enough) needs the file written anew, the same way.  The cases: the
shipped EFABC at 0 m on the sine with model.md §15's sensors (noise and quantisers: every
random draw must line up), the shipped PI at 11,000 m on the square, 60 samples each.
"""

from __future__ import annotations

import pathlib

from hydrajax.xla_flags import use_fast_cpu_loops

if __name__ == "__main__":
    use_fast_cpu_loops()  # before JAX starts; under pytest conftest.py has done it

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402

from hydrajax import api  # noqa: E402
from hydrajax.control.sensors import SensorParams  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
SENSORS = SensorParams(noise_x_p_m=0.5e-6, noise_p_pa=1e4, quant_x_p_m=1e-6)
CASES = {
    "efabc_0m_sine": dict(gains="tuned_efabc.yaml", depth_m=0.0, reference="sine", sensors=SENSORS),
    "pi_11000m_square": dict(gains="tuned_pi.yaml", depth_m=11000.0, reference="square"),
}
DURATION_S = 0.6


def runs(config=None) -> dict[str, np.ndarray]:
    """force_n and u_ma of every case (``config``: the SimConfig, default the default)."""
    out = {}
    for name, case in CASES.items():
        kw = dict(case, gains=str(REPO / "tuning" / "results" / case["gains"]))
        if config is not None:
            kw["config"] = config
        run = api.run(duration_s=DURATION_S, seed=7, **kw)
        out[f"{name}_force_n"] = np.asarray(run.trajectory.force_n)
        out[f"{name}_u_ma"] = np.asarray(run.trajectory.u_ma)
    return out


if __name__ == "__main__":
    np.savez(HERE / "command_delay_zero.npz", **runs())

"""Shared body of the tuning/tune_<controller>.py entry points (one job, one config).

They go through :func:`hydrajax.cli.main`, the one entry path, so they get exactly what
``hydrajax tune`` gets (float64, one JAX host device per core, SIGTERM handling).
"""

import pathlib
import sys

from hydrajax.cli import main

HERE = pathlib.Path(__file__).resolve().parent


def run(controller: str) -> int:
    """``hydrajax tune`` with tuning/three_depths.yaml for ``controller``; extra argv passed on."""
    defaults = [
        "--config",
        str(HERE / "three_depths.yaml"),
        "--controller",
        controller,
        "--out",
        str(HERE / "results" / f"tuned_{controller}.yaml"),
    ]
    return main(["tune", *defaults, *sys.argv[1:]])

"""Shared body of the tuning/tune_<controller>.py entry points (one job, one config).

They go through :func:`hydrajax.cli.main`, the one entry path, so they get exactly what
``hydrajax tune`` gets (float64, one JAX host device per core, SIGTERM handling).
"""

import pathlib
import sys

from hydrajax.cli import main

HERE = pathlib.Path(__file__).resolve().parent


def run(controller: str) -> int:
    """``hydrajax tune`` (the robust main job, = tuning/robust.yaml) for ``controller``;
    extra argv passed on (``--config tuning/three_depths.yaml`` for the nominal job)."""
    defaults = [
        "--controller",
        controller,
        "--out",
        str(HERE / "results" / f"tuned_{controller}.yaml"),
    ]
    return main(["tune", *defaults, *sys.argv[1:]])

"""hydrajax: differentiable simulation and gradient tuning of a deep-sea hydraulic force joint.

The public Python face (README, "Python API"); each name is imported on first use, so
``import hydrajax`` itself loads neither JAX nor anything else::

    import jax
    jax.config.update("jax_enable_x64", True)  # hydrajax computes in float64
    import hydrajax

    result = hydrajax.run("efabc", depth_m=4500.0, reference="sine", duration_s=5.0)
    result.metrics, result.health.healthy, result.health.reasons

- ``run``, ``Run``: one closed-loop run with its indices and health (``hydrajax.api``);
  ``run`` refuses float32 (``PrecisionError``; ``require_x64`` is the check).
- ``load_gains``, ``save_gains``, ``load_preset``: gain files and the shipped presets.
- ``SensorParams``: sensor noise and quantisation.
- ``PlantParams``, ``plant_params_at_depth``: the rig (Table 2) at a depth.
- ``make_reference``: the model.md §12 square and sine references.
- ``simulate_closed_loop``, ``simulate_closed_loop_batch``, ``Trajectory``: the loop.
- ``FaultScenario``, ``parse_fault``: sensor and plant faults.
- ``Health``: the verdict type (``hydrajax.health.health(traj, ...)`` makes one).
- ``read_log``, ``write_log``, ``Log``, ``LogError``: rig-log CSV files.
- ``use_fast_cpu_loops``: the CLI's XLA:CPU options (call before JAX's first computation).

Submodules (``hydrajax.metrics``, ``hydrajax.health``, ...) are reachable as attributes too.
Layers (imports only point downward): physics -> integrate / simulate -> control ->
closed_loop, metrics, health -> gains_io -> tune -> studies, api -> cli.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# Public name -> module that defines it (imported on first attribute access).
_EXPORTS: dict[str, str] = {
    "run": "hydrajax.api",
    "Run": "hydrajax.api",
    "PrecisionError": "hydrajax.api",
    "require_x64": "hydrajax.api",
    "load_gains": "hydrajax.gains_io",
    "save_gains": "hydrajax.gains_io",
    "load_preset": "hydrajax.gains_io",
    "SensorParams": "hydrajax.control.sensors",
    "PlantParams": "hydrajax.physics.plant",
    "plant_params_at_depth": "hydrajax.physics.plant",
    "make_reference": "hydrajax.references",
    "simulate_closed_loop": "hydrajax.closed_loop",
    "simulate_closed_loop_batch": "hydrajax.closed_loop",
    "Trajectory": "hydrajax.closed_loop",
    "FaultScenario": "hydrajax.faults",
    "parse_fault": "hydrajax.faults",
    "Health": "hydrajax.health",
    "read_log": "hydrajax.logs",
    "write_log": "hydrajax.logs",
    "Log": "hydrajax.logs",
    "LogError": "hydrajax.logs",
    "use_fast_cpu_loops": "hydrajax.xla_flags",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str) -> Any:
    """Import a public name (or a submodule) on first use (PEP 562)."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value  # later look-ups skip this function
        return value
    try:
        return importlib.import_module(f"{__name__}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))

"""The package root's lazy public face and hydrajax.run's argument checks (no simulation)."""

from __future__ import annotations

import subprocess
import sys

import jax
import pytest

import hydrajax
from hydrajax import api


def test_import_hydrajax_loads_no_jax():
    # The root re-exports lazily: `import hydrajax` (gains_io and tune.report do it for
    # __version__) must not import JAX or any hydrajax module.
    code = (
        "import sys, hydrajax; "
        "assert 'jax' not in sys.modules, 'jax'; "
        "assert not [m for m in sys.modules if m.startswith('hydrajax.')], 'submodules'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_public_name_resolves():
    for name in hydrajax.__all__:
        assert getattr(hydrajax, name) is not None, name
    assert hydrajax.metrics.INDEX_NAMES["sine"] == ("M_e_n", "mu_n", "sigma_n")
    assert callable(hydrajax.health.health)
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        hydrajax.nothing_here  # noqa: B018


def test_run_refuses_float32():
    jax.config.update("jax_enable_x64", False)
    try:
        with pytest.raises(hydrajax.PrecisionError, match="jax_enable_x64"):
            hydrajax.run("pi", depth_m=0.0, duration_s=0.02)
    finally:
        jax.config.update("jax_enable_x64", True)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"depth_m": 0.0, "duration_s": 0.004}, "at least 2"),
        (
            {"depth_m": 0.0, "duration_s": 1.0, "faults": hydrajax.parse_fault("dropout:p1s:3")},
            "dropout:p1s starts at 3 s",
        ),
        ({"depth_m": 0.0, "plant": hydrajax.plant_params_at_depth(0.0)}, "exactly one"),
        ({}, "exactly one"),
        ({"depth_m": 0.0, "reference": "ramp"}, "unknown reference"),
        ({"depth_m": 0.0, "frequency_hz": 50.0}, "Nyquist"),
        ({"depth_m": 0.0, "amplitude_n": -1.0}, "amplitude_n"),
        ({"depth_m": 0.0, "seed": -1}, "seed"),
        ({"depth_m": -3.0}, "depth_m"),
        ({"depth_m": 0.0, "preset": "best"}, "unknown preset"),
    ],
)
def test_run_names_the_bad_argument(kwargs, message):
    with pytest.raises(ValueError, match=message):
        hydrajax.run("pi", **kwargs)


def test_controller_from_gains_or_preset():
    pi = hydrajax.load_preset("baseline", "pi")
    assert api.controller_params(gains=pi) is pi
    assert api.controller_params("efabc").kind == "efabc"
    with pytest.raises(ValueError, match="hold 'pi' gains"):
        api.controller_params("efabc", gains=pi)
    with pytest.raises(ValueError, match="not both"):
        api.controller_params("pi", gains=pi, preset="baseline")
    with pytest.raises(ValueError, match="required unless"):
        api.controller_params()

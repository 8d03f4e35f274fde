"""The layouts that experiments/plant_layout_limits.py times compute the committed plant.

Its speed numbers are only a comparison if every variant integrates the same equations
with the same arithmetic; here a short batch checks that (the timing itself lives in the
script, never in a test)."""

import importlib.util
import pathlib

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "experiments" / "plant_layout_limits.py"


def _script():
    spec = importlib.util.spec_from_file_location("plant_layout_limits", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_layout_variants_give_the_committed_force():
    errors = _script().variant_errors(batch=3, periods=30)
    assert set(errors) == {"per-mode leaves", "P/Q split"}
    for kind, err in errors.items():
        # Same operations in another order of summation over the 6 modes: rounding only
        # (measured ~1e-14 relative); 1e-9 is the compiled-baseline test's tolerance.
        assert err <= 1e-9, (kind, err)

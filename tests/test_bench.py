"""``hydrajax bench``: the keys the benchmark promises are there and every number is finite.

The benchmark itself is slow (it compiles and times the real loop), so the run is marked
``slow``; speed is never asserted in tests, only that the measurement is well formed.
"""

import json
import math

import pytest

from hydrajax import cli
from hydrajax.cli.bench import summary

KEYS = (
    "forward_traj_steps_per_s",
    "grad_over_forward",
    "compile_s",
    "peak_rss_mb",
    "speedup_vs_scipy",
    "speedup_vs_numpy",
    "vs_numba",
    "grad_over_forward_loss",
)


@pytest.mark.slow
def test_quick_bench_json_has_the_issue_keys(capsys):
    assert cli.main(["bench", "--quick", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    for key in KEYS:
        assert key in result, key
    assert set(result["forward_traj_steps_per_s"]) == {"1", "3", "64"}
    numbers = [*result["forward_traj_steps_per_s"].values(), result["grad_over_forward"]]
    numbers += [result["speedup_vs_scipy"], result["speedup_vs_numpy"], result["peak_rss_mb"]]
    assert all(math.isfinite(x) and x > 0 for x in numbers)
    # A gradient cannot cost less than the forward pass it contains.
    assert result["grad_over_forward"] > 1.0
    assert result["grad_over_forward_loss"].startswith("robust")
    assert result["robust_loss"]["runs"] == 60  # (16 + 4) rigs x 3 references
    if result["vs_numba"] is not None:  # the bench extra (CI installs it)
        assert set(result["vs_numba"]) == {"1", "64"}
        assert all(math.isfinite(v) and v > 0 for v in result["vs_numba"].values())
    assert summary(result).startswith("hydrajax bench (quick")


def test_bench_is_a_subcommand(capsys):
    with pytest.raises(SystemExit) as e:
        cli.build_parser().parse_args(["bench", "--help"])
    assert e.value.code == 0 and "--quick" in capsys.readouterr().out


def test_gpu_benchmark_script_skips_cleanly_without_a_gpu(tmp_path):
    import pathlib
    import subprocess

    import jax

    if any(d.platform == "gpu" for d in jax.devices()):
        pytest.skip("a GPU is present: the script would run the full benchmark")
    script = pathlib.Path(__file__).resolve().parents[1] / "experiments" / "gpu_benchmark.sh"
    proc = subprocess.run(
        ["bash", str(script), str(tmp_path / "gpu")], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0 and "skipped" in proc.stdout, proc.stderr
    assert not (tmp_path / "gpu").exists()  # nothing written when skipped

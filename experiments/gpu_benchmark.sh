#!/usr/bin/env bash
# Issue 5: run `hydrajax bench` (float64, with its float32 forward measurement) on a CUDA
# device when JAX sees one; on a machine without one, say so and exit 0.
#
#   bash experiments/gpu_benchmark.sh [OUT_DIR]      (default experiments/results/gpu)
#
# Needs a CUDA build of jaxlib on the GPU machine (pip install -U "jax[cuda12]").
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-experiments/results/gpu}"
if ! python3 - <<'PY' 2>/dev/null
import sys
import jax
sys.exit(0 if any(d.platform == "gpu" for d in jax.devices()) else 1)
PY
then
    echo "gpu_benchmark: no CUDA device visible to JAX; skipped"
    exit 0
fi
mkdir -p "$out"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv > "$out/gpu.csv" || true
python3 -m hydrajax bench --json > "$out/bench.json"
echo "gpu_benchmark: wrote $out/bench.json"

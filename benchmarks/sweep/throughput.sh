#!/usr/bin/env bash
# Sweep throughput on this machine (docs/sweeps.md, "Throughput"). Usage:
#   benchmarks/sweep/throughput.sh BUILD_DIR [SCRATCH_DIR]
# 1. the small test plant, 60 points: local --jobs 2 against mpirun -np 3 (2 workers);
# 2. rank 0's cost per point: 3000 fake points (fake_point.sh) under mpirun -np 3, --jobs 4 per worker.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cli="$1/cli/filtersynth"
scratch=${2:-$(mktemp -d)}
plant="$here/../../tests/sweep/small.yaml"
grid="--settings hinf,passive,dissipative:0.5 --alpha-min 0.2 --alpha-max 20 --alphas 5 --lambda-min 0.01 --lambda-max 1 --lambdas 4"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=(mpirun --oversubscribe --bind-to none -np 3)
summary() { tr '\r' '\n' | grep -E '^sweep(:| --mpi:)' || true; }
rm -rf "$scratch/local" "$scratch/mpi" "$scratch/fake_local" "$scratch/fake_mpi"
echo "== small plant, 60 points, local --jobs 2"
"$cli" sweep "$plant" --out "$scratch/local" $grid --jobs 2 2>&1 | summary
echo "== small plant, 60 points, mpirun -np 3 (rank 0 + 2 workers)"
"${mpi[@]}" "$cli" sweep "$plant" --out "$scratch/mpi" $grid --mpi 2>&1 | summary
fake="--settings hinf,passive,dissipative:0.5 --alphas 100 --lambdas 10"
echo "== 3000 fake points, local --jobs 8"
FILTERSYNTH_SWEEP_CHILD="$here/fake_point.sh" "$cli" sweep "$plant" --out "$scratch/fake_local" $fake --jobs 8 2>&1 | summary
echo "== 3000 fake points, mpirun -np 3, --jobs 4 per worker"
FILTERSYNTH_SWEEP_CHILD="$here/fake_point.sh" "${mpi[@]}" -x FILTERSYNTH_SWEEP_CHILD "$cli" sweep "$plant" \
  --out "$scratch/fake_mpi" $fake --mpi --jobs 4 2>&1 | summary

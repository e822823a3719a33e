#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One task of a cross-check's job array: the suite's scenes i with i % N == shard, its report in
# CAMPAIGN/shard-ID. Submitted by submit.sh, or by hand:
#   sbatch --array=0-7 scripts/slurm/crosscheck-array.sbatch CAMPAIGN my-scenes/ --no-povray
#SBATCH --job-name=slr-crosscheck
#SBATCH --cpus-per-task=1
set -euo pipefail
campaign=${1:?usage: crosscheck-array.sbatch CAMPAIGN [scenes and slr crosscheck options...]}
shift
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array (submit with sbatch --array)}"
exec "${SLR:-slr}" crosscheck --shard auto --report "$campaign/shard-$SLURM_ARRAY_TASK_ID" "$@"

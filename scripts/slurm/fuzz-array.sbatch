#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One task of a fuzz campaign's job array: shard (task's index) of N (the array's size), its
# output in CAMPAIGN/shard-ID. Submitted by submit.sh, or by hand:
#   sbatch --array=0-15 --cpus-per-task=4 scripts/slurm/fuzz-array.sbatch CAMPAIGN --seed 7 --cases 100000
# The fuzzer checks cases on as many threads as --cpus-per-task gives the task.
#SBATCH --job-name=slr-fuzz
#SBATCH --cpus-per-task=1
set -euo pipefail
campaign=${1:?usage: fuzz-array.sbatch CAMPAIGN [slr fuzz options...]}
shift
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array (submit with sbatch --array)}"
# exec: the task is the fuzzer itself, so a signal Slurm sends the task (a time limit, scancel)
# reaches it; a shard stopped that way leaves its last summary, marked incomplete.
exec "${SLR:-slr}" fuzz --shard auto --out "$campaign/shard-$SLURM_ARRAY_TASK_ID" "$@"

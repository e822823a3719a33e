#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The campaign's merge, run after its array (submit.sh: --dependency=afterany:ARRAY): every
# shard folder the array was to write, so that a task that never started is listed as missing.
#SBATCH --job-name=slr-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
campaign=${1:?usage: merge.sbatch CAMPAIGN TASKS}
tasks=${2:?usage: merge.sbatch CAMPAIGN TASKS}
dirs=()
for ((i = 0; i < tasks; ++i)); do dirs+=("$campaign/shard-$i"); done
mkdir -p "$campaign/merged"
status=0
"${SLR:-slr}" merge --shards "$tasks" -o "$campaign/merged" "${dirs[@]}" || status=$?
echo "$status" > "$campaign/merged/exit-status"
exit "$status"

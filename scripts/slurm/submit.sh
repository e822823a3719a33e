#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A fuzz campaign or a cross-check on a Slurm cluster: a job array of TASKS shards, then their
# merge as a job that depends on the array (afterany: it runs however the tasks ended), then
# waits for it, printing progress, and exits with the merge's status (0 passed, 1 a failure,
# 2 a shard missing or incomplete).
#
#   scripts/slurm/submit.sh fuzz --tasks 16 --out CAMPAIGN -- --seed 7 --cases 100000
#   scripts/slurm/submit.sh crosscheck --tasks 8 --out CAMPAIGN -- my-scenes/ --no-povray
#
# Options before --: --tasks N (required), --out DIR (required; on a file system every node
# sees), --cpus-per-task C (the fuzzer uses them all; default 1), --time LIMIT, --partition P,
# --slr PATH (default: slr on PATH), --no-wait (print the job IDs and return). After --: the
# options of slr fuzz or slr crosscheck (not --shard, --out or --report: each task gets its own).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
die() { echo "submit: $*" >&2; exit 2; }

[[ $# -ge 1 ]] || die "usage: submit.sh fuzz|crosscheck --tasks N --out DIR [options] -- [slr options]"
kind=$1
shift
case "$kind" in
    fuzz | crosscheck) ;;
    *) die "'$kind' is neither fuzz nor crosscheck" ;;
esac
tasks="" out="" cpus=1 time_limit="" partition="" slr=${SLR:-} wait=1
while [[ $# -gt 0 ]]; do
    case "$1" in
        --tasks) tasks=${2:?--tasks needs a number}; shift 2 ;;
        --out) out=${2:?--out needs a folder}; shift 2 ;;
        --cpus-per-task) cpus=${2:?--cpus-per-task needs a number}; shift 2 ;;
        --time) time_limit=${2:?--time needs a limit}; shift 2 ;;
        --partition) partition=${2:?--partition needs a name}; shift 2 ;;
        --slr) slr=${2:?--slr needs a path}; shift 2 ;;
        --no-wait) wait=0; shift ;;
        --) shift; break ;;
        *) die "unknown option '$1' (the slr options go after --)" ;;
    esac
done
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || die "--tasks: give the number of shards (>= 1)"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task: give a number >= 1"
[[ -n "$out" ]] || die "--out: give the campaign's folder"
for arg in "$@"; do
    case "$arg" in
        --shard | --shard=* | --out | --out=* | --report | --report=*) die "'$arg': each task gets its own (drop it)" ;;
    esac
done
command -v sbatch > /dev/null || die "sbatch is not on PATH (is this a Slurm cluster's login node?)"
[[ -n "$slr" ]] || slr=$(command -v slr) || die "slr is not on PATH: give --slr PATH"
slr=$(realpath "$slr")
[[ -x "$slr" ]] || die "$slr is not an executable"
mkdir -p "$out"
out=$(realpath "$out")
[[ -z "$(ls -A "$out" 2> /dev/null)" ]] || die "$out is not empty (a campaign's shards would mix with another's)"

common=(--parsable --chdir "$out" --export "ALL,SLR=$slr")
[[ -n "$time_limit" ]] && common+=(--time "$time_limit")
[[ -n "$partition" ]] && common+=(--partition "$partition")
array=$(sbatch "${common[@]}" --array "0-$((tasks - 1))" --cpus-per-task "$cpus" \
    --output "$out/slurm-%a.log" "$here/$kind-array.sbatch" "$out" "$@") || die "sbatch refused the array"
array=${array%%;*}
merge=$(sbatch "${common[@]}" --dependency "afterany:$array" --kill-on-invalid-dep=yes \
    --output "$out/slurm-merge.log" "$here/merge.sbatch" "$out" "$tasks") || die "sbatch refused the merge"
merge=${merge%%;*}
echo "submit: $kind array $array ($tasks tasks, $cpus CPU(s) each), merge $merge; campaign folder $out"
[[ $wait -eq 1 ]] || exit 0

# Progress from the shards' summaries (rewritten every second) while squeue shows the jobs.
progress() {
    python3 - "$out" "$tasks" "$kind" << 'PY'
import json, os, sys
out, tasks, kind = sys.argv[1], int(sys.argv[2]), sys.argv[3]
done = count = failing = complete = 0
for i in range(tasks):
    try:
        j = json.load(open(os.path.join(out, f"shard-{i}", "summary.json")))
    except (OSError, ValueError):
        continue
    complete += bool(j.get("complete"))
    if kind == "fuzz":
        count += j.get("cases", 0); failing += j.get("failing_cases", 0)
    else:
        count += len(j.get("scenes", [])); failing += j.get("failing_scenes", 0)
what = "cases" if kind == "fuzz" else "scenes"
print(f"{complete}/{tasks} shards complete, {count} {what} checked, {failing} failing")
PY
}
last=""
while squeue -h -j "$array,$merge" -o %i 2> /dev/null | grep -q .; do
    states=$(squeue -h -r -j "$array" -o %T 2> /dev/null | sort | uniq -c | awk '{printf "%s%s %s", s, $1, tolower($2); s=", "}')
    line="${states:-array done, merging}; $(progress)"
    if [[ "$line" != "$last" ]]; then
        echo "submit: $line"
        last=$line
    fi
    sleep 0.5
done
[[ -f "$out/merged/exit-status" ]] || die "the merge job left no result (see $out/slurm-merge.log)"
cat "$out/slurm-merge.log"
exit "$(cat "$out/merged/exit-status")"

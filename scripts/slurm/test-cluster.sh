#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The campaign scripts on a real (one-node) Slurm cluster, started here and stopped at the end:
#  1. a 4-task fuzz array, merged, equals the same cases run in one process;
#  2. a 2-task cross-check array of the bundled scenes, merged, equals the suite checked whole;
#  3. a fuzz array with a planted renderer fault: the merge reports the failures of the same
#     cases as one process does (exit 1);
#  4. a fuzz array with one task crashed (SIGSEGV) and one cancelled: the merge lists both as
#     incomplete, the crash as a failure with its case (exit 2).
# Usage: test-cluster.sh BUILD_DIR (needs root, slurm-wlm, munge and python3).
set -euo pipefail
build=$(realpath "${1:?usage: test-cluster.sh BUILD_DIR}")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
slr="$build/harness/slr"
[[ -x "$slr" ]] || { echo "test-cluster: $slr is not built" >&2; exit 1; }
work=$(mktemp -d /tmp/slr-slurm-test.XXXXXX)
cluster="$work/cluster"
cleanup() {
    local status=$?
    "$here/local-cluster.sh" stop "$cluster" || true
    if [[ $status -eq 0 ]]; then rm -rf "$work"; else echo "test-cluster: FAILED; files kept in $work" >&2; fi
    exit $status
}
trap cleanup EXIT
fail() { echo "test-cluster: FAIL: $*" >&2; exit 1; }

SECONDS=0
eval "$("$here/local-cluster.sh" start "$cluster")"
echo "test-cluster: cluster up in ${SECONDS} s"
submit() { local kind=$1; shift; "$here/submit.sh" "$kind" --slr "$slr" "$@"; }

# The fields of two summaries that must be equal: every count but the one that depends on
# thread timing, and the failures by signature with their case counts.
compare_fuzz() {
    python3 - "$1" "$2" << 'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def key(j):
    checked = dict(j["checked"]); checked.pop("two_thread_cases_with_helper", None)
    return {"cases": j["cases"], "failing": j["failing_cases"], "covered": j["covered_samples"],
            "ambiguous": j["ambiguous"], "checked": checked, "shadow_cases": j["shadow_cases"],
            "max_error_over_bound": j["max_error_over_bound"],
            "failures": {s: f["cases"] for s, f in j["failures"].items()}}
ka, kb = key(a), key(b)
for k in ka:
    if ka[k] != kb[k]:
        sys.exit(f"{k}: merged {ka[k]} != single {kb[k]}")
print(f"  equal: {ka['cases']} cases, {ka['failing']} failing, {len(ka['failures'])} signature(s)")
PY
}

echo "test-cluster: 1. fuzz array of 4 tasks against one process"
status=0
submit fuzz --tasks 4 --out "$work/fuzz" -- --seed 20261217 --cases 40 || status=$?
[[ $status -eq 0 ]] || fail "the clean fuzz campaign's merge exited $status"
"$slr" fuzz --seed 20261217 --cases 160 --out "$work/fuzz-single" > /dev/null 2>&1 || fail "the single fuzz run failed"
compare_fuzz "$work/fuzz/merged/summary.json" "$work/fuzz-single/summary.json" || fail "merged fuzz != single run"

echo "test-cluster: 2. cross-check array of 2 tasks against one process"
status=0
submit crosscheck --tasks 2 --out "$work/cross" -- --no-povray --fuzz-seconds 0 || status=$?
[[ $status -eq 0 ]] || fail "the cross-check's merge exited $status"
"$slr" crosscheck --no-povray --fuzz-seconds 0 --report "$work/cross-single" 2> /dev/null || fail "the single cross-check failed"
python3 - "$work/cross/merged/summary.json" "$work/cross-single/summary.json" << 'PY' || fail "merged cross-check != single run"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def key(j):
    return [(s["name"], s["passed"], s["error"], s["povray"]["status"],
             [(t["target"], t["status"], t["max_error_over_bound"], t["ambiguous"]) for t in s["targets"]])
            for s in j["scenes"]]
if key(a) != key(b) or a["max_error_over_bound"] != b["max_error_over_bound"]:
    sys.exit("scenes differ")
print(f"  equal: {len(a['scenes'])} scenes, {a['failing_scenes']} failing")
PY
[[ -f "$work/cross/merged/index.html" ]] || fail "no merged report"

echo "test-cluster: 3. a planted fault across a 4-task array of 2 CPUs a task"
status=0
submit fuzz --tasks 4 --cpus-per-task 2 --out "$work/fault" -- --seed 5 --cases 6 --plant-fault tile-span-end || status=$?
[[ $status -eq 1 ]] || fail "the merge of a campaign with a planted fault exited $status, not 1"
"$slr" fuzz --seed 5 --cases 24 --plant-fault tile-span-end --out "$work/fault-single" > /dev/null 2>&1 && fail "the planted fault was not caught"
compare_fuzz "$work/fault/merged/summary.json" "$work/fault-single/summary.json" || fail "merged faults != single run"
for i in 0 1 2 3; do  # --cpus-per-task 2: the fuzzer checked cases on two threads
    grep -q '"jobs": 2,' "$work/fault/shard-$i/summary.json" || fail "shard $i did not use the task's 2 CPUs"
done

echo "test-cluster: 4. one task crashed, one cancelled"
"$here/submit.sh" fuzz --tasks 3 --out "$work/dead" --slr "$slr" --no-wait -- --seed 9 --seconds 12 > "$work/dead.submit"
array=$(awk '/array/ {print $4}' "$work/dead.submit")
# Wait for a task's first summary, then stop it.
stop_task() {  # task, scancel options
    local task=$1
    shift
    for _ in $(seq 200); do
        [[ -f "$work/dead/shard-$task/summary.json" ]] && break
        sleep 0.1
    done
    [[ -f "$work/dead/shard-$task/summary.json" ]] || fail "task $task did not start"
    sleep 1
    scancel "$@" "${array}_$task"
}
stop_task 1 --batch --signal=11  # SIGSEGV (scancel knows no SEGV by name)
stop_task 2
while squeue -h -j "$array" -o %i | grep -q .; do sleep 0.5; done
while squeue -h -o %i | grep -q .; do sleep 0.5; done
[[ -f "$work/dead/merged/exit-status" ]] || fail "the merge job left no result"
[[ $(cat "$work/dead/merged/exit-status") -eq 2 ]] || fail "the merge of a campaign with a dead shard exited $(cat "$work/dead/merged/exit-status"), not 2"
python3 - "$work/dead/merged/summary.json" << 'PY' || fail "the dead shards are not reported"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["incomplete_shards"] == [1, 2], j["incomplete_shards"]
crashes = [s for s in j["failures"] if s.startswith("crash")]
assert crashes and j["failures"][crashes[0]]["shards"] == [1], j["failures"]
assert "slr fuzz --seed 9 --case" in j["failures"][crashes[0]]["crash"]
print(f"  reported: incomplete shards {j['incomplete_shards']}, {crashes[0]} in shard 1")
PY
echo "test-cluster: all passed in ${SECONDS} s"

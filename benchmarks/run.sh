#!/usr/bin/env bash
# SIMD performance tracking, in one sitting: the span and frame benchmarks pinned to one core
# with repetitions (targets interleaved, so their ratios are stable), the llvmpipe peer on the
# same workloads right after, then benchmarks/compare.py: medians, ratios to the scalar build,
# to the peer and to a stored baseline (regressions beyond the measured noise flagged), plots.
#   benchmarks/run.sh [BASELINE_NAME]     (default: the newest in benchmarks/baselines/)
# Environment: CPU (default 1), REPS (default 9), OUT (default out/bench), FRAME_FILTER,
# SAVE=NAME stores this run as benchmarks/baselines/NAME.json, PEER=path/to/run.sh (run on one
# thread and on two, THREAD_CPUS, beside slr's two-thread frames).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/out/bench}
cpu=${CPU:-1}
reps=${REPS:-9}
mkdir -p "$out"
bin="$root/build/benchmarks"
[ -x "$bin/slr_bench_span" ] || { echo "run.sh: build first (scripts/setup.sh)"; exit 2; }
common=(--benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true --benchmark_out_format=json)
echo "== span kernel (cpu $cpu, $reps repetitions)"
taskset -c "$cpu" "$bin/slr_bench_span" "${common[@]}" --benchmark_min_time=0.05 \
  --benchmark_filter='/(4|64|1024|4096)$' --benchmark_out="$out/span.json" > "$out/span.txt" 2>&1
echo "== frames"
taskset -c "$cpu" "$bin/slr_bench_frame" "${common[@]}" --benchmark_min_time=0.2 \
  --benchmark_filter="${FRAME_FILTER:-/(avx512|avx2|scalar)/rgba8$}" --benchmark_out="$out/frame.json" \
  > "$out/frame.txt" 2>&1
echo "== frames on two threads and one (cpus ${THREAD_CPUS:-0,1}: pinning to one core would serialise them)"
taskset -c "${THREAD_CPUS:-0,1}" "$bin/slr_bench_frame" "${common[@]}" --benchmark_min_time=0.2 \
  --benchmark_filter='/threads:|BM_ThreadScaling' --benchmark_out="$out/threads.json" > "$out/threads.txt" 2>&1
echo "== the front end alone (ns per triangle)"
taskset -c "$cpu" "$bin/slr_bench_frame" "${common[@]}" --benchmark_min_time=0.2 \
  --benchmark_filter='BM_FrontEnd' --benchmark_out="$out/front_end.json" > "$out/front_end.txt" 2>&1
peer=${PEER:-$root/../shared/peers/llvmpipe/run.sh}
peerArgs=()
if [ -x "$peer" ] || [ -f "$peer" ]; then
  echo "== llvmpipe peer ($peer)"
  if FRAMES=${FRAMES:-10} CPU="$cpu" bash "$peer" > "$out/peer.txt" 2>&1; then
    peerArgs=(--peer "$out/peer.txt")
  else
    echo "run.sh: the peer failed (see $out/peer.txt; it needs libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri)"
  fi
  # The peer on two rasteriser threads (LP_NUM_THREADS=2) on the cores slr's two-thread frames use.
  echo "== llvmpipe peer, two threads (cpus ${THREAD_CPUS:-0,1})"
  if FRAMES=${FRAMES:-10} THREADS=2 CPUS="${THREAD_CPUS:-0,1}" bash "$peer" > "$out/peer2.txt" 2>&1; then
    peerArgs+=(--peer2 "$out/peer2.txt")
  else
    echo "run.sh: the two-thread peer failed (see $out/peer2.txt)"
  fi
fi
baseline=${1:-$(ls -t "$root"/benchmarks/baselines/*.json 2>/dev/null | head -n 1 || true)}
[ -n "$baseline" ] && [ ! -f "$baseline" ] && baseline="$root/benchmarks/baselines/$baseline.json"
python3 "$root/benchmarks/compare.py" --out "$out" ${baseline:+--baseline "$baseline"} "${peerArgs[@]}" \
  ${SAVE:+--save "$root/benchmarks/baselines/$SAVE.json"} "$out/span.json" "$out/frame.json" "$out/threads.json" \
  "$out/front_end.json"

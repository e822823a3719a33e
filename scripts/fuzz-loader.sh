#!/usr/bin/env bash
# Runs the libFuzzer targets of the scene loader and the mesh readers (clang, ASan + UBSan).
# Usage: scripts/fuzz-loader.sh [SECONDS_PER_TARGET]   (default 600). Findings go to out/fuzz-loader/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
build="$root/build-fuzz"
out="$root/out/fuzz-loader"
CXX=clang++ cmake -S "$root" -B "$build" -DSLR_BUILD_FUZZERS=ON -DSLR_SANITIZE=ON \
  -DSLR_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" -j"$(nproc)" --target scene_loader_fuzzer mesh_reader_fuzzer > /dev/null
mkdir -p "$out/scene-corpus" "$out/mesh-corpus" "$out/artifacts"
cp "$root"/tests/data/fuzz_seeds/*.json "$root"/tests/data/malformed/*.json "$out/scene-corpus/"
for f in "$root"/tests/data/meshes/*; do
  case "$f" in
    *.obj) { printf '\001'; cat "$f"; } > "$out/mesh-corpus/$(basename "$f")" ;;
    *)     { printf '\000'; cat "$f"; } > "$out/mesh-corpus/$(basename "$f")" ;;
  esac
done
for target in scene_loader_fuzzer mesh_reader_fuzzer; do
  corpus="$out/${target%%_*}-corpus"
  [ "$target" = mesh_reader_fuzzer ] && corpus="$out/mesh-corpus"
  echo "== $target: ${seconds}s"
  "$build/tests/$target" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=30 \
    -artifact_prefix="$out/artifacts/" -print_final_stats=1 "$corpus" 2>&1 | grep -E "^#|Done|stat::|ERROR|SUMMARY" | tail -8
done
echo "artifacts: $(ls "$out/artifacts" | wc -l) (in $out/artifacts)"

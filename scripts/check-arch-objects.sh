#!/usr/bin/env bash
# Build check for the per-ISA objects of simd/arch/ (run by CTest as ArchObjects.*):
#  1. span_scalar contains no packed float arithmetic (mulps, addps, ...); span_sse2 and
#     span_sse4_2 contain no VEX/EVEX instructions (no v-prefixed mnemonics, no
#     ymm/zmm registers): they must run on a CPU without AVX; span_avx2 contains no zmm.
#  2. Every symbol an arch object defines globally or weakly names its own target type, so no
#     inline function or std template compiled with one target's flags can be picked by the
#     linker for another (the ODR/SIGILL trap of docs/design.md section 6, "one target per object").
set -euo pipefail
status=0
# CMake passes $<TARGET_OBJECTS:...> as one ;-separated argument.
IFS=';' read -ra objects <<< "$(IFS=';'; echo "$*")"
for obj in "${objects[@]}"; do
  name=$(basename "$obj")
  case "$name" in
    span_scalar.*) arch='slr::simd::ScalarArch'; forbid='^v|%[yz]mm|^(mul|add|sub|div|sqrt|min|max)ps ' ;;
    span_sse2.*)   arch='xsimd::sse2'; forbid='^v|%[yz]mm' ;;
    span_sse4_2.*) arch='xsimd::sse4_2'; forbid='^v|%[yz]mm' ;;
    span_avx2.*)   arch='xsimd::fma3<xsimd::avx2>'; forbid='%zmm' ;;
    span_avx512.*) arch='xsimd::avx512bw'; forbid='' ;;
    *) echo "unexpected object $obj"; exit 2 ;;
  esac
  if [ -n "$forbid" ]; then
    bad=$(objdump -d --no-show-raw-insn "$obj" | awk -F'\t' 'NF >= 2 && $1 ~ /:$/ {print $2}' |
          grep -cE "$forbid" || true)
    if [ "$bad" != 0 ]; then
      echo "FAIL: $name has $bad instructions of a later ISA ($forbid)"
      objdump -d --no-show-raw-insn "$obj" | awk -F'\t' 'NF >= 2 {print $2}' | grep -E "$forbid" | head -5
      status=1
    fi
  fi
  # DW.ref.__gxx_personality_v0 is the exception-handling personality pointer: data, no code.
  leaks=$(nm -C --defined-only "$obj" | awk '$2 ~ /^[TWVu]$/ {$1=""; $2=""; print}' |
          grep -vF "$arch" | grep -v '__gxx_personality_v0' || true)
  if [ -n "$leaks" ]; then
    echo "FAIL: $name defines symbols that do not belong to $arch:"
    echo "$leaks" | head -10
    status=1
  fi
  count=$(nm -C --defined-only "$obj" | awk '$2 ~ /^[TWVu]$/' | wc -l)
  [ -z "$leaks" ] && echo "$name: $count external symbols, all of $arch${forbid:+; no $forbid instructions}"
done
exit $status

#!/usr/bin/env bash
# Build check for the per-ISA objects of simd/arch/ (run by CTest as ArchObjects.*):
#  1. span_scalar contains no packed float arithmetic (mulps, addps, ...); span_sse2 and
#     span_sse4_2 contain no VEX/EVEX instructions (no v-prefixed mnemonics, no
#     ymm/zmm registers): they must run on a CPU without AVX; span_avx2 contains no zmm.
#     AArch64 builds: span_scalar contains no packed float arithmetic on v registers, and
#     span_neon64 no SVE (z registers): it must run on any AArch64 CPU.
#  2. Every symbol an arch object defines globally or weakly names its own target type, so no
#     inline function or std template compiled with one target's flags can be picked by the
#     linker for another (the ODR/SIGILL trap of docs/design.md section 6, "one target per object").
set -euo pipefail
# The build's own binutils (CMake passes the cross toolchain's for an AArch64 build).
objdump=${OBJDUMP:-objdump}
nm=${NM:-nm}
status=0
# CMake passes $<TARGET_OBJECTS:...> as one ;-separated argument.
IFS=';' read -ra objects <<< "$(IFS=';'; echo "$*")"
for obj in "${objects[@]}"; do
  name=$(basename "$obj")
  shared='^$'
  case "$name" in
    span_scalar.*) arch='slr::simd::ScalarArch'; forbid='^v|%[yz]mm|^(mul|add|sub|div|sqrt|min|max)ps ' ;;
    span_sse2.*)   arch='xsimd::sse2'; forbid='^v|%[yz]mm' ;;
    span_sse4_2.*) arch='xsimd::sse4_2'; forbid='^v|%[yz]mm' ;;
    span_avx2.*)   arch='xsimd::fma3<xsimd::avx2>'; forbid='%zmm' ;;
    span_avx512.*) arch='xsimd::avx512bw'; forbid='' ;;
    # xsimd's NEON intrinsic wrappers are inline functions, defined weakly in the neon64 object;
    # an AArch64 build compiles every object for the same base ISA (NEON included), so the
    # copy the linker keeps is the same code wherever it came from.
    span_neon64.*) arch='xsimd::neon64'; forbid='[[:space:],]z[0-9]+\.'; shared='xsimd::kernel::wrap::' ;;
    *) echo "unexpected object $obj"; exit 2 ;;
  esac
  if [ "$name" != "${name#span_scalar}" ] && "$objdump" -f "$obj" | grep -q aarch64; then
    forbid='^f(mul|add|sub|div|sqrt|min|max|mla|mls) +v[0-9]+\.(4s|2d)'
  fi
  if [ -n "$forbid" ]; then
    bad=$("$objdump" -d --no-show-raw-insn "$obj" | awk -F'\t' 'NF >= 2 && $1 ~ /:$/ {print $2" "$3}' |
          grep -cE "$forbid" || true)
    if [ "$bad" != 0 ]; then
      echo "FAIL: $name has $bad instructions of a later ISA ($forbid)"
      "$objdump" -d --no-show-raw-insn "$obj" | awk -F'\t' 'NF >= 2 {print $2" "$3}' | grep -E "$forbid" | head -5
      status=1
    fi
  fi
  # DW.ref.__gxx_personality_v0 is the exception-handling personality pointer: data, no code.
  leaks=$("$nm" -C --defined-only "$obj" | awk '$2 ~ /^[TWVu]$/ {$1=""; $2=""; print}' |
          grep -vF "$arch" | grep -v '__gxx_personality_v0' | grep -vE "$shared" || true)
  if [ -n "$leaks" ]; then
    echo "FAIL: $name defines symbols that do not belong to $arch:"
    echo "$leaks" | head -10
    status=1
  fi
  count=$("$nm" -C --defined-only "$obj" | awk '$2 ~ /^[TWVu]$/' | wc -l)
  [ -z "$leaks" ] && echo "$name: $count external symbols, all of $arch${forbid:+; no $forbid instructions}"
done
exit $status

#!/usr/bin/env bash
# The deterministic CI gate on the span kernel's work: instructions per shaded pixel on the AVX2
# path, counted by callgrind (exactly repeatable for a binary; valgrind hides AVX-512), against
# the budgets committed in benchmarks/baselines/instructions.txt. A change that adds work to the
# hot loop fails here on any machine.
#   check-instructions.sh SLR_INSTR_COUNT BUDGETS [--update]
set -euo pipefail
counter=$1 budgets=$2 update=${3:-}
command -v valgrind > /dev/null || { echo "check-instructions: valgrind is not installed (scripts/setup.sh installs it)"; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
new=""
while read -r shader budget; do
  case "$shader" in ''|'#'*) continue ;; esac
  pixels=$(valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$tmp/$shader.out" \
           "$counter" "$shader" 2> "$tmp/$shader.log") || { cat "$tmp/$shader.log"; exit 2; }
  total=$(awk '/^totals:/ {print $2}' "$tmp/$shader.out")
  per=$(awk -v t="$total" -v p="$pixels" 'BEGIN {printf "%.2f", t / p}')
  if awk -v a="$per" -v b="$budget" 'BEGIN {exit !(a > b)}'; then
    echo "FAIL: $shader: $per instructions per pixel, budget $budget"
    status=1
  else
    echo "$shader: $per instructions per pixel (budget $budget)"
  fi
  new+="$shader $(awk -v a="$per" 'BEGIN {printf "%.1f", a * 1.02}')"$'\n'
done < "$budgets"
if [ "$update" = --update ]; then
  { grep '^#' "$budgets"; printf '%s' "$new"; } > "$budgets.new" && mv "$budgets.new" "$budgets"
  echo "budgets updated: measured + 2%"
fi
exit $status

#!/usr/bin/env bash
# Times gcc -O2 (and arm-none-eabi-gcc) on the data-file C header of the triangular model
# refined to d/4 and d/8 (docs/generated-code.md#the-c-headers-data-file). A benchmark, not
# a test: run it by hand on a quiet machine.
#   tests/c/data_file_bench.sh            # both levels
#   LEVELS=d4 tests/c/data_file_bench.sh  # one
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q --bin wingc
WINGC=$PWD/target/release/wingc
FLAGS=(-std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion -O2)
ARM=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for lvl in ${LEVELS:-d4 d8}; do
  case $lvl in
    d4) d=0.0025 ;;
    d8) d=0.00125 ;;
    *) echo "unknown level $lvl (d4 or d8)" >&2; exit 2 ;;
  esac
  out=$work/$lvl
  mkdir -p "$out"
  sed "s/^param d = 0.01 \[m\]/param d = $d [m]/" models/triangular.wing > "$out/model.wing"
  grep -q "^param d = $d \[m\]" "$out/model.wing" || { echo "the spacing line was not found" >&2; exit 1; }
  /usr/bin/time -f "emit $lvl: %e s, %M kB" "$WINGC" compile "$out/model.wing" --c "$out/triangular.h"
  defs=(-DWING_MODEL=triangular '-DWING_HEADER="triangular.h"' -DWING_HASH=TRIANGULAR_MODEL_HASH
        -DWING_DATA=1 -DWING_DATA_LEN=TRIANGULAR_DATA_FILE_LEN)
  for m in N_MASSES N_JOINTS N_STENCIL N_INPUTS; do defs+=("-DWING_$m=TRIANGULAR_$m"); done
  /usr/bin/time -f "gcc -O2 check.c $lvl: %e s, %M kB" \
    gcc "${FLAGS[@]}" -I "$out" "${defs[@]}" tests/c/check.c -o "$out/check" -lm
  if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    /usr/bin/time -f "arm-none-eabi-gcc -O2 -c check.c $lvl: %e s" \
      arm-none-eabi-gcc "${FLAGS[@]}" "${ARM[@]}" -I "$out" "${defs[@]}" -c tests/c/check.c -o "$out/check_arm.o"
  fi
  /usr/bin/time -f "run $lvl (read and check the data file, print every table and value): %e s, %M kB" \
    "$out/check" "$out/triangular.h.data" > "$out/printed.txt"
  echo "$(wc -l < "$out/printed.txt") lines printed"
done

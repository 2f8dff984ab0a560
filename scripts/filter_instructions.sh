#!/usr/bin/env bash
# Instructions per IMU epoch of the navigation phase (strapdown, covariance
# propagation, LDV/NHC updates at 100 Hz, feedback) under callgrind, on the
# short simulated drive of `filter_throughput`; prints the inclusive profile.
# Usage: bash scripts/filter_instructions.sh [TOP_LINES] [MODEL]  (MODEL: realistic
# (default), paper or traditional, as `ldvnav calibrate --model`)
set -euo pipefail
cd "$(dirname "$0")/.."
top=${1:-30}
model=${2:-realistic}
command -v valgrind >/dev/null || { echo "valgrind not installed (apt-get install valgrind)" >&2; exit 1; }
cargo build --release -q -p nav-core --example filter_throughput
bin=target/release/examples/filter_throughput
out=$(mktemp /tmp/callgrind.XXXXXX)
epochs=$("$bin" 1 short "$model" | sed -n 's/.*filter: \([0-9]*\) epochs.*/\1/p')
valgrind -q --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect='*navigate_epoch*' --toggle-collect='*Navigator*push_ldv*' \
    "$bin" 1 short "$model" >/dev/null
total=$(callgrind_annotate "$out" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
echo "$model model: navigation epochs: $epochs; instructions: $total; per epoch: $((total / epochs))"
callgrind_annotate --inclusive=yes "$out" | grep -E '^ *[0-9,]+ \(' | sed -n "2,${top}p" |
    awk -v n="$epochs" '{x=$1; gsub(",", "", x); $1=sprintf("%8.0f/epoch", x / n); print}' | cut -c1-160
rm -f "$out"

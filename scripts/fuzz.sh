#!/usr/bin/env bash
# libFuzzer runs of every target in fuzz/ (bodies: test-support/fuzz-harness).
#   scripts/fuzz.sh [SECONDS_PER_TARGET [RUNS_PER_TARGET]]   default: 10 s each
# Seeds from fuzz/corpus/<target> (read only: new inputs go to a scratch
# directory); a crash stops the script with the input in fuzz/artifacts/,
# which becomes a regression input in fuzz/regressions/<target>/.
# Stable toolchain, no sanitizer (the code is safe Rust: a fault is a panic
# or an overflow, caught with debug assertions on, `-a`).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs=${1:-10}
runs=${2:-0}
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "installing cargo-fuzz (crates.io) ..."
  cargo install cargo-fuzz --locked --version 0.13.2
fi
targets=$(sed -n 's/^name = "\([a-z_]*\)"$/\1/p' Cargo.toml | grep -v ldvnav-fuzz)
cargo fuzz build --sanitizer none -O -a
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for t in $targets; do
  mkdir -p "$scratch/$t"
  args=(-max_total_time="$secs" -print_final_stats=1)
  if [ "$runs" -gt 0 ]; then args=(-runs="$runs" -print_final_stats=1); fi
  cargo fuzz run --sanitizer none -O -a "$t" "$scratch/$t" "corpus/$t" -- "${args[@]}" \
    > "$scratch/$t.log" 2>&1 || { tail -40 "$scratch/$t.log"; echo "FUZZ CRASH in $t (input in fuzz/artifacts/$t)"; exit 1; }
  n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$scratch/$t.log")
  s=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$scratch/$t.log")
  cov=$(grep -o 'cov: [0-9]*' "$scratch/$t.log" | tail -1)
  echo "fuzz $t: $n executions in ${s:-?} s, $cov, corpus $(ls "$scratch/$t" | wc -l) new inputs, no crash"
done

#!/usr/bin/env bash
# CPU used by fusiond, deadreckond and loggerd waiting for data (no drivers
# running) over N seconds (default 60), from /proc/PID/stat utime+stime.
# Needs the binaries: cargo build --release --workspace --bins (or pass the dir).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"; bin="${2:-target/release}"
tmp=$(mktemp -d); trap 'kill $pids 2>/dev/null || true; rm -rf "$tmp"' EXIT
printf '[site]\nlat_deg = 28.2\nlon_deg = 112.9\nh_m = 50.0\n' > "$tmp/f.toml"
export LDVNAV_IPC_PREFIX="idle$$_"
"$bin/fusiond" --config "$tmp/f.toml" >/dev/null 2>&1 & f=$!
"$bin/deadreckond" >/dev/null 2>&1 & d=$!
"$bin/loggerd" --dir "$tmp/log" >/dev/null 2>&1 & l=$!
pids="$f $d $l"
sleep 2
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
declare -A t0; for p in $pids; do t0[$p]=$(ticks "$p"); done
sleep "$secs"
hz=$(getconf CLK_TCK)
for p in $pids; do
  n=$(tr -d '\0' < "/proc/$p/comm")
  dt=$(( $(ticks "$p") - ${t0[$p]} ))
  awk -v n="$n" -v dt="$dt" -v hz="$hz" -v s="$secs" 'BEGIN { printf "%-12s %4d ticks in %d s = %.3f %% of one core\n", n, dt, s, 100 * dt / hz / s }'
done

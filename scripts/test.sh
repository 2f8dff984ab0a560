#!/usr/bin/env bash
# The README's test command: every test of the workspace, optimised build
# with debug assertions (profile `ci`), so the 40-minute simulated drives
# run in seconds. Ends with one total line: "tests: N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cargo test --workspace --profile ci --no-fail-fast "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
passed=$(awk '/^test result:/ { for (i = 1; i < NF; i++) if ($(i+1) ~ /^passed/) s += $i } END { print s + 0 }' "$log")
failed=$(awk '/^test result:/ { for (i = 1; i < NF; i++) if ($(i+1) ~ /^failed/) s += $i } END { print s + 0 }' "$log")
echo "tests: ${passed:-0} passed, ${failed:-0} failed"
if [ "$rc" -ne 0 ]; then echo "cargo test failed (exit $rc)"; fi
exit "$rc"

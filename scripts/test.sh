#!/usr/bin/env bash
# The README's test command: every test of the workspace, optimised build
# with debug assertions (profile `ci`), so the 40-minute simulated drives
# run in seconds; then the docs' label check (scripts/check_labels.py). Ends
# with one total line: "tests: N passed, N failed". Makes the Python client's
# venv first (target/pyvenv: PyPI iceoryx2 0.10 and websockets, from
# clients/python/requirements.txt) if it is missing.
set -uo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The Python client's venv (clients/python: the PyPI iceoryx2 bindings, and
# websockets for the Foxglove bridge's test), made once in target/pyvenv;
# the tests that need it say SKIPPED loudly without it.
py=target/pyvenv/bin/python
if ! "$py" -c "import iceoryx2, websockets, cantools" >/dev/null 2>&1; then
  { python3 -m venv target/pyvenv && "$py" -m pip install -q -r clients/python/requirements.txt; } >/dev/null 2>&1 ||
    echo "!! the Python venv (iceoryx2, websockets, cantools from PyPI) could not be made: its tests will say SKIPPED"
fi
cargo test --workspace --profile ci --no-fail-fast "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
passed=$(awk '/^test result:/ { for (i = 1; i < NF; i++) if ($(i+1) ~ /^passed/) s += $i } END { print s + 0 }' "$log")
failed=$(awk '/^test result:/ { for (i = 1; i < NF; i++) if ($(i+1) ~ /^failed/) s += $i } END { print s + 0 }' "$log")
# Every equation label the code cites is defined in docs/ (and the index in docs/README.md is current).
if ! python3 scripts/check_labels.py; then
  failed=$(( ${failed:-0} + 1 )); [ "$rc" -ne 0 ] || rc=1
else
  passed=$(( ${passed:-0} + 1 ))
fi
echo "tests: ${passed:-0} passed, ${failed:-0} failed"
if [ "$rc" -ne 0 ]; then echo "cargo test or the label check failed (exit $rc)"; fi
exit "$rc"

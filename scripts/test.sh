#!/usr/bin/env bash
# The README's test command: every test of the workspace, optimised build
# with debug assertions (profile `ci`), so the 40-minute simulated drives
# run in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --profile ci "$@"

#!/usr/bin/env bash
# The main job (README): build the six binaries in one cargo invocation, so
# every crate compiles once with one feature set, then run the demo with
# them (it finds the process binaries next to ldvnav). Arguments go to
# `ldvnav demo` (--out, --seed, --speed).
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
cargo build --release --workspace --bins
echo "built in $(( $(date +%s) - t0 )) s"
exec "${CARGO_TARGET_DIR:-target}/release/ldvnav" demo "$@"

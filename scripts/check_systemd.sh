#!/usr/bin/env bash
# `systemd-analyze verify` on the units of deploy/systemd, with ExecStart
# pointed at this build's binaries (verify checks that they exist). Needs the
# binaries built (target/ci). Without systemd-analyze: a loud SKIPPED line.
set -euo pipefail
cd "$(dirname "$0")/.."
bin_dir="${1:-target/ci}"
if ! command -v systemd-analyze >/dev/null; then
    echo "!! SKIPPED systemd unit check: systemd-analyze not installed" >&2
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for u in deploy/systemd/*.service deploy/systemd/*.target; do
    sed "s|/usr/local/bin/|$PWD/$bin_dir/|" "$u" > "$tmp/$(basename "$u")"
done
out=$(cd "$tmp" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no ./*.service ./*.target 2>&1 || true)
# Harmless on a build machine: the ldvnav user and /etc/ldvnav do not exist here.
bad=$(printf '%s\n' "$out" | grep -v -e "^$" -e "EnvironmentFile" -e "ldvnav.env" || true)
if [ -n "$bad" ]; then
    printf '%s\n' "$out"
    echo "systemd unit check FAILED" >&2
    exit 1
fi
echo "systemd units verified ($(ls deploy/systemd/*.service | wc -l) services, 1 target)${out:+; ignored: $(printf '%s' "$out" | tr '\n' ' ')}"

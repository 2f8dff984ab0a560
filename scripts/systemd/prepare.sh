#!/usr/bin/env bash
# Fetch what the systemd tier needs (scripts/systemd/run.sh): systemd-nspawn
# and mmdebstrap on the host (Debian packages), and a minimal Debian root with
# systemd as its init, built once by mmdebstrap into a cached tarball. The
# root is the host's own Debian release, so the binaries of this build run in
# it unchanged (same glibc).
# Exit 0 = ready, 2 = cannot be had here (the caller prints SKIPPED).
set -uo pipefail
cache=${LDVNAV_SD_CACHE:-$(cd "$(dirname "$0")/../.." && pwd)/target/systemd-cache}
mkdir -p "$cache" || exit 2
need() { command -v systemd-nspawn >/dev/null && command -v mmdebstrap >/dev/null && command -v nsenter >/dev/null; }
if ! need; then
  apt-get install -y -q systemd-container mmdebstrap >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null 2>&1; apt-get install -y -q systemd-container mmdebstrap >/dev/null 2>&1; } ||
    { echo "cannot install systemd-container and mmdebstrap" >&2; exit 2; }
fi
[ -f "$cache/root.tar" ] && exit 0
suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
[ -n "$suite" ] || { echo "no VERSION_CODENAME in /etc/os-release" >&2; exit 2; }
# minbase + systemd as PID 1; procps for ps; dbus so the boot is a normal one.
if ! mmdebstrap --quiet --format=tar --variant=minbase --include=systemd,systemd-sysv,dbus,procps \
    "$suite" "$cache/root.tar.part" >"$cache/mmdebstrap.log" 2>&1; then
  tail -5 "$cache/mmdebstrap.log" >&2
  echo "mmdebstrap failed" >&2
  exit 2
fi
mv "$cache/root.tar.part" "$cache/root.tar"
echo "systemd root ready in $cache/root.tar ($suite)"

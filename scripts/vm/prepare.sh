#!/usr/bin/env bash
# Fetch what the SocketCAN VM tests need into a cache, installing nothing on
# the host: Debian's generic kernel (it has CAN; the -cloud one does not),
# busybox-static, and qemu-system-x86 with its libraries, all with
# `apt-get download` + `dpkg-deb -x`. Extracts the uncompressed vmlinux.
# Exit 0 = ready, 2 = cannot be had here (the caller prints SKIPPED).
set -uo pipefail
cache=${LDVNAV_VM_CACHE:-$(cd "$(dirname "$0")/../.." && pwd)/target/vm-cache}
mkdir -p "$cache/debs" && cd "$cache/debs" || exit 2
[ -f "$cache/ready" ] && exit 0
pkgs="linux-image-amd64 busybox-static can-utils qemu-system-x86 qemu-system-common qemu-system-data seabios
      libcapstone4 libfdt1 libpmem1 librdmacm1 libibverbs1 libslirp0 libvdeplug2 libndctl6 libdaxctl1
      libnl-3-200 libnl-route-3-200"
if ! apt-get download -q $pkgs >/dev/null 2>&1; then
  apt-get update -qq >/dev/null 2>&1 || true
  apt-get download -q $pkgs >/dev/null 2>&1 || { echo "apt-get download failed" >&2; exit 2; }
fi
# The meta-package names the real kernel package.
kpkg=$(dpkg-deb -f linux-image-amd64_*.deb Depends | tr ',' '\n' | grep -o 'linux-image-[0-9][^ ]*' | head -1)
[ -n "$kpkg" ] && { ls ${kpkg}_*.deb >/dev/null 2>&1 || apt-get download -q "$kpkg" >/dev/null 2>&1; } || { echo "no kernel package" >&2; exit 2; }
rm -rf "$cache/root" && mkdir -p "$cache/root"
for d in *.deb; do dpkg-deb -x "$d" "$cache/root" || exit 2; done
vmlinuz=$(ls "$cache"/root/boot/vmlinuz-* | head -1)
python3 - "$vmlinuz" "$cache/vmlinux" <<'PY' || exit 2
import lzma, sys
d = open(sys.argv[1], "rb").read()
i = d.find(b"\xfd7zXZ\x00")
open(sys.argv[2], "wb").write(lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(d[i:]))
PY
touch "$cache/ready"
echo "VM cache ready in $cache"

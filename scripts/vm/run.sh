#!/usr/bin/env bash
# Run a (test) binary inside a QEMU VM booted with Debian's generic kernel,
# with can-dev, can, can-raw and vcan loaded and vcan0 up. Usable as a cargo
# runner: CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER=scripts/vm/run.sh.
# Prints the guest's output and exits with the binary's exit code.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache=${LDVNAV_VM_CACHE:-$here/../../target/vm-cache}
[ -f "$cache/ready" ] || { echo "VM cache missing: run scripts/vm/prepare.sh" >&2; exit 1; }
bin=$1; shift
root=$cache/root
kver=$(ls "$root/lib/modules" | head -1)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
ird=$work/initrd
mkdir -p "$ird"/{bin,proc,sys,dev,tmp,t,lib/modules,dev/shm}
cp "$root/bin/busybox" "$ird/bin/"
m=$root/lib/modules/$kver/kernel
cp "$m/drivers/net/can/dev/can-dev.ko" "$m/net/can/can.ko" "$m/net/can/can-raw.ko" "$m/drivers/net/can/vcan.ko" "$ird/lib/modules/"
cp "$bin" "$ird/t/bin"
# Shared libraries of a binary, at the paths the loader expects.
libs() { ldd "$1" | grep -o '/[^ ]*' | while read -r lib; do mkdir -p "$ird$(dirname "$lib")"; cp -L "$lib" "$ird$lib"; done; }
libs "$bin"
# can-utils for tests that play logs onto the bus.
for u in canplayer cangen candump cansend; do cp "$root/usr/bin/$u" "$ird/bin/" && libs "$root/usr/bin/$u"; done
# Extra binaries a test starts (e.g. the driver), at the same absolute paths.
for x in ${LDVNAV_VM_EXTRA:-}; do mkdir -p "$ird$(dirname "$x")"; cp "$x" "$ird$x"; libs "$x"; done
args=""
for a in "$@"; do args="$args $(printf '%q' "$a")"; done
cat > "$ird/init" <<INIT
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev 2>/dev/null
mkdir -p /dev/shm; mount -t tmpfs shm /dev/shm
# /tmp stays the initramfs's own (writable): a tmpfs over it would hide binaries copied under /tmp.
for m in can-dev can can-raw vcan; do insmod /lib/modules/\$m.ko || echo "insmod \$m failed"; done
ip link add dev vcan0 type vcan && ip link set vcan0 up
cd /t
LDVNAV_REQUIRE_VCAN=1 RUST_BACKTRACE=1 ./bin$args
echo "VM-EXIT-CODE: \$?"
poweroff -f
INIT
chmod +x "$ird/init"
(cd "$ird" && find . | ./bin/busybox cpio -o -H newc 2>/dev/null | gzip -1 > "$work/initrd.gz")
accel="-accel tcg"
# The /dev/kvm of some hosts is a paravirtual variant that cannot boot a stock
# kernel: use KVM only with a real kvm_intel/kvm_amd module.
if [ -w /dev/kvm ] && grep -qE '^kvm_(intel|amd) ' /proc/modules 2>/dev/null; then accel="-accel kvm"; fi
export QEMU_MODULE_DIR=$root/usr/lib/x86_64-linux-gnu/qemu
export LD_LIBRARY_PATH=$(find "$root" -name '*.so*' -printf '%h\n' | sort -u | tr '\n' ':')
out=$work/console.txt
timeout 600 "$root/usr/bin/qemu-system-x86_64" -machine pc $accel -cpu qemu64,+rdrand -m 512 -smp 1 \
  -nographic -no-reboot -nic none -L "$root/usr/share/qemu" -L "$root/usr/share/seabios" \
  -kernel "$cache/vmlinux" -initrd "$work/initrd.gz" -append "console=ttyS0 panic=-1 quiet" </dev/null | tee "$out" | grep -v '^\[ *[0-9.]*\]' || true
code=$(grep -ao 'VM-EXIT-CODE: [0-9]*' "$out" | tail -1 | awk '{print $2}')
[ -n "$code" ] || { echo "VM run did not report an exit code" >&2; exit 1; }
exit "$code"

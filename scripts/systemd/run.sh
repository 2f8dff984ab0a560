#!/usr/bin/env bash
# The systemd tier: the deployed units under a real systemd as PID 1, in a
# systemd-nspawn container booted from the Debian root of prepare.sh. Installs
# the binaries, units, sysusers.d, tmpfiles.d and configurations as
# docs/install.md says, replays a simulated drive through the drivers, and
# asserts: start order and READY, user and hardening, a client app unit
# receiving navigation, kill -9 of each process (only it restarts; fusiond
# resumes from the saved calibration), the watchdog on a stopped fusiond, a
# clean stop that saves the calibration, journald priorities, the private
# /dev/shm. Usage: run.sh [BIN_DIR] (default target/ci; needs the workspace
# binaries and the ldvnav-client monitor example built there).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$repo/target/ci}
cache=${LDVNAV_SD_CACHE:-$repo/target/systemd-cache}
speed=${LDVNAV_SD_SPEED:-8}
[ -f "$cache/root.tar" ] || { echo "systemd root missing: run scripts/systemd/prepare.sh" >&2; exit 1; }
for b in imu-can-driver ldv-serial-driver can-speed-driver fusiond deadreckond loggerd ldvnav-foxglove ldvnav-log-export ldvnav examples/monitor; do
  [ -x "$bin/$b" ] || { echo "missing $bin/$b" >&2; exit 1; }
done
work=$(mktemp -d /tmp/ldvnav-systemd.XXXXXX)
R=$work/root
nsp=""
leader=""
c() { nsenter -t "$leader" -a "$@"; }
cleanup() {
  if [ -n "$nsp" ] && kill -0 "$nsp" 2>/dev/null; then
    c systemctl poweroff >/dev/null 2>&1 || true
    for _ in $(seq 50); do kill -0 "$nsp" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$nsp" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "SYSTEMD TIER FAILED: $*" >&2
  if [ -n "$leader" ]; then
    c systemctl --no-pager status 'ldvnav*' >&2 || true
    c journalctl --no-pager -n 80 >&2 || true
  fi
  exit 1
}
ok() { echo "ok: $*"; }
now() { date +%s.%N; }
since() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$(now)"; }

# --- the recording the drivers replay (a drive with stops to align again at)
"$bin/ldvnav" simulate --drive stops --seed 7 --out "$work/rec" >/dev/null
mkdir -p "$R"
tar -xf "$cache/root.tar" -C "$R"
install -d -m 0755 "$R/var/lib/ldvnav-replay"
"$bin/ldvnav" encode-imu --imu "$work/rec/imu.csv" --out "$R/var/lib/ldvnav-replay/imu.log" >/dev/null
"$bin/ldvnav" encode-ldv --ldv "$work/rec/ldv.csv" --out "$R/var/lib/ldvnav-replay/ldv.cap" >/dev/null
chmod 0644 "$R"/var/lib/ldvnav-replay/*

# --- install as docs/install.md says (its paths, inside the container's root)
install -m 0755 "$bin"/{imu-can-driver,ldv-serial-driver,can-speed-driver,fusiond,deadreckond,loggerd,ldvnav-foxglove,ldvnav-log-export} "$R/usr/local/bin/"
install -m 0644 "$repo"/deploy/systemd/*.service "$repo/deploy/systemd/ldvnav.target" "$R/etc/systemd/system/"
install -D -m 0644 "$repo/deploy/systemd/ldvnav-sysusers.conf" "$R/etc/sysusers.d/ldvnav.conf"
install -D -m 0644 "$repo/deploy/systemd/ldvnav-tmpfiles.conf" "$R/etc/tmpfiles.d/ldvnav.conf"
install -d -m 0755 "$R/etc/ldvnav"
install -m 0644 "$repo"/deploy/config/{ldvnav.env,fusiond.toml,imu-can.toml,ldv-serial.toml} "$R/etc/ldvnav/"
# What an engineer edits for this vehicle: the alignment's duration (the
# recording stands 60 s) and a short save period, so kills come after a save.
sed -i -e 's/^static_s = 900.0/static_s = 30.0/' -e 's/^save_period_s = 60.0/save_period_s = 5.0/' "$R/etc/ldvnav/fusiond.toml"
grep -q '^static_s = 30.0' "$R/etc/ldvnav/fusiond.toml" && grep -q '^save_period_s = 5.0' "$R/etc/ldvnav/fusiond.toml" ||
  fail "could not edit the installed fusiond.toml"
# A client app as docs/install.md describes one: user ldvnav, the services'
# /dev/shm, their iceoryx2 root.
install -m 0755 "$bin/examples/monitor" "$R/usr/local/bin/ldvnav-monitor"
cat > "$R/etc/systemd/system/ldvnav-monitor.service" <<'UNIT'
[Unit]
Description=client app: the ldvnav-client monitor example
After=ldvnav-fusiond.service

[Service]
Type=exec
ExecStart=/usr/local/bin/ldvnav-monitor 6
User=ldvnav
Group=ldvnav
EnvironmentFile=/etc/ldvnav/ldvnav.env
BindPaths=/run/ldvnav-shm:/dev/shm
PrivateTmp=yes
NoNewPrivileges=yes
UNIT

# --- boot
(cd "$work" && exec systemd-nspawn -q -D "$R" --boot --register=no --keep-unit --private-network \
   --console=pipe --machine=ldvnav-ci </dev/null >"$work/console.log" 2>&1) &
nsp=$!
for _ in $(seq 100); do
  leader=$(pgrep -P "$nsp" 2>/dev/null | head -1 || true)
  [ -n "$leader" ] && [ "$(cat /proc/"$leader"/comm 2>/dev/null)" = systemd ] && break
  leader=""; sleep 0.1
done
[ -n "$leader" ] || { cat "$work/console.log" >&2; fail "the container's systemd did not start"; }
t_boot=$(now)
state=""
for _ in $(seq 150); do # until PID 1 answers on its private socket
  state=$(c systemctl is-system-running --wait 2>/dev/null || true)
  [ -n "$state" ] && break; sleep 0.2
done
case $state in running|degraded) ;; *) fail "system state $state";; esac
ok "systemd $(c systemctl --version | head -1 | awk '{print $2}') is PID 1 in the container ($state after $(since "$t_boot") s)"

# --- docs/install.md's commands, then the replay drop-ins (test only)
c systemd-sysusers
c systemd-tmpfiles --create
c id ldvnav >/dev/null || fail "systemd-sysusers made no ldvnav user"
origin=$(python3 -c 'import time; print(time.clock_gettime_ns(time.CLOCK_MONOTONIC) + 4_000_000_000)')
dropin() { # unit, ExecStart line
  install -d "$R/etc/systemd/system/$1.service.d"
  printf '[Service]\nExecStart=\nExecStart=%s\n' "$2" > "$R/etc/systemd/system/$1.service.d/replay.conf"
}
dropin ldvnav-imu-can "/usr/local/bin/imu-can-driver run --config /etc/ldvnav/imu-can.toml --replay /var/lib/ldvnav-replay/imu.log --speed $speed --replay-origin-ns $origin"
dropin ldvnav-ldv-serial "/usr/local/bin/ldv-serial-driver run --config /etc/ldvnav/ldv-serial.toml --replay /var/lib/ldvnav-replay/ldv.cap --speed $speed --replay-origin-ns $origin"
c systemctl daemon-reload
t0=$(now)
c systemctl enable --now ldvnav.target 2>/dev/null

UNITS="loggerd imu-can ldv-serial fusiond deadreckond"
declare -A BIN=([loggerd]=loggerd [imu-can]=imu-can-driver [ldv-serial]=ldv-serial-driver [fusiond]=fusiond [deadreckond]=deadreckond)
prop() { c systemctl show -P "$2" "ldvnav-$1.service"; }
all_active() { local u; for u in $UNITS; do [ "$(prop "$u" ActiveState)" = active ] || return 1; done; }
for _ in $(seq 300); do all_active && break; sleep 0.1; done
all_active || fail "not every unit active 30 s after systemctl start ldvnav.target"
ok "systemctl start ldvnav.target: all 5 units active after $(since "$t0") s"

# --- 1. order, READY, user, hardening
# A Type=notify unit is active only once its process sent READY=1.
for u in $UNITS; do
  [ "$(prop "$u" Type)" = notify ] || fail "$u is not Type=notify"
  [ "$(prop "$u" NotifyAccess)" = main ] || fail "$u: NotifyAccess is $(prop "$u" NotifyAccess)"
done
first_ready() { prop "$1" ActiveEnterTimestampMonotonic; }
started() { prop "$1" ExecMainStartTimestampMonotonic; }
before() { # a must be READY before b started
  [ "$(first_ready "$1")" -le "$(started "$2")" ] || fail "$2 started before $1 was READY"
}
before loggerd imu-can; before loggerd ldv-serial
before imu-can fusiond; before ldv-serial fusiond; before fusiond deadreckond
ok "READY: each unit Type=notify (NotifyAccess=main) and active"
ok "start order: loggerd READY < drivers started, drivers READY < fusiond started < deadreckond started"
uid=$(c id -u ldvnav)
c touch /root/.ldvnav-probe
shm_id=$(c stat -c %d:%i /run/ldvnav-shm)
for u in $UNITS; do
  pid=$(prop "$u" MainPID)
  st=$(c cat "/proc/$pid/status")
  echo "$st" | grep -Eq "^Uid:\s+$uid\s+$uid\s+$uid\s+$uid$" || fail "$u (pid $pid) does not run as ldvnav"
  echo "$st" | grep -Eq '^NoNewPrivs:\s+1$' || fail "$u: NoNewPrivs not set"
  for cap in CapPrm CapEff CapBnd CapAmb; do
    echo "$st" | grep -Eq "^$cap:\s+0+$" || fail "$u: $cap not empty"
  done
  echo "$st" | grep -Eq '^Seccomp:\s+2$' || fail "$u: no seccomp filter (SystemCallArchitectures, MemoryDenyWriteExecute)"
  [ "$(c readlink "/proc/$pid/ns/mnt")" != "$(c readlink /proc/1/ns/mnt)" ] || fail "$u shares PID 1's mount namespace"
  [ "$(c stat -L -c %d:%i "/proc/$pid/root/dev/shm")" = "$shm_id" ] || fail "$u: /dev/shm is not /run/ldvnav-shm"
  [ "$(c stat -L -c %d:%i "/proc/$pid/root/tmp")" != "$(c stat -c %d:%i /tmp)" ] || fail "$u: /tmp is not private"
  if c nsenter -t "$pid" -m touch /usr/local/bin/.probe 2>/dev/null; then fail "$u: /usr is writable (ProtectSystem=strict)"; fi
  if c nsenter -t "$pid" -m test -e /root/.ldvnav-probe; then fail "$u: /root visible (ProtectHome)"; fi
done
ok "every process runs as ldvnav (uid $uid): no capabilities, NoNewPrivs, seccomp, own mount namespace, private /tmp, no /root, /dev/shm = /run/ldvnav-shm, read-only /usr"
for u in $UNITS; do printf '   %-12s %s\n' "$u" "$(c systemd-analyze security --no-pager "ldvnav-$u.service" 2>/dev/null | tail -1)"; done

# --- 2. a client app unit receives navigation
wait_phase3() { # timeout s
  for _ in $(seq $(($1 * 10))); do
    case $(prop fusiond StatusText) in "phase 3 "*) return 0;; esac; sleep 0.1
  done
  return 1
}
wait_phase3 30 || fail "fusiond not navigating 30 s after the start ($(prop fusiond StatusText))"
c systemctl start ldvnav-monitor.service
for _ in $(seq 200); do [ "$(c systemctl show -P ActiveState ldvnav-monitor.service)" = active ] || break; sleep 0.1; done
[ "$(c systemctl show -P ExecMainStatus ldvnav-monitor.service)" = 0 ] || fail "the client app failed"
c journalctl --no-pager -u ldvnav-monitor.service -o cat > "$work/monitor.txt"
python3 - "$work/monitor.txt" <<'PY' || fail "the client app did not receive navigation (its output above)"
import re, sys
t = open(sys.argv[1]).read()
nav = [float(m) for m in re.findall(r"nav phase 3 lat ([0-9.]+)", t)]
imu = [int(m) for m in re.findall(r"imu +([0-9]+) Hz", t)]
print(f"   client: {len(nav)} navigation lines, lat {min(nav, default=0):.5f}..{max(nav, default=0):.5f} deg, IMU {max(imu, default=0)} Hz")
if len(nav) < 3 or any(abs(v - 28.2) > 0.05 for v in nav) or max(imu, default=0) < 200:
    print(t)
    sys.exit(1)
PY
ok "a client app unit (User=ldvnav, BindPaths=/run/ldvnav-shm:/dev/shm) subscribes and receives navigation"

# --- 3. kill -9 each process in turn: only it restarts
[ -s "$R/var/lib/ldvnav/calibration.json" ] || sleep 6
[ -s "$R/var/lib/ldvnav/calibration.json" ] || fail "fusiond saved no calibration while navigating"
wait_restarted() { # unit old_pid timeout_s
  for _ in $(seq $(($3 * 10))); do
    local p; p=$(prop "$1" MainPID)
    [ "$p" != 0 ] && [ "$p" != "$2" ] && [ "$(prop "$1" ActiveState)" = active ] && return 0
    sleep 0.1
  done
  return 1
}
declare -A PID NR
snapshot() { local u; for u in $UNITS; do PID[$u]=$(prop "$u" MainPID); NR[$u]=$(prop "$u" NRestarts); done; }
others_untouched() { # the unit that was hit
  local u
  for u in $UNITS; do
    [ "$u" = "$1" ] && continue
    [ "$(prop "$u" MainPID)" = "${PID[$u]}" ] || fail "$u restarted when $1 was hit"
    [ "$(prop "$u" NRestarts)" = "${NR[$u]}" ] || fail "$u's restart count moved when $1 was hit"
  done
}
# --- 3a. the Foxglove bridge: started on demand, serves both protocol names, kill -9 costs nothing
c systemctl start ldvnav-foxglove.service
for _ in $(seq 100); do [ "$(prop foxglove ActiveState)" = active ] && break; sleep 0.1; done
[ "$(prop foxglove ActiveState)" = active ] || fail "ldvnav-foxglove not active (READY) 10 s after systemctl start"
fpid=$(prop foxglove MainPID)
c grep -Eq "^Uid:\s+$uid\s" "/proc/$fpid/status" || fail "ldvnav-foxglove does not run as ldvnav"
c grep -Eq '^CapEff:\s+0+$' "/proc/$fpid/status" || fail "ldvnav-foxglove has capabilities"
# A WebSocket upgrade offering the protocol's original name, from inside the container.
handshake() {
  c timeout 5 bash -c 'exec 3<>/dev/tcp/127.0.0.1/8765 || exit 1
    printf "GET / HTTP/1.1\r\nHost: localhost\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n" >&3
    head -c 2000 <&3 | tr -d "\\000"' 2>/dev/null || true
}
for _ in $(seq 50); do hs=$(handshake); [[ $hs == *"101 Switching Protocols"* ]] && break; sleep 0.1; done
[[ $hs == *"101 Switching Protocols"* ]] || fail "the bridge did not upgrade a WebSocket on 127.0.0.1:8765: ${hs:0:200}"
printf '%s' "$hs" | grep -qi '^sec-websocket-protocol: foxglove.websocket.v1' || fail "the bridge answered another protocol name"
printf '%s' "$hs" | grep -q '"op":"serverInfo"' || fail "no serverInfo from the bridge"
ok "ldvnav-foxglove (User=ldvnav, no capabilities) READY and serving ws://127.0.0.1:8765: 101, foxglove.websocket.v1, serverInfo"
snapshot
c kill -9 "$fpid"
t=$(now)
for _ in $(seq 150); do p=$(prop foxglove MainPID); [ "$p" != 0 ] && [ "$p" != "$fpid" ] && [ "$(prop foxglove ActiveState)" = active ] && break; sleep 0.1; done
[ "$(prop foxglove MainPID)" != "$fpid" ] && [ "$(prop foxglove ActiveState)" = active ] || fail "ldvnav-foxglove not restarted after kill -9"
dt=$(since "$t")
sleep 1
others_untouched foxglove
for _ in $(seq 50); do hs=$(handshake); [[ $hs == *"101 Switching Protocols"* ]] && break; sleep 0.1; done
[[ $hs == *"101 Switching Protocols"* ]] || fail "the restarted bridge does not serve"
ok "kill -9 ldvnav-foxglove: restarted in $dt s and serving again, no other unit restarted"

for v in loggerd imu-can ldv-serial deadreckond fusiond; do
  snapshot
  t=$(now)
  c kill -9 "${PID[$v]}"
  wait_restarted "$v" "${PID[$v]}" 15 || fail "$v not restarted 15 s after kill -9"
  dt=$(since "$t")
  [ "$(prop "$v" NRestarts)" = $((NR[$v] + 1)) ] || fail "$v: NRestarts did not count the restart"
  sleep 1
  others_untouched "$v"
  ok "kill -9 $v: restarted by systemd in $dt s (READY again), no other unit restarted"
done
newpid=$(prop fusiond MainPID)
for _ in $(seq 50); do c journalctl --no-pager -u ldvnav-fusiond.service "_PID=$newpid" -o cat | grep -q "calibration loaded from /var/lib/ldvnav/calibration.json as the prior" && break; sleep 0.1; done
c journalctl --no-pager -u ldvnav-fusiond.service "_PID=$newpid" -o cat | grep -q "calibration loaded from /var/lib/ldvnav/calibration.json as the prior" ||
  fail "the restarted fusiond did not load the saved calibration"
ok "the restarted fusiond resumed from the saved calibration"

# --- 4. a hung fusiond is killed by the watchdog
snapshot
wd=$(prop fusiond WatchdogUSec | sed 's/s$//')
[[ $wd =~ ^[0-9]+$ ]] || fail "WatchdogUSec of fusiond is not whole seconds: $wd"
t=$(now)
c kill -STOP "${PID[fusiond]}"
wait_restarted fusiond "${PID[fusiond]}" 30 || fail "a stopped fusiond was not restarted within 30 s"
dt=$(since "$t")
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= float(sys.argv[2]) + 5 else 1)" "$dt" "$wd" ||
  fail "watchdog restart took $dt s (WatchdogSec $wd s + 5 s margin)"
c journalctl --no-pager -u ldvnav-fusiond.service -o cat | grep -qi "watchdog timeout" || fail "no watchdog timeout in the journal"
sleep 1
others_untouched fusiond
ok "SIGSTOP fusiond: watchdog timeout, restarted in $dt s (WatchdogSec $wd s), no other unit restarted"

# --- 5. stop cleanly; the calibration is saved
wait_phase3 90 || fail "the restarted fusiond did not navigate again at the next stop ($(prop fusiond StatusText))"
gen() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["generation"])' "$R/var/lib/ldvnav/calibration.json"; }
g0=$(gen)
t=$(now)
c systemctl stop ldvnav.target
for _ in $(seq 300); do
  n=0; for u in $UNITS; do [ "$(prop "$u" ActiveState)" = inactive ] && n=$((n + 1)); done
  [ $n = 5 ] && break; sleep 0.1
done
for u in $UNITS; do
  [ "$(prop "$u" ActiveState)" = inactive ] || fail "$u is $(prop "$u" ActiveState) after the stop"
  [ "$(prop "$u" Result)" = success ] || fail "$u stopped with result $(prop "$u" Result)"
done
[ "$(prop foxglove ActiveState)" = inactive ] && [ "$(prop foxglove Result)" = success ] ||
  fail "ldvnav-foxglove did not stop cleanly with ldvnav.target (PartOf=): $(prop foxglove ActiveState) $(prop foxglove Result)"
g1=$(gen)
[ "$g1" -gt "$g0" ] || fail "no calibration saved at the stop (generation $g0 -> $g1)"
c journalctl --no-pager -u ldvnav-fusiond.service -o json > "$work/fusiond.json"
# tracing-journald writes a message's own fields with the prefix F_.
grep -q '"F_SAVED":"true"' "$work/fusiond.json" || fail "fusiond's stop line does not say saved"
ok "systemctl stop ldvnav.target: all 5 inactive (result success) in $(since "$t") s, calibration saved (generation $g0 -> $g1)"

# --- 6. journald: each process's lines through the native protocol, at their level
for u in $UNITS; do c journalctl --no-pager -u "ldvnav-$u.service" -o json > "$work/$u.json"; done
python3 - "$work" $UNITS <<'PY' || fail "journal priorities"
import json, sys, collections
work, units = sys.argv[1], sys.argv[2:]
bad = False
for u in units:
    n = collections.Counter()
    for line in open(f"{work}/{u}.json"):
        e = json.loads(line)
        if e.get("_PID") == "1":
            continue  # systemd's own lines about the unit
        n[(e.get("_TRANSPORT"), e.get("PRIORITY"))] += 1
    print(f"   {u:12s} " + ", ".join(f"{t} p{p}: {k}" for (t, p), k in sorted(n.items())))
    if n[("journal", "6")] == 0:
        print(f"   {u}: no info line through journald's native protocol"); bad = True
f = [json.loads(l) for l in open(f"{work}/fusiond.json")]
warn = [e for e in f if e.get("PRIORITY") == "4" and e.get("_TRANSPORT") == "journal" and "LDV lost" in e.get("MESSAGE", "")]
if not warn:
    print("   fusiond: the LDV driver's kill gave no warning (priority 4) line"); bad = True
sys.exit(1 if bad else 0)
PY
ok "journald: every process logs info (priority 6) natively; fusiond's 'LDV lost' after the LDV driver's kill is a warning (priority 4)"

# --- 7. the services' /dev/shm is private to ldvnav
c systemctl start ldvnav.target
for _ in $(seq 300); do all_active && break; sleep 0.1; done
all_active || fail "not every unit active after the second start"
segs=$(c find /run/ldvnav-shm -maxdepth 1 -type f | wc -l)
[ "$segs" -gt 0 ] || fail "no shared-memory segments in /run/ldvnav-shm"
[ "$(c stat -c %a:%U /run/ldvnav-shm)" = 700:ldvnav ] || fail "/run/ldvnav-shm is not 0700 ldvnav"
[ "$(c stat -c %a:%U /run/iceoryx2)" = 700:ldvnav ] || fail "/run/iceoryx2 is not 0700 ldvnav"
[ -z "$(c find /dev/shm -maxdepth 1 -name 'iox2_*')" ] || fail "iceoryx2 segments in the system's /dev/shm"
nobody() { c setpriv --reuid=65534 --regid=65534 --clear-groups -- "$@"; }
opened=0
for f in $(c find /run/ldvnav-shm -maxdepth 1 -type f); do
  if nobody dd if="$f" of=/dev/null bs=1 count=1 status=none 2>/dev/null; then opened=$((opened + 1)); fi
done
[ $opened = 0 ] || fail "another user opened $opened of the $segs segments"
if nobody env LDVNAV_IPC_ROOT=/run/iceoryx2 /usr/local/bin/ldvnav-monitor 1 >/dev/null 2>&1; then
  fail "a client app of another user connected"
fi
ok "private /dev/shm: another user opens none of the $segs segments, its client app cannot connect, the system /dev/shm holds none"
c systemctl stop ldvnav.target
echo "systemd tier passed in $(since "$t_boot") s"

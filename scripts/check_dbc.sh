#!/usr/bin/env bash
# Third-party check of the IMU CAN protocol: cantools (PyPI) decodes logs the
# protocol's encoder wrote (`ldvnav encode-imu`, the driver's codec), with only the DBC. Prints SKIPPED loudly when
# cantools cannot be installed.
set -uo pipefail
cd "$(dirname "$0")/.."
venv=${TMPDIR:-/tmp}/ldvnav-cantools
if ! { [ -x "$venv/bin/python" ] || python3 -m venv "$venv"; } || ! "$venv/bin/pip" install -q cantools >/dev/null 2>&1; then
  echo "!! SKIPPED: DBC cross-check (cannot install cantools from PyPI)"; exit 0
fi
set -e
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
python3 - "$work/imu.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("t,gx,gy,gz,ax,ay,az\n")
    for k in range(1, 401):
        t = k * 0.005
        f.write(f"{t:.3f},{1e-3*math.sin(t)},{-2e-4},{0.3*math.cos(t)},{0.5*math.sin(3*t)},{-0.01},{9.79}\n")
PY
exe=target/ci/ldvnav
[ -x "$exe" ] || cargo build -q --profile ci -p ldvnav --bin ldvnav
"$exe" encode-imu --imu "$work/imu.csv" --out "$work/classic.log" >/dev/null
"$exe" encode-imu --imu "$work/imu.csv" --out "$work/fd.log" --fd >/dev/null
"$venv/bin/python" scripts/check_dbc.py docs/protocols/imu-can.dbc "$work/imu.csv" "$work/classic.log"
"$venv/bin/python" scripts/check_dbc.py docs/protocols/imu-can.dbc "$work/imu.csv" "$work/fd.log" --fd

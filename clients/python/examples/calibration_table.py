"""Print fusiond's calibration live (the paper's Table 1 with sigmas) and
count what arrives: `python examples/calibration_table.py [--idle-exit S]
[--summary-json]`, run with the system's `LDVNAV_IPC_PREFIX` (and
`LDVNAV_IPC_BUFFER`). Ends on Ctrl-C, or after S seconds without a message
once some have come; `--summary-json` then prints what was received as one
JSON line (the whole-system test compares it with the log)."""

import argparse
import json
import math
import os
import struct
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import iceoryx2 as iox2  # noqa: E402

import ldvnav  # noqa: E402
from ldvnav.messages import CalibrationMsg, NavStateMsg  # noqa: E402

NAMES = ["phi_x deg", "phi_z deg", "dk", "l_bg_x m", "l_bg_y m", "l_bg_z m", "l_mg_x m", "l_mg_z m"]


def bits(x):
    """The float's IEEE bits, for an exact comparison through JSON."""
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def table(c):
    rows = []
    for k, name in enumerate(NAMES):
        v, s = c.values[k], c.sigma[k]
        if k < 2:
            v, s = math.degrees(v), math.degrees(s)
        flag = "converged" if c.converged_mask & (1 << k) else ""
        rows.append(f"  {name:10} {v:+.6f} +- {s:.6f} {flag}")
    return f"calibration seq {c.seq}: {c.updates} updates, {c.rejected} gated\n" + "\n".join(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--idle-exit", type=float, default=0.0)
    ap.add_argument("--summary-json", action="store_true")
    a = ap.parse_args()
    node = ldvnav.connect("python-calibration-table")
    cal = ldvnav.subscribe(node, CalibrationMsg)
    nav = ldvnav.subscribe(node, NavStateMsg)
    print("ready", flush=True)
    last_cal, last_nav, first_nav, last_msg = None, None, None, None
    try:
        while True:
            node.wait(iox2.Duration.from_millis(10))
            got = False
            for m in nav.drain():
                first_nav = first_nav or m
                last_nav, got = m, True
            for c in cal.drain():
                last_cal, got = c, True
                if not a.summary_json:
                    print(table(c), flush=True)
            now = time.monotonic()
            if got:
                last_msg = now
            if a.idle_exit > 0 and last_msg is not None and now - last_msg > a.idle_exit:
                break
    except (KeyboardInterrupt, iox2.NodeWaitFailure):
        pass
    if a.summary_json:
        out = {
            "nav": {"received": nav.received, "lost": nav.lost, "restarts": nav.restarts,
                    "first_seq": first_nav.seq if first_nav else None,
                    "last": {"seq": last_nav.seq, "lat_bits": bits(last_nav.lat_rad),
                             "lon_bits": bits(last_nav.lon_rad)} if last_nav else None},
            "calibration": {"received": cal.received, "lost": cal.lost,
                            "last": {"seq": last_cal.seq, "values_bits": [bits(x) for x in last_cal.values],
                                     "sigma_bits": [bits(x) for x in last_cal.sigma]}
                            if last_cal else None},
        }
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Cross-check the IMU CAN protocol with a third-party tool: cantools decodes
the candump log that `ldvnav encode-imu` wrote, using only
docs/protocols/imu-can.dbc, and must recover the CSV's increments.

usage: check_dbc.py DBC IMU_CSV CANDUMP_LOG [--fd]"""
import sys

import cantools


def main():
    dbc, csv, log = sys.argv[1:4]
    fd = "--fd" in sys.argv
    db = cantools.database.load_file(dbc)
    rows = [list(map(float, l.split(","))) for l in open(csv) if l[0].isdigit()]
    got = []
    parts = {}
    for line in open(log):
        _, iface, frame = line.split()
        if "##" in frame:
            idt, rest = frame.split("##")
            data = bytes.fromhex(rest[1:])
        else:
            idt, rest = frame.split("#")
            data = bytes.fromhex(rest)
        fid = int(idt, 16)
        msg = db.get_message_by_frame_id(fid)
        d = msg.decode(data)
        if fd:
            got.append(([d["d_theta_x"], d["d_theta_y"], d["d_theta_z"]], [d["d_v_x"], d["d_v_y"], d["d_v_z"]]))
        else:
            parts[msg.name] = (d, data)
            if msg.name == "IMU_F4":
                # Pieces that straddle frames are reassembled little-endian, as the DBC comment says.
                raw = b"".join(parts[f"IMU_F{k}"][1][1:] for k in range(5))
                import struct
                v = struct.unpack("<6i", raw[:24])
                got.append(([x * 1e-10 for x in v[:3]], [x * 1e-8 for x in v[3:]]))
    assert len(got) == len(rows), (len(got), len(rows))
    worst = 0.0
    for (th, dv), r in zip(got, rows):
        dt = 0.005
        for i in range(3):
            worst = max(worst, abs(th[i] - r[1 + i] * dt) / 0.5e-10, abs(dv[i] - r[4 + i] * dt) / 0.5e-8)
    assert worst <= 1.0 + 1e-6, f"worst error {worst} half-LSBs"
    print(f"cantools decoded {len(got)} samples from {log} ({'FD' if fd else 'classic'}); worst error {worst:.3f} half-LSB")


main()

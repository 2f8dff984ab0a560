#!/usr/bin/env python3
"""Frames of the vendor IMU encoded by cantools (PyPI) from vendor_imu.dbc,
the DBC's own reading of it: N sample sets of random values in the
signals' ranges, each set IMU_RATES mux 0, mux 1, IMU_TIME, IMU_ACCEL, with
the car's other traffic (VCU_STATUS) in between; written as a candump log,
and the values as cantools decodes them back (to compare with) as JSON.

usage: encode_vendor.py DBC N SEED OUT_LOG OUT_JSON"""
import json
import random
import sys

import cantools


def main():
    dbc, n, seed, out_log, out_json = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
    db = cantools.database.load_file(dbc)
    rnd = random.Random(seed)
    rates, accel, time_m, other = (db.get_message_by_name(x) for x in
                                   ("IMU_RATES", "IMU_ACCEL", "IMU_TIME", "VCU_STATUS"))
    truth = []
    t_us = 4_294_000_000  # the 32-bit device clock wraps during the run
    with open(out_log, "w") as log:
        def frame(msg, data, t):
            fid = f"{msg.frame_id:08X}" if msg.is_extended_frame else f"{msg.frame_id:03X}"
            log.write(f"({t / 1e6:.6f}) can0 {fid}#{data.hex().upper()}\n")
        for k in range(n):
            g = [rnd.uniform(-150, 150) for _ in range(3)]
            a = [rnd.uniform(-3.2, 3.2) for _ in range(3)]
            t_us = (t_us + 10_000) % (1 << 32)
            wall = 1_000_000 + k * 10_000
            frame(rates, rates.encode({"RateSel": 0, "GyroX": g[0], "GyroY": g[1]}), wall)
            frame(rates, rates.encode({"RateSel": 1, "GyroZ": g[2], "ImuTemp": 25}), wall + 100)
            frame(other, other.encode({"VehSpeed": rnd.uniform(0, 100)}), wall + 150)
            frame(time_m, time_m.encode({"ImuTime_us": t_us}), wall + 200)
            frame(accel, accel.encode({"AccX": a[0], "AccY": a[1], "AccZ": a[2], "AccCounter": k % 256}), wall + 300)
            # What the DBC says the frames hold (quantised), decoded by cantools.
            r0 = rates.decode(rates.encode({"RateSel": 0, "GyroX": g[0], "GyroY": g[1]}))
            r1 = rates.decode(rates.encode({"RateSel": 1, "GyroZ": g[2], "ImuTemp": 25}))
            ac = accel.decode(accel.encode({"AccX": a[0], "AccY": a[1], "AccZ": a[2], "AccCounter": k % 256}))
            truth.append({"gyro_xyz": [r0["GyroX"], r0["GyroY"], r1["GyroZ"]],
                          "acc_xyz": [ac["AccX"], ac["AccY"], ac["AccZ"]],
                          "counter": ac["AccCounter"], "t_us": t_us})
    json.dump({"lsb_gyro_deg_s": 0.005, "lsb_acc_g": 0.0001, "samples": truth}, open(out_json, "w"))


main()

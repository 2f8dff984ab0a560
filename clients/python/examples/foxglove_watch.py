#!/usr/bin/env python3
"""A plain Foxglove WebSocket client (protocol foxglove.websocket.v1) for
ldvnav-foxglove: connect, read the advertised channels, subscribe to some,
write every message received as a JSON line, and reconnect when the bridge
goes away (a restarted bridge). Needs only the PyPI `websockets` package.

    foxglove_watch.py ws://127.0.0.1:8765 --topics /fusiond/location --out fixes.jsonl

Ends after --seconds, or once no message came for --idle-exit seconds after
the first; prints a JSON summary line (connections, advertised channels,
messages per topic).
"""
import argparse
import asyncio
import json
import struct
import sys
import time

import websockets

# The protocol's two names: foxglove.websocket.v1 (ws-protocol), renamed
# foxglove.sdk.v1 by the Foxglove SDK (the same messages). Offered as the
# Foxglove app does; --subprotocol offers one only.
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
MESSAGE_DATA = 0x01  # binary opcode: u32 subscription id, u64 log time, payload


async def session(url, offered, topics, out, state, deadline):
    """One connection: subscribe to `topics` once advertised, record messages."""
    async with websockets.connect(url, subprotocols=offered, max_size=None) as ws:
        state["connections"] += 1
        state["subprotocol"] = ws.subprotocol
        subs = {}
        while time.monotonic() < deadline:
            if state["last_msg"] and time.monotonic() - state["last_msg"] > state["idle_exit"]:
                return "idle"
            try:
                raw = await asyncio.wait_for(ws.recv(), timeout=0.5)
            except asyncio.TimeoutError:
                continue
            if isinstance(raw, str):
                op = json.loads(raw)
                if op.get("op") == "serverInfo":
                    state["server_name"] = op.get("name")
                elif op.get("op") == "advertise":
                    want = []
                    for ch in op["channels"]:
                        state["advertised"][ch["topic"]] = {
                            "schemaName": ch.get("schemaName"),
                            "encoding": ch.get("encoding"),
                            "schemaEncoding": ch.get("schemaEncoding"),
                        }
                        if ch["topic"] in topics:
                            sub_id = len(subs) + 1
                            subs[sub_id] = ch["topic"]
                            want.append({"id": sub_id, "channelId": ch["id"]})
                    if want:
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": want}))
                continue
            if raw[0] != MESSAGE_DATA:
                continue
            sub_id, log_time = struct.unpack_from("<IQ", raw, 1)
            topic = subs.get(sub_id)
            if topic is None:
                continue
            data = json.loads(raw[13:])
            state["received"][topic] = state["received"].get(topic, 0) + 1
            state["last_msg"] = time.monotonic()
            out.write(json.dumps({"connection": state["connections"], "topic": topic,
                                  "log_time": log_time, "data": data}) + "\n")
    return "closed"


async def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("url")
    ap.add_argument("--topics", default="/fusiond/location", help="comma-separated")
    ap.add_argument("--out", default="-", help="JSON lines of the messages ('-': stdout)")
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--idle-exit", type=float, default=1e9)
    ap.add_argument("--subprotocol", choices=SUBPROTOCOLS, help="offer this one only")
    args = ap.parse_args()
    topics = set(t for t in args.topics.split(",") if t)
    out = sys.stdout if args.out == "-" else open(args.out, "w")
    state = {"connections": 0, "advertised": {}, "received": {}, "last_msg": None,
             "idle_exit": args.idle_exit, "server_name": None, "refused": 0,
             "last_error": None, "subprotocol": None}
    offered = [args.subprotocol] if args.subprotocol else SUBPROTOCOLS
    deadline = time.monotonic() + args.seconds
    while time.monotonic() < deadline:
        if state["last_msg"] and time.monotonic() - state["last_msg"] > args.idle_exit:
            break
        try:
            if await session(args.url, offered, topics, out, state, deadline) == "idle":
                break
        except (OSError, websockets.exceptions.WebSocketException) as e:
            # Not up yet, or gone (killed): try again, as Foxglove does.
            state["refused"] += 1
            state["last_error"] = str(e)
        out.flush()
        await asyncio.sleep(0.2)
    out.flush()
    state.pop("last_msg")
    print(json.dumps(state), flush=True)


if __name__ == "__main__":
    asyncio.run(main())

#!/usr/bin/python3
"""Where a team's DDS bytes go: every RTPS packet on a network namespace's loopback, tallied by topic.

    bench/rtps_traffic.py [--out FILE.json] -- COMMAND ...      (root)

Creates a network namespace of its own (`ip netns add`), starts a sniffer in it (an AF_PACKET socket on its
loopback, incoming copies only), runs COMMAND in it (e.g. `bench/dds_services_bench.py --neighbours 7
--runs 1`, or `wsr demo ...`), then prints the bytes and packets by what they carried:

  * user data by topic (DATA and DATA_FRAG of user writers, named from the discovery data each writer
    announced: SEDP publications carry the topic and the writer's GUID), topics of one pattern summed
    (rt/wsr/<robot>/csi -> rt/wsr/*/csi);
  * discovery (SPDP participant announcements, SEDP endpoint data, the participant-message liveliness);
  * reliability control (HEARTBEAT, ACKNACK, GAP, NACK_FRAG, HEARTBEAT_FRAG), by the topic of its writer.

A packet's bytes (IPv4 + UDP + RTPS) go to the first user or builtin DATA in it, else to its first
control submessage. Secured teams encrypt discovery and data: run it on open teams. A benchmark: prints
figures, never fails on them; the kernel's drop count is printed, so a figure from a lossy capture says so.
"""
import argparse
import json
import os
import socket
import struct
import subprocess
import sys
import time

ETH_P_ALL = 0x0003
PACKET_OUTGOING = 4
SOL_PACKET = 263
PACKET_STATISTICS = 6

SPDP_WRITER = 0x000100C2
SEDP_PUB_WRITER = 0x000003C2
SEDP_SUB_WRITER = 0x000004C2
PARTICIPANT_MESSAGE_WRITER = 0x000200C2
BUILTIN = {SPDP_WRITER: "discovery: SPDP", SEDP_PUB_WRITER: "discovery: SEDP publications",
           SEDP_SUB_WRITER: "discovery: SEDP subscriptions", PARTICIPANT_MESSAGE_WRITER: "discovery: liveliness"}
CONTROL = {0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x12: "NACK_FRAG", 0x13: "HEARTBEAT_FRAG"}
PID_TOPIC_NAME = 0x0005
PID_ENDPOINT_GUID = 0x005A
PID_SENTINEL = 0x0001


def topic_pattern(name):
    parts = name.split("/")
    if len(parts) == 4 and parts[:2] == ["rt", "wsr"]:
        return f"rt/wsr/*/{parts[3]}"
    return name


def parse_sedp(payload):
    """(topic, guid bytes) of an SEDP publication's serialized parameter list, or None."""
    if len(payload) < 4:
        return None
    little = payload[1] & 1
    fmt = "<HH" if little else ">HH"
    i, topic, guid = 4, None, None
    while i + 4 <= len(payload):
        pid, length = struct.unpack_from(fmt, payload, i)
        i += 4
        if pid == PID_SENTINEL:
            break
        value = payload[i:i + length]
        if pid == PID_TOPIC_NAME and len(value) >= 4:
            n = struct.unpack_from("<I" if little else ">I", value, 0)[0]
            topic = value[4:4 + n].rstrip(b"\0").decode(errors="replace")
        elif pid == PID_ENDPOINT_GUID and len(value) == 16:
            guid = bytes(value)
        i += (length + 3) & ~3
    return (topic, guid) if topic and guid else None


class Tally:
    def __init__(self):
        self.writers = {}  # 16-byte writer GUID -> topic
        self.bytes, self.packets = {}, {}

    def add(self, key, n):
        self.bytes[key] = self.bytes.get(key, 0) + n
        self.packets[key] = self.packets.get(key, 0) + 1

    def topic_of(self, prefix, writer_id):
        if writer_id in BUILTIN:
            return BUILTIN[writer_id]
        name = self.writers.get(prefix + struct.pack(">I", writer_id))
        return topic_pattern(name) if name else "user topic (writer not seen in discovery)"

    def packet(self, rtps, wire_bytes):
        if len(rtps) < 20 or rtps[:4] != b"RTPS":
            self.add("not RTPS", wire_bytes)
            return
        prefix = rtps[8:20]
        dst_prefix = None  # INFO_DST: the writer's participant, for an ACKNACK or NACK_FRAG
        i, kind = 20, None
        while i + 4 <= len(rtps):
            sid, flags = rtps[i], rtps[i + 1]
            length = struct.unpack_from("<H" if flags & 1 else ">H", rtps, i + 2)[0]
            body = rtps[i + 4:i + 4 + length] if length else rtps[i + 4:]
            if sid == 0x0C and len(body) >= 20:  # INFO_SRC: later submessages come from this prefix
                prefix = body[8:20]
            elif sid == 0x0E and len(body) >= 12:  # INFO_DST
                dst_prefix = body[0:12]
            elif sid in (0x15, 0x16) and len(body) >= 16:  # DATA, DATA_FRAG
                writer_id = struct.unpack_from(">I", body, 8)[0]
                if sid == 0x15 and writer_id == SEDP_PUB_WRITER:
                    start = 4 + struct.unpack_from("<H" if flags & 1 else ">H", body, 2)[0]
                    if flags & 0x02 and start + 4 <= len(body):  # inline QoS first: skip its parameter list
                        j = start
                        while j + 4 <= len(body):
                            pid, plen = struct.unpack_from("<HH" if flags & 1 else ">HH", body, j)
                            j += 4 + plen
                            if pid == PID_SENTINEL:
                                break
                        start = j
                    found = parse_sedp(body[start:])
                    if found:
                        self.writers[found[1]] = found[0]
                if kind is None or kind.startswith("control"):
                    kind = "data: " + self.topic_of(prefix, writer_id)
            elif sid in CONTROL and kind is None and len(body) >= 8:
                writer_id = struct.unpack_from(">I", body, 4)[0]
                owner = dst_prefix if sid in (0x06, 0x12) and dst_prefix else prefix
                kind = f"control {CONTROL[sid]}: " + self.topic_of(owner, writer_id)
            if length == 0:
                break
            i += 4 + length
        self.add(kind or "other RTPS", wire_bytes)


def sniff(out_path, stop_path):
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    s.setsockopt(socket.SOL_SOCKET, 33, 256 * 1024 * 1024)  # SO_RCVBUFFORCE (root): bursts of a fast replay
    s.bind(("lo", 0))
    s.settimeout(0.2)
    tally = Tally()
    t0 = time.time()
    while not os.path.exists(stop_path):
        try:
            frame, addr = s.recvfrom(70000)
        except socket.timeout:
            continue
        if addr[2] == PACKET_OUTGOING or len(frame) < 14 + 20 + 8:
            continue
        ip = frame[14:]
        ihl = (ip[0] & 0x0F) * 4
        if ip[0] >> 4 == 4 and ip[9] == 1 and len(ip) > ihl and ip[ihl] == 3:
            # Port unreachable: a unicast announcement to a port of the peers range nobody listens on.
            tally.add("ICMP port unreachable (announcements to unused ports)", len(ip))
            continue
        if ip[0] >> 4 != 4 or ip[9] != 17:  # IPv4 UDP only
            tally.add("not UDP", len(ip))
            continue
        tally.packet(ip[ihl + 8:], len(ip))
    stats = s.getsockopt(SOL_PACKET, PACKET_STATISTICS, 8)
    received, dropped = struct.unpack("II", stats)
    with open(out_path, "w") as f:
        json.dump({"seconds": time.time() - t0, "kernel_drops": dropped, "kernel_received": received,
                   "bytes": tally.bytes, "packets": tally.packets, "writers_named": len(tally.writers)}, f, indent=1)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--sniff":
        sniff(sys.argv[2], sys.argv[3])
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", help="also write the tally to this JSON file")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd:
        ap.error("give the command to run after --")
    ns = f"wsr-rtps-{os.getpid()}"
    tally_path, stop_path = f"/tmp/{ns}.json", f"/tmp/{ns}.stop"
    subprocess.run(["ip", "netns", "add", ns], check=True)
    try:
        subprocess.run(["ip", "netns", "exec", ns, "ip", "link", "set", "lo", "up"], check=True)
        sniffer = subprocess.Popen(["ip", "netns", "exec", ns, sys.executable, os.path.abspath(__file__), "--sniff",
                                    tally_path, stop_path])
        time.sleep(1.0)  # the socket is bound before the first participant announces itself
        rc = subprocess.run(["ip", "netns", "exec", ns] + cmd).returncode
        open(stop_path, "w").close()
        sniffer.wait(timeout=60)
    finally:
        subprocess.run(["ip", "netns", "delete", ns])
    with open(tally_path) as f:
        t = json.load(f)
    os.remove(tally_path)
    os.remove(stop_path)
    total_b, total_p = sum(t["bytes"].values()), sum(t["packets"].values())
    print(f"\nRTPS traffic on the namespace's loopback over {t['seconds']:.1f} s: {total_b / 1e6:.1f} MB, "
          f"{total_p} packets ({t['kernel_drops']} dropped by the kernel before the capture read them; "
          f"{t['writers_named']} user writers named from discovery)")
    print(f"  {'what':64s} {'MB':>9s} {'share':>6s} {'packets':>9s}")
    for key in sorted(t["bytes"], key=lambda k: -t["bytes"][k]):
        b, p = t["bytes"][key], t["packets"][key]
        print(f"  {key:64s} {b / 1e6:9.2f} {100.0 * b / total_b:5.1f}% {p:9d}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(t | {"command": cmd, "exit": rc}, f, indent=1)
    return rc


if __name__ == "__main__":
    sys.exit(main())

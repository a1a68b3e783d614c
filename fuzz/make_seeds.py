#!/usr/bin/env python3
"""Seed corpora of the fuzz harnesses, one directory per harness under OUT, from the files the
repository ships (config/, tests/data/) and the real data when present (--dataset, --csitool): small
slices only (a few records, a few rows), so that every seed stays under the harness's -max_len.
The DDS harness's seeds (OUT/dds_conversions) come from wsr-fuzz-dds-seeds (fuzz/dds_seed_writer.cpp)."""
import argparse
import glob
import os
import shutil
import struct

RECORDS_PER_SEED = 4
ROWS_PER_SEED = 12


def dat_records(path, limit):
    """The first 'limit' [BE16 L][L bytes] records of a .dat log (framing only)."""
    with open(path, "rb") as f:
        data = f.read(64 * 1024)
    out, pos = [], 0
    while len(out) < limit and pos + 2 <= len(data):
        length = struct.unpack(">H", data[pos:pos + 2])[0]
        if length == 0 or pos + 2 + length > len(data):
            break
        out.append(data[pos:pos + 2 + length])
        pos += 2 + length
    return out


def connector_datagram(code, body):
    """One datagram as the kernel's cn_netlink_send builds it (host byte order: little endian)."""
    cn_len = 1 + len(body)
    nl = struct.pack("<IHHII", 16 + 20 + cn_len, 3, 0, 0, 0)  # NLMSG_DONE
    cn = struct.pack("<IIIIHH", 26, 1, 0, 0, cn_len, 0)       # CN_NETLINK_USERS + 0xf, val 1
    return nl + cn + bytes([code]) + body


def put(out, harness, name, data):
    d = os.path.join(out, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--source", required=True, help="repository root")
    ap.add_argument("--dataset", required=True, help="WSR development dataset (may be absent)")
    ap.add_argument("--csitool", required=True, help="CSI tool sample logs (may be absent)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    harnesses = ["dat_reader", "dat_stream", "netlink", "trajectory_csv", "ground_truth_json",
                 "robot_config_yaml", "scenario_yaml", "offline_config_yaml"]
    for h in harnesses:
        shutil.rmtree(os.path.join(a.out, h), ignore_errors=True)
        os.makedirs(os.path.join(a.out, h))

    # The YAML loaders: every shipped config and every broken one the tests keep.
    for f in sorted(glob.glob(os.path.join(a.source, "config/robots/*.yaml")) +
                    glob.glob(os.path.join(a.source, "tests/data/bad_config/*.yaml"))):
        put(a.out, "robot_config_yaml", os.path.basename(f), open(f, "rb").read())
    for f in sorted(glob.glob(os.path.join(a.source, "config/scenarios/*.yaml")) +
                    glob.glob(os.path.join(a.source, "tests/data/bad_scenarios/*.yaml"))):
        put(a.out, "scenario_yaml", os.path.basename(f), open(f, "rb").read())
    for f in sorted(glob.glob(os.path.join(a.source, "config/offline.yaml")) +
                    glob.glob(os.path.join(a.source, "tests/data/bad_config/*.yaml"))):
        put(a.out, "offline_config_yaml", os.path.basename(f), open(f, "rb").read())

    # .dat logs: the CSI tool's stock sample, the WSR driver's log and a few dataset logs.
    logs = sorted(glob.glob(os.path.join(a.csitool, "*"))) + \
        sorted(glob.glob(os.path.join(a.dataset, "Dataset/**/csi_*.dat"), recursive=True))[:3]
    for i, log in enumerate(logs):
        records = dat_records(log, RECORDS_PER_SEED)
        if not records:
            continue
        name = "%02d_%s" % (i, os.path.basename(log))
        dat = b"".join(records)
        put(a.out, "dat_reader", name, dat)
        # Damage the reader must resync over: a torn last record and zero padding between records.
        put(a.out, "dat_reader", name + ".torn", dat[:-7])
        put(a.out, "dat_reader", name + ".padded", records[0] + bytes(6) + b"".join(records[1:]))
        # [n][n chunk sizes][bytes]: 3 chunk sizes 1, 64, 255; and one size 2.
        put(a.out, "dat_stream", name + ".chunks", bytes([2, 1, 64, 255]) + dat)
        put(a.out, "dat_stream", name + ".pairs", bytes([0, 2]) + dat[:-3])
        # netlink: [BE16 length][datagram] per message, as the driver sends each record; an RX_MPDU
        # (0xC1) before the first so that the stock pairer sees both kinds; one overrun marker.
        datagrams = [connector_datagram(0xC1, bytes(range(40)))]
        datagrams += [connector_datagram(r[2], r[3:]) for r in records]
        framed = b"".join(struct.pack(">H", len(d)) + d for d in datagrams)
        put(a.out, "netlink", name, framed + b"\x80\x00")

    # Trajectories: the first rows of each layout, [format][text] (0 mocap, 1 t265, 2 odom).
    for prefix, fmt in (("rx_trajectory_", 0), ("t265_rx_trajectory_", 1), ("odom_rx_trajectory_", 2)):
        files = sorted(glob.glob(os.path.join(a.dataset, "Dataset/**/" + prefix + "*.csv"),
                                 recursive=True))[:2]
        for f in files:
            with open(f, "rb") as fh:
                rows = fh.read(64 * 1024).splitlines(keepends=True)[:ROWS_PER_SEED]
            put(a.out, "trajectory_csv", os.path.basename(f), bytes([fmt]) + b"".join(rows))
    put(a.out, "trajectory_csv", "generic.csv",
        b"\x03" + b"1624839918,100000,0.1,0.2,0.0,0,0,0,1,\n1624839918,200000,0.2,0.2,0.0,0,0,0.1,0.995,\n")

    # JSON: the dataset's ground truths and its config file.
    for i, f in enumerate(sorted(glob.glob(os.path.join(a.dataset, "**/groundtruth_positions.json"),
                                           recursive=True))[:3]):
        put(a.out, "ground_truth_json", "groundtruth_%d.json" % i, open(f, "rb").read())
    put(a.out, "ground_truth_json", "minimal.json",
        b'{"channel": {"value": 108}, "true_rx_position": {"value": 1}, "true_tx_positions": {"value": '
        b'{"tx2": {"position": {"x": 1.5, "y": -0.25, "z": 0.1}}}}, "input_TX_channel_csi_fn": {"value": '
        b'{"tx2": {"mac_id": "00:21:6A:53:89:D2"}}}}')
    for f in glob.glob(os.path.join(a.dataset, "config_files/dataset.json")):
        put(a.out, "ground_truth_json", "dataset.json", open(f, "rb").read())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

#!/usr/bin/env python3
"""`wsr doctor` on a machine it can see: a private network namespace with a veth pair standing in for
the card's monitor interface (mon0 <-> mon0peer) and a fake connector source (WSR 0xBB records
multicast to netlink connector group 26, as the CSI tool's driver sends them). One case per run:

  healthy            every check the config needs passes: exit 0, each line checked
  no-interface       no mon0                           -> "FAIL monitor-interface ... not found", exit 1
  interface-down     mon0 exists but is down           -> "FAIL monitor-interface ... down", exit 1
  no-records         nothing on the connector group    -> "FAIL csi-records 0 CSI records", exit 1
  no-capability      CAP_NET_ADMIN/CAP_NET_RAW dropped -> "FAIL capabilities", exit 1
  unit-ambient       dropped, but the unit grants them -> "ok capabilities ... granted by", connector FAIL
  state-unwritable   state dir 0500, CAP_DAC_OVERRIDE dropped -> "FAIL state-file", exit 1
  bad-profile        a DDS profile that does not parse -> "FAIL dds-profile" (DDS build; else "skip"), exit 1
  bad-config         an unknown key / a bad flag       -> exit 2, nothing probed
  team               (DDS build) pose-providers of A and B in the namespace: "ok team-discovery", "ok pose-source"
  team-missing       (DDS build) only A's: "FAIL team-discovery ... missing B", exit 1

Needs root and unshare(CLONE_NEWNET); exits 77 (skipped) where they are missing. Waits are bounded
(the doctor counts records for --records-s 1); nothing asserts on timing.
"""
import argparse
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import threading
import time

SKIP = 77
NETLINK_CONNECTOR = 11
CSI_GROUP = 26


def wsr_record(seq):
    """A WSR-extended 0xBB body: 20-byte header (1x1, len 72, rate 0x0101), host time, MAC, id, CSI."""
    header = struct.pack("<IHHBBBBBbBBHH", seq * 1000, seq & 0xFFFF, 0, 1, 1, 40, 0, 0, -127, 40, 0, 72, 0x0101)
    now = time.time()
    wsr = struct.pack("<II", int(now), int((now % 1) * 1e6)) + bytes([0x00, 0x21, 0x6A, 0, 0, 2]) + struct.pack("<I", seq)
    return header + wsr + bytes(72)


def connector_datagram(code, body, group=CSI_GROUP):
    data = bytes([code]) + body
    cn = struct.pack("=IIIIHH", group, 1, 0, 0, len(data), 0)
    nl = struct.pack("=IHHII", 16 + len(cn) + len(data), 3, 0, 0, 0)  # NLMSG_DONE, as the connector sends
    return nl + cn + data


class FakeConnector(threading.Thread):
    """Plays the CSI tool's driver: a record every 5 ms on connector group 26 of this namespace."""

    def __init__(self):
        super().__init__(daemon=True)
        self.stop = threading.Event()
        self.sent = 0

    def run(self):
        s = socket.socket(socket.AF_NETLINK, socket.SOCK_DGRAM, NETLINK_CONNECTOR)
        s.bind((0, 0))
        seq = 0
        while not self.stop.is_set():
            seq += 1
            try:
                # Multicast to the group; the kernel's own connector socket lives in the initial
                # namespace only, so the unicast half of the send is refused: the group got it.
                s.sendto(connector_datagram(0xBB, wsr_record(seq)), (0, 1 << (CSI_GROUP - 1)))
            except ConnectionRefusedError:
                pass
            self.sent += 1
            time.sleep(0.005)
        s.close()


def write_config(work, profile, state_dir):
    text = f"""robot:
  name: A
  mac: "00:16:ea:00:00:0a"
  neighbours:
    - name: B
      mac: "00:16:ea:00:00:0b"
dds:
  domain_id: 0
  profiles_file: {profile}
csi_capture:
  source: netlink
  kernel: wsr
  ack_len: 59
  channel: 108
  netlink:
    group: {CSI_GROUP}
  mon0:
    interface: mon0
  requester:
    packet_id_state_file: {state_dir}/ids.state
    neighbours:
      - {{name: B, request_length: 57}}
    token:
      enabled: false
pose_provider:
  source: static
  static:
    position_m: [0.0, 0.0, 0.0]
    rate_hz: 20
"""
    path = os.path.join(work, "A.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def inside(args):
    """Runs in the private namespace: builds the case's interfaces and source, runs the doctor."""
    case = args.case
    run = lambda cmd: subprocess.run(cmd, shell=True, check=True)
    run("ip link set lo up")
    if case != "no-interface":
        run("ip link add mon0 type veth peer name mon0peer && ip link set mon0peer up")
        if case != "interface-down":
            run("ip link set mon0 up")
    fake = None
    if case not in ("no-records",):
        fake = FakeConnector()
        fake.start()
    prefix = []
    if case in ("no-capability", "unit-ambient"):
        prefix = ["setpriv", "--inh-caps=-net_admin,-net_raw", "--bounding-set=-net_admin,-net_raw"]
    elif case == "state-unwritable":
        prefix = ["setpriv", "--inh-caps=-dac_override,-dac_read_search",
                  "--bounding-set=-dac_override,-dac_read_search"]
    cmd = prefix + [args.wsr, "doctor", "--config", args.config, "--records-s", "1", "--unit", args.unit]
    env = {k: v for k, v in os.environ.items() if not k.startswith("WSR_DDS_")}
    services = []
    if case in ("team", "team-missing"):
        # This robot's pose-provider (its poses and status) and, for "team", neighbour B's (its status).
        robots = [args.config] + ([os.path.join(os.path.dirname(args.config), "B.yaml")] if case == "team" else [])
        for c in robots:
            log = open(c + ".log", "w")
            services.append(subprocess.Popen([args.pose_provider, "--config", c], stdout=log, stderr=log, env=env))
        cmd += ["--team-wait-s", "10"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120, env=env)
    for svc in services:
        svc.terminate()
        svc.wait(timeout=30)
    if fake:
        fake.stop.set()
        fake.join()
    print(json.dumps({"rc": p.returncode, "stdout": p.stdout, "stderr": p.stderr,
                      "sent": fake.sent if fake else 0}))
    return 0


def line_of(stdout, name):
    for line in stdout.splitlines():
        parts = line.split(None, 2)
        if len(parts) >= 2 and parts[1] == name and parts[0] in ("ok", "FAIL", "skip"):
            return line
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wsr", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--dds", choices=["ON", "OFF"], required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--inside", action="store_true")
    ap.add_argument("--config")
    ap.add_argument("--unit")
    ap.add_argument("--pose-provider")
    args = ap.parse_args()
    args.source_dir = os.path.abspath(args.source_dir)
    args.wsr = os.path.abspath(args.wsr)
    if args.inside:
        return inside(args)

    work = os.path.join(args.work, f"doctor-{args.case}-{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    dds = args.dds == "ON"

    if args.case == "bad-config":
        cfg = write_config(work, "\"\"", work)
        with open(cfg, "a") as f:
            f.write("colour: blue\n")
        p = subprocess.run([args.wsr, "doctor", "--config", cfg], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, timeout=60)
        print(p.stdout, p.stderr)
        assert p.returncode == 2, p.returncode
        assert "colour: unknown key" in p.stderr, p.stderr
        assert line_of(p.stdout, "connector") is None  # nothing probed
        p = subprocess.run([args.wsr, "doctor", "--records-s", "-1"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
        assert p.returncode == 2, (p.returncode, p.stderr)
        p = subprocess.run([args.wsr, "doctor", "--config", os.path.join(work, "missing.yaml")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        assert p.returncode == 2, (p.returncode, p.stderr)
        print("bad config and bad flags: exit 2")
        return 0

    if os.geteuid() != 0:
        print("doctor test: needs root (a private network namespace with a veth pair)")
        return SKIP
    if subprocess.run(["unshare", "-n", "true"], stderr=subprocess.DEVNULL).returncode != 0:
        print("doctor test: unshare -n is not permitted here")
        return SKIP
    if args.case in ("no-capability", "unit-ambient", "state-unwritable") and shutil.which("setpriv") is None:
        print("doctor test: no setpriv to drop capabilities")
        return SKIP

    profile = os.path.join(args.source_dir, "deploy/dds/loopback.xml")
    if args.case == "bad-profile":
        profile = os.path.join(work, "broken.xml")
        with open(profile, "w") as f:
            f.write("<?xml version=\"1.0\"?>\n<dds><profiles><participant profile_name=\"wsr_participant\">\n")
    state_dir = os.path.join(work, "state")
    os.makedirs(state_dir)
    with open(os.path.join(state_dir, "ids.state"), "w") as f:
        f.write("next_packet_id 8194\n")
    before = os.stat(os.path.join(state_dir, "ids.state"))
    if args.case == "state-unwritable":
        os.chmod(state_dir, 0o500)
    cfg = write_config(work, profile, state_dir)
    if args.case in ("team", "team-missing"):
        if not dds or not args.pose_provider:
            print("doctor test: the team check needs a DDS build")
            return SKIP
        with open(os.path.join(work, "B.yaml"), "w") as f:
            f.write(f"""robot:\n  name: B\n  mac: "00:16:ea:00:00:0b"\ndds:\n  profiles_file: {profile}\n"""
                    "pose_provider:\n  source: static\n  static:\n    position_m: [1.0, 0.0, 0.0]\n")
    unit = os.path.join(work, "wsr-csi-capture.service")
    with open(unit, "w") as f:
        f.write("[Service]\nUser=wsr\n")
        if args.case == "unit-ambient":
            f.write("AmbientCapabilities=CAP_NET_ADMIN CAP_NET_RAW\n")

    p = subprocess.run(["unshare", "-n", sys.executable, os.path.abspath(__file__), "--inside", "--case", args.case,
                        "--wsr", args.wsr, "--source-dir", args.source_dir, "--work", args.work, "--dds", args.dds,
                        "--config", cfg, "--unit", unit] + (["--pose-provider", args.pose_provider]
                                                            if args.pose_provider else []), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=300)
    os.chmod(state_dir, 0o700)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        if "RTNETLINK" in p.stderr or "veth" in p.stderr:
            print("doctor test: cannot create a veth pair here")
            return SKIP
        raise AssertionError(f"the namespace side failed: {p.returncode}")
    r = json.loads(p.stdout.strip().splitlines()[-1])
    out = r["stdout"]
    print(out)
    print(r["stderr"], file=sys.stderr)
    print(f"fake connector: {r['sent']} records sent; doctor exit {r['rc']}")

    def expect(name, verdict, *words):
        line = line_of(out, name)
        assert line is not None, f"no line for {name}"
        assert line.split()[0] == verdict, f"{name}: expected {verdict}: {line}"
        for w in words:
            assert w in line, f"{name}: '{w}' not in: {line}"
        return line

    # The state file is never changed, whatever the case.
    after = os.stat(os.path.join(state_dir, "ids.state"))
    assert (after.st_mtime_ns, after.st_size, after.st_ino) == (before.st_mtime_ns, before.st_size, before.st_ino)
    assert not any(n != "ids.state" for n in os.listdir(state_dir)), os.listdir(state_dir)

    c = args.case
    expect("config", "ok")
    expect("clock", "ok", "after 2020")
    if c == "healthy":
        expect("connector", "ok", "joined netlink connector group 26")
        expect("csi-records", "ok", "CSI records (0xBB)")
        expect("monitor-interface", "ok", "mon0 present and up", "not a wireless interface")
        expect("channel", "skip", "channel unknown", "not a wireless interface", "channel 108 (5540 MHz)")
        expect("capabilities", "ok", "CAP_NET_ADMIN, CAP_NET_RAW in the effective set")
        expect("state-file", "ok", "directory writable", "next packet id 8194")
        if dds:
            expect("dds-profile", "ok", "loopback.xml loads")
        else:
            expect("dds-profile", "skip", "without DDS")
        expect("team-discovery", "skip")
        assert r["rc"] == 0, r["rc"]
        assert "0 FAIL" in out
        return 0
    if c == "team":
        expect("team-discovery", "ok", "heard A, B")
        expect("pose-source", "ok", "rt/wsr/A/pose")
        assert r["rc"] == 0, r["rc"]
        return 0
    failing = {
        "team-missing": ("team-discovery", ["missing B"]),
        "no-interface": ("monitor-interface", ["mon0 not found", "iw phy"]),
        "interface-down": ("monitor-interface", ["present but down", "ip link set mon0 up"]),
        "no-records": ("csi-records", ["0 CSI records (0xBB)", "connector_log"]),
        "no-capability": ("capabilities", ["missing CAP_NET_ADMIN, CAP_NET_RAW", "does not grant"]),
        "state-unwritable": ("state-file", ["its directory is not writable"]),
        "bad-profile": ("dds-profile", ["cannot load DDS profiles file", "broken.xml"]),
        "unit-ambient": ("connector", ["CAP_NET_ADMIN"]),
    }
    name, words = failing[c]
    if c == "bad-profile" and not dds:
        expect("dds-profile", "skip", "without DDS")
        assert r["rc"] == 0, r["rc"]
        return 0
    expect(name, "FAIL", *words)
    assert r["rc"] == 1, r["rc"]
    # Only the missing piece (and what follows from it) fails.
    if c in ("no-interface", "interface-down", "state-unwritable", "bad-profile"):
        expect("connector", "ok")
        expect("csi-records", "ok")
    if c == "no-records":
        expect("connector", "ok")
        expect("monitor-interface", "ok")
    if c == "no-capability":
        expect("connector", "FAIL", "CAP_NET_ADMIN")
        expect("csi-records", "skip")
    if c == "unit-ambient":
        expect("capabilities", "ok", "granted by", "AmbientCapabilities")
    if c == "no-interface":
        expect("channel", "skip", "channel unknown")
    return 0


if __name__ == "__main__":
    sys.exit(main())

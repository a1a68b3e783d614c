#!/usr/bin/env python3
"""A multi-host wsr team on one machine: every robot in its own network namespace.

Namespaces (all created here, all removed at the end, even on failure):
  <tag>-br    a bridge br0 (169.254.77.254/16) joining the others through veth pairs
  <tag>-rx, <tag>-tx2, ...   one per robot, eth0 169.254.77.<i>/16: that robot's five services
  <tag>-base  a base station: the `wsr request` and `wsr echo` participants
Link-local addresses only, no interface in the root namespace. Each robot also gets its own
/dev/shm (a bind mount of a private directory in a private mount namespace), so the Fast DDS shared
memory files of the test never touch the host's /dev/shm and go away with the work directory.

Runs: (0) the single-machine replay `wsr demo` (loopback) of the default simulator scenario, the
reference; (1) the same run across the namespaces with multicast discovery (deploy/compose/dds/
multicast.xml); (2) with the Fast DDS Discovery Server (deploy/compose/dds/discovery-server.xml,
server in the bridge namespace); (3) multicast again, with tx3's link cut (ip link set eth0 down)
just after the replay started. Asserts: every bearing of (1) and (2) equals the reference's
(azimuth, packets used); in (3) the links to tx2 and tx4 still equal the reference and rx's pending
request for tx3 comes back with a failure status and message. Prints the figures.
Skips (77) when not root or `ip netns` / `unshare` is unavailable.
"""
import argparse
import re
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROBOTS = ["rx", "tx2", "tx3", "tx4"]
CONSUMERS = ["pairing-service", "aoa-engine", "localizer"]
PRODUCERS = ["csi-capture", "pose-provider"]
SUBNET = "169.254.77."
SERVER_IP = SUBNET + "254"
COMPOSE_SERVER_IP = "169.254.78.2"  # the discovery service's address in deploy/compose/team.yml
CUT_ROBOT = "tx3"


class Harness:
    def __init__(self, args, workdir):
        self.args = args
        self.work = workdir
        self.tag = f"wsrt{os.getpid()}"
        self.namespaces = []
        self.procs = []  # (name, Popen)

    # ---- namespaces --------------------------------------------------------------------------
    def sh(self, *cmd, check=True):
        r = subprocess.run(list(cmd), capture_output=True, text=True)
        if check and r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: rc {r.returncode}: {r.stderr.strip()}")
        return r

    def ns(self, member):
        return f"{self.tag}-{member}"

    def build_network(self):
        members = ROBOTS + ["base"]
        for m in ["br"] + members:
            self.sh("ip", "netns", "add", self.ns(m))
            self.namespaces.append(self.ns(m))
            self.sh("ip", "-n", self.ns(m), "link", "set", "lo", "up")
        br = self.ns("br")
        self.sh("ip", "-n", br, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
        self.sh("ip", "-n", br, "addr", "add", SERVER_IP + "/16", "dev", "br0")
        self.sh("ip", "-n", br, "link", "set", "br0", "up")
        self.sh("ip", "-n", br, "route", "add", "224.0.0.0/4", "dev", "br0")
        for i, m in enumerate(members, start=1):
            # Both veth ends are created in namespaces of the test (never in the root namespace).
            self.sh("ip", "-n", br, "link", "add", f"v{i}", "type", "veth", "peer", "name", "eth0", "netns", self.ns(m))
            self.sh("ip", "-n", br, "link", "set", f"v{i}", "master", "br0", "up")
            self.sh("ip", "-n", self.ns(m), "addr", "add", f"{SUBNET}{i}/16", "dev", "eth0")
            self.sh("ip", "-n", self.ns(m), "link", "set", "eth0", "up")
            self.sh("ip", "-n", self.ns(m), "route", "add", "224.0.0.0/4", "dev", "eth0")

    def set_link(self, member, up):
        self.sh("ip", "-n", self.ns(member), "link", "set", "eth0", "up" if up else "down")
        if up:
            self.sh("ip", "-n", self.ns(member), "route", "replace", "224.0.0.0/4", "dev", "eth0")

    # ---- processes ---------------------------------------------------------------------------
    def spawn(self, member, name, argv, env=None, stdout=None):
        shm = os.path.join(self.work, "shm-" + member)
        os.makedirs(shm, exist_ok=True)
        log = open(os.path.join(self.work, name.replace("/", "-") + ".log"), "w")
        cmd = ["ip", "netns", "exec", self.ns(member), "unshare", "-m", "--propagation", "private",
               "sh", "-c", 'mount --bind "$0" /dev/shm && exec "$@"', shm] + argv
        p = subprocess.Popen(cmd, env=env, stdout=stdout if stdout else log, stderr=log, text=True,
                             start_new_session=True)
        self.procs.append((name, p))
        return p

    def stop_all(self, grace_s=3.0):
        for _, p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        t0 = time.monotonic()
        result = {}
        for name, p in self.procs:
            try:
                rc = p.wait(timeout=max(0.05, grace_s - (time.monotonic() - t0)))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                rc = p.wait()
            result[name] = (rc, time.monotonic() - t0)
        self.procs = []
        return result

    def cleanup(self):
        for _, p in self.procs:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()
        self.procs = []
        for n in reversed(self.namespaces):
            # Processes left in a namespace (none expected) are killed before it goes.
            pids = subprocess.run(["ip", "netns", "pids", n], capture_output=True, text=True).stdout.split()
            for pid in pids:
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except (ProcessLookupError, ValueError):
                    pass
            subprocess.run(["ip", "netns", "del", n], capture_output=True)
        self.namespaces = []


class LineReader:
    """Timestamps every stdout line of a process (a thread per process)."""

    def __init__(self, proc):
        self.lines = []
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self._run, args=(proc,), daemon=True)
        self.thread.start()

    def _run(self, proc):
        for line in proc.stdout:
            with self.lock:
                self.lines.append((time.time(), line.strip()))

    def json_lines(self):
        with self.lock:
            out = []
            for t, l in self.lines:
                try:
                    out.append((t, json.loads(l)))
                except ValueError:
                    pass
            return out


def run_team(h, variant, domain, profiles, env, base_dir, cut):
    """One replay of the reference's configs across the namespaces. Returns the figures."""
    t_launch = time.time()
    status = h.spawn("base", f"{variant}/status-echo",
                     [h.args.wsr, "echo", "rt/wsr/status", "--domain", str(domain), "--profiles", profiles],
                     env=env, stdout=subprocess.PIPE)
    status_lines = LineReader(status)
    for r in ROBOTS:
        for s in CONSUMERS:
            h.spawn(r, f"{variant}/{r}-{s}", [os.path.join(h.args.services_dir, s, "wsr-" + s), "--config",
                                               os.path.join(base_dir, r + ".yaml"), "--domain", str(domain),
                                               "--profiles", profiles], env=env)
    # Discovery: until the base station has heard every consumer's heartbeat.
    want = {(r, s) for r in ROBOTS for s in CONSUMERS}
    seen = {}
    while time.time() - t_launch < 40 and len(seen) < len(want):
        for t, j in status_lines.json_lines():
            k = (j.get("robot"), j.get("service"))
            if k in want and k not in seen:
                seen[k] = t - t_launch
        time.sleep(0.02)
    if len(seen) < len(want):
        raise AssertionError(f"{variant}: the base station saw only {len(seen)} of {len(want)} services in 40 s: "
                             f"missing {sorted(want - set(seen))}")
    discovery_s = max(seen.values())
    # Bearing requests from the base station, one per neighbour (next motion window).
    readers = {}
    for nb in ROBOTS[1:]:
        p = h.spawn("base", f"{variant}/request-{nb}",
                    [h.args.wsr, "request", "--robot", "rx", "--neighbour", nb, "--mode", "next", "--timeout", "60",
                     "--json", "--domain", str(domain), "--profiles", profiles], env=env, stdout=subprocess.PIPE)
        readers[nb] = (p, LineReader(p))
    time.sleep(2.0)  # the requests are TRANSIENT_LOCAL; this only lets them reach the engine before the replay
    start_ms = int(time.time() * 1000) + 1500
    for r in ROBOTS:
        text = open(os.path.join(base_dir, r + "-replay.yaml")).read()
        text = re.sub(r"start_at_unix_ms: \d+", f"start_at_unix_ms: {start_ms}", text)
        cfg = os.path.join(h.work, f"{variant}-{r}-replay.yaml")
        open(cfg, "w").write(text)
        for s in PRODUCERS:
            h.spawn(r, f"{variant}/{r}-{s}", [os.path.join(h.args.services_dir, s, "wsr-" + s), "--config", cfg,
                                               "--domain", str(domain), "--profiles", profiles], env=env)
    cut_at = None
    if cut:
        while time.time() * 1000 < start_ms + 300:
            time.sleep(0.01)
        h.set_link(CUT_ROBOT, False)
        cut_at = time.time()
    answers = {}
    deadline = time.time() + 70
    while time.time() < deadline and len(answers) < len(readers):
        for nb, (p, lr) in readers.items():
            if nb not in answers:
                js = lr.json_lines()
                if js:
                    answers[nb] = (js[0][0] - start_ms / 1000.0, js[0][1])
                elif p.poll() is not None and p.stdout.closed:
                    pass
        time.sleep(0.05)
    stops = h.stop_all()
    if cut:
        h.set_link(CUT_ROBOT, True)
    # Only the wsr services' own exits count (the discovery server dies by SIGTERM by design).
    service_stops = {k: v for k, v in stops.items() if "/request-" not in k and "status-echo" not in k
                     and k != "discovery-server"}
    return dict(discovery_s=discovery_s, answers=answers, stops=service_stops, start_ms=start_ms, cut_at=cut_at)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wsr", required=True)
    ap.add_argument("--services-dir", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    if os.geteuid() != 0:
        print("SKIP: needs root (ip netns add, veth, bridge, mount namespaces)")
        return 77
    for tool in ("ip", "unshare", "mount"):
        if not shutil.which(tool):
            print(f"SKIP: {tool} is not installed (apt-get install iproute2 util-linux mount)")
            return 77
    probe = f"wsrt{os.getpid()}-probe"
    if subprocess.run(["ip", "netns", "add", probe], capture_output=True).returncode != 0:
        print("SKIP: `ip netns add` is not permitted here")
        return 77
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    have_server = shutil.which("fast-discovery-server") is not None

    workdir = tempfile.mkdtemp(prefix="wsr-netns-")
    h = Harness(args, workdir)

    def on_signal(signum, _frame):
        raise SystemExit(f"signal {signum}")

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    env = dict(os.environ, WSR_SERVICES_DIR=args.services_dir)
    failures = []
    try:
        # (0) Reference: the single-machine replay on loopback.
        base_dir = os.path.join(workdir, "reference")
        t0 = time.time()
        # --replay-simulated: the compose team replays the simulated run's files (so that a mounted
        # dataset can take their place), and so does this reference.
        ref = subprocess.run([args.wsr, "demo", "--replay-simulated", "--keep", "--work-dir", base_dir, "--json"], env=env,
                             capture_output=True, text=True, timeout=300)
        if ref.returncode != 0:
            raise AssertionError(f"the reference `wsr demo` failed (rc {ref.returncode}): {ref.stderr[-2000:]}")
        reference = {b["neighbour"]: b for b in json.loads(ref.stdout)["bearings"]}
        print(f"reference (single machine, loopback): {len(reference)} bearings in {time.time() - t0:.1f} s: " +
              ", ".join(f"rx->{n} {b['azimuth_deg']:.1f} deg ({b['packets_used']} pkts)" for n, b in sorted(reference.items())),
              flush=True)

        # The compose team's config templates are what `wsr demo` writes for this run (same keys and
        # numbers), up to the paths, the start instant, the dds section and the comment.
        def normalize(text, sim_root):
            text = text.replace(sim_root, "/team/sim")
            text = re.sub(r"start_at_unix_ms: \S+", "start_at_unix_ms: @START_MS@", text)
            # The team's dds section comes from the environment (domain, profiles), not the template.
            text = re.sub(r"^dds:\n(?:  .*\n)*", "", text, flags=re.M)
            return [l for l in text.splitlines() if not l.startswith("#")]
        for r in ROBOTS:
            tmpl = os.path.join(args.source_dir, "deploy/compose/team", r + ".yaml.in")
            got = normalize(open(os.path.join(base_dir, r + "-replay.yaml")).read(), os.path.join(base_dir, "sim"))
            if normalize(open(tmpl).read(), "/team/sim") != got:
                failures.append(f"{tmpl} is out of date: regenerate it from `wsr demo --replay-simulated --keep` ({base_dir}/{r}-replay.yaml)")
        print("compose team templates: equal to the reference run's configs" if not failures else failures[-1], flush=True)

        h.build_network()
        mc_profile = os.path.join(args.source_dir, "deploy/compose/dds/multicast.xml")
        ds_profile = os.path.join(workdir, "discovery-server.xml")
        ds_text = open(os.path.join(args.source_dir, "deploy/compose/dds/discovery-server.xml")).read()
        if COMPOSE_SERVER_IP not in ds_text:
            failures.append(f"deploy/compose/dds/discovery-server.xml does not name the compose server {COMPOSE_SERVER_IP}")
        open(ds_profile, "w").write(ds_text.replace(COMPOSE_SERVER_IP, SERVER_IP))
        domain0 = os.getpid() % 90 + 1
        variants = [("multicast", mc_profile, False)]
        if have_server:
            variants.append(("discovery-server", ds_profile, False))
        else:
            print("note: fast-discovery-server not installed (fastdds-tools): Discovery Server variant not run")
        variants.append(("multicast+cut", mc_profile, True))
        for k, (variant, profile, cut) in enumerate(variants):
            server = None
            if variant == "discovery-server":
                server = h.spawn("br", "discovery-server", ["fast-discovery-server", "-i", "0", "-l", SERVER_IP, "-p", "11811"])
                time.sleep(0.5)
            r = run_team(h, variant, domain0 + k, profile, env, base_dir, cut)
            if server is not None:
                h.stop_all()
            ans = r["answers"]
            first = min((t for t, _ in ans.values()), default=float("nan"))
            worst_stop = max(t for _, t in r["stops"].values())
            unclean = {k2: rc for k2, (rc, _) in r["stops"].items() if rc != 0}
            print(f"[{variant}] robots {len(ROBOTS)} ({len(ROBOTS) * 5} service processes, each robot in its own netns); "
                  f"discovery (base station heard all {len(ROBOTS) * 3} consumers) {r['discovery_s']:.2f} s after launch; "
                  f"bearings answered {sum(1 for _, b in ans.values() if b.get('status') == 0)}/{len(ROBOTS) - 1}; "
                  f"first bearing {first:.2f} s after the replay start; services stopped within {worst_stop:.2f} s",
                  flush=True)
            for nb in ROBOTS[1:]:
                if nb not in ans:
                    failures.append(f"[{variant}] no answer for rx->{nb} within 70 s")
                    continue
                t, b = ans[nb]
                print(f"  rx->{nb}: {b.get('status_name')} az {b.get('azimuth_deg'):.2f} deg, {b.get('packets_used')} pkts, "
                      f"answered {t:.2f} s after replay start; reference az {reference[nb]['azimuth_deg']:.2f} deg "
                      f"{reference[nb]['packets_used']} pkts" + (f"; message: {b.get('status_message')}" if b.get('status') else ""),
                      flush=True)
                if cut and nb == CUT_ROBOT:
                    if b.get("status") == 0:
                        failures.append(f"[{variant}] rx->{nb} came back OK although {nb}'s link was cut")
                    elif not b.get("status_message"):
                        failures.append(f"[{variant}] rx->{nb} failed without a status message")
                    continue
                if b.get("status") != 0:
                    failures.append(f"[{variant}] rx->{nb}: {b.get('status_name')}: {b.get('status_message')}")
                elif b["azimuth_deg"] != reference[nb]["azimuth_deg"] or b["packets_used"] != reference[nb]["packets_used"]:
                    failures.append(f"[{variant}] rx->{nb}: az {b['azimuth_deg']} / {b['packets_used']} pkts differs from the "
                                    f"single-machine replay's {reference[nb]['azimuth_deg']} / {reference[nb]['packets_used']}")
            if unclean and not cut:
                failures.append(f"[{variant}] services exited uncleanly: {unclean}")
            elif unclean:
                print(f"  (cut run) exit codes != 0: {unclean}")
    except AssertionError as e:
        failures.append(str(e))
    finally:
        h.cleanup()
        left = [n for n in subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout.split()
                if n.startswith(h.tag)]
        if left:
            failures.append(f"namespaces left behind: {left}")
        if args.keep or failures:
            print(f"work directory (configs, logs) kept: {workdir}")
        else:
            shutil.rmtree(workdir, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f)
    if failures:
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())

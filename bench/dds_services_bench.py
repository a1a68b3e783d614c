#!/usr/bin/env python3
"""Benchmark of the DDS services (prints figures, never fails on timing).

Runs `wsr demo --json` several times (a whole team of service processes on loopback, a fresh DDS
domain each time) on the simulator's default scenario or a dataset run, and reports:

  * last packet -> bearing on the requester's side: the demo's latency_ms, i.e. the requester's wall
    clock when the Bearing sample arrived minus the wall clock at which the pairing-service received
    the last packet used in the window (Bearing.last_packet_received), at the aoa-engine's grid
    (360x180 by default). Median / min / max over all bearings, and per answer rank within a run (the
    engine answers its links one after another, so the k-th bearing waits for k - 1 profiles);
  * where that time goes, from the services' logs: the pairing-service's "published X ms after its
    last packet" (window close + pairing + DDS write) and the aoa-engine's profile time per link; the
    rest is transfer to the engine, waiting behind the other links, and the bearing's delivery;
  * CPU seconds (user + system) and memory (RSS at the end, peak RSS = VmHWM) of every service process,
    sampled from /proc/<pid>/ of the demo's children every --sample-s seconds;
  * with --netns (root): each demo runs in a network namespace of its own (only its loopback), so the
    bytes and packets its loopback carried are the team's DDS traffic alone (/proc/<pid>/net/dev).
--secure runs the team with DDS Security (`wsr demo --secure`): run once with and once without it to
compare latency, CPU and bytes.

usage: bench/dds_services_bench.py [--wsr BUILD/tools/wsr/wsr] [--dataset ROOT] [--runs 5] [--speed 2]
                                   [--secure] [--netns] [--services-dir DIR] [--json OUT.json] [--keep-logs]
A CMake target runs it on the build tree: `cmake --build BUILD --target dds_services_bench`.
"""
import argparse, json, os, re, shutil, statistics, subprocess, sys, tempfile, time

from sample_stats import median  # the project's percentile rule (bench/sample_stats.py)

HERE = os.path.dirname(os.path.abspath(__file__))


def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(p) for p in f.read().split()]
    except OSError:
        return []


def sample(pid):
    """(name, cpu_s, rss_kb, hwm_kb) of a service process, or None when it is gone / not a service."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        with open(f"/proc/{pid}/cmdline") as f:
            argv = f.read().split("\0")
        rss = hwm = 0
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("VmHWM:"):
                    hwm = int(line.split()[1])
        exe = os.path.basename(argv[0])
        if "--config" not in argv or not exe.startswith("wsr-"):
            return None  # e.g. the demo's `wsr simulate` child
        robot = os.path.basename(argv[argv.index("--config") + 1]).split(".")[0].replace("-replay", "")
        return f"{robot}/{exe[4:]}", cpu, rss, hwm
    except (OSError, IndexError, ValueError):
        return None


PUBLISHED = re.compile(r"window (\d+) (\S+)->(\S+): .* published ([0-9.]+) ms after its last packet")
COMPUTED = re.compile(r"bearing (\S+)->(\S+) window (\d+): .*\((\d+) packets, ([0-9.]+) ms\)")


def loopback_bytes(pid):
    """(bytes, packets) received on 'lo' in the network namespace of 'pid', or None."""
    try:
        with open(f"/proc/{pid}/net/dev") as f:
            for line in f:
                name, _, rest = line.partition(":")
                if name.strip() == "lo":
                    fields = rest.split()
                    return int(fields[0]), int(fields[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def parse_logs(work_dir):
    """{(robot, neighbour): {"pairing_ms": x, "compute_ms": y}} from the kept service logs."""
    out = {}
    for name in os.listdir(work_dir):
        path = os.path.join(work_dir, name)
        if not name.endswith(".log"):
            continue
        with open(path, errors="replace") as f:
            for line in f:
                m = PUBLISHED.search(line)
                if m:
                    out.setdefault((m.group(2), m.group(3)), {}).setdefault("pairing_ms", float(m.group(4)))
                m = COMPUTED.search(line)
                if m:
                    out.setdefault((m.group(1), m.group(2)), {}).setdefault("compute_ms", float(m.group(5)))
    return out


def fmt(v, spec=".1f"):
    return "-" if v is None else format(v, spec)


def med(v):
    return median(v)  # None when empty


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wsr", default=os.path.join(HERE, "..", "build", "tools", "wsr", "wsr"))
    ap.add_argument("--dataset", help="dataset root (default: the demo simulates config/scenarios/default.yaml)")
    ap.add_argument("--run", help="run stamp or location directory (with --dataset)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--speed", type=float, default=2.0, help="replay speed factor (the demo's default: 2)")
    ap.add_argument("--subcarriers", help="the demo's --subcarriers (aoa-engine mode), e.g. centre")
    ap.add_argument("--profile-tolerance", help="the demo's --profile-tolerance (aoa-engine), e.g. 0 = every subcarrier")
    ap.add_argument("--services-dir", help="WSR_SERVICES_DIR for the demo (e.g. to compare two builds)")
    ap.add_argument("--sample-s", type=float, default=0.1)
    ap.add_argument("--json", help="also write all figures to this JSON file")
    ap.add_argument("--keep-logs", action="store_true", help="keep each run's work directory")
    ap.add_argument("--secure", action="store_true", help="the team with DDS Security (wsr demo --secure)")
    ap.add_argument("--netns", action="store_true",
                    help="each demo in a network namespace of its own (root): count its loopback bytes")
    a = ap.parse_args()
    if not os.access(a.wsr, os.X_OK):
        sys.exit(f"no wsr binary at {a.wsr} (use --wsr BUILD/tools/wsr/wsr)")
    env = dict(os.environ)
    if a.services_dir:
        env["WSR_SERVICES_DIR"] = os.path.abspath(a.services_dir)

    base = tempfile.mkdtemp(prefix="wsr-dds-bench-")
    bearings, stats, runs = [], {}, []
    for i in range(a.runs):
        domain = (os.getpid() + i) % 100 + 1
        work = os.path.join(base, f"run{i + 1}")
        cmd = [a.wsr, "demo", "--speed", str(a.speed), "--json", "--domain", str(domain), "--work-dir", work, "--keep"]
        if a.subcarriers:
            cmd += ["--subcarriers", a.subcarriers]
        if a.profile_tolerance is not None:
            cmd += ["--profile-tolerance", a.profile_tolerance]
        if a.dataset:
            cmd += ["--dataset", a.dataset]
        if a.run:
            cmd += ["--run", a.run]
        if a.secure:
            cmd += ["--secure"]
        if a.netns:
            # The demo (same pid: unshare and sh exec it) in a fresh namespace whose only link is its loopback.
            cmd = ["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$0" "$@"'] + cmd
        t0 = time.time()
        wire = None
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)
        seen = {}
        while p.poll() is None:
            for c in children(p.pid):
                s = sample(c)
                if s:
                    name, cpu, rss, hwm = s
                    prev = seen.get(c, (name, 0.0, 0, 0))
                    seen[c] = (name, max(prev[1], cpu), rss, max(prev[3], hwm))
            if a.netns:
                wire = loopback_bytes(p.pid) or wire
            time.sleep(a.sample_s)
        wall = time.time() - t0
        try:
            out = json.loads(p.stdout.read())
        except json.JSONDecodeError:
            print(f"run {i + 1}: wsr demo exited {p.returncode} without JSON (logs in {work})", flush=True)
            runs.append({"run": i + 1, "exit": p.returncode, "work_dir": work})
            continue
        logs = parse_logs(work) if os.path.isdir(work) else {}
        ok = sorted((b for b in out["bearings"] if b.get("status") == "OK"), key=lambda b: b["latency_ms"])
        for rank, b in enumerate(ok, 1):
            extra = logs.get((b["robot"], b["neighbour"]), {})
            bearings.append({"run": i + 1, "rank": rank, "robot": b["robot"], "neighbour": b["neighbour"],
                             "latency_ms": b["latency_ms"], "pairing_ms": extra.get("pairing_ms"),
                             "compute_ms": extra.get("compute_ms"), "error_deg": b.get("error_deg")})
        for name, cpu, rss, hwm in seen.values():
            stats.setdefault(name, []).append((cpu, rss, hwm))
        runs.append({"run": i + 1, "exit": p.returncode, "wall_s": wall, "work_dir": work,
                     "loopback_bytes": wire[0] if wire else None, "loopback_packets": wire[1] if wire else None})
        print(f"run {i + 1} (exit {p.returncode}, {wall:.1f} s): " +
              ", ".join(f"{b['robot']}->{b['neighbour']} {b.get('latency_ms', float('nan')):.1f} ms"
                        f" [{b.get('status')}]" for b in out["bearings"]), flush=True)
        if not a.keep_logs and p.returncode == 0:
            shutil.rmtree(work, ignore_errors=True)

    grid = "360x180"
    print(f"\nlast packet -> bearing at the requester ({grid}, {len(bearings)} bearings, {a.runs} runs, speed x{a.speed})")
    print(f"  {'bearings':14s} {'n':>3s} {'median':>8s} {'min':>8s} {'max':>8s}   {'pairing':>8s} {'compute':>8s} {'rest':>8s}  (medians, ms)")
    groups = [("all", bearings)] + [(f"rank {r}", [b for b in bearings if b["rank"] == r])
                                    for r in sorted({b["rank"] for b in bearings})]
    summary = {}
    for label, g in groups:
        if not g:
            continue
        lat = sorted(b["latency_ms"] for b in g)
        pairing = [b["pairing_ms"] for b in g if b["pairing_ms"] is not None]
        compute = [b["compute_ms"] for b in g if b["compute_ms"] is not None]
        rest = [b["latency_ms"] - b["pairing_ms"] - b["compute_ms"] for b in g
                if b["pairing_ms"] is not None and b["compute_ms"] is not None]
        summary[label] = {"n": len(g), "median_ms": med(lat), "min_ms": lat[0], "max_ms": lat[-1],
                          "pairing_median_ms": med(pairing), "compute_median_ms": med(compute),
                          "rest_median_ms": med(rest)}
        print(f"  {label:14s} {len(g):3d} {fmt(med(lat)):>8s} {fmt(lat[0]):>8s} {fmt(lat[-1]):>8s}   "
              f"{fmt(med(pairing)):>8s} {fmt(med(compute)):>8s} {fmt(med(rest)):>8s}")
    print("  pairing = last packet -> link window written (close + pair + DDS write); compute = profile,\n"
          "  peaks, variance in the aoa-engine; rest = transfer, waiting behind earlier links, delivery.")

    print(f"\nper service process (sampled every {a.sample_s} s; CPU = user + system seconds over the whole replay)")
    print(f"  {'service':26s} {'CPU s (mean)':>12s} {'RSS MB (end)':>13s} {'peak RSS MB':>12s}")
    services = {}
    for name in sorted(stats):
        v = stats[name]
        cpu = statistics.mean(c for c, _, _ in v)
        rss = statistics.mean(r for _, r, _ in v) / 1024
        hwm = max(h for _, _, h in v) / 1024
        services[name] = {"cpu_s": cpu, "rss_mb": rss, "peak_rss_mb": hwm, "runs": len(v)}
        print(f"  {name:26s} {cpu:12.2f} {rss:13.1f} {hwm:12.1f}")
    wires = [r["loopback_bytes"] for r in runs if r.get("loopback_bytes")]
    if wires:
        pkts = [r["loopback_packets"] for r in runs if r.get("loopback_packets")]
        print(f"\nDDS traffic of the team (its namespace's loopback, whole run): median {med(wires) / 1e6:.2f} MB, "
              f"{med(pkts):.0f} packets per run ({len(wires)} runs)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"speed": a.speed, "secure": a.secure, "dataset": a.dataset, "runs": runs, "bearings": bearings,
                       "latency": summary, "services": services}, f, indent=1)
    if not a.keep_logs:
        shutil.rmtree(base, ignore_errors=True)
    else:
        print(f"\nlogs kept in {base}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Benchmark of the DDS services (prints figures, never fails on timing).

Runs `wsr demo --json` on a dataset run several times (loopback only, a fresh domain each time) and
reports:
  * last-packet -> bearing latency on the requester's side (the demo's latency_ms: wall clock at the
    requester minus the wall clock at which the pairing-service received the window's last packet),
    at the aoa-engine's 360x180 grid;
  * CPU time and peak RSS per service process during the replay, sampled from /proc/<pid>/ of the
    demo's own children.

usage: bench/dds_services_bench.py --wsr BUILD/tools/wsr/wsr --dataset ROOT [--runs 5] [--speed 1]
"""
import argparse, json, os, statistics, subprocess, sys, time

def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(p) for p in f.read().split()]
    except OSError:
        return []

def sample(pid):
    """(name, cpu_s, rss_kb) of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        with open(f"/proc/{pid}/cmdline") as f:
            argv = f.read().split("\0")
        rss = 0
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
        name = os.path.basename(argv[0])
        if "--config" in argv:
            robot = os.path.basename(argv[argv.index("--config") + 1]).split(".")[0].replace("-replay", "")
            name = f"{robot}/{name.replace('wsr-', '')}"
        return name, cpu, rss
    except (OSError, IndexError, ValueError):
        return None

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wsr", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--speed", type=float, default=1.0)
    a = ap.parse_args()
    latencies, stats = [], {}
    for i in range(a.runs):
        domain = (os.getpid() + i) % 100 + 1
        p = subprocess.Popen([a.wsr, "demo", "--dataset", a.dataset, "--speed", str(a.speed), "--json",
                              "--domain", str(domain)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        seen = {}
        while p.poll() is None:
            for c in children(p.pid):
                s = sample(c)
                if s:
                    name, cpu, rss = s
                    prev = seen.get(c, (name, 0.0, 0))
                    seen[c] = (name, max(prev[1], cpu), max(prev[2], rss))
            time.sleep(0.2)
        out = json.loads(p.stdout.read())
        for b in out["bearings"]:
            if b.get("status") == "OK":
                latencies.append(b["latency_ms"])
        for name, cpu, rss in seen.values():
            stats.setdefault(name, []).append((cpu, rss))
        print(f"run {i + 1}: " + ", ".join(f"{b['neighbour']} {b.get('latency_ms', float('nan')):.1f} ms"
                                          for b in out["bearings"]), flush=True)
    if latencies:
        latencies.sort()
        print(f"\nlast packet -> bearing at the requester (360x180, {len(latencies)} bearings): "
              f"median {statistics.median(latencies):.1f} ms, min {latencies[0]:.1f} ms, max {latencies[-1]:.1f} ms")
    print(f"\nper service (mean over {a.runs} replays at speed x{a.speed}): CPU seconds, peak RSS MB")
    for name in sorted(stats):
        v = stats[name]
        print(f"  {name:24s} cpu {statistics.mean(c for c, _ in v):6.2f} s   rss {max(r for _, r in v) / 1024:6.1f} MB")

if __name__ == "__main__":
    sys.exit(main())

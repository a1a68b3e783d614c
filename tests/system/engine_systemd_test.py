#!/usr/bin/env python3
"""The shipped systemd units under a real systemd (PID 1 in a container of the wsr-systemd image:
deploy/compose/build-image.sh; docs/deploy.md, section 1).

One robot, rx, on loopback only (--network none; DDS profile loopback.xml), its CSI and poses from the
simulator (`source: simulated`), the units exactly as `cmake --install` wrote them. Asserts:
  - systemd boots and creates the `wsr` user (systemd-sysusers, from lib/sysusers.d/wsr.conf);
  - `systemctl start wsr.target`: each service reaches active (running) only after READY=1
    (Type=notify: ActiveEnter after ExecMainStart), wsr.target after all five; the five are its
    dependencies (list-dependencies);
  - a stalled loop (SIGSTOP) is killed by the watchdog (WatchdogSec=10s) and restarted
    (NRestarts + 1, a new MainPID, active again), and the journal says "Watchdog timeout";
  - the journal has our lines with their severities: info lines at PRIORITY 6, and a config error
    (a robot whose config is missing) at PRIORITY 3 that `journalctl -p err` shows without the info
    lines; exit code 2 is not restarted (RestartPreventExitStatus=2, NRestarts stays 0);
  - `systemctl stop wsr.target` stops wsr.target first, then the five services, all inactive.
Prints the figures (boot, READY per service, watchdog kill -> restarted, stop).
Container flags: see CONTAINER_FLAGS (cgroup v1 hosts need the cgroup tree and mount namespaces for
the units' sandboxing). Usage: engine_systemd_test.py --source-dir SRC --build-dir BUILD  (77 = skip)"""
import argparse
import json
import os
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import engine_docker  # noqa: E402

NAME = "wsr-systemd-test"
SERVICES = ("csi-capture", "pose-provider", "pairing-service", "aoa-engine", "localizer")
# The fewest flags that work on this cgroup v1 (hybrid) host, found by trying: systemd as PID 1 needs
# the cgroup tree writable (docker mounts it read-only; the host cgroup namespace, docker's default on
# v1, keeps systemd inside the container's own /docker/<id> subtree) and /run, /run/lock as tmpfs.
# CAP_SYS_ADMIN: without it systemd cannot set up the units' mount namespaces and *silently* runs them
# unsandboxed ("assuming containerized execution": /tmp shared, /usr writable); the test checks that
# the sandbox is really there. --privileged is neither needed nor possible here (runc cannot apply the
# full capability set inside this machine's own sandbox).
CONTAINER_FLAGS = ["--tmpfs", "/run", "--tmpfs", "/run/lock", "-v", "/sys/fs/cgroup:/sys/fs/cgroup:rw",
                   "--cap-add", "SYS_ADMIN"]

ROBOT_ENV = """WSR_ROBOT=rx
WSR_CONFIG_DIR=/etc/wsr/robots
WSR_DDS_DOMAIN=7
WSR_DDS_PROFILES_FILE=/usr/share/wsr/dds/loopback.xml
WSR_LOG_LEVEL=info
"""
RX_CONFIG = """# rx alone on loopback, CSI and poses from the simulator (engine_systemd_test.py)
robot:
  name: rx
  mac: "00:21:6A:53:89:D2"
  neighbours:
    - {name: tx2, mac: "00:21:6A:3F:17:5A", position_m: [-2.42, 2.65, 0.72]}
    - {name: tx3, mac: "00:21:6A:30:D2:3C", position_m: [2.53, -2.65, 0.85]}
    - {name: tx4, mac: "00:21:6A:B2:6E:FA", position_m: [-3.73, -1.49, 0.35]}
csi_capture:
  source: simulated
  wait_for_readers: 1
  wait_for_readers_timeout_s: 5
  simulated: {scenario_file: /etc/wsr/scenarios/default.yaml, robot: rx, speed_factor: 1.0}
pose_provider:
  source: simulated
  simulated: {scenario_file: /etc/wsr/scenarios/default.yaml, robot: rx, sensor: t265}
pairing_service:
  idle_close_s: 1
aoa_engine:
  auto_publish: true
localizer:
  neighbour_positions: config
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    args = ap.parse_args()
    engine_docker.skip_unless_engine_possible()
    src = os.path.abspath(args.source_dir)
    build = os.path.abspath(args.build_dir)
    failures = []
    engine = engine_docker.PrivateDocker(build)

    def sh(cmd, check=True, timeout=120):
        return engine.docker("exec", NAME, "sh", "-c", cmd, check=check, timeout=timeout)

    def show(unit, *props):
        out = sh(f"systemctl show {unit} " + " ".join("-p " + p for p in props)).stdout
        return dict(line.split("=", 1) for line in out.splitlines() if "=" in line)

    def wait_for(pred, timeout_s, step_s=0.1):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            v = pred()
            if v:
                return v
            time.sleep(step_s)
        return None

    def journal(*jargs):
        return sh("journalctl --no-pager -o json " + " ".join(jargs), check=False).stdout.splitlines()

    try:
        engine.start()
        print(f"images built in {engine_docker.build_images(engine, src, build):.1f} s", flush=True)
        engine.docker("rm", "-f", NAME, check=False)
        engine.docker("create", "--name", NAME, "--network", "none", *CONTAINER_FLAGS, "wsr-systemd:latest")
        with tempfile.TemporaryDirectory() as tmp:
            for name, text in (("robot.env", ROBOT_ENV), ("rx.yaml", RX_CONFIG)):
                open(os.path.join(tmp, name), "w").write(text)
            engine.docker("cp", os.path.join(tmp, "robot.env"), f"{NAME}:/etc/wsr/robot.env")
            engine.docker("cp", os.path.join(tmp, "rx.yaml"), f"{NAME}:/etc/wsr/robots/rx.yaml")
        t_boot = time.monotonic()
        engine.docker("start", NAME)
        state = wait_for(lambda: sh("systemctl is-system-running", check=False).stdout.strip() in
                         ("running", "degraded") and sh("systemctl is-system-running", check=False).stdout.strip(), 120, 0.5)
        print(f"systemd booted to '{state}' in {time.monotonic() - t_boot:.1f} s "
              f"(flags: {' '.join(CONTAINER_FLAGS)})", flush=True)
        if state != "running":
            failures.append("system state " + repr(state) + ": " +
                            sh("systemctl --failed --no-legend --plain", check=False).stdout.strip())
        if sh("id wsr", check=False).returncode != 0:
            failures.append("systemd-sysusers did not create the user wsr")

        deps = sh("systemctl list-dependencies --plain --no-legend wsr.target").stdout
        for s in SERVICES:
            if f"wsr-{s}.service" not in deps:
                failures.append(f"wsr.target does not depend on wsr-{s}.service: {deps}")

        # Start: READY per service (ExecMainStart -> ActiveEnter), then the target.
        t_start = time.monotonic()
        started = sh("systemctl start wsr.target", check=False, timeout=120)
        print(f"systemctl start wsr.target: rc {started.returncode} in {time.monotonic() - t_start:.1f} s", flush=True)
        props = ("ActiveState", "SubState", "Type", "ExecMainStartTimestampMonotonic", "ActiveEnterTimestampMonotonic",
                 "StatusText", "MainPID", "NRestarts", "WatchdogUSec")
        target = show("wsr.target", "ActiveState", "ActiveEnterTimestampMonotonic")
        for s in SERVICES:
            p = show(f"wsr-{s}.service", *props)
            ready_s = (int(p["ActiveEnterTimestampMonotonic"]) - int(p["ExecMainStartTimestampMonotonic"])) / 1e6
            print(f"wsr-{s}: {p['ActiveState']} ({p['SubState']}) READY after {ready_s:.2f} s, "
                  f"watchdog {p['WatchdogUSec']}, status '{p['StatusText']}'", flush=True)
            if p["ActiveState"] != "active" or p["SubState"] != "running" or p["Type"] != "notify":
                failures.append(f"wsr-{s} is {p['ActiveState']}/{p['SubState']} (Type {p['Type']})")
            if int(target["ActiveEnterTimestampMonotonic"]) < int(p["ActiveEnterTimestampMonotonic"]):
                failures.append(f"wsr.target became active before wsr-{s} was READY")
        if target["ActiveState"] != "active":
            failures.append(f"wsr.target is {target['ActiveState']}")

        # The services talk: `wsr status` (outside the sandbox) hears all five heartbeats, and no service
        # lost its interfaces to the sandbox (getifaddrs needs AF_NETLINK).
        status = sh("wsr status --listen 3 --json --domain 7 --profiles /usr/share/wsr/dds/loopback.xml", check=False)
        try:
            heard = {(e.get("robot"), e.get("service")): e.get("state") for e in json.loads(status.stdout)}
        except ValueError:
            heard = {}
        print("wsr status: " + ", ".join(f"{r}/{s} {st}" for (r, s), st in sorted(heard.items())), flush=True)
        for s in SERVICES:
            # FINISHED: the simulated sources are done after 10 s (on a loaded machine status comes later)
            if heard.get(("rx", s)) not in ("RUNNING", "FINISHED"):
                failures.append(f"wsr status does not hear rx's {s} (RUNNING or FINISHED): {heard.get(('rx', s))}")
        noif = [json.loads(line).get("MESSAGE") for line in journal("-g", "'getifaddrs|filtered out'")]
        if noif:
            failures.append(f"services lost their interfaces in the sandbox: {noif[:3]}")

        # The sandbox is real: each service in a mount namespace of its own, /usr read-only in it.
        # Seen from the host (root in the container may not look into another user's process): the
        # unit's processes from its cgroup (v1 name=systemd hierarchy under the container's own).
        info = json.loads(engine.docker("inspect", NAME).stdout)[0]
        cg = f"/sys/fs/cgroup/systemd/docker/{info['Id']}/system.slice"
        init_ns = os.readlink(f"/proc/{info['State']['Pid']}/ns/mnt")
        for s in SERVICES:
            try:
                pid = open(f"{cg}/wsr-{s}.service/cgroup.procs").read().split()[0]
                own_ns = os.readlink(f"/proc/{pid}/ns/mnt")
                usr = [ln.split()[5] for ln in open(f"/proc/{pid}/mountinfo") if ln.split()[4] in ("/", "/usr")]
            except (OSError, IndexError) as e:
                failures.append(f"wsr-{s}: cannot inspect its process from the host: {e}")
                continue
            if own_ns == init_ns or not usr or not usr[-1].startswith("ro"):
                failures.append(f"wsr-{s} is not sandboxed: mount ns {own_ns} (systemd's {init_ns}), /usr {usr}")
        print("sandbox: every service in its own mount namespace, / and /usr read-only (ProtectSystem=strict)",
              flush=True)

        # Watchdog: stall the localizer's loop (SIGSTOP the whole process).
        unit = "wsr-localizer.service"
        before = show(unit, "MainPID", "NRestarts")
        t_stall = time.monotonic()
        sh(f"kill -STOP {before['MainPID']}")
        restarted = wait_for(lambda: (lambda p: p if p["NRestarts"] != before["NRestarts"] and p["ActiveState"] ==
                                      "active" and p["MainPID"] not in ("0", before["MainPID"]) else None)(
            show(unit, "MainPID", "NRestarts", "ActiveState")), 60, 0.2)
        if restarted is None:
            failures.append(f"{unit} was not restarted within 60 s of SIGSTOP: {show(unit, *props)}")
        else:
            print(f"{unit}: SIGSTOP at t=0, watchdog kill and restart, active again with MainPID "
                  f"{restarted['MainPID']} (was {before['MainPID']}) after {time.monotonic() - t_stall:.1f} s, "
                  f"NRestarts {before['NRestarts']} -> {restarted['NRestarts']}", flush=True)
        wd = [json.loads(line) for line in journal("-u", unit)]
        wd_lines = [e for e in wd if "atchdog" in str(e.get("MESSAGE", ""))]
        for e in wd_lines:
            print(f"  journal: {e.get('MESSAGE')} (PRIORITY {e.get('PRIORITY')})", flush=True)
        if not wd_lines:
            failures.append(f"no watchdog message in the journal of {unit}")

        # Severities: our info lines, and a config error (exit 2, not restarted).
        info = [json.loads(line) for line in journal("-t", "wsr-aoa-engine")]
        prios = sorted({e.get("PRIORITY") for e in info})
        print(f"journal of wsr-aoa-engine: {len(info)} lines, priorities {prios}; e.g. "
              f"'{info[0].get('MESSAGE') if info else ''}'", flush=True)
        if not any(e.get("PRIORITY") == "6" for e in info):
            failures.append("no info (PRIORITY 6) line of wsr-aoa-engine in the journal")
        # (a drop-in pointing ExecStart at a missing config: Environment= cannot, EnvironmentFile wins)
        sh("mkdir -p /run/systemd/system/wsr-aoa-engine.service.d && printf '[Service]\\nExecStart=\\n"
           "ExecStart=/usr/bin/wsr-aoa-engine --config /etc/wsr/robots/nobody.yaml\\n'"
           " > /run/systemd/system/wsr-aoa-engine.service.d/broken.conf && systemctl daemon-reload")
        sh("systemctl restart wsr-aoa-engine", check=False)
        failed = wait_for(lambda: (lambda p: p if p["ActiveState"] == "failed" else None)(
            show("wsr-aoa-engine", "ActiveState", "ExecMainStatus", "NRestarts")), 30, 0.2)
        errs = [json.loads(line) for line in journal("-t", "wsr-aoa-engine", "-p", "err")]
        for e in errs:
            print(f"  journalctl -p err: {e.get('MESSAGE')} (PRIORITY {e.get('PRIORITY')})", flush=True)
        time.sleep(3)  # RestartSec=2s: a restart would have happened by now
        after = show("wsr-aoa-engine", "ActiveState", "ExecMainStatus", "NRestarts")
        if not failed or after["ExecMainStatus"] != "2" or after["NRestarts"] != "0":
            failures.append(f"config error: wsr-aoa-engine {after} (expected failed, status 2, not restarted)")
        if not any(e.get("PRIORITY") == "3" and "config error" in str(e.get("MESSAGE")) for e in errs):
            failures.append("no config error at PRIORITY 3 in journalctl -p err")
        if any(e.get("PRIORITY") not in ("0", "1", "2", "3") for e in errs):
            failures.append("journalctl -p err shows lines below err")
        print(f"config error: wsr-aoa-engine {after['ActiveState']}, exit {after['ExecMainStatus']}, "
              f"NRestarts {after['NRestarts']} (exit 2 is not restarted)", flush=True)
        sh("rm -r /run/systemd/system/wsr-aoa-engine.service.d && systemctl daemon-reload && "
           "systemctl reset-failed wsr-aoa-engine && systemctl start wsr-aoa-engine")

        # Stop: the target first, then the services (the reverse of the start order). The target is
        # stopped once in this test: everything from its "Stopped target" line on is this stop.
        t_stop = time.monotonic()
        sh("systemctl stop wsr.target", timeout=60)
        stop_s = time.monotonic() - t_stop

        def stop_lines(complete=True):
            msgs = [json.loads(line).get("MESSAGE", "") for line in journal("_PID=1")]
            starts = [i for i, m in enumerate(msgs) if m.startswith("Stopped target wsr.target")]
            lines = [m for m in msgs[starts[-1]:] if m.startswith("Stopped") or m.startswith("Stopping")] if starts else []
            return lines if not complete or sum(m.startswith("Stopped wsr-") for m in lines) >= len(SERVICES) else None

        order = wait_for(stop_lines, 15, 0.3) or stop_lines(complete=False)
        print("stop order (journal of PID 1):\n  " + "\n  ".join(order), flush=True)
        t_idx = next((i for i, m in enumerate(order) if "wsr.target" in m), None)
        for s in SERVICES:
            p = show(f"wsr-{s}.service", "ActiveState")
            if p["ActiveState"] != "inactive":
                failures.append(f"wsr-{s} is {p['ActiveState']} after stopping wsr.target")
            idx = next((i for i, m in enumerate(order) if f"wsr-{s}.service" in m and m.startswith("Stopped")), None)
            if t_idx is None or idx is None or idx < t_idx:
                failures.append(f"stop order: wsr-{s} stopped before wsr.target or not at all")
        print(f"systemctl stop wsr.target: {stop_s:.1f} s, all five inactive", flush=True)
    except Exception as e:  # noqa: BLE001 - report and clean up
        failures.append(f"{type(e).__name__}: {e}")
        if getattr(e, "stderr", None):
            failures.append(str(e.stderr)[-2000:])
    finally:
        if engine.proc is not None and engine.proc.poll() is None:
            if failures:
                print(engine.docker("exec", NAME, "journalctl", "--no-pager", "-n", "60", check=False).stdout)
            engine.docker("rm", "-f", NAME, check=False)
        engine.stop()
    for f in failures:
        print("FAIL: " + f)
    if failures:
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
